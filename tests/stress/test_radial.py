"""Physics and numerics of the radial stress field solver (hopper/stress/radial.py)."""
import math

import numpy as np
import pytest
from hypothesis import HealthCheck, example, given, settings, strategies as st

from hopper import InvalidInput, NoRadialField, solve_radial_field
from hopper.stress.equations import rhs_array, wall_beta
from hopper.stress.limits import critical_half_angle
from hopper.stress.reference import scipy_integrate, solve_bvp_field
from hopper.stress.shooting import make_problem


def wall_friction_ratio(f):
    return f.wall_shear / f.wall_normal


HARD_CASES = [
    (40.0, 20.0, 0.5, "cone"), (40.0, 20.0, 20.0, "cone"), (25.0, 15.0, 20.0, "cone"),
    (40.0, 0.0, 20.0, "cone"), (40.0, 0.0, 20.0, "wedge"), (15.0, 5.0, 10.0, "cone"), (70.0, 30.0, 3.0, "cone"),
    (15.0, 10.0, 20.0, "wedge"), (70.0, 40.0, 30.0, "wedge"), (40.0, 39.5, 30.0, "wedge"),
    (40.0, 20.0, 0.5, "wedge"), (40.0, 20.0, 70.0, "wedge"),
    # φ_w within 0.5° of φ: the wall condition is close to the characteristic direction
    (70.0, 69.6, 20.0, "wedge"), (15.0, 14.6, 10.0, "wedge"), (30.0, 29.6, 10.0, "wedge"), (40.0, 39.9, 30.0, "wedge"),
    (15.0, 14.5, 5.0, "cone"), (70.0, 0.0, 40.0, "cone"), (15.0, 0.0, 10.0, "cone"),
]


@pytest.mark.parametrize("case", HARD_CASES)
def test_wall_friction_met_and_tolerance_independent(case):
    loose = solve_radial_field(*case, rtol=1e-10)
    tight = solve_radial_field(*case, rtol=1e-12)
    assert abs(wall_friction_ratio(tight) - math.tan(math.radians(case[1]))) < 1e-10
    assert tight.info.wall_friction_residual < 1e-10
    for name in ("s_axis", "wall_normal"):
        assert getattr(loose, name) == pytest.approx(getattr(tight, name), rel=1e-8)


@pytest.mark.parametrize("case", [(40.0, 20.0, 20.0, "cone"), (25.0, 15.0, 20.0, "cone"), (40.0, 20.0, 40.0, "wedge"), (60.0, 30.0, 10.0, "wedge")])
def test_agrees_with_independent_integrator_and_collocation(case):
    f = solve_radial_field(*case, rtol=1e-12)
    g = solve_radial_field(*case, rtol=1e-12, integrator=scipy_integrate("DOP853"))
    assert f.s_axis == pytest.approx(g.s_axis, rel=1e-9)
    assert f.wall_normal == pytest.approx(g.wall_normal, rel=1e-9)
    s_axis, s_wall, psi_wall = solve_bvp_field(make_problem(*case, 1e-10), 1.3 * f.s_axis, 0.7 * f.axis_slope, tol=1e-6)
    assert s_axis == pytest.approx(f.s_axis, rel=1e-7)
    assert s_wall == pytest.approx(f.s_wall, rel=1e-7)


@pytest.mark.parametrize("geometry", ["cone", "wedge"])
def test_dense_profile_satisfies_the_odes_and_boundary_conditions(geometry):
    f = solve_radial_field(40.0, 20.0, 20.0, geometry)
    th = np.linspace(0.02, 0.98, 50) * f.theta_w
    h = 1e-6
    S = math.sin(math.radians(40.0))
    ds, dpsi = rhs_array(th, f.s(th), f.psi(th), S, f.m)
    assert np.allclose((f.s(th + h) - f.s(th - h)) / (2 * h), ds, rtol=1e-5, atol=1e-7)
    assert np.allclose((f.psi(th + h) - f.psi(th - h)) / (2 * h), dpsi, rtol=1e-5, atol=1e-7)
    assert float(f.psi(0.0)) == pytest.approx(math.pi / 2, abs=1e-6)
    assert float(f.psi(f.theta_w)) == pytest.approx(math.pi / 2 + f.beta_w, abs=1e-10)
    comps = f.stress(np.array([f.theta_w]))
    assert -comps["sigma_rt"][0] / comps["sigma_tt"][0] == pytest.approx(math.tan(math.radians(20.0)), rel=1e-9)


def test_cone_axis_regularity_condition():
    """s(0) = 1/((3+2m) S − 1 + 2(1+m) S a) at the regular singular point (docs/reference.md §2.3)."""
    f = solve_radial_field(40.0, 20.0, 20.0, "cone")
    S = math.sin(math.radians(40.0))
    assert f.s_axis == pytest.approx(1 / (5 * S - 1 + 4 * S * f.axis_slope), rel=1e-12)
    assert float(f.s(1e-6)) == pytest.approx(f.s_axis, rel=1e-8)


def test_smooth_wall_has_no_shear():
    f = solve_radial_field(40.0, 0.0, 20.0, "cone")
    assert f.wall_shear < 1e-12 * f.wall_normal
    assert f.beta_w == 0.0


def test_narrow_hopper_small_angle_scaling():
    """For θ_w → 0 the field scales as s ∝ θ_w and a ∝ 1/θ_w (radial.py docstring), with O(θ_w) corrections:
    the deviation of s(2θ)/s(θ) from 2 halves when θ halves."""
    s = {t: solve_radial_field(40.0, 20.0, t, "cone") for t in (0.25, 0.5, 1.0)}
    e_coarse = s[1.0].s_axis / s[0.5].s_axis - 2.0
    e_fine = s[0.5].s_axis / s[0.25].s_axis - 2.0
    assert abs(e_fine) < abs(e_coarse) < 0.05
    assert e_fine / e_coarse == pytest.approx(0.5, abs=0.05)
    x = [f.axis_slope * f.theta_w for f in s.values()]
    assert x[0] == pytest.approx(x[1], rel=0.02) and x[1] == pytest.approx(x[2], rel=0.02)


def test_velocity_profile_isotropy_relation():
    """f'/f = −(2 + m) tan 2ψ, f(0) = 1, decreasing from the centre line (docs/reference.md §2.5)."""
    f = solve_radial_field(40.0, 20.0, 20.0, "cone")
    th = np.linspace(0.05, 0.95, 30) * f.theta_w
    h = 1e-6
    dlogf = (np.log(f.velocity(th + h)) - np.log(f.velocity(th - h))) / (2 * h)
    assert np.allclose(dlogf, -3 * np.tan(2 * f.psi(th)), rtol=1e-5, atol=1e-6)
    assert float(f.velocity(0.0)) == pytest.approx(1.0, abs=1e-9)
    assert np.all(np.diff(f.velocity(np.linspace(0, f.theta_w, 50))) < 0)


def test_velocity_vanishes_where_psi_reaches_135():
    f = solve_radial_field(40.0, 39.5, 40.0, "wedge")
    zero = math.radians(f.velocity_zero_angle)
    assert float(f.psi(zero)) == pytest.approx(0.75 * math.pi, abs=1e-9)
    assert float(f.velocity(zero + 0.01)) == 0.0
    assert f.psi_max >= 135.0


def test_near_limit_returns_the_small_angle_branch_and_says_so():
    limit = critical_half_angle(40.0, 20.0)
    f = solve_radial_field(40.0, 20.0, limit - 0.04, "cone")
    assert f.info.second_solution
    assert "second solution" in f.info.message
    assert f.info.wall_friction_residual < 1e-10
    with pytest.raises(NoRadialField, match=r"exceeds the mass-flow limit 27\.15°"):
        solve_radial_field(40.0, 20.0, limit + 0.04, "cone")


def test_beyond_limit_message_names_the_limit():
    with pytest.raises(NoRadialField, match=r"half-angle 31° exceeds the mass-flow limit 27\.15° \(φ = 40°, φ_w = 20°"):
        solve_radial_field(40.0, 20.0, 31.0, "cone")


def test_too_rough_wall_for_a_cone_is_an_answer():
    with pytest.raises(NoRadialField, match="at any half-angle"):
        solve_radial_field(40.0, 39.6, 5.0, "cone")


@pytest.mark.parametrize("bad", [
    dict(phi=40, phi_w=40, half_angle=20), dict(phi=40, phi_w=45, half_angle=20), dict(phi=0, phi_w=0, half_angle=20),
    dict(phi=90, phi_w=10, half_angle=20), dict(phi=40, phi_w=-1, half_angle=20), dict(phi=40, phi_w=10, half_angle=0),
    dict(phi=40, phi_w=10, half_angle=90), dict(phi=math.nan, phi_w=10, half_angle=20),
    dict(phi=40, phi_w=10, half_angle=math.inf), dict(phi="abc", phi_w=10, half_angle=20),
])
def test_bad_input_raises_package_error(bad):
    with pytest.raises(InvalidInput):
        solve_radial_field(**bad)


def test_bad_geometry():
    with pytest.raises(InvalidInput, match="geometry"):
        solve_radial_field(40, 20, 20, "pyramid")


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(phi=st.floats(15, 70), frac=st.floats(0, 0.95), theta=st.floats(0.5, 80), geometry=st.sampled_from(["cone", "wedge"]))
@example(phi=68.0, frac=0.9375, theta=71.0, geometry="wedge")  # ψ met to 4.6e-10 rad, the friction only to 1.6e-9
def test_property_converged_or_clear_answer(phi, frac, theta, geometry):
    phi_w = frac * phi
    try:
        f = solve_radial_field(phi, phi_w, theta, geometry)
    except NoRadialField as exc:
        assert "radial" in str(exc)
        return
    values = [f.s_axis, f.wall_normal, f.wall_shear, f.s_wall]
    assert all(math.isfinite(v) and v >= 0 for v in values)
    assert f.s_axis > 0 and f.wall_normal > 0
    # a field that passes close to the stress characteristic is ill-conditioned and must say so
    assert f.info.wall_friction_residual < 1e-9 or (
        "ill-conditioned" in f.info.message and f.info.wall_residual <= 1e-6)
    # the major principal stress at the wall is σ1 = ρ g r s (1 + sin φ) ≥ σ_n (Mohr circle)
    assert f.wall_normal <= f.s_wall * (1 + math.sin(math.radians(phi))) * (1 + 1e-12)


@settings(max_examples=25, deadline=None)
@given(phi=st.floats(30, 60), frac=st.floats(0.05, 0.7), theta=st.floats(2, 15))
def test_property_wall_stress_rises_with_half_angle_in_cones(phi, frac, theta):
    """Wider cones carry more of the weight on the wall: N_w grows with θ_w at fixed materials."""
    phi_w = frac * phi
    try:
        a = solve_radial_field(phi, phi_w, theta, "cone")
        b = solve_radial_field(phi, phi_w, theta + 1.0, "cone")
    except NoRadialField:
        return
    assert b.wall_normal > a.wall_normal


def test_wall_beta_limits():
    """β_w = 0 for a smooth wall and → (90° + φ)/2 as φ_w → φ (docs/reference.md §2.3)."""
    assert wall_beta(0.7, 0.0) == 0.0
    assert wall_beta(0.7, 0.7) == pytest.approx(0.5 * (0.5 * math.pi + 0.7))


@pytest.mark.parametrize("theta", [-1e-3, "wall+", math.nan])
def test_profile_refuses_angles_outside_the_hopper(theta):
    """s, ψ, the stresses and the velocity answer only for 0 ≤ θ ≤ θ_w (they used to clamp θ to the wall)."""
    f = solve_radial_field(40.0, 20.0, 20.0, "cone")
    t = f.theta_w * 1.01 if theta == "wall+" else theta
    for method in (f.s, f.psi, f.stress, f.velocity):
        with pytest.raises(InvalidInput, match="must lie in the hopper"):
            method(np.array([0.0, t]))


def test_profile_at_the_axis_and_the_wall_is_the_solution():
    f = solve_radial_field(40.0, 20.0, 20.0, "cone")
    assert float(f.s(0.0)) == pytest.approx(f.s_axis, rel=1e-6)
    assert float(f.stress(f.theta_w)["sigma_tt"]) == pytest.approx(f.wall_normal, rel=1e-9)


def test_a_failed_profile_integration_raises(monkeypatch):
    """The integrator's status is checked: a profile that stopped early is a SolverFailure, not a profile."""
    from hopper.errors import SolverFailure
    from hopper.stress import kernels, outcomes

    f = solve_radial_field(40.0, 20.0, 20.0, "cone")

    def stops_early(theta0, theta1, s0, psi0, log_f0, *args):
        return outcomes.STEP_UNDERFLOW, theta0, s0, psi0, log_f0, 0, 0, psi0

    monkeypatch.setattr(kernels, "integrate_with_velocity", stops_early)
    with pytest.raises(SolverFailure, match="stopped at"):
        f.s(0.1)


@pytest.mark.parametrize("case", [(25.0, 15.0, 20.0, "cone"), (40.0, 20.0, 40.0, "wedge"), (25.0, 15.0, 45.0, "cone")])
def test_profile_agrees_with_scipy_on_the_same_odes(case):
    """s, ψ and ln f from the compiled node-to-node integration against SciPy's DOP853 (dense output) from the same
    axis state: ln f' = −(2 + m) tan 2ψ integrated up to where ψ first reaches 135° (docs/reference.md §2.5). SciPy
    finds that angle on (s, ψ) alone, which are smooth there; ln f, which diverges at the pole (its step size would
    crawl into it), is integrated only as far as the last angle compared."""
    from scipy.integrate import solve_ivp

    f = solve_radial_field(*case)
    problem, s0, psi0 = f._start
    k = 2 + f.m

    def rhs(t, y):
        ds, dpsi = rhs_array(t, y[0], y[1], problem.S, f.m)
        return [ds, dpsi, -k * math.tan(2 * y[1])][:len(y)]

    pole = lambda t, y: y[1] - 0.75 * math.pi  # noqa: E731
    pole.terminal = True
    ref = solve_ivp(rhs, (problem.theta0, f.theta_w), [s0, psi0], method="DOP853", rtol=1e-12, atol=1e-14,
                    events=pole)
    end = ref.t[-1]
    theta = np.linspace(0.0, end, 41)[1:-1]
    s, psi, log_f = f.tabulate(theta)
    y = solve_ivp(rhs, (problem.theta0, theta[-1]), [s0, psi0, 0.0], method="DOP853", rtol=1e-12, atol=1e-14,
                  dense_output=True).sol(theta)
    assert np.allclose(s, y[0], rtol=1e-9) and np.allclose(psi, y[1], rtol=1e-10)
    assert np.allclose(log_f, y[2], rtol=1e-8, atol=1e-9)
    if end < f.theta_w:  # ψ reached 135° (SciPy's event, or its step size underflowed on the pole of tan 2ψ)
        assert abs(ref.y[1, -1] - 0.75 * math.pi) < 1e-6
        assert f.velocity_zero_angle == pytest.approx(math.degrees(end), abs=1e-6)
        assert np.all(f.velocity(np.linspace(end * 1.0001, f.theta_w, 5)) == 0.0)
    else:
        assert f.velocity_zero_angle is None


def test_numpy_scalars_and_numeric_text_give_the_same_answers_and_errors_as_floats():
    """The inputs are validated to floats once, and the result and its errors use those: a 0-d array or '25' raised
    TypeError or ValueError on the no-field path (the message formatted, the limit cache hashed, the raw input)."""
    assert solve_radial_field(np.array(25.0), 15, 20).phi == 25.0
    for phi in (np.array(25.0), "25", np.float32(25.0)):
        with pytest.raises(NoRadialField, match="46.47"):
            solve_radial_field(phi, 15, 60)
        assert critical_half_angle(phi, 15) == pytest.approx(critical_half_angle(25.0, 15.0), abs=1e-9)


def test_a_wedge_has_no_hoop_stress_and_a_profile_needs_two_rows():
    """σ_φφ = s(1 + sin φ) is the cone's Haar–von Kármán hoop stress; the wedge's plane-strain field has none, in
    stress() as in profile(). rows is an integer of at least 2."""
    wedge = solve_radial_field(25.0, 15.0, 20.0, "wedge")
    assert "sigma_pp" not in wedge.stress(0.2) and "sigma_pp" not in wedge.profile(5)
    cone = solve_radial_field(25.0, 15.0, 20.0)
    assert cone.stress(0.2)["sigma_pp"] == pytest.approx(cone.s(0.2) * (1 + math.sin(math.radians(25.0))))
    for rows in (-1, 0, 1, 2.5):
        with pytest.raises(InvalidInput, match="rows"):
            cone.profile(rows)
