plant: {kind: distributed}
world:
  objects:
    - {kind: cylinder, name: drum, point: [-0.1, 0, 0.2], axis: [0, 1, 0], radius: 0.07}
    - {kind: cylinder, name: drawn, point: [-0.1, 0, 0.2], axis: [0, 1, 0], radius: 0.07, contact: false}
phases:
  - {name: a, duration: 1.0}
output: {snapshots: []}
