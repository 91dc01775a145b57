# expect: random.draws[0].std = -0.01: must be > 0
# expect: random.draws[1].sigma = 0: must be > 0
# expect: random.draws[2].high = 1: must be > low (2)
# expect: random.draws[3].dist = gamma: must be one of uniform, normal, lognormal, truncated_normal, log_uniform
# expect: random.draws[4].std: is required for dist truncated_normal
random:
  samples: 10
  design: sobol
  draws:
    - {path: plant.theta.EI, dist: normal, mean: 0.1, std: -0.01}
    - {path: plant.theta.b, dist: lognormal, median: 0.06, sigma: 0}
    - {path: plant.theta.c, dist: uniform, low: 2, high: 1}
    - {path: controller.M, dist: gamma, shape: 2}
    - {path: plant.theta.I_rho, dist: truncated_normal, mean: 0.001, low: 0, high: 1}
