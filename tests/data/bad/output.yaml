# expect: output.sample_every = 0.0015: must be a positive integer multiple of integrator.dt = 0.001
# expect: output.snapshot_every = -1: must be >= 0
# expect: output.snapshots[1] = 5: must be in [0, 4] (the total duration of the phases, s)
# expect: output.snapshots[2] = -0.5: must be in [0, 4] (the total duration of the phases, s)
output: {sample_every: 0.0015, snapshot_every: -1, snapshots: [0, 5, -0.5]}
