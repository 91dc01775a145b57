"""Reading one run directory: the contract the C++ recorder writes.

RUN_DIR/
  summary.json     required. {"status", "message", "t_end", "steps", "wall_seconds", "final", "diagnostics",
                   "scenario": {"name", "description", "dimension" (2|3), "length" (m), "segments" (segment end
                   points s_1 < ... < s_K = l, m), "sensor_positions" (xi_i, m), "cylinder_radius" (m, optional),
                   "phases": [{"name", "t_start", "t_end" (s), "locked" (1-based segment indices),
                   "controller" ("theorem1" | "theorem2" | "none"), "target_kappa" (rad/m per channel)}]}}
  timeseries.csv   required. Header row, one row per sample; column t (s) is required, every other column is
                   optional (the plotter draws what exists). Column names and units: see series.py.
  shapes.csv       optional. t, s, theta, q, x, y, z, kappa_theta, kappa_q: one row per grid node per snapshot.
  resolved.yaml    optional, the full scenario (read when python3-yaml is installed; not needed by any figure).

Every problem found is collected and reported at once as "file: field = value: rule" (house rule), through
RunDirError; the command line turns it into exit code 2.
"""

import csv
import json
import math
import os
from dataclasses import dataclass, field

import numpy as np

# Columns the contract promises in every timeseries.csv; a missing one is a warning, not an error.
ALWAYS_COLUMNS = ("t", "phase", "tau_theta", "tau_q", "tip_x", "tip_y", "tip_z", "kappa_tip_theta", "kappa_tip_q")
SHAPE_COLUMNS_REQUIRED = ("t", "s", "x", "z")


class RunDirError(Exception):
    """The run directory is missing or does not follow the contract; str() lists every problem."""


@dataclass
class Phase:
    index: int                  # 0-based, as in the timeseries "phase" column
    name: str
    t_start: float              # s
    t_end: float                # s
    locked: list                # 1-based segment indices
    controller: str             # "theorem1" | "theorem2" | "none" | "" (unknown)
    target_kappa: list          # rad/m per channel, may be empty

    @property
    def label(self):
        """Human label, 1-based like the paper's "Sequence 2": 'phase 2 "seq2"'."""
        return f'phase {self.index + 1} "{self.name}"' if self.name else f"phase {self.index + 1}"


@dataclass
class Snapshot:
    t: float                    # s
    cols: dict                  # column name -> array over the grid nodes, sorted by s


@dataclass
class Run:
    path: str
    summary: dict
    ts: dict                    # column name -> 1-D float array (NaN for empty cells)
    snapshots: list             # [Snapshot] sorted by t; None when shapes.csv is absent
    phases: list                # [Phase]
    name: str
    dimension: int              # 2 (planar XOZ) or 3
    length: float               # m
    segments: list              # segment end points, m
    sensor_positions: list      # m
    cylinder_radius: float      # m, or None
    status: str
    message: str
    resolved: dict = None
    warnings: list = field(default_factory=list)

    def has(self, col):
        """True when the column exists and holds at least one finite value."""
        return col in self.ts and bool(np.isfinite(self.ts[col]).any())

    def channels(self):
        """Channels to draw: theta, plus q for 3-D runs (planar runs keep q = pi/2, spec §2)."""
        return ("theta", "q") if self.dimension == 3 else ("theta",)

    def phase_mask(self, phase):
        """Rows of timeseries.csv that belong to the phase (by the phase column, else by time)."""
        if "phase" in self.ts:
            return self.ts["phase"] == phase.index
        t = self.ts["t"]
        return (t >= phase.t_start) & (t <= phase.t_end)

    def span(self):
        t = self.ts["t"]
        return float(np.nanmin(t)), float(np.nanmax(t))


def read_csv(path):
    """Reads a numeric CSV with a header row. Returns {column: array}. Raises RunDirError."""
    name = os.path.basename(path)
    with open(path, newline="") as f:
        reader = csv.reader(f)
        header = next(reader, None)
        if not header or all(not h.strip() for h in header):
            raise RunDirError(f"{name}: empty file, expected a header row")
        header = [h.strip() for h in header]
        dupes = sorted({h for h in header if header.count(h) > 1})
        if dupes:
            raise RunDirError(f"{name}: header = {','.join(dupes)}: column names must be unique")
        rows = []
        for lineno, row in enumerate(reader, start=2):
            if not row or all(not c.strip() for c in row):
                continue
            if len(row) != len(header):
                raise RunDirError(f"{name}: line {lineno} = {len(row)} fields: the header has {len(header)}")
            values = []
            for col, cell in zip(header, row):
                cell = cell.strip()
                try:
                    values.append(float(cell) if cell else math.nan)
                except ValueError:
                    raise RunDirError(f"{name}: line {lineno}, column {col} = '{cell}': not a number") from None
            rows.append(values)
    data = np.array(rows, dtype=float).reshape(len(rows), len(header))
    return {h: data[:, j] for j, h in enumerate(header)}


def _number(problems, where, value, default=None, positive=False):
    if value is None:
        return default
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        problems.append(f"summary.json: {where} = {value!r}: expected a finite number")
        return default
    if positive and value <= 0:
        problems.append(f"summary.json: {where} = {value!r}: must be > 0")
        return default
    return float(value)


def _number_list(problems, where, value):
    if value is None:
        return []
    if not isinstance(value, list):
        problems.append(f"summary.json: {where} = {value!r}: expected a list of numbers")
        return []
    out = [_number(problems, f"{where}[{i}]", v) for i, v in enumerate(value)]
    return [v for v in out if v is not None]


def _phases(problems, scenario, ts):
    """Phases from summary.json; without them, one phase per value of the phase column."""
    raw = scenario.get("phases")
    if raw is None or raw == []:
        t = ts["t"]
        ids = np.unique(ts["phase"][np.isfinite(ts["phase"])]).astype(int) if "phase" in ts else [0]
        out = []
        for k in ids:
            tk = t[ts["phase"] == k] if "phase" in ts else t
            out.append(Phase(int(k), "", float(np.nanmin(tk)), float(np.nanmax(tk)), [], "", []))
        return out
    if not isinstance(raw, list):
        problems.append(f"summary.json: scenario.phases = {raw!r}: expected a list")
        return []
    out = []
    for i, p in enumerate(raw):
        w = f"scenario.phases[{i}]"
        if not isinstance(p, dict):
            problems.append(f"summary.json: {w} = {p!r}: expected an object")
            continue
        t0 = _number(problems, f"{w}.t_start", p.get("t_start"))
        t1 = _number(problems, f"{w}.t_end", p.get("t_end"))
        if t0 is None or t1 is None:
            if "t_start" not in p or "t_end" not in p:
                problems.append(f"summary.json: {w}: t_start and t_end are required")
            continue
        if t1 < t0:
            problems.append(f"summary.json: {w}.t_end = {t1}: must be >= t_start = {t0}")
        locked = [int(v) for v in _number_list(problems, f"{w}.locked", p.get("locked"))]
        ctrl = p.get("controller", "")
        out.append(Phase(i, str(p.get("name", "")), t0, t1, locked, str(ctrl if ctrl is not None else ""),
                         _number_list(problems, f"{w}.target_kappa", p.get("target_kappa"))))
    return out


def _snapshots(path, problems):
    if not os.path.isfile(path):
        return None
    cols = read_csv(path)
    missing = [c for c in SHAPE_COLUMNS_REQUIRED if c not in cols]
    if missing:
        problems.append(f"shapes.csv: columns = {','.join(sorted(cols))}: missing required {','.join(missing)}")
        return None
    t = cols["t"]
    snaps = []
    for tk in np.unique(t[np.isfinite(t)]):
        rows = t == tk
        order = np.argsort(cols["s"][rows], kind="stable")
        snaps.append(Snapshot(float(tk), {c: v[rows][order] for c, v in cols.items()}))
    return snaps


def _read_yaml(path, warnings):
    if not os.path.isfile(path):
        return None
    try:
        import yaml
    except ImportError:
        warnings.append("resolved.yaml not read: python3-yaml is not installed")
        return None
    try:
        with open(path) as f:
            return yaml.safe_load(f)
    except yaml.YAMLError as e:
        warnings.append(f"resolved.yaml not read: {str(e).splitlines()[0]}")
        return None


def load_run(path):
    """Reads RUN_DIR into a Run. Raises RunDirError listing every problem found."""
    if not os.path.isdir(path):
        raise RunDirError(f"run directory = {path}: does not exist or is not a directory")
    problems = [f"{f}: missing (required)" for f in ("summary.json", "timeseries.csv")
                if not os.path.isfile(os.path.join(path, f))]
    if problems:
        raise RunDirError(f"run directory = {path}:\n  " + "\n  ".join(problems))
    try:
        with open(os.path.join(path, "summary.json")) as f:
            summary = json.load(f)
    except (json.JSONDecodeError, UnicodeDecodeError) as e:
        raise RunDirError(f"summary.json: not valid JSON: {e}") from None
    if not isinstance(summary, dict):
        raise RunDirError(f"summary.json: top level = {type(summary).__name__}: expected an object")
    ts = read_csv(os.path.join(path, "timeseries.csv"))
    if "t" not in ts:
        problems.append("timeseries.csv: columns = " + ",".join(sorted(ts)) + ": missing required t")
    elif len(ts["t"]) == 0:
        problems.append("timeseries.csv: rows = 0: at least one sample is required")
    elif not np.isfinite(ts["t"]).all():
        problems.append("timeseries.csv: column t: every value must be finite")
    scenario = summary.get("scenario", {})
    if not isinstance(scenario, dict):
        problems.append(f"summary.json: scenario = {scenario!r}: expected an object")
        scenario = {}
    dim = scenario.get("dimension", 2)
    if dim not in (2, 3):
        problems.append(f"summary.json: scenario.dimension = {dim!r}: must be 2 or 3")
        dim = 2
    length = _number(problems, "scenario.length", scenario.get("length"), 1.0, positive=True)
    segments = _number_list(problems, "scenario.segments", scenario.get("segments"))
    sensors = _number_list(problems, "scenario.sensor_positions", scenario.get("sensor_positions"))
    radius = _number(problems, "scenario.cylinder_radius", scenario.get("cylinder_radius"), positive=True)
    snapshots = _snapshots(os.path.join(path, "shapes.csv"), problems)
    phases = _phases(problems, scenario, ts) if "t" in ts and len(ts["t"]) else []
    if problems:
        raise RunDirError(f"run directory = {path}:\n  " + "\n  ".join(problems))
    warnings = []
    absent = [c for c in ALWAYS_COLUMNS if c not in ts]
    if absent:
        warnings.append("timeseries.csv lacks contract columns " + ", ".join(absent))
    name = str(scenario.get("name") or os.path.basename(os.path.normpath(path)))
    return Run(path=path, summary=summary, ts=ts, snapshots=snapshots, phases=phases, name=name,
               dimension=int(dim), length=length, segments=segments, sensor_positions=sensors,
               cylinder_radius=radius, status=str(summary.get("status", "unknown")),
               message=str(summary.get("message", "")),
               resolved=_read_yaml(os.path.join(path, "resolved.yaml"), warnings), warnings=warnings)
