r"""The `mcjs` discharge model: the cross-section-averaged radial stress field with inertia (closed form).

Model: docs/reference.md §9 (after Brennen & Pearce 1978, wedges, and Nguyen, Brennen & Sabersky 1979,
cones, whose exact equations are not available: docs/reference.md §2.6 [N]). Conventions docs/reference.md §1: apex origin, θ from
the upward vertical, wall at θ_w, m = 1 cone, m = 0 wedge, compressive-positive stresses, g_r = −g cos θ.

Derivation [D] (done for this module; each step is checked by tests/flow/test_mcjs.py)
--------------------------------------------------------------------------------------

1. *Momentum with inertia.* With compressive-positive stress the radial momentum equation is the static one of
   docs/reference.md §2.2 plus −ρ_b a_r on the right:

       ∂σ_rr/∂r + (1/r)∂σ_rθ/∂θ + (σ_rr − σ_θθ)/r + m(σ_rr − σ_φφ + σ_rθ cot θ)/r = −ρ_b g cos θ − ρ_b u_r ∂u_r/∂r.

2. *Acceleration.* u_r = −U f(θ)(r_e/r)^(m+1) gives ∂u_r/∂r = (m+1)U f r_e^(m+1)/r^(m+2), so

       −u_r ∂u_r/∂r = (m+1) U² f² r_e^(2m+2) / r^(2m+3)          (the flow speeds up towards the apex).

   For the cone this is the 2V²r_0⁴/r⁵ of the hour-glass ray equation (docs/reference.md §4.3).

3. *Stress shape.* σ_ij = P(r) F_ij(θ) with F_ij = σ_ij/(ρ_b g r) of the static radial field (RadialField.stress).

4. *Average.* Multiply by sin^m θ and integrate over [0, θ_w]. Since (F_rθ' + m F_rθ cot θ) sin^m θ = (F_rθ sin^m θ)'
   and F_rθ(0) = 0 (symmetry), that term integrates to the wall shear F_rθ(θ_w) sin^m θ_w. The result is

       a P' + b P/r = −ρ_b g c + (m+1) ρ_b U² e r_e^(2m+2) / r^(2m+3),                                        (*)

       a = ∫ F_rr sin^m θ dθ,     b = F_rθ(θ_w) sin^m θ_w + ∫ [F_rr − F_θθ + m(F_rr − F_φφ)] sin^m θ dθ,
       c = ∫ cos θ sin^m θ dθ (= sin θ_w, or sin²θ_w/2),     e = ∫ f² sin^m θ dθ.

5. *Static consistency.* For U = 0, P = ρ_b g r satisfies (*) iff a + b + c = 0. This is the sin^m-weighted integral
   of the static r-equation, so it holds for the exact field; numerically it measures the solver and quadrature
   error (`static_residual`).

6. *Solution.* (*) is linear, first order: P = α ρ_b g r + β r^−(2m+2) + C r^(−b/a), with

       α = c / (−(a + b))                 (= 1 for the static field),
       β = (m+1) ρ_b U² e r_e^(2m+2) / (b − (2m+2) a).

   The homogeneous exponent −b/a = 1 + c/a exceeds 1 for the static field, so C r^(−b/a) grows faster than r; the
   tall-hopper assumption 4 excludes it (C = 0), which is why the rate does not depend on the fill height.
   (Should −(a+b) ≤ 0 for some supplied shapes, no such exclusion exists and `NoTallHopperSolution` is raised.)

7. *Exit condition.* P(r_e) = 0 gives α g r_e = −(m+1)U² e / (b − (2m+2)a), i.e.

       Λ ≡ U² / (g r_e) = α ((2m+2) a − b) / ((m+1) e)  =  ((2m+3) a + c) / ((m+1) e)   for the static field,

   and P(r) = α ρ_b g r_e (x − x^−(2m+2)), x = r/r_e (positive for r > r_e, zero at the exit).

8. *Rate.* With r_e = D/(2 sin θ_w) and q = ∫ f sin^m θ dθ (docs/reference.md §9.1 assumption 5; hopper.flow.exit):

       V/√(g D) = 2^m q / sin^(m+1) θ_w · √(Λ / (2 sin θ_w)).

   Mass rate W = ρ_b A_o V: ∝ ρ_b √g D^(5/2) for cones, ∝ ρ_b √g B^(3/2) per metre for wedges.

*Hour-glass limit.* With Davidson & Nedderman's shapes (f ≡ 1, F_rr ≡ 1, F_θθ = F_φφ = K, F_rθ ≡ 0) for a cone,
a = e = 1 − cos θ_w, b = −2(K−1)a, c = sin²θ_w/2, so Λ = (K+1)/(2K−3) · (1 + cos θ_w)/2 → (K+1)/(2K−3) as θ_w → 0:
the hour-glass centre-line speed. (For a wedge the same steps give (K+1)/(K−2).)

*Where it applies.* It needs the static radial field (none beyond the mass-flow limit: NoRadialField) and a
velocity profile that stays positive up to the wall: where ψ reaches 135° inside the hopper the isotropy relation
gives f = 0 there, a stagnant layer against the wall, which contradicts the sliding wall condition the field was
solved with; `coefficients_from_field` then raises NotApplicable. For φ = 25°, φ_w = 15° (cone) that happens
between 44.0° and the mass-flow limit 46.5°.

*Numerics.* The integrals over θ use 64-point Gauss–Legendre quadrature. `coefficients_from_field` gets s and ψ at
the nodes by integrating the field's ODEs node to node with the compiled DOP853 integrator from the converged axis
state, and ln f by integrating the Legendre series of tan 2ψ through the same nodes (spectral); it falls back to
the field's dense output (`coefficients_from_dense_field`) when either step does not converge. The two agree to
1e-9 (tests) and a + b + c vanishes to ~1e-15 on the fast path.

What the model leaves out is listed in docs/reference.md §9.4.
"""
import functools
import math
from dataclasses import asdict, dataclass

import numpy as np
from numpy.polynomial import Chebyshev

from hopper.errors import HopperError, NotApplicable
from hopper.flow.exit import dimensionless_from_centre_speed
from hopper.stress.equations import VELOCITY_POLE_DEG

QUADRATURE_NODES = 64
"""Gauss–Legendre nodes on [0, θ_w]; the shapes are smooth, so 64 nodes put the quadrature error far below the
radial solver's tolerance (checked by the static-consistency test)."""

CHEBYSHEV_DEGREES = (32, 64, 128, 256, 512)
"""Degrees tried for the Chebyshev interpolant of tan 2ψ in `isotropy_velocity`; near ψ = 135° it steepens."""

VELOCITY_TOLERANCE = 1e-10
"""Convergence test of `isotropy_velocity`: change of ∫ tan 2ψ dθ between two degrees (rad)."""

"""Tolerances of the node-to-node integration in `_tabulate` (tighter than the field's default rtol = 1e-10)."""

LEGENDRE_TAIL = 4
"""Number of highest Legendre coefficients of tan 2ψ that must be negligible for the spectral ln f to be used."""

_CHECK_POINTS = np.linspace(0.0, 1.0, 17)


class NoTallHopperSolution(HopperError):
    """The averaged equation's homogeneous solution does not grow faster than r, so assumption 4 cannot remove it."""


@dataclass(frozen=True)
class AveragedCoefficients:
    """Coefficients of the averaged radial momentum equation (*) of the module docstring (dimensionless).

    a, b, c, e as defined there; q = ∫ f sin^m θ dθ is the flux integral; m = 1 cone, 0 wedge; theta_w in rad.
    """

    m: int
    theta_w: float
    a: float
    b: float
    c: float
    e: float
    q: float

    def to_dict(self) -> dict:
        """Plain dict of the coefficients."""
        return asdict(self)


@functools.lru_cache(maxsize=8)
def _legendre(nodes: int) -> tuple[np.ndarray, np.ndarray]:
    return np.polynomial.legendre.leggauss(nodes)


def gauss_nodes(theta_w: float, nodes: int = QUADRATURE_NODES) -> tuple[np.ndarray, np.ndarray]:
    """Gauss–Legendre nodes and weights on [0, θ_w] (rad)."""
    x, w = _legendre(nodes)
    return 0.5 * theta_w * (x + 1.0), 0.5 * theta_w * w


def average(m: int, theta_w: float, f_rr, f_tt, f_pp, f_rt_wall: float, f,
            nodes: int = QUADRATURE_NODES) -> AveragedCoefficients:
    """Average the radial momentum equation over the cross-section (step 4) from shapes sampled at
    `gauss_nodes(theta_w, nodes)`.

    f_rr, f_tt, f_pp (ignored for wedges), f: arrays at those nodes (or constants) of F_rr, F_θθ, F_φφ and the
    velocity profile f/f(0); f_rt_wall = F_rθ(θ_w) (negative for material sliding towards the apex, docs/reference.md §2.3).
    """
    t, w = gauss_nodes(theta_w, nodes)
    weight = w * np.sin(t) ** m
    ones = np.ones_like(t)
    f_rr = np.asarray(f_rr, dtype=float) * ones
    difference = f_rr - np.asarray(f_tt, dtype=float) * ones
    if m == 1:
        difference = difference + f_rr - np.asarray(f_pp, dtype=float) * ones
    velocity = np.asarray(f, dtype=float) * ones
    return AveragedCoefficients(
        m=m,
        theta_w=theta_w,
        a=float(weight @ f_rr),
        b=float(f_rt_wall * np.sin(theta_w) ** m + weight @ difference),
        c=float(np.sin(theta_w) if m == 0 else 0.5 * np.sin(theta_w) ** 2),
        e=float(weight @ velocity**2),
        q=float(weight @ velocity),
    )


def _check_velocity_positive(field) -> None:
    if field.psi_max >= VELOCITY_POLE_DEG:
        raise NotApplicable(
            f"mcjs does not apply: the radial velocity profile vanishes inside the hopper (ψ reaches 135°, "
            f"docs/reference.md §2.5), so the material next to the wall is stagnant, not in mass flow "
            f"(φ = {field.phi:g}°, φ_w = {field.phi_w:g}°, half-angle {field.half_angle:g}°)")


def isotropy_velocity(field):
    """f(θ)/f(0) = exp(−(2+m) ∫₀^θ tan 2ψ dθ') (docs/reference.md §2.5) from the field's dense ψ, as a callable of θ (rad).

    Spectral quadrature: tan 2ψ is interpolated at Chebyshev points on [0, θ_w] and integrated exactly, the degree
    doubled until ∫ tan 2ψ changes by less than VELOCITY_TOLERANCE; if it never does (ψ just short of 135°) the
    field's own ODE profile `RadialField.velocity` is returned. Raises NotApplicable where ψ reaches 135° inside
    the hopper (module docstring, "Where it applies").
    """
    _check_velocity_positive(field)
    integral = None
    for degree in CHEBYSHEV_DEGREES:
        slope = Chebyshev.interpolate(lambda t: np.tan(2.0 * field.psi(t)), degree, domain=[0.0, field.theta_w])
        previous, integral = integral, slope.integ(lbnd=0.0)
        if previous is not None and np.max(np.abs((integral - previous)(_CHECK_POINTS * field.theta_w))) < VELOCITY_TOLERANCE:
            return lambda t: np.exp(-(2 + field.m) * integral(np.asarray(t, dtype=float)))
    return field.velocity


def coefficients_from_dense_field(field, nodes: int = QUADRATURE_NODES) -> AveragedCoefficients:
    """Averaged coefficients from the field's public dense solution (RadialField.stress) and `isotropy_velocity`.

    The reference path; `coefficients_from_field` gives the same numbers about ten times faster."""
    t, _ = gauss_nodes(field.theta_w, nodes)
    sigma = field.stress(np.append(t, field.theta_w))
    return average(
        field.m, field.theta_w,
        sigma["sigma_rr"][:-1], sigma["sigma_tt"][:-1], sigma["sigma_pp"][:-1] if field.m == 1 else 0.0,
        float(sigma["sigma_rt"][-1]),
        isotropy_velocity(field)(t), nodes,
    )


@functools.lru_cache(maxsize=8)
def _legendre_integration(nodes: int) -> tuple[np.ndarray, np.ndarray]:
    """Matrices taking samples g at the Gauss nodes on [−1, 1] to (Legendre coefficients of g, ∫_{−1}^{x_i} g dx).

    The projection c_k = (2k+1)/2 Σ_i w_i P_k(x_i) g_i is exact for polynomials of degree < nodes."""
    x, w = _legendre(nodes)
    vander = np.polynomial.legendre.legvander(x, nodes - 1)
    project = (np.arange(nodes) + 0.5)[:, None] * vander.T * w[None, :]
    integrate = np.polynomial.legendre.legvander(x, nodes) @ np.polynomial.legendre.legint(np.eye(nodes), lbnd=-1)
    return project, integrate @ project


def _log_velocity(tan_2psi: np.ndarray, m: int, theta_w: float) -> np.ndarray | None:
    """ln f at the Gauss nodes from tan 2ψ there (spectral integration); None if the Legendre series of tan 2ψ has
    not converged (its last LEGENDRE_TAIL coefficients above VELOCITY_TOLERANCE)."""
    project, integrate = _legendre_integration(tan_2psi.size)
    if np.max(np.abs(project[-LEGENDRE_TAIL:] @ tan_2psi)) * theta_w > VELOCITY_TOLERANCE:
        return None
    return -(2 + m) * 0.5 * theta_w * (integrate @ tan_2psi)


def coefficients_from_field(field, nodes: int = QUADRATURE_NODES) -> AveragedCoefficients:
    """Averaged coefficients of a static RadialField (hopper.stress.radial): stress shapes and isotropy velocity.

    Fast path: s, ψ at the Gauss nodes by `RadialField.tabulate`, the stress shapes from docs/reference.md §2.1 (as
    RadialField.stress writes them), ln f by spectral integration of tan 2ψ over the same nodes. Falls back to
    `coefficients_from_dense_field` when the spectral series does not converge. Raises NotApplicable where ψ reaches
    135°.
    """
    _check_velocity_positive(field)
    t, _ = gauss_nodes(field.theta_w, nodes)
    s, psi, _ = field.tabulate(np.append(t, field.theta_w))
    log_f = _log_velocity(np.tan(2.0 * psi[:-1]), field.m, field.theta_w)
    if log_f is None:
        return coefficients_from_dense_field(field, nodes)
    S = math.sin(math.radians(field.phi))
    cos_2psi = np.cos(2.0 * psi)
    return average(
        field.m, field.theta_w,
        s[:-1] * (1 + S * cos_2psi[:-1]), s[:-1] * (1 - S * cos_2psi[:-1]), s[:-1] * (1 + S),
        float(s[-1] * S * math.sin(2.0 * psi[-1])), np.exp(log_f), nodes,
    )


def static_residual(coefficients: AveragedCoefficients) -> float:
    """(a + b + c)/c: zero when P = ρ_b g r solves the averaged equation with U = 0 (step 5)."""
    k = coefficients
    return (k.a + k.b + k.c) / k.c


def gravity_amplitude(coefficients: AveragedCoefficients) -> float:
    """α = c/(−(a+b)) of step 6 (1 for the static field); raises NoTallHopperSolution if −(a+b) ≤ 0."""
    k = coefficients
    if not -(k.a + k.b) > 0.0:
        raise NoTallHopperSolution(
            f"averaged equation: homogeneous exponent -b/a = {-k.b / k.a:.4g} does not exceed 1, so the fill height "
            "cannot be dropped (assumption 4)"
        )
    return k.c / -(k.a + k.b)


def speed_number(coefficients: AveragedCoefficients) -> float:
    """Λ = U²/(g r_e) = α((2m+2)a − b)/((m+1)e), step 7 (U: centre-line speed on the exit surface)."""
    k = coefficients
    return gravity_amplitude(k) * ((2 * k.m + 2) * k.a - k.b) / ((k.m + 1) * k.e)


def pressure(coefficients: AveragedCoefficients, x: np.ndarray) -> np.ndarray:
    """P/(ρ_b g r_e) = α (x − x^−(2m+2)) at x = r/r_e ≥ 1: the stress magnitude with inertia (step 7)."""
    x = np.asarray(x, dtype=float)
    return gravity_amplitude(coefficients) * (x - x ** -(2 * coefficients.m + 2))


def dimensionless_discharge(coefficients: AveragedCoefficients) -> float:
    """V/√(g D) (cone) or V/√(g B) (wedge) of step 8."""
    k = coefficients
    return dimensionless_from_centre_speed(k.m, k.theta_w, speed_number(k), k.q)
