"""Figures of one sweep directory (docs/sweeps.md#figures), made from its files alone (no re-run).

  gain_map_<phase>      with two crossed axes over controller.k1 and controller.k2: the k1 x k2 plane coloured
                        by the 2 % settling time (left) and the final |error| (right); grid points where a run
                        failed in or before the phase are crossed; the printed and the corrected certificate
                        regions (cert.<phase>.theta.printed / .corrected = 1) drawn as outlined, hatched areas.
                        With random draws too, a grid point shows the median over its samples, a certificate
                        region holds where it holds for every sample, and a cross means some sample failed.
  axis_metrics          with exactly one axis: each phase's settling time and final |error| along it, the failed
                        runs marked (and their t_fail by status), and where the runs change from failed to
                        finished (e.g. the controller rate at which a sampled law becomes stable).
  monte_carlo           with random draws: histograms of each phase's final error and its success rate: the
                        phase ran to its end (the run finished, or failed in a later phase: t_fail at or after
                        the phase's end in base.yaml) and |final error| < tolerance x |initial error| of the
                        same task and phase (tolerance 0.02 by default: the 2 % band the settling time uses).
                        The counts are also in FIGDIR/manifest.json (the figure's "success": per phase).
  monte_carlo_params    with random draws: the final |error| of the last controlled phase against each drawn
                        parameter (a run that failed before its end at the bottom).
  unmodelled            with the unmodelled metric: the empirical bound of Assumption 1's term per task
                        (unmodelled.<phase>) against the M that check-gains assumed (base.yaml, or the column
                        controller.M when M is swept).
"""

import math
import re

import numpy as np

from . import style
from .sweepdir import load_sweep

_K1 = re.compile(r"(^|\.)controller\.k1(\[0\])?$")
_K2 = re.compile(r"(^|\.)controller\.k2(\[0\])?$")
_TEXTURES = {"printed": ("k", "-", "////"), "corrected": ("red", "--", "\\\\\\\\")}
_GAIN_UNITS = {"theorem1": ("N/rad", "N s/rad"), "theorem2": (r"N m$^2$/rad", r"N m$^2$ s/rad")}


def _plt():
    import matplotlib.pyplot as plt

    return plt


def _title(sw, what):
    return f"{sw.name}: {what}"


def _edges(values, log):
    """Cell edges around sorted grid values (geometric midpoints on a log axis)."""
    v = np.log10(values) if log else np.asarray(values, dtype=float)
    if len(v) == 1:
        e = np.array([v[0] - 0.5, v[0] + 0.5]) if not log else np.array([v[0] - 0.1, v[0] + 0.1])
    else:
        mid = 0.5 * (v[1:] + v[:-1])
        e = np.concatenate([[v[0] - (mid[0] - v[0])], mid, [v[-1] + (v[-1] - mid[-1])]])
    return 10.0 ** e if log else e


def _grid(sw, ax1, ax2, values, reduce):
    """values per task -> (len(ax2) x len(ax1)) grid, each cell reduce(values of its tasks)."""
    i1 = np.searchsorted(ax1.values, sw.num(ax1.path))
    i2 = np.searchsorted(ax2.values, sw.num(ax2.path))
    out = np.full((len(ax2.values), len(ax1.values)), np.nan)
    for a in range(len(ax1.values)):
        for b in range(len(ax2.values)):
            sel = (i1 == a) & (i2 == b)
            if sel.any():
                out[b, a] = reduce(values[sel])
    return out


def _nanmedian(v):
    v = v[np.isfinite(v)]
    return float(np.median(v)) if v.size else math.nan


def _overlay_certificates(ax, sw, ax1, ax2, phase, channel="theta"):
    """Outlines and hatches the grid cells where each certificate holds; returns legend handles."""
    from matplotlib.patches import Patch, Rectangle

    handles = []
    x, y = ax1.values, ax2.values
    for kind, (color, ls, hatch) in _TEXTURES.items():
        col = f"cert.{phase.name}.{channel}.{kind}"
        if not sw.has(col):
            continue
        holds = _grid(sw, ax1, ax2, sw.num(col), lambda v: float(np.all(v == 1)) if np.isfinite(v).all() else 0.0)
        some, every = bool((holds > 0.5).any()), bool((holds > 0.5).all())
        if some and not every and len(x) >= 2 and len(y) >= 2:
            cs = ax.contourf(x, y, holds, levels=[0.5, 1.5], colors="none", hatches=[hatch])
            for c in cs.collections:  # the hatch takes the region's colour
                c.set_edgecolor(color)
                c.set_linewidth(0)
            ax.contour(x, y, holds, levels=[0.5], colors=[color], linestyles=[ls], linewidths=2.0)
        elif every:  # holds on the whole grid: hatch all of it
            ex, ey = _edges(x, ax1.log), _edges(y, ax2.log)
            ax.add_patch(Rectangle((ex[0], ey[0]), ex[-1] - ex[0], ey[-1] - ey[0], facecolor="none",
                                   edgecolor=color, hatch=hatch, linestyle=ls, lw=1.6))
        n_hold = int(np.nansum(holds > 0.5))
        handles.append(Patch(facecolor="none", edgecolor=color, hatch=hatch, linestyle=ls,
                             label=f"{kind} certificate holds ({n_hold}/{holds.size} points)"))
    return handles


def _gain_axes(sw):
    k1 = next((a for a in sw.axes if _K1.search(a.path)), None)
    k2 = next((a for a in sw.axes if _K2.search(a.path)), None)
    return k1, k2


def plot_gain_maps(sw, writer):
    from matplotlib.colors import LogNorm
    from matplotlib.lines import Line2D

    plt = _plt()
    k1, k2 = _gain_axes(sw)
    if k1 is None or k2 is None:
        writer.skip("gain_map", "needs two axes over controller.k1 and controller.k2")
        return
    if len(k1.values) * len(k2.values) < 1:
        writer.skip("gain_map", "the k1 and k2 columns hold no numbers")
        return
    made = False
    for ph in sw.phases:
        st_col, fe_col = f"settling_time.{ph.name}", f"final_error.{ph.name}"
        if not any(sw.has(c) and np.isfinite(sw.num(c)).any() for c in (st_col, fe_col)):
            continue  # not in the metrics, or an uncontrolled phase (no error)
        made = True
        finished = sw.completed(ph)  # ran this phase to its end
        units = _GAIN_UNITS.get(ph.controller, ("", ""))
        fig, axs = plt.subplots(1, 2, figsize=(11.5, 5.2), constrained_layout=True)
        fig.get_layout_engine().set(rect=(0, 0.06, 1, 0.94))  # room for the legend below
        panels = [(st_col, "2 % settling time [s]", None), (fe_col, "final |error|", "log")]
        failed = _grid(sw, k1, k2, (~finished).astype(float), np.max)
        for ax, (col, label, scale) in zip(axs, panels):
            if not sw.has(col):
                ax.set_axis_off()
                ax.text(0.5, 0.5, f"no column {col}\n(add the metric to the sweep)", ha="center", va="center",
                        transform=ax.transAxes)
                continue
            v = sw.num(col)
            if scale == "log":
                v = np.abs(v)
            v = np.where(finished, v, np.nan)
            grid = _grid(sw, k1, k2, v, _nanmedian)
            cmap = plt.get_cmap("viridis").copy()
            cmap.set_bad("0.82")
            norm = None
            pos = grid[np.isfinite(grid) & (grid > 0)]
            if scale == "log" and pos.size:
                norm = LogNorm(vmin=max(pos.min(), pos.max() * 1e-8), vmax=pos.max())
                grid = np.where(grid > 0, grid, np.nan)
            ax.grid(False)
            mesh = ax.pcolormesh(_edges(k1.values, k1.log), _edges(k2.values, k2.log),
                                 np.ma.masked_invalid(grid), cmap=cmap, norm=norm, shading="flat")
            fig.colorbar(mesh, ax=ax, label=label)
            handles = _overlay_certificates(ax, sw, k1, k2, ph)
            fb, fa = np.nonzero(failed > 0.5)
            if fb.size:
                ax.plot(k1.values[fa], k2.values[fb], "x", color="tab:red", ms=5, mew=1.2)
                handles.append(Line2D([], [], marker="x", color="tab:red", ls="", label="a run failed in or before the phase"))
            if not np.isfinite(grid).all():
                handles.append(_no_run_patch())
            if k1.log:
                ax.set_xscale("log")
            if k2.log:
                ax.set_yscale("log")
            ax.set_xlabel(f"$k_1$ [{units[0]}]" if units[0] else "$k_1$")
            ax.set_ylabel(f"$k_2$ [{units[1]}]" if units[1] else "$k_2$")
            ax.set_title(label.split(" [")[0] + (" (median over samples)" if sw.samples > 1 else ""))
            ax.grid(False)
        fig.legend(handles=handles, loc="lower center", ncol=len(handles), fontsize=8, frameon=False,
                   bbox_to_anchor=(0.5, -0.01))
        fig.suptitle(_title(sw, f"{ph.name}: the k1 x k2 plane ({len(sw)} runs)"
                                + (f", M = {ph.M:g}" if math.isfinite(ph.M) else "")))
        writer.save(fig, f"gain_map_{ph.name}")
    if not made:
        writer.skip("gain_map", "no settling_time.<phase> or final_error.<phase> column with a value (metrics)")


def _no_run_patch():
    from matplotlib.patches import Patch

    return Patch(facecolor="0.82", edgecolor="0.6", label="no finished run / never settled")


def _success(sw, ph, tolerance):
    """(success mask, tolerance text) of a phase: finished and |final error| < tolerance x |initial error|."""
    fe = np.abs(sw.num(f"final_error.{ph.name}"))
    if sw.has(f"initial_error.{ph.name}"):
        band = tolerance * np.abs(sw.num(f"initial_error.{ph.name}"))
        text = f"|final error| < {tolerance:g} |initial error|"
    else:
        band = np.full(len(sw), tolerance)
        text = f"|final error| < {tolerance:g}"
    ok = sw.completed(ph) & np.isfinite(fe) & (fe < band)
    return ok, text


def plot_monte_carlo(sw, writer, tolerance=0.02):
    plt = _plt()
    if not sw.draws or sw.samples < 1:
        writer.skip("monte_carlo", "the sweep has no random draws")
        return
    phases = [ph for ph in sw.phases if sw.has(f"final_error.{ph.name}")
              and np.isfinite(sw.num(f"final_error.{ph.name}")).any()]  # uncontrolled phases have no error
    if not phases:
        writer.skip("monte_carlo", "no final_error.<phase> column (add final_error to the metrics)")
        return
    n = len(phases)
    success = {}
    fig, axs = plt.subplots(1, n, figsize=(4.6 * n + 0.6, 4.0), constrained_layout=True, squeeze=False)
    for ax, ph in zip(axs[0], phases):
        fe = sw.num(f"final_error.{ph.name}")
        ok, tol_text = _success(sw, ph, tolerance)
        completed = sw.completed(ph)
        vals = fe[completed & np.isfinite(fe)]
        if sw.has(f"initial_error.{ph.name}"):
            band = tolerance * _nanmedian(np.abs(sw.num(f"initial_error.{ph.name}")))
            if math.isfinite(band):
                ax.axvspan(-band, band, color="tab:green", alpha=0.18, lw=0,
                           label=f"success band (median {tolerance:g} |initial error|)")
        if vals.size:
            ax.hist(vals, bins=max(10, min(60, int(np.sqrt(vals.size)) * 2)), color="tab:blue", alpha=0.8,
                    label=f"runs that completed the phase ({vals.size})")
            ax.axvline(0.0, color="0.3", lw=0.8)
        n_fail = int((~completed).sum())
        rate = ok.mean() if len(ok) else 0.0
        success[ph.name] = {"success": int(ok.sum()), "runs": len(ok), "rate": float(rate),
                            "completed": int(completed.sum()), "rule": f"phase ran to its end and {tol_text}"}
        ax.set_title(f"{ph.name}: success {100 * rate:.1f} % ({int(ok.sum())}/{len(ok)})"
                     + (f", {n_fail} failed in or before it" if n_fail else ""))
        ax.set_xlabel(f"final error of {ph.name} (the phase's error, as in summary.json)")
        ax.set_ylabel("runs")
        ax.legend(loc="upper right", fontsize=7)
    fig.suptitle(_title(sw, f"final error under parameter spread ({len(sw)} runs, {len(sw.draws)} parameters "
                            f"drawn)\nsuccess: the phase ran to its end and {tol_text}"), fontsize=9)
    writer.save(fig, "monte_carlo")
    writer.figures[-1]["success"] = success  # per phase, in FIGDIR/manifest.json
    _plot_params(sw, writer, phases[-1], tolerance)  # the last phase: completed = the whole run finished


def _plot_params(sw, writer, ph, tolerance):
    plt = _plt()
    fe = np.abs(sw.num(f"final_error.{ph.name}"))
    ok, tol_text = _success(sw, ph, tolerance)
    finished = sw.completed(ph)
    n = len(sw.draws)
    cols = min(n, 3)
    rows = (n + cols - 1) // cols
    fig, axs = plt.subplots(rows, cols, figsize=(4.2 * cols, 3.3 * rows), constrained_layout=True, squeeze=False)
    pos = fe[finished & np.isfinite(fe) & (fe > 0)]
    floor = pos.min() * 0.5 if pos.size else 1e-12
    for k, d in enumerate(sw.draws):
        ax = axs[k // cols][k % cols]
        x = sw.num(d)
        y = np.where(np.isfinite(fe) & (fe > 0), fe, floor)
        ax.scatter(x[ok], y[ok], s=8, color="tab:green", label="success")
        bad = finished & ~ok
        ax.scatter(x[bad], y[bad], s=8, color="tab:orange", label="finished, outside tolerance")
        ax.scatter(x[~finished], np.full(int((~finished).sum()), floor), s=14, marker="x", color="tab:red",
                   label="failed in or before the phase (at the floor)")
        ax.set_yscale("log")
        ax.locator_params(axis="x", nbins=5)
        ax.set_xlabel(d)
        ax.set_ylabel(f"|final error| {ph.name}")
        if k == 0:
            ax.legend(fontsize=7)
    for k in range(n, rows * cols):
        axs[k // cols][k % cols].set_axis_off()
    fig.suptitle(_title(sw, f"{ph.name}: final |error| against each drawn parameter (success: {tol_text})"),
                 fontsize=9)
    writer.save(fig, "monte_carlo_params")


def _x_of_tasks(sw):
    """(values, label, log) of the x axis of per-task plots: the sweep's one axis when it has one, else the task."""
    if len(sw.axes) == 1:
        a = sw.axes[0]
        x = sw.num(a.path)
        if np.isfinite(x).any():
            pos = x[np.isfinite(x)]
            log = a.log or (pos.min() > 0 and pos.max() / pos.min() >= 10)
            return x, a.path, log
    return (sw.num("task") if sw.has("task") else np.arange(len(sw), dtype=float)), "task", False


def plot_unmodelled(sw, writer):
    from matplotlib.colors import LogNorm

    plt = _plt()
    phases = [ph for ph in sw.phases if sw.has(f"unmodelled.{ph.name}")
              and np.isfinite(sw.num(f"unmodelled.{ph.name}")).any()]
    if not phases:
        writer.skip("unmodelled", "no unmodelled.<phase> column with a value (add unmodelled to the metrics)")
        return
    finished = sw.finished()
    x, xlabel, xlog = _x_of_tasks(sw)
    k1, k2 = _gain_axes(sw)
    with_map = k1 is not None and k2 is not None
    n = len(phases)
    ncols = 2 if with_map else 1
    fig, axs = plt.subplots(n, ncols, figsize=(6.0 * ncols + 0.4, 4.2 * n), constrained_layout=True, squeeze=False)
    ylabel = r"empirical $M$: max $|\Delta h| / (|e| + |\dot e|)$"
    for row, ph in enumerate(phases):
        ax = axs[row][0]
        u = sw.num(f"unmodelled.{ph.name}")
        M_col = next((c for c in (f"phases[{ph.index}].controller.M", "controller.M") if sw.has(c)), None)
        M = sw.num(M_col) if M_col else np.full(len(sw), ph.M)
        has = np.isfinite(u)
        ax.scatter(x[has & finished], u[has & finished], s=9, color="tab:blue", label="finished runs")
        if (has & ~finished).any():
            ax.scatter(x[has & ~finished], u[has & ~finished], s=14, marker="x", color="tab:red",
                       label="not finished")
        if np.isfinite(M).any():
            if M_col:
                ax.scatter(x, M, s=6, marker="_", color="k", label=f"M assumed ({M_col})")
            else:
                ax.axhline(ph.M, color="k", ls="--", lw=1.2, label=f"M assumed by check-gains = {ph.M:g}")
            within = np.isfinite(M) & has & (u <= M)
            ax.set_title(f"{ph.name}: empirical <= M in {int(within.sum())} of {int(has.sum())} runs")
        else:
            ax.set_title(f"{ph.name}: (M unknown: no base.yaml)")
        if (u[has] > 0).all():
            ax.set_yscale("log")
        if xlog:
            ax.set_xscale("log")
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
        ax.legend(fontsize=7)
        if with_map:
            ax = axs[row][1]
            grid = _grid(sw, k1, k2, np.where(has, u, np.nan), _nanmedian)
            cmap = plt.get_cmap("magma").copy()
            cmap.set_bad("0.82")
            pos = grid[np.isfinite(grid) & (grid > 0)]
            norm = LogNorm(vmin=pos.min(), vmax=pos.max()) if pos.size and pos.max() > pos.min() else None
            ax.grid(False)
            mesh = ax.pcolormesh(_edges(k1.values, k1.log), _edges(k2.values, k2.log), np.ma.masked_invalid(grid),
                                 cmap=cmap, norm=norm, shading="flat")
            fig.colorbar(mesh, ax=ax, label="empirical $M$")
            if math.isfinite(ph.M) and not M_col and len(k1.values) >= 2 and len(k2.values) >= 2 and pos.size \
                    and pos.min() < ph.M < pos.max():
                ax.contour(k1.values, k2.values, grid, levels=[ph.M], colors=["tab:cyan"], linewidths=1.8)
                ax.plot([], [], color="tab:cyan", label=f"empirical = assumed M = {ph.M:g}")
                ax.legend(fontsize=7, loc="upper right")
            if k1.log:
                ax.set_xscale("log")
            if k2.log:
                ax.set_yscale("log")
            units = _GAIN_UNITS.get(ph.controller, ("", ""))
            ax.set_xlabel(f"$k_1$ [{units[0]}]" if units[0] else "$k_1$")
            ax.set_ylabel(f"$k_2$ [{units[1]}]" if units[1] else "$k_2$")
            ax.set_title(f"{ph.name}: empirical M over the gains")
            ax.grid(False)
    fig.suptitle(_title(sw, "the unmodelled term along each run against the M check-gains assumed"), fontsize=9)
    writer.save(fig, "unmodelled")


def plot_axis_metrics(sw, writer):
    """One axis: each phase's settling time and final |error| along it, the failed runs marked at their t_fail."""
    plt = _plt()
    if len(sw.axes) != 1:
        writer.skip("axis_metrics", "needs a sweep with exactly one axis")
        return
    a = sw.axes[0]
    x, xlabel, xlog = _x_of_tasks(sw)
    phases = [ph for ph in sw.phases if sw.has(f"final_error.{ph.name}")
              and np.isfinite(sw.num(f"final_error.{ph.name}")).any()]
    if not phases:
        writer.skip("axis_metrics", "no final_error.<phase> column with a value")
        return
    finished = sw.finished()
    panels = 3 if sw.has("t_fail") and (~finished).any() else 2
    fig, axs = plt.subplots(panels, 1, figsize=(7.0, 2.6 * panels + 0.6), sharex=True, constrained_layout=True)
    for ph in phases:
        completed = sw.completed(ph)
        st = sw.num(f"settling_time.{ph.name}")
        fe = np.abs(sw.num(f"final_error.{ph.name}"))
        axs[0].plot(x[completed], st[completed], "o-", ms=4, label=ph.name)
        axs[1].plot(x[completed], fe[completed], "o-", ms=4, label=ph.name)
        if (~completed).any():
            axs[1].plot(x[~completed], fe[~completed], "x", color="tab:red", ms=7, mew=1.5)
    axs[0].set_ylabel("2 % settling time [s]")
    axs[0].set_ylim(bottom=0)
    axs[0].ticklabel_format(axis="y", useOffset=False)
    axs[1].set_ylabel("final |error|")
    if (np.abs(sw.num(f"final_error.{phases[0].name}")) > 0).any():
        axs[1].set_yscale("log")
    axs[1].plot([], [], "x", color="tab:red", label="failed run (its error when it stopped)")
    axs[0].legend(fontsize=7)
    axs[1].legend(fontsize=7)
    if panels == 3:
        tf = sw.num("t_fail")
        bad = ~finished
        statuses = sw.text("status")
        for st_name in sorted(set(statuses[bad])):
            sel = bad & (statuses == st_name)
            axs[2].plot(x[sel], tf[sel], "x", ms=7, mew=1.5, label=st_name)
        axs[2].set_ylabel("t_fail [s]")
        axs[2].set_yscale("log")
        axs[2].legend(fontsize=7)
    axs[-1].set_xlabel(xlabel)
    if xlog:
        axs[-1].set_xscale("log")
    n_ok = int(finished.sum())
    edge = ""
    if 0 < n_ok < len(sw):
        xs, ok = x[np.argsort(x)], finished[np.argsort(x)]
        flips = np.nonzero(ok[1:] != ok[:-1])[0]
        if len(flips) == 1:
            k = flips[0]
            edge = f"\nthe runs change from {'finished' if ok[k] else 'failed'} to " \
                   f"{'finished' if ok[k + 1] else 'failed'} between {xs[k]:g} and {xs[k + 1]:g}"
    fig.suptitle(_title(sw, f"metrics along {a.path}: {n_ok} of {len(sw)} runs finished{edge}"), fontsize=9)
    writer.save(fig, "axis_metrics")


class _Manifest:
    def __init__(self, sw):
        self.name = sw.name
        self.status = "ok"
        self.warnings = sw.warnings


def make_sweep_figures(sweep_dir, out=None, formats=("png", "svg"), tolerance=0.02, dpi=None):
    """Makes every figure of a sweep directory, as ``tentacle plot SWEEP_DIR`` does, and returns its manifest
    (the dict written as FIGDIR/manifest.json). out: the figure directory (default SWEEP_DIR/figures);
    tolerance: the Monte Carlo success band, a fraction of each run's initial error; dpi: of the PNGs (default
    150). Raises ValueError for a
    bad format or tolerance, tentacle.plot.sweepdir.SweepDirError for a missing or invalid sweep directory."""
    import os

    sweep_dir = os.fspath(getattr(sweep_dir, "out", sweep_dir))
    fmts = list(dict.fromkeys(f.strip().lower() for f in formats))
    bad = [f for f in fmts if f not in style.FORMATS]
    if not fmts or bad:
        raise ValueError(f"formats = {list(formats)}: each entry must be one of {', '.join(style.FORMATS)}")
    if not (tolerance > 0):
        raise ValueError(f"tolerance = {tolerance}: must be > 0")
    sw = load_sweep(sweep_dir)
    outdir = out or os.path.join(sweep_dir, "figures")
    os.makedirs(outdir, exist_ok=True)
    style.configure()
    if dpi:
        import matplotlib

        matplotlib.rcParams["savefig.dpi"] = dpi
    writer = style.FigureWriter(outdir, fmts)
    plot_gain_maps(sw, writer)
    plot_axis_metrics(sw, writer)
    plot_monte_carlo(sw, writer, tolerance)
    plot_unmodelled(sw, writer)
    writer.write_manifest(_Manifest(sw))
    return {"scenario": sw.name, "status": "ok", "figures": writer.figures, "skipped": writer.skipped,
            "warnings": sw.warnings, "out": outdir}
