# expect: plant.chain.gravity_direction = [0, 0]: must have 3 components (x, y, z)
# expect: controller.film_segment = 3: must be 0 (the tip curvature sensor) or a segment index in 1..2
# expect: controller.timing = continuous: the vertebra chain runs its controller sampled (timing sampled): the continuous law is an idealisation of the distributed plant's implicit integrator
# expect: phases[0].pressure = [1e+05]: must be empty or give one pressure per segment (2)
plant:
  kind: chain
  chain: {gravity_direction: [0, 0]}
controller: {kind: theorem2, film_segment: 3, timing: continuous}
phases:
  - {name: a, duration: 1.0, pressure: [1e5]}
output: {snapshots: []}
