# expect: random.draws[0].path: is required (a scenario path, as --set takes it)
# expect: random.draws[0].mean: is required for dist normal
# expect: random.draws[1].spread: unknown key (known: dist, high, low, path)
random:
  samples: 3
  draws:
    - {dist: normal, std: 1}
    - {path: plant.theta.EI, dist: uniform, low: 0.05, high: 0.2, spread: 3}
