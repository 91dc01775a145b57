#!/usr/bin/env python3
"""Model-mismatch table (issue 4): each Section 5 scenario on the distributed plant (scenarios/paper/) and with
the same controller design acting on the vertebra chain (scenarios/chain/). Runs `tentacle run` for each (in a
temporary directory) and prints a Markdown table of the final error, the settling time and the peak torque.

    python3 scripts/mismatch.py [--tentacle build/tentacle]

Error: the weighted-state error |Delta omega~| (Theorem 1) or the tip curvature error |Delta kappa| (Theorem 2)
at the end of each phase (after a failure: the last recorded value); settling time: the last time in the phase at which the error is farther than 2 % of its
total change from its final value (settling towards where it ends, which is not zero on the chain); peak torque: max |tau_theta| over the phase's recorded rows (the torque applied at the arm's end).
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
CASES = [("Sequence 1", "seq1"), ("Sequence 2", "seq2"), ("Problem B coil", "problem_b_coil")]


def run(tentacle, scenario, out):
    r = subprocess.run([tentacle, "run", scenario, "--quiet", "--out", out], capture_output=True, text=True)
    with open(os.path.join(out, "summary.json")) as f:
        return r.returncode, json.load(f)


def phase_metrics(summary):
    """(phase, final |error|, settling time, phase duration, peak |tau|) per controlled phase,
    from summary.json's "performance" block (run_writer.hpp defines them)."""
    res = []
    for perf, ph in zip(summary["performance"], summary["scenario"]["phases"]):
        if "final_error" not in perf:
            res.append(None)
            continue
        res.append((perf["phase"], abs(perf["final_error"]), perf["settling_time_2pct"], ph["t_end"] - ph["t_start"],
                    perf["peak_abs_tau_theta"]))
    return res


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--tentacle", default=os.path.join(ROOT, "build", "tentacle"))
    a = ap.parse_args()
    print("| scenario | phase | plant | status | final error | settling time (2 %) [s] | peak torque [N m] |")
    print("|---|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as tmp:
        for title, name in CASES:
            for plant, folder in (("distributed", "paper"), ("chain", "chain")):
                out = os.path.join(tmp, f"{name}_{plant}")
                rc, s = run(a.tentacle, os.path.join(ROOT, "scenarios", folder, name + ".yaml"), out)
                metrics = phase_metrics(s)
                status = s["status"] if s["status"] == "ok" else f'{s["status"]} at t = {s.get("failed_at", s["t_end"]):g} s'
                for m in metrics:
                    if m is None:
                        continue
                    ph, err, settle, dur, peak = m
                    unit = "rad/m" if name == "problem_b_coil" else "rad"
                    if s["status"] != "ok":
                        st = "—"
                    else:
                        st = f"{settle:.2f}" if settle < dur - 1e-9 else f"> {dur:g} (not settled)"
                    print(f"| {title} | {ph} | {plant} | {status} | {err:.3g} {unit} | {st} | {peak:.3g} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
