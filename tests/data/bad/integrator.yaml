# expect: integrator.dt = 0: must be > 0
# expect: integrator.max_angle = -1: must be > 0
integrator: {dt: 0, max_angle: -1}
