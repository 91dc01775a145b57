"""Figures of one tentacle run directory, made from its files alone (spec §8, the paper's Figs 6-11, 14-16).

Modules:
  rundir      reads and checks RUN_DIR (timeseries.csv, shapes.csv, summary.json, resolved.yaml)
  style       matplotlib set-up (Agg, deterministic output), titles, phase marks, saving + manifest
  arm         arm snapshots (Figs 6, 7, 10; Fig 14 for chain runs)
  series      time series: errors (Fig 8), phase portraits (Figs 9, 11), sensors (Figs 15-16), torque
  sweepdir    reads and checks a sweep directory (manifest.json, results.csv, sweep.yaml, base.yaml)
  sweep       sweep figures: the k1 x k2 gain map with the certificate regions, Monte Carlo histograms and
              success rates, the unmodelled term against M (make_sweep_figures)

The command line is python/tentacle_plot.py (`tentacle plot RUN_DIR`).
"""

import os as _os


def make_figures(run_dir, out=None, formats=("png", "svg"), max_snapshots=12):
    """Makes every figure of a run directory, as ``tentacle plot RUN_DIR`` does, and returns its manifest (the
    dict written as FIGDIR/manifest.json: each figure with its title and axis labels, the figures skipped and
    why, the run's warnings).

    run_dir        a run directory (``tentacle.run(spec, out=...)`` or ``tentacle run --out``), or a
                   tentacle.RunResult that has one
    out            the figure directory (default RUN_DIR/figures)
    formats        any of "png", "svg", "pdf"
    max_snapshots  at most this many snapshots per arm figure, evenly spread (first and last kept)

    Raises ValueError for a bad format or max_snapshots, tentacle.plot.rundir.RunDirError for a missing or
    invalid run directory.
    """
    from . import arm, series, style
    from .rundir import load_run

    run_dir = getattr(run_dir, "out", run_dir)
    if run_dir is None:
        raise ValueError("make_figures: expected a run directory, got a result run in memory (run it with out=...)")
    run_dir = _os.fspath(run_dir)
    fmts = list(dict.fromkeys(f.strip().lower() for f in formats))
    bad = [f for f in fmts if f not in style.FORMATS]
    if not fmts or bad:
        raise ValueError(f"formats = {list(formats)}: each entry must be one of {', '.join(style.FORMATS)}")
    if max_snapshots < 1:
        raise ValueError(f"max_snapshots = {max_snapshots}: must be >= 1")
    run = load_run(run_dir)
    outdir = out or _os.path.join(run_dir, "figures")
    _os.makedirs(outdir, exist_ok=True)
    style.configure()
    writer = style.FigureWriter(outdir, fmts)
    arm.plot_arm(run, writer, max_snapshots)
    series.plot_all(run, writer)
    writer.write_manifest(run)
    return {"scenario": run.name, "status": run.status, "figures": writer.figures, "skipped": writer.skipped,
            "warnings": run.warnings, "out": outdir}
