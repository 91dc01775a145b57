"""Reading one sweep directory (`tentacle sweep --out DIR`, `tentacle.sweep(..., out=DIR)`; docs/sweeps.md).

SWEEP_DIR/
  manifest.json   required. {"fingerprint", "name", "n_tasks", "columns"}
  results.csv     required. The merged table: a header row (the manifest's columns), one row per task by index.
                  Cells are numbers, text (status, message) or empty (a metric the task could not give).
  sweep.yaml      optional. The sweep file: which columns are axes (`axes[].path`, with `logspace` or not) and
                  draws (`random.draws[].path`).
  base.yaml       optional. Task 0's resolved scenario: each phase's controller (kind, M).

Every problem is collected and reported at once through SweepDirError; the command line turns it into exit 2.
"""

import csv
import json
import os
from dataclasses import dataclass, field

import numpy as np


class SweepDirError(Exception):
    """The sweep directory is missing or does not follow the contract; str() lists every problem."""


@dataclass
class Axis:
    path: str            # the scenario path, also the column name
    log: bool            # values spaced by a constant ratio (logspace)
    values: np.ndarray   # the distinct values, sorted


@dataclass
class SweepPhase:
    index: int
    name: str
    controller: str      # theorem1 | theorem2 | none | external | "" (unknown)
    M: float             # the controller.M check-gains assumed (NaN when unknown)
    t_end: float = float("nan")   # s, the phase's end in task 0's scenario (NaN when unknown)


@dataclass
class Sweep:
    path: str
    name: str
    fingerprint: str
    columns: list
    cells: dict          # column -> list of str (the text of results.csv)
    axes: list           # [Axis]
    draws: list          # [column name] of the random draws
    samples: int         # random.samples (0: no random part)
    phases: list         # [SweepPhase], from base.yaml or the column names
    warnings: list = field(default_factory=list)

    def __len__(self):
        return len(next(iter(self.cells.values()))) if self.cells else 0

    def has(self, column):
        return column in self.cells

    def num(self, column):
        """The column as float64 (empty or non-numeric cells: NaN; a list such as "[20, 8]", a per-channel
        value, reads as its first entry, the theta channel)."""
        out = np.full(len(self), np.nan)
        for k, c in enumerate(self.cells.get(column, ())):
            if c.startswith("["):
                c = c[1:].split(",")[0].strip(" ]")
            try:
                out[k] = float(c)
            except ValueError:
                pass
        return out

    def text(self, column):
        return np.array(self.cells.get(column, [""] * len(self)), dtype=str)

    def finished(self):
        """Boolean mask of the tasks whose status is finished (all True without a status column)."""
        if "status" not in self.cells:
            return np.ones(len(self), dtype=bool)
        return self.text("status") == "finished"

    def completed(self, phase):
        """Boolean mask of the tasks that ran phase `phase` (a SweepPhase) to its end: finished, or failed
        later (t_fail at or after the phase's end). Without the phase's end (no base.yaml): finished."""
        done = self.finished()
        if self.has("t_fail") and np.isfinite(phase.t_end):
            tf = self.num("t_fail")
            done = done | (np.isfinite(tf) & (tf >= phase.t_end * (1 - 1e-12)))
        return done

    @property
    def status(self):  # the figure writer's manifest
        return "ok"


def _read_yaml(path, warnings):
    if not os.path.isfile(path):
        return None
    try:
        import yaml
    except ImportError:
        warnings.append(f"{os.path.basename(path)}: not read (python3-yaml is not installed)")
        return None
    try:
        with open(path) as f:
            doc = yaml.safe_load(f)
    except (OSError, yaml.YAMLError) as e:
        warnings.append(f"{os.path.basename(path)}: not read: {e}")
        return None
    return doc if isinstance(doc, dict) else None


def _axes(spec, cols, problems):
    axes, draws, samples = [], [], 0
    if not spec:
        return axes, draws, samples
    for k, a in enumerate(spec.get("axes") or []):
        p = a.get("path") if isinstance(a, dict) else None
        if not isinstance(p, str):
            continue
        if p not in cols:
            problems.append(f"results.csv: header: no column {p} (sweep.yaml axes[{k}].path)")
            continue
        axes.append(Axis(p, "logspace" in a, np.array([])))
    rnd = spec.get("random") or {}
    if isinstance(rnd, dict):
        samples = int(rnd.get("samples") or 0)
        for d in rnd.get("draws") or []:
            if isinstance(d, dict) and isinstance(d.get("path"), str) and d["path"] in cols:
                draws.append(d["path"])
    return axes, draws, samples


def _phases(base, columns):
    phases = []
    if base and isinstance(base.get("phases"), list):
        top = base.get("controller") or {}
        t = 0.0
        for k, p in enumerate(base["phases"]):
            p = p if isinstance(p, dict) else {}
            c = p.get("controller") if isinstance(p.get("controller"), dict) else top
            try:
                M = float(c.get("M", top.get("M", "nan")))
            except (TypeError, ValueError):
                M = float("nan")
            try:
                t += float(p.get("duration"))
            except (TypeError, ValueError):
                t = float("nan")
            phases.append(SweepPhase(k, str(p.get("name", f"phase{k}")), str(c.get("kind", "")), M, t))
        return phases
    # without base.yaml: the phase names from the per-phase columns, in order
    names = []
    for c in columns:
        for prefix in ("final_error.", "settling_time.", "initial_error.", "peak_torque.", "unmodelled."):
            if c.startswith(prefix) and c[len(prefix):] not in names:
                names.append(c[len(prefix):])
    return [SweepPhase(k, n, "", float("nan")) for k, n in enumerate(names)]


def is_sweep_dir(path):
    """True for a directory with manifest.json and results.csv and no summary.json (not a run directory)."""
    return (os.path.isfile(os.path.join(path, "manifest.json")) and os.path.isfile(os.path.join(path, "results.csv"))
            and not os.path.isfile(os.path.join(path, "summary.json")))


def load_sweep(path):
    """Reads SWEEP_DIR into a Sweep. Raises SweepDirError listing every problem found."""
    if not os.path.isdir(path):
        raise SweepDirError(f"sweep directory = {path}: does not exist or is not a directory")
    problems, warnings = [], []
    manifest = {}
    try:
        with open(os.path.join(path, "manifest.json")) as f:
            manifest = json.load(f)
        if not isinstance(manifest, dict):
            problems.append(f"manifest.json: top level = {type(manifest).__name__}: expected an object")
            manifest = {}
    except OSError:
        problems.append("manifest.json: missing (not a sweep directory: run `tentacle sweep` into it)")
    except ValueError as e:
        problems.append(f"manifest.json: not valid JSON: {e}")
    rows = []
    try:
        with open(os.path.join(path, "results.csv"), newline="") as f:
            rows = list(csv.reader(f))
        if not rows:
            problems.append("results.csv: empty file, expected a header row")
    except OSError:
        problems.append("results.csv: missing (the sweep is not finished or not merged: `tentacle sweep merge DIR`)")
    header = rows[0] if rows else []
    body = rows[1:]
    if header and "columns" in manifest and manifest["columns"] != header:
        problems.append("results.csv: header: differs from manifest.json columns")
    for lineno, r in enumerate(body, start=2):
        if len(r) != len(header):
            problems.append(f"results.csv: line {lineno} = {len(r)} fields: the header has {len(header)}")
            if len(problems) > 20:
                break
    n = manifest.get("n_tasks")
    if isinstance(n, int) and body and len(body) != n:
        problems.append(f"results.csv: {len(body)} rows: manifest.json n_tasks = {n}")
    spec = _read_yaml(os.path.join(path, "sweep.yaml"), warnings)
    base = _read_yaml(os.path.join(path, "base.yaml"), warnings)
    axes, draws, samples = _axes(spec, header, problems)
    if problems:
        raise SweepDirError(f"sweep directory = {path}:\n  " + "\n  ".join(problems))
    cells = {c: [r[k] for r in body] for k, c in enumerate(header)}
    sw = Sweep(path, str(manifest.get("name") or os.path.basename(os.path.abspath(path))),
               str(manifest.get("fingerprint", "")), header, cells, axes, draws, samples, _phases(base, header),
               warnings)
    for a in sw.axes:
        v = sw.num(a.path)
        a.values = np.unique(v[np.isfinite(v)])
    return sw
