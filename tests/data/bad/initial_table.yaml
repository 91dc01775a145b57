# expect: plant.initial.s = [0, 0.6, 0.4]: must be strictly increasing
# expect: plant.initial.theta = [1.5, 1.4]: must have as many values as plant.initial.s (3)
# expect: plant.initial.q = [1.5]: must be empty or have as many values as plant.initial.s (3)
plant:
  initial: {kind: table, s: [0.0, 0.6, 0.4], theta: [1.5, 1.4], q: [1.5]}
