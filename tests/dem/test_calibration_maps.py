"""The pure maps of the DEM calibration (hopper/dem/calibration_maps.py; docs/reference.md §13): Jenike's φ from a
stress tensor against the Mohr circle it was built from, and the wall yield locus fit against lines it must recover."""
import math

import numpy as np
import pytest

from hopper.dem.calibration_maps import PHI_W_RESOLUTION, fit_wall_locus, jenike_angle, passes_through_origin


def test_phi_from_a_mohr_circle_is_the_tangent_from_the_origin():
    """A steady state with principal stresses P(1 ± sin φ) at any orientation gives φ back; with σ_xx = σ_yy
    (coaxial simple shear) sin φ = σ_xy/σ_yy, which is not tan φ."""
    for phi, angle in ((25.0, 45.0), (35.0, 30.0), (10.0, 60.0)):
        s = math.sin(math.radians(phi))
        a = math.radians(angle)
        rot = np.array([[math.cos(a), -math.sin(a), 0], [math.sin(a), math.cos(a), 0], [0, 0, 1]])
        sigma = rot @ np.diag([2.0 * (1 + s), 2.0 * (1 - s), 2.0]) @ rot.T
        got = jenike_angle(sigma, 3)
        assert got["phi"] == pytest.approx(phi, abs=1e-12)
        assert got["principal_angle"] == pytest.approx(angle, abs=1e-9)
        assert got["intermediate"] == pytest.approx(0.5, abs=1e-12)
    coaxial = np.array([[1.0, 0.4, 0], [0.4, 1.0, 0], [0, 0, 1.0]])
    got = jenike_angle(coaxial, 2)
    assert math.sin(math.radians(got["phi"])) == pytest.approx(0.4, rel=1e-12) == got["stress_ratio"]
    assert got["phi"] - math.degrees(math.atan(0.4)) > 1.0  # reading σ_xy/σ_yy as tan φ underestimates φ by > 1°


def test_out_of_plane_stress_outside_the_in_plane_circle_takes_the_full_tensor():
    sigma = np.diag([1.0, 1.0, 3.0])
    sigma[0, 1] = sigma[1, 0] = 0.2
    got = jenike_angle(sigma, 3)
    assert not got["phi_plane"]
    assert got["phi"] == pytest.approx(math.degrees(math.asin((3.0 - 0.8) / (3.0 + 0.8))), abs=1e-9)


def test_wall_locus_fit_recovers_a_line():
    sigma = np.array([1.0, 2.0, 4.0])
    fit = fit_wall_locus(sigma, 0.05 + 0.3 * sigma, np.full(3, 0.01))
    assert fit["slope"] == pytest.approx(0.3) and fit["intercept"] == pytest.approx(0.05)
    through = fit_wall_locus(sigma, 0.3 * sigma, np.full(3, 0.01))
    assert through["slope0"] == pytest.approx(0.3) and abs(through["intercept"]) < 1e-12


def test_the_locus_misses_the_origin_only_where_its_intercept_is_significant_and_matters():
    """An intercept counts only beyond two standard errors of the fit's own (loads scattering by 1e-3 of the stress
    hide one of 1e-4 of the loads), and only if it moves φ_w at the smallest load by the 0.01° φ_w is reported to: one
    of 1e-4 of the loads resolved by a near-exact fit (every contact at its Coulomb limit) moves it by about 0.004°
    and passes; one of 1e-2 of the loads moves it by about 0.35° and misses the origin."""
    sigma = np.array([1.0, 2.0, 4.0])
    rng = np.random.default_rng(5)
    for intercept, noise, through in ((1e-4, 1e-3, True), (1e-4, 1e-7, True), (1e-2, 1e-7, False)):
        tau = intercept * sigma.min() + 0.3 * sigma + noise * rng.standard_normal(3)
        fit = fit_wall_locus(sigma, tau, np.full(3, noise))
        assert abs(fit["intercept"] - intercept) < 3 * fit["intercept_error"] + 1e-12
        assert passes_through_origin(fit, sigma.min()) is through, (intercept, noise)
    significant = fit_wall_locus(sigma, 1e-4 + 0.3 * sigma, np.full(3, 1e-9))
    assert abs(significant["intercept"]) > 2 * significant["intercept_error"]  # resolved, yet it does not matter
    shift = math.degrees(math.atan(1e-4 + 0.3)) - math.degrees(math.atan(significant["slope0"]))
    assert 0.0 < shift < PHI_W_RESOLUTION and passes_through_origin(significant, 1.0)
