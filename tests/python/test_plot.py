"""Tests of python/tentacle_plot.py and the package tentacle.plot on the synthetic run directories of
make_fake_run.py. Run by ctest (tests/CMakeLists.txt; by hand see conftest.py) on the build tree's copy of the
script, build/python/tentacle_plot.py (TENTACLE_PLOT_SCRIPT), which imports the built package beside it.

The plotter runs as a subprocess, exactly as a user runs it. The checks: the expected figure set per scenario
(figures whose columns are absent are skipped, not drawn empty), valid non-empty PNG/SVG files, a unit on every
labelled axis and the scenario name in every title (from manifest.json, which records the labels of the drawn
axes), byte-identical output on a re-run, exit code 2 with the offending field named for bad run directories,
and the cylinder axis of the 3-D coil figure against a hand-derived value.
"""

import json
import os
import re
import shutil
import struct
import subprocess
import sys
import tempfile
import unittest
import xml.etree.ElementTree as ET

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
PLOTTER = os.environ.get("TENTACLE_PLOT_SCRIPT") or os.path.join(ROOT, "build", "python", "tentacle_plot.py")
sys.path.insert(0, HERE)
import make_fake_run  # noqa: E402

EXPECTED = {
    "seq": ["arm_snapshots", "arm_snapshots_phase1", "arm_snapshots_phase2", "error_evolution",
            "phase_portrait_theta", "sensors", "tip_curvature", "torque", "lyapunov"],
    "coil": ["arm_snapshots", "kappa_error_evolution", "phase_portrait_kappa_theta", "phase_portrait_kappa_q",
             "tip_curvature", "torque"],
    "chain": ["arm_snapshots", "arm_snapshots_phase1", "arm_snapshots_phase2", "kappa_error_evolution",
              "phase_portrait_kappa_theta", "tip_curvature", "film_sensors", "torque"],
    "minimal": ["tip_curvature", "torque"],
}
UNIT = re.compile(r"\[[^\[\]]+\]$")  # a label ends in "[unit]"


def run_plotter(*args):
    return subprocess.run([sys.executable, PLOTTER, *args], capture_output=True, text=True, timeout=300)


def python_with_matplotlib():
    """This interpreter when it has matplotlib and numpy, else the system one the plotter falls back to."""
    for py in (sys.executable, "/usr/bin/python3"):
        if os.path.exists(py) and subprocess.run([py, "-c", "import matplotlib, numpy"],
                                                 capture_output=True).returncode == 0:
            return py
    raise unittest.SkipTest("no python3 with matplotlib and numpy")


class PlotFakeRuns(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="tentacle_plot_test_")
        cls.runs = make_fake_run.make_all(cls.tmp)
        cls.results = {name: run_plotter(path) for name, path in cls.runs.items()}

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def manifest(self, name):
        with open(os.path.join(self.runs[name], "figures", "manifest.json")) as f:
            return json.load(f)

    def test_exit_code_zero(self):
        for name, res in self.results.items():
            with self.subTest(run=name):
                self.assertEqual(res.returncode, 0, res.stderr)

    def test_expected_figure_files_and_nothing_else(self):
        for name, figs in EXPECTED.items():
            with self.subTest(run=name):
                want = {f"{f}.{ext}" for f in figs for ext in ("png", "svg")} | {"manifest.json"}
                self.assertEqual(set(os.listdir(os.path.join(self.runs[name], "figures"))), want)

    def test_png_and_svg_are_valid_and_non_empty(self):
        for name, figs in EXPECTED.items():
            for fig in figs:
                with self.subTest(run=name, figure=fig):
                    base = os.path.join(self.runs[name], "figures", fig)
                    with open(base + ".png", "rb") as f:
                        png = f.read()
                    self.assertEqual(png[:8], b"\x89PNG\r\n\x1a\n")
                    self.assertEqual(png[12:16], b"IHDR")
                    width, height = struct.unpack(">II", png[16:24])
                    self.assertGreaterEqual(min(width, height), 300)
                    self.assertEqual(png[-8:-4], b"IEND")
                    root = ET.parse(base + ".svg").getroot()
                    self.assertEqual(root.tag, "{http://www.w3.org/2000/svg}svg")
                    self.assertGreater(len(list(root.iter())), 50)  # drawn content, not an empty canvas

    def test_every_labelled_axis_has_a_unit_and_titles_name_the_scenario(self):
        for name in EXPECTED:
            man = self.manifest(name)
            for fig in man["figures"]:
                with self.subTest(run=name, figure=fig["name"]):
                    self.assertIn(f"fake_{name}:", fig["title"])
                    labelled = [lab for ax in fig["axes"] for lab in ax.values()]
                    self.assertGreaterEqual(len(labelled), 2)
                    for lab in labelled:
                        self.assertRegex(lab, UNIT)

    def test_absent_columns_are_skipped_with_a_reason(self):
        skipped = {s["name"]: s["reason"] for s in self.manifest("minimal")["skipped"]}
        self.assertEqual(skipped["arm_snapshots"], "no shapes.csv")
        self.assertIn("wsv_err_", skipped["error_evolution"])
        self.assertIn("no theorem2 phase", skipped["phase_portrait_kappa_theta"])
        self.assertIn("skipped film_sensors", self.results["minimal"].stdout)

    def test_rerun_gives_identical_bytes(self):
        for name in ("seq", "coil"):
            with self.subTest(run=name):
                out = os.path.join(self.tmp, f"again_{name}")
                self.assertEqual(run_plotter(self.runs[name], "--out", out).returncode, 0)
                for f in sorted(os.listdir(out)):
                    with open(os.path.join(out, f), "rb") as a, \
                            open(os.path.join(self.runs[name], "figures", f), "rb") as b:
                        self.assertEqual(a.read(), b.read(), f)

    def test_format_and_out_options(self):
        out = os.path.join(self.tmp, "svg_only")
        res = run_plotter(self.runs["minimal"], "--format", "svg", "--out", out)
        self.assertEqual(res.returncode, 0, res.stderr)
        self.assertEqual(sorted(os.listdir(out)), ["manifest.json", "tip_curvature.svg", "torque.svg"])
        res = run_plotter(self.runs["minimal"], "--format", "png,jpg", "--out", out)
        self.assertEqual(res.returncode, 2)
        self.assertIn("--format = png,jpg: each entry must be one of png, svg, pdf", res.stderr)

    def test_diverged_run_is_plotted_and_flagged(self):
        path = os.path.join(self.tmp, "diverged")
        shutil.copytree(self.runs["minimal"], path, ignore=shutil.ignore_patterns("figures"))
        with open(os.path.join(path, "summary.json")) as f:
            summary = json.load(f)
        summary["status"] = "diverged"
        with open(os.path.join(path, "summary.json"), "w") as f:
            json.dump(summary, f)
        with open(os.path.join(path, "timeseries.csv"), "a") as f:
            f.write("1.01,0,nan,nan,nan,nan,nan,inf,nan\n")
        res = run_plotter(path)
        self.assertEqual(res.returncode, 0, res.stderr)
        with open(os.path.join(path, "figures", "manifest.json")) as f:
            titles = [fig["title"] for fig in json.load(f)["figures"]]
        self.assertEqual(len(titles), 2)
        for t in titles:
            self.assertTrue(t.endswith("[run diverged]"), t)


class BadRunDirs(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="tentacle_plot_bad_")
        self.good = os.path.join(self.tmp, "good")
        make_fake_run.make_minimal(self.good)

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def assertRejected(self, path, *messages):
        res = run_plotter(path)
        self.assertEqual(res.returncode, 2, res.stdout + res.stderr)
        for m in messages:
            self.assertIn(m, res.stderr)
        self.assertFalse(os.path.exists(os.path.join(path, "figures")))

    def edit(self, fname, fn):
        p = os.path.join(self.good, fname)
        with open(p) as f:
            text = f.read()
        with open(p, "w") as f:
            f.write(fn(text))

    def test_missing_directory(self):
        self.assertRejected(os.path.join(self.tmp, "nope"), "does not exist or is not a directory")

    def test_missing_required_files(self):
        empty = os.path.join(self.tmp, "empty")
        os.mkdir(empty)
        self.assertRejected(empty, "summary.json: missing (required)", "timeseries.csv: missing (required)")

    def test_invalid_json(self):
        self.edit("summary.json", lambda s: s[:-5])
        self.assertRejected(self.good, "summary.json: not valid JSON")

    def test_non_numeric_cell(self):
        self.edit("timeseries.csv", lambda s: s.replace("\n0.01,0,0.05,", "\n0.01,0,abc,", 1))
        self.assertRejected(self.good, "timeseries.csv: line 3, column tau_theta = 'abc': not a number")

    def test_ragged_row(self):
        self.edit("timeseries.csv", lambda s: s + "2.0,0\n")
        self.assertRejected(self.good, "timeseries.csv: line 103 = 2 fields: the header has 9")

    def test_every_summary_problem_is_listed(self):
        def broken(text):
            d = json.loads(text)
            d["scenario"].update({"dimension": 4, "length": -1.0})
            d["scenario"]["phases"][0]["t_end"] = "late"
            return json.dumps(d)
        self.edit("summary.json", broken)
        self.assertRejected(self.good, "scenario.dimension = 4: must be 2 or 3", "scenario.length = -1.0: must be > 0",
                            "scenario.phases[0].t_end = 'late': expected a finite number")


class CylinderAxis(unittest.TestCase):
    """The cylinder of the 3-D figure sits on the target coil (python/tentacle/plot/arm.py)."""

    def test_axis_of_the_paper_coil_and_points_of_the_ideal_coil_on_it(self):
        py = python_with_matplotlib()
        tmp = tempfile.mkdtemp(prefix="tentacle_plot_cyl_")
        self.addCleanup(shutil.rmtree, tmp, True)
        paper, planar = os.path.join(tmp, "paper"), os.path.join(tmp, "planar")
        make_fake_run.make_coil(paper)
        make_fake_run.make_coil(planar)
        with open(os.path.join(planar, "summary.json")) as f:
            summary = json.load(f)
        summary["scenario"]["phases"][0]["target_kappa"] = [10.0, 0.0]
        with open(os.path.join(planar, "summary.json"), "w") as f:
            json.dump(summary, f)
        script = (
            "import json, sys; sys.path.insert(0, sys.argv[1])\n"
            "from tentacle.plot.rundir import load_run\n"
            "from tentacle.plot.arm import cylinder_axis\n"
            "out = [[list(map(float, v)) for v in cylinder_axis(load_run(d))] for d in sys.argv[2:]]\n"
            "print(json.dumps(out))\n")
        res = subprocess.run([py, "-c", script, os.path.dirname(os.path.abspath(PLOTTER)), paper, planar],
                             capture_output=True, text=True)
        self.assertEqual(res.returncode, 0, res.stderr)
        (c_paper, a_paper), (c_planar, a_planar) = json.loads(res.stdout)
        # By hand: vertical base, t(0) = (0,0,1), dt/dtheta = (-1,0,0), dt/dq = (0,-1,0); kappa_d = (10, 0.2):
        # n = (-10, -0.2, 0)/sqrt(100.04), centre = 0.1 n, axis = t x n = (-n_y, n_x, 0).
        # shapes.csv holds 10 significant digits (theta(0) = 1.570796327), hence 1e-9.
        nx, ny = -10 / 100.04 ** 0.5, -0.2 / 100.04 ** 0.5
        for g, w in zip(c_paper, (0.1 * nx, 0.1 * ny, 0.0)):
            self.assertAlmostEqual(g, w, delta=1e-9)
        for g, w in zip(a_paper, (-ny, nx, 0.0)):
            self.assertAlmostEqual(g, w, delta=1e-9)
        # The ideal planar coil theta = pi/2 + 10 s winds on a cylinder of radius 1/10 = r: every point of its
        # backbone (trapezoid rule, 960 steps) lies within 1e-4 m of the cylinder drawn for kappa_d = (10, 0).
        import math
        s = [n / 960 for n in range(961)]
        for p in make_fake_run.backbone(s, [math.pi / 2 + 10 * x for x in s], [math.pi / 2] * len(s)):
            d = [p[k] - c_planar[k] for k in range(3)]
            along = sum(d[k] * a_planar[k] for k in range(3))
            self.assertAlmostEqual(math.sqrt(max(sum(x * x for x in d) - along * along, 0.0)), 0.1, delta=1e-4)

if __name__ == "__main__":
    unittest.main()
