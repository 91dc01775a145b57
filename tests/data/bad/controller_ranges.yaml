# expect: controller.k1[0] = -1: must be >= 0
# expect: controller.k2[0] = -3: must be >= 0
# expect: controller.k2[1] = -3: must be >= 0
# expect: controller.rate_hz = 0: must be > 0
# expect: controller.torque_limit = -1: must be >= 0
# expect: controller.torque_rate_limit = -2: must be >= 0
# expect: controller.M = -10: must be >= 0
controller: {kind: theorem1, k1: [-1, 20], k2: -3, rate_hz: 0, torque_limit: -1, torque_rate_limit: -2, M: -10}
