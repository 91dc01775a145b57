#!/usr/bin/env python3
"""The Python package's costs (docs/python.md, "Benchmarks"), on the real paths:

  step overhead   tentacle.step(model, data) called once per step from Python, against the same steps taken
                  inside C++ (tentacle.step(model, data, nstep=K): one call, the loop in C++), N = 96 nodes;
                  overhead per call = the difference per step (goal <= 1 us)
  run vs CLI      tentacle.run(spec, out=DIR) against `tentacle run --out DIR --quiet` on Sequence 1 (the default,
                  4 s); both write the same run directory (goal: within 5 %). Two CLI figures: the whole process
                  (exec, YAML, validation too) and the same work as the Python call inside it (its summary.json
                  wall_seconds: compile, run, files)
  controller      the film law (4.5) at 1 kHz on the vertebra chain (the experiment's Step 1), written in Python
                  (controller.kind external) against the built-in law: the difference per call is the cost
                  of a call
  run_many        8 independent Sequence 1 runs on 1 and on 2 threads (the GIL released): the speedup

Each figure is the median of --repeat runs (after one warm-up), wall time, with the load average printed:
numbers on a loaded machine are not meaningful.

    PYTHONPATH=build/python /usr/bin/python3 bench/python_benchmark.py [--repeat 15] [--cli build/tentacle]
"""
import argparse
import json
import os
import shutil
import statistics
import subprocess
import tempfile
import time

import tentacle


def median_time(fn, repeat):
    fn()
    out = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        out.append(time.perf_counter() - t0)
    return statistics.median(out)


class Zero(tentacle.Controller):
    def compute(self, t, r):
        return 0.0


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeat", type=int, default=15)
    ap.add_argument("--cli", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "build", "tentacle"))
    args = ap.parse_args()
    print(f"tentacle {tentacle.__version__}, load average {os.getloadavg()[0]:.2f}, {os.cpu_count()} cores")

    # ---- step overhead -------------------------------------------------------------------------------------
    spec = tentacle.Scenario.default()
    model = tentacle.compile(spec)
    k = 2000

    def steps_python():
        data = model.make_data()
        step, m = tentacle.step, model
        for _ in range(k):
            step(m, data)

    def steps_cpp():
        data = model.make_data()
        tentacle.step(model, data, nstep=k)

    def make_only():
        model.make_data()

    t_make = median_time(make_only, args.repeat)
    t_py = (median_time(steps_python, args.repeat) - t_make) / k
    t_cpp = (median_time(steps_cpp, args.repeat) - t_make) / k
    print(f"step, N = {model.n_nodes - 1}: from Python {t_py * 1e6:.3f} us per call, in C++ {t_cpp * 1e6:.3f} us per "
          f"step: overhead {(t_py - t_cpp) * 1e6:.3f} us per call (goal <= 1 us)")

    # ---- tentacle.run against the CLI -------------------------------------------------------------------------
    tmp = tempfile.mkdtemp(prefix="tentacle-bench-")
    try:
        def py_run():
            tentacle.run(spec, out=os.path.join(tmp, "py"), progress=False, force=True)

        cli_inside = []

        def cli_run():
            subprocess.run([args.cli, "run", "--out", os.path.join(tmp, "cli"), "--quiet", "--force"], check=True)
            with open(os.path.join(tmp, "cli", "summary.json")) as f:
                cli_inside.append(json.load(f)["wall_seconds"])  # the CLI's own compile + run + files

        t_run, t_cli = median_time(py_run, args.repeat), median_time(cli_run, args.repeat)
        t_in = statistics.median(cli_inside)
        t_mem = median_time(lambda: tentacle.run(spec, progress=False), args.repeat)
        print(f"Sequence 1 into a run directory: tentacle.run {t_run * 1e3:.1f} ms; tentacle run: {t_cli * 1e3:.1f} ms "
              f"as a process, {t_in * 1e3:.1f} ms inside it (its summary.json wall_seconds: compile, run, files; not the final publish): "
              f"ratio {t_run / t_in:.3f} to the same work in the CLI (goal <= 1.05); in memory {t_mem * 1e3:.1f} ms")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)

    # ---- a Python controller at 1 kHz -------------------------------------------------------------------------
    # the experiment's Step 1 on the vertebra chain (film law (4.5) at 1 kHz): the built-in law against the same law
    # in Python (a Theorem 1 or 2 law sampled on the PDE at the paper's gains is unstable: the ideal analogue law)
    here = os.path.dirname(os.path.abspath(__file__))
    exp = tentacle.Scenario.load(os.path.join(here, "..", "scenarios", "paper", "experiment.yaml"))
    exp.set("output.snapshots", []).set("phases", [{"name": "step1", "duration": 2.0, "locked": [2],
                                                     "controller": {"film_segment": 1, "kappa_tip": [1.4, 0.0]}}])
    design = tentacle.run(exp, progress=False).summary["scenario"]["phases"][0]

    class FilmLaw(tentacle.Controller):
        def __init__(self, tau_d, kd, k1, k2):
            self.tau_d, self.kd, self.k1, self.k2 = tau_d, kd, k1, k2

        def compute(self, t, r):
            return self.tau_d + self.k1 * (self.kd - r.film_kappa[0]) - self.k2 * r.film_kappa_rate[0]

    external = exp.copy().set("phases[0].controller.kind", "external")
    m_builtin, m_ext = tentacle.compile(exp), tentacle.compile(external)
    law = FilmLaw(design["tau_d"][0], design["target_kappa"][0], exp.controller.k1[0], exp.controller.k2[0])
    calls = m_ext.total_steps  # one call per step at 1 kHz, dt = 1 ms

    def run_builtin():
        tentacle.step(m_builtin, m_builtin.make_data(), nstep=m_builtin.total_steps)

    def run_python():
        tentacle.step(m_ext, m_ext.make_data(controller=law), nstep=m_ext.total_steps)

    t_b, t_p = median_time(run_builtin, args.repeat), median_time(run_python, args.repeat)
    print(f"Python controller at 1 kHz on the chain: {(t_p - t_b) / calls * 1e6:.2f} us per call more than the "
          f"built-in law ({calls} calls; run {t_p * 1e3:.1f} ms against {t_b * 1e3:.1f} ms)")

    # ---- run_many -------------------------------------------------------------------------------------------------
    specs = [spec.copy().set("controller.k1", 10 + i) for i in range(8)]
    reps = max(5, args.repeat // 2)
    t0 = median_time(lambda: [tentacle.run(s, progress=False) for s in specs], reps)
    t1 = median_time(lambda: tentacle.run_many(specs, threads=1), reps)
    t2 = median_time(lambda: tentacle.run_many(specs, threads=2), reps)
    print(f"run_many, 8 runs of Sequence 1 in memory: one tentacle.run after another {t0 * 1e3:.0f} ms, run_many on 1 "
          f"thread {t1 * 1e3:.0f} ms, on 2 threads {t2 * 1e3:.0f} ms: speedup {t1 / t2:.2f} on {os.cpu_count()} cores")

if __name__ == "__main__":
    main()
