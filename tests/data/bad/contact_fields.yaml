# expect: world.objects[4].kind = cube: must be one of plane, sphere, cylinder
# expect: world.objects[0].radius = 0: must be > 0
# expect: world.objects[1].axis = [0, 0, 0]: must not be the zero vector
# expect: world.objects[1].radius = -0.1: must be > 0
# expect: world.objects[2].normal = [0, 0]: must have 3 components (x, y, z)
# expect: world.objects[2].friction = -0.2: must be >= 0
# expect: world.objects[3].name = Table: must use only a-z, 0-9 and _ (it names output columns)
# expect: world.contact.max_iterations = 0: must be >= 1
# expect: world.contact.drift_rate = 2: must be in [0, 1]
# expect: world.contact.arm_radius = [0.01]: must be empty or have one value per segment (2)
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
