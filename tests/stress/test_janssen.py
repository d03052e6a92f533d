"""hopper.stress.janssen.exprel is scipy.special.exprel bit for bit, and the wall-load path does not import SciPy."""
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from scipy.special import exprel as scipy_exprel

import hopper
from hopper.stress.janssen import exprel

ROOT = Path(hopper.__file__).resolve().parent.parent


def test_exprel_equals_scipy_bit_for_bit_over_the_whole_range():
    rng = np.random.default_rng(1)
    eps = np.finfo(float).eps
    x = np.concatenate([rng.uniform(-50.0, 50.0, 20_000), rng.uniform(-1e-15, 1e-15, 20_000),
                        10.0 ** rng.uniform(-300.0, 2.86, 20_000) * rng.choice([-1.0, 1.0], 20_000),
                        rng.uniform(705.0, 720.0, 2_000),  # where e^x overflows and past scipy's cut at 717
                        [0.0, -0.0, eps, -eps, 0.5 * eps, 717.0, -800.0, -1e300, math.inf, -math.inf]])
    mine, theirs = exprel(x), scipy_exprel(x)
    assert mine.shape == x.shape
    assert np.array_equal(mine, theirs)
    assert np.isnan(exprel(math.nan)) and exprel(np.zeros((2, 3))).shape == (2, 3)


@pytest.mark.parametrize("command", [["walls"], ["design"]])
def test_wall_loads_and_the_default_design_import_no_scipy(command):
    code = ("import contextlib, io, sys\nfrom hopper.cli import main\nwith contextlib.redirect_stdout(io.StringIO()):\n"
            f"    try:\n        main({command!r})\n    except SystemExit as exc:\n        assert exc.code == 0\n"
            "print([m for m in ('scipy', 'numba', 'matplotlib') if m in sys.modules])")
    run = subprocess.run([sys.executable, "-c", code], cwd=ROOT, env={"PATH": "/usr/bin:/bin", "PYTHONPATH": str(ROOT)},
                         capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stderr
    from hopper.stress import kernels

    # numba is loaded only where the radial kernels could not be compiled ahead of time (no C compiler)
    allowed = [] if kernels.BACKEND == kernels.AHEAD_OF_TIME else ["numba"]
    assert run.stdout.strip() in {str([]), str(allowed)}, (run.stdout, kernels.REASON)
