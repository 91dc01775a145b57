# expect: plant.chain.integrator.max_substep = 1e-12: splits each step of integrator.dt = 0.001 into 1000000000 substeps: 4000000000000 in all, above limits.max_steps = 100000000
# The chain substeps count as steps: a tiny max_substep would run for days.
plant: {kind: chain, chain: {integrator: {max_substep: 1.0e-12}}}
sensors: {angle_network: {enabled: false}}
controller: {kind: none}
