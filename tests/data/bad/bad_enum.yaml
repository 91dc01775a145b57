# expect: plant.base = fixed: must be one of clamped, neumann
# expect: controller.timing = analog: must be one of sampled, continuous
# expect: phases[0].torque.kind = sine: must be one of constant, step, ramp, hold
plant: {base: fixed}
controller: {timing: analog}
phases:
  - {name: a, torque: {kind: sine}}
