# expect: sensors.angle_network.positions = []: must list at least one sensor position
sensors:
  angle_network: {positions: []}
