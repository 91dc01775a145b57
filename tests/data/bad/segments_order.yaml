# expect: plant.segments[0] = 0: must be > 0
# expect: plant.segments = [0, 0.5, 0.25, 1]: must be strictly increasing
plant: {segments: [0.0, 0.5, 0.25, 1.0]}
