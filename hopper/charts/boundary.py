"""Chart: Jenike-style mass-flow boundary, hopper half-angle against wall friction angle, one curve per φ.

Cone: the largest half-angle with a radial stress field (hopper.stress.limits.critical_half_angle, Jenike's
criterion, docs/reference.md §3.1) as solid lines, Arnold & McLean's closed form dashed beside it; mass flow below a
curve, funnel flow above. Wedge: the wedge radial field gives no plane-flow mass-flow limit (docs/reference.md §3.3),
so the curves are Jenike's plane-flow boundary lines as redrawn by Schulze and pixel-read
(hopper.stress.jenike_chart, §3.5), where they cover φ and φ_w.
"""
import numpy as np
from matplotlib.figure import Figure

from hopper import validation
from hopper.charts.layout import single_axes
from hopper.errors import NoMassFlowLimit, NoRadialField, OutsideChart
from hopper.stress.jenike_chart import chart_limit, chart_lines
from hopper.stress.limits import arnold_mclean_half_angle, critical_half_angle


def limit_curve(function, phi: float, phi_ws) -> np.ndarray:
    """function(φ, φ_w) (deg) at each φ_w, NaN where there is none: φ_w ≥ φ, no limit or field, off the chart, or a
    negative value (Arnold–McLean's where it gives no limit)."""
    def value(phi_w):
        if phi_w >= phi:
            return np.nan
        try:
            v = function(phi, phi_w)
        except (NoRadialField, NoMassFlowLimit, OutsideChart):
            return np.nan
        return np.nan if v is None or v < 0 else v
    return np.array([value(w) for w in phi_ws])


def _with_corner(phi: float, phi_ws: np.ndarray, limit: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """A plane-flow line through its corner: where φ is one of the charts and its line turns horizontal (no mass flow
    at any half-angle beyond, hopper.stress.jenike_chart), the corner node and a drop to θ = 0 there."""
    line = next((c for c in chart_lines("wedge") if c.phi == phi), None)
    if line is None or not line.horizontal_top or not phi_ws.min() <= line.phi_w[-1] <= phi_ws.max():
        return phi_ws, limit
    k = int(np.searchsorted(phi_ws, line.phi_w[-1], side="right"))
    corner = [line.phi_w[-1], line.phi_w[-1]]
    return (np.concatenate([phi_ws[:k], corner, phi_ws[k:]]),
            np.concatenate([limit[:k], [line.theta[-1], 0.0], limit[k:]]))


def _label(name: str, curve: np.ndarray, empty: str) -> str:
    """A legend entry that says so when its curve has no point to draw."""
    return name if np.any(np.isfinite(curve)) else f"{name}: {empty}, not drawn"


def boundary_chart(phis=(30.0, 40.0, 50.0, 60.0), phi_ws=None, geometry: str = "cone") -> Figure:
    """Half-angle (deg) of the mass-flow boundary against φ_w (deg), a curve per φ (deg): a cone's radial-field limit
    beside Arnold–McLean, a wedge's Jenike plane-flow line (module docstring)."""
    geometry = validation.geometry(geometry)
    phis = [validation.in_open_range("phi", phi, 0.0, 90.0, "°") for phi in phis]
    phi_ws = np.arange(0.0, 40.01, 2.5) if phi_ws is None else np.array([validation.wall_friction(w) for w in phi_ws])
    figure, ax = single_axes(7.0, 5.0)
    top = 0.0
    for colour, phi in zip(("tab:blue", "tab:red", "tab:green", "tab:purple", "tab:orange", "tab:brown"), phis):
        if geometry == "wedge":
            x, limit = _with_corner(phi, phi_ws, limit_curve(
                lambda p, w: chart_limit(p, w, "wedge").critical_half_angle, phi, phi_ws))
            ax.plot(x, limit, "-", color=colour, label=_label(f"φ = {phi:g}°, Jenike's plane-flow chart (Schulze)",
                                                              limit, "off the chart here"))
        else:
            limit = limit_curve(lambda p, w: critical_half_angle(p, w, "cone"), phi, phi_ws)
            ax.plot(phi_ws, limit, "-", color=colour, label=_label(f"φ = {phi:g}°, radial field (Jenike)", limit,
                                                                   "no limit in this range"))
            approx = limit_curve(arnold_mclean_half_angle, phi, phi_ws)
            ax.plot(phi_ws, approx, "--", color=colour, label=_label(f"φ = {phi:g}°, Arnold–McLean", approx,
                                                                     "no limit in this range"))
        if np.any(np.isfinite(limit)):
            top = max(top, float(np.nanmax(limit)))
    top = top or 60.0
    lo, hi = float(phi_ws.min()), float(phi_ws.max())
    ax.set_xlim(lo, hi if hi > lo else lo + 1.0)
    ax.set_ylim(0.0, 1.15 * top)
    ax.set_xlabel("wall friction angle φ_w (degrees)")
    ax.set_ylabel("hopper half-angle θ_w (degrees from vertical)")
    ax.set_title("Mass-flow boundary, " + ("conical hopper" if geometry == "cone" else "plane flow (wedge)"))
    ax.text(0.05, 0.08, "MASS FLOW", transform=ax.transAxes, fontsize=13, weight="bold", alpha=0.6)
    ax.text(0.60, 0.90, "FUNNEL FLOW", transform=ax.transAxes, fontsize=13, weight="bold", alpha=0.6)
    ax.grid(alpha=0.3)
    ax.legend(fontsize="x-small", ncol=2, loc="upper right", bbox_to_anchor=(1.0, 0.85))
    return figure
