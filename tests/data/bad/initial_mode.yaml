# expect: plant.initial.mode = 0: must be >= 1
plant:
  initial: {kind: mode, mode: 0, amplitude: [0.1, 0]}
