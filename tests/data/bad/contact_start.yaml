# expect: world.objects[0] = -0.11: the arm starts inside the object (vertebra 11 penetrates by 0.11 m): move the object or plant.initial
# expect: world.objects[1] = -0.04: overlaps the arm's base (gap of the clamp point -0.04 m, the arm radius included): move the object or the base
plant:
  kind: chain
  dimension: 3
  gravity: off
world:
  objects:
    - {kind: sphere, name: ball, point: [0.02, 0, 0.5], radius: 0.1}
    - {kind: plane, name: floor, point: [0, 0, 0.01], normal: [0, 0, 1]}
    - {kind: cylinder, name: post, point: [0.13, 0, 0.5], axis: [0, 0, 1], radius: 0.1, length: 0.4}
phases:
  - {name: a, duration: 1.0}
output: {snapshots: []}
