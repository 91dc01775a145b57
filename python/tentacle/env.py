"""A Gymnasium-shaped environment over a scenario: for learning loops (reinforcement learning, policy search).

    env = tentacle.env.ShapeControlEnv(spec)          # spec: phases with controller.kind external
    obs, info = env.reset(seed=1)
    obs, reward, terminated, truncated, info = env.step(action)

One ``step`` is one control period of the scenario (``controller.rate_hz``): the action (the boundary torque,
N m, ``n_channels`` values) is the external controller's command for that period, held by the zero-order hold
and limited by the phase's ``torque_limit`` and ``torque_rate_limit`` like any command. The observation is what
a controller sees, never the state: the readings concatenated as ``observation_names()`` lists them (the angle
network's y and y_rate per channel, the tip sensor's kappa_m and its rate, the chain's films). ``terminated``:
the run failed (diverged, non-finite, ...); ``truncated``: it reached the end of its last phase.

The reward is ``reward_fn(data)`` if given (a function of the tentacle.Data after the step; it may read the
state: the reward is the experimenter's, not the controller's), else minus the squared error of the tip
curvature to ``target_kappa`` (rad/m per channel; default: the scenario's ``controller.kappa_tip``), in
(rad/m)^2, from the exact (ideal) tip curvature of the state.

``gymnasium`` is not in Debian 12: this class has Gymnasium's ``reset``/``step`` signatures and, when gymnasium
is importable, its ``observation_space`` and ``action_space`` (``Box``); without it those are None. It does not
subclass ``gymnasium.Env``; ``gymnasium.Env`` wrappers that only call ``reset``/``step`` work with it.
"""
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple

import numpy as np

from . import _tentacle as _core
from ._controller import Controller
from ._run import ScenarioLike, _scenario


class _Held(Controller):
    """The external law: returns the action the environment set for this period."""

    name = "env action"

    def __init__(self, n_channels: int):
        self.action = np.zeros(n_channels)

    def compute(self, t, readings):
        return self.action


class ShapeControlEnv:
    """See the module docstring. ``spec``: a Scenario (or a file path) whose phases have ``controller.kind:
    external`` (timing sampled, ``rate_hz`` the control rate); ``reward_fn(data) -> float``; ``target_kappa``:
    per channel, rad/m."""

    metadata: Dict[str, Any] = {"render_modes": []}

    def __init__(self, spec: ScenarioLike, reward_fn: Optional[Callable[[Any], float]] = None,
                 target_kappa: Optional[Sequence[float]] = None):
        self._spec = _scenario(spec).copy()
        d = self._spec.to_dict()
        if not any(p["controller"]["kind"] == "external" for p in d["phases"]):
            raise ValueError("ShapeControlEnv: expected a scenario with a phase of controller.kind = external (the "
                             "environment's action is that controller's command), got none")
        self._reward_fn = reward_fn
        self._target = None if target_kappa is None else np.asarray(target_kappa, dtype=float)
        self._build()
        self.observation_space = self.action_space = None
        try:  # Gymnasium's spaces when it is installed (not in Debian 12)
            from gymnasium import spaces  # type: ignore

            n = len(self.observation_names())
            limit = d["controller"]["torque_limit"] or np.inf
            self.observation_space = spaces.Box(-np.inf, np.inf, (n,), np.float64)
            self.action_space = spaces.Box(-limit, limit, (self.model.n_channels,), np.float64)
        except ImportError:
            pass

    def _build(self) -> None:
        self.model = _core.compile(self._spec._spec)
        self._law = _Held(self.model.n_channels)
        self.data = self.model.make_data(controller=self._law)
        d = self._spec.to_dict()
        rate = d["controller"]["rate_hz"]
        self._steps = max(1, int(round(1.0 / (rate * self.model.dt))))
        nc = self.model.n_channels
        if self._target is None:
            self._target = np.asarray(d["controller"]["kappa_tip"][:nc], dtype=float)
        if self._target.shape != (nc,):
            raise ValueError(f"target_kappa: expected shape ({nc},), got {self._target.shape}")

    def observation_names(self) -> List[str]:
        """The name of each observation entry, in order (the timeseries columns' names where they exist)."""
        ch = ("theta", "q")[: self.model.n_channels]
        names = []
        for c in ch:
            names += [f"y{i}_{c}" for i in range(self.model.n_sensors)]
            names += [f"yrate{i}_{c}" for i in range(self.model.n_sensors)]
        names += [f"kappa_m_{c}" for c in ch] + [f"kappa_m_rate_{c}" for c in ch]
        names += [f"film{k}_kappa" for k in range(self.model.n_films)]
        names += [f"film{k}_kappa_rate" for k in range(self.model.n_films)]
        return names

    def _observation(self) -> np.ndarray:
        r = self.data.readings
        parts = []
        for c in range(self.model.n_channels):
            parts += [r.y[c], r.y_rate[c]]
        parts += [r.kappa_m, r.kappa_m_rate, r.film_kappa, r.film_kappa_rate]
        return np.concatenate(parts).astype(np.float64)

    def _reward(self) -> float:
        if self._reward_fn is not None:
            return float(self._reward_fn(self.data))
        v = self.data.values()
        k = np.array([v["kappa_tip_theta"], v["kappa_tip_q"]][: self.model.n_channels])
        return -float(np.sum((k - self._target) ** 2))

    def reset(self, *, seed: Optional[int] = None, options: Optional[dict] = None) -> Tuple[np.ndarray, dict]:
        """Back to t = 0. ``seed`` sets the scenario's seed (sensor noise) and recompiles."""
        if seed is not None:
            self._spec.set("seed", int(seed))
            self._build()
        else:
            self._law.action[:] = 0.0
            self.data.reset()
        return self._observation(), {"t": self.data.t}

    def step(self, action) -> Tuple[np.ndarray, float, bool, bool, dict]:
        """Applies ``action`` (n_channels torques, N m) for one control period."""
        a = np.asarray(action, dtype=float).reshape(-1)
        if a.shape != (self.model.n_channels,):
            raise ValueError(f"action: expected shape ({self.model.n_channels},), got {np.shape(action)}")
        if not np.all(np.isfinite(a)):
            raise ValueError(f"action: expected finite torques, got {a}")
        if self.data.status != _core.Status.running:
            raise RuntimeError(f"step: the run has ended ({self.data.status}); call reset()")
        self._law.action[:] = a
        if self.data.step == 0:
            # the t = 0 command was issued when the data were made, before the first action was known: make them
            # again with it (the same state and readings at t = 0: deterministic), so it acts from t = 0
            self.data.reset()
        status = _core.step(self.model, self.data, self._steps)
        terminated = status not in (_core.Status.running, _core.Status.finished)
        truncated = status == _core.Status.finished
        info = {"t": self.data.t, "status": str(status), "message": self.data.message}
        return self._observation(), self._reward(), terminated, truncated, info
