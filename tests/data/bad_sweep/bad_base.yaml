# expect: base: plant.theta.EI = -1: must be > 0
set: {plant.theta.EI: -1}
axes: [{path: controller.k1, values: [1, 2]}]
