# expect: axes[0].values = []: must be a non-empty list
# expect: axes[1].linspace = [0, 1, 0]: its count (third number) must be an integer from 1 to 10^6
# expect: axes[2].range = [0, 1, -1]: step must be nonzero and go from start towards stop
# expect: axes[3]: needs one of values, linspace, logspace, range
# expect: axes[4].logspace = [0, 1]: must be a list of three numbers
axes:
  - {path: controller.k1, values: []}
  - {path: controller.k2, linspace: [0, 1, 0]}
  - {path: controller.M, range: [0, 1, -1]}
  - {path: plant.theta.EI}
  - {path: plant.theta.b, logspace: [0, 1]}
