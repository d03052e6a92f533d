"""The mass-flow limit (hopper/stress/limits.py)."""
import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from hopper.errors import InvalidInput, SolverFailure
from hopper import (NoMassFlowLimit, NoRadialField, arnold_mclean_half_angle, critical_half_angle, existence_limit,
                    solve_radial_field, velocity_limit)
from hopper.stress import descent, limits, shooting
from hopper.stress.shooting import Problem, Shooter


#: the largest gap limit − Arnold–McLean over φ_w = 0–0.9 φ, measured (README table) and rounded up: the gap shrinks
#: fast with φ because A–M is the s(0) → 0 limit and the fold where the two roots merge moves towards it
AM_GAP = {30.0: 1.2, 40.0: 0.35, 50.0: 0.15, 60.0: 0.07}


@pytest.mark.parametrize("phi", sorted(AM_GAP))
@pytest.mark.parametrize("frac", [0.0, 0.25, 0.5, 0.75])
def test_cone_limit_lies_just_above_arnold_mclean(phi, frac):
    phi_w = frac * phi
    am = arnold_mclean_half_angle(phi, phi_w)
    if am <= 0:
        with pytest.raises(NoRadialField, match="at any half-angle"):
            critical_half_angle(phi, phi_w)
        return
    limit = critical_half_angle(phi, phi_w)
    # the existence maximum lies at or just above the s(0) → 0 limit that Arnold–McLean reproduces
    assert am - 1e-3 <= limit <= am + AM_GAP[phi]


def test_limit_is_where_the_field_ceases_to_exist():
    limit = critical_half_angle(40.0, 20.0)
    solve_radial_field(40.0, 20.0, limit - 0.01, "cone")
    with pytest.raises(NoRadialField):
        solve_radial_field(40.0, 20.0, limit + 0.01, "cone")


def test_limit_converges_under_tolerance_refinement():
    a = critical_half_angle(40.0, 20.0, rtol=1e-8)
    b = critical_half_angle(40.0, 20.0, rtol=1e-11)
    assert abs(a - b) < 1e-3


def test_arnold_mclean_is_the_zero_axis_stress_limit():
    """At θ_w = θ_AM the s(0) → 0 trajectory meets the wall condition exactly (found numerically, README)."""
    phi, phi_w = 50.0, 20.0
    am = math.radians(arnold_mclean_half_angle(phi, phi_w))
    G = Shooter(Problem(math.radians(phi), math.radians(phi_w), am, 1, 1e-11))
    assert abs(G(1e6)) < 1e-5


def test_issue_example_and_rhodes_chart_value():
    """φ = 40°, φ_w = 20° gives 27.2° (the value quoted, to 0.1°, in the issue that asked for the limit); φ = 30°,
    φ_w = 19° lies within 1° of the 30.5° read off Jenike's chart in Rhodes' worked example (README)."""
    assert critical_half_angle(40.0, 20.0) == pytest.approx(27.2, abs=0.05)
    assert critical_half_angle(30.0, 19.0) == pytest.approx(30.5, abs=1.0)


def test_wedge_has_no_plane_flow_limit_from_the_field():
    with pytest.raises(NoMassFlowLimit, match="plane-flow"):
        critical_half_angle(40.0, 20.0, "wedge")
    assert existence_limit(40.0, 20.0, "wedge") is None


def test_velocity_limit_matches_dense_profile():
    v = velocity_limit(50.0, 20.0, "wedge")
    assert solve_radial_field(50.0, 20.0, v + 0.05, "wedge").velocity_zero_angle is not None
    assert solve_radial_field(50.0, 20.0, v - 0.05, "wedge").velocity_zero_angle is None


def test_arnold_mclean_known_value():
    """Closed form by hand at φ = 40°, φ_w = 20°: 90 − ½ acos(0.27786) − ½(20 + 32.139) = 26.993°."""
    assert arnold_mclean_half_angle(40.0, 20.0) == pytest.approx(26.993, abs=1e-3)


@settings(max_examples=20, deadline=None)
@given(phi=st.floats(30, 65), f1=st.floats(0.05, 0.4), df=st.floats(0.05, 0.3))
def test_property_rougher_wall_lowers_the_limit(phi, f1, df):
    lo = critical_half_angle(phi, f1 * phi)
    hi = critical_half_angle(phi, (f1 + df) * phi)
    assert hi < lo


@settings(max_examples=12, deadline=None)
@given(phi=st.floats(25, 32), frac=st.floats(0.0, 0.9))
def test_property_limit_agrees_with_the_solver_in_the_edge_limited_regime(phi, frac):
    """For 25° ≤ φ ≲ 28° the limit is set by fields that touch the stress characteristic; it is quoted to ±0.1°
    there (README), and the solver must agree: a field 0.1° below it, none 0.1° above it."""
    phi_w = frac * phi
    try:
        limit = critical_half_angle(phi, phi_w)
    except (NoRadialField, NoMassFlowLimit):
        return
    solve_radial_field(phi, phi_w, limit - 0.1, "cone")
    with pytest.raises(NoRadialField):
        solve_radial_field(phi, phi_w, limit + 0.1, "cone")


@settings(max_examples=10, deadline=None)
@given(phi=st.floats(20, 25), frac=st.floats(0.0, 0.9), offset=st.floats(-3, 3))
def test_property_below_25_degrees_an_answer_and_never_a_crash(phi, frac, offset):
    """Below φ = 25° fields grazing the characteristic come and go near the limit (README): the limit and the
    solver still answer with a number or a HopperError, never a crash or a NaN."""
    phi_w = frac * phi
    try:
        limit = critical_half_angle(phi, phi_w)
    except (NoRadialField, NoMassFlowLimit):
        return
    assert math.isfinite(limit) and 0 < limit < 90
    try:
        f = solve_radial_field(phi, phi_w, min(max(limit + offset, 0.5), 89.5), "cone")
    except NoRadialField as exc:
        assert "no radial stress field" in str(exc)
    else:
        assert math.isfinite(f.wall_normal) and f.wall_normal > 0
        # the wall condition is met, or the result says it is met only loosely (fields grazing the characteristic)
        assert f.info.wall_friction_residual < 1e-8 or "ill-conditioned" in f.info.message


def test_step_down_bracket_reports_the_residual_it_saw_and_counts_as_a_field(monkeypatch):
    """Low-φ wedges start the shooting above the root (G(β_w) ≥ 0), so `explore` brackets while stepping down. It
    used to report sup = 0.0 there, which the limit search read as "no field": φ = 20°, φ_w = 16° was answered
    "no radial stress field at any half-angle" although the solver finds fields from 1° to 60°."""
    seen = []
    explore = shooting.explore

    def spy(G, p):
        found = explore(G, p)
        seen.append((found, G.last))
        return found

    monkeypatch.setattr(limits, "explore", spy)
    limits.existence_limit.cache_clear()
    try:
        assert existence_limit(20.0, 16.0, "wedge") is None  # a field up to 89.9°
    finally:
        limits.existence_limit.cache_clear()
    stepped_down = [f for f, _ in seen if f.bracket is not None and f.bracket[0] < f.bracket[1] and f.below < 0]
    assert stepped_down and all(f.sup > 0.0 for f in stepped_down)
    for theta_w in (1.0, 10.0, 60.0, 89.0):
        field = solve_radial_field(20.0, 16.0, theta_w, "wedge")
        assert abs(field.wall_shear / field.wall_normal - math.tan(math.radians(16.0))) < 1e-9


def test_max_wall_residual_is_a_residual_of_a_real_shot():
    p = Problem(math.radians(20.0), math.radians(16.0), math.radians(10.0), 0, 1e-10)
    G = Shooter(p)
    found = shooting.explore(G, p)
    assert found.bracket is not None and found.sup > 0.0
    assert found.sup == pytest.approx(G(found.bracket[1]), abs=1e-14)
    assert found.below == pytest.approx(G(found.bracket[0]), abs=1e-14) and found.below < 0.0
    assert limits.max_wall_residual(p) == pytest.approx(found.sup, abs=1e-14)


def test_velocity_limit_refuses_a_wall_state_beyond_the_pole():
    """ψ_w = 90° + β_w ≥ 135°: f vanishes at the wall at every half-angle (φ = 70°, φ_w = 60°: ψ_w = 153.6°); the
    old search answered 0.01° as if it were a limit."""
    with pytest.raises(NoMassFlowLimit, match="every half-angle"):
        velocity_limit(70.0, 60.0, "wedge")


def test_velocity_limit_is_not_made_up_from_a_failed_solve(monkeypatch):
    """A half-angle inside the existence limit without a converged field, nor one within 0.25° below it, is a
    failure of the search, not "the velocity vanishes there"."""
    def fail(*args, **kwargs):
        raise NoRadialField("forced failure")

    monkeypatch.setattr(limits, "field_psi_max", fail)
    with pytest.raises(SolverFailure, match="velocity limit could not be located.*within 0.25° below"):
        velocity_limit(50.0, 20.0, "wedge")


def _first_vanishing(phi, phi_w, angles):
    """Brute force: the first of `angles` (deg, rising) with a converged cone field whose ψ_max reaches 135°, or
    None; half-angles without a field are skipped."""
    for theta_w in angles:
        try:
            if limits.field_psi_max(phi, phi_w, float(theta_w), "cone", 1e-9) >= 135.0:
                return float(theta_w)
        except NoRadialField:
            continue
    return None


#: cones whose field is missing at the velocity search's first probe, 0.01° below the existence limit: the old search
#: raised SolverFailure there (9 of the 210 cones of φ = 20–30° (0.5° steps) × φ_w = 0–0.9 φ (0.1 φ steps), measured
#: 2026-12-21), these four with one of each φ; and the glass beads, φ = 25°, φ_w = 15°, where fields come and go in
#: the last 0.07° below the existence limit 46.47°
HOLE_CASES = [(24.0, 7.2), (24.5, 0.0), (24.5, 14.7), (25.0, 22.5)]


@pytest.mark.parametrize("phi, phi_w", HOLE_CASES + [(25.0, 15.0)])
def test_velocity_limit_where_fields_come_and_go_agrees_with_a_brute_force_scan(phi, phi_w):
    """The answer is the first half-angle whose converged field's ψ_max reaches 135° on a 0.001° scan around it
    (±tol = 0.005°), and a 0.25° scan from 0.5° up to 0.01° below the existence limit finds it within a step."""
    top = existence_limit(phi, phi_w) - 0.01
    if (phi, phi_w) in HOLE_CASES:
        with pytest.raises(NoRadialField):
            limits.field_psi_max(phi, phi_w, top, "cone", 1e-9)
    v = velocity_limit(phi, phi_w)
    coarse = _first_vanishing(phi, phi_w, [*np.arange(0.5, top, 0.25), top])
    assert coarse - 0.25 <= v <= coarse
    assert _first_vanishing(phi, phi_w, v + np.arange(-20, 21) * 1e-3) == pytest.approx(v, abs=0.005)


def _no_field_between(monkeypatch, lo, hi):
    """No converged field at half-angles in (lo, hi) (deg), as where fields come and go; the real one elsewhere."""
    solve = limits.field_psi_max

    def with_hole(phi, phi_w, half_angle, geometry, rtol):
        if lo < half_angle < hi:
            raise NoRadialField("a hole")
        return solve(phi, phi_w, half_angle, geometry, rtol)

    monkeypatch.setattr(limits, "field_psi_max", with_hole)


@pytest.mark.parametrize("hole, expect", [(0.1, "upper end"), (0.3, "failure")])
def test_velocity_limit_decides_a_probe_in_a_hole_on_the_nearest_field_below(monkeypatch, hole, expect):
    """No field over a band of half-angles around the velocity limit v (φ = 50°, φ_w = 20°, wedge): narrower than
    0.25°, the answer is the smallest half-angle with a field whose profile vanishes, the band's upper end (±tol);
    wider, no field within 0.25° below a probe in it, SolverFailure."""
    v = velocity_limit(50.0, 20.0, "wedge")
    band = (v - hole / 2, v + hole / 2)
    _no_field_between(monkeypatch, *band)
    if expect == "upper end":
        assert velocity_limit(50.0, 20.0, "wedge") == pytest.approx(band[1], abs=0.005)
    else:
        with pytest.raises(SolverFailure, match="within 0.25° below"):
            velocity_limit(50.0, 20.0, "wedge")


def test_velocity_limit_with_no_field_at_its_top_probe_decides_below_it(monkeypatch):
    """φ = 40°, φ_w = 20° (cone): f stays positive up to the existence limit (None); with the field missing at the
    top probe (0.01° below the limit) and 0.1° under it, the field below says the same, not SolverFailure."""
    top = existence_limit(40.0, 20.0) - 0.01
    assert velocity_limit(40.0, 20.0) is None
    _no_field_between(monkeypatch, top - 0.1, 90.0)
    assert velocity_limit(40.0, 20.0) is None


@pytest.mark.parametrize("tol", [0.0, 1e-5, 2.0, math.nan])
def test_velocity_limit_refuses_a_tolerance_it_cannot_reach(tol):
    with pytest.raises(InvalidInput, match="tol"):
        velocity_limit(50.0, 20.0, "wedge", tol=tol)


def test_a_negative_arnold_mclean_value_is_no_limit():
    """θ_AM ≤ 0 (φ = 40°, φ_w = 39°: −5.56°) where no half-angle has a radial field: NoMassFlowLimit with the value,
    never a negative limit; a positive θ_AM is passed on as it is."""
    from hopper.errors import NoMassFlowLimit, NoRadialField
    from hopper.stress.limits import arnold_mclean_half_angle, arnold_mclean_limit, existence_limit

    assert arnold_mclean_half_angle(40.0, 39.0) < 0.0
    with pytest.raises(NoMassFlowLimit, match="-5.56°"):
        arnold_mclean_limit(40.0, 39.0)
    with pytest.raises(NoRadialField):
        existence_limit(40.0, 39.0)
    assert arnold_mclean_limit(40.0, 20.0) == arnold_mclean_half_angle(40.0, 20.0)


# ---------------------------------------------------------------------------------------------- bounded work
class _Counter:
    """kernels.integrate that sums the right-hand-side evaluations it reports."""

    def __init__(self, integrate):
        self.integrate, self.evaluations = integrate, 0

    def __call__(self, *args):
        out = self.integrate(*args)
        self.evaluations += out[5]
        return out


def test_a_limit_takes_at_most_its_evaluation_budget(monkeypatch):
    """The bisection counts every evaluation of its shots: with the budget at exactly what the limit needs it is
    found, with one fewer it stops with SolverFailure instead of running on (φ = 27°: the descent search declines
    there and the bisection answers, test_edge_limited_cone_keeps_the_first_loss_of_the_bisection)."""
    counter = _Counter(limits.kernels.integrate)
    monkeypatch.setattr(limits.kernels, "integrate", counter)
    limits.existence_limit.cache_clear()
    try:
        expected = limits.bisection_limit(27.0, 5.0)
        needed = counter.evaluations
        monkeypatch.setattr(limits, "MAX_LIMIT_EVALUATIONS", needed)
        assert limits.bisection_limit(27.0, 5.0) == expected
        monkeypatch.setattr(limits, "MAX_LIMIT_EVALUATIONS", needed - 1)
        with pytest.raises(SolverFailure, match="evaluations of the field equations"):
            limits.bisection_limit(27.0, 5.0)
    finally:
        limits.existence_limit.cache_clear()


#: a small grid over the regime where the descent search decides the limit (φ ≥ 30°), up to rough walls
DESCENT_CASES = [(phi, frac * phi) for phi in (30.0, 40.0, 50.0, 60.0) for frac in (0.0, 0.3, 0.6)] + [(35.0, 34.0)]


@pytest.mark.parametrize("phi, phi_w", DESCENT_CASES)
def test_descent_limit_agrees_with_the_bisection_on_existence(phi, phi_w):
    """Two independent searches for the same limit: the maximum of θ_down over the axis states, and the bisection
    on θ_w on whether a field exists (bracket 1e-3°, so they agree to its half-width and the descent's error)."""
    fast = limits.descent_limit(math.radians(phi), math.radians(phi_w), limits._start_angle(phi, phi_w, "cone"), 1e-9)
    assert fast is not None
    assert math.degrees(fast) == pytest.approx(limits.bisection_limit(phi, phi_w), abs=1e-3)


def test_the_descent_search_starts_brent_at_its_best_sample(monkeypatch):
    """Brent's maximisation of θ_down starts at the bracket's best sample, already integrated, instead of a fresh
    golden-section point: the same limits (to 1e-5°; θ_down is flat at its maximum) on DESCENT_CASES and the table's
    corners, with fewer integrations than the search started from the golden-section point."""
    cases = DESCENT_CASES + [(59.0, 29.0), (30.0, 29.0), (45.0, 0.0)]
    count = [0]
    real_descent, real_minimize = limits.kernels.descent, limits.brent.minimize

    def counted(*args):
        count[0] += 1
        return real_descent(*args)

    def golden_start(f, a, b, xatol, start):  # the search as it was: Brent from its own first point
        return real_minimize(f, a, b, xatol=xatol)

    monkeypatch.setattr(limits.kernels, "descent", counted)

    def limits_and_count():
        count[0] = 0
        found = [limits.descent_limit(math.radians(phi), math.radians(phi_w),
                                      limits._start_angle(phi, phi_w, "cone"), 1e-9) for phi, phi_w in cases]
        return found, count[0]

    warm, warm_count = limits_and_count()
    monkeypatch.setattr(limits.brent, "minimize", golden_start)
    cold, cold_count = limits_and_count()
    assert None not in warm and None not in cold
    assert [math.degrees(t) for t in warm] == pytest.approx([math.degrees(t) for t in cold], abs=1e-5)
    assert warm_count < cold_count


@pytest.mark.parametrize("phi, phi_w", [(30.0, 10.0), (40.0, 20.0), (60.0, 30.0), (35.0, 34.0)])
def test_descent_limit_is_the_fold_a_field_just_below_none_just_above(phi, phi_w):
    """At the limit the two roots of the wall condition merge: the shooting finds a field 0.001° below the returned
    limit (the root of G = 0) and none 0.001° above it (max_x G < 0)."""
    limits.existence_limit.cache_clear()
    limit = existence_limit(phi, phi_w)
    phi_r, phi_w_r = math.radians(phi), math.radians(phi_w)
    assert limits.field_exists(Problem(phi_r, phi_w_r, math.radians(limit - 1e-3), 1, 1e-9))
    assert not limits.field_exists(Problem(phi_r, phi_w_r, math.radians(limit + 1e-3), 1, 1e-9))


def test_descent_angle_is_where_the_shot_meets_the_wall_condition():
    """A trajectory depends on its axis slope a alone: shooting with that a to θ_w = θ_down(a) meets ψ(θ_w) = ψ_w
    (to the integration tolerance), and θ_down lies before the wall of any larger half-angle's shot with G < 0."""
    phi, phi_w, theta_ref, x = math.radians(40.0), math.radians(20.0), math.radians(27.0), 8.0
    p = Problem(phi, phi_w, theta_ref, 1, 1e-10)
    status, theta_down, psi_max, _ = descent.descent(p.theta0, math.radians(89.9), *p.start(x), p.S, 1, p.psi_w,
                                                     1e-10, 1e-16)
    assert status == descent.DESCENDED and psi_max > p.psi_w
    a = x / theta_ref
    G = Shooter(Problem(phi, phi_w, theta_down, 1, 1e-10))
    assert abs(G(a * theta_down)) < 1e-8
    beyond = theta_down + math.radians(0.05)
    assert Shooter(Problem(phi, phi_w, beyond, 1, 1e-10))(a * beyond) < 0.0


def test_cone_limit_above_30_degrees_needs_no_bisection(monkeypatch):
    """For φ ≥ 30° the descent search decides the limit: no existence test (each a full shooting solve) is run."""
    def no_bisection(problem):
        raise AssertionError("the limit bisected on the existence of a field")

    monkeypatch.setattr(limits, "field_exists", no_bisection)
    limits.existence_limit.cache_clear()
    try:
        assert existence_limit(40.0, 20.0) == pytest.approx(27.15, abs=0.01)
    finally:
        limits.existence_limit.cache_clear()


def test_the_degenerate_approach_of_the_wall_to_the_material_is_stopped(monkeypatch):
    """φ_w = φ − 1e-5° at φ = 30°, where the limit falls towards 0° and each bisection shot near it costs up to 4e6
    evaluations (over 130 s in all, before the budget): the bisection is stopped by the budget (here a small one, to
    keep the test fast), as SolverFailure naming φ_w's distance to φ, and NoRadialField messages that ask for the
    limit still say no field. The descent search answers it directly (the next test)."""
    monkeypatch.setattr(limits, "MAX_LIMIT_EVALUATIONS", 200_000)
    limits.existence_limit.cache_clear()
    try:
        with pytest.raises(SolverFailure, match="1e-05° below φ"):
            limits.bisection_limit(30.0, 29.99999)
        assert "no radial stress field" in limits.no_field_reason(30.0, 29.99999, 10.0, "cone")
    finally:
        limits.existence_limit.cache_clear()


def test_the_degenerate_approach_is_answered_by_the_descent_search_next_to_arnold_mclean():
    """φ_w = φ − 1e-5° at φ = 30°: θ_AM → 0 as φ_w → φ, and the descent search (13–18 integrations, no bisection,
    whose shots there cost up to 4e6 evaluations each) finds the limit just above it, as it lies just above θ_AM at
    every φ ≥ 30° (test_cone_limit_lies_just_above_arnold_mclean)."""
    limits.existence_limit.cache_clear()
    limit = limits.descent_limit(math.radians(30.0), math.radians(29.99999),
                                 limits._start_angle(30.0, 29.99999, "cone"), 1e-9)
    am = arnold_mclean_half_angle(30.0, 29.99999)
    assert limit is not None and am - 1e-3 <= math.degrees(limit) < 0.1


@pytest.mark.parametrize("phi, phi_w", [(27.0, 5.0), (25.0, 10.0)])
def test_edge_limited_cone_keeps_the_first_loss_of_the_bisection(phi, phi_w):
    """Below φ ≈ 29° trajectories of the descent search run into the stress characteristic, where the largest
    θ_down need not be the first loss of the field: the search declines and the bisection answers."""
    assert limits.descent_limit(math.radians(phi), math.radians(phi_w), limits._start_angle(phi, phi_w, "cone"),
                                1e-9) is None
    limits.existence_limit.cache_clear()
    assert existence_limit(phi, phi_w) == limits.bisection_limit(phi, phi_w)
