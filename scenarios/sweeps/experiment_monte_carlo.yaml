# A Monte Carlo of the Section 6 experiment (scenarios/paper/experiment.yaml) on the vertebra-chain rig model:
# the same gains (K1 = 6, K2 = 0.3) and the same three phases, on 200 rigs drawn around the nominal one
# (docs/chain_plant.md has the nominal values and their reasons). Latin hypercube: each parameter's range is
# covered evenly with few samples. Per task: the status, each phase's final film error and settling time, peak
# torque. `tentacle plot DIR` draws the histograms and the success rate (finished and |final error| below 2 % of
# the phase's initial error).
#   tentacle sweep scenarios/sweeps/experiment_monte_carlo.yaml --out exp-mc --jobs 2 && tentacle plot exp-mc
# 200 tasks of 8250 steps on the chain: about a minute on 2 cores here (0.3 .. 1 s per task, film noise
# costing the most).
name: experiment_monte_carlo
base: ../paper/experiment.yaml
set:
  output.snapshots: []
random:
  samples: 200
  design: latin_hypercube
  draws:
    # the rig's joint springs (EI / d = 36 N m/rad nominal): +-10 % (1 sigma 5 %)
    - {path: plant.chain.joint_stiffness, dist: truncated_normal, mean: 36.0, std: 1.8, low: 32.4, high: 39.6}
    # joint damping, N m s/rad: a factor of about 1.35 either way (1 sigma)
    - {path: plant.chain.joint_damping, dist: lognormal, median: 0.75, sigma: 0.3}
    # brake pad friction while slipping (mu_static stays 0.9, so mu_kinetic <= mu_static always)
    - {path: plant.chain.pneumatic.mu_kinetic, dist: uniform, low: 0.5, high: 0.8}
    # motor constants: torque constant +-5 % (1 sigma), Coulomb and viscous friction at the pulley
    - {path: plant.chain.motor.torque_constant, dist: normal, mean: 0.0302, std: 0.0015}
    - {path: plant.chain.motor.coulomb_friction, dist: uniform, low: 0.02, high: 0.1}
    - {path: plant.chain.motor.viscous_friction, dist: log_uniform, low: 5.0e-4, high: 2.0e-3}
    # film noise on each reading (rad/m; the ADC's own quantisation is always there). Kept small: with
    # noise_std = 1e-3 rad/m or more the chain's implicit step fails to converge in Step 2 (solver_failed at
    # t = 4.45 .. 4.9 s; a uniform 0 .. 0.02 draw failed 181 of 200 runs), and noise makes each run slower
    # (more substeps: 0.4 s at 1e-4, 0.8 .. 1 s at 3e-4 rad/m against 0.27 s without)
    - {path: sensors.film.sampling.noise_std, dist: uniform, low: 0.0, high: 3.0e-4}
seed: 2026
metrics: [status, message, t_fail, initial_error, final_error, settling_time, peak_torque]
