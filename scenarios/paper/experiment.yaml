# The experiment of Section 6 (Figs. 14-16; spec §8 "Experiment") on the vertebra-chain rig model
# (plant.kind = chain; rig parameters and their reasons in docs/chain_plant.md): 24 vertebrae in two
# segments of 12 with spring joints, antagonistic tendons from a DC motor attached at the tip, one
# pneumatic friction circuit per segment, a thick-film curvature sensor on the upper element of each
# segment read through a Wheatstone bridge and a 16-bit ADC.
#   Step 1: from vertical, law (4.5) with kappa_theta_d = 1.4 rad/m on segment 1's sensor (Fig. 15).
#   Step 2: segment 1 locked by pressure; segment 2 bent to kappa_theta_d = -2.25 rad/m on its sensor (Fig. 16).
# The paper gives no rig numbers, gains or time scales. The controller is designed on the distributed
# model of the same arm (plant.theta: EI of the rig, no C term), runs at 1 kHz on the film readings
# (their rate is a filtered difference, sensors.film.rate_filter), with the theta gains of Problem B.
# Segment 2 is left free during Step 1 (unstated in the paper).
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
    links: 24
    actuator: tendon_motor
integrator: {dt: 1.0e-3}
sensors:
  angle_network: {enabled: false}
  tip_curvature: {enabled: false}
  film: {rate_filter: 0.01}
controller:
  kind: theorem2
  k1: [25.0, 25.0]
  k2: [8.0, 8.0]
  tau_desired: pde
  film_segment: 1
  timing: sampled
  rate_hz: 1000
phases:
  - name: step1
    duration: 4.0
    locked: []
    controller: {film_segment: 1, kappa_tip: [1.4, 0.0]}
  - name: step2
    duration: 4.0
    locked: [1]
    controller: {film_segment: 2, kappa_tip: [-2.25, 0.0]}
output:
  sample_every: 1.0e-3
  snapshots: [0.0, 0.5, 1.0, 2.0, 4.0, 4.5, 5.0, 6.0, 8.0]
