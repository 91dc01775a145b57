# expect: phases[0].duration = 0.0015: must be a positive integer multiple of integrator.dt = 0.001
# expect: phases[1].duration = -1: must be > 0
integrator: {dt: 1.0e-3}
phases:
  - {name: a, duration: 0.0015}
  - {name: b, duration: -1}
