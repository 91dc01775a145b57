# expect: sensors.tip_curvature.length = 2: must be in [0, 1] (0 = one vertebra, plant.length / plant.vertebrae)
sensors:
  tip_curvature: {length: 2}
