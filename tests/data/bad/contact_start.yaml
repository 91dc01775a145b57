plant:
  kind: chain
  dimension: 3
  gravity: off
world:
  objects:
    - {kind: sphere, name: ball, point: [0.02, 0, 0.5], radius: 0.1}
    - {kind: plane, name: floor, point: [0, 0, 0.01], normal: [0, 0, 1]}
    - {kind: cylinder, name: post, point: [0.13, 0, 0], axis: [0, 0, 1], radius: 0.1, length: 0.5}
phases:
  - {name: a, duration: 1.0}
output: {snapshots: []}
