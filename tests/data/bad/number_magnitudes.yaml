# expect: sensors.angle_network.width = 1e-300: must be 0 or of magnitude in [1e-30, 1e+30] (beyond, the model's products of such numbers overflow or underflow)
# expect: integrator.dt = 1e-300: must be 0 or of magnitude in [1e-30, 1e+30] (beyond, the model's products of such numbers overflow or underflow)
# expect: plant.chain.gravity_direction[0] = 1e+200: must be 0 or of magnitude in [1e-30, 1e+30] (beyond, the model's products of such numbers overflow or underflow)
# Numbers whose products over- or underflow: a width of 1e-300 gave Lambda = inf (run refused naming
# `Lambda`), a gravity direction of [1e200, 0, 0] normalised to zero (no gravity, silently).
plant: {chain: {gravity_direction: [1.0e+200, 0, 0]}}
integrator: {dt: 1.0e-300}
sensors: {angle_network: {width: 1.0e-300}}
