"""Discharge rates of cone and wedge hoppers: one entry point over the models `mcjs`, `hourglass`, `johanson`,
`beverloo`.

Public API (angles in degrees, lengths in metres, density kg/m³):

    dimensionless(model, geometry, phi, phi_w, half_angle, outlet=None, particle_diameter=None) -> float
        V/√(g D) (cone, D = outlet diameter) or V/√(g B) (wedge, B = slot width), V = volumetric flow / outlet area;
        raises NotApplicable (with the reason) where the model does not apply.
    discharge(model, ...) -> DischargeResult     the same plus mass and volumetric rates, never raising NotApplicable
                                                 (the result says `applies = False` and why).

Where each model applies:
* mcjs (hopper.flow.mcjs): needs the static radial stress field (none beyond the mass-flow limit) and a velocity
  profile that stays positive up to the wall (for φ = 25°, φ_w = 15° in a cone: up to 44.0°, the limit is 46.5°).
* johanson (hopper.flow.correlations): a mass-flow formula. Mass flow is judged by the existence of the radial
  field at this half-angle: for cones that is Jenike's boundary (docs/reference.md §3.1), for wedges it is only an upper
  bound, because the plane-flow criterion is not known (docs/reference.md §3.3 [N]).
* hourglass: smooth-wall theory; needs K = (1+sin φ)/(1−sin φ) > 3/2 (cone) or > 2 (wedge); ignores φ_w.
* beverloo: needs the particle diameter and an outlet wider than k d.

Size: with the particle diameter, `mcjs`, hour-glass and Johanson take the effective outlet D − k d (cone) or B − k d
(slot), k = 1.5 by default as for Beverloo (hopper.flow.size, docs/reference.md §4.8); every result says whether it
did (`size_term`) and with which k (`annulus_k`).
"""
import functools
import math
import time
from dataclasses import dataclass

from hopper import defaults, validation
from hopper.errors import InvalidInput, NoRadialField
from hopper.flow import MODELS, correlations, mcjs, size
from hopper.flow.correlations import NotApplicable
from hopper.flow.exit import rates

M_OF = defaults.GEOMETRY_M

SMALLEST_CHECKED_HALF_ANGLE = 10.0
"""The smallest half-angle (deg) at which hopper's discharge models have been compared with anything: the DEM sweeps
of the cross-check start there (docs/crosscheck.md, cone and wedge; DEM results, not experiments)."""


PLANE_MASS_FLOW_MODELS = ("mcjs", "johanson")
"""The models that assume mass flow in a wedge and answer beyond Jenike's plane-flow line, where the radial field
still exists (docs/reference.md §3.3)."""


def plane_flow_caveat(model: str, phi: float, phi_w: float, half_angle: float) -> str | None:
    """Why a wedge's mass-flow model (PLANE_MASS_FLOW_MODELS) may not describe this hopper: beyond Jenike's plane-flow
    line (funnel flow by his chart), within its error, or off the chart (hopper.stress.jenike_chart.plane_flow_check);
    None inside the line or for another model. Angles in degrees."""
    from hopper.stress.jenike_chart import plane_flow_check

    if model not in PLANE_MASS_FLOW_MODELS:
        return None
    try:
        notes = plane_flow_check(phi, phi_w, half_angle)
    except NoRadialField as exc:
        return (f"{model} assumes mass flow, but {exc} (one 3D slot material's DEM sweep found mass flow to 65°, "
                "docs/crosscheck.md)")
    return f"{model} assumes mass flow: {notes[0]}" if notes else None


def steep_wall_caveat(half_angle: float) -> str | None:
    """Why the rates of a hopper steeper than SMALLEST_CHECKED_HALF_ANGLE are extrapolations, else None.

    Every model's V/√(g D) grows without bound as θ_w → 0 [D]: the hour-glass as (1 − cos^(3/2) θ_w)/sin^(5/2) θ_w
    ≈ (3/4) θ_w^(−1/2), Johanson as (2(1+m) tan θ_w)^(−1/2), `mcjs` likewise (it follows the hour-glass's exit
    cap), Beverloo through Rose & Tanaka's factor (tan θ_w tan φ_d)^(−0.35); a real hopper's rate stays finite."""
    if half_angle >= SMALLEST_CHECKED_HALF_ANGLE:
        return None
    return (f"a half-angle of {half_angle:g}° is below {SMALLEST_CHECKED_HALF_ANGLE:g}°, the smallest at which these "
            "models were checked (DEM sweeps, docs/crosscheck.md): the rates are extrapolations, and every model's "
            "grows without bound as the half-angle goes to 0 (hour-glass, Johanson and mcjs as θ_w^-1/2, Beverloo "
            "with Rose–Tanaka as θ_w^-0.35), while a real hopper's stays finite")


def radial_field(phi: float, phi_w: float, half_angle: float, geometry: str):
    """The static radial stress field (hopper.stress.radial), its inputs checked, cached (radial_field_checked):
    tables and charts revisit the same inputs."""
    geometry, phi, phi_w, half_angle = check_inputs(geometry, phi, phi_w, half_angle)
    return radial_field_checked(phi, phi_w, half_angle, geometry)


@functools.lru_cache(maxsize=4096)
def radial_field_checked(phi: float, phi_w: float, half_angle: float, geometry: str):
    """`radial_field` of inputs already checked as `check_inputs` checks them (a design scene's), cached."""
    from hopper.stress.radial import solve_radial_field_checked  # imported late so closed forms stand alone

    return solve_radial_field_checked(phi, phi_w, half_angle, geometry=geometry)


radial_field.cache_clear = radial_field_checked.cache_clear  # its cache is radial_field_checked's


def _field_or_not_applicable(model: str, phi, phi_w, half_angle, geometry):
    try:
        return radial_field_checked(phi, phi_w, half_angle, geometry)
    except NoRadialField as exc:
        raise NotApplicable(f"{model} does not apply (not a mass-flow hopper): {exc}") from None


def passes(outlet: float | None, particle_diameter: float | None, k: float = correlations.BEVERLOO_K_SPHERES) -> None:
    """Raise NotApplicable, for every model, where the particles cannot pass the outlet: an outlet (m) not wider than
    Beverloo's empty annulus k d (hopper.flow.size.effective_fraction; k = 1.5 for spheres by default,
    docs/reference.md §4.1), where Beverloo predicts no flow and the size term leaves no effective outlet.
    Unchecked without the particle diameter."""
    if outlet is None or particle_diameter is None:
        return
    size.effective_fraction(outlet, particle_diameter, k)


def check_inputs(geometry: str, phi: float, phi_w: float, half_angle: float) -> tuple[str, float, float, float]:
    """Validate the common inputs once (degrees); returns them as (geometry, phi, phi_w, half_angle) floats."""
    geometry = validation.geometry(geometry)
    phi, phi_w = validation.friction_pair(phi, phi_w)
    half_angle = validation.half_angle(half_angle)
    return geometry, phi, phi_w, half_angle


def dimensionless(
    model: str,
    geometry: str,
    phi: float,
    phi_w: float,
    half_angle: float,
    outlet: float | None = None,
    particle_diameter: float | None = None,
    annulus_k: float = correlations.BEVERLOO_K_SPHERES,
) -> float:
    """Dimensionless discharge V/√(g D) of `model` (degrees in; V over the real outlet area). With the particle
    diameter (m) and the outlet (m), the continuum models take the size term (1 − k d/D)^(m + 3/2), k = annulus_k
    (hopper.flow.size; Beverloo has it in its formula). Raises NotApplicable or InvalidInput."""
    geometry, phi, phi_w, half_angle = check_inputs(geometry, phi, phi_w, half_angle)
    if outlet is not None:
        outlet = validation.length("outlet", outlet)
    elif particle_diameter is not None and model != "beverloo":
        raise InvalidInput("the size term (1 − k d/D) needs the outlet as well as the particle diameter: give "
                           "outlet (m)")
    return _dimensionless(_model(model), geometry, phi, phi_w, half_angle, outlet,
                          _particle_diameter(particle_diameter), size.annulus_k(annulus_k))


def _model(model: str) -> str:
    """`model` if it is one of MODELS, else InvalidInput."""
    if model not in MODELS:
        raise InvalidInput(f"model must be one of {', '.join(MODELS)}, got {model!r}")
    return model


def _particle_diameter(value: float | None) -> float | None:
    """The particle diameter (m) in hopper.validation.LENGTH_RANGE, or None if not given."""
    return None if value is None else validation.length("particle_diameter", value)


def _dimensionless(model: str, geometry: str, phi: float, phi_w: float, half_angle: float, outlet: float | None,
                   particle_diameter: float | None, annulus_k: float) -> float:
    """`dimensionless` of inputs already checked (as it and `discharge` check them)."""
    m, theta_w = M_OF[geometry], math.radians(half_angle)
    passes(outlet, particle_diameter, annulus_k)
    if model == "beverloo":
        if outlet is None:
            raise NotApplicable("beverloo needs the outlet size")
        return correlations.beverloo(m, theta_w, outlet, particle_diameter, annulus_k)
    scale = 1.0 if outlet is None or particle_diameter is None else size.size_factor(m, outlet, particle_diameter,
                                                                                     annulus_k)
    if model == "mcjs":
        field = _field_or_not_applicable(model, phi, phi_w, half_angle, geometry)
        return scale * mcjs.dimensionless_discharge(mcjs.coefficients_from_field(field))
    if model == "johanson":
        _field_or_not_applicable(model, phi, phi_w, half_angle, geometry)
        return scale * correlations.johanson(m, theta_w)
    return scale * correlations.hourglass(m, math.radians(phi), theta_w)


@dataclass(frozen=True)
class DischargeResult:
    """A discharge prediction. Rates are per metre of slot for wedges; None (and applies=False) where the model
    does not apply, with the reason."""

    model: str
    geometry: str
    phi_deg: float
    phi_w_deg: float
    half_angle_deg: float
    outlet_m: float
    density_kg_m3: float
    particle_diameter_m: float | None
    gravity_m_s2: float
    dimensionless_discharge: float | None
    mass_flow_rate_kg_s: float | None
    volumetric_flow_rate_m3_s: float | None
    reason: str | None
    seconds: float
    caveats: tuple[str, ...] = ()
    annulus_k: float = correlations.BEVERLOO_K_SPHERES

    @property
    def size_term(self) -> str:
        """Whether the rate has the size term D − k d, with which k (hopper.flow.size)."""
        return size.describe(self.particle_diameter_m, self.annulus_k, self.geometry)

    @property
    def applies(self) -> bool:
        """True when the model gave a number."""
        return self.dimensionless_discharge is not None

    def to_dict(self) -> dict:
        """JSON-ready dict under the JSON vocabulary (hopper.units; rates per metre of slot for wedges)."""
        return {
            "model": self.model,
            "geometry": self.geometry,
            "phi": self.phi_deg,
            "phi_w": self.phi_w_deg,
            "half_angle": self.half_angle_deg,
            "outlet": self.outlet_m,
            "density": self.density_kg_m3,
            "particle_diameter": self.particle_diameter_m,
            "annulus_k": self.annulus_k if self.particle_diameter_m is not None else None,
            "size_term": self.size_term,
            "gravity": self.gravity_m_s2,
            "dimensionless_discharge": self.dimensionless_discharge,
            "mass_flow_rate": self.mass_flow_rate_kg_s,
            "volumetric_flow_rate": self.volumetric_flow_rate_m3_s,
            "applies": self.applies,
            "reason": self.reason,
            "unverified": list(correlations.UNVERIFIED[self.model]),
            "caveats": list(self.caveats),
            "seconds": self.seconds,
        }


def discharge(
    model: str,
    *,
    geometry: str = "cone",
    phi: float,
    phi_w: float,
    half_angle: float,
    outlet: float,
    density: float = defaults.BULK_DENSITY,
    particle_diameter: float | None = None,
    g: float = defaults.GRAVITY,
    annulus_k: float = correlations.BEVERLOO_K_SPHERES,
) -> DischargeResult:
    """Predict the discharge of one model; rates from V/√(g D) by hopper.flow.exit.rates; the size term with k =
    annulus_k where the particle diameter is given (`dimensionless`). Every input is checked (InvalidInput), then
    handed to `discharge_checked`."""
    geometry, phi, phi_w, half_angle = check_inputs(geometry, phi, phi_w, half_angle)
    return discharge_checked(_model(model), geometry=geometry, phi=phi, phi_w=phi_w, half_angle=half_angle,
                             outlet=validation.length("outlet", outlet), density=validation.bulk_density(density),
                             particle_diameter=_particle_diameter(particle_diameter), g=validation.gravity(g),
                             annulus_k=size.annulus_k(annulus_k))


def discharge_checked(model: str, *, geometry: str, phi: float, phi_w: float, half_angle: float, outlet: float,
                      density: float, particle_diameter: float | None, g: float = defaults.GRAVITY,
                      annulus_k: float = correlations.BEVERLOO_K_SPHERES) -> DischargeResult:
    """`discharge` of inputs already checked as `discharge` checks them (a hopper.scene.DesignScene's values, read
    within the same ranges of hopper.validation): no check is repeated on the design's path."""
    start = time.perf_counter()
    try:
        value = _dimensionless(model, geometry, phi, phi_w, half_angle, outlet, particle_diameter, annulus_k)
        mass, volume = rates(M_OF[geometry], value, outlet, density, g)
        reason = None
    except NotApplicable as exc:
        value = mass = volume = None
        reason = str(exc)
    caveats = () if value is None else tuple(c for c in (
        steep_wall_caveat(half_angle),
        correlations.hourglass_limit_caveat(M_OF[geometry], math.radians(phi)) if model == "hourglass" else None,
        plane_flow_caveat(model, phi, phi_w, half_angle) if geometry == "wedge" else None,
    ) if c)
    return DischargeResult(
        model, geometry, phi, phi_w, half_angle, outlet, density, particle_diameter, g,
        value, mass, volume, reason, time.perf_counter() - start, caveats, annulus_k,
    )


def discharge_all(**kwargs) -> list[DischargeResult]:
    """One DischargeResult per model in MODELS (same keyword arguments as `discharge`)."""
    return [discharge(model, **kwargs) for model in MODELS]


def format_results(results: list[DischargeResult], errors: dict | None = None) -> str:
    """What `hopper discharge` prints: a small text table of DischargeResults (with each model's measured error where `errors` gives it); a model
    that does not apply shows its reason; the size term each used, once."""
    r0 = results[0]
    cone = r0.geometry == "cone"
    symbol = "V/√(g d_o)" if cone else "V/√(g B)"
    lines = [
        f"{r0.geometry}{'' if cone else ' (rates per metre of slot)'}, φ = {r0.phi_deg:g}°, φ_w = {r0.phi_w_deg:g}°, "
        f"half-angle = {r0.half_angle_deg:g}°, outlet = {r0.outlet_m:g} m, ρ_b = {r0.density_kg_m3:g} kg/m³, particle "
        "diameter = " + (f"{r0.particle_diameter_m:g} m" if r0.particle_diameter_m is not None else "not given"),
        f"{'model':<10} {symbol:>14} {'kg/s' if cone else 'kg/(s·m)':>12} {'m³/s' if cone else 'm²/s':>12}"
        + (f" {'error (RMS vs DEM)':>19}" if errors is not None else ""),
    ]
    reasons = {r.reason for r in results}
    if len(results) > 1 and not any(r.applies for r in results) and len(reasons) == 1:
        return "\n".join(lines + [str(reasons.pop())])
    for r in results:
        if r.applies:
            error = None if errors is None else errors.get(r.model)
            lines.append(f"{r.model:<10} {r.dimensionless_discharge:>14.4f} {r.mass_flow_rate_kg_s:>12.4g} "
                         f"{r.volumetric_flow_rate_m3_s:>12.4g}" + ("" if errors is None else
                                                                    f" {'no evidence':>19}" if error is None else
                                                                    f" {100 * error:>17.1f} %"))
        else:
            lines.append(f"{r.model:<10} {'—':>14}  {r.reason}")
    lines += [f"size term: {t}" for t in dict.fromkeys(r.size_term for r in results if r.model != "beverloo")]
    caveats = dict.fromkeys(c for r in results for c in r.caveats)  # each once, in order
    lines += [f"caveat: {c}" for c in caveats]
    return "\n".join(lines)
