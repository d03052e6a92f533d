"""Charts of Jenike's outlet design: the design chart (ff contours over half-angle × wall friction with the mass-flow
boundary, for one φ, as Jenike drew them) and the flow-function chart (the flow function, the flow-factor line and
the critical point)."""
from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from hopper import validation
from hopper.charts.layout import single_axes
from hopper.errors import InvalidInput

FF_LEVELS = (1.2, 1.3, 1.4, 1.6, 1.8, 2.0, 2.5, 3.0, 4.0, 6.0, 10.0)
"""Flow-factor contours drawn, those of Jenike's charts (Schulze, Figs. 10.30–10.45)."""


def _funnel(phi: float, phi_w: float, half_angle: float) -> bool:
    """True where `hopper outlet` finds a wedge in funnel flow (beyond Jenike's plane-flow line or its corner)."""
    from hopper.errors import NoRadialField
    from hopper.stress.jenike_chart import plane_flow_check

    if phi_w >= phi:
        return False
    try:
        plane_flow_check(phi, float(phi_w), float(half_angle))
    except NoRadialField:
        return True
    return False


def _pattern_labels(ax, mass_edge: np.ndarray, funnel_edge: np.ndarray, phi_ws: np.ndarray, lo: float,
                    hi: float) -> None:
    """MASS FLOW left of `mass_edge` and FUNNEL FLOW right of `funnel_edge` (deg at each φ_w), at the φ_w where they
    leave both the most room (a label only where its side is at least a fifth of the chart wide)."""
    drawn = np.flatnonzero(np.isfinite(mass_edge) & np.isfinite(funnel_edge))
    if drawn.size == 0:
        return
    k = max(drawn, key=lambda i: min(mass_edge[i] - lo, hi - funnel_edge[i]))
    left, right, y = float(mass_edge[k]), float(funnel_edge[k]), float(phi_ws[k])
    style = dict(fontsize=12, weight="bold", alpha=0.35, ha="center", va="center")
    if left - lo > 0.2 * (hi - lo):
        ax.text((lo + left) / 2, y, "MASS FLOW", **style)
    if hi - right > 0.2 * (hi - lo):
        ax.text((right + hi) / 2, y, "FUNNEL FLOW", **style)


def design_chart(phi: float, geometry: str, half_angles, phi_ws, design=None) -> Figure:
    """ff contours (solid) over θ_w (x) × φ_w (y) and `design` marked, with the mass-flow boundaries: a cone's radial
    field limit (dashed) and its lowest criterion (dotted, hopper.stress.criteria.lowest_limit), a wedge's Jenike
    plane-flow line (dashed; no ff where `hopper outlet` finds funnel flow,
    hopper.stress.jenike_chart.plane_flow_check); the φ_w ≥ φ band shaded."""
    from hopper.charts.boundary import limit_curve
    from hopper.outlet.arching import flow_factor_grid
    from hopper.stress.criteria import lowest_limit
    from hopper.stress.jenike_chart import chart_limit
    from hopper.stress.limits import critical_half_angle
    from hopper.tables import check_size

    check_size(half_angles, phi_ws, "flow-factor")  # the chart's cells are flow factors
    half_angles = np.array([validation.half_angle(t) for t in half_angles])
    phi_ws = np.array([validation.wall_friction(w) for w in phi_ws])
    if half_angles.size < 2 or phi_ws.size < 2:
        raise InvalidInput("a design chart needs at least two half-angles and two wall friction angles (ranges "
                           "start:stop:step)")
    grid = flow_factor_grid(phi, half_angles, phi_ws, geometry)
    boundary = limit_curve(lambda p, w: critical_half_angle(p, float(w)) if geometry == "cone" else
                           chart_limit(p, float(w), "wedge").critical_half_angle, phi, phi_ws)
    if geometry == "wedge":  # beyond Jenike's plane-flow line the flow factor of mass flow does not apply
        grid = np.array([[np.nan if _funnel(phi, w, t) else grid[i, j] for j, w in enumerate(phi_ws)]
                         for i, t in enumerate(half_angles)])
    figure, ax = single_axes(7.5, 5.5)
    if np.any(np.isfinite(grid)):
        lines = ax.contour(half_angles, phi_ws, grid.T, levels=[v for v in FF_LEVELS if np.nanmin(grid) < v <
                                                                np.nanmax(grid)], colors="k", linewidths=1.0)
        ax.clabel(lines, fmt="ff = %g", fontsize="small")
    mass_edge = boundary
    if geometry == "cone":
        mass_edge = limit_curve(lambda p, w: lowest_limit(p, float(w)), phi, phi_ws)
        ax.plot(boundary, phi_ws, "--", color="tab:red", label="mass-flow limit (radial field)")
        ax.plot(mass_edge, phi_ws, ":", color="tab:red", lw=2.0,
                label="every mass-flow criterion gives mass flow left of this (hopper table critical)")
    else:
        ax.plot(boundary, phi_ws, "--", color="tab:red",
                label="mass-flow limit (Jenike's plane-flow chart; the radial field gives none)")
    _pattern_labels(ax, mass_edge, boundary, phi_ws, float(half_angles.min()), float(half_angles.max()))
    if phi_ws.max() >= phi:  # no material has a wall rougher than itself: the band is no design
        ax.axhspan(phi, float(phi_ws.max()), color="0.85", zorder=0)
        ax.text(0.5, (phi + float(phi_ws.max())) / 2, "φ_w ≥ φ: the material shears inside itself", ha="center",
                va="center", transform=ax.get_yaxis_transform(), fontsize="small", color="0.35")
    if design is not None and design.flow_factor is not None:
        ax.plot([design.half_angle], [design.wall_friction.at(design.critical_point.consolidation_stress)
                                      if design.critical_point else design.wall_friction.at(0.0)],
                "o", color="tab:blue", label=f"this design: ff = {design.flow_factor:.3g}")
    ax.set_xlim(float(half_angles.min()), float(half_angles.max()))
    ax.set_ylim(float(phi_ws.min()), float(phi_ws.max()))
    ax.set_xlabel("hopper half-angle θ_w (degrees from vertical)")
    ax.set_ylabel("wall friction angle φ_w (degrees)")
    ax.set_title(f"Flow factor, {geometry}, φ = {phi:g}° (hopper, from the radial stress field)")
    ax.grid(alpha=0.3)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize="small", loc="upper right")
    return figure


def flow_function_chart(design) -> Figure:
    """σc against σ1: the measured flow function, the line σ1/ff (or σ1/ff_p for ratholes) and the critical point."""
    figure = Figure(figsize=(6.5, 5.0), layout="constrained")
    ax = figure.add_subplot()
    ff = design.flow_function
    cp = design.critical_point
    top = ff.measured_range[1] if ff.points else 2.0 * (cp.consolidation_stress if cp else 10.0)
    if ff.points:
        xs, ys = zip(*ff.points)
        ax.plot(xs, ys, "o", color="tab:blue", label="flow function σc(σ1): " + (ff.source or "the points given"))
        below = np.linspace(0.0, xs[0], 20)
        ax.plot(below, [ff.strength(s) for s in below], ":", color="tab:blue",
                label="extended below the first point (line through the first two)")
        ax.plot(xs, ys, "-", color="tab:blue")
    else:
        s1 = np.linspace(0.0, top, 200)
        ax.plot(s1, s1 / ff.flowability, "-", color="tab:blue", label=f"flow function, ff_c = {ff.flowability:g}")
    s1 = np.linspace(0.0, top, 200)
    if design.flow_factor is not None:
        ax.plot(s1, s1 / design.flow_factor, "--", color="k", label=f"σ̄1 = σ1/ff, ff = {design.flow_factor:.3g}")
    if cp is not None:
        ax.plot([cp.consolidation_stress], [cp.strength], "s", color="tab:red",
                label=f"critical point σ_crit = {cp.strength:.3g} kPa" +
                      (f", B_min = {design.min_outlet:.3g} m" if design.min_outlet else ""))
    ax.set_xlim(0.0, top)
    ax.set_ylim(bottom=0.0)
    ax.set_xlabel("major consolidation stress σ1 (kPa)")
    ax.set_ylabel("unconfined yield strength σc (kPa)")
    ax.set_title(f"Flow function and flow factor, {design.geometry}, θ_w = {design.half_angle:g}°")
    ax.grid(alpha=0.3)
    ax.legend(fontsize="small", loc="upper left")
    return figure
