# expect: plant.segments = []: must list the segment ends s_1 < ... < s_K = plant.length
plant: {segments: []}
