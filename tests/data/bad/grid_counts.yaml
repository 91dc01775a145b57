# expect: plant.nodes = 4: must be in [8, 100000] (the upper bound is limits.max_nodes)
# expect: plant.vertebrae = 0: must be >= 1
plant: {nodes: 4, vertebrae: 0, segments: [0.5, 1.0]}
