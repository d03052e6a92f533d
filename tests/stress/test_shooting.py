"""The shooting of the radial field (hopper/stress/shooting.py): a shot is integrated once per Shooter, and asking for
it again gives the same residual and state without integrating."""
import math

import pytest

from hopper.stress import kernels, limits, radial
from hopper.stress.shooting import Problem, Shooter


class _Recorder:
    """kernels.integrate that records the arguments of every integration."""

    def __init__(self):
        self.calls, self.integrate = [], kernels.integrate

    def __call__(self, *args):
        self.calls.append(args)
        return self.integrate(*args)


def test_a_shot_asked_for_twice_is_integrated_once():
    p = Problem(math.radians(25.0), math.radians(15.0), math.radians(20.0), 1, 1e-10)
    record = _Recorder()
    G = Shooter(p, record)
    first, state = G(1.0), G.last
    assert math.isfinite(first) and G(1.0) == first and G.last == state and len(record.calls) == 1 and G.shots == 1
    assert G(1.5) != first and len(record.calls) == 2 and G.shots == 2
    assert G(1.0) == first and G.last == state and len(record.calls) == 2
    assert Shooter(p)(1.0) == first  # a fresh Shooter integrates it again, to the same number


@pytest.mark.parametrize("solve", [lambda: radial.solve_radial_field(25.0, 15.0, 20.0, "cone"),
                                   lambda: radial.solve_radial_field(30.0, 12.0, 30.0, "wedge"),
                                   lambda: limits.bisection_limit(25.0, 15.0)],
                         ids=["field cone", "field wedge", "bisection limit"])
def test_the_solver_and_the_bisection_integrate_no_shot_twice(monkeypatch, solve):
    """Brent's method re-evaluates the ends of the bracket the walk found and the converged x: those shots are the
    stored ones (before, about 7 % of the shots of `hopper design --report` were repeats)."""
    record = _Recorder()
    monkeypatch.setattr(kernels, "integrate", record)
    limits.existence_limit.cache_clear()
    try:
        solve()
    finally:
        limits.existence_limit.cache_clear()
    assert record.calls and len(set(record.calls)) == len(record.calls)
