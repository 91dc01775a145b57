# expect: loads[0].force = [0, 1]: must have 3 components (x, y, z), world frame
# expect: loads[1].s = 2: must be in [0, 1] (plant.length), or < 0 for the tip
# expect: loads[2].s_end = 0.2: must be > loads[2].s_begin = 0.5
# expect: loads[3].kind = line: must be one of point, distributed
# expect: plant.base_pose.rotation = [0, 1.5, 0]: a rotated base needs plant.gravity = physical or off (the paper's h is not a weight with a direction)
plant:
  gravity: paper
  base_pose: {rotation: [0, 1.5, 0]}
loads:
  - {kind: point, force: [0, 1]}
  - {kind: point, s: 2, force: [0, 0, -1]}
  - {kind: distributed, s_begin: 0.5, s_end: 0.2, force: [0, 0, -1]}
  - {kind: line, force: [0, 0, -1]}
phases:
  - {name: a, duration: 1.0}
output: {snapshots: []}
