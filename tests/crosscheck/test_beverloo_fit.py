"""Beverloo's form fitted to DEM points over outlet sizes: against exact and noisy points of its closed form, and
Beverloo's own continuum limit."""
import math

import numpy as np
import pytest

from hopper.crosscheck import beverloo_fit
from hopper.flow import correlations


@pytest.mark.parametrize("n", [2.5, 1.5])
def test_the_fit_recovers_c_and_k_of_exact_beverloo_points(n):
    r = np.array([6.0, 8.0, 12.0, 16.0, 24.0])
    v = 0.9 * (1.0 - 1.4 / r) ** n
    fit = beverloo_fit.fit_beverloo(r, v, np.full(r.size, 1e-4), n)
    assert fit["c_infinity"] == pytest.approx(0.9, rel=1e-6) and fit["beverloo_k"] == pytest.approx(1.4, rel=1e-6)
    assert fit["reduced_chi_squared"] == pytest.approx(0.0, abs=1e-6) and fit["points_fitted"] == 5


def test_noisy_points_give_errors_that_cover_the_truth():
    """Gaussian noise of the stated size on 5 points, 200 draws: C_∞ and k within 2 standard errors in at least 90 %
    of the draws (95 % expected), and the reduced χ² near 1 on average."""
    rng = np.random.default_rng(7)
    r = np.array([6.0, 8.0, 12.0, 16.0, 24.0])
    e = np.full(r.size, 0.01)
    hits, chi2 = 0, []
    for _ in range(200):
        v = 0.8 * (1.0 - 1.5 / r) ** 2.5 + rng.normal(0.0, e)
        fit = beverloo_fit.fit_beverloo(r, v, e, 2.5)
        hits += (abs(fit["c_infinity"] - 0.8) < 2 * fit["c_infinity_error"]
                 and abs(fit["beverloo_k"] - 1.5) < 2 * fit["beverloo_k_error"])
        chi2.append(fit["reduced_chi_squared"])
    assert hits >= 180 and 0.7 < np.mean(chi2) < 1.3


def test_too_few_points_are_no_fit_with_the_reason():
    fit = beverloo_fit.fit_beverloo([6.0, 8.0], [0.5, 0.6], [0.01, 0.01], 2.5)
    assert fit["c_infinity"] is None and "at least 3" in fit["fit_reason"]


def test_beverloo_s_own_limit_is_its_coefficient():
    """As D/d → ∞ Beverloo's V/√(g D) tends to 4C/π (cone) and C_slot (slot), times the Rose–Tanaka factor."""
    cone = beverloo_fit.continuum_limits("cone", 30.0, 15.0, 20.0)["beverloo"]["value"]
    factor = correlations.rose_tanaka_factor(math.radians(20.0), math.radians(correlations.ROSE_TANAKA_STAGNANT_ANGLE_DEG))
    assert cone == pytest.approx(4 * correlations.BEVERLOO_C_CIRCULAR / math.pi * factor)
    slot = beverloo_fit.continuum_limits("wedge", 30.0, 15.0, 20.0)["beverloo"]["value"]
    assert slot == pytest.approx(correlations.BEVERLOO_C_SLOT * factor)
