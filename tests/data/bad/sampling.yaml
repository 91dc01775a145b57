# expect: sensors.angle_network.sampling.rate_hz = 3000: the sample period 1/rate_hz = 0.0003333333333333333 s must be a positive integer multiple of integrator.dt = 0.001
# expect: sensors.angle_network.sampling.delay = 5e-04: must be an integer multiple of integrator.dt = 0.001
# expect: sensors.angle_network.sampling.noise_std = -1: must be >= 0
# expect: sensors.tip_curvature.sampling.rate_hz = -5: must be >= 0
# expect: sensors.tip_curvature.sampling.rate_noise_std = -0.1: must be >= 0
# expect: sensors.tip_curvature.sampling.quantization = -0.01: must be >= 0
sensors:
  angle_network:
    sampling: {rate_hz: 3000, delay: 0.0005, noise_std: -1}
  tip_curvature:
    sampling: {rate_hz: -5, rate_noise_std: -0.1, quantization: -0.01}
