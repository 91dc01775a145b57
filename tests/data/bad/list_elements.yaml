# expect: sensors.angle_network.positions[0] = a: must be a number
# expect: sensors.angle_network.positions[2] = b: must be a number
# expect: plant.segments[0] = -0.5: must be > 0
# expect: phases[0].locked[0] = x: must be an integer
# expect: phases[0].locked[1] = 1.5: must be an integer
# A list with several bad elements reports every one.
plant: {segments: [-0.5, 1.0]}
sensors: {angle_network: {positions: [a, 0.5, b]}}
phases:
  - {name: p, locked: [x, 1.5]}
