"""The kernels compiled ahead of time (hopper/stress/kernels.py, hopper/stress/aot.py) give the answers of numba's
dispatchers to the last digit, and a single answer of the CLI loads neither numba nor SciPy nor matplotlib."""
import json
import math
import os
import random
import subprocess
import sys
from pathlib import Path

import pytest

import hopper
from hopper.stress import dop853, kernels
from hopper.stress.descent import descent

ROOT = Path(hopper.__file__).resolve().parent.parent

#: commands of one answer: the glass-bead default (a cone below φ = 29°, whose limit is bisected), cones inside and
#: 0.05° and 0.04° from their limits (27.15° at φ = 40°, φ_w = 20°; 29.54° at φ = 30°, φ_w = 20°), a wedge
CASES = [
    ["stress"],
    ["stress", "--phi", "40", "--phi-w", "20", "--half-angle", "20"],
    ["stress", "--phi", "40", "--phi-w", "20", "--half-angle", "27.1"],
    ["stress", "--phi", "30", "--phi-w", "20", "--half-angle", "29.5"],
    ["stress", "--geometry", "wedge", "--phi", "40", "--phi-w", "20", "--half-angle", "30"],
    ["critical-angle"],
    ["critical-angle", "--phi", "40", "--phi-w", "20"],
    ["critical-angle", "--geometry", "wedge", "--phi", "40", "--phi-w", "20"],
    ["discharge"],
    ["discharge", "--phi", "40", "--phi-w", "20", "--half-angle", "27.1"],
]
HEAVY = ("numba", "scipy", "matplotlib", "hopper.dem", "fipy")

#: runs every case in one process, as text and as JSON, and reports what it printed and what it imported
SCRIPT = f"""
import contextlib, io, json, sys
from hopper.cli import main
out = {{}}
for args in {CASES!r}:
    for extra in ([], ["--json"]):
        buf = io.StringIO()
        with contextlib.redirect_stdout(buf):
            try:
                main(args + extra)
            except SystemExit as exc:
                code = exc.code
        out[" ".join(args + extra)] = [code, buf.getvalue()]
from hopper.stress import kernels
print(json.dumps({{"outputs": out, "backend": kernels.BACKEND,
                  "heavy": [m for m in {HEAVY!r} if m in sys.modules]}}))
"""


def _run(select: str | None) -> dict:
    env = {k: v for k, v in os.environ.items() if k != kernels.SELECT}
    env["PYTHONPATH"] = str(ROOT)
    if select:
        env[kernels.SELECT] = select
    run = subprocess.run([sys.executable, "-c", SCRIPT], cwd=ROOT, env=env, capture_output=True, text=True,
                         timeout=600)
    assert run.returncode == 0, run.stderr
    return json.loads(run.stdout)


@pytest.fixture(scope="module")
def compiled() -> dict:
    result = _run(None)
    if result["backend"] != kernels.AHEAD_OF_TIME:
        pytest.skip(f"no module compiled ahead of time here: {kernels.REASON}")
    return result


def _result(case: str, printed: str):
    """What a command printed, as text, or as JSON without its run times ("seconds", at any depth: not results)."""
    if not case.endswith("--json"):
        return printed
    def timeless(value):
        if isinstance(value, dict):
            return {k: timeless(v) for k, v in value.items() if k != "seconds"}
        return [timeless(v) for v in value] if isinstance(value, list) else value

    return timeless(json.loads(printed))


def test_every_printed_digit_of_text_and_json_agrees_with_the_numba_dispatchers(compiled):
    numba_run = _run("numba")
    assert numba_run["backend"] == kernels.NUMBA
    assert numba_run["outputs"].keys() == compiled["outputs"].keys()
    for case, (code, printed) in numba_run["outputs"].items():
        assert code == 0, case
        assert compiled["outputs"][case][0] == code, case
        assert _result(case, compiled["outputs"][case][1]) == _result(case, printed), case


def test_a_single_answer_loads_neither_numba_nor_scipy_nor_matplotlib(compiled):
    assert all(code == 0 for code, _ in compiled["outputs"].values())
    assert compiled["heavy"] == []


def test_the_compiled_kernels_return_the_dispatchers_bits_on_random_shots():
    from hopper.stress import aot

    compiled, reason = aot.load_or_build()  # the suite itself runs on the dispatchers (tests/conftest.py)
    if compiled is None:
        pytest.skip(f"no module compiled ahead of time here: {reason}")
    rng = random.Random(7)
    for _ in range(200):
        S = math.sin(math.radians(rng.uniform(20.0, 60.0)))
        m = rng.choice((0, 1))
        theta1 = math.radians(rng.uniform(1.0, 60.0))
        s0, psi0 = rng.uniform(0.2, 2.0), 0.5 * math.pi + rng.uniform(0.0, 0.3) * 1e-7
        rtol = 10.0 ** rng.uniform(-12, -4)
        args = (1e-7 * theta1, theta1, s0, psi0, S, m, rtol, 1e-6 * rtol)
        assert compiled.integrate(*args) == dop853.integrate(*args)
        with_velocity = args[:4] + (0.0,) + args[4:]
        assert compiled.integrate_with_velocity(*with_velocity) == dop853.integrate_with_velocity(*with_velocity)
        down = args[:1] + (1.5,) + args[2:6] + (0.5 * math.pi + rng.uniform(0.05, 0.5),) + args[6:]
        assert compiled.descent(*down) == descent(*down)
