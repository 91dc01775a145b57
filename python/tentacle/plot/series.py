"""Figures from timeseries.csv. Each figure is made when its columns exist and hold finite values, and is
otherwise recorded as skipped with the reason (manifest.json). Channels: theta always, q for 3-D runs. Phases are
shaded alternately and their starts dotted on every time axis.

Columns (units) and figures:
  wsv_err_<ch> (rad), wsv_err_rate_<ch> (rad/s): the weighted-state error  Delta omega~ = omega~^d - omega~ (3.19)
      error_evolution          Delta omega~ vs t and |Delta omega~| on a log axis (Fig. 8)
      phase_portrait_<ch>      Delta omega~ vs its rate, one panel per Theorem 1 phase (Fig. 9)
  kappa_err_<ch> (rad/m), kappa_err_rate_<ch> (rad/(m s)): Delta kappa(l) = kappa_d(l) - kappa_m (A3.4)
      kappa_error_evolution    as error_evolution
      phase_portrait_kappa_<ch> one panel per Theorem 2 phase (Fig. 11)
  y<i>_<ch> (rad m), what<i>_<ch> (rad): angle-sensor readings and estimates (spec §4.1)  -> sensors
  kappa_m_<ch>, kappa_tip_<ch> (rad/m) with the Theorem 2 phase targets dashed (spec §4.2)  -> tip_curvature
  film<k>_kappa (rad/m), film<k>_counts (ADC counts): chain thick-film sensors (Figs. 15-16)  -> film_sensors
      film<k> sits on the upper element of segment k+1 (spec §8); each Theorem 2 phase target is drawn on it
      except in phases that lock that segment.
  tau_<ch> (N m): boundary torque  -> torque
  V (N rad^2, the Theorem 1 Lyapunov function of spec §7.1), eta_<ch> (rad^2/m^2, (3.39))  -> lyapunov
"""

import re

import numpy as np
import matplotlib.pyplot as plt

from .style import CHANNEL_NAME, SYM, mark_phases, title

CH_INDEX = {"theta": 0, "q": 1}


def _finite(run, col, mask=None):
    """(t, values) of a column where both are finite, optionally within a row mask."""
    t, v = run.ts["t"], run.ts[col]
    m = np.isfinite(v) & np.isfinite(t)
    if mask is not None:
        m &= mask
    return t[m], v[m]


def _grid(nrows, ncols=1, width=8.0, row_height=2.6):
    fig, axes = plt.subplots(nrows, ncols, sharex=True, squeeze=False, layout="constrained",
                             figsize=(width if ncols == 1 else 5.2 * ncols, 1.2 + row_height * nrows))
    return fig, axes


def _time_axes(run, axes):
    """Phase marks on every panel (names on the top row) and the time label on the bottom row."""
    for r, row in enumerate(axes):
        for ax in row:
            mark_phases(ax, run, names=(r == 0))
    for ax in axes[-1]:
        ax.set_xlabel("t [s]")


def _phases_for(run, controller):
    """Phases run by the given controller; every phase when summary.json names no controller."""
    if not any(p.controller for p in run.phases):
        return list(run.phases)
    return [p for p in run.phases if p.controller == controller]


def _targets(ax, run, ch, label, segment=None):
    """Dashed target kappa_d per Theorem 2 phase (target_kappa[channel]); with a (1-based) segment, not in the
    phases that lock it (a locked segment does not track the target)."""
    done = False
    for ph in _phases_for(run, "theorem2"):
        if len(ph.target_kappa) > CH_INDEX[ch] and segment not in ph.locked:
            ax.plot([ph.t_start, ph.t_end], [ph.target_kappa[CH_INDEX[ch]]] * 2, ls="--", color="black",
                    lw=1.2, label=None if done else label, zorder=3)
            done = True


def _error_evolution(run, writer, name, prefix, sym, unit, what):
    chans = [ch for ch in run.channels() if run.has(prefix + ch)]
    if not chans:
        writer.skip(name, f"no {prefix}<channel> column with finite values")
        return
    fig, axes = _grid(2)
    lin, log = axes[0][0], axes[1][0]
    for ch in chans:
        t, e = _finite(run, prefix + ch)
        lin.plot(t, e, lw=1.3, label=CHANNEL_NAME[ch])
        pos = np.abs(e) > 0
        log.semilogy(t[pos], np.abs(e[pos]), lw=1.3, label=CHANNEL_NAME[ch])
    lin.axhline(0.0, color="black", lw=0.6)
    lin.set_ylabel(f"${sym}$ [{unit}]")
    log.set_ylabel(f"$|{sym}|$ [{unit}]")
    _time_axes(run, axes)
    lin.legend(loc="best")
    fig.suptitle(title(run, what))
    writer.save(fig, name)


def _phase_portrait(run, writer, name, ecol, rcol, controller, xlabel, ylabel, what):
    panels = []
    for ph in _phases_for(run, controller):
        if ecol in run.ts and rcol in run.ts:
            m = run.phase_mask(ph) & np.isfinite(run.ts[ecol]) & np.isfinite(run.ts[rcol])
            if m.sum() >= 2:
                panels.append((ph, run.ts["t"][m], run.ts[ecol][m], run.ts[rcol][m]))
    if not panels:
        writer.skip(name, f"no {controller} phase with finite {ecol} and {rcol}")
        return
    ncols = min(len(panels), 3)
    nrows = -(-len(panels) // ncols)
    fig, axes = plt.subplots(nrows, ncols, squeeze=False, layout="constrained",
                             figsize=(1.0 + 4.6 * ncols, 1.0 + 4.2 * nrows))
    for ax, (ph, t, e, r) in zip(axes.flat, panels):
        ax.axhline(0.0, color="0.5", lw=0.6)
        ax.axvline(0.0, color="0.5", lw=0.6)
        ax.plot(e, r, lw=1.2, color="tab:blue")
        ax.plot(e[0], r[0], "o", ms=8, color="tab:green", label=f"start t = {t[0]:g} s")
        ax.plot(e[-1], r[-1], "s", ms=7, color="tab:red", label=f"end t = {t[-1]:g} s")
        ax.set_title(ph.label)
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
        ax.legend(loc="best")
    for ax in axes.flat[len(panels):]:
        ax.set_visible(False)
    fig.suptitle(title(run, what))
    writer.save(fig, name)


def _indexed(run, pattern):
    """Sorted indices i of columns matching pattern (with one (\\d+) group) that hold finite values."""
    rx = re.compile(pattern)
    return sorted({int(m.group(1)) for c in run.ts for m in [rx.fullmatch(c)] if m and run.has(c)})


def plot_sensors(run, writer):
    """Angle-sensor readings y_i and estimates what_i vs t (spec §4.1), one column per channel."""
    chans = run.channels()
    rows = [(p, lab) for p, lab in (("y", r"$y_i$ [rad m]"), ("what", r"$\hat\omega_i$ [rad]"))
            if any(_indexed(run, rf"{p}(\d+)_{ch}") for ch in chans)]
    if not rows:
        writer.skip("sensors", "no y<i>_<channel> or what<i>_<channel> column")
        return
    fig, axes = _grid(len(rows), len(chans))
    for r, (p, lab) in enumerate(rows):
        for c, ch in enumerate(chans):
            ax = axes[r][c]
            for i in _indexed(run, rf"{p}(\d+)_{ch}"):
                xi = f"$\\xi_{i}$ = {run.sensor_positions[i]:g} m" if i < len(run.sensor_positions) else f"sensor {i}"
                ax.plot(*_finite(run, f"{p}{i}_{ch}"), lw=1.3, label=xi)
            ax.set_ylabel(lab.replace("_i$", f"_i$ ({CHANNEL_NAME[ch]})", 1) if len(chans) > 1 else lab)
            ax.legend(loc="best")
    _time_axes(run, axes)
    fig.suptitle(title(run, r"angle-sensor readings $y_i$ and estimates $\hat\omega_i$"))
    writer.save(fig, "sensors")


def plot_tip_curvature(run, writer):
    """Measured and plant tip curvature with the Theorem 2 targets dashed (Figs. 15-16 style)."""
    chans = [ch for ch in run.channels() if run.has(f"kappa_m_{ch}") or run.has(f"kappa_tip_{ch}")]
    if not chans:
        writer.skip("tip_curvature", "no kappa_m_<channel> or kappa_tip_<channel> column")
        return
    fig, axes = _grid(len(chans))
    for ax, ch in zip(axes[:, 0], chans):
        if run.has(f"kappa_m_{ch}"):
            ax.plot(*_finite(run, f"kappa_m_{ch}"), lw=1.6, color="tab:blue", label=r"measured $\kappa_m$ (tip sensor)")
        if run.has(f"kappa_tip_{ch}"):
            ax.plot(*_finite(run, f"kappa_tip_{ch}"), lw=1.0, color="tab:orange", label=r"plant $\kappa(t, l)$")
        _targets(ax, run, ch, r"target $\kappa_d(l)$")
        ax.set_ylabel(f"$\\kappa_{{{SYM[ch]}}}(t, l)$ [rad/m]")
        ax.legend(loc="best")
    _time_axes(run, axes)
    fig.suptitle(title(run, "tip curvature"))
    writer.save(fig, "tip_curvature")


def plot_films(run, writer):
    """Chain thick-film sensors: calibrated curvature (and raw counts) per sensor (Figs. 15-16)."""
    ids = _indexed(run, r"film(\d+)_kappa")
    counts = _indexed(run, r"film(\d+)_counts")
    ids_all = sorted(set(ids) | set(counts))
    if not ids_all:
        writer.skip("film_sensors", "no film<k>_kappa or film<k>_counts column")
        return
    ncols = (1 if ids else 0) + (1 if counts else 0)
    fig, axes = _grid(len(ids_all), ncols)
    for r, k in enumerate(ids_all):
        c = 0
        if ids:
            ax = axes[r][c]
            if k in ids:
                ax.plot(*_finite(run, f"film{k}_kappa"), lw=1.5, color="tab:blue", label=f"film sensor {k + 1}")
            _targets(ax, run, "theta", r"phase target $\kappa_{\theta d}$", segment=k + 1)
            ax.set_ylabel(f"sensor {k + 1} $\\kappa_\\theta$ [rad/m]")
            ax.legend(loc="best")
            c += 1
        if counts:
            ax = axes[r][c]
            if k in counts:
                ax.plot(*_finite(run, f"film{k}_counts"), lw=1.2, color="tab:gray", label=f"film sensor {k + 1}")
                ax.legend(loc="best")
            ax.set_ylabel(f"sensor {k + 1} reading [counts]")
    _time_axes(run, axes)
    fig.suptitle(title(run, "thick-film curvature sensors"))
    writer.save(fig, "film_sensors")


def plot_torque(run, writer):
    chans = [ch for ch in run.channels() if run.has(f"tau_{ch}")]
    if not chans:
        writer.skip("torque", "no tau_<channel> column")
        return
    fig, axes = _grid(len(chans))
    for ax, ch in zip(axes[:, 0], chans):
        ax.plot(*_finite(run, f"tau_{ch}"), lw=1.4, color="tab:purple")
        ax.set_ylabel(f"$\\tau_{{{SYM[ch]}}}$ [N m]")
    _time_axes(run, axes)
    fig.suptitle(title(run, r"boundary torque $\tau(t)$"))
    writer.save(fig, "torque")


def plot_lyapunov(run, writer):
    """V and the task function eta on log axes (Theorem 1 runs)."""
    eta = [ch for ch in run.channels() if run.has(f"eta_{ch}")]
    rows = (["V"] if run.has("V") else []) + (["eta"] if eta else [])
    if not rows:
        writer.skip("lyapunov", "no V or eta_<channel> column")
        return
    fig, axes = _grid(len(rows))
    for ax, what in zip(axes[:, 0], rows):
        series = [("V", "V")] if what == "V" else [(f"eta_{ch}", CHANNEL_NAME[ch]) for ch in eta]
        for col, lab in series:
            t, v = _finite(run, col)
            ax.semilogy(t[v > 0], v[v > 0], lw=1.3, label=lab)
        ax.set_ylabel("V [N rad²]" if what == "V" else r"$\eta$ [rad²/m²]")
        ax.legend(loc="best")
    _time_axes(run, axes)
    fig.suptitle(title(run, r"Lyapunov function $V$ and task function $\eta$"))
    writer.save(fig, "lyapunov")


def plot_errors(run, writer):
    """error_evolution, kappa_error_evolution and the four phase portraits (module comment)."""
    _error_evolution(run, writer, "error_evolution", "wsv_err_", r"\Delta\tilde\omega", "rad",
                     r"weighted-state error $\Delta\tilde\omega = \tilde\omega^d - \tilde\omega$")
    _error_evolution(run, writer, "kappa_error_evolution", "kappa_err_", r"\Delta\kappa(l)", "rad/m",
                     r"tip curvature error $\Delta\kappa = \kappa_d(l) - \kappa_m$")
    for ch in ("theta", "q"):
        s = SYM[ch]
        if ch not in run.channels():
            continue
        _phase_portrait(run, writer, f"phase_portrait_{ch}", f"wsv_err_{ch}", f"wsv_err_rate_{ch}", "theorem1",
                        rf"$\Delta\tilde\omega_{s}$ [rad]", rf"$\Delta\dot{{\tilde\omega}}_{s}$ [rad/s]",
                        f"error phase portrait, weighted state, {CHANNEL_NAME[ch]}")
        _phase_portrait(run, writer, f"phase_portrait_kappa_{ch}", f"kappa_err_{ch}", f"kappa_err_rate_{ch}",
                        "theorem2", rf"$\Delta\kappa_{s}(l)$ [rad/m]", rf"$\Delta\dot\kappa_{s}(l)$ [rad/(m s)]",
                        f"error phase portrait, tip curvature, {CHANNEL_NAME[ch]}")


def plot_all(run, writer):
    plot_errors(run, writer)
    plot_sensors(run, writer)
    plot_tip_curvature(run, writer)
    plot_films(run, writer)
    plot_torque(run, writer)
    plot_lyapunov(run, writer)
