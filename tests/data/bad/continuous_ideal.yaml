# expect: controller.timing = continuous: needs an ideal sensor, but sensors.angle_network.sampling.noise_std = 0.01 (must be 0; use timing sampled)
# expect: controller.timing = continuous: needs an ideal sensor, but sensors.angle_network.sampling.delay = 0.002 (must be 0; use timing sampled)
# expect: controller.timing = continuous: needs torque_limit = 0 and torque_rate_limit = 0 (torque limits need timing sampled)
sensors:
  angle_network:
    sampling: {noise_std: 0.01, delay: 0.002}
controller: {kind: theorem1, timing: continuous, torque_limit: 1.0}
