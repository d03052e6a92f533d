"""Mass-flow limits: the largest conical half-angle with a radial stress field, and Arnold–McLean's fit.

Cone (Jenike 1964, Bull. 123; docs/reference.md §3.1 [R] that this is his criterion): the mass-flow limit is
the largest half-angle θ_c for which the radial stress field exists. With the wall residual
G(x; θ_w) = ψ(θ_w; x) − ψ_w of `hopper.stress.shooting`, a field exists iff max_x G(x; θ_w) ≥ 0, so

    θ_c solves  H(θ_w) = max_x G(x; θ_w) = 0,

at which the two roots of G merge (a fold). A trajectory depends on its axis slope a alone, not on θ_w
(hopper.stress.descent), so the fold is also the largest angle θ_down(a) at which any trajectory comes back down to
ψ_w: θ_c = max_a θ_down(a), one integration per a and a one-dimensional Brent maximisation (`descent_limit`). Where a
trajectory of the search is cut by the stress characteristic (φ ≲ 29°: fields that graze it come and go above the
first loss) that maximum need not be the first loss, and θ_c is found as before, by bisection on θ_w on the sign of
H (bracketed by an upward scan from the Arnold–McLean value), each H by a short geometric scan in x and a bounded
Brent maximisation (`bisection_limit`).

Wedge: the radial field of plane flow exists up to large half-angles (docs/reference.md §3.3), so its
existence gives no plane-flow limit (`plane_flow_limit` says so); Jenike's plane-flow boundary is read from his
charts in `hopper.stress.jenike_chart`.
"""
from __future__ import annotations

import functools
import math

from hopper.defaults import GEOMETRY_M
from hopper.errors import NoMassFlowLimit, NoRadialField, SolverFailure
from hopper.stress import brent, kernels, outcomes
from hopper.stress.equations import VELOCITY_POLE_DEG, wall_beta
from hopper.stress.shooting import PLATEAU_X, Problem, Shooter, explore, find_root, make_problem, problem_checked
from hopper.validation import friction_pair, geometry as check_geometry, in_open_range

#: the mass-flow limit is located to this accuracy in θ_w (rad, the width of the final bisection bracket)
_THETA_TOL = math.radians(1e-3)
#: the most evaluations of the field equations' right-hand side one mass-flow limit may take: about 2 s of CPU at the
#: 70–110 ns each measured on the 2-core development machine (2026-12-20). Measured there: the limits of φ = 15–70°
#: with φ_w from 0 to φ − 0.001° took at most 1.14e7 (φ = 22.5°, φ_w = 22.499°, 1.2 s); at φ = 30° with φ_w = φ −
#: 0.01° 9.3e6, with φ_w = φ − 0.001° 6.8e7 (5.7 s) and more as φ_w → φ: the limit falls towards 0° and the shots
#: near it graze the stress characteristic, up to 4.2e6 evaluations each (φ_w = φ − 1e-5°, 0.35 s)
MAX_LIMIT_EVALUATIONS = 20_000_000


class _Budget:
    """The integrator of one limit's shots (hopper.stress.kernels.integrate) counting their right-hand-side
    evaluations: past MAX_LIMIT_EVALUATIONS it stops the search with SolverFailure, so that a limit takes at most
    that many and one shot more."""

    def __init__(self, phi: float, phi_w: float):
        self.phi, self.phi_w, self.used = phi, phi_w, 0

    def integrate(self, *args):
        out = kernels.integrate(*args)
        self.used += out[5]
        if self.used > MAX_LIMIT_EVALUATIONS:
            raise SolverFailure(
                f"the mass-flow limit (φ = {self.phi:.10g}°, φ_w = {self.phi_w:.10g}°) was not located within "
                f"{MAX_LIMIT_EVALUATIONS:.0e} evaluations of the field equations (a few seconds): φ_w is "
                f"{self.phi - self.phi_w:.3g}° below φ, and as φ_w approaches φ the fields near the limit graze the "
                "stress characteristic and cost ever more to integrate")
        return out


def arnold_mclean_half_angle(phi: float, phi_w: float) -> float:
    """Arnold & McLean's (1976) closed form for Jenike's conical mass-flow boundary (deg in, deg out).

    θ_c = 90° − ½ arccos[(1 − sin φ)/(2 sin φ)] − β,  β = ½ [φ_w + arcsin(sin φ_w / sin φ)]

    Source: Leung et al. (2019), J. Pharm. Sci. 108, 464–475, Eqs. 5–6, as coded in
    Tornado128/hoppers_performance_checking/MassFlow_or_FunnelFlow.py (docs/reference.md §3.1 [C]; the
    attribution to Arnold & McLean is [R]). Needs (1 − sin φ)/(2 sin φ) ≤ 1, i.e. φ ≥ 19.47°.
    May be negative: then the formula predicts no mass flow at any half-angle.
    """
    phi, phi_w = friction_pair(phi, phi_w)
    S = math.sin(math.radians(phi))
    ratio = (1.0 - S) / (2.0 * S)
    if ratio > 1.0:
        bound = math.degrees(math.asin(1.0 / 3.0))
        raise NoRadialField(f"the Arnold–McLean formula needs sin φ ≥ 1/3 (φ ≥ {bound:.6g}°), got φ = {phi:.6g}°")
    beta = 0.5 * (math.radians(phi_w) + math.asin(math.sin(math.radians(phi_w)) / S))
    return math.degrees(0.5 * math.pi - 0.5 * math.acos(ratio) - beta)


def arnold_mclean_limit(phi: float, phi_w: float) -> float:
    """Arnold & McLean's closed form (`arnold_mclean_half_angle`, deg) as a mass-flow limit: only where it is a
    half-angle, θ_AM > 0. A value ≤ 0 says that no cone is inside the formula's mass-flow region, which is no limit:
    NoMassFlowLimit gives the value and says so (the radial field then exists at no half-angle either,
    tests/stress/test_limits.py); NoRadialField below φ = 19.47°, where the formula has no value."""
    value = arnold_mclean_half_angle(phi, phi_w)
    if value <= 0.0:
        raise NoMassFlowLimit(f"Arnold–McLean's closed form gives θ_AM = {value:.2f}° ≤ 0 (φ = {phi:g}°, "
                              f"φ_w = {phi_w:g}°): no half-angle is inside it, so it gives no mass-flow limit")
    return value


def max_wall_residual(problem: Problem, integrate=kernels.integrate) -> float:
    """The largest wall residual G = ψ(θ_w; x) − ψ_w (rad) seen over the shots that reach the wall: ≥ 0 if and only
    if a radial field exists (the sign convention of hopper.stress.radial.Exploration); −inf if no shot reaches it.

    Next to the edge x* a sign change counts only if the solver converges there, exactly as in
    `solve_radial_field`; where it does not, the value is the largest reliable residual, G at the bracket's lower
    end (< 0). `integrate` integrates the shots (hopper.stress.kernels.integrate, or a _Budget's)."""
    G = Shooter(problem, integrate)
    found = explore(G, problem)
    if found.bracket is None or not found.near_edge:
        return found.sup
    root, found = find_root(G, problem, found)
    return found.sup if root is not None else found.below


def field_exists(problem: Problem, integrate=kernels.integrate) -> bool:
    """True if the radial field of `problem` exists (max_wall_residual ≥ 0)."""
    return max_wall_residual(problem, integrate) >= 0.0


def existence_limit(phi: float, phi_w: float, geometry: str = "cone", rtol: float = 1e-9) -> float | None:
    """The largest half-angle (deg) with a radial stress field, to better than 0.001°, or None if the
    field exists up to 89.9°. Raises NoRadialField when no half-angle has one (walls too rough).

    For a cone the maximum of θ_down over the axis states (`descent_limit`), where every trajectory of that search
    comes down cleanly; otherwise, and for a wedge, the bisection on whether a field exists (`bisection_limit`).
    Cached: `critical-angle`, `velocity_limit` and every NoRadialField message ask for it.
    SolverFailure past MAX_LIMIT_EVALUATIONS in the bisection (φ_w within about 0.001° of φ near φ = 30°)."""
    phi, phi_w = friction_pair(phi, phi_w)  # floats, so that the cache takes numpy scalars and numeric text alike
    return _existence_limit(phi, phi_w, check_geometry(geometry), in_open_range("rtol", rtol, 1e-15, 1e-2))


@functools.lru_cache(maxsize=1024)
def _existence_limit(phi: float, phi_w: float, geometry: str, rtol: float) -> float | None:
    """existence_limit, cached on every argument (so that a call that leaves rtol out finds the one that gave it)."""
    m = make_problem(phi, phi_w, 10.0, geometry, rtol).m  # validates the inputs once
    if m == 1:
        limit = descent_limit(math.radians(phi), math.radians(phi_w), _start_angle(phi, phi_w, geometry), rtol)
        if limit is not None:
            return math.degrees(limit)
    return bisection_limit(phi, phi_w, geometry, rtol)


def bisection_limit(phi: float, phi_w: float, geometry: str = "cone", rtol: float = 1e-9) -> float | None:
    """`existence_limit` by bisection on whether a field exists (inputs validated by the caller).

    The limit is bracketed by `_bracket_limit` and located by bisection, so it depends only on the sign of the wall
    residual, never on its size (which is round-off noise next to the stress characteristic), and it is the first
    loss of the field above the Arnold–McLean value where fields come and go."""
    m = GEOMETRY_M[geometry]
    phi_r, phi_w_r = math.radians(phi), math.radians(phi_w)
    budget = _Budget(phi, phi_w)

    def exists(theta_w: float) -> bool:
        return field_exists(Problem(phi_r, phi_w_r, theta_w, m, rtol), budget.integrate)

    bracket = _bracket_limit(exists, phi, phi_w, geometry)
    if bracket is None:
        return None
    lo, hi = bracket
    while hi - lo > _THETA_TOL:
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if exists(mid) else (lo, mid)
    return math.degrees(0.5 * (lo + hi))


existence_limit.cache_clear = _existence_limit.cache_clear  # its cache is _existence_limit's


class _Unvouched(Exception):
    """A trajectory of the descent search did not come down cleanly: its maximum need not be the first loss."""


#: the descent search's first shots, x = a θ_ref = 2, 8 and 32 (over φ = 25–60° the fold lies at x ≈ 2.6–16, and
#: further out only where θ_down(x) is flat), widened by this factor until the largest θ_down is bracketed
_DESCENT_X0, _DESCENT_RATIO = 8.0, 4.0
#: the lowest x the widening may reach before the search gives up (the fold lies far above it)
_DESCENT_X_LOW = 2.0 ** -8
#: Brent's tolerance on ln x: θ_down is flat at its maximum, so an error δ in ln x costs O(δ²) in θ
_DESCENT_LN_XTOL = 1e-3
#: integrate the descents to this angle (rad): still above ψ_w there means a field up to 89.9°, left to the bisection
_DESCENT_TOP = math.radians(89.9)


def descent_limit(phi: float, phi_w: float, theta_ref: float, rtol: float) -> float | None:
    """θ_c = max over x of θ_down(x) for a cone (rad; inputs in rad), or None where the search cannot vouch for it.

    x = a θ_ref is the axis slope scaled by a reference half-angle θ_ref (rad) near the limit, so that x is of
    order one; θ_down(x) is where the trajectory with that axis state comes back down to ψ_w
    (hopper.stress.descent). Bracketed on a geometric grid in x (`_bracket_descent`), then maximised by Brent's
    method in ln x. None (use `bisection_limit`) if a trajectory of the search, or the s(0) → 0 one at the plateau,
    is cut by the characteristic, stays above ψ_w up to 89.9°, or none reaches ψ_w. A trajectory that turns down
    below ψ_w has no field at any half-angle and counts as θ_down = 0.
    """
    p = Problem(phi, phi_w, theta_ref, 1, rtol)
    atol = 1e-6 * rtol * min(1.0, theta_ref)  # as in every shot of hopper.stress.radial

    def theta_down(ln_x: float) -> float:
        s0, psi0 = p.start(math.exp(ln_x))
        status, theta, _, _ = kernels.descent(p.theta0, _DESCENT_TOP, s0, psi0, p.S, 1, p.psi_w, rtol, atol)
        if status == outcomes.BELOW:  # no field on this trajectory at any half-angle
            return 0.0
        if status != outcomes.DESCENDED:
            raise _Unvouched
        return theta

    try:
        samples = _bracket_descent(theta_down)
        if samples[-1][0] < math.log(PLATEAU_X):
            theta_down(math.log(PLATEAU_X))  # the s(0) → 0 end of the family must come down cleanly too
        i = max(range(len(samples)), key=lambda k: samples[k][1])
        if i == len(samples) - 1:  # rising up to the plateau: the limit is the s(0) → 0 one
            return samples[i][1]
        _, minus_theta = brent.minimize(lambda u: -theta_down(u), samples[i - 1][0], samples[i + 1][0],
                                        xatol=_DESCENT_LN_XTOL, start=(samples[i][0], -samples[i][1]))
    except _Unvouched:
        return None
    return max(samples[i][1], -minus_theta)


def _bracket_descent(theta_down) -> list[tuple[float, float]]:
    """(ln x, θ_down) on a geometric grid around x = 8, widened until the largest θ_down is an interior sample or
    the grid reaches the plateau x = 1e4 (raises _Unvouched if it reaches x = 2^-8 instead)."""
    step = math.log(_DESCENT_RATIO)
    u0 = math.log(_DESCENT_X0)
    samples = [(u, theta_down(u)) for u in (u0 - step, u0, u0 + step)]
    while True:
        i = max(range(len(samples)), key=lambda k: samples[k][1])
        if i == 0:
            u = samples[0][0] - step
            if u < math.log(_DESCENT_X_LOW):
                raise _Unvouched
            samples.insert(0, (u, theta_down(u)))
        elif i == len(samples) - 1 and samples[-1][0] < math.log(PLATEAU_X):
            u = min(samples[-1][0] + step, math.log(PLATEAU_X))
            samples.append((u, theta_down(u)))
        else:
            return samples


def critical_half_angle(phi: float, phi_w: float, geometry: str = "cone", rtol: float = 1e-9) -> float:
    """Jenike's mass-flow limit (deg): for a cone, the largest half-angle with a radial stress field.

    Below φ ≈ 28° it is ill-conditioned and lies several degrees above Jenike's chart and Arnold–McLean (φ = 25°,
    φ_w = 20°: 37.9° against the chart's 29.4°; docs/reference.md §3.6): for a design, take
    hopper.stress.criteria.lowest_limit, the half-angle below which every criterion gives mass flow (what
    `hopper design` calls mass flow). phi, phi_w in degrees. For a wedge the radial field gives no plane-flow limit and
    NoMassFlowLimit says so (see `plane_flow_limit`); NoRadialField when no half-angle has a field.
    """
    phi, phi_w = friction_pair(phi, phi_w)
    if check_geometry(geometry) == "wedge":
        return plane_flow_limit(phi, phi_w)
    limit = existence_limit(phi, phi_w, geometry, rtol)
    if limit is None:
        raise NoMassFlowLimit(f"the conical radial field exists up to 89.9° (φ = {phi:g}°, φ_w = {phi_w:g}°)")
    return limit


#: the upward scan for the first half-angle without a field: holes narrower than this may be stepped over
_SCAN_STEP = math.radians(0.25)


def _start_angle(phi: float, phi_w: float, geometry: str) -> float:
    """Where the limit searches start (rad): the Arnold–McLean value within 0.5°–85° (30° where the formula does
    not apply), 60° for a wedge."""
    if geometry == "wedge":
        return math.radians(60.0)
    try:
        return math.radians(min(max(arnold_mclean_half_angle(phi, phi_w), 0.5), 85.0))
    except NoRadialField:
        return math.radians(30.0)


def _bracket_limit(exists, phi: float, phi_w: float, geometry: str) -> tuple[float, float] | None:
    """θ_w (rad) with a field, and the next scan point up without one (None: a field up to 89.9°).

    From `_start_angle` step down until a field exists, then scan up in steps of 0.25° to the first half-angle
    without one. For φ ≳ 28° H changes sign once; below, fields that graze the stress characteristic come and go
    above the first loss, and the first loss is the conservative answer.
    """
    top = math.radians(89.9)
    lo, width = _start_angle(phi, phi_w, geometry), math.radians(0.5)
    while not exists(lo):
        if lo <= math.radians(1e-3):
            raise NoRadialField(
                f"no radial stress field at any half-angle in a {geometry} (φ = {phi:g}°, φ_w = {phi_w:g}°): "
                "no axis state meets the wall friction condition")
        lo, width = max(lo - width, math.radians(1e-3)), 2 * width
    while lo < top:
        hi = min(lo + _SCAN_STEP, top)
        if not exists(hi):
            return lo, hi
        lo = hi
    return None


#: the velocity limit's search decides a half-angle without a converged field on the nearest one below it, on a grid of
#: tol/2, that has one, at most this far down (deg): the existence limit's own scan step, over which it may step over
#: holes too. Measured (2026-12-21, φ = 20–30° × φ_w = 0–0.9 φ in 0.5° × 0.1 φ steps, 0.1° scans of θ_w, then
#: 0.0025° ones over the last 1.5° where fields were missing): fields go missing only for φ ≤ 25°, within 1.8° of
#: the existence limit, in runs of at most 8 probes (0.02°)
VELOCITY_HOLE_SEARCH = math.degrees(_SCAN_STEP)


def wall_velocity_vanishes(phi: float, phi_w: float) -> str | None:
    """Why the radial velocity profile vanishes at the wall at every half-angle, ψ_w = 90° + β_w ≥ 135°
    (docs/reference.md §2.5; φ, φ_w in degrees), so that no half-angle gives mass flow by the velocity criterion; None
    where ψ_w < 135°. InvalidInput or RougherWall for angles friction_pair refuses."""
    phi, phi_w = friction_pair(phi, phi_w)
    psi_wall = 90.0 + math.degrees(wall_beta(math.radians(phi), math.radians(phi_w)))
    if psi_wall < VELOCITY_POLE_DEG:
        return None
    return (f"the radial velocity profile vanishes at the wall at every half-angle: ψ_w = 90° + β_w = {psi_wall:.2f}° "
            f"≥ {VELOCITY_POLE_DEG:g}° (φ = {phi:g}°, φ_w = {phi_w:g}°)")


def velocity_limit(phi: float, phi_w: float, geometry: str = "cone", tol: float = 0.005,
                   up_to: float | None = None) -> float | None:
    """The smallest half-angle (deg, to ±tol) at which the radial field's velocity profile f(θ) vanishes inside the
    hopper (ψ reaches 135°, docs/reference.md §2.5), or None if it does not below the existence limit (or below
    `up_to`, deg, where only a limit below that angle matters: the search then starts there).

    A diagnostic candidate for a flow-pattern boundary, not Jenike's criterion (docs/reference.md §3.3). Found by
    bisection on ψ_max ≥ 135° between a narrow hopper, where ψ stays below its wall value ψ_w, and 0.01° below the
    existence limit (`field_psi_max`, ψ_max: the largest ψ across the field). Raises NoMassFlowLimit if ψ_w ≥ 135° (f
    vanishes at the wall at every half-angle).

    Where fields come and go (φ ≤ 25°, within 1.8° of the existence limit: docs/models.md) a half-angle of the
    search without a converged field is decided on the nearest one below it, on the grid θ − k tol/2, that has one,
    at most VELOCITY_HOLE_SEARCH = 0.25° down. ψ_max grows with θ_w where fields exist (measured over φ = 20–30° in
    0.1° steps of θ_w: never falling by more than 2e-7°), so the answer is then the smallest half-angle with a converged field whose
    profile vanishes, to ±tol on that grid, and None says that f stays positive in the field at the nearest such
    half-angle at or below the existence limit − 0.01°. SolverFailure if no field exists within 0.25° below a
    probe, so that the search cannot decide there. tol in (1e-4°, 1°).
    """
    phi, phi_w = friction_pair(phi, phi_w)
    tol = in_open_range("tol", tol, 1e-4, 1.0, "°")
    stagnant = wall_velocity_vanishes(phi, phi_w)
    if stagnant is not None:
        raise NoMassFlowLimit(stagnant)
    top = existence_limit(phi, phi_w, geometry)
    hi = (top if top is not None else 89.9) - 0.01
    if up_to is not None:
        hi = min(hi, max(float(up_to), 1.0))
    step = 0.5 * tol
    probes = 1 + math.floor(VELOCITY_HOLE_SEARCH / step + 1e-9)

    def vanishes(theta_w: float) -> bool:
        """ψ_max ≥ 135° in the field at θ_w, or at the nearest half-angle below it with one."""
        for k in range(probes):
            try:
                return field_psi_max(phi, phi_w, theta_w - k * step, geometry, rtol=1e-9) >= VELOCITY_POLE_DEG
            except NoRadialField as exc:
                missing = exc
        raise SolverFailure(f"the velocity limit could not be located: no converged radial field at {theta_w:.3f}° "
                            f"nor within {VELOCITY_HOLE_SEARCH:g}° below it (probed every {step:g}°), inside the "
                            f"existence limit ({missing})")

    if not vanishes(hi):
        return None
    lo = 0.5
    if vanishes(lo):  # ψ_w < 135° makes this impossible for a narrow hopper; a field that says otherwise is wrong
        raise SolverFailure(f"the velocity profile vanishes already at {lo:g}° although ψ_w = {psi_wall:.2f}° < 135°")
    while hi - lo > tol:
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if vanishes(mid) else (mid, hi)
    return 0.5 * (lo + hi)


def field_psi_max(phi: float, phi_w: float, half_angle: float, geometry: str, rtol: float) -> float:
    """The largest ψ (deg) across the converged radial field at `half_angle` (deg), the RadialField.psi_max of
    hopper.stress.radial.solve_radial_field, from the converged shot alone; NoRadialField where there is no field.
    Its inputs are checked by the caller (velocity_limit: φ, φ_w and the geometry before its first probe, the
    half-angles its own, inside 0.5°–89.9°), so no probe checks them again."""
    p = problem_checked(phi, phi_w, half_angle, geometry, rtol)
    root, _ = find_root(Shooter(p), p)
    if root is None:
        raise NoRadialField(no_field_reason(phi, phi_w, half_angle, geometry))
    return math.degrees(root.state[-1])


def no_field_reason(phi: float, phi_w: float, half_angle: float, geometry: str) -> str:
    """The sentence NoRadialField carries (deg in): the mass-flow limit the half-angle exceeds, when there is one."""
    where = f"(φ = {phi:g}°, φ_w = {phi_w:g}°, {geometry})"
    try:
        limit = existence_limit(phi, phi_w, geometry)
    except NoRadialField as exc:
        return str(exc)
    except SolverFailure:  # the limit could not be located (MAX_LIMIT_EVALUATIONS): say no more than is known
        limit = None
    if limit is not None and half_angle > limit:
        return f"no radial stress field: half-angle {half_angle:g}° exceeds the mass-flow limit {limit:.2f}° {where}"
    return f"no radial stress field found for half-angle {half_angle:g}° {where}"


def plane_flow_limit(phi: float, phi_w: float) -> float:
    """Plane-flow (wedge) mass-flow limit: not derivable from the radial field's existence.

    Raises NoMassFlowLimit with the reason; see docs/reference.md §3.3 (plane flow).
    """
    phi, phi_w = friction_pair(phi, phi_w)
    raise NoMassFlowLimit(
        f"the wedge radial field gives no plane-flow mass-flow limit (φ = {phi:g}°, φ_w = {phi_w:g}°): "
        "it exists to large half-angles; Jenike's plane-flow boundary is read from his charts instead "
        "(hopper.stress.jenike_chart, `hopper critical-angle --geometry wedge`)")
