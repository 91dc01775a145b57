# expect: plant.theta.EI = .nan: must be finite
# expect: integrator.dt = .inf: must be finite
# expect: controller.kappa_tip[1] = -.inf: must be finite
plant:
  theta: {EI: .nan}
integrator: {dt: .inf}
controller: {kappa_tip: [1.0, -.inf]}
