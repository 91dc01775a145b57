"""tentacle.Scenario against the command line: the same reader, --set paths, checks and messages."""
import pickle
import re
import subprocess

import pytest

import tentacle


def cli_problems(cli, path, sets=()):
    """The problem lines `tentacle validate` prints on stderr (exit 2), without their indent."""
    args = [cli, "validate", str(path)]
    for s in sets:
        args += ["--set", s]
    p = subprocess.run(args, capture_output=True, text=True)
    lines = [l[2:] for l in p.stderr.splitlines() if l.startswith("  ")]
    return p.returncode, lines


def py_problems(path, sets=()):
    try:
        spec = tentacle.Scenario.load(path, sets)
    except tentacle.ScenarioError as e:
        return [str(p) for p in e.problems]
    return [str(p) for p in spec.validate()]


def bad_files(source_dir):
    files = sorted((source_dir / "tests" / "data" / "bad").glob("*.yaml"))
    assert len(files) > 40
    return files


def test_bad_corpus_same_problems_as_cli(cli, source_dir):
    """Every malformed file of the corpus: the Python problems are the CLI's, in the same order, and include
    the file's `# expect:` lines."""
    checked = 0
    for f in bad_files(source_dir):
        text = f.read_text(encoding="utf-8", errors="replace")
        if "external" in text:  # the command line cannot supply a law: kind external is an error only there
            continue
        rc, lines = cli_problems(cli, f)
        assert rc == 2, f
        got = py_problems(f)
        assert got == lines, f
        for expect in re.findall(r"^# expect: (.*)$", text, flags=re.M):
            assert expect in got, (f, expect)
        checked += 1
    assert checked > 40


def test_set_same_messages_as_cli(cli, source_dir):
    seq1 = source_dir / "scenarios" / "paper" / "seq1.yaml"
    sets = ["plant.theta.EII=3", "plant.nodes=abc", "phases[7].duration=1", "plant.theta.EI=-1"]
    rc, lines = cli_problems(cli, seq1, sets)
    assert rc == 2
    assert py_problems(seq1, sets) == lines
    assert "--set plant.theta.EII: unknown key (did you mean 'EI'?)" in lines
    # one at a time through set(): the first bad one raises, naming the key, and leaves the spec unchanged
    spec = tentacle.Scenario.load(seq1)
    with pytest.raises(tentacle.ScenarioError) as e:
        spec.set("plant.theta.EII", 3)
    assert [str(p) for p in e.value.problems] == ["--set plant.theta.EII: unknown key (did you mean 'EI'?)"]
    assert isinstance(e.value, ValueError)
    assert e.value.problems[0].field == "--set plant.theta.EII"
    assert spec.overrides == []
    with pytest.raises(tentacle.ScenarioError) as e:
        spec.plant.nodes = 12.5
    assert "plant.nodes = 12.5: must be an integer" in [str(p) for p in e.value.problems]


def test_set_and_attributes_reach_the_resolved_file(cli, source_dir, tmp_path):
    seq2 = source_dir / "scenarios" / "paper" / "seq2.yaml"
    spec = tentacle.Scenario.load(seq2)
    spec.set("plant.theta.EI", 0.2)
    spec.controller.k1 = [25, 15]            # scenario level: reaches every phase, as --set does
    spec.phases[1].duration = 2.5
    spec.set("phases[0].torque", "{kind: step, at: 1}")  # a str is YAML text, as on the command line
    assert spec.plant.theta.EI == 0.2
    assert spec.get("phases[1].duration") == 2.5
    assert spec.phases[0].controller.k1 == [25.0, 15.0]
    assert spec.phases[0].torque.kind == "step"
    p = subprocess.run([cli, "run", str(seq2), "--out", str(tmp_path / "r"), "--quiet", "--set", "plant.theta.EI=0.2",
                        "--set", "controller.k1=[25, 15]", "--set", "phases[1].duration=2.5",
                        "--set", "phases[0].torque={kind: step, at: 1}", "--set", "phases[0].duration=0.01",
                        "--set", "phases[1].duration=0.01", "--set", "output.snapshots=[]"], capture_output=True, text=True)
    assert p.returncode in (0, 1), p.stderr
    cli_yaml = (tmp_path / "r" / "resolved.yaml").read_text()
    spec.set("phases[0].duration", 0.01).set("phases[1].duration", 0.01).set("output.snapshots", [])
    assert spec.to_yaml() == cli_yaml


def test_dict_round_trip_and_default(cli):
    default = tentacle.Scenario.default()
    shown = subprocess.run([cli, "show-default"], capture_output=True, text=True, check=True).stdout
    assert tentacle.Scenario.from_yaml(shown) == default
    d = default.to_dict()
    assert d["plant"]["theta"]["EI"] == default.plant.theta.EI
    again = tentacle.Scenario.from_dict(d)
    assert again.to_yaml() == default.to_yaml()
    d["plant"]["theta"]["EI"] = 0.3
    assert tentacle.Scenario.from_dict(d).plant.theta.EI == 0.3
    assert default.plant.theta.EI != 0.3  # to_dict() is a copy


def test_attributes_come_from_the_field_list():
    spec = tentacle.Scenario.default()
    assert {"plant", "integrator", "sensors", "controller", "phases", "output", "limits"} <= set(dir(spec))
    assert "EI" in dir(spec.plant.theta)
    with pytest.raises(AttributeError, match="plant.theta has no field 'EII'"):
        spec.plant.theta.EII
    with pytest.raises(AttributeError, match="plant.theta has no field 'EII'"):
        spec.plant.theta.EII = 1.0
    assert len(spec.phases) == 1
    with pytest.raises(IndexError):
        spec.phases[3]


def test_wrong_types_raise_type_error():
    spec = tentacle.Scenario.default()
    with pytest.raises(TypeError, match="expected a number, bool, str, list or dict, got object"):
        spec.set("plant.theta.EI", object())
    with pytest.raises(TypeError, match="expected a dict, got list"):
        tentacle.Scenario.from_dict([1, 2])
    with pytest.raises(TypeError, match="expected a tentacle.Scenario or a scenario file path, got int"):
        tentacle.run(3)


def test_non_finite_values_as_the_cli_spells_them():
    spec = tentacle.Scenario.default()
    with pytest.raises(tentacle.ScenarioError) as e:
        spec.set("plant.theta.EI", float("nan"))
    assert "plant.theta.EI = .nan: must be finite" in [str(p) for p in e.value.problems]


def test_unreadable_file(tmp_path):
    with pytest.raises(tentacle.ScenarioError) as e:
        tentacle.Scenario.load(tmp_path / "none.yaml")
    assert str(e.value.problems[0]) == f"{tmp_path / 'none.yaml'}: cannot read the scenario file"


def test_validate_lists_every_problem():
    spec = tentacle.Scenario.default().set("plant.theta.EI", -1).set("integrator.dt", -1e-3)
    got = [str(p) for p in spec.validate()]
    assert "plant.theta.EI = -1: must be > 0" in got
    assert "integrator.dt = -0.001: must be > 0" in got
    with pytest.raises(tentacle.ScenarioError) as e:
        tentacle.compile(spec)
    assert [str(p) for p in e.value.problems][:2] == got[:2]


def test_pickle():
    spec = tentacle.Scenario.default().set("plant.theta.EI", 0.25)
    back = pickle.loads(pickle.dumps(spec))
    assert back == spec and back.overrides == spec.overrides
