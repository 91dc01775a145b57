"""tentacle.env.ShapeControlEnv: a Gymnasium-shaped environment; each step is one control period, the action is
the command of that period, the observation the readings a controller sees."""
import numpy as np
import pytest

import tentacle
import tentacle.env


def spec(duration=0.1, rate=100):
    return tentacle.Scenario.default().set("output.snapshots", []).set("phases[0].duration", duration) \
        .set("controller.kind", "external").set("controller.timing", "sampled").set("controller.rate_hz", rate)


class Replay(tentacle.Controller):
    def __init__(self, actions):
        self.actions, self.n = actions, 0

    def compute(self, t, r):
        a = self.actions[min(self.n, len(self.actions) - 1)]
        self.n += 1
        return a


def test_an_episode_equals_a_run_with_the_same_commands():
    actions = [0.1 * (i % 4) for i in range(10)]
    env = tentacle.env.ShapeControlEnv(spec())
    obs, info = env.reset()
    assert obs.shape == (len(env.observation_names()),) == (8,) and info["t"] == 0.0
    done = False
    for i, a in enumerate(actions):
        assert not done
        obs, reward, terminated, truncated, info = env.step([a])
        assert not terminated
        done = truncated
    assert done and info["status"] == "ok" and env.data.t == pytest.approx(0.1)
    # the same commands from a controller in a whole run: the same final state, bit for bit
    model = tentacle.compile(spec())
    data = model.make_data(controller=Replay(actions))
    tentacle.step(model, data, nstep=model.total_steps)
    np.testing.assert_array_equal(env.data.get_state(), data.get_state())
    # the observation is the readings, in observation_names() order
    v = data.values()
    np.testing.assert_array_equal(obs[:3], [v["y0_theta"], v["y1_theta"], v["y2_theta"]])


def test_the_first_action_acts_from_t0_and_reset_restarts():
    env = tentacle.env.ShapeControlEnv(spec())
    env.reset()
    env.step([0.5])
    assert env.data.values()["tau_theta"] == 0.5
    x = env.data.get_state()
    env.reset()
    assert env.data.t == 0.0
    env.step([0.5])
    np.testing.assert_array_equal(env.data.get_state(), x)


def test_the_default_reward_is_the_tip_curvature_error():
    env = tentacle.env.ShapeControlEnv(spec(), target_kappa=[-5.0])
    env.reset()
    _, reward, _, _, _ = env.step([0.2])
    assert reward == -(env.data.values()["kappa_tip_theta"] + 5.0) ** 2
    env2 = tentacle.env.ShapeControlEnv(spec(), reward_fn=lambda d: d.t)
    env2.reset()
    assert env2.step([0.0])[1] == pytest.approx(0.01)


def test_misuse_says_expected_vs_got():
    with pytest.raises(ValueError, match="expected a scenario with a phase of controller.kind = external"):
        tentacle.env.ShapeControlEnv(tentacle.Scenario.default())
    env = tentacle.env.ShapeControlEnv(spec(0.02))
    env.reset()
    with pytest.raises(ValueError, match=r"action: expected shape \(1,\), got \(2,\)"):
        env.step([0.1, 0.2])
    with pytest.raises(ValueError, match="action: expected finite torques"):
        env.step([float("nan")])
    env.step([0.0])
    assert env.step([0.0])[3]  # truncated at the end
    with pytest.raises(RuntimeError, match="the run has ended"):
        env.step([0.0])


def test_a_seed_changes_the_noise():
    s = spec().set("sensors.angle_network.sampling.noise_std", 1e-3)
    env = tentacle.env.ShapeControlEnv(s)
    a = env.reset(seed=1)[0]
    b = env.reset(seed=2)[0]
    c = env.reset(seed=1)[0]
    assert not np.array_equal(a, b) and np.array_equal(a, c)
