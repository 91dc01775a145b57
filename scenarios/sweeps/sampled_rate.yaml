# Where the paper's gains stop being stable when Theorem 1's law is sampled (Sequence 1, scenarios/paper/seq1.yaml,
# k1 = 20, k2 = 8): the controller rate from 1 kHz to 20 kHz, the law evaluated every 1/rate_hz on the sensor
# readings and held in between (controller.timing: sampled). docs/scenario_schema.md: at 1 kHz the loop
# diverges within milliseconds; from about 4 kHz on it converges like the continuous law.
#   tentacle sweep scenarios/sweeps/sampled_rate.yaml --out rate --jobs 2
# Why `values` and not `logspace`: a sampled period 1/rate_hz must be a whole multiple of integrator.dt, so the
# rates are 100 kHz / n (dt = 10 us), n = 100, 80, 64, 50, 40, 32, 25, 20, 16, 10, 8, 5: nearly log-spaced
# (a ratio of about 1.25). 12 tasks of 400 000 steps (the whole 4 s of Sequence 1): about 10 s in all.
name: sampled_rate
base: ../paper/seq1.yaml
set:
  output.snapshots: []
  output.sample_every: 1.0e-3
  integrator.dt: 1.0e-5
  controller.timing: sampled
axes:
  - {path: controller.rate_hz, values: [1000, 1250, 1562.5, 2000, 2500, 3125, 4000, 5000, 6250, 10000, 12500, 20000]}
metrics: [status, t_fail, final_error, settling_time, peak_torque, certificate, warnings]
