# 0.33 * 96 / 1 = 31.68: the segment end falls between grid nodes.
# expect: plant.segments[0] = 0.33: must lie on a grid node (s * nodes / length = 31.68 is not an integer)
plant: {segments: [0.33, 1.0], nodes: 96}
