# expect: axes[0].path = controller.k11: unknown key (did you mean 'k1'?)
# expect: random.draws[0].path = plant.theta.EII: unknown key (did you mean 'EI'?)
# expect: axes[1].values[1] = abc: controller.k2 = abc: must be a number or a 2-list [theta, q]
axes:
  - {path: controller.k11, values: [1, 2, 3]}
  - {path: controller.k2, values: [1, abc]}
random:
  samples: 4
  draws: [{path: plant.theta.EII, dist: uniform, low: 0.05, high: 0.2}]
