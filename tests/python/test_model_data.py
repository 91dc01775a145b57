"""Model and Data from Python: views without copies, read-only, alive as long as they are used; step, copy,
reset, state get/set; misuse raises with expected vs got."""
import gc

import numpy as np
import pytest

import tentacle


def short(path=None, **sets):
    spec = tentacle.Scenario.load(path) if path else tentacle.Scenario.default()
    spec.set("phases[0].duration", 0.2).set("output.snapshots", [])
    for k, v in sets.items():
        spec.set(k.replace("__", "."), v)
    return spec


def test_views_are_live_read_only_and_not_copies():
    model = tentacle.compile(short())
    data = model.make_data()
    theta = data.theta
    assert theta.shape == (model.n_nodes,)
    assert not theta.flags.writeable
    with pytest.raises(ValueError):
        theta[0] = 1.0
    assert np.shares_memory(theta, data.theta)  # the same memory each time: a view of the C++ state
    before = theta.copy()
    assert tentacle.step(model, data, nstep=50) == tentacle.Status.running
    assert data.step == 50 and data.t == pytest.approx(50 * model.dt)
    assert not np.array_equal(theta, before)    # the view follows the data
    np.testing.assert_array_equal(theta, data.get_state()[: model.n_nodes])


def test_a_view_keeps_its_data_alive():
    model = tentacle.compile(short())
    data = model.make_data()
    tentacle.step(model, data, nstep=20)
    theta, y = data.theta, data.readings.y[0]
    expect_theta, expect_y = theta.copy(), y.copy()
    del data, model
    gc.collect()
    np.testing.assert_array_equal(theta, expect_theta)
    np.testing.assert_array_equal(y, expect_y)


def test_a_data_of_another_model_raises():
    m1, m2 = tentacle.compile(short()), tentacle.compile(short())
    d1 = m1.make_data()
    with pytest.raises(ValueError, match="expected a Data made by this model"):
        tentacle.step(m2, d1)
    with pytest.raises(ValueError, match="nstep: expected >= 1, got 0"):
        tentacle.step(m1, d1, nstep=0)


def test_step_matches_run_and_positions_match_shapes(source_dir):
    spec = short()
    spec.set("output.snapshots", [0.2])
    result = tentacle.run(spec, progress=False)
    model = tentacle.compile(spec)
    data = model.make_data()
    status = tentacle.step(model, data, nstep=model.total_steps + 5)  # stops at the end
    assert status == tentacle.Status.finished and data.step == model.total_steps
    assert tentacle.step(model, data) == tentacle.Status.finished
    v = data.values()
    assert v["tip_x"] == result["tip_x"][-1] and v["tau_theta"] == result["tau_theta"][-1]
    snap = result.shapes[result.shapes[:, 0] == 0.2]
    np.testing.assert_array_equal(data.positions, snap[:, 4:7])
    np.testing.assert_array_equal(data.shape, snap[:, 1:9])
    assert data.positions.shape == (model.n_samples, 3) and data.curvature.shape == (model.n_samples, 2)


def test_copy_continues_bit_for_bit_and_reset_restarts():
    model = tentacle.compile(short())
    data = model.make_data()
    tentacle.step(model, data, nstep=40)
    branch = data.copy()
    tentacle.step(model, data, nstep=60)
    tentacle.step(model, branch, nstep=60)
    np.testing.assert_array_equal(data.get_state(), branch.get_state())
    assert branch.t == data.t
    fresh = model.make_data()
    theta = data.theta
    data.reset()
    assert data.t == 0.0 and data.step == 0
    np.testing.assert_array_equal(data.get_state(), fresh.get_state())
    np.testing.assert_array_equal(theta, fresh.theta)  # the old view still sees the data


def test_state_round_trip_and_errors():
    model = tentacle.compile(short())
    data = model.make_data()
    tentacle.step(model, data, nstep=30)
    x = data.get_state()
    assert x.shape == (model.state_size,)
    other = model.make_data()
    other.set_state(x)
    np.testing.assert_array_equal(other.get_state(), x)
    np.testing.assert_array_equal(other.theta, data.theta)
    with pytest.raises(ValueError, match=rf"set_state: expected shape \({model.state_size},\), got \(3,\)"):
        other.set_state(np.zeros(3))
    with pytest.raises(TypeError, match="set_state: expected a float array"):
        other.set_state("abc")
    bad = x.copy()
    bad[2] = np.nan
    with pytest.raises(ValueError, match="expected finite values, got nan at index 2"):
        other.set_state(bad)


def test_readings_are_what_the_sensors_deliver():
    model = tentacle.compile(short())
    data = model.make_data()
    tentacle.step(model, data, nstep=10)
    r = data.readings
    assert len(r.y) == model.n_channels and r.y[0].shape == (model.n_sensors,)
    assert r.t <= data.t
    assert not r.y[0].flags.writeable
    assert np.shares_memory(r.y[0], data.readings.y[0])


def test_chain_views(source_dir):
    spec = tentacle.Scenario.load(source_dir / "scenarios" / "paper" / "experiment.yaml")
    spec.set("phases[0].duration", 0.05).set("phases[1].duration", 0.01).set("phases[2].duration", 0.01)
    spec.set("output.snapshots", [0.0])
    model = tentacle.compile(spec)
    assert model.plant == "chain"
    data = model.make_data()
    assert data.joint_q.shape == data.joint_v.shape and data.pressure.shape == (2,)
    assert data.theta.shape == (model.n_samples,) == (24,)
    snap = tentacle.run(spec, progress=False).shapes
    np.testing.assert_array_equal(data.positions, snap[:, 4:7])  # the t = 0 snapshot of shapes.csv
    tentacle.step(model, data, nstep=20)
    assert data.readings.film_kappa.shape == (model.n_films,) == (2,)
    np.testing.assert_array_equal(data.readings.film_kappa, [data.values()["film0_kappa"], data.values()["film1_kappa"]])


def test_set_state_from_a_list_says_expected_vs_got():
    model = tentacle.compile(short())
    data = model.make_data()
    with pytest.raises(ValueError, match=rf"set_state: expected shape \({model.state_size},\), got \(3,\)"):
        data.set_state([1.0, 2.0, 3.0])
    with pytest.raises(ValueError, match=r"got \(2, 2\)"):
        data.set_state([[1.0, 2.0], [3.0, 4.0]])


def test_one_data_steps_on_one_thread_at_a_time():
    import threading
    import time
    spec = tentacle.Scenario.default().set("output.snapshots", []).set("phases[0].duration", 1001.0) \
        .set("output.sample_every", 0.1)
    model = tentacle.compile(spec)
    data = model.make_data()
    worker = threading.Thread(target=lambda: tentacle.step(model, data, nstep=1_000_000))
    worker.start()
    time.sleep(0.1)  # the worker steps for about a second, the GIL released
    with pytest.raises(RuntimeError, match="data: in use by another step or rollout"):
        tentacle.step(model, data)
    worker.join()
    assert data.step == 1_000_000
    with pytest.raises(ValueError, match=r"datas\[0\] and datas\[1\] are the same Data"):
        tentacle.rollout(model, [data, data], nstep=1)


def test_ctrl_c_stops_step_and_rollout(tmp_path):
    import subprocess
    import sys
    import textwrap
    script = textwrap.dedent("""
        import os, signal, threading, tentacle
        spec = tentacle.Scenario.default().set("output.snapshots", []).set("phases[0].duration", 1000.0)
        model = tentacle.compile(spec)
        for what in ("step", "rollout"):
            datas = [model.make_data() for _ in range(2)]
            threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT)).start()
            try:
                if what == "step":
                    tentacle.step(model, datas[0], nstep=10**8)
                else:
                    tentacle.rollout(model, datas, nstep=10**8, threads=2)
                print(what, "ran to the end")
            except KeyboardInterrupt:
                print(what, "interrupted", datas[0].step < 10**6)
        """)
    p = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    assert p.stdout.split("\n")[:2] == ["step interrupted True", "rollout interrupted True"]
