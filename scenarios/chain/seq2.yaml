# Model mismatch (issue 4): ../paper/seq2.yaml with its controller designed on the distributed model (3.1)-(3.3)
# exactly as there, acting on the vertebra chain instead: 24 rigid vertebrae with the same bending stiffness,
# their real mass and rotational inertia (the PDE has only I_rho = 1e-3 kg m), the PDE's damping b as drag,
# no C term (the chain has no "+C omega" negative stiffness), the boundary torque as an ideal tip couple, and a
# sampled controller. Gravity is off in both (the paper's h is negligible; physical gravity would buckle EI = 0.1).
name: seq2_chain
description: "On the vertebra chain (model mismatch): Problem A, Sequence 2: Sequence 1, then segment 1 locked and segment 2 bent to +pi/14 per vertebra"
seed: 1
plant:
  kind: chain
  length: 1.0
  dimension: 2
  base: clamped            # spec §3.2 (the paper prints neumann: see literal/)
  c_sign: 1                # spec §3.1: the paper's +C omega
  gravity: off             # the chain is the paper's arm (EI = 0.1): it could not stand under physical gravity
  theta: {I_rho: 1.0e-3, EI: 0.1, b: 0.06, c: 8.5e-2}   # c printed as 8.5e2: erratum E20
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
  angle_network: {positions: [0.0, 0.5, 1.0], width: 0.12012, reading: integral}
  tip_curvature: {length: 0.0}
controller:
  kind: theorem1
  k1: [20.0, 20.0]
  k2: [8.0, 8.0]
  desired: wsv_equilibrium
  timing: sampled          # the chain runs a digital controller: 10 kHz, zero-order hold
  rate_hz: 10000
  target:                 # theta_i^d = pi/2 - i pi/14 at s_i = i/24, i.e. kappa = -(pi/14)/(1/24) = -12 pi/7
    kind: constant_curvature
    kappa: [-5.385587406153931, 0.0]
phases:
  - name: sequence1
    duration: 4.0
    locked: []
  - name: sequence2
    duration: 4.0
    locked: [1]
    controller:
      target: {kind: constant_curvature, kappa: [5.385587406153931, 0.0], relative: true}
output:
  sample_every: 1.0e-3
  snapshots: [0.0, 0.25, 0.5, 1.0, 2.0, 4.0, 4.1, 4.25, 4.5, 5.0, 6.0, 8.0]
