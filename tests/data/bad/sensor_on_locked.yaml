# A controlled phase whose sensors all lie on locked segments has no feedback (docs/locking_and_sensing.md).
# expect: phases[0].controller.kind = theorem2: the tip curvature sensor (at s = 1) lies on locked segment 2 (locked = [2]): it reads a rigid part and law (4.5) has no feedback
# expect: phases[1].controller.kind = theorem1: no angle-sensor weight reaches s_b = 0.5, the end of the free interval [0, 0.5] where the tip couple acts (locked = [2]): chi(s_b) = 0 and law (4.2) has no feedback; on locked segments: sensors.angle_network.positions[1] = 1 (segment 2) (add a sensor at s_b or lock fewer segments)
# expect: phases[3].controller.kind = theorem1: every segment is locked (locked = [1, 2]): nothing moves and every sensor lies on a locked segment, so the law has no feedback; use controller.kind = none for this phase
sensors:
  angle_network: {positions: [0.0, 1.0], width: 0.12012}
phases:
  - {name: coil, duration: 1, locked: [2], controller: {kind: theorem2}}
  - {name: net, duration: 1, locked: [2], controller: {kind: theorem1}}
  - {name: fine, duration: 1, locked: [1], controller: {kind: theorem1}}
  - {name: frozen, duration: 1, locked: [1, 2], controller: {kind: theorem1}}
