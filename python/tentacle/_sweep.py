"""Sweeps from Python (docs/sweeps.md): the tasks of a sweep file on threads or on a Dask cluster, and the results
table as NumPy arrays.

    res = tentacle.sweep("scenarios/sweeps/seq1_gain_map.yaml")            # threads, os.cpu_count() of them
    res = tentacle.sweep(path, client=dask.distributed.Client(...))         # one task per Dask task
    res["settling_time.sequence1"], res.columns, res.csv, res.to_pandas()

Every runner computes a task's line of results.csv from (sweep file, base scenario, task index) alone, so the
table is byte for byte the same whether the tasks ran on threads, on Dask workers or in `tentacle sweep`. With
``out=DIR`` the runners write DIR through the very files the CLI writes (the journal of shard 0/1, then the
merge into results.csv): a rerun with the same ``out`` skips the tasks already done, and ``tentacle sweep merge``
and ``tentacle plot`` read it.
"""

import csv
import io
import os
import threading
import time
from concurrent.futures import ThreadPoolExecutor, as_completed

from . import _tentacle
from ._tentacle import SweepPlan, csv_line

__all__ = ["SweepPlan", "SweepResults", "sweep", "run_sweep", "merge_sweep"]


def _plan(sweep) -> SweepPlan:
    if isinstance(sweep, SweepPlan):
        return sweep
    if isinstance(sweep, (str, os.PathLike)):
        return SweepPlan.load(os.fspath(sweep))
    raise TypeError(f"sweep: expected a sweep file path or a tentacle.SweepPlan, got {type(sweep).__name__}")


def _number_or_nan(cell):
    return float("nan") if cell == "" else float(cell)


class SweepResults:
    """A sweep's results table (DIR/results.csv, docs/sweeps.md#columns).

    columns     the column names, in order
    csv         the exact text of results.csv: the header line and one line per task, by task index
    r["col"]    one column as a NumPy array: float64 when every cell is a number or empty (NaN), else str
    len(r)      the number of tasks (rows)
    to_pandas() a pandas.DataFrame of the same columns (needs pandas)
    out         the sweep directory when the sweep was run with out=DIR, else None
    """

    def __init__(self, text, name="", fingerprint="", out=None):
        self.csv = text
        self.name = name
        self.fingerprint = fingerprint
        self.out = out
        rows = list(csv.reader(io.StringIO(text, newline="")))
        if not rows:
            raise ValueError("results: no header line")
        self.columns = rows[0]
        self._rows = rows[1:]
        self._cache = {}

    def __len__(self):
        return len(self._rows)

    def __contains__(self, column):
        return column in self.columns

    def __iter__(self):
        return iter(self.columns)

    def __repr__(self):
        return f"<tentacle.SweepResults {self.name}: {len(self)} tasks, {len(self.columns)} columns>"

    def cells(self, column):
        """One column's cells as the text in results.csv (a list of str)."""
        try:
            k = self.columns.index(column)
        except ValueError:
            raise KeyError(f"{column!r}: not a column of this sweep (columns: {', '.join(self.columns)})") from None
        return [row[k] if k < len(row) else "" for row in self._rows]

    def __getitem__(self, column):
        import numpy as np

        if column not in self._cache:
            cells = self.cells(column)
            try:
                arr = np.array([_number_or_nan(c) for c in cells], dtype=np.float64)
            except ValueError:
                arr = np.array(cells, dtype=str)
            arr.setflags(write=False)
            self._cache[column] = arr
        return self._cache[column]

    def to_dict(self):
        """{column: NumPy array}, in column order."""
        return {c: self[c] for c in self.columns}

    def to_pandas(self):
        """The table as a pandas.DataFrame (numbers as float64, text as str); ImportError without pandas."""
        try:
            import pandas as pd
        except ImportError as e:
            raise ImportError("SweepResults.to_pandas needs pandas (Debian's python3-pandas); the columns are "
                              "NumPy arrays without it: results[column]") from e
        return pd.DataFrame({c: self[c] for c in self.columns}, columns=self.columns)

    @classmethod
    def load(cls, directory):
        """The results of a sweep directory (its results.csv and manifest.json)."""
        import json

        directory = os.fspath(directory)
        with open(os.path.join(directory, "results.csv"), newline="") as f:
            text = f.read()
        name = fingerprint = ""
        try:
            with open(os.path.join(directory, "manifest.json")) as f:
                m = json.load(f)
            name, fingerprint = m.get("name", ""), m.get("fingerprint", "")
        except (OSError, ValueError):
            pass
        return cls(text, name, fingerprint, directory)


# ---- Dask: a module-level task function, the plan loaded once per worker process --------------------------------
_PLANS = {}
_PLANS_LOCK = threading.Lock()


def _plan_on_worker(state):
    """The plan of `state` (SweepPlan.__getstate__(): its source and fingerprint), read once per process."""
    with _PLANS_LOCK:
        plan = _PLANS.get(state)
        if plan is None:
            from_file, source, fingerprint = state
            plan = SweepPlan.load(source) if from_file else SweepPlan.from_text(*source)
            if plan.fingerprint != fingerprint:
                raise ValueError(f"sweep {plan.name}: the sweep file or its base scenario changed on this worker "
                                 f"(fingerprint {plan.fingerprint}, the client's {fingerprint})")
            _PLANS[state] = plan
    return plan


def _dask_task(state, index):
    """One task's line of results.csv, on a Dask worker (the sweep file must be readable there)."""
    return _plan_on_worker(state).run_task(index)


def _on_threads(plan, todo, threads, record):
    with ThreadPoolExecutor(max_workers=threads) as pool:
        futures, recorded = {}, set()
        try:
            for i in todo:
                futures[pool.submit(_timed, plan, i)] = i
            for f in as_completed(futures):
                line, wall = f.result()
                record(futures[f], line, wall)
                recorded.add(f)
        except BaseException:
            # Ctrl-C or a failure: no new task starts; the running ones finish and are recorded (a second
            # Ctrl-C while they finish stops at once)
            for f in futures:
                f.cancel()
            for f in futures:
                if f not in recorded and not f.cancelled():
                    try:
                        line, wall = f.result()
                    except Exception:  # noqa: BLE001 (the first error is the one raised)
                        continue
                    record(futures[f], line, wall)
            raise


def _timed(plan, i):
    t0 = time.perf_counter()
    line = plan.run_task(i)
    return line, time.perf_counter() - t0


def _on_dask(plan, todo, client, record):
    from distributed import as_completed as dask_completed

    state = plan.__getstate__()
    futures = client.map(_dask_task, [state] * len(todo), todo, pure=False)
    index = {f.key: i for f, i in zip(futures, todo)}
    try:
        for f in dask_completed(futures):
            record(index[f.key], f.result(), 0.0)
    except BaseException:
        client.cancel(futures)
        raise


def sweep(sweep, client=None, threads=None, out=None) -> SweepResults:
    """Runs every task of a sweep and returns its results table.

    sweep    a sweep file (path) or a tentacle.SweepPlan
    client   a dask.distributed.Client: each task runs on the cluster (client.map over the task indices; a
             worker reads the sweep file once, so it must see the same file: a shared file system, or a plan
             from SweepPlan.from_text, whose text travels with the task); None: threads of this process
    threads  without a client: this many threads (default os.cpu_count()); the tasks release the GIL
    out      a directory: also write it as `tentacle sweep --out` does (sweep.yaml, base.yaml, manifest.json,
             the journal shards/shard-0-of-1.csv, results.csv). A rerun skips the tasks it already holds; a
             directory of another sweep raises ScenarioError. `tentacle plot DIR` draws its figures.

    The table is the same bytes whatever runs it. Raises ScenarioError (every problem) for a bad sweep file.
    """
    plan = _plan(sweep)
    if client is None:
        threads = (os.cpu_count() or 1) if threads is None else int(threads)
        if threads < 1:
            raise ValueError(f"threads = {threads}: must be >= 1")
    journal, done = None, {}
    if out is not None:
        out = os.fspath(out)
        journal = _tentacle.SweepJournal(plan, out)
        done = {t: s for t, s in journal.done().items() if s != "crashed"}
    todo = [i for i in range(plan.n_tasks) if i not in done]
    lines = {}
    lock = threading.Lock()

    def record(i, line, wall):
        with lock:
            lines[i] = line
            if journal is not None:
                journal.append(i, line, wall)

    try:
        if todo:
            if client is None:
                _on_threads(plan, todo, min(threads, len(todo)), record)
            else:
                _on_dask(plan, todo, client, record)
    finally:
        if journal is not None:
            journal.close()
    if out is None:
        text = csv_line(plan.header) + "".join(lines[i] for i in range(plan.n_tasks))
        return SweepResults(text, plan.name, plan.fingerprint, None)
    outcome = merge_sweep(out)
    if not outcome["written"]:
        raise RuntimeError(f"{out}: results.csv not written: tasks {outcome['missing'][:20]} have no line")
    return SweepResults.load(out)


def run_sweep(sweep, out, jobs=1, shard=(0, 1), keep_runs=False, progress=False) -> dict:
    """`tentacle sweep SWEEP --out OUT --jobs JOBS --shard I/N [--keep-runs]`: shard (i, n) of the sweep on
    `jobs` worker processes into the directory `out`, resumable. Returns the outcome: shard_tasks, skipped (done
    before), ran, not_finished, crashed, interrupted, merged (results.csv written: every shard is done),
    wall_seconds. Raises ScenarioError for a bad sweep or another sweep's directory, OSError when it cannot
    write."""
    return _tentacle.run_sweep(_plan(sweep), os.fspath(out), int(jobs), tuple(shard), bool(keep_runs),
                               bool(progress))


def merge_sweep(directory) -> dict:
    """`tentacle sweep merge DIR`: gathers the shards' journals into DIR/results.csv. Returns n_tasks, present,
    missing (task indices without a line), statuses ({status: count}) and written (results.csv written: only
    when no task is missing). Raises ScenarioError for journals of another sweep or that disagree."""
    return _tentacle.merge_sweep(os.fspath(directory))
