# expect: plant.theta.EII: unknown key (did you mean 'EI'?)
plant:
  theta: {I_rho: 1.0e-3, EII: 0.1}
