# expect: plant.initial.s = [0.1, 0.9]: must cover [0, 1] (plant.length = 1)
plant:
  initial: {kind: table, s: [0.1, 0.9], theta: [1.5, 1.4]}
