# The gain map of Sequence 1 (Problem A, scenarios/paper/seq1.yaml; docs/sweeps.md): Theorem 1's gains k1 x k2
# over the plane, each run to the end of the 4 s phase. Per grid point: the status, the 2 % settling time, the
# final error and peak torque, the printed and the corrected certificates of check-gains (at M = 10, the
# scenario's controller.M) and the empirical size of the unmodelled term along the trajectory.
#   tentacle sweep scenarios/sweeps/seq1_gain_map.yaml --out seq1-map --jobs 2 && tentacle plot seq1-map
# 31 x 21 = 651 tasks of 4000 steps each: about 12 s on 2 cores here (a few ms per task; the certificate's alpha
# grid costs about as much as the run). Raise the counts for a finer map: the time grows with their product.
name: seq1_gain_map
base: ../paper/seq1.yaml
set:
  output.snapshots: []          # no shapes: a sweep keeps only its metrics
axes:
  - {path: controller.k1, linspace: [0, 60, 31]}     # N/rad, both channels (a 2-D arm uses theta's)
  - {path: controller.k2, logspace: [-0.5, 2, 21]}   # N s/rad, 0.32 .. 100
combine: cross
metrics: [status, t_fail, initial_error, final_error, settling_time, peak_torque, certificate, unmodelled]
