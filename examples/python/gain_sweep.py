#!/usr/bin/env python3
"""A small gain sweep with tentacle.run_many: Sequence 1 over a grid of (k1, k2), in parallel.

    /usr/bin/python3 examples/python/gain_sweep.py [OUT_DIR] [--threads K]

For each pair the certificate of Theorem 1 (corrected conditions, tentacle.check_gains) and the run's 2 %
settling time and peak torque (summary.json "performance", computed at step resolution). The runs are
independent, each deterministic: the table does not depend on the number of threads. Writes
OUT_DIR/gain_sweep.csv and OUT_DIR/gain_sweep.png.
"""
import argparse
import csv
import os
import tempfile
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import tentacle  # noqa: E402

K1 = (10.0, 20.0, 40.0)
K2 = (8.0, 30.0)


def main(out_dir, threads=0):
    # 8 s: the slow, heavily damped gains settle well after the paper's 4 s
    base = tentacle.Scenario.default().set("output.timeseries", False).set("output.snapshots", []) \
        .set("phases[0].duration", 8.0)
    specs, pairs = [], []
    for k1 in K1:
        for k2 in K2:
            specs.append(base.copy().set("controller.k1", k1).set("controller.k2", k2))
            pairs.append((k1, k2))
    t0 = time.perf_counter()
    results = tentacle.run_many(specs, threads=threads)
    wall = time.perf_counter() - t0
    rows = []
    for (k1, k2), spec, r in zip(pairs, specs, results):
        perf = r.summary["performance"][0]
        certified = tentacle.check_gains(spec)["corrected_hold"]
        rows.append({"k1": k1, "k2": k2, "status": str(r.status), "certified": certified,
                     "settling_time_2pct": perf["settling_time_2pct"], "peak_abs_tau_theta": perf["peak_abs_tau_theta"],
                     "final_error": perf["final_error"]})
    print(f"{len(specs)} runs in {wall:.2f} s")
    print(f"{'k1':>6} {'k2':>6} {'certified':>9} {'settling [s]':>12} {'peak |tau| [N m]':>16}")
    for row in rows:
        print(f"{row['k1']:6g} {row['k2']:6g} {str(row['certified']):>9} {row['settling_time_2pct']:12.3f} "
              f"{row['peak_abs_tau_theta']:16.3f}")
    path = os.path.join(out_dir, "gain_sweep.csv")
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    fig, ax = plt.subplots(figsize=(6, 3.5))
    for k2 in K2:
        sel = [r for r in rows if r["k2"] == k2]
        ax.plot([r["k1"] for r in sel], [r["settling_time_2pct"] for r in sel], "o-", label=f"k2 = {k2:g}")
        for r in sel:
            if r["certified"]:
                ax.plot(r["k1"], r["settling_time_2pct"], "k*", ms=10)
    ax.set_xlabel("k1 [N/rad]")
    ax.set_ylabel("2 % settling time [s]")
    ax.set_title("Sequence 1 over gains (* certified by the corrected Theorem 1)")
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "gain_sweep.png"), dpi=120)
    print("wrote", path)
    return 0 if all(r["status"] == "ok" for r in rows) else 1


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("out_dir", nargs="?", default=None)
    ap.add_argument("--threads", type=int, default=0)
    a = ap.parse_args()
    raise SystemExit(main(a.out_dir or tempfile.mkdtemp(prefix="tentacle-sweep-"), a.threads))
