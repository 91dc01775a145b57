"""tentacle.check_gains and synthesize against `tentacle check-gains --json`."""
import json
import subprocess

import tentacle


def test_check_gains_is_the_clis_json(cli, source_dir):
    for name in ("seq1.yaml", "problem_b_coil.yaml"):
        path = source_dir / "scenarios" / "paper" / name
        p = subprocess.run([cli, "check-gains", str(path), "--json"], capture_output=True, text=True)
        got = tentacle.check_gains(tentacle.Scenario.load(path))
        assert got["exit_status"] == p.returncode
        assert got == json.loads(p.stdout)
    # the paper's gains fail the corrected conditions; k2 = 30 passes (README's tour)
    seq1 = tentacle.Scenario.load(source_dir / "scenarios" / "paper" / "seq1.yaml")
    assert tentacle.check_gains(seq1)["exit_status"] == 1
    assert tentacle.check_gains(seq1.copy().set("controller.k2", 30))["exit_status"] == 0


def test_synthesize_is_the_clis(cli, source_dir):
    path = source_dir / "scenarios" / "paper" / "seq1.yaml"
    p = subprocess.run([cli, "check-gains", str(path), "--json", "--synthesize", "0.5"], capture_output=True, text=True)
    cli_checks = json.loads(p.stdout)["checks"]
    got = tentacle.synthesize(tentacle.Scenario.load(path), 0.5)
    assert len(got) == len(cli_checks) > 0
    for g, c in zip(got, cli_checks):
        assert g["phase"] == c["phase"] and g["channel"] == c["channel"]
        assert g["k1"] == c["synthesis"]["k1"] and g["k2"] == c["synthesis"]["k2"]
        assert g["found"] == c["synthesis"]["found"]
