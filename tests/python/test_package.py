"""The package as built and installed (python/CMakeLists.txt): the build tree's copy of the pure Python matches
the sources, the extension is the one of this build, and the install component `python` gives a package that
imports from any directory."""

import filecmp
import os
import pathlib
import subprocess
import sys

import pytest

import tentacle


def _python_files(root):
    return sorted(p.relative_to(root).as_posix() for p in pathlib.Path(root).rglob("*")
                  if p.is_file() and "__pycache__" not in p.parts and (p.suffix in (".py", ".pyi") or p.name == "py.typed"))


def test_the_package_imported_is_the_build_trees(build_dir):
    assert pathlib.Path(tentacle.__file__).resolve().parent == (build_dir / "python" / "tentacle").resolve()
    so = list((build_dir / "python" / "tentacle").glob("_tentacle*.so"))
    assert len(so) == 1, so
    assert pathlib.Path(tentacle._tentacle.__file__).resolve() == so[0].resolve()


def test_build_tree_copy_is_the_sources(source_dir, build_dir):
    src, dst = source_dir / "python" / "tentacle", build_dir / "python" / "tentacle"
    files = _python_files(src)
    assert "plot/arm.py" in files and "__init__.py" in files
    assert _python_files(dst) == files  # nothing missing, no copy of a removed file
    _, mismatch, errors = filecmp.cmpfiles(src, dst, files, shallow=False)
    assert (mismatch, errors) == ([], []), "stale copies in build/python: rebuild"
    assert filecmp.cmp(source_dir / "python" / "tentacle_plot.py", build_dir / "python" / "tentacle_plot.py",
                       shallow=False)


def test_version_is_the_clis(cli):
    out = subprocess.run([cli, "--version"], capture_output=True, text=True, check=True).stdout
    assert tentacle.__version__ in out.split(), out


def test_install_component_python_imports_from_anywhere(build_dir, tmp_path):
    # DESTDIR stages the install under tmp_path (the component's destination is the interpreter's platlib)
    cmake = os.environ.get("TENTACLE_CMAKE", "cmake")
    env = dict(os.environ, DESTDIR=str(tmp_path / "stage"))
    subprocess.run([cmake, "--install", str(build_dir), "--component", "python"], env=env, check=True,
                   capture_output=True, text=True)
    [site] = {p.parent.parent for p in (tmp_path / "stage").rglob("tentacle/__init__.py")}
    installed = site / "tentacle"
    assert list(installed.glob("_tentacle*.so")) and (installed / "plot" / "arm.py").is_file()
    assert not list(installed.rglob("__pycache__"))
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PYTHONPATH"] = str(site)
    run_dir = tmp_path / "elsewhere"
    run_dir.mkdir()
    res = subprocess.run([sys.executable, "-c", "import tentacle, tentacle.plot; print(tentacle.__file__)"],
                         cwd=run_dir, env=env, capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    assert pathlib.Path(res.stdout.strip()) == installed / "__init__.py"


def test_full_install_leaves_the_python_component_out(build_dir, tmp_path):
    # a full install into a prefix must not write into the interpreter's platlib
    cmake = os.environ.get("TENTACLE_CMAKE", "cmake")
    env = dict(os.environ, DESTDIR=str(tmp_path / "stage"))
    subprocess.run([cmake, "--install", str(build_dir), "--prefix", "/opt/tentacle"], env=env, check=True,
                   capture_output=True, text=True)
    stage = tmp_path / "stage"
    assert (stage / "opt" / "tentacle" / "share" / "tentacle" / "tentacle_plot.py").is_file()
    assert not list(stage.rglob("_tentacle*.so"))
    assert {p.relative_to(stage).parts[0] for p in stage.iterdir()} == {"opt"}


@pytest.mark.parametrize("where", ["build", "source"])
def test_plot_script_finds_the_built_package(where, build_dir, source_dir, tmp_path):
    # the build tree's copy imports the package beside it; the source tree's never imports python/tentacle/
    # (no extension there): with only the build tree on PYTHONPATH it imports that one
    script = (build_dir / "python" if where == "build" else source_dir / "python") / "tentacle_plot.py"
    res = subprocess.run([sys.executable, str(script), str(tmp_path / "missing")], cwd=tmp_path,
                         capture_output=True, text=True)
    assert res.returncode == 2, res.stderr  # got past the imports to the run-directory check
    assert "does not exist or is not a directory" in res.stderr
