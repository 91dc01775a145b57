"""Figures of sweep directories (tentacle/plot/sweep.py, `tentacle plot SWEEP_DIR`): on the synthetic directories
of make_fake_sweep.py (the figure set per kind of sweep, non-empty PNG/SVG files, the success rate and the
certificate counts the figures print, every problem of a broken directory at once with exit 2), and on real
sweep directories written by `tentacle sweep` (a small gain map with random draws; a one-axis sweep).
"""

import json
import os
import subprocess
import sys

import pytest

from tentacle.plot.sweep import make_sweep_figures
from tentacle.plot.sweepdir import SweepDirError, is_sweep_dir, load_sweep

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import make_fake_sweep  # noqa: E402

PNG = b"\x89PNG\r\n\x1a\n"


def _names(manifest):
    return [f["name"] for f in manifest["figures"]]


def _check_files(outdir, manifest):
    for f in manifest["figures"]:
        for name in f["files"]:
            path = os.path.join(outdir, name)
            assert os.path.getsize(path) > 1000, path
            with open(path, "rb") as fh:
                head = fh.read(200)
            assert head.startswith(PNG) if name.endswith(".png") else b"<svg" in head or b"<?xml" in head, path


def test_fake_gain_map(tmp_path):
    d = make_fake_sweep.gain_map_dir(str(tmp_path / "map"))
    assert is_sweep_dir(d)
    m = make_sweep_figures(d, formats=["png"])
    assert _names(m) == ["gain_map_sequence1", "monte_carlo", "monte_carlo_params", "unmodelled"]
    assert {s["name"] for s in m["skipped"]} == {"axis_metrics"}
    _check_files(m["out"], m)
    with open(os.path.join(m["out"], "manifest.json")) as f:
        assert _names(json.load(f)) == _names(m)
    sw = load_sweep(d)
    assert [a.path for a in sw.axes] == ["controller.k1", "controller.k2"] and [a.log for a in sw.axes] == [False, True]
    assert sw.axes[0].values.size == 13 and sw.axes[1].values.size == 11 and sw.phases[0].M == 10.0


def test_fake_monte_carlo_success_rate(tmp_path):
    d = make_fake_sweep.monte_carlo_dir(str(tmp_path / "mc"))
    m = make_sweep_figures(d, formats=["png", "svg"], tolerance=0.02)
    assert _names(m) == ["monte_carlo", "monte_carlo_params", "unmodelled"]
    _check_files(m["out"], m)
    # the success rate: the runs that completed the phase with |final| < 0.02 |initial| (manifest.json has it)
    sw = load_sweep(d)
    import numpy as np

    fe, e0 = np.abs(sw.num("final_error.step1")), np.abs(sw.num("initial_error.step1"))
    ok = int(((fe < 0.02 * e0) & (sw.text("status") == "finished")).sum())
    with open(os.path.join(m["out"], "manifest.json")) as f:
        mc = next(f for f in json.load(f)["figures"] if f["name"] == "monte_carlo")
    assert "0.02 |initial error|" in mc["title"]
    assert mc["success"]["step1"]["success"] == ok and mc["success"]["step1"]["runs"] == 60 and 0 < ok < 60
    assert mc["success"]["step1"]["completed"] == 59  # task 7 diverged (make_fake_sweep.py)


def test_a_broken_sweep_directory_names_every_problem(tmp_path):
    d = make_fake_sweep.monte_carlo_dir(str(tmp_path / "bad"))
    with open(os.path.join(d, "results.csv"), "a") as f:
        f.write("60,1,2\n")
    os.remove(os.path.join(d, "manifest.json"))
    with pytest.raises(SweepDirError) as e:
        load_sweep(d)
    text = str(e.value)
    assert "manifest.json: missing" in text and "line 62 = 3 fields: the header has" in text


def test_cli_plot_of_a_real_sweep(cli, tmp_path):
    sweep = tmp_path / "map.yaml"
    sweep.write_text("""name: small_map
set:
  output.snapshots: []
  phases[0].duration: 0.5
axes:
  - {path: controller.k1, linspace: [0, 40, 3]}
  - {path: controller.k2, logspace: [0, 1.5, 3]}
random:
  samples: 2
  draws:
    - {path: plant.theta.EI, dist: uniform, low: 0.09, high: 0.11}
metrics: [status, t_fail, initial_error, final_error, settling_time, certificate, unmodelled]
""")
    out = tmp_path / "map"
    p = subprocess.run([cli, "sweep", str(sweep), "--out", str(out), "--jobs", "2", "--quiet"], capture_output=True,
                       text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    p = subprocess.run([cli, "plot", str(out)], capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    with open(out / "figures" / "manifest.json") as f:
        m = json.load(f)
    assert _names(m) == ["gain_map_sequence1", "monte_carlo", "monte_carlo_params", "unmodelled"]
    _check_files(out / "figures", m)


def test_plot_of_a_one_axis_sweep(cli, tmp_path):
    """The sampled law on either side of its stability limit (docs/scenario_schema.md: unstable at 1 kHz, stable
    from about 4 kHz): the axis figure names where the runs change from failed to finished."""
    sweep = tmp_path / "rate.yaml"
    sweep.write_text("""set:
  output.snapshots: []
  phases[0].duration: 0.05
  integrator.dt: 1.0e-5
  controller.timing: sampled
axes:
  - {path: controller.rate_hz, values: [1000, 2000, 5000, 10000]}
""")
    out = tmp_path / "rate"
    p = subprocess.run([cli, "sweep", str(sweep), "--out", str(out), "--quiet"], capture_output=True, text=True,
                       timeout=300)
    assert p.returncode == 0, p.stderr
    m = make_sweep_figures(str(out), formats=["png"])
    assert _names(m) == ["axis_metrics"]
    _check_files(m["out"], m)
    assert "change from failed to finished between 2000 and 5000" in m["figures"][0]["title"]


def test_cli_plot_exit_2_for_a_sweep_directory_without_results(cli, tmp_path):
    d = make_fake_sweep.monte_carlo_dir(str(tmp_path / "nores"))
    os.remove(os.path.join(d, "results.csv"))
    # without results.csv it is no sweep directory, and no run directory either
    p = subprocess.run([cli, "plot", d], capture_output=True, text=True, timeout=300)
    assert p.returncode == 2 and "summary.json" in p.stderr
