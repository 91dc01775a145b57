"""Figures of one tentacle run directory, made from its files alone (spec §8, the paper's Figs 6-11, 14-16).

Modules:
  rundir      reads and checks RUN_DIR (timeseries.csv, shapes.csv, summary.json, resolved.yaml)
  style       matplotlib set-up (Agg, deterministic output), titles, phase marks, saving + manifest
  arm         arm snapshots (Figs 6, 7, 10; Fig 14 for chain runs)
  series      time series: errors (Fig 8), phase portraits (Figs 9, 11), sensors (Figs 15-16), torque

The command line is python/tentacle_plot.py (`tentacle plot RUN_DIR`).
"""
