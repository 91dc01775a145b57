"""Sweeps from Python (tentacle.sweep, SweepPlan, run_sweep, merge_sweep; docs/sweeps.md): a tiny sweep (a 2 x 2
gain grid x 2 draws of EI, 0.2 s phases on the default scenario, no snapshots: 8 tasks of 200 steps) gives the
same results.csv bytes on 1 and 2 threads, through out=DIR, through the CLI's `tentacle sweep`, through
run_sweep's process pool and on two Dask worker processes; bad sweeps raise ScenarioError naming every problem;
every file of scenarios/sweeps/ is a valid sweep.
"""

import os
import pickle
import subprocess

import numpy as np
import pytest

import tentacle

TINY = """name: tiny
set:
  output.snapshots: []
  phases[0].duration: 0.2
axes:
  - {path: controller.k1, values: [10, 20]}
  - {path: controller.k2, values: [4, 8]}
random:
  samples: 2
  draws:
    - {path: plant.theta.EI, dist: uniform, low: 0.09, high: 0.11}
seed: 5
metrics: [status, message, final_error, settling_time, peak_torque, certificate, unmodelled]
"""


@pytest.fixture(scope="module")
def tiny(tmp_path_factory):
    path = tmp_path_factory.mktemp("sweep") / "tiny.yaml"
    path.write_text(TINY)
    return str(path)


@pytest.fixture(scope="module")
def reference(tiny):
    """The table on one thread."""
    return tentacle.sweep(tiny, threads=1)


def test_plan_expands_the_grid_and_the_draws(tiny):
    plan = tentacle.SweepPlan.load(tiny)
    assert (plan.n_tasks, plan.n_grid, plan.n_samples, len(plan)) == (8, 4, 2, 8)
    assert plan.name == "tiny" and len(plan.fingerprint) == 16
    assert plan.header[:5] == ["task", "controller.k1", "controller.k2", "plant.theta.EI", "seed"]
    assert "cert.sequence1.theta.corrected" in plan.header and "unmodelled.sequence1" in plan.header
    # task 3 = grid point 1 (k1 = 10, k2 = 8: the last axis fastest), sample 1
    ov = plan.overrides(3)
    assert ov[:4] == ["output.snapshots=[]", "phases[0].duration=0.2", "controller.k1=10", "controller.k2=8"]
    assert ov[4].startswith("plant.theta.EI=") and ov[5].startswith("seed=")
    assert plan.overrides(1)[4] == ov[4]  # the same draws at every grid point
    with pytest.raises(IndexError):
        plan.overrides(8)
    with pytest.raises(IndexError):
        plan.run_task(8)
    line = plan.run_task(3)
    assert line.startswith("3,10,8,") and line.endswith("\n")


def test_results_as_numpy(reference):
    r = reference
    assert len(r) == 8 and r.columns[0] == "task"
    assert r["task"].dtype == np.float64 and list(r["task"]) == list(range(8))
    assert list(r["controller.k1"]) == [10, 10, 10, 10, 20, 20, 20, 20]
    assert r["status"].dtype.kind == "U" and set(r["status"]) == {"finished"}
    assert np.isfinite(r["final_error.sequence1"]).all()
    assert set(r["cert.sequence1.theta.printed"]) <= {0.0, 1.0}
    assert r.csv.startswith(",".join(r.columns) + "\n") and r.csv.count("\n") == 9
    with pytest.raises(KeyError, match="not a column"):
        r["no_such_column"]
    try:
        import pandas  # noqa: F401
    except ImportError:
        with pytest.raises(ImportError, match="pandas"):
            r.to_pandas()
    else:
        df = r.to_pandas()
        assert list(df.columns) == r.columns and len(df) == 8


def test_threads_give_the_same_bytes(tiny, reference):
    assert tentacle.sweep(tiny, threads=2).csv == reference.csv
    assert tentacle.sweep(tentacle.SweepPlan.load(tiny), threads=3).csv == reference.csv


def test_the_clis_results_are_the_same_bytes(tiny, reference, cli, tmp_path):
    out = tmp_path / "cli"
    p = subprocess.run([cli, "sweep", tiny, "--out", str(out), "--jobs", "2"], capture_output=True, text=True,
                       timeout=300)
    assert p.returncode == 0, p.stderr
    assert (out / "results.csv").read_bytes() == reference.csv.encode()
    # and the merge of that directory from Python says so
    m = tentacle.merge_sweep(out)
    assert m["written"] and m["n_tasks"] == 8 and m["present"] == 8 and not m["missing"]
    assert m["statuses"] == {"finished": 8}


def test_out_dir_writes_the_clis_files_and_resumes(tiny, reference, tmp_path):
    out = tmp_path / "py"
    r = tentacle.sweep(tiny, threads=2, out=out)
    assert r.csv == reference.csv and r.out == str(out)
    assert (out / "results.csv").read_bytes() == reference.csv.encode()
    for f in ("sweep.yaml", "base.yaml", "manifest.json", "shards/shard-0-of-1.csv"):
        assert (out / f).is_file(), f
    journal = (out / "shards" / "shard-0-of-1.csv").read_text()
    again = tentacle.sweep(tiny, threads=2, out=out)  # every task done: nothing runs, nothing is appended
    assert again.csv == reference.csv
    assert (out / "shards" / "shard-0-of-1.csv").read_text() == journal
    # another sweep into the same directory is refused
    other = tmp_path / "other.yaml"
    other.write_text(TINY.replace("seed: 5", "seed: 6"))
    with pytest.raises(tentacle.ScenarioError, match="another sweep"):
        tentacle.sweep(str(other), threads=1, out=out)


def test_run_sweep_pool_and_shards(tiny, reference, tmp_path):
    out = tmp_path / "pool"
    o0 = tentacle.run_sweep(tiny, out, jobs=2, shard=(0, 2))
    assert o0["shard_tasks"] == 4 and o0["ran"] == 4 and not o0["merged"]
    o1 = tentacle.run_sweep(tiny, out, jobs=1, shard=(1, 2))
    assert o1["merged"] and o1["crashed"] == 0
    assert (out / "results.csv").read_bytes() == reference.csv.encode()
    with pytest.raises(ValueError, match="shard"):
        tentacle.run_sweep(tiny, out, shard=(2, 2))
    with pytest.raises(ValueError, match="jobs"):
        tentacle.run_sweep(tiny, out, jobs=0)


def test_a_plan_pickles_as_its_source(tiny):
    plan = tentacle.SweepPlan.load(tiny)
    back = pickle.loads(pickle.dumps(plan))
    assert back.fingerprint == plan.fingerprint and back.header == plan.header
    text = tentacle.SweepPlan.from_text(TINY, os.path.dirname(tiny), "tiny")
    assert text.fingerprint == plan.fingerprint  # the same bytes, the same base: the same sweep
    assert pickle.loads(pickle.dumps(text)).fingerprint == plan.fingerprint


def test_a_bad_sweep_raises_every_problem():
    bad = """axes:
  - {path: controller.k11, values: [1, 2]}
  - {path: controller.k2, values: []}
random:
  samples: 3
  draws:
    - {path: plant.theta.EI, dist: normal, mean: 0.1, std: -1}
"""
    with pytest.raises(tentacle.ScenarioError) as e:
        tentacle.SweepPlan.from_text(bad, "", "bad")
    fields = {p.field for p in e.value.problems}
    assert "random.draws[0].std" in fields, e.value.problems
    assert any(p.field.startswith("axes[1]") for p in e.value.problems), e.value.problems
    with pytest.raises(tentacle.ScenarioError) as e:
        tentacle.SweepPlan.from_text("axes:\n  - {path: controller.k11, values: [1, 2]}\n", "", "bad")
    assert [(p.field, p.value) for p in e.value.problems] == [("axes[0].path", "controller.k11")]
    assert "did you mean 'k1'" in e.value.problems[0].rule
    with pytest.raises(tentacle.ScenarioError, match="cannot read"):
        tentacle.sweep("/nonexistent/sweep.yaml")
    with pytest.raises(TypeError, match="sweep file path"):
        tentacle.sweep(42)


def test_every_sweep_in_scenarios_loads(source_dir):
    files = sorted((source_dir / "scenarios" / "sweeps").glob("*.yaml"))
    assert {f.name for f in files} >= {"seq1_gain_map.yaml", "experiment_monte_carlo.yaml", "sampled_rate.yaml"}
    for f in files:
        plan = tentacle.SweepPlan.load(str(f))
        assert plan.n_tasks >= 1 and plan.name == f.stem


# ---- Dask: one LocalCluster of two worker processes for the module (seconds of start-up) ----------------------
@pytest.fixture(scope="module")
def dask_client():
    import distributed  # a test dependency (scripts/install-deps.sh --test): missing, the Dask tests fail
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None)
    client = distributed.Client(cluster)
    yield client
    client.close()
    cluster.close()


def test_dask_gives_the_same_bytes(tiny, reference, dask_client, tmp_path):
    assert tentacle.sweep(tiny, client=dask_client).csv == reference.csv
    # a plan from text travels with its text (no shared file needed), and out= writes the CLI's files
    plan = tentacle.SweepPlan.from_text(TINY, os.path.dirname(tiny), "tiny")
    r = tentacle.sweep(plan, client=dask_client, out=tmp_path / "dask")
    assert r.csv == reference.csv
    assert (tmp_path / "dask" / "results.csv").read_bytes() == reference.csv.encode()
    # the cluster had its two worker processes
    assert len(dask_client.scheduler_info()["workers"]) == 2


SLOW = """set:
  output.snapshots: []
  phases[0].duration: 0.2
  integrator.dt: 1.0e-5
axes:
  - {path: controller.k1, linspace: [10, 30, 12]}
metrics: [status, final_error]
"""

_INTERRUPTED = """import sys, tentacle
try:
    if sys.argv[1] == "threads":
        tentacle.sweep(sys.argv[2], threads=1, out=sys.argv[3])
    else:
        tentacle.run_sweep(sys.argv[2], sys.argv[3], jobs=1)
    print("completed")
except KeyboardInterrupt:
    print("interrupted")
"""


@pytest.mark.parametrize("runner", ["threads", "pool"])
def test_ctrl_c_stops_and_a_rerun_resumes(runner, tmp_path):
    import signal
    import sys
    import time

    sweep = tmp_path / "slow.yaml"
    sweep.write_text(SLOW)
    out = tmp_path / "out"
    journal = out / "shards" / "shard-0-of-1.csv"
    p = subprocess.Popen([sys.executable, "-c", _INTERRUPTED, runner, str(sweep), str(out)], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True, env=os.environ)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and p.poll() is None:  # a first task recorded (header lines + one)
        if journal.is_file() and len(journal.read_text().splitlines()) >= 3:
            break
        time.sleep(0.02)
    p.send_signal(signal.SIGINT)
    stdout, stderr = p.communicate(timeout=120)
    assert p.returncode == 0 and stdout.strip() == "interrupted", stderr
    done = len(journal.read_text().splitlines()) - 2
    assert 1 <= done < 12 and not (out / "results.csv").exists()
    # the rerun runs only the rest, and the table is the one of an uninterrupted run
    again = tentacle.sweep(str(sweep), threads=2, out=out)
    assert len(journal.read_text().splitlines()) - 2 == 12
    assert again.csv == tentacle.sweep(str(sweep), threads=2).csv


def test_run_task_releases_the_gil(tmp_path):
    """While a task runs on another thread, this thread runs Python (the GIL is released for the whole task)."""
    import threading

    plan = tentacle.SweepPlan.from_text(SLOW.replace("phases[0].duration: 0.2", "phases[0].duration: 1.0"),
                                        str(tmp_path), "slow")
    t = threading.Thread(target=plan.run_task, args=(0,))
    count = 0
    t.start()
    while t.is_alive():
        count += 1
    t.join()
    assert count > 10000, count  # with the GIL held for the task, this loop would hardly run
