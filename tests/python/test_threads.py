"""Parallel runs: run_many and rollout on threads (the GIL released) give the results of one thread, and the threads
run at once. ctest runs this file alone (RUN_SERIAL): running at once needs both cores.

What is asserted is concurrency, the property of the binding: over a two-thread call the process uses more than 1.5
s of CPU per second of wall time (a call that held the GIL would use 1). The speedup itself depends on the
hardware: on CI two vCPUs gave 1.16x where this machine's two cores give 2x (hyperthreads of one core, or a busy
host), so it is reported, not asserted."""
import os
import time

import numpy as np
import pytest

import tentacle

# timing means nothing under the sanitizer build (python/CMakeLists.txt sets this): results are still checked
TIMED = (os.cpu_count() or 1) >= 2 and not os.environ.get("TENTACLE_SANITIZED")


def test_run_many_equals_run_and_does_not_depend_on_threads():
    specs = [tentacle.Scenario.default().set("output.snapshots", []).set("phases[0].duration", 0.3).set("controller.k1", k) for k in (10, 20, 30, 40)]
    one = tentacle.run_many(specs, threads=1)
    two = tentacle.run_many(specs, threads=2)
    for a, b, s in zip(one, two, specs):
        np.testing.assert_array_equal(a.rows, b.rows)
        np.testing.assert_array_equal(a.rows, tentacle.run(s, progress=False).rows)
    assert not np.array_equal(one[0].rows, one[3].rows)


def test_run_many_names_the_bad_spec():
    good = tentacle.Scenario.default()
    bad = tentacle.Scenario.default().set("plant.theta.EI", -1)
    with pytest.raises(tentacle.ScenarioError) as e:
        tentacle.run_many([good, bad])
    assert str(e.value).startswith("specs[1]:")
    assert "plant.theta.EI = -1: must be > 0" in [str(p) for p in e.value.problems]


def timed(call, arg):
    """(wall seconds, process CPU seconds over all threads) of call(arg)"""
    w0, c0 = time.perf_counter(), time.process_time()
    call(arg)
    return time.perf_counter() - w0, time.process_time() - c0


def assert_concurrent(prepare, call):
    """call(prepare(), threads): the same work on 1 and on 2 threads, each on fresh input from prepare() (made
    outside the timing). Best of 3, so a moment of load elsewhere does not decide: the two-thread call keeps both
    cores busy (CPU / wall > 1.5); the one-thread call does not (< 1.3, the check that CPU time measures what it
    should)."""
    call(prepare(), 1)  # warm up
    busy1, busy2, speedup = float("inf"), 0.0, 0.0
    for _ in range(3):
        w1, c1 = timed(lambda x: call(x, 1), prepare())
        w2, c2 = timed(lambda x: call(x, 2), prepare())
        busy1, busy2, speedup = min(busy1, c1 / w1), max(busy2, c2 / w2), max(speedup, w1 / w2)
    assert w1 > 0.03, w1  # enough work to time
    assert busy1 < 1.3, (busy1, busy2, speedup)
    assert busy2 > 1.5, (busy1, busy2, speedup)
    print(f"cores busy: {busy1:.2f} on one thread, {busy2:.2f} on two; speedup {speedup:.2f}x")


def test_run_many_runs_its_threads_at_once():
    """Independent runs on 2 threads against 1 (the GIL released)."""
    if not TIMED:
        pytest.skip("one core, or the sanitizer build")
    specs = [tentacle.Scenario.default().set("output.snapshots", []).set("phases[0].duration", 2.0) for _ in range(8)]
    assert_concurrent(lambda: specs, lambda x, threads: tentacle.run_many(x, threads=threads))


def test_rollout_equals_stepping_one_by_one_and_runs_its_threads_at_once():
    spec = tentacle.Scenario.default().set("output.snapshots", [])
    model = tentacle.compile(spec)
    datas = [model.make_data() for _ in range(4)]
    for i, d in enumerate(datas):  # different starts
        x = d.get_state()
        x[model.n_nodes // 2] += 0.01 * i
        d.set_state(x)
    ref = [d.copy() for d in datas]
    statuses = tentacle.rollout(model, datas, nstep=1500, threads=2)
    assert statuses == [tentacle.Status.running] * 4
    for d, r in zip(datas, ref):
        tentacle.step(model, r, nstep=1500)
        np.testing.assert_array_equal(d.get_state(), r.get_state())
    assert not np.array_equal(datas[0].get_state(), datas[3].get_state())
    if not TIMED:
        return
    # 16 fresh copies a call (a finished data steps no more): 2400 steps, short of the scenario's end
    assert_concurrent(lambda: [d.copy() for d in ref * 4],
                      lambda batch, threads: tentacle.rollout(model, batch, nstep=2400, threads=threads))


def test_run_many_checks_every_controller_before_running(tmp_path):
    good = tentacle.Scenario.default().set("phases[0].duration", 0.05).set("output.snapshots", [])
    external = good.copy().set("controller.kind", "external").set("controller.timing", "sampled") \
        .set("controller.rate_hz", 100)
    with pytest.raises(ValueError, match=r"specs\[1\]: controller: the phases 'sequence1' have controller.kind = external"):
        tentacle.run_many([good, external], out=[tmp_path / "a", tmp_path / "b"])
    assert not (tmp_path / "a").exists()  # nothing ran
