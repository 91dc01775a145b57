# Problems inside a phase's controller overrides are named under the phase.
# expect: phases[1].controller.kapa_tip: unknown key (did you mean 'kappa_tip'?)
# expect: phases[1].controller.k1[1] = -2: must be >= 0
# expect: phases[1].controller.target.kind = spiral: must be one of constant_curvature, vertebrae, table
controller: {kind: theorem1}
phases:
  - {name: a, duration: 1}
  - name: b
    duration: 1
    controller: {k1: [1, -2], kapa_tip: 3, target: {kind: spiral}}
