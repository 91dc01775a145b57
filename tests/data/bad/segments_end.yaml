# expect: plant.segments = [0.5, 0.75]: the last segment end must equal plant.length = 1
plant: {segments: [0.5, 0.75]}
