# expect: colour: unknown key (known: axes, base, combine, metrics, name, random, seed, seed_path, set)
# expect: combine = diagonal: must be one of cross, zip
# expect: random.design = halton: must be one of random, latin_hypercube, sobol
# expect: random.samples = -3: must be an integer from 0 to 10^7
# expect: metrics[1] = speed: unknown metric (status, message, t_end, t_fail, steps, warnings, initial_error, final_error, settling_time, peak_torque, unmodelled, certificate, final.<column>)
# expect: seed = -1: must be an unsigned integer
# expect: axes[1].path = controller.k1: this path is already swept (by an axis or a draw)
colour: blue
combine: diagonal
axes:
  - {path: controller.k1, values: [1, 2]}
  - {path: controller.k1, values: [3, 4]}
random: {samples: -3, design: halton}
metrics: [status, speed]
seed: -1
