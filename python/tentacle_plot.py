#!/usr/bin/env python3
"""Makes every figure of one tentacle run from its run directory alone (no re-run), or of one sweep from its
sweep directory.

    /usr/bin/python3 build/python/tentacle_plot.py RUN_DIR [--format png,svg] [--out FIGDIR] [--max-snapshots N]
    /usr/bin/python3 build/python/tentacle_plot.py SWEEP_DIR [--format png,svg] [--out FIGDIR] [--tolerance T]

A sweep directory (`tentacle sweep --out DIR`: manifest.json and results.csv, no summary.json) gets the sweep
figures of tentacle/plot/sweep.py (the k1 x k2 gain map, Monte Carlo histograms and success rates, the
unmodelled term against M; docs/sweeps.md#figures); --tolerance is the Monte Carlo success band as a fraction of
each run's initial error (default 0.02).

Writes FIGDIR/<figure>.<format> (default FIGDIR = RUN_DIR/figures) and FIGDIR/manifest.json, which lists each
figure with its title and axis labels, every figure skipped with the reason (its columns are absent), and the
warnings. The figures are the package tentacle.plot (python/tentacle/plot/): the run-directory contract is in
tentacle/plot/rundir.py, the figures in tentacle/plot/arm.py and tentacle/plot/series.py.

Exit codes: 0 figures written; 2 bad command line or missing/invalid run directory (message on stderr);
3 matplotlib/numpy or the package tentacle missing. Needs Debian's python3-matplotlib and python3-numpy
(scripts/install-deps.sh) and the built package tentacle (importing tentacle.plot imports tentacle and its
extension): the build tree's copy of this script, build/python/tentacle_plot.py, imports the package beside it;
the installed one (PREFIX/share/tentacle/) the package installed by scripts/setup.sh.
When the interpreter running this script lacks them (e.g. a pyenv python3 earlier on PATH), the script re-runs
itself once with the system interpreter /usr/bin/python3.
"""

import argparse
import glob
import os
import sys

_SYSTEM_PYTHON = "/usr/bin/python3"
_REEXEC_FLAG = "TENTACLE_PLOT_REEXEC"


def _import_or_reexec():
    try:
        import matplotlib  # noqa: F401
        import numpy  # noqa: F401
        return
    except ImportError as e:
        missing = e.name
    here = os.path.realpath(sys.executable or "")
    if (not os.environ.get(_REEXEC_FLAG) and os.path.exists(_SYSTEM_PYTHON)
            and os.path.realpath(_SYSTEM_PYTHON) != here):
        os.environ[_REEXEC_FLAG] = "1"
        os.execv(_SYSTEM_PYTHON, [_SYSTEM_PYTHON, os.path.abspath(__file__)] + sys.argv[1:])
    sys.stderr.write(f"tentacle_plot: python module {missing} is missing; install Debian's python3-matplotlib "
                     "and python3-numpy (scripts/install-deps.sh)\n")
    sys.exit(3)


def _import_package():
    """tentacle.plot: beside this script when a built package is there (the build tree's copy), else from the
    path (the installed package). The source tree's python/tentacle/ has no extension: never import that one."""
    here = os.path.realpath(os.path.dirname(os.path.abspath(__file__)))
    built = bool(glob.glob(os.path.join(here, "tentacle", "_tentacle*.so")))  # the extension, not its .pyi
    sys.path[:] = [p for p in sys.path if os.path.realpath(p or os.curdir) != here]
    if built:
        sys.path.insert(0, here)
    try:
        import tentacle.plot  # noqa: F401
    except ImportError as e:
        sys.stderr.write(f"tentacle_plot: the package tentacle cannot be imported ({e}); build it (cmake --build "
                         "build) and run build/python/tentacle_plot.py, or install it (scripts/setup.sh)\n")
        sys.exit(3)


def _parse(argv):
    p = argparse.ArgumentParser(prog="tentacle_plot", description=__doc__.split("\n\n")[0])
    p.add_argument("run_dir", metavar="RUN_DIR", help="run directory (or sweep directory) written by the tentacle CLI")
    p.add_argument("--format", default="png,svg", help="comma-separated list of png, svg, pdf (default png,svg)")
    p.add_argument("--out", metavar="FIGDIR", help="output directory (default RUN_DIR/figures)")
    p.add_argument("--max-snapshots", type=int, default=12, metavar="N",
                   help="at most N snapshots per arm figure, evenly spread, first and last kept (default 12)")
    p.add_argument("--tolerance", type=float, default=0.02, metavar="T",
                   help="sweeps: success when |final error| < T |initial error| (default 0.02)")
    args = p.parse_args(argv)
    from tentacle.plot.style import FORMATS
    fmts = [f.strip().lower() for f in args.format.split(",") if f.strip()]
    bad = [f for f in fmts if f not in FORMATS]
    if not fmts or bad:
        p.error(f"--format = {args.format}: each entry must be one of {', '.join(FORMATS)}")
    if args.max_snapshots < 1:
        p.error(f"--max-snapshots = {args.max_snapshots}: must be >= 1")
    if not args.tolerance > 0:
        p.error(f"--tolerance = {args.tolerance}: must be > 0")
    args.formats = list(dict.fromkeys(fmts))
    return args


def main(argv=None):
    _import_or_reexec()
    _import_package()
    args = _parse(sys.argv[1:] if argv is None else argv)
    import tentacle.plot
    from tentacle.plot.rundir import RunDirError
    from tentacle.plot.sweepdir import SweepDirError, is_sweep_dir
    try:
        if is_sweep_dir(args.run_dir):
            from tentacle.plot.sweep import make_sweep_figures
            m = make_sweep_figures(args.run_dir, args.out, args.formats, args.tolerance)
        else:
            m = tentacle.plot.make_figures(args.run_dir, args.out, args.formats, args.max_snapshots)
    except RunDirError as e:
        sys.stderr.write(f"tentacle_plot: invalid run directory: {e}\n")
        return 2
    except SweepDirError as e:
        sys.stderr.write(f"tentacle_plot: invalid sweep directory: {e}\n")
        return 2
    except OSError as e:  # the figure directory cannot be created or written
        sys.stderr.write(f"tentacle_plot: --out = {args.out or os.path.join(args.run_dir, 'figures')}: "
                         f"{e.strerror or e}: {e.filename or ''}\n")
        return 2
    for w in m["warnings"]:
        sys.stderr.write(f"tentacle_plot: warning: {w}\n")
    print(f"tentacle_plot: {len(m['figures'])} figures in {m['out']}: " + ", ".join(f["name"] for f in m["figures"]))
    for s in m["skipped"]:
        print(f"tentacle_plot: skipped {s['name']}: {s['reason']}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
