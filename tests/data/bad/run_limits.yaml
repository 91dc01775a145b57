# expect: phases[0].duration = 1e+12: takes 1e+15 steps of integrator.dt = 0.001, above limits.max_steps = 100000000
# expect: output.sample_every = 1e+20: is 1e+23 steps of integrator.dt = 0.001, above limits.max_steps = 100000000
# expect: plant.vertebrae = 10000000: must be <= limits.max_links = 10000 (the chain's rigid links)
# expect: plant.nodes = 200000: must be in [8, 100000] (the upper bound is limits.max_nodes)
# Every run is bounded before it starts (docs/input_limits.md): 1e12 s used to run forever, a huge
# sample_every recorded every step, 10^7 links reached gigabytes before the first step.
plant:
  kind: chain
  vertebrae: 10000000
  nodes: 200000
phases:
  - {name: long, duration: 1.0e12}
output: {sample_every: 1.0e+20}
