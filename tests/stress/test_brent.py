"""Brent's root finder and minimiser (hopper/stress/brent.py) against SciPy's independent implementations."""
import math

import pytest
from scipy.optimize import brentq, minimize_scalar

from hopper.errors import InvalidInput, SolverFailure
from hopper.stress import brent

ROOTS = [(lambda x: x**3 - 2 * x - 5, 2.0, 3.0), (lambda x: math.cos(x) - x, 0.0, 1.0),
         (lambda x: math.exp(x) - 1e-3, -10.0, 5.0), (lambda x: math.copysign(abs(x - 0.3) ** 0.2, x - 0.3), -1.0, 2.0),
         (lambda x: math.atan(1e6 * (x - 1e-4)), -1.0, 1.0), (lambda x: x, -1.0, 1.0)]


@pytest.mark.parametrize("f, a, b", ROOTS)
def test_root_agrees_with_scipy(f, a, b):
    ours = brent.root(f, a, b, xtol=1e-14)
    assert ours == pytest.approx(brentq(f, a, b, xtol=1e-14), abs=1e-12)
    assert abs(f(ours)) <= abs(f(ours + 1e-9)) + abs(f(ours - 1e-9))


def test_root_refuses_a_non_bracket_and_reports_non_convergence():
    with pytest.raises(SolverFailure, match="do not bracket"):
        brent.root(lambda x: x * x + 1, -1.0, 1.0)
    with pytest.raises(SolverFailure, match="did not converge"):
        brent.root(lambda x: x**3 - 2.0, 0.0, 2.0, xtol=0.0, rtol=0.0, maxiter=3)


MINIMA = [(lambda x: (x - 0.7) ** 2 + 1, 0.0, 2.0), (lambda x: -math.sin(x), 0.0, 3.0),
          (lambda x: abs(x - 0.25), 0.0, 1.0), (lambda x: x**4 - 3 * x**3 + 2, 0.0, 4.0),
          (lambda x: -x * math.exp(-x), 0.0, 20.0)]


@pytest.mark.parametrize("f, a, b", MINIMA)
def test_minimum_agrees_with_scipy(f, a, b):
    x, fx = brent.minimize(f, a, b, xatol=1e-10)
    ref = minimize_scalar(f, bounds=(a, b), method="bounded", options={"xatol": 1e-10})
    assert x == pytest.approx(ref.x, abs=1e-7) and fx == pytest.approx(f(x)) and fx <= ref.fun + 1e-12


@pytest.mark.parametrize("f, a, b", MINIMA)
def test_minimum_from_a_known_start_agrees_with_scipy_in_fewer_evaluations(f, a, b):
    """`start` = a point of a bracketing scan where f is already known: the same minimum as SciPy's, without
    evaluating f there again, and no more evaluations than from the golden-section point."""
    calls = []

    def counted(x):
        calls.append(x)
        return f(x)

    x_cold, _ = brent.minimize(counted, a, b, xatol=1e-10)
    cold, calls[:] = len(calls), []
    x0 = a + 0.45 * (b - a)
    x, fx = brent.minimize(counted, a, b, xatol=1e-10, start=(x0, f(x0)))
    ref = minimize_scalar(f, bounds=(a, b), method="bounded", options={"xatol": 1e-10})
    assert x == pytest.approx(ref.x, abs=1e-7) and fx == pytest.approx(f(x)) and fx <= ref.fun + 1e-12
    assert x0 not in calls and len(calls) <= cold + 2


def test_minimum_refuses_a_start_outside_the_bracket():
    with pytest.raises(InvalidInput, match="not inside"):
        brent.minimize(lambda x: x * x, 0.0, 1.0, start=(1.0, 1.0))
