# expect: controller.target.theta = []: must list theta_i^d, i = 1..n (target kind vertebrae)
# expect: phases[0].controller.target.q = [1.5]: must be empty or have as many values as phases[0].controller.target.theta (2)
controller:
  kind: theorem1
  target: {kind: vertebrae}
phases:
  - {name: a, controller: {target: {theta: [1.0, 0.5], q: [1.5]}}}
