"""Carlson's R_F, R_D and the hour-glass wedge's exit integral (hopper.flow.elliptic) against an analytic value and
independent methods (SciPy's quadrature and its own Carlson integrals)."""
import math
import subprocess
import sys

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.special import elliprd, elliprf

from hopper.flow.elliptic import carlson_rd, carlson_rf, sqrt_cos_integral


def test_the_whole_quarter_period_is_the_gamma_function_value():
    """∫₀^{π/2} cos^{1/2} t dt = (√π/2) Γ(3/4)/Γ(5/4) (Wallis's integral, the Beta function B(3/4, 1/2)/2)."""
    exact = math.sqrt(math.pi) / 2.0 * math.gamma(0.75) / math.gamma(1.25)
    assert sqrt_cos_integral(math.pi / 2.0) == pytest.approx(exact, rel=2e-15)


@pytest.mark.parametrize("deg", [0.01, 1.0, 10.0, 25.0, 45.0, 60.0, 75.0, 85.0, 89.0, 89.99])
def test_the_integral_is_scipys_quadrature(deg):
    theta = math.radians(deg)
    reference = quad(lambda t: math.sqrt(math.cos(t)), 0.0, theta, epsabs=0.0, epsrel=1e-13, limit=200)[0]
    assert sqrt_cos_integral(theta) == pytest.approx(reference, rel=1e-13)
    assert sqrt_cos_integral(0.0) == 0.0


def test_carlsons_integrals_are_scipys():
    rng = np.random.default_rng(7)
    for x, y, z in rng.uniform(0.0, 5.0, size=(500, 3)):
        assert carlson_rf(x, y, z) == pytest.approx(elliprf(x, y, z), rel=5e-15)
        assert carlson_rd(x, y, z + 1e-3) == pytest.approx(elliprd(x, y, z + 1e-3), rel=5e-15)
    assert carlson_rf(1.0, 2.0, 0.0) == pytest.approx(elliprf(1.0, 2.0, 0.0), rel=5e-15)  # one argument zero


def test_a_wedges_hourglass_rate_does_not_import_scipy_integrate():
    code = ("import sys; from hopper.flow.discharge import discharge; "
            "r = discharge('hourglass', geometry='wedge', phi=30.0, phi_w=15.0, half_angle=20.0, outlet=0.05); "
            "print(r.applies, 'scipy.integrate' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.split()
    assert out == ["True", "False"]
