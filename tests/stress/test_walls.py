"""Wall stresses: Janssen (bin), slice method and passive ratio F (hopper), radial-field wall stress, switch stress."""
import math

import numpy as np
import pytest
from hypothesis import assume, given, settings, strategies as st
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from hopper.errors import InvalidInput, NoRadialField
from hopper.stress.janssen import GRAVITY, JAKY_SOURCE, JanssenBin, jaky_lateral_ratio
from hopper.stress.radial import solve_radial_field
from hopper.stress.slice import (FILLING_B, HopperSlice, effective_wall_friction, filling_wall_ratio,
                                 passive_wall_ratio, radial_mean_vertical_coefficient, radial_wall_ratio, steep_hopper)
from hopper.stress.walls import outlet_from_hopper_height, radial_wall_stress_pa, wall_loads

RHO = 1520.0  # kg/m³, the CLI's default (glass beads)
DEFAULT = dict(phi=25.0, phi_w=15.0, half_angle=20.0, geometry="cone", outlet_m=0.03, bin_width_m=0.3,
               bin_height_m=0.6, density_kg_m3=RHO)


def _passive(geometry, phi, phi_w, half_angle, height, surcharge):
    return HopperSlice(geometry, half_angle, phi_w, passive_wall_ratio(phi, phi_w, half_angle), RHO, height, surcharge)


def _bin(section="circular", width=0.3, phi=25.0, phi_w=15.0):
    return JanssenBin(section, width, RHO, jaky_lateral_ratio(phi), math.tan(math.radians(phi_w)), JAKY_SOURCE)


# --- Janssen --------------------------------------------------------------------------------------------------

@pytest.mark.parametrize("section, a_over_u", [("circular", 0.3 / 4), ("plane", 0.3 / 2)])
def test_janssen_deep_asymptote_is_rho_g_A_over_mu_U(section, a_over_u):
    b = _bin(section)
    mu = math.tan(math.radians(15.0))
    expected = RHO * GRAVITY * a_over_u / mu  # rho g D/(4 mu) circular, rho g B/(2 mu) plane
    assert b.asymptotic_wall_normal_pa == pytest.approx(expected, rel=1e-14)
    assert float(b.wall_normal_pa(60.0 * b.characteristic_depth_m)) == pytest.approx(expected, rel=1e-14)
    assert float(b.wall_normal_pa(3.0 * b.characteristic_depth_m)) == pytest.approx(expected * (1 - math.exp(-3)),
                                                                                    rel=1e-13)


def test_janssen_is_hydrostatic_at_small_depth():
    b = _bin()
    z = 1e-6 * b.characteristic_depth_m
    assert float(b.vertical_stress_pa(z)) == pytest.approx(RHO * GRAVITY * z, rel=1e-5)
    assert float(b.wall_normal_pa(z)) == pytest.approx(b.lateral_ratio * RHO * GRAVITY * z, rel=1e-5)
    assert float(b.vertical_stress_pa(0.0)) == 0.0


def test_janssen_solves_its_slice_balance():
    """A dσ_v/dz = ρ g A − μ K σ_v U, checked by integrating the ODE independently."""
    b = _bin("plane", width=0.5, phi=35.0, phi_w=20.0)
    k_mu_u_over_a = b.lateral_ratio * b.wall_friction / b.hydraulic_radius_m
    z = np.linspace(0.0, 2.0, 9)
    sol = solve_ivp(lambda _z, s: RHO * GRAVITY - k_mu_u_over_a * s, (0.0, 2.0), [0.0], t_eval=z,
                    rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(b.vertical_stress_pa(z), sol.y[0], rtol=1e-9, atol=1e-7)
    np.testing.assert_allclose(b.wall_shear_pa(z), b.wall_friction * b.lateral_ratio * sol.y[0], rtol=1e-9, atol=1e-7)


def test_frictionless_bin_wall_gives_the_hydrostatic_column():
    b = JanssenBin("circular", 0.3, RHO, 0.5, 0.0, "test")
    assert b.characteristic_depth_m == math.inf
    z = np.array([0.1, 1.0, 10.0])
    np.testing.assert_allclose(b.vertical_stress_pa(z), RHO * GRAVITY * z, rtol=1e-15)


def test_jaky_lateral_ratio():
    assert jaky_lateral_ratio(30.0) == pytest.approx(0.5, rel=1e-15)
    assert jaky_lateral_ratio(25.0) == pytest.approx(1.0 - math.sin(math.radians(25.0)), rel=1e-15)


# --- passive wall ratio F and the slice method ------------------------------------------------------------------

@pytest.mark.parametrize("geometry, phi, phi_w, half_angle", [("cone", 25.0, 15.0, 20.0), ("wedge", 25.0, 15.0, 20.0),
                                                               ("cone", 40.0, 20.0, 20.0), ("wedge", 50.0, 0.0, 35.0),
                                                               ("wedge", 60.0, 59.6, 5.0)])
def test_passive_ratio_and_radial_field_share_the_wall_mohr_circle(geometry, phi, phi_w, half_angle):
    """§6.2's F (σ_n/σ_v at a yielding wall) and §2.4's σ_n/σ_1 are one Mohr circle: take the radial field's stress
    tensor at the wall, rotate it to the vertical and to its principal axes, and compare."""
    field = solve_radial_field(phi, phi_w, half_angle, geometry=geometry, rtol=1e-10)
    theta = field.theta_w
    comp = {k: float(v) for k, v in field.stress(theta).items()}
    tensor = np.array([[comp["sigma_rr"], comp["sigma_rt"]], [comp["sigma_rt"], comp["sigma_tt"]]])
    up = np.array([math.cos(theta), -math.sin(theta)])  # e_z in the (e_r, e_θ) basis at polar angle θ
    sigma_v = up @ tensor @ up
    sigma_n = comp["sigma_tt"]
    assert sigma_n == pytest.approx(field.wall_normal, rel=1e-8)
    assert sigma_n / sigma_v == pytest.approx(passive_wall_ratio(phi, phi_w, half_angle), rel=1e-8)
    sigma_3, sigma_1 = np.linalg.eigvalsh(tensor)
    S = math.sin(math.radians(phi))
    assert sigma_n / sigma_1 == pytest.approx((1 + S * math.cos(2 * field.beta_w)) / (1 + S), rel=1e-8)
    assert (sigma_1 - sigma_3) / (sigma_1 + sigma_3) == pytest.approx(S, rel=1e-8)  # on the yield locus
    assert field.wall_shear / field.wall_normal == pytest.approx(math.tan(math.radians(phi_w)), rel=1e-9, abs=1e-12)


def test_passive_ratio_limits():
    # smooth wall: eps = 0, F = (1 + S)/(1 - S cos 2 alpha); vertical smooth wall gives the passive Rankine ratio
    S = math.sin(math.radians(30.0))
    assert passive_wall_ratio(30.0, 0.0, 25.0) == pytest.approx((1 + S) / (1 - S * math.cos(math.radians(50.0))))
    # the narrowest hopper (0.01°): F differs from the vertical wall by S(1 − cos 0.02°)/(1 − S) ≈ 6e-8
    assert passive_wall_ratio(30.0, 0.0, 0.01) == pytest.approx((1 + S) / (1 - S), rel=1e-7)


@pytest.mark.parametrize("geometry", ["cone", "wedge"])
@pytest.mark.parametrize("surcharge", [0.0, 5e3])
def test_slice_solution_satisfies_its_ode(geometry, surcharge):
    h = 0.4
    sl = _passive(geometry, 30.0, 18.0, 22.0, h, surcharge)
    n = sl.exponent
    y = np.linspace(h, 0.05, 8)
    sol = solve_ivp(lambda yy, s: -RHO * GRAVITY + n / yy * s, (h, 0.05), [surcharge], t_eval=y,
                    rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(sl.vertical_stress_pa(y), sol.y[0], rtol=1e-9, atol=1e-7)
    # and the closed form as printed in docs/reference.md §5 / EN 1991-4 (n != 1 here)
    t = y / h
    printed = RHO * GRAVITY * h / (n - 1) * (t - t ** n) + surcharge * t ** n
    np.testing.assert_allclose(sl.vertical_stress_pa(y), printed, rtol=1e-12, atol=1e-9)
    assert float(sl.vertical_stress_pa(h)) == pytest.approx(surcharge, abs=1e-9)
    np.testing.assert_allclose(sl.wall_shear_pa(y[1:]) / sl.wall_normal_pa(y[1:]),
                               math.tan(math.radians(18.0)), rtol=1e-14)


def test_slice_exponent_definition_and_the_n_equals_one_limit():
    """n = k[F(1 + μ cot α) − 1], k = 2 cone, 1 wedge; at n = 1 the closed form's 0/0 has the limit
    σ_v = −ρ g y ln(y/h) + σ_vt y/h (smooth wedge, φ = 25°, at the half-angle where F = 2)."""
    cone = _passive("cone", 25.0, 15.0, 20.0, 0.4, 0.0)
    F, mu, cot = cone.wall_ratio, math.tan(math.radians(15.0)), 1 / math.tan(math.radians(20.0))
    assert cone.exponent == pytest.approx(2 * (F * (1 + mu * cot) - 1), rel=1e-14)
    alpha = brentq(lambda a: _passive("wedge", 25.0, 0.0, a, 0.4, 0.0).exponent - 1.0, 5.0, 60.0,
                   xtol=1e-14)
    sl = _passive("wedge", 25.0, 0.0, alpha, 0.4, 3e3)
    assert sl.exponent == pytest.approx(1.0, abs=1e-12)
    y = np.array([0.05, 0.2, 0.4])
    np.testing.assert_allclose(sl.vertical_stress_pa(y), -RHO * GRAVITY * y * np.log(y / 0.4) + 3e3 * y / 0.4,
                               rtol=1e-10)


def test_slice_solution_far_below_the_transition_is_radial():
    """With no surcharge and n > 1 the slice σ_n tends to ρ g r F cos α/(n − 1): proportional to r, like the
    radial field, but with the slice's own coefficient (0.91 against the radial field's N_w = 0.507 by default)."""
    sl = _passive("cone", 25.0, 15.0, 20.0, 1.0, 0.0)
    y = np.array([1e-6, 1e-5])
    r = y / math.cos(math.radians(20.0))
    np.testing.assert_allclose(sl.wall_normal_pa(y) / (RHO * GRAVITY * r), sl.radial_wall_normal_coefficient,
                               rtol=1e-6)
    assert _passive("cone", 25.0, 15.0, 45.0, 1.0, 0.0).radial_wall_normal_coefficient is None  # n < 1


@pytest.mark.parametrize("geometry, phi, phi_w, half_angle", [("cone", 25.0, 15.0, 20.0), ("wedge", 25.0, 15.0, 20.0),
                                                               ("cone", 50.0, 30.0, 5.0), ("wedge", 40.0, 20.0, 35.0),
                                                               ("cone", 30.0, 0.0, 10.0)])
def test_radial_field_satisfies_the_slice_balance_with_its_own_mean_vertical_stress(geometry, phi, phi_w, half_angle):
    """The slice balance is exact vertical equilibrium; so the radial field's σ_zz, integrated over a horizontal
    section, must give c = σ_v,mean/(ρ g y) = [k N_w (1 + μ cot α)/cos α − 1]/(k + 1)."""
    field = solve_radial_field(phi, phi_w, half_angle, geometry=geometry, rtol=1e-12)
    y, radius = 1.0, math.tan(field.theta_w)
    x = np.linspace(0.0, radius, 2001)
    theta = np.arctan2(x, y)
    comp = field.stress(theta)
    s_zz = (comp["sigma_rr"] * np.cos(theta) ** 2 + comp["sigma_tt"] * np.sin(theta) ** 2
            - 2.0 * comp["sigma_rt"] * np.sin(theta) * np.cos(theta)) * np.hypot(x, y)  # over ρ g, at height y
    weight = 2.0 * x / radius ** 2 if geometry == "cone" else np.full_like(x, 1.0 / radius)
    mean = float(np.sum(0.5 * (s_zz[1:] * weight[1:] + s_zz[:-1] * weight[:-1]) * np.diff(x)))  # trapezoid
    c = radial_mean_vertical_coefficient(field.wall_normal, phi_w, half_angle, geometry)
    assert mean / y == pytest.approx(c, rel=2e-6)
    # the wall's vertical stress exceeds the mean (distribution factor > 1) for these cases
    assert radial_wall_ratio(field.wall_normal, phi_w, half_angle, geometry) > passive_wall_ratio(phi, phi_w,
                                                                                                   half_angle)


def test_slice_with_the_radial_ratio_tends_to_the_radial_field_below_the_transition():
    loads = wall_loads(**{**DEFAULT, "outlet_m": 0.003})
    hopper = np.asarray(loads.region) == "hopper"
    radial, hybrid = loads.wall_normal_kpa[hopper], loads.radial_slice_wall_normal_kpa[hopper]
    # σ_v = ρ g c (y − h t^n) + σ_vt t^n with c = 1/(n − 1), t = y/h: the radial field plus a decaying t^n term
    sl, t = loads.radial_slice, loads.heights_m[0] / loads.transition_height_m
    c = 1.0 / (sl.exponent - 1.0)
    excess = loads.transition_vertical_pa - RHO * GRAVITY * c * loads.transition_height_m
    decay = sl.wall_ratio * excess * t ** sl.exponent
    assert (hybrid[0] - radial[0]) * 1e3 == pytest.approx(decay, rel=1e-6)
    assert hybrid[0] == pytest.approx(radial[0], rel=1e-6)  # t = 0.01, t^(n-1) ~ 1e-7
    assert loads.radial_slice.exponent - 1.0 == pytest.approx(
        1.0 / radial_mean_vertical_coefficient(loads.wall_normal_coefficient, 15.0, 20.0, "cone"), rel=1e-13)
    assert hybrid[-1] == pytest.approx(loads.switch_stress_radial_kpa, rel=1e-12)
    assert loads.distribution_factor == pytest.approx(loads.radial_slice.wall_ratio / loads.passive_slice.wall_ratio)


# --- radial-field wall stress and the assembled result ---------------------------------------------------------

def test_radial_wall_stress_is_linear_in_slant_distance():
    y = np.array([0.1, 0.2, 0.4, 0.8])
    sigma = radial_wall_stress_pa(0.5065, RHO, 20.0, y)
    r = y / math.cos(math.radians(20.0))
    np.testing.assert_allclose(sigma / r, RHO * GRAVITY * 0.5065, rtol=1e-15)
    np.testing.assert_allclose(sigma[1:] / sigma[:-1], 2.0, rtol=1e-15)


def test_default_case_numbers_and_identities():
    loads = wall_loads(**DEFAULT)
    hopper = np.asarray(loads.region) == "hopper"
    field = solve_radial_field(25.0, 15.0, 20.0, geometry="cone", rtol=1e-10)
    assert loads.wall_normal_coefficient == field.wall_normal
    # τ_w / σ_n = tan φ_w everywhere, hopper (radial and slice) and bin
    mu = math.tan(math.radians(15.0))
    np.testing.assert_allclose(loads.wall_shear_kpa, mu * loads.wall_normal_kpa, rtol=1e-15)
    np.testing.assert_allclose(loads.slice_wall_shear_kpa, mu * loads.slice_wall_normal_kpa, rtol=1e-15)
    # radial field along the hopper wall: σ_n / r = ρ g N_w
    r = loads.heights_m[hopper] / math.cos(math.radians(20.0))
    np.testing.assert_allclose(loads.wall_normal_kpa[hopper] * 1e3 / r, RHO * GRAVITY * field.wall_normal, rtol=1e-13)
    # geometry: the wall radius is d_o/2 at the outlet and D/2 at the transition
    tan_a = math.tan(math.radians(20.0))
    assert loads.outlet_height_m * tan_a == pytest.approx(0.015, rel=1e-14)
    assert loads.transition_height_m * tan_a == pytest.approx(0.15, rel=1e-14)
    # switch: F × Janssen σ_v at the bin bottom; it is where the slice profile starts; it exceeds the bin pressure
    sigma_vt = float(loads.janssen.vertical_stress_pa(0.6))
    assert loads.switch_stress_kpa == pytest.approx(loads.passive_slice.wall_ratio * sigma_vt / 1e3, rel=1e-14)
    assert loads.slice_wall_normal_kpa[hopper][-1] == pytest.approx(loads.switch_stress_kpa, rel=1e-12)
    assert loads.bin_wall_normal_at_transition_kpa == pytest.approx(loads.janssen.lateral_ratio * sigma_vt / 1e3)
    assert loads.switch_stress_kpa > 2.0 * loads.bin_wall_normal_at_transition_kpa  # F/K = 2.13 here
    # bin: Janssen pressure falls from the transition to zero at the free surface
    bin_normal = loads.wall_normal_kpa[~hopper]
    assert np.all(np.diff(bin_normal) < 0) and bin_normal[-1] == 0.0
    d = loads.to_dict()
    assert {"heights", "wall_normal_stress", "wall_shear_stress", "method", "switch_stress"} <= d.keys()
    assert "6.2" in d["method"] and d["methods"]["switch"]["source"]


def test_geometric_similarity_and_density_scaling():
    """No length scale in any of the three models: lengths × λ scale every stress by λ; stresses ∝ ρ_b."""
    base = wall_loads(**DEFAULT)
    big = wall_loads(**{**DEFAULT, "outlet_m": 0.09, "bin_width_m": 0.9, "bin_height_m": 1.8,
                        "density_kg_m3": 2 * RHO})
    np.testing.assert_allclose(big.heights_m, 3 * base.heights_m, rtol=1e-14)
    for key in ("wall_normal_kpa", "wall_shear_kpa", "slice_wall_normal_kpa", "slice_wall_shear_kpa"):
        np.testing.assert_allclose(getattr(big, key), 6 * getattr(base, key), rtol=1e-12, atol=1e-15)
    assert big.switch_stress_kpa == pytest.approx(6 * base.switch_stress_kpa, rel=1e-12)


def test_taller_bin_raises_the_switch_stress_towards_F_times_the_janssen_asymptote():
    short = wall_loads(**{**DEFAULT, "bin_height_m": 0.3})
    tall = wall_loads(**{**DEFAULT, "bin_height_m": 30.0})
    assert short.switch_stress_kpa < wall_loads(**DEFAULT).switch_stress_kpa < tall.switch_stress_kpa
    F, K = tall.passive_slice.wall_ratio, tall.janssen.lateral_ratio
    assert tall.switch_stress_kpa == pytest.approx(F / K * tall.janssen.asymptotic_wall_normal_pa / 1e3, rel=1e-12)


def test_hopper_height_sets_the_outlet():
    outlet = outlet_from_hopper_height(0.2, 0.3, 20.0)
    loads = wall_loads(**{**DEFAULT, "outlet_m": outlet})
    assert loads.hopper_height_m == pytest.approx(0.2, rel=1e-12)
    with pytest.raises(InvalidInput, match="hopper_height"):
        outlet_from_hopper_height(0.5, 0.3, 20.0)


@pytest.mark.parametrize("change, name", [({"outlet_m": 0.3}, "outlet"), ({"outlet_m": -0.1}, "outlet"),
                                          ({"density_kg_m3": 0.0}, "density"), ({"phi": math.nan}, "phi"),
                                          ({"phi_w": 30.0}, "phi_w"), ({"half_angle": 90.0}, "half_angle"),
                                          ({"bin_height_m": -1.0}, "bin_height"), ({"geometry": "pyramid"}, "geometry"),
                                          (({"rows": 1}, "rows")), ({"lateral_ratio": 0.0}, "lateral_ratio")])
def test_bad_input_raises_invalid_input_naming_it(change, name):
    with pytest.raises(InvalidInput, match=name):
        wall_loads(**{**DEFAULT, **change})


def test_beyond_the_mass_flow_limit_no_radial_field_propagates():
    with pytest.raises(NoRadialField, match="mass-flow limit"):
        wall_loads(**{**DEFAULT, "phi": 40.0, "phi_w": 20.0, "half_angle": 31.0})


def test_given_lateral_ratio_is_used_and_labelled():
    loads = wall_loads(**DEFAULT, lateral_ratio=0.4)
    assert loads.janssen.lateral_ratio == 0.4 and loads.janssen.lateral_ratio_source == "given by the user"


@settings(max_examples=40, deadline=None)
@given(phi=st.floats(20.0, 60.0), phi_w_frac=st.floats(0.0, 0.95), half_angle=st.floats(0.5, 45.0),
       geometry=st.sampled_from(["cone", "wedge"]), outlet_frac=st.floats(0.02, 0.9),
       bin_width=st.floats(0.1, 20.0), slenderness=st.floats(0.1, 10.0))
def test_valid_inputs_give_finite_positive_stresses(phi, phi_w_frac, half_angle, geometry, outlet_frac, bin_width,
                                                    slenderness):
    try:
        loads = wall_loads(phi, phi_w_frac * phi, half_angle, geometry, outlet_frac * bin_width, bin_width,
                           slenderness * bin_width, RHO, rows=5)
    except NoRadialField:
        assume(False)
    for key in ("heights_m", "wall_normal_kpa", "wall_shear_kpa", "slice_wall_normal_kpa", "slice_wall_shear_kpa"):
        values = getattr(loads, key)
        assert np.all(np.isfinite(values)) and np.all(values >= 0.0)
    top = len(loads.region) - 1  # the bin's free surface, where Janssen's stresses vanish
    assert np.all(np.delete(loads.wall_normal_kpa, top) > 0) and np.all(np.delete(loads.slice_wall_normal_kpa, top) > 0)
    # F > K = 1 − sin φ for every φ_w < φ: F ≥ (1 + S cos ε)/(1 + S) and cos ε > −S since ε < 90° + φ [D]
    assert loads.switch_stress_kpa > loads.bin_wall_normal_at_transition_kpa


def test_filling_ratio_closed_form_and_limits():
    """EN 1991-4's F_f = 1 − b/(1 + tan α/μ_heff), b = 0.2: 1 on a frictionless wall, 1 − b as the wall steepens to
    the vertical (tan α/μ → 0), and the typical cone (α = 20°, μ = tan 20°) at 1 − 0.2/2 = 0.9."""
    assert FILLING_B == 0.2
    assert filling_wall_ratio(0.0, 20.0) == 1.0
    assert filling_wall_ratio(math.tan(math.radians(20.0)), 20.0) == pytest.approx(0.9, rel=1e-14)
    assert filling_wall_ratio(1e3, 0.01) == pytest.approx(1.0 - FILLING_B, abs=1e-6)  # tan α/μ → 0


@pytest.mark.parametrize("geometry", ["cone", "wedge"])
@pytest.mark.parametrize("half_angle, phi_w", [(10.0, 25.0), (20.0, 20.0), (35.0, 10.0)])
def test_filling_slice_exponent_is_en_1991_4s_filling_exponent(geometry, half_angle, phi_w):
    """The slice equation's n = k[F_f(1 + μ cot α) − 1] with EN's F_f reduces to n = k(1 − b) μ cot α: for a cone
    (k = 2) the filling exponent keipalahniuk/silo-calcs codes, S(1 − b)μ cot β with S = 2, an independent expression
    of the same load; for a wedge the slice form with k = 1, which EN's general form n = S(Fμ cot β + F) − 2 would
    put 1 lower (the −S question of docs/reference.md §6.4, unverified)."""
    mu = math.tan(math.radians(phi_w))
    s = HopperSlice(geometry, half_angle, phi_w, filling_wall_ratio(mu, half_angle), 1500.0, 2.0, 1e4)
    k = 2 if geometry == "cone" else 1
    assert s.exponent == pytest.approx(k * (1.0 - FILLING_B) * mu / math.tan(math.radians(half_angle)), rel=1e-12)


def test_filling_profile_is_en_1991_4s_steep_hopper_filling_pressure():
    """The cone's filling profile against EN 1991-4's steep-hopper filling pressure written out here from the standard's
    closed form (as coded in keipalahniuk/silo-calcs): p_v(x) = γ h/(n − 1)[(x/h) − (x/h)^n] + p_vft (x/h)^n,
    n = 2(1 − b) μ cot β, p_nf = F_f p_v, p_tf = μ p_nf, p_vft Janssen's vertical stress at the transition (C_b = 1).
    φ = 30°, φ_w = 20°, β = 20°, D = 2 m, H = 4 m, ρ_b = 1500 kg/m³, 0.3 m outlet: filling governs near the outlet
    (7.5 kPa against the discharge slice's 4.8) and discharge at the transition (34.1 against 27.9)."""
    loads = wall_loads(30.0, 20.0, 20.0, "cone", 0.3, 2.0, 4.0, 1500.0)
    assert loads.steep and loads.caveats == ()
    mu, beta, k = math.tan(math.radians(20.0)), math.radians(20.0), 1.0 - math.sin(math.radians(30.0))
    z0 = 0.5 / (k * mu)  # A/(K μ U), A/U = D/4
    p_vft = 1500.0 * GRAVITY * z0 * (1.0 - math.exp(-4.0 / z0))
    h = 1.0 / math.tan(beta)
    n = 2.0 * 0.8 * mu / math.tan(beta)
    x = loads.heights_m[:11]
    p_v = 1500.0 * GRAVITY * h / (n - 1.0) * ((x / h) - (x / h) ** n) + p_vft * (x / h) ** n
    f_f = 1.0 - 0.2 / (1.0 + math.tan(beta) / mu)
    np.testing.assert_allclose(loads.filling_wall_normal_kpa[:11], f_f * p_v / 1e3, rtol=1e-12)
    np.testing.assert_allclose(loads.filling_wall_shear_kpa[:11], mu * f_f * p_v / 1e3, rtol=1e-12)
    assert loads.filling_wall_normal_kpa[0] == pytest.approx(7.52, abs=0.01)
    assert loads.filling_wall_normal_kpa[0] > loads.slice_wall_normal_kpa[0]
    assert loads.filling_wall_normal_kpa[10] < loads.slice_wall_normal_kpa[10]


def test_a_shallow_hopper_mobilises_part_of_its_wall_friction_continuously():
    """EN 1991-4's μ_heff = (1 − K)/(2 tan β) beyond the steep-hopper test tan β < (1 − K)/(2μ), tan φ_w within it: the
    two meet at the test's boundary (no jump in the filling load), and a shallow hopper's is the smaller friction."""
    phi_w, k = 20.0, 0.5
    mu = math.tan(math.radians(phi_w))
    boundary = math.degrees(math.atan((1.0 - k) / (2.0 * mu)))
    assert steep_hopper(phi_w, boundary - 1e-6, k) and not steep_hopper(phi_w, boundary + 1e-6, k)
    assert effective_wall_friction(phi_w, boundary - 1e-6, k) == pytest.approx(mu, rel=1e-12)
    assert effective_wall_friction(phi_w, boundary + 1e-6, k) == pytest.approx(mu, rel=1e-6)
    assert effective_wall_friction(phi_w, 60.0, k) == pytest.approx(0.5 / (2.0 * math.tan(math.radians(60.0))))
    assert effective_wall_friction(phi_w, 60.0, 1.2) == 0.0  # a K ≥ 1 mobilises none
    loads = wall_loads(30.0, phi_w, 60.0, "wedge", 0.3, 2.0, 4.0, 1500.0, lateral_ratio=k)
    assert not loads.steep and any("shallow hopper" in c for c in loads.caveats)
    mu_heff = 0.5 / (2.0 * math.tan(math.radians(60.0)))
    assert loads.filling_slice.wall_friction == pytest.approx(mu_heff)
    np.testing.assert_allclose(loads.filling_wall_shear_kpa[:11], mu_heff * loads.filling_wall_normal_kpa[:11],
                               rtol=1e-12)  # τ = μ_heff σ_n on the hopper wall, not tan φ_w
    np.testing.assert_allclose(loads.filling_wall_shear_kpa[11:], mu * loads.filling_wall_normal_kpa[11:],
                               rtol=1e-12)  # the bin's Janssen wall mobilises tan φ_w


def test_a_stagnant_wall_is_a_caveat_on_the_discharge_profiles():
    """φ = 35°, φ_w = 30°: ψ_w ≥ 135°, so the radial field's velocity vanishes inside even an 8° cone and hopper design
    calls it funnel flow; the wall loads still answer (the filling load applies) but say so."""
    loads = wall_loads(35.0, 30.0, 8.0, "cone", 0.05, 0.3, 0.6, 1520.0)
    assert any("velocity vanishes" in c and "stagnant" in c for c in loads.caveats)
    assert wall_loads(30.0, 20.0, 20.0, "cone", 0.3, 2.0, 4.0, 1500.0).caveats == ()


def test_a_null_slice_coefficient_says_why():
    """φ_w = 0 in a 60° wedge: n = F − 1 ≤ 1, so the slice solution has no part proportional to r (its y^n term
    dominates far below the transition) and `slice_wall_normal` is null, with the reason beside it."""
    d = wall_loads(25.0, 0.0, 60.0, "wedge", 0.05, 0.3, 0.6, 1520.0).to_dict()
    assert d["slice_exponent"] <= 1.0 and d["slice_wall_normal"] is None and "n = " in d["slice_wall_normal_reason"]
    assert "slice_wall_normal_reason" not in wall_loads(30.0, 20.0, 20.0, "cone", 0.3, 2.0, 4.0, 1500.0).to_dict()
