"""Parallel runs: run_many and rollout on threads (the GIL released) give the results of one thread, faster.
ctest runs this file alone (RUN_SERIAL): the speedup needs both cores."""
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


def test_run_many_is_faster_on_two_threads():
    """Independent runs on 2 threads against 1 (the GIL released): measurably faster on 2 cores (best of 3, so a
    moment of load elsewhere does not decide)."""
    if not TIMED:
        pytest.skip("one core, or the sanitizer build")
    specs = [tentacle.Scenario.default().set("output.snapshots", []).set("phases[0].duration", 1.0) for _ in range(4)]
    tentacle.run_many(specs[:1], threads=1)  # warm up
    t1 = t2 = float("inf")
    for _ in range(3):
        t0 = time.perf_counter()
        tentacle.run_many(specs, threads=1)
        t1 = min(t1, time.perf_counter() - t0)
        t0 = time.perf_counter()
        tentacle.run_many(specs, threads=2)
        t2 = min(t2, time.perf_counter() - t0)
    assert t1 / t2 > 1.3, (t1, t2)


def test_rollout_equals_stepping_one_by_one_and_is_faster():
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
    t1 = t2 = float("inf")
    for _ in range(3):
        batch = [d.copy() for d in ref + ref]
        t0 = time.perf_counter()
        tentacle.rollout(model, batch, nstep=2400, threads=1)
        t1 = min(t1, time.perf_counter() - t0)
        batch = [d.copy() for d in ref + ref]
        t0 = time.perf_counter()
        tentacle.rollout(model, batch, nstep=2400, threads=2)
        t2 = min(t2, time.perf_counter() - t0)
    assert t1 / t2 > 1.3, (t1, t2)


def test_run_many_checks_every_controller_before_running(tmp_path):
    good = tentacle.Scenario.default().set("phases[0].duration", 0.05).set("output.snapshots", [])
    external = good.copy().set("controller.kind", "external").set("controller.timing", "sampled") \
        .set("controller.rate_hz", 100)
    with pytest.raises(ValueError, match=r"specs\[1\]: controller: the phases 'sequence1' have controller.kind = external"):
        tentacle.run_many([good, external], out=[tmp_path / "a", tmp_path / "b"])
    assert not (tmp_path / "a").exists()  # nothing ran
