# Several problems at once, from the reader and from validate(): all are reported.
# expect: plant.theta.EII: unknown key (did you mean 'EI'?)
# expect: plant.nodes = many: must be an integer
# expect: plant.gravity = moon: must be one of paper, physical, off
# expect: integrator.dt = .nan: must be finite
# expect: plant.length = 0: must be > 0
# expect: sensors.angle_network.width = -0.1: must be > 0
# expect: controller.k2[1] = -8: must be >= 0
# expect: phases[0].duration = 0: must be > 0
# expect: output.sample_every = -1: must be >= 0
plant:
  length: 0
  nodes: many
  gravity: moon
  theta: {EII: 0.2}
integrator: {dt: .nan}
sensors:
  angle_network: {width: -0.1}
controller: {k2: [8, -8]}
phases:
  - {name: a, duration: 0}
output: {sample_every: -1}
