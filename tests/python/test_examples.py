"""The examples of examples/python/ run as a user runs them, and do what they say."""
import csv
import os
import subprocess
import sys


def run_example(source_dir, name, out):
    p = subprocess.run([sys.executable, str(source_dir / "examples" / "python" / name), str(out)], capture_output=True,
                       text=True, timeout=600, env=os.environ)
    assert p.returncode == 0, p.stdout + p.stderr
    return p.stdout


def test_sequence1(source_dir, tmp_path):
    out = run_example(source_dir, "sequence1.py", tmp_path)
    assert (tmp_path / "sequence1_error.png").stat().st_size > 10000
    assert (tmp_path / "seq1" / "figures" / "manifest.json").exists()
    assert "final error" in out


def test_chain_pid(source_dir, tmp_path):
    out = run_example(source_dir, "chain_pid.py", tmp_path)  # exit 0: within 2 % of the target
    assert (tmp_path / "chain_pid.png").exists()
    assert "target 1.4" in out


def test_gain_sweep(source_dir, tmp_path):
    run_example(source_dir, "gain_sweep.py", tmp_path)
    rows = list(csv.DictReader(open(tmp_path / "gain_sweep.csv")))
    assert len(rows) == 6 and all(r["status"] == "ok" for r in rows)
    # the paper's gains (20, 8) fail the corrected Theorem 1; k2 = 30 at k1 = 20 passes (docs/paper_notes.md)
    by = {(float(r["k1"]), float(r["k2"])): r for r in rows}
    assert by[(20.0, 8.0)]["certified"] == "False" and by[(20.0, 30.0)]["certified"] == "True"
