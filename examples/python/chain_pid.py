#!/usr/bin/env python3
"""A PID law of your own on the vertebra chain, in Python.

    /usr/bin/python3 examples/python/chain_pid.py [OUT_DIR]

The arm is the paper's experiment rig (scenarios/paper/experiment.yaml: 24 vertebrae, a tendon and DC motor,
pneumatic locks, one thick-film curvature sensor per segment). Segment 2 is locked; a PID on the first film's
reading drives segment 1 to 1.4 rad/m, the experiment's Step 1 target. The law sees the readings only
(film_kappa, film_kappa_rate), never the state; it runs at controller.rate_hz = 1 kHz and the phase's torque
limit applies. Reaches it within 2 % in 5 s. Prints the final curvature and writes OUT_DIR/chain_pid.png.
"""
import os
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import tentacle  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
EXPERIMENT = os.path.join(HERE, "..", "..", "scenarios", "paper", "experiment.yaml")


class PID(tentacle.Controller):
    """tau = kp e + ki int e dt - kd d(kappa)/dt, e = target - film reading (rad/m -> N m), with anti-windup:
    the integral stops growing while the command pushes into the torque limit (the phase saturates at
    `limit`). Without it the integral winds up at the 2 N m limit and the joints' Coulomb friction turns the
    overshoot into a slow limit cycle."""

    name = "film PID"

    def __init__(self, target, kp=2.0, ki=2.0, kd=0.2, limit=2.0, period=1e-3):
        self.target, self.kp, self.ki, self.kd, self.limit, self.period = target, kp, ki, kd, limit, period
        self.integral = 0.0

    def compute(self, t, readings):
        e = self.target - readings.film_kappa[0]
        u = self.kp * e + self.ki * self.integral - self.kd * readings.film_kappa_rate[0]
        if abs(u) < self.limit or e * u < 0:
            self.integral += e * self.period
        return u

    def reset(self):
        self.integral = 0.0


def main(out_dir, experiment=EXPERIMENT):
    spec = tentacle.Scenario.load(experiment)
    spec.set("output.snapshots", [0.0, 5.0])
    spec.set("phases", [{"name": "pid", "duration": 5.0, "locked": [2],
                         "controller": {"kind": "external", "rate_hz": 1000, "torque_limit": 2.0}}])
    target = 1.4
    result = tentacle.run(spec, controller=PID(target, limit=2.0))
    print(result, result.message)
    film, true = result["film0_kappa"], result["film0_true"]
    print(f"segment 1 curvature at t = {result.t_end:g} s: {true[-1]:.4f} rad/m (film reads {film[-1]:.4f}; "
          f"target {target})")
    fig, ax = plt.subplots(2, 1, figsize=(6, 5), sharex=True)
    ax[0].plot(result["t"], true, label="segment 1, true")
    ax[0].plot(result["t"], film, label="film 1 reading", alpha=0.7)
    ax[0].axhline(target, color="k", lw=0.8, ls="--", label="target")
    ax[0].set_ylabel("curvature [rad/m]")
    ax[0].legend()
    ax[1].plot(result["t"], result["tau_cmd_theta"], label="commanded")
    ax[1].plot(result["t"], result["tau_theta"], label="delivered by the tendons", alpha=0.7)
    ax[1].set_ylabel("torque [N m]")
    ax[1].set_xlabel("t [s]")
    ax[1].legend()
    fig.suptitle("A Python PID on the vertebra chain (1 kHz)")
    fig.tight_layout()
    path = os.path.join(out_dir, "chain_pid.png")
    fig.savefig(path, dpi=120)
    print("wrote", path)
    return 0 if result.finished and abs(true[-1] - target) < 0.02 * target else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else tempfile.mkdtemp(prefix="tentacle-pid-")))
