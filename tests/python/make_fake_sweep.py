"""Writes synthetic sweep directories (docs/sweeps.md: manifest.json, results.csv, sweep.yaml, base.yaml) for the
figure tests: made-up numbers in the layout `tentacle sweep` writes, so the figures are tested apart from the
simulator.

    gain_map_dir(path)      two crossed axes controller.k1 (linspace) x controller.k2 (logspace), 2 samples each
                            of one draw; settling time, final error, certificates, unmodelled; some runs diverged
    monte_carlo_dir(path)   no axes; 60 random draws of two parameters; two phases
"""

import csv
import json
import math
import os
import random

_BASE = """name: fake
controller:
  kind: theorem1
  M: 10.0
phases:
  - name: "{p0}"
    controller: {{kind: theorem1, M: 10.0}}
{more}"""


def _write(path, name, header, rows, sweep_yaml, phases):
    os.makedirs(os.path.join(path, "shards"), exist_ok=True)
    with open(os.path.join(path, "manifest.json"), "w") as f:
        json.dump({"fingerprint": "0123456789abcdef", "name": name, "n_tasks": len(rows), "columns": header}, f)
    with open(os.path.join(path, "results.csv"), "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(header)
        w.writerows(rows)
    with open(os.path.join(path, "sweep.yaml"), "w") as f:
        f.write(sweep_yaml)
    more = "".join(f'  - name: "{p}"\n    controller: {{kind: theorem1, M: 10.0}}\n' for p in phases[1:])
    with open(os.path.join(path, "base.yaml"), "w") as f:
        f.write(_BASE.format(p0=phases[0], more=more))
    return path


def _cell(x):
    return "" if x is None or (isinstance(x, float) and math.isnan(x)) else repr(x) if isinstance(x, float) else str(x)


def gain_map_dir(path):
    rng = random.Random(1)
    k1s = [5.0 * i for i in range(13)]
    k2s = [10 ** (0.2 * j) for j in range(11)]
    ph = "sequence1"
    header = ["task", "controller.k1", "controller.k2", "plant.theta.EI", "seed", "status", "final_error." + ph,
              "initial_error." + ph, "settling_time." + ph, "cert.%s.theta.printed" % ph,
              "cert.%s.theta.corrected" % ph, "unmodelled." + ph]
    rows, task = [], 0
    for k1 in k1s:
        for k2 in k2s:
            for _ in range(2):
                ei = rng.uniform(0.09, 0.11)
                diverged = k2 < 1.6 and k1 > 40
                st = None if diverged or k1 < 4 else 4.0 / (1 + 0.1 * k1) * (1 + 2.0 / k2)
                fe = None if diverged else -2.69 * math.exp(-0.05 * k1 * (1 + k2 / 20)) * (1 + 0.1 * (ei - 0.1))
                printed = int(k1 + 10 * k2 > 40)
                corrected = int(k2 > 10 and k1 > 10)
                rows.append([task, _cell(k1), _cell(k2), _cell(ei), 1000 + task, "diverged" if diverged else "finished",
                             _cell(fe), _cell(-2.69), _cell(st), printed, corrected,
                             _cell(None if diverged else 3.0 + 0.2 * k2 + rng.random())])
                task += 1
    spec = ("axes:\n  - {path: controller.k1, linspace: [0, 60, 13]}\n  - {path: controller.k2, logspace: [0, 2, 11]}\n"
            "random:\n  samples: 2\n  draws:\n    - {path: plant.theta.EI, dist: uniform, low: 0.09, high: 0.11}\n")
    return _write(path, "fake_gain_map", header, rows, spec, [ph])


def monte_carlo_dir(path):
    rng = random.Random(2)
    phases = ["step1", "step2"]
    draws = ["plant.chain.EI", "plant.chain.joint_damping"]
    header = ["task"] + draws + ["seed", "status", "message"]
    for p in phases:
        header += ["initial_error." + p, "final_error." + p, "settling_time." + p, "unmodelled." + p]
    rows = []
    for t in range(60):
        ei, b = rng.lognormvariate(math.log(1.5), 0.1), rng.uniform(0.5, 1.0)
        failed = t == 7
        row = [t, _cell(ei), _cell(b), 5000 + t, "diverged" if failed else "finished",
               "an angle exceeded, at t = 1, s" if failed else "ran to the end"]
        for k, p in enumerate(phases):
            e0 = [1.4, -2.25][k]
            fe = None if failed else e0 * 0.01 * rng.gauss(1.0, 1.5) * (ei / 1.5)
            row += [_cell(e0), _cell(fe), _cell(None if failed else rng.uniform(0.5, 3)),
                    _cell(None if failed else rng.uniform(2, 14))]
        rows.append(row)
    spec = ("random:\n  samples: 60\n  design: latin_hypercube\n  draws:\n"
            "    - {path: plant.chain.EI, dist: lognormal, median: 1.5, sigma: 0.1}\n"
            "    - {path: plant.chain.joint_damping, dist: uniform, low: 0.5, high: 1.0}\n")
    return _write(path, "fake_monte_carlo", header, rows, spec, phases)
