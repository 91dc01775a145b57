# expect: controller.kind = theorem1: needs sensors.angle_network.enabled = true (law (4.2) reads the network)
# expect: phases[1].controller.kind = theorem2: needs sensors.tip_curvature.enabled = true (law (4.5) reads the tip curvature)
sensors:
  angle_network: {enabled: false}
  tip_curvature: {enabled: false}
controller: {kind: theorem1}
phases:
  - {name: a, duration: 1}
  - {name: b, duration: 1, controller: {kind: theorem2}}
