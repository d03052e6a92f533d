"""The Jenike–Shield radial stress field equations (docs/reference.md §2, all [D]).

Coordinates: origin at the hopper apex, θ from the upward vertical, wall at θ = θ_w; m = 1 for a cone
(spherical, axisymmetric), m = 0 for a wedge (plane polar). Stresses are compressive-positive and
scaled by ρ_b g r:

    σ_rr = σ (1 + S cos 2ψ),  σ_θθ = σ (1 − S cos 2ψ),  σ_rθ = σ S sin 2ψ,  σ_φφ = σ (1 + S)   (cone)
    σ = ρ_b g r s(θ),  S = sin φ  (φ: effective angle of internal friction)

with ψ the angle from e_r to the major principal stress. The hoop stress σ_φφ is the major principal
stress (Jenike's choice for converging flow, docs/reference.md §2.1 [R] attribution, [D] consistency on the
axis). Substituting into the two equilibrium equations (docs/reference.md §2.2, derived and re-checked here)
gives, with c = cos 2ψ, n = sin 2ψ, ' = d/dθ:

    s' S n       + 2 s S c ψ' = A,   A = −cos θ − s(1 + S c) − 2 s S c − m s S (c − 1 + n cot θ)
    s' (1 − S c) + 2 s S n ψ' = B,   B =  sin θ − 3 s S n − m s S (n − (c + 1) cot θ)

    s' = (A n − B c) / (S − c),   ψ' = (S n B − (1 − S c) A) / (2 s S (S − c))

The system is singular on the stress characteristic cos 2ψ = S, i.e. ψ = ψ_char = 3π/4 + φ/2.
c − 1 = −2 sin²ψ and c + 1 = 2 cos²ψ are evaluated in those forms to avoid cancellation near the axis.

Axis (θ = 0): ψ = π/2 and s' = 0 by symmetry. Near the axis ψ = π/2 + a θ + O(θ³) and regularity of
the cone's cot θ terms (a regular singular point) links s(0) to a (docs/reference.md §2.3 [D]):

    s(0) = 1 / ((3 + 2m) S − 1 + 2 (1 + m) S a)

which for the wedge is simply the ψ-equation evaluated on the axis. One shooting parameter remains.

Wall (θ = θ_w): material slides towards the apex, so the wall shear on the material points in +r,
σ_rθ < 0 and |σ_rθ|/σ_θθ = tan φ_w, which gives (docs/reference.md §2.3 [D]; it is Leung et al.'s β [C]):

    ψ_w = π/2 + β_w,   β_w = ½ [φ_w + arcsin(sin φ_w / sin φ)]
"""
import math

import numpy as np


def rhs(theta: float, s: float, psi: float, S: float, m: int) -> tuple[float, float]:
    """Right-hand side (s', ψ') of the radial stress field ODEs at angle θ (rad); see the module docstring. Plain
    Python, so that this module loads without numba: hopper.stress.dop853 compiles it (dop853.rhs)."""
    c = math.cos(2.0 * psi)
    n = math.sin(2.0 * psi)
    A = -math.cos(theta) - s * (1.0 + S * c) - 2.0 * s * S * c
    B = math.sin(theta) - 3.0 * s * S * n
    if m == 1:
        sin_psi = math.sin(psi)
        cos_psi = math.cos(psi)
        cot = math.cos(theta) / math.sin(theta)
        A -= s * S * (-2.0 * sin_psi * sin_psi + n * cot)
        B -= s * S * (n - 2.0 * cos_psi * cos_psi * cot)
    d = S - c
    return (A * n - B * c) / d, (S * n * B - (1.0 - S * c) * A) / (2.0 * s * S * d)


def rhs_array(theta: np.ndarray, s: np.ndarray, psi: np.ndarray, S: float, m: int) -> tuple[np.ndarray, np.ndarray]:
    """Vectorised numpy twin of `rhs` (used by the solve_bvp reference and by residual checks)."""
    c = np.cos(2.0 * psi)
    n = np.sin(2.0 * psi)
    A = -np.cos(theta) - s * (1.0 + S * c) - 2.0 * s * S * c
    B = np.sin(theta) - 3.0 * s * S * n
    if m == 1:
        cot = np.cos(theta) / np.sin(theta)
        A = A - s * S * (-2.0 * np.sin(psi) ** 2 + n * cot)
        B = B - s * S * (n - 2.0 * np.cos(psi) ** 2 * cot)
    d = S - c
    return (A * n - B * c) / d, (S * n * B - (1.0 - S * c) * A) / (2.0 * s * S * d)


def axis_stress(a: float, S: float, m: int) -> float:
    """s(0) for the axis slope a = ψ'(0) (rad/rad): 1 / ((3 + 2m) S − 1 + 2 (1 + m) S a); inf where that
    denominator is not positive (no physical axis state)."""
    denominator = (3 + 2 * m) * S - 1.0 + 2.0 * (1 + m) * S * a
    return 1.0 / denominator if denominator > 0.0 else math.inf


def axis_slope_min(S: float, m: int) -> float:
    """The axis slope a below which s(0) would be negative or infinite (rad/rad)."""
    return (1.0 - (3 + 2 * m) * S) / (2.0 * (1 + m) * S)


def wall_beta(phi: float, phi_w: float) -> float:
    """β_w = ½ [φ_w + arcsin(sin φ_w / sin φ)] (rad; inputs in rad): angle of σ1 from the wall normal."""
    return 0.5 * (phi_w + math.asin(math.sin(phi_w) / math.sin(phi)))


VELOCITY_POLE = 0.75 * math.pi
"""ψ = 135° (rad): tan 2ψ has its pole there, so the isotropy relation f'/f = −(2 + m) tan 2ψ (docs/reference.md §2.5)
makes the radial velocity profile f vanish where ψ reaches it."""
VELOCITY_POLE_DEG = 135.0
"""VELOCITY_POLE in degrees."""


def characteristic_psi(phi: float) -> float:
    """ψ on the stress characteristic, where cos 2ψ = sin φ and the ODEs are singular (rad)."""
    return 0.75 * math.pi + 0.5 * phi
