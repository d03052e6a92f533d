"""Suite-wide settings: property tests run a fixed, derandomised set of examples under CI (CI=true), so a clean
run is reproducible; locally they explore new examples and keep the failures in .hypothesis/."""
import os
import re
import shutil
import signal
from pathlib import Path

import pytest
from hypothesis import settings

# Until the radial kernels compiled ahead of time are built here, the suite runs on numba's dispatchers: no test's
# command then waits on that module's first build (8-20 s, one process at a time). tests/stress/test_kernels.py
# builds and checks the module itself.
from hopper.stress import aot  # noqa: E402  (imports neither numba nor the module)

if not aot.is_built():
    os.environ.setdefault("HOPPER_KERNELS", "numba")

import hopper  # noqa: E402
from hopper import __version__, kernel_sources
from hopper.dem.lammps import available as lammps_available
from hopper.units import UNITS, allowed

# The Ctrl-C tests send SIGINT to the suite's own process and to the commands it starts. A suite started as a
# background job of a shell without job control (`(cmd &)`, nohup in a subshell) inherits SIGINT ignored, and so would
# its commands: every Ctrl-C test then fails (seen in a fresh venv, 2026-12-20). The suite takes Ctrl-C as Python does.
if signal.getsignal(signal.SIGINT) is signal.SIG_IGN:
    signal.signal(signal.SIGINT, signal.default_int_handler)

settings.register_profile("ci", derandomize=True, print_blob=True)
if os.environ.get("CI") == "true":
    settings.load_profile("ci")


def pytest_collection_modifyitems(config, items):
    """Tests marked `lammps` need the optional [lammps] extra: without it they are skipped with the reason, so the
    README's `pip install '.[test]' && python -m pytest -n 2` passes; `.ci/run` installs the extra and runs them."""
    if lammps_available():
        return
    skip = pytest.mark.skip(reason="needs the [lammps] extra: pip install '.[lammps]' (LAMMPS is not installed)")
    for item in items:
        if "lammps" in item.keywords:
            item.add_marker(skip)


@pytest.fixture
def package_copy(tmp_path, monkeypatch) -> Path:
    """A copy of the hopper package (without its caches) that hopper.kernel_sources digests in place of the real
    one, to edit."""
    copy = tmp_path / "hopper"
    shutil.copytree(Path(hopper.__file__).resolve().parent, copy, ignore=shutil.ignore_patterns("__pycache__"))
    monkeypatch.setattr(kernel_sources, "PACKAGE", copy)
    return copy


# ------------------------------------------------------------------ the CLI's error contract, for every test file


def _check_user_error(result, needle: str = "") -> str:
    assert result.exit_code == 2, (result.output, result.exception)
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("hopper: error:"), result.stderr
    assert needle in lines[0]
    assert "Traceback" not in result.output
    return lines[0]


@pytest.fixture
def user_error():
    """user_error(result, needle="") asserts the contract and returns the error line."""
    return _check_user_error


# ------------------------------------------------------------------ one JSON vocabulary (README, "Conventions")


def _check_vocabulary(document: dict) -> None:
    assert document["version"] == __version__
    seen = []

    def walk(value, top: bool):
        if isinstance(value, dict):
            for key, item in value.items():
                assert key in UNITS, f"JSON key {key!r} is not in the vocabulary (hopper.units.UNITS)"
                assert not re.search(r"_(m|kpa|deg|s|kg_m3|m_s|kg_s|px)$", key), f"unit suffix in {key!r}"
                if key == "version":
                    assert top, "`version` appears only at the top of a JSON document"
                    seen.append(key)
                if key != "units":
                    walk(item, False)
        elif isinstance(value, list):
            for item in value:
                walk(item, False)

    walk(document, True)
    assert seen == ["version"]
    for key, unit in document["units"].items():
        assert unit in allowed(key), f"{key} in {unit!r}; the vocabulary allows {allowed(key)}"


@pytest.fixture
def json_vocabulary():
    """json_vocabulary(document) asserts that every key of a command's JSON is registered in hopper.units, with its
    unit in `units`, and one `version` at the top."""
    return _check_vocabulary


# ------------------------------------------------------------------ every null carries its reason (docs/CONTRIBUTING.md)


def _nulls_without_reason(document, path: str = "") -> list[str]:
    """The paths of the nulls in a JSON document that have no non-empty `<key>_reason` beside them."""
    out = []
    if isinstance(document, dict):
        for key, value in document.items():
            if value is None and not document.get(f"{key}_reason"):
                out.append(f"{path}.{key}")
            out += _nulls_without_reason(value, f"{path}.{key}")
    elif isinstance(document, list):
        for k, value in enumerate(document):
            out += _nulls_without_reason(value, f"{path}[{k}]")
    return out


@pytest.fixture
def nulls_without_reason():
    """nulls_without_reason(document) lists the nulls of a JSON document without a `<key>_reason` beside them."""
    return _nulls_without_reason
