# expect: plant.chain.EI = -1: must be > 0
# expect: plant.chain.pneumatic.mu_static = 0.5: must be >= plant.chain.pneumatic.mu_kinetic = 0.7
# expect: plant.chain.motor.current_limit = 0: must be > 0
# expect: plant.chain.film.adc_bits = 40: must be in [8, 24]
# expect: plant.chain.links = 24: was removed: use plant.vertebrae
# expect: plant.chain.linear_density = 0.8: was removed: use plant.rho_b
# expect: plant.chain.joint_stiffness = 36: must be 0 (unset) with plant.chain.joint_springs = continuum (springs from EI); set plant.chain.joint_springs = given for a rig with given joint springs
plant:
  kind: chain
  vertebrae: 20
  chain: {links: 24, linear_density: 0.8, joint_stiffness: 36, EI: -1, motor: {current_limit: 0}, film: {adc_bits: 40}, pneumatic: {mu_static: 0.5}}
phases:
  - {name: a, duration: 1.0}
output: {snapshots: []}
