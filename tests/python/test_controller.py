"""Your own controller from Python, on both plants: it sees the readings the built-in laws see (a Python copy
of law (4.5) reproduces the built-in run bit for bit), and what goes wrong in it is a status, not a crash."""
import json

import numpy as np
import pytest

import tentacle

COMMON = ("t", "phase", "tau_theta", "tau_q", "tip_x", "tip_y", "tip_z", "kappa_tip_theta", "kappa_tip_q")


class TipLaw(tentacle.Controller):
    """Law (4.5) of Theorem 2, written again in Python: tau = tau_d + K1 (kappa_d - kappa_m) - K2 kappa_m_t."""

    def __init__(self, tau_d, k1, k2, kappa_d, film=None):
        self.tau_d, self.k1, self.k2, self.kappa_d, self.film = tau_d, k1, k2, kappa_d, film
        self.calls = 0

    def compute(self, t, r):
        self.calls += 1
        if self.film is not None:  # the chain's thick-film sensor of segment `film` (theta only)
            k = self.film - 1
            return self.tau_d[0] + self.k1[0] * (self.kappa_d[0] - r.film_kappa[k]) - self.k2[0] * r.film_kappa_rate[k]
        return [self.tau_d[c] + self.k1[c] * (self.kappa_d[c] - r.kappa_m[c]) - self.k2[c] * r.kappa_m_rate[c]
                for c in range(len(self.tau_d))]


def assert_same_columns(a, b, columns=COMMON):
    for c in columns:
        np.testing.assert_array_equal(a[c], b[c], err_msg=c)


def test_python_law_reproduces_theorem2_on_the_distributed_plant(source_dir):
    spec = tentacle.Scenario.load(source_dir / "scenarios" / "paper" / "problem_b_coil.yaml")
    # sampled, the tip-curvature law is unstable on the PDE at the paper's gains (the run warns of a ZOH spectral
    # radius of 1e4 and diverges in steps): small gains, no rate term, a short run
    spec.set("output.snapshots", []).set("phases[0].duration", 0.3).set("controller.timing", "sampled")
    spec.set("controller.rate_hz", 500).set("controller.k1", [0.1, 0.1]).set("controller.k2", [0.0, 0.0])
    spec.set("sensors.tip_curvature.sampling.rate_hz", 500)
    builtin = tentacle.run(spec, progress=False)
    assert builtin.finished
    design = builtin.summary["scenario"]["phases"][0]
    c = spec.controller
    law = TipLaw(design["tau_d"], c.k1, c.k2, design["target_kappa"])
    mine = spec.copy().set("controller.kind", "external")
    r = tentacle.run(mine, controller=law, progress=False)
    assert r.finished, r.message
    assert law.calls == 150  # control instants k = 0, 2, ..., 298 of the 300 steps (500 Hz at dt = 1 ms)
    assert_same_columns(builtin, r)


def test_python_law_reproduces_the_experiment_on_the_chain(source_dir):
    spec = tentacle.Scenario.load(source_dir / "scenarios" / "paper" / "experiment.yaml")
    spec.set("output.snapshots", []).set("phases[0].duration", 0.4).set("phases[1].duration", 0.05).set("phases[2].duration", 0.3)
    builtin = tentacle.run(spec, progress=False)
    assert builtin.finished
    laws = {}
    for i, name in ((0, "step1"), (2, "step2")):
        d = builtin.summary["scenario"]["phases"][i]
        laws[name] = TipLaw(d["tau_d"], spec.controller.k1, spec.controller.k2, d["target_kappa"],
                            film=spec.phases[i].controller.film_segment)
    mine = spec.copy().set("phases[0].controller.kind", "external").set("phases[2].controller.kind", "external")
    r = tentacle.run(mine, controller=laws, progress=False)
    assert r.finished, r.message
    assert_same_columns(builtin, r, COMMON + ("film0_kappa", "film1_kappa", "pressure0", "current_theta"))


class PID(tentacle.Controller):
    """A PID law of our own on the first thick film of the chain: drives its curvature to a target."""

    def __init__(self, target, kp=4.0, ki=8.0, kd=0.2, dt=1e-3):
        self.target, self.kp, self.ki, self.kd, self.dt = target, kp, ki, kd, dt
        self.integral = 0.0

    def compute(self, t, r):
        e = self.target - r.film_kappa[0]
        self.integral += e * self.dt
        return self.kp * e + self.ki * self.integral - self.kd * r.film_kappa_rate[0]

    def reset(self):
        self.integral = 0.0


def chain_pid_spec(source_dir, duration=3.0):
    spec = tentacle.Scenario.load(source_dir / "scenarios" / "paper" / "experiment.yaml")
    spec.set("output.snapshots", [])
    spec.set("phases", [{"name": "pid", "duration": duration, "locked": [2],
                         "controller": {"kind": "external", "rate_hz": 1000}}])
    return spec


def test_a_pid_of_our_own_reaches_its_target_on_the_chain(source_dir):
    spec = chain_pid_spec(source_dir)
    r = tentacle.run(spec, controller=PID(1.0), progress=False)
    assert r.finished, r.message
    film = r["film0_true"]
    assert abs(film[-1] - 1.0) < 0.05 * 1.0  # the integral term removes the offset
    assert abs(film[0]) < 1e-9


def test_step_with_a_python_controller_and_copy_branches_its_state(source_dir):
    spec = chain_pid_spec(source_dir, 0.2)
    model = tentacle.compile(spec)
    data = model.make_data(controller=PID(1.0))
    tentacle.step(model, data, nstep=50)
    branch = data.copy()  # the controller is deep-copied: its integral branches with the data
    tentacle.step(model, data, nstep=50)
    tentacle.step(model, branch, nstep=50)
    np.testing.assert_array_equal(data.get_state(), branch.get_state())
    data.reset()
    again = model.make_data(controller=PID(1.0))
    tentacle.step(model, data, nstep=30)
    tentacle.step(model, again, nstep=30)
    np.testing.assert_array_equal(data.get_state(), again.get_state())  # reset() called PID.reset()


class Raises(tentacle.Controller):
    def __init__(self, at):
        self.at, self.n = at, 0

    def compute(self, t, r):
        self.n += 1
        if self.n == self.at:
            return 1.0 / 0.0
        return 0.0


class Returns(tentacle.Controller):
    def __init__(self, value, at=3):
        self.value, self.at, self.n = value, at, 0

    def compute(self, t, r):
        self.n += 1
        return self.value if self.n >= self.at else 0.0


def external_default(duration=0.5):
    return tentacle.Scenario.default().set("output.snapshots", []).set("phases[0].duration", duration).set("controller.kind", "external") \
        .set("controller.timing", "sampled").set("controller.rate_hz", 100)


def test_a_controller_that_raises_fails_the_run_with_a_status(tmp_path):
    r = tentacle.run(external_default(), out=tmp_path / "o", controller=Raises(at=4), progress=False)
    assert str(r.status) == "controller_failed"
    # the 4th call is at t = 0.03 s (100 Hz, t = 0 first)
    assert r.message == "controller 'Raises' failed at t = 0.03 s: ZeroDivisionError: float division by zero"
    s = json.loads((tmp_path / "o" / "summary.json").read_text())
    assert s["status"] == "controller_failed" and s["failed_at"] == pytest.approx(0.03)
    last = (tmp_path / "o" / "timeseries.csv").read_text().splitlines()[-1]
    assert float(last.split(",")[0]) < 0.03 + 1e-12


@pytest.mark.parametrize("value, why", [
    (float("nan"), "returned a non-finite torque (nan)"),
    ([1.0, 2.0], "returned shape (2,), expected a number or shape (1,) (N m)"),
    ("abc", "returned str, expected a number or shape (1,) (N m)"),
])
def test_a_controller_that_returns_nonsense_fails_the_run(value, why):
    r = tentacle.run(external_default(), controller=Returns(value), progress=False)
    assert str(r.status) == "controller_failed"
    assert r.message == f"controller 'Returns' failed at t = 0.02 s: {why}"


def test_controller_arguments_are_checked():
    spec = external_default()
    with pytest.raises(ValueError, match="have controller.kind = external: expected a tentacle.Controller"):
        tentacle.compile(spec).make_data()
    with pytest.raises(ValueError, match="no phase has controller.kind = external"):
        tentacle.run(tentacle.Scenario.default(), controller=PID(1.0))
    with pytest.raises(TypeError, match="expected an object with compute"):
        tentacle.run(spec, controller=3)
    with pytest.raises(ValueError, match="no phase is named 'x'"):
        tentacle.run(spec, controller={"x": PID(1.0)})


class Keeps(tentacle.Controller):
    """Keeps the readings object and a view from every call (and copies of the values)."""

    def __init__(self):
        self.kept, self.values = [], []

    def compute(self, t, r):
        self.kept.append((r, r.y[0]))
        self.values.append((r.t, np.array(r.y[0])))
        return 0.5  # the arm bends: the readings change


def test_readings_kept_after_the_run_stay_valid():
    keeps = Keeps()
    r = tentacle.run(external_default(0.1), controller=keeps, progress=False)
    assert r.finished and len(keeps.kept) == 10  # 100 Hz: t = 0, 0.01, ..., 0.09
    import gc
    gc.collect()  # the run's data are gone
    last_t, last_y = keeps.values[-1]
    for obj, y in keeps.kept:  # one object refreshed in place: every kept view shows the last readings
        assert obj.t == last_t
        np.testing.assert_array_equal(y, last_y)
    assert not np.array_equal(keeps.values[0][1], last_y)  # the readings did change along the run


@pytest.mark.parametrize("value, why", [
    (10 ** 400, "OverflowError: int too large to convert to float"),
    (True, "returned bool, expected a number or shape (1,) (N m)"),
    (np.array([True]), "returned ndarray, expected a number or shape (1,) (N m)"),
])
def test_a_controller_result_that_is_no_torque_fails_the_run(value, why):
    r = tentacle.run(external_default(), controller=Returns(value), progress=False)
    assert str(r.status) == "controller_failed"
    assert r.message == f"controller 'Returns' failed at t = 0.02 s: {why}"


def test_numpy_scalars_are_torques():
    r = tentacle.run(external_default(0.05), controller=Returns(np.float32(0.25), at=1), progress=False)
    assert r.finished and r["tau_theta"][-1] == 0.25


def test_a_3d_arm_needs_two_torques(source_dir):
    spec = tentacle.Scenario.load(source_dir / "scenarios" / "paper" / "problem_b_coil.yaml")
    spec.set("output.snapshots", []).set("phases[0].duration", 0.05).set("controller.kind", "external")
    spec.set("controller.timing", "sampled").set("controller.rate_hz", 100)
    r = tentacle.run(spec, controller=Returns(1.0, at=1), progress=False)
    assert r.message == ("controller 'Returns' failed at t = 0 s: returned a number, expected a sequence of 2 "
                         "torques (theta, q) for a 3-D arm")
    r = tentacle.run(spec, controller=Returns([0.1, 0.2, 0.3], at=1), progress=False)
    assert r.message == "controller 'Returns' failed at t = 0 s: returned shape (3,), expected shape (2,) (N m)"
    r = tentacle.run(spec, controller=Returns((0.1, -0.2), at=1), progress=False)
    assert r.finished and r["tau_theta"][-1] == 0.1 and r["tau_q"][-1] == -0.2


class CountsResets(tentacle.Controller):
    def __init__(self):
        self.resets = 0

    def compute(self, t, r):
        return 0.0

    def reset(self):
        self.resets += 1


def test_reset_calls_each_controller_once(source_dir):
    spec = tentacle.Scenario.default().set("output.snapshots", []).set("controller.kind", "external") \
        .set("controller.timing", "sampled").set("controller.rate_hz", 100)
    spec.set("phases", [{"name": "a", "duration": 0.05}, {"name": "b", "duration": 0.05}])
    c = CountsResets()
    model = tentacle.compile(spec)
    data = model.make_data(controller=c)  # one controller for both external phases
    data.reset()
    assert c.resets == 1


def test_rollout_with_python_controllers_equals_stepping(source_dir):
    spec = chain_pid_spec(source_dir, 0.3)
    model = tentacle.compile(spec)
    datas = [model.make_data(controller=PID(t)) for t in (0.5, 1.0, 1.5)]
    refs = [model.make_data(controller=PID(t)) for t in (0.5, 1.0, 1.5)]
    tentacle.rollout(model, datas, nstep=200, threads=2)
    for d, r in zip(datas, refs):
        tentacle.step(model, r, nstep=200)
        np.testing.assert_array_equal(d.get_state(), r.get_state())
