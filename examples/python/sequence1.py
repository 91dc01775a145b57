#!/usr/bin/env python3
"""Reproduce the paper's Problem A, Sequence 1 from Python and plot it.

    /usr/bin/python3 examples/python/sequence1.py [OUT_DIR]

Runs the embedded default scenario (Sequence 1: both segments bend towards theta_i^d = pi/2 - i pi/14 under the
Theorem 1 law (4.2)) into OUT_DIR/seq1 (the same run directory `tentacle run` writes), makes the paper's figures
with tentacle.plot (OUT_DIR/seq1/figures/), and one figure of its own from the result's NumPy columns:
OUT_DIR/sequence1_error.png, the weighted-state error of the theta channel against time.
"""
import os
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import tentacle  # noqa: E402
import tentacle.plot  # noqa: E402


def main(out_dir):
    spec = tentacle.Scenario.default()
    result = tentacle.run(spec, out=os.path.join(out_dir, "seq1"), force=True)
    print(result, result.message)
    perf = result.summary["performance"][0]
    print(f"final error {perf['final_error']:.3g} rad, 2 % settling time {perf['settling_time_2pct']:.3f} s, "
          f"peak |tau| {perf['peak_abs_tau_theta']:.3f} N m")

    manifest = tentacle.plot.make_figures(result.out)
    print(f"{len(manifest['figures'])} figures in {os.path.join(result.out, 'figures')}")

    fig, ax = plt.subplots(figsize=(6, 3.5))
    ax.plot(result["t"], result["wsv_err_theta"], label="omega~^d - omega~ (theta)")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("weighted state error [rad]")
    ax.set_title("Sequence 1: Theorem 1 law (4.2), k1 = 20, k2 = 8")
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    path = os.path.join(out_dir, "sequence1_error.png")
    fig.savefig(path, dpi=120)
    print("wrote", path)
    return 0 if result.finished else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else tempfile.mkdtemp(prefix="tentacle-seq1-")))
