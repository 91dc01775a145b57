# Problem B (paper Section 5, Fig. 10 and the phase portrait Fig. 11; spec §8): 3-D coiling around a
# cylinder of radius r = 0.1 m, objective kappa_d(l) = (10, 0.2) rad/m with kappa_d(0) = 0, law (4.5)
# with K1 = diag(25, 15), K2 = diag(8, 4) on the tip curvature sensor (sensing length one vertebra).
# tau_d = EI kappa_d(l), the distributed plant's equilibrium (spec §5.2; (A3.1) holds only for (3.47)).
# The q-channel parameters are not given in the paper: they equal the theta channel's (spec §8).
# The kappa feedback through the tip difference is very stiff (eigenvalues near -3.7e7 1/s at N = 96):
# the law runs as the paper's continuous controller inside the implicit integrator.
name: problem_b_coil
description: "Problem B: 3-D coiling, kappa_d(l) = (10, 0.2) rad/m, K1 = diag(25, 15), K2 = diag(8, 4)"
seed: 1
plant:
  kind: distributed
  length: 1.0
  dimension: 3
  base: clamped
  c_sign: 1
  gravity: paper
  theta: {I_rho: 1.0e-3, EI: 0.1, b: 0.06, c: 8.5e-2}
  q: {I_rho: 1.0e-3, EI: 0.1, b: 0.06, c: 8.5e-2}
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
  tau_desired: pde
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
