"""numba's cache of hopper's kernels is keyed on all kernel sources (hopper/kernel_cache.py): an edit to a kernel
that another module inlines must never leave the old compiled physics in use."""
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

import hopper

PACKAGE = Path(hopper.__file__).resolve().parent

#: one shot of the compiled DOP853 integrator (hopper/stress/dop853.py), whose right-hand side `rhs` lives in
#: hopper/stress/equations.py and is compiled into it
SHOT = ("from hopper.stress import dop853; "
        "print(repr(dop853.integrate(1e-7, 0.35, 0.25, 1.5708, 0.42, 1, 1e-10, 1e-17)[2]))")


def _shot(root: Path) -> str:
    run = subprocess.run([sys.executable, "-c", SHOT], cwd=root, capture_output=True, text=True, timeout=600,
                         env={"PATH": "/usr/bin:/bin", "PYTHONPATH": str(root), "HOME": str(root)})
    assert run.returncode == 0, run.stderr
    return run.stdout.strip()


@pytest.mark.slow  # three fresh interpreters compile the integrator: about 15 s
def test_an_edit_to_an_inlined_kernel_recompiles_its_callers(tmp_path):
    copy = tmp_path / "hopper"
    shutil.copytree(PACKAGE, copy, ignore=shutil.ignore_patterns("__pycache__"))
    before = _shot(tmp_path)
    assert _shot(tmp_path) == before  # the second run loads the cache and agrees
    equations = copy / "stress" / "equations.py"
    text = equations.read_text()
    assert "A = -math.cos(theta)" in text
    equations.write_text(text.replace("A = -math.cos(theta)", "A = -1.5 * math.cos(theta)"))
    after = _shot(tmp_path)
    assert after != before, "dop853.integrate ran the cached code compiled from the old equations"
