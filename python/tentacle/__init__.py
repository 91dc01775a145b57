"""tentacle: simulate tentacle arms (continuum robot arms with an elastic backbone) and control their shape.

The C++ library from Python (docs/python.md), MuJoCo-style::

    import tentacle
    spec = tentacle.Scenario.default()            # the paper's Problem A, Sequence 1
    spec.plant.theta.EI = 0.2                     # = spec.set("plant.theta.EI", 0.2), as --set
    result = tentacle.run(spec)                   # in memory; out="dir" writes the CLI's run directory
    result["tip_x"], result.summary["performance"]

    model = tentacle.compile(spec)                # immutable
    data = model.make_data()                      # all that changes; NumPy views: data.theta, data.positions
    while tentacle.step(model, data) == tentacle.Status.running: ...

Your own law: subclass tentacle.Controller (compute(t, readings) -> torque) and give a phase
``controller: {kind: external, rate_hz: ...}``. Units are SI; angles in rad; index 0 of a per-channel value
is theta, 1 is q.

Sweeps (docs/sweeps.md): ``tentacle.sweep("scenarios/sweeps/seq1_gain_map.yaml", client=None)`` runs every task of
a sweep file on threads (or a dask.distributed.Client) and returns the results table as NumPy columns.
"""
from ._tentacle import __version__, Status, Model, Data, Readings, step, rollout  # noqa: F401
from ._tentacle import compile as _compile
from ._errors import Problem, ScenarioError  # noqa: F401
from ._scenario import Scenario, Section, SectionList  # noqa: F401
from ._controller import Controller, Observer  # noqa: F401
from ._run import RunResult, run, run_many, SHAPE_COLUMNS  # noqa: F401
from ._gains import check_gains, synthesize  # noqa: F401
from ._sweep import SweepPlan, SweepResults, sweep, run_sweep, merge_sweep  # noqa: F401


def compile(spec) -> Model:  # noqa: A001 (MuJoCo's and the C++ API's name)
    """Compiles a scenario (a tentacle.Scenario or a file path) into an immutable tentacle.Model. Validates it
    first: raises ScenarioError listing every problem."""
    from ._run import _scenario

    return _compile(_scenario(spec)._spec)


__all__ = [
    "__version__", "Scenario", "Section", "SectionList", "ScenarioError", "Problem", "compile", "Model", "Data",
    "Readings", "Status", "step", "rollout", "run", "run_many", "RunResult", "SHAPE_COLUMNS", "Controller",
    "Observer", "check_gains", "synthesize", "SweepPlan", "SweepResults", "sweep", "run_sweep", "merge_sweep",
]
