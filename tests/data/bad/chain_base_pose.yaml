# expect: plant.chain.base_position = [0, 0, 1]: was removed: use plant.base_pose.position
# expect: plant.chain.base_rotation = [0, 1, 0]: was removed: use plant.base_pose.rotation
# expect: plant.base_pose.rotation: 2-D chains move in the XZ plane: the rotation must keep the Y axis
# expect: phases[0].pressure[1] = 8e+05: must be <= plant.chain.pneumatic.max_pressure = 7e+05 (the supply pressure, Pa)
plant:
  kind: chain
  base_pose: {rotation: [0.3, 0, 0]}
  chain: {base_position: [0, 0, 1], base_rotation: [0, 1, 0]}
phases:
  - {name: a, duration: 1.0, pressure: [0, 8e5]}
output: {snapshots: []}
