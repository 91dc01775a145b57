# PAPER-LITERAL variant of ../seq1.yaml: the switches exactly as the paper prints them, so a user sees what
# the printed text gives: base omega_s(t, 0) = 0 (3.3) instead of clamped (spec §3.2, erratum E4),
# c_theta = 8.5e2 N/rad as printed (erratum E20: a negative stiffness of 850 N/rad with sigma_C = +1),
# and the literal desired state omega^d = omega^lit with tau_d = EI kappa_d (spec §6.1).
# With these switches the plant is violently unstable (the rigid mode alone grows at 892 1/s, spec §3.1):
# the run is expected to stop as a numerical failure, and its summary.json says so. That is the honest result.
name: seq1_literal
description: "PAPER-LITERAL switches: Problem A, Sequence 1: both segments bend towards kappa = -pi/14 per vertebra (-5.3856 rad/m)"
seed: 1
plant:
  kind: distributed
  length: 1.0
  dimension: 2
  base: neumann            # spec §3.2 (the paper prints neumann: see literal/)
  c_sign: 1                # spec §3.1: the paper's +C omega
  gravity: paper
  theta: {I_rho: 1.0e-3, EI: 0.1, b: 0.06, c: 8.5e2}   # c printed as 8.5e2: erratum E20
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
  desired: literal
  timing: continuous
  target:                 # theta_i^d = pi/2 - i pi/14 at s_i = i/24, i.e. kappa = -(pi/14)/(1/24) = -12 pi/7
    kind: constant_curvature
    kappa: [-5.385587406153931, 0.0]
phases:
  - name: sequence1
    duration: 4.0
    locked: []
output:
  sample_every: 1.0e-3
  snapshots: [0.0, 0.1, 0.25, 0.5, 1.0, 2.0, 4.0]
