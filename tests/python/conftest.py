"""Fixtures of the Python package's tests (tests/python, pytest).

ctest runs each test file with (tests/CMakeLists.txt):
  PYTHONPATH            the build tree's package directory, build/python/ (tentacle/ with its extension)
  TENTACLE_CLI          the `tentacle` executable of the same build
  TENTACLE_SOURCE_DIR   the source tree (scenarios/, tests/data/)
  TENTACLE_PLOT_SCRIPT  build/python/tentacle_plot.py, the script `tentacle plot` runs
  TENTACLE_BUILD_DIR    the build tree (for its install rules), TENTACLE_CMAKE the cmake that configured it
By hand:  PYTHONPATH=build/python TENTACLE_CLI=build/tentacle /usr/bin/python3 -m pytest -q tests/python
(the source and plot-script paths then default to this checkout and its build/).
"""

import os
import pathlib

import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("TENTACLE_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))


def _env_path(name, default):
    value = os.environ.get(name)
    return pathlib.Path(value) if value else default


@pytest.fixture(scope="session")
def source_dir():
    """The source tree (pathlib.Path)."""
    return SOURCE_DIR


@pytest.fixture(scope="session")
def build_dir():
    """The build tree (pathlib.Path)."""
    return _env_path("TENTACLE_BUILD_DIR", SOURCE_DIR / "build")


@pytest.fixture(scope="session")
def cli(build_dir):
    """Path of the `tentacle` executable (str)."""
    path = _env_path("TENTACLE_CLI", build_dir / "tentacle")
    assert path.is_file(), f"TENTACLE_CLI = {path}: not a file (build the target tentacle)"
    return str(path)


@pytest.fixture(scope="session")
def plot_script(build_dir):
    """The build tree's tentacle_plot.py, beside the built package it imports (pathlib.Path)."""
    return _env_path("TENTACLE_PLOT_SCRIPT", build_dir / "python" / "tentacle_plot.py")
