# Grasp (issue 13): Problem B's coil (../paper/problem_b_coil.yaml, on the chain as ../chain/problem_b_coil.yaml) with the
# cylinder present and simulated: a rigid drum, axis along world Y through (-0.1, 0, 0.2), radius 0.07 m, friction 0.5;
# the arm's contact radius is 0.02 m, so the arm's axis can come within 0.09 m of the drum's axis. The straight arm
# starts 1 cm clear of it; the controller coils the arm towards kappa_d(l) = (10, 0.2) rad/m (a free coil of radius
# 0.1 m around (-0.1, 0, 0)), the drum stops it: where the arm lands (contact_drum_length, the vertebrae in
# summary.json's contact block) and how hard it holds (contact_drum_force, per vertebra contact_drum_fn<v>, _ft<v>).
# Contact: unilateral, Coulomb friction, velocity level (docs/contact.md).
name: grasp_coil_cylinder
description: "Grasp: Problem B's coil on the vertebra chain around a simulated drum: 3-D coiling, kappa_d(l) = (10, 0.2) rad/m, K1 = diag(25, 15), K2 = diag(8, 4)"
seed: 1
plant:
  kind: chain
  length: 1.0
  dimension: 3
  base: clamped
  c_sign: 1
  gravity: off             # the chain is the paper's arm (EI = 0.1): it could not stand under physical gravity
  theta: {I_rho: 1.0e-3, EI: 0.1, b: 0.06, c: 8.5e-2}
  q: {I_rho: 1.0e-3, EI: 0.1, b: 0.06, c: 8.5e-2}
  rho_b: 0.8
  g: 10.0
  area: 4.0e-4
  segments: [0.5, 1.0]
  vertebrae: 24
  nodes: 96
  initial: {kind: straight}
  chain:                   # the Section 5 arm as rigid vertebrae (plant.vertebrae of them, mass plant.rho_b):
    joint_springs: continuum  # same EI as a discretised continuum, the PDE's b as drag, the boundary torque
    EI: 0.1                # as an ideal tip couple
    GJ: 0.1
    drag: 0.06
    joint_damping: 0.0
    actuator: tip_couple
integrator: {dt: 1.0e-4}
sensors:
  angle_network: {enabled: false}
  tip_curvature: {length: 0.0}
controller:
  kind: theorem2
  k1: [25.0, 15.0]
  k2: [8.0, 4.0]
  kappa_tip: [10.0, 0.2]
  tau_desired: pde
  timing: sampled          # the chain runs a digital controller: 10 kHz, zero-order hold
  rate_hz: 10000
  M: 10.0
phases:
  - name: coil
    duration: 2.0
    locked: []
output:
  sample_every: 1.0e-3
  snapshots: [0.0, 0.1, 0.2, 0.4, 0.8, 1.5, 2.0]
world:
  cylinder: {radius: 0.1}   # the coil radius the figures draw (the target coil), m
  objects:
    - {kind: cylinder, name: drum, point: [-0.1, 0.0, 0.2], axis: [0.0, 1.0, 0.0], radius: 0.07, length: 0.0, friction: 0.5}
  contact: {max_iterations: 100, tolerance: 1.0e-8, drift_rate: 0.2, margin: 0.01, arm_radius: [0.02, 0.02]}
