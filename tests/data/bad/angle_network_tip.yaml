# The supports are 0.12012 m wide: no cosine bump around 0 or 0.5 reaches s = 1.
# expect: sensors.angle_network.positions = [0, 0.5]: no sensor weight reaches the tip s = l (chi(l) = 0), law (4.2) is undefined
sensors:
  angle_network: {positions: [0.0, 0.5], width: 0.12012}
