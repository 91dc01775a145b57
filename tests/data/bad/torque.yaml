# expect: phases[0].torque.end = 0.5: must be > phases[0].torque.start = 1
# expect: phases[1].torque.at = -1: must be >= 0
phases:
  - {name: ramp, torque: {kind: ramp, start: 1.0, end: 0.5, to: [0.3, 0]}}
  - {name: step, torque: {kind: step, at: -1, after: 0.2}}
