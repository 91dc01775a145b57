plant:
  kind: chain
  dimension: 3
  gravity: off
world:
  objects:
    - {kind: sphere, point: [0.5, 0, 0.5], radius: 0}
    - {kind: cylinder, point: [0.5, 0, 0.5], axis: [0, 0, 0], radius: -0.1}
    - {kind: plane, point: [0, 0, -1], normal: [0, 0], friction: -0.2}
    - {kind: plane, name: Table, point: [0, 0, -1]}
    - {kind: cube}
  contact: {max_iterations: 0, drift_rate: 2, arm_radius: [0.01]}
phases:
  - {name: a, duration: 1.0}
output: {snapshots: []}
