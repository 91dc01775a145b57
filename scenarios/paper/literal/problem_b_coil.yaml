# PAPER-LITERAL variant of ../problem_b_coil.yaml: the switches exactly as the paper prints them, so a user sees what
# the printed text gives: base omega_s(t, 0) = 0 (3.3) instead of clamped (spec §3.2, erratum E4),
# c_theta = 8.5e2 N/rad as printed (erratum E20: a negative stiffness of 850 N/rad with sigma_C = +1),
# and tau_d from the reduced model's equilibrium (A3.1) instead of EI kappa_d(l) (spec §5.2).
# With these switches the plant is violently unstable (the rigid mode alone grows at 892 1/s, spec §3.1):
# the run is expected to stop as a numerical failure, and its summary.json says so. That is the honest result.
name: problem_b_coil_literal
description: "PAPER-LITERAL switches: Problem B: 3-D coiling, kappa_d(l) = (10, 0.2) rad/m, K1 = diag(25, 15), K2 = diag(8, 4)"
seed: 1
plant:
  kind: distributed
  length: 1.0
  dimension: 3
  base: neumann
  c_sign: 1
  gravity: paper
  theta: {I_rho: 1.0e-3, EI: 0.1, b: 0.06, c: 8.5e2}
  q: {I_rho: 1.0e-3, EI: 0.1, b: 0.06, c: 8.5e2}
  rho_b: 0.8
  g: 10.0
  area: 4.0e-4
  segments: [0.5, 1.0]
  vertebrae: 24
  nodes: 96
  initial: {kind: straight}
integrator: {scheme: sbdf2, dt: 1.0e-3}
sensors:
  angle_network: {enabled: false}
  tip_curvature: {length: 0.0}
controller:
  kind: theorem2
  k1: [25.0, 15.0]
  k2: [8.0, 4.0]
  kappa_tip: [10.0, 0.2]
  tau_desired: reduced
  timing: continuous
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
