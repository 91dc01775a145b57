# Problem A, Sequence 2 (paper Section 5, Fig. 7 and the phase portrait Fig. 9; spec §8).
# Phase 1 is Sequence 1. Phase 2 locks segment 1 at its final state and bends segment 2 towards the
# relative target theta_i^d = theta_12 + (i - 12) pi/14 (kappa = +pi/14 per vertebra = +5.3856 rad/m on
# [0.5, 1]): the printed absolute angles i pi/14 jump from the locked -5 pi/14 to 13 pi/14 (erratum E23).
# The weighted state of phase 2 uses the active domain [0.5, 1]: sensors 0.5 and 1.0 as two half-bumps.
name: seq2
description: "Problem A, Sequence 2: Sequence 1, then segment 1 locked and segment 2 bent to +pi/14 per vertebra"
seed: 1
plant:
  kind: distributed
  length: 1.0
  dimension: 2
  base: clamped            # spec §3.2 (the paper prints neumann: see literal/)
  c_sign: 1                # spec §3.1: the paper's +C omega
  gravity: paper
  theta: {I_rho: 1.0e-3, EI: 0.1, b: 0.06, c: 8.5e-2}   # c printed as 8.5e2: erratum E20
  rho_b: 0.8
  g: 10.0
  area: 4.0e-4
  segments: [0.5, 1.0]
  vertebrae: 24
  nodes: 96
  initial: {kind: straight}
integrator: {scheme: sbdf2, dt: 1.0e-3}
sensors:
  angle_network: {positions: [0.0, 0.5, 1.0], width: 0.12012, reading: integral}
  tip_curvature: {length: 0.0}
controller:
  kind: theorem1
  k1: [20.0, 20.0]
  k2: [8.0, 8.0]
  desired: wsv_equilibrium
  timing: continuous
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
