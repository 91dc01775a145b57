#!/usr/bin/env python3
"""Writes synthetic run directories that follow the recorder contract (python/tentacle/plot/rundir.py),
for testing the plotter without the C++ side. Standard library only, deterministic.

    python3 tests/python/make_fake_run.py OUTDIR     -> OUTDIR/{seq,coil,chain,minimal}/

  seq      2-D, Problem A: two Theorem 1 phases (Sequence 1, then Sequence 2 with segment 1 locked), angle
           sensors y/what, WSV errors, V, eta, J; no tip-curvature sensor columns.
  coil     3-D, Problem B: one Theorem 2 phase, target kappa_d(l) = (10, 0.2) rad/m, cylinder_radius 0.1 m,
           tip sensor; no angle sensors, no WSV.
  chain    2-D chain plant, the experiment: Theorem 2 targets 1.4 then -2.25 rad/m, segment 1 locked in
           phase 2, film0/film1 thick-film columns.
  minimal  only the columns every run has, one open-loop phase, no shapes.csv.

The data are smooth analytic curves shaped like the paper's figures, not simulations.
"""

import json
import math
import os
import sys

HALF_PI = math.pi / 2
ALWAYS = ["t", "phase", "tau_theta", "tau_q", "tip_x", "tip_y", "tip_z", "kappa_tip_theta", "kappa_tip_q"]


def backbone(s, theta, q):
    """r(s) by the trapezoid rule on the tangent (cos th sin q, cos q, sin th sin q) of (2.2), r(0) = 0."""
    def tan(th, qq):
        return (math.cos(th) * math.sin(qq), math.cos(qq), math.sin(th) * math.sin(qq))
    pts = [(0.0, 0.0, 0.0)]
    for n in range(1, len(s)):
        a, b, h = tan(theta[n - 1], q[n - 1]), tan(theta[n], q[n]), s[n] - s[n - 1]
        pts.append(tuple(pts[-1][k] + 0.5 * h * (a[k] + b[k]) for k in range(3)))
    return pts


def _fmt(v):
    return "nan" if isinstance(v, float) and math.isnan(v) else f"{v:.10g}"


def write_csv(path, header, rows):
    with open(path, "w") as f:
        f.write(",".join(header) + "\n")
        for r in rows:
            f.write(",".join(_fmt(r[h]) for h in header) + "\n")


def write_run(outdir, summary, ts_header, ts_rows, shape_fn=None, snapshot_times=(), nodes=48):
    """Writes summary.json, timeseries.csv and (with shape_fn(t) -> (theta(s), q(s))) shapes.csv."""
    os.makedirs(outdir, exist_ok=True)
    with open(os.path.join(outdir, "summary.json"), "w") as f:
        json.dump(summary, f, indent=1, sort_keys=True)
    write_csv(os.path.join(outdir, "timeseries.csv"), ts_header, ts_rows)
    if shape_fn is None:
        return
    length = summary["scenario"]["length"]
    s = [length * n / nodes for n in range(nodes + 1)]
    rows = []
    for t in snapshot_times:
        th, q = shape_fn(t, s)
        pts = backbone(s, th, q)
        for n in range(len(s)):
            k_th = (th[min(n + 1, nodes)] - th[max(n - 1, 0)]) / (s[min(n + 1, nodes)] - s[max(n - 1, 0)])
            k_q = (q[min(n + 1, nodes)] - q[max(n - 1, 0)]) / (s[min(n + 1, nodes)] - s[max(n - 1, 0)])
            rows.append({"t": t, "s": s[n], "theta": th[n], "q": q[n], "x": pts[n][0], "y": pts[n][1],
                         "z": pts[n][2], "kappa_theta": k_th, "kappa_q": k_q})
    write_csv(os.path.join(outdir, "shapes.csv"), ["t", "s", "theta", "q", "x", "y", "z", "kappa_theta",
                                                   "kappa_q"], rows)


def _summary(name, dim, phases, **scenario):
    sc = {"name": name, "description": f"synthetic {name} run for the plotter tests", "dimension": dim,
          "length": 1.0, "segments": [0.5, 1.0], "sensor_positions": [], "phases": phases}
    sc.update(scenario)
    t_end = phases[-1]["t_end"]
    return {"status": "ok", "message": "", "t_end": t_end, "steps": int(round(t_end * 1000)),
            "wall_seconds": 0.5, "final": {}, "scenario": sc, "diagnostics": {}}


def _phase(name, t0, t1, controller, target, locked=()):
    return {"name": name, "t_start": t0, "t_end": t1, "locked": list(locked), "controller": controller,
            "target_kappa": list(target)}


def _times(t_end, dt):
    return [round(k * dt, 10) for k in range(int(round(t_end / dt)) + 1)]


def _tip_columns(row, s, th, q):
    tip = backbone(s, th, q)[-1]
    row.update({"tip_x": tip[0], "tip_y": tip[1], "tip_z": tip[2]})


def make_seq(outdir):
    """Problem A, Sequences 1 and 2 (spec §8): kappa -5.3856 rad/m, then +5.3856 on segment 2."""
    K, T = 12.0 * math.pi / 7.0, 4.0
    k1 = lambda t: -K * (1.0 - math.exp(-2.5 * t))
    k2 = lambda tau: k1(T) + (K - k1(T)) * (1.0 - math.exp(-3.0 * tau))

    def shape(t, s):
        if t <= T:
            th = [HALF_PI + k1(t) * x for x in s]
        else:
            th = [HALF_PI + k1(T) * min(x, 0.5) + k2(t - T) * max(x - 0.5, 0.0) for x in s]
        return th, [HALF_PI] * len(s)

    xi, w = [0.0, 0.5, 1.0], 0.12012
    weight = [w / math.pi, 2 * w / math.pi, w / math.pi]   # integral of each chi^i (half, full, half bump)
    grid = [n / 24 for n in range(25)]
    header = ALWAYS + [f"wsv_{a}{c}" for a in ("", "rate_", "err_", "err_rate_") for c in ("theta", "q")]
    header += ["V", "eta_theta", "eta_q", "J_theta", "J_q"]
    header += [f"{p}{i}_{c}" for p in ("y", "yrate", "what") for i in range(3) for c in ("theta", "q")]
    rows = []
    for t in _times(2 * T, 0.02):
        ph = 0 if t < T else 1
        tau = t - T * ph
        e0 = -2.693 if ph == 0 else 1.5
        err = e0 * math.exp(-2.5 * tau) * math.cos(2.0 * tau)
        rate = e0 * math.exp(-2.5 * tau) * (-2.5 * math.cos(2.0 * tau) - 2.0 * math.sin(2.0 * tau))
        th, q = shape(t, grid)
        k_tip, kd = (th[-1] - th[-2]) * 24, (-K if ph == 0 else K)
        row = {"t": t, "phase": ph, "tau_theta": 0.1 * k_tip, "tau_q": 0.0, "kappa_tip_theta": k_tip,
               "kappa_tip_q": 0.0, "wsv_theta": 0.5 - err, "wsv_q": HALF_PI, "wsv_rate_theta": -rate,
               "wsv_rate_q": 0.0, "wsv_err_theta": err, "wsv_err_q": 0.0, "wsv_err_rate_theta": rate,
               "wsv_err_rate_q": 0.0, "V": 0.5 * (1e-3 * rate ** 2 + 68.3 * err ** 2),
               "eta_theta": 0.5 * (k_tip - kd) ** 2, "eta_q": 0.0, "J_theta": -0.85 * (k_tip - kd), "J_q": 0.0}
        for i, x in enumerate(xi):
            what = th[round(x * 24)]
            row.update({f"what{i}_theta": what, f"what{i}_q": HALF_PI, f"y{i}_theta": what * weight[i],
                        f"y{i}_q": HALF_PI * weight[i], f"yrate{i}_theta": 0.0, f"yrate{i}_q": 0.0})
        _tip_columns(row, grid, th, q)
        rows.append(row)
    summary = _summary("fake_seq", 2, [_phase("sequence1", 0.0, T, "theorem1", [-K, 0.0]),
                                       _phase("sequence2", T, 2 * T, "theorem1", [K, 0.0], locked=[1])],
                       sensor_positions=xi)
    write_run(outdir, summary, header, rows, shape, _times(2 * T, 0.5))


def _coil_f(t):
    """Step response 1 - e^{-3t}(cos 4t + 0.75 sin 4t) and its derivative 6.25 e^{-3t} sin 4t."""
    e = math.exp(-3.0 * t)
    return 1.0 - e * (math.cos(4 * t) + 0.75 * math.sin(4 * t)), 6.25 * e * math.sin(4 * t)


def make_coil(outdir):
    """Problem B (spec §8): 3-D coil, kappa_theta runs 16 (base) -> 10 (tip), kappa_q = 0.2 rad/m."""
    def shape(t, s):
        f = _coil_f(t)[0]
        return [HALF_PI + f * (16 * x - 3 * x * x) for x in s], [HALF_PI + f * 0.2 * x for x in s]

    header = ALWAYS + [f"kappa_{a}{c}" for a in ("m_", "m_rate_", "err_", "err_rate_") for c in ("theta", "q")]
    grid = [n / 48 for n in range(49)]
    rows = []
    for t in _times(3.0, 0.01):
        f, fd = _coil_f(t)
        th, q = shape(t, grid)
        km, kr = (10.0 * f, 0.2 * f), (10.0 * fd, 0.2 * fd)
        row = {"t": t, "phase": 0, "tau_theta": 1.0 + 25 * (10 - km[0]) - 8 * kr[0],
               "tau_q": 0.02 + 15 * (0.2 - km[1]) - 4 * kr[1], "kappa_tip_theta": km[0], "kappa_tip_q": km[1]}
        for j, c in enumerate(("theta", "q")):
            row.update({f"kappa_m_{c}": km[j], f"kappa_m_rate_{c}": kr[j],
                        f"kappa_err_{c}": (10.0, 0.2)[j] - km[j], f"kappa_err_rate_{c}": -kr[j]})
        _tip_columns(row, grid, th, q)
        rows.append(row)
    summary = _summary("fake_coil", 3, [_phase("coil", 0.0, 3.0, "theorem2", [10.0, 0.2])],
                       cylinder_radius=0.1)
    write_run(outdir, summary, header, rows, shape, _times(3.0, 0.25), nodes=96)


def make_chain(outdir):
    """The experiment (spec §8): chain plant, 1.4 rad/m, then segment 1 locked and -2.25 rad/m."""
    T = 3.0
    k1 = lambda t: 1.4 * _coil_f(t)[0]
    k2 = lambda tau: k1(T) + (-2.25 - k1(T)) * _coil_f(tau)[0]

    def kappas(t):
        return (k1(t), k1(t)) if t < T else (k1(T), k2(t - T))

    def shape(t, s):
        a, b = kappas(t)
        return [HALF_PI + a * min(x, 0.5) + b * max(x - 0.5, 0.0) for x in s], [HALF_PI] * len(s)

    header = ALWAYS + [f"kappa_{a}theta" for a in ("m_", "m_rate_", "err_", "err_rate_")]
    header += ["film0_kappa", "film1_kappa", "film0_counts", "film1_counts"]
    grid = [n / 24 for n in range(25)]
    rows = []
    for t in _times(2 * T, 0.01):
        ph = 0 if t < T else 1
        a, b = kappas(t)
        target = 1.4 if ph == 0 else -2.25
        rate = (1.4 * _coil_f(t)[1]) if ph == 0 else (-2.25 - k1(T)) * _coil_f(t - T)[1]
        th, q = shape(t, grid)
        row = {"t": t, "phase": ph, "tau_theta": 0.1 * b + 2.0 * (target - b), "tau_q": 0.0,
               "kappa_tip_theta": b, "kappa_tip_q": 0.0, "kappa_m_theta": b, "kappa_m_rate_theta": rate,
               "kappa_err_theta": target - b, "kappa_err_rate_theta": -rate, "film0_kappa": a,
               "film1_kappa": b, "film0_counts": round(2048 - 300 * a), "film1_counts": round(2048 - 300 * b)}
        _tip_columns(row, grid, th, q)
        rows.append(row)
    summary = _summary("fake_chain", 2, [_phase("step1", 0.0, T, "theorem2", [1.4, 0.0]),
                                         _phase("step2", T, 2 * T, "theorem2", [-2.25, 0.0], locked=[1])])
    write_run(outdir, summary, header, rows, shape, _times(2 * T, 0.5), nodes=24)


def make_minimal(outdir):
    """Only the columns every run has; one open-loop phase; no shapes.csv."""
    rows = [{"t": t, "phase": 0, "tau_theta": 0.05, "tau_q": 0.0, "tip_x": 0.1 * (1 - math.exp(-t)),
             "tip_y": 0.0, "tip_z": 1.0, "kappa_tip_theta": 0.5, "kappa_tip_q": 0.0} for t in _times(1.0, 0.01)]
    write_run(outdir, _summary("fake_minimal", 2, [_phase("open_loop", 0.0, 1.0, "none", [])]), ALWAYS, rows)


MAKERS = {"seq": make_seq, "coil": make_coil, "chain": make_chain, "minimal": make_minimal}


def make_all(root):
    """Writes every fake run under root; returns {name: run directory}."""
    out = {}
    for name, fn in MAKERS.items():
        out[name] = os.path.join(root, name)
        fn(out[name])
    return out


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: make_fake_run.py OUTDIR")
    for name, path in make_all(sys.argv[1]).items():
        print(f"{name}: {path}")
