# expect: plant.chain.EI = -1: must be > 0
# expect: plant.chain.pneumatic.mu_static = 0.5: must be >= plant.chain.pneumatic.mu_kinetic = 0.7
# expect: plant.chain.motor.current_limit = 0: must be > 0
# expect: plant.chain.film.adc_bits = 40: must be in [8, 24]
# expect: plant.vertebrae = 20: must equal plant.chain.links = 24 (one vertebra per rigid link)
plant:
  kind: chain
  vertebrae: 20
  chain: {links: 24, EI: -1, motor: {current_limit: 0}, film: {adc_bits: 40}, pneumatic: {mu_static: 0.5}}
phases:
  - {name: a, duration: 1.0}
output: {snapshots: []}
