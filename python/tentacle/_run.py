"""Whole runs: ``tentacle.run`` (in memory, or into a run directory exactly as ``tentacle run --out`` writes it)
and ``tentacle.run_many`` (independent scenarios on threads, the GIL released)."""
import csv
import json
import os
from typing import Any, Dict, List, Optional, Sequence, Union

import numpy as np

from . import _tentacle as _core
from ._scenario import Scenario

SHAPE_COLUMNS = ("t", "s", "theta", "q", "x", "y", "z", "kappa_theta", "kappa_q")

ScenarioLike = Union[Scenario, str, os.PathLike]


def _scenario(spec: ScenarioLike) -> Scenario:
    if isinstance(spec, Scenario):
        return spec
    if isinstance(spec, (str, os.PathLike)):
        return Scenario.load(spec)
    raise TypeError(f"expected a tentacle.Scenario or a scenario file path, got {type(spec).__name__}")


class RunResult:
    """What a run produced.

    Attributes: ``status`` (tentacle.Status), ``message``, ``t_end`` (s, time of the last state), ``steps``,
    ``wall_seconds`` (of the loop), ``summary`` (the dict ``summary.json`` holds: per-phase design and
    performance, warnings, the final values; docs/outputs.md), ``columns`` (timeseries column names), ``out``
    (the run directory, or None).

    ``result["tip_x"]`` or ``result.timeseries["tip_x"]``: a column as a float array over the recorded rows
    (every ``output.sample_every``), NaN where it does not apply in a phase. ``result.rows``: the
    (n_rows, n_columns) array. ``result.shapes``: the snapshots, an (n, 9) array of ``SHAPE_COLUMNS``
    (t, s, theta, q, x, y, z, kappa_theta, kappa_q). From a run directory they are read from its CSV files
    (exact: numbers are written in shortest round-trip form) when first used.
    """

    def __init__(self, raw: Dict[str, Any], out: Optional[str]):
        self.status = raw["status"]
        self.message: str = raw["message"]
        self.t_end: float = raw["t_end"]
        self.steps: int = raw["steps"]
        self.wall_seconds: float = raw["wall_seconds"]
        self.summary: Dict[str, Any] = json.loads(raw["summary_json"]) if raw["summary_json"] else {}
        self.out = out
        self._columns: List[str] = list(raw["columns"])
        self._rows: Optional[np.ndarray] = raw["rows"]
        self._shapes: Optional[np.ndarray] = raw["shapes"]

    @property
    def finished(self) -> bool:
        """True when the run reached the end of its last phase."""
        return self.status == _core.Status.finished

    @property
    def warnings(self) -> List[Dict[str, Any]]:
        """The runtime warnings (summary.json ``warnings``): kind, count, first_time, worst, message."""
        return self.summary.get("warnings", [])

    def _load_timeseries(self) -> None:
        path = os.path.join(self.out, "timeseries.csv")
        if not os.path.exists(path):  # output.timeseries: false
            self._rows = np.zeros((0, len(self._columns)))
            return
        with open(path, newline="") as f:
            reader = csv.reader(f)
            self._columns = next(reader)
            rows = [[float(c) if c else np.nan for c in r] for r in reader]
        self._rows = np.array(rows, dtype=float).reshape(len(rows), len(self._columns))

    @property
    def columns(self) -> List[str]:
        if self._rows is None:
            self._load_timeseries()
        return list(self._columns)

    @property
    def rows(self) -> np.ndarray:
        if self._rows is None:
            self._load_timeseries()
        return self._rows

    @property
    def timeseries(self) -> Dict[str, np.ndarray]:
        """Every column by name (views into ``rows``)."""
        rows = self.rows
        return {name: rows[:, i] for i, name in enumerate(self._columns)}

    def __getitem__(self, column: str) -> np.ndarray:
        rows = self.rows
        try:
            return rows[:, self._columns.index(column)]
        except ValueError:
            raise KeyError(f"{column}: no such column (columns: {', '.join(self._columns)})") from None

    @property
    def shapes(self) -> np.ndarray:
        if self._shapes is None:
            path = os.path.join(self.out, "shapes.csv")
            data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2) if os.path.getsize(path) > 0 else None
            self._shapes = data if data is not None and data.size else np.zeros((0, 9))
        return self._shapes

    def __repr__(self) -> str:
        where = f", out={self.out!r}" if self.out else ""
        return f"<tentacle.RunResult {self.status}, t_end={self.t_end} s, {self.steps} steps{where}>"


def run(spec: ScenarioLike, out: Optional[Union[str, os.PathLike]] = None, *, progress: bool = True,
        observers: Sequence[Any] = (), controller: Any = None, force: bool = False) -> RunResult:
    """Runs a scenario to its end (or a failure) and returns a :class:`RunResult`.

    spec        a tentacle.Scenario or a scenario file path
    out         a run directory to write, byte for byte what ``tentacle run --out`` writes (resolved.yaml,
                timeseries.csv, shapes.csv, summary.json; published atomically; an earlier run there is
                refused unless ``force``); None: in memory only
    progress    a progress line on sys.stderr for runs longer than about two seconds
    observers   tentacle.Observer objects, given each recorded row and snapshot as the run goes
    controller  the law of the phases with ``controller.kind: external``: a tentacle.Controller for all of
                them, a list with one entry per phase (None elsewhere) or a dict {phase name: controller}

    A numerical failure is a status, not an exception (``result.status``, ``result.message``; the files hold
    everything up to the last good state). Raises ScenarioError for invalid input, OSError when ``out`` is
    refused or cannot be written. Ctrl-C stops the run at the next step as ``interrupted`` (the directory is
    published) and raises KeyboardInterrupt with the partial result as ``err.result``; an exception raised by an
    observer does the same (the run ends as ``interrupted``, the exception carries ``.result``).
    """
    s = _scenario(spec)
    out_s = os.fspath(out) if out is not None else None
    try:
        raw = _core.run(s._spec, out_s, force, progress, controller, list(observers))
    except BaseException as e:  # Ctrl-C, an observer's exception: the run ended cleanly first
        r = getattr(e, "tentacle_result", None)
        if r is not None:
            e.result = RunResult(r, out_s)
            del e.tentacle_result
        raise
    return RunResult(raw, out_s)


def run_many(specs: Sequence[ScenarioLike], threads: int = 0, *, out: Optional[Sequence[Union[str, os.PathLike]]] = None,
             controllers: Optional[Sequence[Any]] = None, force: bool = False) -> List[RunResult]:
    """Runs independent scenarios on ``threads`` threads (0: one per core) with the GIL released; returns their
    results in the order given. ``out``: one run directory per spec (or None: in memory). ``controllers``: one
    entry per spec (each as run()'s ``controller``; a Python controller holds the GIL while it computes, so
    such runs do not run in parallel). Every spec is validated, and its controllers matched to its phases,
    before any runs (the error names ``specs[i]``). Each run is deterministic: the results do not depend on ``threads``."""
    scen = [_scenario(s) for s in specs]
    outs = [os.fspath(o) for o in out] if out is not None else []
    raws = _core.run_many([s._spec for s in scen], threads, outs, force, list(controllers) if controllers else [])
    return [RunResult(r, outs[i] if outs else None) for i, r in enumerate(raws)]
