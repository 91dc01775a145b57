# The experiment of Section 6 (Figs. 14-16; spec §8 "Experiment") on the vertebra-chain rig model
# (plant.kind = chain; rig parameters and their reasons in docs/chain_plant.md): 24 vertebrae in two
# segments of 12 with spring joints, antagonistic tendons from a DC motor attached at the tip, one
# pneumatic friction circuit per segment, a thick-film curvature sensor on the upper element of each
# segment read through a Wheatstone bridge and a 16-bit ADC.
#   Step 1: from vertical, law (4.5) with kappa_theta_d = 1.4 rad/m on segment 1's sensor (Fig. 15).
#   Step 2: segment 1 locked by pressure; segment 2 bent to kappa_theta_d = -2.25 rad/m on its sensor (Fig. 16).
#   Between them, 0.25 s with both segments locked and Step 1's last command held (torque kind hold): the
#   pressure needs time to build.
# The paper gives no rig numbers, gains or time scales. The controller is designed on the distributed
# model of the same arm (plant.theta: the rig's EI, physical gravity, no C term): tau_d is the torque under
# which that model's static shape gives the film the target reading (tau_desired: equilibrium; with gravity
# and a sensor at mid-arm, EI kappa_d is not the equilibrium). It runs at 1 kHz on the film readings (their
# rate is a filtered difference, sensors.film.rate_filter). Gains K1 = 6 N m^2 (4 EI), K2 = 0.3 N m^2 s:
# spec §8 suggests Problem B's theta gains (25, 8), which were chosen for EI = 0.1; on this rig (EI = 1.5,
# a 3 A motor) they drive a current-saturated limit cycle (measured: film 1 still 1.25 rad/m off at 4 s).
# Segment 2 is locked during Step 1 (the paper does not say): left free, it swings and the film-1 loop,
# which sees it only through the segment below, does not settle within 4 s (measured error 0.5 rad/m).
name: experiment
description: "Section 6 experiment: film sensor 1 to 1.4 rad/m, then segment 1 locked and sensor 2 to -2.25 rad/m"
seed: 1
plant:
  kind: chain
  length: 1.0
  dimension: 2
  base: clamped
  c_sign: 1
  gravity: physical
  theta: {I_rho: 1.0e-3, EI: 1.5, b: 0.0, c: 0.0}   # the design model: the rig's stiffness, no C term
  rho_b: 0.8
  g: 9.81
  segments: [0.5, 1.0]
  vertebrae: 24
  nodes: 96
  chain:
    joint_springs: given   # the rig's own joint springs (every joint, the clamp joint included):
    joint_stiffness: 36.0  # EI / d = 1.5 N m^2 / (1/24 m) (docs/chain_plant.md, "Joint springs")
    actuator: tendon_motor
integrator: {dt: 1.0e-3}
sensors:
  angle_network: {enabled: false}
  tip_curvature: {enabled: false}
  film: {rate_filter: 0.01}
controller:
  kind: theorem2
  k1: [6.0, 6.0]
  k2: [0.3, 0.3]
  tau_desired: equilibrium
  film_segment: 1
  timing: sampled
  rate_hz: 1000
phases:
  - name: step1
    duration: 4.0
    locked: [2]
    controller: {film_segment: 1, kappa_tip: [1.4, 0.0]}
  - name: lock             # segment 1 locks (pressure lag 0.05 s) under the last command, before Step 2 moves
    duration: 0.25
    locked: [1, 2]
    controller: {kind: none}
    torque: {kind: hold}   # Step 1's last command, held while the pressure builds
  - name: step2
    duration: 4.0
    locked: [1]
    controller: {film_segment: 2, kappa_tip: [-2.25, 0.0]}
output:
  sample_every: 1.0e-3
  snapshots: [0.0, 0.5, 1.0, 2.0, 4.0, 4.25, 4.5, 5.0, 6.0, 8.25]
