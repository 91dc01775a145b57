# The classical cantilever on the vertebra chain (docs/loads.md): clamped horizontally (plant.base_pose),
# no weight, a vertical end load P = 1.5 N, so P l^2 / EI = 1 with EI = 1.5 N m^2. The elastica's tip is at
# x = 0.94358 l, z = -0.30172 l (Bisshopp & Drucker 1945); continuum springs put the chain's tip within
# 0.01 % of it at N = 100 (tests/chain/chain_loads_test.cpp). No controller: the arm settles under its load.
name: cantilever_loads_chain
description: "Chain cantilever, horizontal clamp, end load P l^2 / EI = 1 (elastica tip 0.94358, -0.30172)"
plant:
  kind: chain
  gravity: off
  vertebrae: 100
  segments: [0.5, 1.0]
  base_pose: {position: [0, 0, 0], rotation: [0, 1.5707963267948966, 0]}   # base +Z along world +X
  chain:
    joint_springs: continuum
    EI: 1.5
    actuator: tip_couple
    joint_damping: 1.0
    integrator: {theta: 1.0, max_substep: 0.01}
loads:
  - {kind: point, force: [0, 0, -1.5]}   # s absent: at the tip, world frame, N
integrator: {dt: 1.0e-2}
sensors:
  angle_network: {enabled: false}
  tip_curvature: {enabled: false}
controller: {kind: none, rate_hz: 100}   # rate_hz: validated even without a law (issue 7 §3, not this change)
phases:
  - {name: settle, duration: 120.0}   # the slowest (overdamped) mode needs ~100 s to settle to 1e-6
output: {sample_every: 0.1, snapshots: [0, 120]}
