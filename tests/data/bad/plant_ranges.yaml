# expect: plant.dimension = 4: must be 2 or 3
# expect: plant.c_sign = 0: must be +1 or -1
# expect: plant.theta.I_rho = -0.001: must be > 0
# expect: plant.theta.EI = 0: must be > 0
# expect: plant.theta.b = -0.06: must be >= 0
# expect: plant.q.c = -1: must be >= 0
# expect: plant.rho_b = -0.8: must be >= 0
# expect: plant.g = -10: must be >= 0
# expect: plant.area = -4e-04: must be >= 0
plant:
  dimension: 4
  c_sign: 0
  theta: {I_rho: -1.0e-3, EI: 0.0, b: -0.06}
  q: {c: -1}
  rho_b: -0.8
  g: -10
  area: -4.0e-4
