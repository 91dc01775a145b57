# expect: controller.target.s = [0]: must have at least 2 points
# expect: controller.target.theta = [1, 2]: must have as many values as controller.target.s (1)
controller:
  kind: theorem1
  desired: literal
  target: {kind: table, s: [0], theta: [1, 2]}
