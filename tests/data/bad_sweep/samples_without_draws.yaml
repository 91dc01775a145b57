# expect: random.samples = 5: needs random.draws (what to draw)
axes: [{path: controller.k1, values: [1, 2]}]
random: {samples: 5}
