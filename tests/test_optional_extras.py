"""The README's test command without the optional extras: `pip install '.[test]' && python -m pytest -n 2` must pass
on a machine without LAMMPS. Here the suite is collected in a fresh interpreter in which `import lammps` fails (as
without the [lammps] extra): no module may fail to collect, and every test marked `lammps` is skipped with the
reason instead of failing."""
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

#: a Python in which the lammps package cannot be found: importlib.util.find_spec gives None and import fails
WITHOUT_LAMMPS = ("import sys; sys.modules['lammps'] = None; import pytest; "
                  "sys.exit(pytest.main(['-m', 'lammps', '-q', '-rs', '-p', 'no:cacheprovider', '-p', 'no:xdist', "
                  "'tests']))")


@pytest.mark.slow  # a fresh interpreter collects the whole suite: about 10 s
def test_the_suite_collects_and_skips_lammps_tests_without_the_extra():
    run = subprocess.run([sys.executable, "-c", WITHOUT_LAMMPS], cwd=ROOT, capture_output=True, text=True,
                         timeout=600)
    out = run.stdout + run.stderr
    assert run.returncode == 0, out
    assert "error" not in out.lower() and "failed" not in out.lower(), out
    skipped = [line for line in out.splitlines() if line.startswith("SKIPPED")]
    assert skipped and all("needs the [lammps] extra" in line for line in skipped), out
    assert " passed" not in out, out  # every lammps-marked test needs LAMMPS: none may run without it
