"""Closed-form discharge models: limits, special values and the conditions under which each applies."""
import math

import pytest
from hypothesis import given, settings, strategies as st
from scipy.integrate import quad

from hopper.flow import correlations as c
from hopper.flow.correlations import NotApplicable


def test_passive_ratio_is_rankines_and_exactly_three_at_30_degrees():
    """K = (1 + sin φ)/(1 − sin φ) = tan²(45° + φ/2), Rankine's passive coefficient (an identity, checked at several
    φ), and sin 30° = 1/2 gives K = 3 exactly: the hour-glass model is checked against numbers written by hand,
    not against its own K."""
    for phi in (10.0, 25.0, 30.0, 47.0):
        assert c.earth_pressure_ratio(math.radians(phi)) == pytest.approx(math.tan(math.radians(45 + phi / 2)) ** 2,
                                                                          rel=1e-13)
    assert c.earth_pressure_ratio(math.radians(30.0)) == pytest.approx(3.0, rel=1e-14)
    # K = 3: Λ = (K+1)/(2K−3) = 4/3 for a cone and (K+1)/(K−2) = 4 for a wedge
    assert c.hourglass_speed_number(1, math.radians(30.0)) == pytest.approx(4 / 3, rel=1e-14)
    assert c.hourglass_speed_number(0, math.radians(30.0)) == pytest.approx(4.0, rel=1e-14)
    theta = math.radians(25.0)
    by_hand = (4 / 3) * (1 - math.cos(theta) ** 1.5) / math.sin(theta) ** 2.5 * math.sqrt(4 / (2 * 3))
    assert c.hourglass(1, math.radians(30.0), theta) == pytest.approx(by_hand, rel=1e-13)


def test_hourglass_cone_matches_the_integrated_formula_of_the_reference():
    """W = (π/3) ρ D^(5/2) √g (1 − cos^1.5 θ)/sin^2.5 θ √((K+1)/(2(2K−3))) (docs/reference.md §4.3), so
    V/√(gD) = W/(ρ π D²/4 √(gD))."""
    phi, theta = math.radians(30.0), math.radians(25.0)
    k = c.earth_pressure_ratio(phi)
    expected = (4 / 3) * (1 - math.cos(theta) ** 1.5) / math.sin(theta) ** 2.5 * math.sqrt((k + 1) / (2 * (2 * k - 3)))
    assert c.hourglass(1, phi, theta) == pytest.approx(expected, rel=1e-13)


def test_hourglass_wedge_matches_its_ray_integral():
    """Q = 2 r0 √(g r0 (K+1)/(K−2)) ∫√cos θ dθ per unit length, r0 = B/(2 sin θ_w), V = Q/B."""
    phi, theta = math.radians(35.0), math.radians(20.0)
    k = c.earth_pressure_ratio(phi)
    r0 = 1 / (2 * math.sin(theta))
    q = 2 * r0 * math.sqrt(r0 * (k + 1) / (k - 2)) * quad(lambda t: math.sqrt(math.cos(t)), 0, theta)[0]
    assert c.hourglass(0, phi, theta) == pytest.approx(q, rel=1e-10)


@pytest.mark.parametrize("m, phi_deg", [(1, 11.0), (0, 19.0)])
def test_hourglass_needs_a_large_enough_passive_ratio(m, phi_deg):
    with pytest.raises(NotApplicable, match="K >"):
        c.hourglass(m, math.radians(phi_deg), 0.3)


@pytest.mark.parametrize("m, limit_deg", [(1, 11.537), (0, 19.471)])
def test_hourglass_caveats_a_rate_that_rests_on_phi_near_its_limit(m, limit_deg):
    """The limit is sin φ = 1/(2m+3); just above it √Λ falls by more than the threshold per degree, far above it by
    less (Λ(35°) → Λ(36°) moves √Λ by under 5 %), and the caveat names the limit."""
    just_above = c.hourglass_limit_caveat(m, math.radians(limit_deg + 0.5))
    assert just_above is not None and f"φ = {limit_deg:.1f}°" in just_above
    assert c.hourglass_limit_caveat(m, math.radians(35.0)) is None
    assert c.hourglass_limit_caveat(m, math.radians(89.5)) is None  # φ + 1° would pass 90°, where K is infinite
    lam = [c.hourglass_speed_number(m, math.radians(p)) for p in (35.0, 36.0)]
    assert 1 - math.sqrt(lam[1] / lam[0]) < c.HOURGLASS_SENSITIVITY / 2


@pytest.mark.parametrize("m", [1, 0])
def test_hourglass_tends_to_a_finite_narrow_hopper_limit(m):
    """θ_w → 0: the cap flattens, 2^m J/sin^(m+1) θ_w → 1, so V/√(gD) → √(Λ/(2θ_w)) (r_e grows like 1/θ_w)."""
    phi = math.radians(35.0)
    lam = c.hourglass_speed_number(m, phi)
    for theta in (1e-3, 1e-4):
        assert c.hourglass(m, phi, theta) * math.sqrt(theta) == pytest.approx(math.sqrt(lam / 2), rel=theta)


def test_johanson_form():
    """V/√(gB) = 1/√(2(1+m) tan θ): cone at 45° gives 1/2, wedge 1/√2."""
    assert c.johanson(1, math.pi / 4) == pytest.approx(0.5)
    assert c.johanson(0, math.pi / 4) == pytest.approx(1 / math.sqrt(2))


def test_rose_tanaka_factor_switches_off_at_the_stagnant_zone_angle():
    stagnant = math.radians(45.0)
    assert c.rose_tanaka_factor(math.radians(50.0), stagnant) == 1.0
    assert c.rose_tanaka_factor(math.radians(45.0) - 1e-12, stagnant) == pytest.approx(1.0, rel=1e-9)  # continuous
    assert c.rose_tanaka_factor(math.radians(20.0), stagnant) > 1.0                                  # steeper: faster
    # Rose & Tanaka's F = (tan θ tan φ_d)^-0.35 by hand: tan(20°)^-0.35 = 1.4244 at φ_d = 45°, tan 45° = 1
    assert c.rose_tanaka_factor(math.radians(20.0), stagnant) == pytest.approx(1.4244, abs=1e-4)
    assert c.rose_tanaka_factor(math.radians(20.0), math.radians(30.0)) == pytest.approx(
        (math.tan(math.radians(20.0)) * math.tan(math.radians(30.0))) ** -0.35, rel=1e-12)


def test_beverloo_flat_bottom_values():
    """Flat-bottom limit (F = 1): V/√(gD) = 4C/π (1 − kd/D)^2.5 (cone), C_slot (1 − kd/B)^1.5 (slot)."""
    flat = math.radians(80.0)
    assert c.beverloo(1, flat, 0.1, 0.002) == pytest.approx(4 * 0.58 / math.pi * (1 - 0.03) ** 2.5)
    assert c.beverloo(0, flat, 0.1, 0.002) == pytest.approx(1.03 * (1 - 0.03) ** 1.5)


def test_beverloo_needs_a_particle_diameter_and_room_for_the_empty_annulus():
    with pytest.raises(NotApplicable, match="particle diameter"):
        c.beverloo(1, 0.3, 0.05, None)
    with pytest.raises(NotApplicable, match="not wider"):
        c.beverloo(1, 0.3, 0.003, 0.002)


@settings(max_examples=30, deadline=None)
@given(theta=st.floats(1.0, 45.0), m=st.sampled_from([0, 1]))
def test_steeper_hoppers_discharge_faster_in_every_closed_form(theta, m):
    t1, t2 = math.radians(theta), math.radians(theta + 5.0)
    phi = math.radians(40.0)
    assert c.hourglass(m, phi, t2) < c.hourglass(m, phi, t1)
    assert c.johanson(m, t2) < c.johanson(m, t1)
    assert c.beverloo(m, t2, 0.1, 0.001) <= c.beverloo(m, t1, 0.1, 0.001)
