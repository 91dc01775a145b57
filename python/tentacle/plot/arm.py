"""Arm snapshots from shapes.csv: the paper's Figs 6 and 7 (planar, x-z plane) and Fig 10 (3-D coil).

Files: arm_snapshots.{fmt} (the whole run) and, when the run has several phases, arm_snapshots_phase<k>.{fmt}
for k = 1..K (1-based like the paper's "Sequence 2"; Fig 7 is phase 2 of Problem A). Each curve is one snapshot
of the backbone r(s), coloured by its time (colour bar, s); the base is a triangle, every interior segment end
s_k is a white dot on every curve, the tip path from timeseries.csv is dotted, the segments locked during a
phase are underlaid in grey, the angle sensors xi_i are crosses on the last snapshot.

Cylinder (Problem B, scenario.cylinder_radius = r): drawn translucent around the axis of the *target coil*, the
circle of radius r that leaves the base along the base tangent t(0) and bends towards the target's normal:
  t_s(0) = kappa_theta dt/dtheta + kappa_q dt/dq   (spec §2, angles of the base node),  n = t_s / |t_s|,
  centre c = r(0) + r n,  axis direction b = t(0) x n.
kappa = target_kappa of the last Theorem 2 phase, else the final snapshot's curvature at the base, else the arm
is taken to bend towards -x in the x-z plane (axis parallel to y). The cylinder surface therefore touches the
base and the ideal coil of curvature 1/r (the paper's kappa_theta_d = 10 = 1/0.1) lies on it. Contact is not
modelled (spec §8), so the simulated arm may cut into it.
"""

import math

import numpy as np
from matplotlib import cm, colors
import matplotlib.pyplot as plt

from .style import title

MAX_SNAPSHOTS = 12


def _tangent_derivatives(theta, q):
    """dt/dtheta and dt/dq of the tangent t = (cos th sin q, cos q, sin th sin q) of (2.2) (spec §2)."""
    d_theta = np.array([-math.sin(theta) * math.sin(q), 0.0, math.cos(theta) * math.sin(q)])
    d_q = np.array([math.cos(theta) * math.cos(q), -math.sin(q), math.sin(theta) * math.cos(q)])
    tangent = np.array([math.cos(theta) * math.sin(q), math.cos(q), math.sin(theta) * math.sin(q)])
    return tangent, d_theta, d_q


def _base_state(snap):
    """Base point r(0) (m) and base angles (theta, q) (rad) of a snapshot; vertical when angles are absent."""
    c = snap.cols
    base = np.array([c["x"][0], c["y"][0] if "y" in c else 0.0, c["z"][0]])
    theta = c["theta"][0] if "theta" in c and np.isfinite(c["theta"][0]) else math.pi / 2
    q = c["q"][0] if "q" in c and np.isfinite(c["q"][0]) else math.pi / 2
    return base, theta, q


def _coil_kappa(run):
    """(kappa_theta, kappa_q) in rad/m that sets the cylinder axis: see the module comment."""
    for ph in reversed(run.phases):
        if ph.controller == "theorem2" and ph.target_kappa and any(ph.target_kappa):
            k = list(ph.target_kappa) + [0.0]
            return k[0], k[1]
    last = run.snapshots[-1].cols
    if "kappa_theta" in last and np.isfinite(last["kappa_theta"][0]):
        kq = last["kappa_q"][0] if "kappa_q" in last and np.isfinite(last["kappa_q"][0]) else 0.0
        return last["kappa_theta"][0], kq
    return 0.0, 0.0


def cylinder_axis(run):
    """Centre point (m) and unit direction of the cylinder axis (module comment)."""
    base, theta, q = _base_state(run.snapshots[0])
    tangent, d_theta, d_q = _tangent_derivatives(theta, q)
    k_theta, k_q = _coil_kappa(run)
    ts = k_theta * d_theta + k_q * d_q
    if np.linalg.norm(ts) < 1e-12:
        ts = np.array([-1.0, 0.0, 0.0])
    normal = ts / np.linalg.norm(ts)
    axis = np.cross(tangent, normal)
    return base + run.cylinder_radius * normal, axis / np.linalg.norm(axis)


def _points(snap, dim):
    c = snap.cols
    if dim == 2:
        return np.vstack([c["x"], c["z"]])
    return np.vstack([c["x"], c["y"] if "y" in c else np.zeros_like(c["x"]), c["z"]])


def _subsample(snaps, limit):
    if len(snaps) <= limit:
        return snaps
    idx = np.unique(np.round(np.linspace(0, len(snaps) - 1, limit)).astype(int))
    return [snaps[i] for i in idx]


def _in_window(t, t0, t1):
    eps = 1e-9 * max(1.0, abs(t0), abs(t1))
    return (t >= t0 - eps) & (t <= t1 + eps)


def _boundaries(run):
    """Interior segment end points s_k < l, m."""
    return [s for s in run.segments if s < run.length * (1 - 1e-9)]


def _draw_curves(ax, run, snaps, norm, cmap, phase):
    """Snapshots, segment ends, locked underlay, sensors and base; returns the plotted points (for limits)."""
    dim = run.dimension
    pts_all = []
    if phase is not None and phase.locked:
        ends = [0.0] + list(run.segments)
        first = snaps[0]
        for k in phase.locked:
            if 1 <= k < len(ends):
                m = (first.cols["s"] >= ends[k - 1] - 1e-12) & (first.cols["s"] <= ends[k] + 1e-12)
                ax.plot(*_points(first, dim)[:, m], color="0.6", lw=7, alpha=0.45, solid_capstyle="round",
                        zorder=1, label=f"segment {k} locked")
    bounds = _boundaries(run)
    for snap in snaps:
        p = _points(snap, dim)
        pts_all.append(p)
        ax.plot(*p, color=cmap(norm(snap.t)), lw=1.8, zorder=2)
        if bounds:
            bp = np.array([[np.interp(sb, snap.cols["s"], row) for row in p] for sb in bounds]).T
            ax.plot(*bp, ls="none", marker="o", ms=4.5, mfc="white", mec="black", mew=0.9, zorder=4)
    if bounds:
        ax.plot([], [], ls="none", marker="o", ms=4.5, mfc="white", mec="black",
                label="segment end s = " + ", ".join(f"{s:g}" for s in bounds) + " m")
    if run.sensor_positions and any(c.startswith("y0_") or c.startswith("what0_") for c in run.ts):
        last = snaps[-1]
        sp = np.array([[np.interp(xi, last.cols["s"], row) for row in _points(last, dim)]
                       for xi in run.sensor_positions]).T
        ax.plot(*sp, ls="none", marker="x", ms=7, mew=1.5, color="tab:red", zorder=5,
                label=r"angle sensors $\xi_i$ (last snapshot)")
    base = _points(snaps[0], dim)[:, 0]
    ax.plot(*base.reshape(-1, 1), ls="none", marker="^", ms=10, color="black", zorder=6, label="base")
    return np.hstack(pts_all)


def _tip_path(ax, run, t0, t1):
    cols = ("tip_x", "tip_z") if run.dimension == 2 else ("tip_x", "tip_y", "tip_z")
    if all(run.has(c) for c in cols):
        m = _in_window(run.ts["t"], t0, t1)
        ax.plot(*[run.ts[c][m] for c in cols], ls=":", color="0.45", lw=1.0, zorder=1, label="tip path")


def _cylinder(ax, run, pts):
    """Draws the cylinder (module comment) over the axial extent of the arm; returns its surface points."""
    centre, axis = cylinder_axis(run)
    r = run.cylinder_radius
    u = np.cross(axis, [1.0, 0.0, 0.0] if abs(axis[0]) < 0.9 else [0.0, 1.0, 0.0])
    u /= np.linalg.norm(u)
    v = np.cross(axis, u)
    along = (pts - centre[:, None]).T @ axis
    lo, hi = along.min() - 0.5 * r, along.max() + 0.5 * r
    phi = np.linspace(0.0, 2.0 * math.pi, 61)
    h = np.array([lo, hi])
    ring = centre[:, None, None] + r * (np.cos(phi)[None, :, None] * u[:, None, None]
                                        + np.sin(phi)[None, :, None] * v[:, None, None])
    surf = ring + axis[:, None, None] * h[None, None, :]
    ax.plot_surface(surf[0], surf[1], surf[2], color="tab:blue", alpha=0.18, lw=0, shade=False, zorder=0)
    for j in range(2):
        ax.plot(*surf[:, :, j], color="tab:blue", lw=0.7, alpha=0.6)
    ends = centre[:, None] + np.outer(axis, h)
    ax.plot(*ends, ls="--", lw=0.8, color="tab:blue", label=f"cylinder r = {r:g} m (axis dashed)")
    return surf.reshape(3, -1)


def _equal_3d(ax, pts):
    lo, hi = pts.min(axis=1), pts.max(axis=1)
    mid, half = 0.5 * (lo + hi), 0.5 * max(float((hi - lo).max()), 1e-6) * 1.05
    ax.set_xlim(mid[0] - half, mid[0] + half)
    ax.set_ylim(mid[1] - half, mid[1] + half)
    ax.set_zlim(mid[2] - half, mid[2] + half)
    ax.set_box_aspect((1, 1, 1))


def _figure(run, writer, name, snaps, t0, t1, phase):
    cmap = plt.get_cmap("viridis")
    norm = colors.Normalize(t0, t1 if t1 > t0 else t0 + 1.0)
    if run.dimension == 2:
        fig, ax = plt.subplots(figsize=(7.5, 6.5), layout="constrained")
        _tip_path(ax, run, t0, t1)
        _draw_curves(ax, run, snaps, norm, cmap, phase)
        ax.set_aspect("equal", adjustable="datalim")
        ax.margins(0.08)
        ax.set_xlabel("x [m]")
        ax.set_ylabel("z [m]")
    else:
        # Left: every snapshot; right: the last snapshot alone, zoomed (the coil of Fig. 10 is ~0.2 m wide).
        fig = plt.figure(figsize=(13, 6.6), layout="constrained")
        axes = [fig.add_subplot(1, 2, k + 1, projection="3d") for k in range(2)]
        for k, (a, shown) in enumerate(zip(axes, (snaps, snaps[-1:]))):
            if k == 0:
                _tip_path(a, run, t0, t1)
            pts = _draw_curves(a, run, shown, norm, cmap, phase)
            if run.cylinder_radius:
                pts = np.hstack([pts, _cylinder(a, run, pts)])
            _equal_3d(a, pts)
            a.view_init(elev=18, azim=-55)
            a.set_xlabel("x [m]")
            a.set_ylabel("y [m]")
            a.set_zlabel("z [m]")
        axes[0].set_title(f"{len(snaps)} snapshots")
        axes[1].set_title(f"last snapshot, t = {snaps[-1].t:g} s (zoom)")
        ax = axes
    fig.colorbar(cm.ScalarMappable(norm=norm, cmap=cmap), ax=ax, shrink=0.8, label="snapshot time t [s]")
    (ax[0] if isinstance(ax, list) else ax).legend(loc="best", framealpha=0.85)
    what = "arm snapshots" + (f", {phase.label} of {len(run.phases)}" if phase is not None else "")
    if phase is not None and phase.locked:
        what += ", segment " + ", ".join(str(k) for k in phase.locked) + " locked"
    fig.suptitle(title(run, what))
    writer.save(fig, name)


def plot_arm(run, writer, max_snapshots=MAX_SNAPSHOTS):
    """arm_snapshots (whole run) and, with several phases, arm_snapshots_phase<k> (module comment)."""
    if run.snapshots is None or not run.snapshots:
        writer.skip("arm_snapshots", "no shapes.csv" if run.snapshots is None else "shapes.csv has no rows")
        return
    t0, t1 = run.span()
    t0, t1 = min(t0, run.snapshots[0].t), max(t1, run.snapshots[-1].t)
    _figure(run, writer, "arm_snapshots", _subsample(run.snapshots, max_snapshots), t0, t1, None)
    if len(run.phases) < 2:
        return
    times = np.array([s.t for s in run.snapshots])
    for ph in run.phases:
        name = f"arm_snapshots_phase{ph.index + 1}"
        snaps = [s for s, inside in zip(run.snapshots, _in_window(times, ph.t_start, ph.t_end)) if inside]
        if not snaps:
            writer.skip(name, f"no snapshot in {ph.label} [{ph.t_start:g}, {ph.t_end:g}] s")
            continue
        _figure(run, writer, name, _subsample(snaps, max_snapshots), ph.t_start, ph.t_end, ph)
