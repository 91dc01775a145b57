# Model mismatch (issue 4): ../paper/problem_b_coil.yaml with its controller designed on the distributed model (3.1)-(3.3)
# exactly as there, acting on the vertebra chain instead: 24 rigid vertebrae with the same bending stiffness,
# their real mass and rotational inertia (the PDE has only I_rho = 1e-3 kg m), the PDE's damping b as drag,
# no C term (the chain has no "+C omega" negative stiffness), the boundary torque as an ideal tip couple, and a
# sampled controller. Gravity is off in both (the paper's h is negligible; physical gravity would buckle EI = 0.1).
name: problem_b_coil_chain
description: "On the vertebra chain (model mismatch): Problem B: 3-D coiling, kappa_d(l) = (10, 0.2) rad/m, K1 = diag(25, 15), K2 = diag(8, 4)"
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
    duration: 4.0
    locked: []
output:
  sample_every: 1.0e-3
  snapshots: [0.0, 0.05, 0.1, 0.2, 0.4, 0.8, 1.5, 4.0]
world:
  cylinder: {radius: 0.1}   # figures only: the cylinder the coil wraps around, m
