"""Your own controller and your own observer of a run."""
from typing import Sequence, Union

import numpy as np


class Controller:
    """A control law written in Python: readings in, boundary torque out (the C++ seam
    ``control/controller.hpp``).

    Subclass it and define :meth:`compute`. A scenario phase runs it when its controller has
    ``kind: external``; it is then called at ``controller.rate_hz`` (sampled, held between calls by a
    zero-order hold) on the same readings the built-in laws see, never the plant state, on either plant. The
    phase's ``torque_limit`` and ``torque_rate_limit`` apply to what it returns. ``tentacle.run(spec,
    controller=c)``, ``model.make_data(controller=c)``.

    What stops the run with status ``controller_failed`` (the message names the reason and the time; files
    written so far stay valid): an exception raised by ``compute``, a result of the wrong type or shape, a
    NaN or infinite torque. A ``KeyboardInterrupt`` stops the run as ``interrupted``.

    Cost: one call from the C++ loop into Python costs about 1 us more than a built-in law (docs/python.md,
    "Benchmarks"), plus what the law itself does in Python.
    """

    #: shown in failure messages; defaults to the class name
    name: str = ""

    def compute(self, t: float, readings) -> Union[float, Sequence[float], np.ndarray]:
        """The torque command at time ``t`` (s) for ``readings`` (a :class:`tentacle.Readings` of read-only
        views; the same object at every call, refreshed in place: copy what you keep). Returns a number (2-D
        arm: tau_theta, N m; a NumPy scalar too) or ``n_channels`` numbers ``(tau_theta, tau_q)``, N m. A
        bool, a non-finite value or another shape fails the run."""
        raise NotImplementedError("a tentacle.Controller subclass must define compute(t, readings)")

    def reset(self) -> None:
        """Called by ``Data.reset()`` before the run restarts at t = 0. Default: nothing."""


class Observer:
    """Watches a run (``tentacle.run(spec, observers=[...])``): called with each row recorded in
    ``timeseries.csv`` and each snapshot of ``shapes.csv``, as the run goes (live plots, early stopping by
    raising). Define any of the methods; an exception raised in one stops the run at the next step
    (``interrupted``, files published) and is raised by ``run``."""

    def on_start(self, columns) -> None:
        """Once, before the first row: the column names of the rows (docs/outputs.md)."""

    def on_row(self, t: float, row: np.ndarray) -> None:
        """A recorded row at time ``t`` (s): values in the order of ``columns``, NaN where a column does not
        apply in the phase."""

    def on_snapshot(self, t: float, shape: np.ndarray) -> None:
        """A shape snapshot at time ``t``: an (n_samples, 8) array of s, theta, q, x, y, z, kappa_theta,
        kappa_q (m, rad, m, rad/m)."""
