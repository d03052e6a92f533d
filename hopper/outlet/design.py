"""Jenike's outlet design: the critical point of a flow function against the flow factor, the minimum outlet that
does not arch in mass flow, and the rathole diameter of funnel flow (docs/reference.md §12).

Arching (mass flow) [S] construction of Schulze, *Powders and Bulk Solids*, Fig. 10.12; [C] tli2025/silo_design:
the major stress in the abutment of a stable arch is σ̄1 = σ1/ff. A material arches where its strength exceeds it,
σc(σ1) > σ1/ff; the critical point is where the flow function crosses the flow-factor line,

    σc(σ1,crit) = σ1,crit / ff,     σ_crit = σc(σ1,crit),     B_min = H(θ_w) σ_crit / (ρ_b g)

(B_min the outlet diameter of a cone, the slot width of a wedge; H the arching function of hopper.outlet.arching).
The numerator is the strength σ_crit, not σ1,crit. Schulze's "simple approximation" B = (1 + m) σ_crit/(ρ_b g) is the
same with H frozen at θ = 0 and up to 30 % smaller at steep angles; it is not used. Where the flow function crosses
the line more than once the crossing at the largest stress is taken (the largest outlet). With a wall friction angle
that varies with σ1 the flow factor is recomputed at each σ1 (a radial field per φ_w).

Ratholes (funnel flow, circular outlets) [C] Schulze as coded in tli2025/silo_design (pages/2_Design_Steps.py,
4_Results.py, "Schulze Eq. 10.11", "10.3.2.3"); the rathole function is Jenike's (Bull. 123, 1964) [R]:

    D_crit = G(φ) σc(σ1) / (ρ_b g),   G(φ) = −6.86712 + 0.58911 φ − 0.012966 φ² + 0.00011939 φ³  (φ in degrees)

G is the cubic fit to Jenike's rathole function coded in Tornado128/hoppers_performance_checking
(circumferential_stress.py, citing "Jenike Bulletin 123 p. 67") [C], which agrees within 0.07 with Schulze's
Fig. 10.19 (30°–70°, read to ±0.05) [D]. Jenike evaluates G at the static angle of internal friction; the effective
angle φ stands in for it here, as in tli2025 [C], and the result says so. The consolidation stress σ1 of the stagnant
material has two bounds in Schulze [C]: a lower one that does not depend on the fill, from the rathole flow factor
ff_p = max((1 + sin φ)/(4 sin φ) G(φ), 1.7) crossed with the flow function as above, and an upper one, Janssen's
vertical stress at the bottom of the bin (hopper.stress.janssen). The design value is the larger diameter.
"""
from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from hopper import defaults
from hopper.errors import HopperError, InvalidInput, NoRadialField
from hopper.outlet.arching import SOURCES as ARCHING_SOURCES
from hopper.outlet.arching import FlowFactor, arching_function, flow_factor_checked
from hopper.outlet.flowfunction import FlowFunction, WallFriction
from hopper.stress import brent
from hopper.stress.jenike_chart import plane_flow_check
from hopper.validation import FRICTION_ANGLE_RANGE, bulk_density, friction_pair, geometry as check_geometry, gravity
from hopper.validation import half_angle as check_half_angle, length

FLOW_PATTERNS = ("mass", "funnel")
RATHOLE_PHI_RANGE = (30.0, 70.0)
"""φ (deg) over which Jenike's rathole function G is drawn (Schulze, Fig. 10.19) and the cubic fit holds."""
RATHOLE_MIN_FLOW_FACTOR = 1.7
"""The smallest rathole flow factor ff_p Schulze uses ("10.3.2.3" as coded in tli2025/silo_design) [C]."""
_G = (-6.86712, 0.58911, -0.012966, 0.00011939)

SOURCES = {
    "critical_outlet": "B_min = H(θ) σ_crit/(ρ_b g) at the crossing σc(σ1) = σ1/ff: Schulze, Powders and Bulk Solids, "
                       "Fig. 10.12 [S], as coded in tli2025/silo_design [C]",
    "rathole": "D = G(φ) σc(σ1)/(ρ_b g): Jenike (1964) Bull. 123 [R]; G cubic fit citing Bull. 123 p. 67 in "
               "Tornado128/hoppers_performance_checking [C], checked against Schulze Fig. 10.19 [D]; σ1 bounds: "
               "Schulze Eq. 10.11 (ff_p) and Janssen at the bin's depth, as coded in tli2025/silo_design [C]",
}


def rathole_function(phi: float) -> float:
    """Jenike's rathole function G(φ) (dimensionless), φ in degrees within RATHOLE_PHI_RANGE (module docstring)."""
    lo, hi = RATHOLE_PHI_RANGE
    if not lo <= phi <= hi:
        raise InvalidInput(f"the rathole function G(φ) is drawn for {lo:g}° ≤ φ ≤ {hi:g}° (Schulze Fig. 10.19); "
                           f"φ = {phi:g}°")
    return sum(c * phi**k for k, c in enumerate(_G))


@dataclass(frozen=True)
class CriticalPoint:
    """Where a flow function crosses the line σ1/ff (stresses in kPa)."""

    consolidation_stress: float   #: σ1,crit
    strength: float               #: σ_crit = σc(σ1,crit)
    flow_factor: float            #: ff at σ1,crit (it varies with σ1 when φ_w does)
    phi_w: float | None           #: φ_w at σ1,crit (None when the flow factor does not depend on it)
    caveats: tuple[str, ...] = ()


class NoCriticalPoint(HopperError):
    """The flow function does not cross the flow-factor line where it is known; the message says which way."""


def critical_point(flow_function: FlowFunction, flow_factor_at: Callable[[float], float | None],
                   phi_w_at: Callable[[float], float | None] = lambda s: None,
                   upper: float | None = None) -> CriticalPoint:
    """The crossing σc(σ1) = σ1/ff(σ1) with the largest σ1 (module docstring); raises NoCriticalPoint where there is
    none: "free flowing" (the flow function stays below the line) or beyond the measured range (above it).

    flow_factor_at(σ1) is None where the flow factor is not defined (a φ_w that varies with σ1 and leaves no radial
    field at this half-angle): the search stops at the first such stress, and a crossing below it says so."""
    hi = flow_function.measured_range[1] if upper is None else upper
    if not math.isfinite(hi):
        raise InvalidInput("a constant flowability with a constant flow factor has no critical point to search for")

    def excess(s1: float) -> float:
        return flow_function.strength(s1) - s1 / flow_factor_at(s1)

    knots = sorted({*(p[0] for p in flow_function.points), hi})
    grid = np.unique(np.concatenate([np.linspace(a, b, 9) for a, b in zip([hi * 1e-6, *knots[:-1]], knots)]))
    grid = grid[grid <= hi]
    values: list[float] = []
    for s in grid:
        if flow_factor_at(float(s)) is None:
            break
        values.append(excess(float(s)))
    caveats = []
    if len(values) < len(grid):
        stop = float(grid[len(values)])
        beyond = (f"from σ1 = {stop:.4g} kPa on, φ_w = {phi_w_at(stop):.4g}° leaves no radial field at this "
                  "half-angle (no flow factor of mass flow)")
        if not values or values[-1] > 0.0:
            raise NoCriticalPoint(f"the flow function lies above the flow-factor line up to where the flow factor is "
                                  f"defined: {beyond}")
        caveats.append(f"the critical point lies below where the search stopped: {beyond}")
    elif values[-1] > 0.0:
        raise NoCriticalPoint(f"the flow function lies above the flow-factor line up to the last measured "
                              f"consolidation stress, σ1 = {hi:.4g} kPa: the critical point lies beyond the data "
                              "(measure the flow function at higher stresses)")
    crossings = [i for i in range(len(values) - 1) if values[i] > 0.0 >= values[i + 1]]
    if not crossings:
        raise NoCriticalPoint("free flowing: the flow function stays below the flow factor line (no arch is stable)")
    i = crossings[-1]
    s1 = brent.root(excess, float(grid[i]), float(grid[i + 1]), xtol=1e-12 * hi)
    if flow_function.extrapolated(s1):
        caveats.append(f"the critical point σ1 = {s1:.4g} kPa lies below the first measured point: on the line "
                       "through the first two points")
    return CriticalPoint(s1, flow_function.strength(s1), flow_factor_at(s1), phi_w_at(s1), tuple(caveats))


@dataclass(frozen=True)
class OutletDesign:
    """The outlet of one hopper for one material: arching (mass flow) or ratholes (funnel flow). Lengths in m,
    stresses in kPa; a quantity that is not defined is None with its reason."""

    geometry: str
    phi: float
    half_angle: float
    density: float
    flow_pattern: str
    wall_friction: WallFriction
    flow_function: FlowFunction
    flow_factor: float | None
    flow_factor_reason: str | None
    arching_function: float
    critical_point: CriticalPoint | None
    min_outlet: float | None
    min_outlet_reason: str | None
    rathole_diameter: float | None
    rathole_diameter_reason: str | None
    rathole_bounds: dict = field(default_factory=dict)
    caveats: tuple[str, ...] = ()

    @property
    def method(self) -> str:
        """The design's method in words: against arching (mass flow) or ratholes (funnel flow)."""
        return ("arching: critical point of the flow function and the flow-factor line, B_min = H σ_crit/(ρ_b g)"
                if self.flow_pattern == "mass" else
                "ratholes: D = G(φ) σc(σ1)/(ρ_b g), σ1 between Schulze's two bounds")

    def to_dict(self) -> dict:
        """The JSON vocabulary (hopper.units)."""
        cp = self.critical_point
        return {
            "model": "Jenike outlet design from the radial stress field", "geometry": self.geometry,
            "phi": self.phi, **self.wall_friction.to_dict(), "half_angle": self.half_angle, "density": self.density,
            "flow_pattern": self.flow_pattern, **self.flow_function.to_dict(),
            "flow_factor": self.flow_factor, "flow_factor_reason": self.flow_factor_reason,
            "arching_function": self.arching_function,
            "critical_stress": None if cp is None else cp.strength,
            "critical_consolidation_stress": None if cp is None else cp.consolidation_stress,
            "min_outlet": self.min_outlet, "min_outlet_reason": self.min_outlet_reason,
            "rathole_diameter": self.rathole_diameter, "rathole_diameter_reason": self.rathole_diameter_reason,
            **self.rathole_bounds, "caveats": list(self.caveats),
            "method": self.method,
            "sources": [ARCHING_SOURCES["flow_factor"], SOURCES["critical_outlet"], SOURCES["rathole"]],
        }


def outlet_design(phi: float, wall_friction: WallFriction | float, half_angle: float, geometry: str,
                  flow_function: FlowFunction, density: float = defaults.BULK_DENSITY, flow_pattern: str = "mass",
                  bin_width: float | None = None, bin_height: float | None = None,
                  g: float = defaults.GRAVITY) -> OutletDesign:
    """Size the outlet of a hopper (degrees, kPa, kg/m³, m): against arching in mass flow (the minimum outlet), or
    against ratholes in funnel flow (the rathole diameter; cones only, which need the bin's diameter and height:
    nothing stands in for them). See the module docstring.

    Raises NoRadialField when a mass-flow design is asked for beyond the mass-flow limit (the flow factor of mass flow
    is not defined there: the hopper discharges in funnel flow): a cone's radial-field limit, a wedge's Jenike
    plane-flow line (beyond its error, at the lowest stress's and the critical stress's φ_w, or beyond the line's
    corner); InvalidInput for bad input (g in m/s²).
    """
    geometry = check_geometry(geometry)
    wall = wall_friction if isinstance(wall_friction, WallFriction) else WallFriction(angle=wall_friction)
    phi = FRICTION_ANGLE_RANGE.check("phi", phi)
    for _, phi_w in wall.points or ((None, wall.angle),):
        friction_pair(phi, phi_w)
    half_angle = check_half_angle(half_angle)
    density = bulk_density(density)
    g = gravity(g, "g")
    if flow_pattern not in FLOW_PATTERNS:
        raise InvalidInput(f"flow_pattern must be one of {', '.join(FLOW_PATTERNS)}, got {flow_pattern!r}")
    return outlet_design_checked(phi, wall, half_angle, geometry, flow_function, density, flow_pattern, bin_width,
                                 bin_height, g)


def outlet_design_checked(phi: float, wall: WallFriction, half_angle: float, geometry: str,
                          flow_function: FlowFunction, density: float, flow_pattern: str = "mass",
                          bin_width: float | None = None, bin_height: float | None = None,
                          g: float = defaults.GRAVITY) -> OutletDesign:
    """`outlet_design` of inputs already checked as it checks them (a hopper.scene.DesignScene's: its WallFriction
    below φ at every point, read within the same ranges of hopper.validation); each φ_w's flow factor is solved
    without checking φ and φ_w again (hopper.outlet.arching.flow_factor_checked)."""
    H = arching_function(half_angle, geometry)
    common = dict(geometry=geometry, phi=phi, half_angle=half_angle, density=density, flow_pattern=flow_pattern,
                  wall_friction=wall, flow_function=flow_function, arching_function=H)
    if flow_pattern == "funnel":
        return _funnel_design(common, phi, geometry, flow_function, wall, density, bin_width, bin_height, g)

    factors: dict[float, FlowFactor | NoRadialField] = {}  # per φ_w visited: its flow factor, or why there is none

    def factor(phi_w: float) -> FlowFactor | NoRadialField:
        if phi_w not in factors:
            try:
                factors[phi_w] = flow_factor_checked(phi, phi_w, half_angle, geometry)
            except NoRadialField as exc:
                factors[phi_w] = exc
        return factors[phi_w]

    def ff_at(s1: float) -> float | None:
        found = factor(wall.at(s1))
        return None if isinstance(found, NoRadialField) else found.flow_factor

    def plane_flow(phi_w: float) -> tuple[str, ...]:
        """Jenike's plane-flow line at this φ_w: its caveats, or NoRadialField saying what it means for the design."""
        try:
            return plane_flow_check(phi, phi_w, half_angle)
        except NoRadialField as exc:
            raise NoRadialField(f"{exc}: the flow factor of mass flow does not apply (size its outlet against "
                                "ratholes: flow pattern funnel)") from None

    first = wall.points[0][0] if wall.points else 0.0
    plane = plane_flow(wall.at(first)) if geometry == "wedge" else ()
    if isinstance(factor(wall.at(first)), NoRadialField):
        raise NoRadialField(f"{factor(wall.at(first))}: the flow factor of mass flow is not defined there, the hopper "
                            "discharges in funnel flow (size its outlet against ratholes: flow pattern funnel)")
    try:
        if flow_function.flowability is not None and wall.angle is not None:
            raise NoCriticalPoint(_constant_verdict(flow_function.flowability, ff_at(first)))
        upper = max(p[0] for p in wall.points) if flow_function.flowability is not None else None
        cp = critical_point(flow_function, ff_at, wall.at if wall.points else (lambda s: None), upper)
    except NoCriticalPoint as exc:  # the flow factor and its caveats at the lowest stress, where arching is decided
        return OutletDesign(**common, flow_factor=ff_at(first), flow_factor_reason=None, critical_point=None,
                            min_outlet=None, min_outlet_reason=str(exc), rathole_diameter=None,
                            rathole_diameter_reason="mass flow: the whole contents move, no rathole forms",
                            caveats=(*factor(wall.at(first)).caveats, *plane))
    if geometry == "wedge" and wall.points:  # the line again at the φ_w the critical stress sees
        plane = plane_flow(wall.at(cp.consolidation_stress))
    caveats = [*factor(wall.at(cp.consolidation_stress)).caveats, *cp.caveats, *plane]  # those of the answer only
    if wall.points and wall.held(cp.consolidation_stress):
        caveats.append("φ_w is held at the nearest measured point at the critical stress")
    min_outlet = H * cp.strength * 1e3 / (density * g)
    return OutletDesign(**common, flow_factor=cp.flow_factor, flow_factor_reason=None, critical_point=cp,
                        min_outlet=min_outlet, min_outlet_reason=None, rathole_diameter=None,
                        rathole_diameter_reason="mass flow: the whole contents move, no rathole forms",
                        caveats=tuple(caveats))


def _constant_verdict(flowability: float, ff: float) -> str:
    """What a flow function through the origin (constant ff_c) says against a constant flow factor."""
    if flowability > ff:
        return (f"free flowing: the flow function stays below the flow factor line (ff_c = {flowability:g} > "
                f"ff = {ff:.4g} at every stress)")
    return (f"arches at every outlet size: a constant flowability ff_c = {flowability:g} ≤ ff = {ff:.4g} puts the "
            "flow function above the flow factor line at every stress (a flow function through the origin has no "
            "critical point); measure the flow function")


def _funnel_design(common: dict, phi: float, geometry: str, flow_function: FlowFunction, wall: WallFriction,
                   density: float, bin_width: float, bin_height: float, g: float) -> OutletDesign:
    """Rathole diameter of a funnel-flow cone between Schulze's two bounds of the consolidation stress."""
    funnel = dict(common, flow_factor=None, critical_point=None, min_outlet=None,
                  flow_factor_reason="funnel flow: the flow factor of mass flow is not defined",
                  min_outlet_reason="funnel flow: the rathole diameter governs the outlet (Schulze: a conical funnel-"
                                    "flow hopper's rathole diameter exceeds its arching outlet)")
    if geometry != "cone":
        return OutletDesign(**funnel, rathole_diameter=None,
                            rathole_diameter_reason="ratholes form over circular outlets; for a slot Jenike and "
                                                    "Schulze check doming instead, which hopper does not compute")
    try:
        G = rathole_function(phi)
    except InvalidInput as exc:
        return OutletDesign(**funnel, rathole_diameter=None, rathole_diameter_reason=str(exc))
    from hopper.stress.janssen import JanssenBin, jaky_lateral_ratio

    if bin_width is None or bin_height is None:
        raise InvalidInput("the funnel-flow (rathole) design needs the bin's diameter and height (bin_width, "
                           "bin_height): Schulze's upper bound takes Janssen's stress at the bottom of the bin")
    bin_width, bin_height = length("bin_width", bin_width), length("bin_height", bin_height)
    bounds, caveats, reasons = {}, ["G(φ) at the effective angle φ, standing in for Jenike's static angle"], []
    ff_p = max((1.0 + math.sin(math.radians(phi))) / (4.0 * math.sin(math.radians(phi))) * G,
               RATHOLE_MIN_FLOW_FACTOR)
    if flow_function.flowability is not None and flow_function.flowability <= ff_p:
        return OutletDesign(**funnel, rathole_diameter=None, rathole_diameter_reason=(
            f"ratholes of every diameter are stable: a constant flowability ff_c = {flow_function.flowability:g} ≤ "
            f"ff_p = {ff_p:.4g} (the rathole flow factor) puts the flow function above the rathole flow-factor line "
            "at every stress, so in funnel flow this material leaves a stable rathole over any outlet (design it for "
            "mass flow, or measure the flow function)"),
            rathole_bounds={"rathole_function": G, "rathole_flow_factor": ff_p}, caveats=tuple(caveats))
    try:
        if flow_function.flowability is not None:
            raise NoCriticalPoint(f"none: a constant flowability ff_c = {flow_function.flowability:g} > ff_p = "
                                  f"{ff_p:.4g} keeps the flow function below the rathole flow-factor line at every "
                                  "stress")
        lower = critical_point(flow_function, lambda s1: ff_p)
        bounds["rathole_lower_bound"] = G * lower.strength * 1e3 / (density * g)
        caveats += lower.caveats
    except NoCriticalPoint as exc:
        reasons.append(f"lower bound: {exc}")
    def bottom_stress(phi_w: float) -> float:
        """Janssen's vertical stress (kPa) at the bottom of the bin with wall friction φ_w (deg)."""
        return float(JanssenBin("circular", bin_width, density, jaky_lateral_ratio(phi), math.tan(math.radians(phi_w)),
                                "Jaky (1944) K0 = 1 - sin(phi)").vertical_stress_pa(bin_height)) / 1e3

    phi_w, sigma_v = wall.at_load(bottom_stress)  # a table's φ_w at the σ1 it acts at
    sigma_v = bottom_stress(phi_w) if sigma_v is None else sigma_v
    bounds.update(bin_diameter=bin_width, bin_height=bin_height, rathole_phi_w=phi_w)
    if sigma_v > flow_function.measured_range[1]:
        return _rathole_beyond_the_flow_function(funnel, flow_function, bounds, sigma_v, G, ff_p, density, g,
                                                 bin_width, caveats + reasons)
    bounds["rathole_upper_bound"] = G * flow_function.strength(sigma_v) * 1e3 / (density * g)
    bounds["rathole_consolidation_stress"] = sigma_v
    diameters = [v for k, v in bounds.items() if k.endswith("_bound")]
    caveats += _wider_than_the_bin(max(diameters), bin_width)
    return OutletDesign(**funnel, rathole_diameter=max(diameters), rathole_diameter_reason=None,
                        rathole_bounds={**bounds, "rathole_function": G, "rathole_flow_factor": ff_p},
                        caveats=tuple(caveats + reasons))


def _wider_than_the_bin(diameter: float, bin_width: float, bound: str = "") -> list[str]:
    """The caveat where the critical rathole diameter (m; `bound` "at least " for a floor) exceeds the bin's width."""
    if diameter <= bin_width:
        return []
    return [f"the critical rathole diameter, {bound}{diameter:.4g} m, exceeds the bin's {bin_width:g} m: any rathole "
            "that fits in this bin is stable, and no outlet the bin can hold collapses one (design it for mass flow)"]


def _rathole_beyond_the_flow_function(funnel: dict, flow_function: FlowFunction, bounds: dict, sigma_v: float,
                                      G: float, ff_p: float, density: float, g: float, bin_width: float,
                                      caveats: list[str]) -> OutletDesign:
    """No rathole diameter where Janssen's σ1 (kPa) lies beyond the measured flow function: the design value, the
    larger bound, is not known. Where σc does not fall over the last measured segment (a flow function rises with
    σ1), σc beyond it is at least the last measured σc, which sets a floor G σc(σ1,max)/(ρ_b g), or the lower bound
    if larger (`rathole_diameter_at_least`, m)."""
    (s0, c0), (last, c1) = flow_function.points[-2], flow_function.points[-1]
    bounds = {**bounds, "rathole_consolidation_stress": sigma_v, "rathole_function": G, "rathole_flow_factor": ff_p}
    need = (f"the design value is the larger bound, and the upper one needs σc at Janssen's σ1 = {sigma_v:.4g} kPa at "
            f"the bottom of the bin, beyond the measured flow function (σ1 ≤ {last:.4g} kPa; measure it up to "
            f"{sigma_v:.4g} kPa)")
    if c1 < c0:
        return OutletDesign(**funnel, rathole_diameter=None, rathole_diameter_reason=(
            f"{need}; σc falls over the last measured points ({c0:g} kPa at {s0:g} kPa to {c1:g} kPa at {last:g} kPa), "
            "so no floor can be set"), rathole_bounds=bounds, caveats=tuple(caveats))
    at_least = max(G * c1 * 1e3 / (density * g), bounds.get("rathole_lower_bound", 0.0))
    caveats = [*caveats, *_wider_than_the_bin(at_least, bin_width, "at least ")]
    return OutletDesign(**funnel, rathole_diameter=None, rathole_diameter_reason=(
        f"{need}: with σc there at least its last measured value, the critical rathole diameter is at least "
        f"{at_least:.4g} m"), rathole_bounds={**bounds, "rathole_diameter_at_least": at_least},
        caveats=tuple(caveats))


def format_design(d: OutletDesign) -> str:
    """The design for people (its to_dict has every number and the source of each equation): what `hopper outlet`
    prints."""
    word = "diameter" if d.geometry == "cone" else "slot width"
    wall = (f"φ_w = {d.wall_friction.angle:g}°" if d.wall_friction.angle is not None
            else f"φ_w from {len(d.wall_friction.points)} points against σ1")
    lines = [f"Outlet design, {d.geometry}, φ = {d.phi:g}°, {wall}, half-angle {d.half_angle:g}°, "
             f"ρ_b = {d.density:g} kg/m³, {d.flow_pattern} flow"]
    if d.flow_pattern == "mass":
        lines.append(f"  flow factor ff = {d.flow_factor:.4g} (arching function H = {d.arching_function:.4g})")
        if d.critical_point is not None:
            cp = d.critical_point
            lines += [f"  critical point: σ1 = {cp.consolidation_stress:.4g} kPa, σc = σ_crit = {cp.strength:.4g} kPa",
                      f"  minimum outlet {word}: {d.min_outlet:.4g} m  (B_min = H σ_crit / (ρ_b g))"]
        else:
            lines.append(f"  minimum outlet {word}: none — {d.min_outlet_reason}")
    else:
        lines.append(f"  flow factor: {d.flow_factor_reason}")
        b = d.rathole_bounds
        if d.rathole_diameter is not None:
            parts = [f"{name} {b[key]:.4g} m" for key, name in (("rathole_lower_bound", "lower bound"),
                                                                  ("rathole_upper_bound", "upper bound")) if key in b]
            lines.append(f"  critical rathole diameter: {d.rathole_diameter:.4g} m ({', '.join(parts)}; "
                         f"G(φ) = {b['rathole_function']:.4g})")
        else:
            lines.append(f"  critical rathole diameter: none — {d.rathole_diameter_reason}")
        if "bin_diameter" in b:
            lines.append(f"  bin {b['bin_diameter']:g} m × {b['bin_height']:g} m (given), Janssen's φ_w = "
                         f"{b['rathole_phi_w']:.4g}°" + ("" if "rathole_consolidation_stress" not in b else
                                                         f" at σ1 = {b['rathole_consolidation_stress']:.4g} kPa"))
    lines += [f"  note: {c}" for c in d.caveats]
    lines.append("  --json gives the method and the source of every equation (docs/reference.md §12)")
    return "\n".join(lines)
