"""The flow factor of a mass-flow hopper from the radial stress field, and Jenike's arching function H(θ).

Jenike's flow factor (docs/reference.md §12.1) is the ratio of the major consolidation stress σ1 acting on the
material at the outlet to the major stress σ̄1 in the abutment of a stable arch spanning it:

    ff = σ1 / σ̄1,    σ1 = ρ_b g r_o (1 + sin φ) s(θ_w),  r_o = B / (2 sin θ_w),    σ̄1 = ρ_b g B / H(θ_w)

    ⇒  ff = H(θ_w) (1 + sin φ) s(θ_w) / (2 sin θ_w)

σ1 is the major principal stress of the radial field at the wall, at the outlet edge (s(θ_w) = RadialField.s_wall;
the major principal stress is σ(1 + sin φ), docs/reference.md §2.1); B, the outlet diameter (cone) or slot width
(wedge), cancels. The definitions are Jenike's (1964, Utah Engng Exp. Stn Bull. 123); the formula in this form is
recalled [R] (Drescher 1991; Nedderman 1992, ch. 10), and checked here [D] against Jenike's flow-factor charts as
redrawn in Schulze, *Powders and Bulk Solids*, Figs. 10.30–10.45: over 100 crossings read off the charts at φ_w = 0
the ratio of this formula to the chart has rms 2.6 % (cones) and 3.4 % (wedges), and 1.7 % over 21 crossings at
φ_w = 7.5–17.5° (tests/outlet/test_arching.py, with the reading uncertainty of each point). The axis stress s(0) in
place of s(θ_w) misses the charts by up to 40 %: it is the wall value.

H(θ): the arching function of Jenike & Leser (1963) [R for the reference], drawn in Schulze's Fig. 10.13 for
circular outlets (cones, 0–40°) and slots (plane flow, 0–60°) [S, figure]. Its closed forms:

    cone:  H = (130 + θ)/65   (θ in degrees)   [C] Tornado128/hoppers_performance_checking, MassFlow_or_FunnelFlow.py,
                                                citing Leung et al. (2019), J. Pharm. Sci. 108, 464–475, Eq. 3
    slot:  H = 1 + θ/200                       [D] a line through the chart; its attribution to Arnold & McLean
                                                (1976) is recalled [R] and unverified

both within ±0.02 of the chart (read to ±0.01; tests/outlet/test_arching.py). Beyond the chart's range (a cone
steeper than 40° from the vertical is rare in mass flow) H is the same line extended, and the result says so.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from hopper.validation import geometry as check_geometry

H_CHART_RANGE = {"cone": 40.0, "wedge": 60.0}
"""The half-angles (deg) up to which Jenike & Leser's H(θ) is drawn (Schulze, Fig. 10.13)."""

SOURCES = {
    "flow_factor": "ff = H(θ)(1 + sin φ) s(θ_w)/(2 sin θ_w): Jenike's definition (Bull. 123, 1964) in the form recalled "
                   "from Drescher (1991) and Nedderman (1992) [R], checked against Jenike's charts in Schulze, Powders "
                   "and Bulk Solids, Figs. 10.30–10.45 [D] (docs/reference.md §12.1)",
    "arching_function_cone": "H = (130 + θ)/65: Leung et al. (2019) Eq. 3 as coded in "
                             "Tornado128/hoppers_performance_checking [C]; within 0.02 of Jenike & Leser's curve "
                             "(Schulze Fig. 10.13) [D]",
    "arching_function_slot": "H = 1 + θ/200: a line within 0.02 of Jenike & Leser's curve (Schulze Fig. 10.13) [D]; "
                             "its attribution to Arnold & McLean (1976) is recalled [R] and unverified",
}


def arching_function(half_angle: float, geometry: str) -> float:
    """H(θ_w) (dimensionless) for a circular outlet (cone) or a slot (wedge); θ_w in degrees. See the module docstring."""
    geometry = check_geometry(geometry)
    return (130.0 + half_angle) / 65.0 if geometry == "cone" else 1.0 + half_angle / 200.0


@dataclass(frozen=True)
class FlowFactor:
    """Jenike's flow factor of one mass-flow hopper and what it was made of (angles in degrees)."""

    geometry: str
    phi: float
    phi_w: float
    half_angle: float
    flow_factor: float
    arching_function: float   #: H(θ_w)
    s_wall: float             #: s(θ_w) = σ/(ρ_b g r) at the wall, from the radial field
    outlet_stress: float      #: σ1/(ρ_b g B) at the outlet edge = (1 + sin φ) s(θ_w)/(2 sin θ_w)
    caveats: tuple[str, ...]

    def to_dict(self) -> dict:
        """The JSON vocabulary (hopper.units)."""
        return {"model": "Jenike flow factor from the radial stress field", "geometry": self.geometry,
                "phi": self.phi, "phi_w": self.phi_w, "half_angle": self.half_angle,
                "flow_factor": self.flow_factor, "arching_function": self.arching_function, "s_wall": self.s_wall,
                "outlet_stress": self.outlet_stress, "caveats": list(self.caveats),
                "sources": [SOURCES["flow_factor"],
                            SOURCES["arching_function_" + ("cone" if self.geometry == "cone" else "slot")]]}


def flow_factor_from_field(field) -> FlowFactor:
    """The flow factor of a converged RadialField (hopper.stress.radial): arithmetic on s(θ_w), microseconds."""
    theta = field.theta_w
    S = math.sin(math.radians(field.phi))
    outlet_stress = (1.0 + S) * field.s_wall / (2.0 * math.sin(theta))
    H = arching_function(field.half_angle, field.geometry)
    caveats = []
    if field.half_angle > H_CHART_RANGE[field.geometry]:
        caveats.append(f"H(θ) is extrapolated beyond Jenike & Leser's chart (0–{H_CHART_RANGE[field.geometry]:g}°)")
    if field.velocity_zero_angle is not None:
        caveats.append(f"the field's velocity vanishes at θ = {field.velocity_zero_angle:.2f}° inside the hopper: "
                       "the wall may not be in flow (docs/reference.md §2.5)")
    return FlowFactor(field.geometry, field.phi, field.phi_w, field.half_angle, H * outlet_stress, H, field.s_wall,
                      outlet_stress, tuple(caveats))


def flow_factor(phi: float, phi_w: float, half_angle: float, geometry: str = "cone", rtol: float = 1e-10) -> FlowFactor:
    """Jenike's flow factor ff of a mass-flow hopper (degrees in): solves the radial field, then the module's formula.

    Raises NoRadialField (with the mass-flow limit it exceeds) where there is no radial field: beyond the mass-flow
    limit the hopper discharges in funnel flow and the flow factor of mass flow is not defined. A wedge's field exists
    beyond Jenike's plane-flow line (docs/reference.md §3.3): there, and within the line's error, the result carries
    the caveat of hopper.stress.jenike_chart.plane_flow_check (hopper outlet refuses a mass-flow design there).
    """
    from dataclasses import replace

    from hopper.errors import NoRadialField
    from hopper.stress.jenike_chart import plane_flow_check
    from hopper.stress.radial import solve_radial_field

    field = solve_radial_field(phi, phi_w, half_angle, geometry, rtol)
    result = flow_factor_from_field(field)
    if field.geometry != "wedge":
        return result
    try:
        plane = plane_flow_check(field.phi, field.phi_w, field.half_angle)
    except NoRadialField as exc:
        plane = (f"{exc}, where the flow factor of mass flow does not apply",)
    return replace(result, caveats=result.caveats + plane)


def flow_factor_checked(phi: float, phi_w: float, half_angle: float, geometry: str = "cone",
                        rtol: float = 1e-10) -> FlowFactor:
    """`flow_factor` of inputs already checked as hopper.stress.radial.solve_radial_field checks them (the outlet
    design's, per φ_w of its wall friction); NoRadialField where there is no radial field."""
    from hopper.stress.radial import solve_radial_field_checked

    return flow_factor_from_field(solve_radial_field_checked(phi, phi_w, half_angle, geometry, rtol))


def flow_factor_grid(phi: float, half_angles, phi_ws, geometry: str = "cone"):
    """ff over half-angles (rows, deg) × φ_w (columns, deg) for a design chart: NaN where there is no radial field.

    For a cone each column stops at its mass-flow limit (hopper.stress.limits.existence_limit, computed once per
    column), so the cells beyond it, where there is no field, cost nothing; for a wedge every cell is solved."""
    import numpy as np

    from hopper.errors import HopperError, NoRadialField
    from hopper.stress.limits import existence_limit
    from hopper.stress.radial import solve_radial_field

    grid = np.full((len(half_angles), len(phi_ws)), np.nan)
    for j, phi_w in enumerate(phi_ws):
        if phi_w >= phi:
            continue
        try:
            top = existence_limit(phi, phi_w, geometry) if geometry == "cone" else None
        except NoRadialField:  # no field at any half-angle
            continue
        for i, theta in enumerate(half_angles):
            if top is not None and theta > top:
                break
            try:
                grid[i, j] = flow_factor_from_field(solve_radial_field(phi, phi_w, theta, geometry)).flow_factor
            except HopperError:
                continue
    return grid
