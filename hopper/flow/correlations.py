"""Closed-form discharge models: hour-glass (Davidson & Nedderman), Johanson, Beverloo with Rose–Tanaka.

Every function returns the dimensionless discharge V/√(g D) (D = outlet diameter for a cone, m = 1, slot width
for a wedge, m = 0; V = volumetric flow over outlet area) and raises `NotApplicable` when the model does not apply.
Angles are radians here (the degree-taking edge is hopper.flow.discharge). Each literature constant carries its
source and its docs/reference.md tag; the [R] (recalled, unverified) ones are listed in UNVERIFIED.
"""
import math

from hopper.errors import NotApplicable
from hopper.flow.elliptic import sqrt_cos_integral
from hopper.flow.exit import dimensionless_from_centre_speed
from hopper.flow.size import size_factor

__all__ = ["NotApplicable"]  # re-exported: the models raise it

BEVERLOO_C_CIRCULAR = 0.58
"""Beverloo discharge coefficient for a circular orifice. [S] Mathews & Wu (2016), Powder Technol. 293, 3–14:
"C is rarely significantly different to 0.58 for a circular orifice" (docs/reference.md §4.1)."""

BEVERLOO_C_SLOT = 1.03
"""Beverloo coefficient for a long slot. [S] Fowler & Glastonbury as quoted by Mathews & Wu (2016) and used by Mathews
et al. (2013) Table 3 (docs/reference.md §4.1). The published value, close to but not the C_circ·4√2/π = 1.044 that
the circular 0.58 would give."""

BEVERLOO_K_SPHERES = 1.5
"""Beverloo empty-annulus coefficient k for spheres. [S] Mathews et al. (2013): "k=1.5 for spheres"; Mathews & Wu
(2016) give 1.0–1.5 for spheres (docs/reference.md §4.1). The value 1.4 often attributed to Beverloo (1961) is [R]."""

ROSE_TANAKA_EXPONENT = -0.35
"""Exponent of the Rose & Tanaka (1956) hopper factor F = (tan β tan φ_d)^-0.35. [S] via Mathews & Wu (2016) Eqs. 5–8
(docs/reference.md §4.2)."""

ROSE_TANAKA_STAGNANT_ANGLE_DEG = 45.0
"""Default φ_d (stagnant-zone boundary to the horizontal), degrees. [S] the case used by Mathews et al. (2013) Eq. 4,
whose factor (tan α)^-0.35 is φ_d = 45° (docs/reference.md §4.2). A material property: pass the measured one when known."""

UNVERIFIED = {
    "mcjs": ("the model is hopper's own cross-section-averaged form (docs/reference.md §9); Nguyen, Brennen & "
             "Sabersky's (1979) exact equations could not be read [N], so it is not their calculation",),
    "hourglass": ("Davidson & Nedderman's assumptions and the exit-cap prefactor (1 - cos^1.5 θ)/sin^2.5 θ are "
                  "recalled [R]; the formula itself is derived here [D] (docs/reference.md §4.3)",),
    "johanson": ("W = ρ_b A √(B g / (2(1+m) tan θ)) is recalled from Rhodes ch. 10 [R], not checked against Johanson "
                 "(1965) (docs/reference.md §4.4)",),
    "beverloo": ("k = 1.4 of the original paper is [R]; the [S] value 1.5 is used instead",
                 "applying the Rose–Tanaka factor to wedge (slot) hoppers follows Mathews et al. (2013), who used it "
                 "for one quasi-2D hopper [S]; its general validity for slots is not established",
                 "φ_d = 45° default for the Rose–Tanaka stagnant-zone angle is the case Mathews et al. (2013) used, "
                 "not a property of the material"),
}
"""Per model: what is recalled or not read from the source ([R], [N]); docs/models.md lists these and every result
carries its model's notes."""


def earth_pressure_ratio(phi: float) -> float:
    """K = (1 + sin φ)/(1 − sin φ), the passive ratio of the hour-glass theory (docs/reference.md §4.3, [R] assumption)."""
    s = math.sin(phi)
    return (1.0 + s) / (1.0 - s)


def hourglass_speed_number(m: int, phi: float) -> float:
    """Λ = U²/(g r_0 cos θ) of the hour-glass theory along one ray, r_1 → ∞ (docs/reference.md §4.3, derived [D]).

    Ray equation dσ/dr − (1+m)(K−1)σ/r = −ρ g cos θ + (m+1)ρ U² r_0^(2m+2)/r^(2m+3), σ(r_0) = 0, tall hopper:
    Λ = (K+1)/((m+1)K − (m+2)), i.e. (K+1)/(2K−3) for a cone and (K+1)/(K−2) for a wedge.
    """
    k = earth_pressure_ratio(phi)
    denominator = (m + 1) * k - (m + 2)
    if denominator <= 0.0:
        need = "K > 3/2 (phi > 11.5°)" if m == 1 else "K > 2 (phi > 19.5°)"
        raise NotApplicable(f"hour-glass theory needs {need} for a stress-free exit in a tall hopper; K = {k:.4g}")
    return (k + 1.0) / denominator


HOURGLASS_SENSITIVITY = 0.10
"""The relative change of the hour-glass rate over +1° of φ above which its result carries a caveat (a choice): 1° is
about the sweeps' calibration error of φ (±0.75°, docs/crosscheck.md). The caveat holds below φ = 15.8° (cone) and
23.7° (wedge), above the model's limits of 11.5° and 19.5°."""


def hourglass_limit_caveat(m: int, phi: float) -> str | None:
    """Why an hour-glass rate near its limit (m+1)K = m+2 is fragile, else None: its V ∝ √Λ with
    Λ = (K+1)/((m+1)K − (m+2)) (hourglass_speed_number) grows without bound as K falls to (m+2)/(m+1), so a φ
    (radians) a degree lower than measured can double the rate. Caveats a φ where +1° moves the rate by more than
    HOURGLASS_SENSITIVITY."""
    if phi + math.radians(1.0) >= math.pi / 2:  # within 1° of φ = 90°, far from the limit: K grows without bound
        return None
    lam = hourglass_speed_number(m, phi)
    change = 1.0 - math.sqrt(hourglass_speed_number(m, phi + math.radians(1.0)) / lam)
    if change <= HOURGLASS_SENSITIVITY:
        return None
    limit = math.degrees(math.asin(1.0 / (2 * m + 3)))  # K = (m+2)/(m+1) ⇔ sin φ = 1/(2m+3)
    return (f"the hour-glass rate is near the theory's limit φ = {limit:.1f}° ({'K = 3/2' if m == 1 else 'K = 2'}), "
            f"where it grows without bound: 1° more of φ lowers it by {100 * change:.0f} %, so it rests on φ more "
            "than on the hopper")


def hourglass(m: int, phi: float, theta_w: float) -> float:
    """Hour-glass V/√(g D) (Davidson & Nedderman 1973): smooth walls, f ≡ 1, U² = g r_0 cos θ Λ on each ray.

    Over the exit cap the speed is U(θ) = √(g r_0 Λ cos θ), so J = ∫₀^θw √cos θ sin^m θ dθ
    (cone: (2/3)(1 − cos^(3/2) θ_w)); V/√(gD) = 2^m J/sin^(m+1) θ_w · √(Λ/(2 sin θ_w)) (hopper.flow.exit).
    Cone: W = (π/3) ρ D^(5/2) √g (1 − cos^(3/2) θ_w)/sin^(5/2) θ_w · √((K+1)/(2(2K−3))) (docs/reference.md §4.3 [D]).
    """
    lam = hourglass_speed_number(m, phi)
    if m == 1:
        shape = 2.0 / 3.0 * (1.0 - math.cos(theta_w) ** 1.5)
    else:  # J = ∫₀^θw √cos θ dθ = 2 E(θ_w/2 | 2), by Carlson's R_F and R_D (hopper.flow.elliptic)
        shape = sqrt_cos_integral(theta_w)
    return dimensionless_from_centre_speed(m, theta_w, lam, shape)


def johanson(m: int, theta_w: float) -> float:
    """Johanson (1965) mass-flow V/√(g D) = 1/√(2(1+m) tan θ_w)  ([R], docs/reference.md §4.4; from W = ρ_b A √(Bg/(2(1+m)tanθ)))."""
    return 1.0 / math.sqrt(2.0 * (1 + m) * math.tan(theta_w))


def rose_tanaka_factor(theta_w: float, stagnant_angle: float) -> float:
    """Rose & Tanaka (1956) hopper factor F = (tan β tan φ_d)^-0.35 for β < 90° − φ_d, else 1 (docs/reference.md §4.2 [S])."""
    if theta_w >= math.pi / 2.0 - stagnant_angle:
        return 1.0
    return (math.tan(theta_w) * math.tan(stagnant_angle)) ** ROSE_TANAKA_EXPONENT


def beverloo(
    m: int,
    theta_w: float,
    outlet: float,
    particle_diameter: float | None,
    k: float = BEVERLOO_K_SPHERES,
    stagnant_angle: float = math.radians(ROSE_TANAKA_STAGNANT_ANGLE_DEG),
) -> float:
    """Beverloo (1961) V/√(g D) with the Rose–Tanaka hopper factor (docs/reference.md §4.1–4.2).

    Cone: W = C ρ_b √g (D − k d)^(5/2) F  =>  V/√(gD) = (4C/π)(1 − k d/D)^(5/2) F,  C = 0.58.
    Wedge, long slot per metre: W = C_slot ρ_b √g (B − k d)^(3/2) F  =>  V/√(gB) = C_slot (1 − k d/B)^(3/2) F,
    C_slot = 1.03.
    """
    if particle_diameter is None:
        raise NotApplicable("beverloo needs the particle diameter (--particle-diameter)")
    size = size_factor(m, outlet, particle_diameter, k)  # (1 − k d/D)^(m + 3/2), hopper.flow.size
    factor = rose_tanaka_factor(theta_w, stagnant_angle)
    if m == 1:
        return 4.0 * BEVERLOO_C_CIRCULAR / math.pi * size * factor
    return BEVERLOO_C_SLOT * size * factor
