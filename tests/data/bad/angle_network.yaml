# expect: sensors.angle_network.positions[2] = 1.2: must be in [0, 1] (plant.length)
# expect: sensors.angle_network.positions = [0.5, 0.2, 1.2]: must be strictly increasing
# expect: sensors.angle_network.width = 0: must be > 0
sensors:
  angle_network: {positions: [0.5, 0.2, 1.2], width: 0}
