# One wrong type per kind of value.
# expect: seed = -3: must be an unsigned integer
# expect: plant.dimension = 2.5: must be an integer
# expect: plant.theta = 5: must be a map
# expect: plant.segments = 1.0: must be a list of numbers
# expect: plant.initial.theta[1] = x: must be a number
# expect: sensors.angle_network.enabled = maybe: must be true or false
# expect: controller.k1 = [1, 2, 3]: must be a number or a 2-list [theta, q]
# expect: name = {a: 1}: must be a string
name: {a: 1}
seed: -3
plant:
  dimension: 2.5
  theta: 5
  segments: 1.0
  initial: {theta: [1, x]}
sensors:
  angle_network: {enabled: maybe}
controller:
  k1: [1, 2, 3]

