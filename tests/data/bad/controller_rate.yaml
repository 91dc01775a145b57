# expect: controller.rate_hz = 300: the control period 1/rate_hz = 0.0033333333333333335 s must be a positive integer multiple of integrator.dt = 0.001
controller: {kind: theorem1, timing: sampled, rate_hz: 300}
