"""tentacle.run against `tentacle run`: the same run directory byte for byte, the same numbers in memory;
observers, determinism, interruption, run_many."""
import json
import os
import signal
import subprocess
import sys
import textwrap
import threading
import time

import numpy as np
import pytest

import tentacle

FILES = ("resolved.yaml", "timeseries.csv", "shapes.csv", "summary.json")


def same_run_directory(a, b):
    """Byte-identical files; summary.json's wall_seconds is the one value that differs between runs."""
    for name in FILES:
        x, y = (a / name).read_bytes(), (b / name).read_bytes()
        if name == "summary.json":
            jx, jy = json.loads(x), json.loads(y)
            jx.pop("wall_seconds"), jy.pop("wall_seconds")
            assert jx == jy
            strip = lambda t: b"\n".join(l for l in t.split(b"\n") if b'"wall_seconds"' not in l)
            assert strip(x) == strip(y), name
        else:
            assert x == y, name


@pytest.mark.parametrize("scenario", ["paper/seq2.yaml", "paper/problem_b_coil.yaml", "paper/experiment.yaml",
                                      "chain/seq1.yaml"])
def test_run_directory_is_the_clis(cli, source_dir, tmp_path, scenario):
    path = source_dir / "scenarios" / scenario
    sets = ["output.snapshot_every=0.1", "output.snapshots=[]"]
    spec = tentacle.Scenario.load(path, sets)
    # short runs: every phase 0.1 s
    n = len(spec.phases)
    for i in range(n):
        spec.set(f"phases[{i}].duration", 0.1)
        sets.append(f"phases[{i}].duration=0.1")
    args = [cli, "run", str(path), "--out", str(tmp_path / "cli"), "--quiet"]
    for s in sets:
        args += ["--set", s]
    p = subprocess.run(args, capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    r = tentacle.run(spec, out=tmp_path / "py", progress=False)
    assert r.finished and r.out == str(tmp_path / "py")
    same_run_directory(tmp_path / "cli", tmp_path / "py")
    # in memory: the same numbers as the files (shortest round-trip text is exact)
    m = tentacle.run(spec, progress=False)
    assert m.out is None and m.columns == r.columns
    np.testing.assert_array_equal(m.rows, r.rows)
    np.testing.assert_array_equal(m.shapes, r.shapes)
    assert m.summary["performance"] == r.summary["performance"]
    assert m.summary["final"] == r.summary["final"]
    assert m.steps == r.steps and m.t_end == r.t_end


def test_result_columns_and_summary():
    spec = tentacle.Scenario.default().set("phases[0].duration", 0.5).set("output.snapshots", [])
    r = tentacle.run(spec, progress=False)
    assert r.status == tentacle.Status.finished and str(r.status) == "ok"  # summary.json's word
    t = r["t"]
    assert t[0] == 0.0 and t[-1] == pytest.approx(0.5)
    assert np.all(np.diff(t) > 0)
    assert r.timeseries["tip_x"].shape == t.shape
    assert r.summary["status"] == "ok"
    with pytest.raises(KeyError, match="nope: no such column"):
        r["nope"]


def test_determinism_bit_identical():
    spec = tentacle.Scenario.default().set("output.snapshots", []).set("phases[0].duration", 0.3).set("controller.timing", "sampled") \
        .set("controller.rate_hz", 1000).set("sensors.angle_network.sampling.noise_std", 1e-4)
    a, b = tentacle.run(spec, progress=False), tentacle.run(spec, progress=False)
    np.testing.assert_array_equal(a.rows, b.rows)
    c = tentacle.run(spec.copy().set("seed", 7), progress=False)
    assert not np.array_equal(a.rows, c.rows)  # the noise depends on the seed: the test can fail


class Rows(tentacle.Observer):
    def __init__(self):
        self.columns, self.rows, self.snaps = None, [], []

    def on_start(self, columns):
        self.columns = list(columns)

    def on_row(self, t, row):
        self.rows.append(row.copy())

    def on_snapshot(self, t, shape):
        self.snaps.append((t, shape.copy()))


def test_observers_get_every_recorded_row_and_snapshot(tmp_path):
    spec = tentacle.Scenario.default().set("phases[0].duration", 0.3).set("output.snapshots", [0.0, 0.1, 0.3])
    obs = Rows()
    r = tentacle.run(spec, out=tmp_path / "o", observers=[obs], progress=False)
    assert obs.columns == r.columns
    np.testing.assert_array_equal(np.array(obs.rows), r.rows)
    assert [t for t, _ in obs.snaps] == [0.0, 0.1, 0.3]
    np.testing.assert_array_equal(np.vstack([s for _, s in obs.snaps]), r.shapes[:, 1:])


class StopAt(tentacle.Observer):
    def __init__(self, t, exc):
        self.t, self.exc = t, exc

    def on_row(self, t, row):
        if t >= self.t:
            raise self.exc


def test_an_observer_that_raises_stops_the_run_and_the_files_stay_valid(tmp_path):
    spec = tentacle.Scenario.default().set("phases[0].duration", 1.0).set("output.snapshots", [])
    with pytest.raises(RuntimeError, match="enough"):
        tentacle.run(spec, out=tmp_path / "o", observers=[StopAt(0.2, RuntimeError("enough"))], progress=False)
    summary = json.loads((tmp_path / "o" / "summary.json").read_text())
    assert summary["status"] == "interrupted"
    assert 0.2 <= summary["t_end"] < 0.25
    rows = (tmp_path / "o" / "timeseries.csv").read_text().splitlines()
    assert float(rows[-1].split(",")[0]) <= summary["t_end"]


def test_keyboard_interrupt_from_python_code(tmp_path):
    spec = tentacle.Scenario.default().set("phases[0].duration", 1.0).set("output.snapshots", [])
    with pytest.raises(KeyboardInterrupt) as e:
        tentacle.run(spec, out=tmp_path / "o", observers=[StopAt(0.1, KeyboardInterrupt())], progress=False)
    assert e.value.result is not None and str(e.value.result.status) == "interrupted"
    assert json.loads((tmp_path / "o" / "summary.json").read_text())["status"] == "interrupted"


def test_ctrl_c_stops_a_run_cleanly(tmp_path, source_dir):
    """A real SIGINT while C++ runs (the GIL released): the run ends as interrupted, its directory is
    published, and Python raises KeyboardInterrupt."""
    script = textwrap.dedent(f"""
        import os, signal, threading, tentacle
        spec = tentacle.Scenario.default().set("phases[0].duration", 200.0)
        threading.Timer(1.0, lambda: os.kill(os.getpid(), signal.SIGINT)).start()
        try:
            tentacle.run(spec, out={str(tmp_path / 'o')!r}, progress=False)
        except KeyboardInterrupt as e:
            print("interrupted at", e.result.t_end)
        """)
    t0 = time.monotonic()
    p = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120, env=os.environ)
    assert p.returncode == 0, p.stderr
    assert "interrupted at" in p.stdout
    assert time.monotonic() - t0 < 60  # it stopped long before the 200 s of simulated time
    summary = json.loads((tmp_path / "o" / "summary.json").read_text())
    assert summary["status"] == "interrupted" and 0 < summary["t_end"] < 200


def test_an_earlier_run_is_refused_unless_force(tmp_path):
    spec = tentacle.Scenario.default().set("phases[0].duration", 0.05).set("output.snapshots", [])
    tentacle.run(spec, out=tmp_path / "o", progress=False)
    before = (tmp_path / "o" / "timeseries.csv").read_bytes()
    with pytest.raises(OSError, match="use force=True to replace it"):
        tentacle.run(spec.copy().set("plant.theta.EI", 0.2), out=tmp_path / "o", progress=False)
    assert (tmp_path / "o" / "timeseries.csv").read_bytes() == before  # untouched
    r = tentacle.run(spec.copy().set("plant.theta.EI", 0.2), out=tmp_path / "o", progress=False, force=True)
    assert r.finished and (tmp_path / "o" / "timeseries.csv").read_bytes() != before


def test_an_observer_error_keeps_its_type_and_carries_the_result(tmp_path):
    spec = tentacle.Scenario.default().set("phases[0].duration", 0.5).set("output.snapshots", [])
    with pytest.raises(FileNotFoundError) as e:
        tentacle.run(spec, out=tmp_path / "o", observers=[StopAt(0.1, FileNotFoundError(2, "gone", "x.csv"))],
                     progress=False)
    assert e.value.errno == 2 and e.value.filename == "x.csv"
    assert str(e.value.result.status) == "interrupted" and 0.1 <= e.value.result.t_end < 0.15
