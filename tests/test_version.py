"""The version has one source (hopper._version): pyproject.toml reads it, and an installed distribution carries it."""
import tomllib
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path

import pytest

import hopper
from hopper._version import __version__

ROOT = Path(__file__).resolve().parents[1]


def test_pyproject_takes_the_version_from_the_package():
    project = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))
    assert "version" not in project["project"] and "version" in project["project"]["dynamic"]
    assert project["tool"]["setuptools"]["dynamic"]["version"] == {"attr": "hopper._version.__version__"}
    assert hopper.__version__ == __version__


def test_the_installed_distribution_has_the_package_version():
    try:
        installed = version("hopper")
    except PackageNotFoundError:
        pytest.skip("hopper is not installed (a source tree on the path)")
    assert installed == __version__
