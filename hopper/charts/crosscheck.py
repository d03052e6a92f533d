"""Charts of a crosscheck sweep (hopper.crosscheck.sweep): the mass-flow index against half-angle with the radial
field's limit, and V/√(g D) against half-angle with the models for the calibrated material. DEM points are labelled
as DEM."""
from __future__ import annotations

import itertools
import os

import numpy as np
from matplotlib.figure import Figure

from hopper.charts.discharge import discharge_chart
from hopper.charts.output import save_figure
from hopper.errors import HopperError
from hopper.flow import MODELS
from hopper.flow.measured import MeasuredPoint


def _dem_label(summary: dict) -> str:
    """What the chart's points are: DEM, of which scene, from which engine (the summary's `engine`)."""
    return f"DEM ({summary['scene']}; engine: {summary.get('engine', 'hopper')})"


def _dress(figure: Figure, ax, summary: dict, xlabel: str, ylabel: str, title: str) -> None:
    """Axis labels, the title, the DEM label above it, a y axis from 0 and a light grid."""
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    figure.suptitle(_dem_label(summary), fontsize="small")
    ax.set_ylim(bottom=0.0)
    ax.grid(alpha=0.3)


def index_figure(summary: dict) -> Figure:
    """Mass-flow index (DEM: the seeds' mean with its error) against half-angle; the threshold; the radial field's
    mass-flow limit with its band from the calibration errors, its velocity limit, Arnold-McLean's closed form and
    Jenike's chart (with its reading error); the DEM transition and the seeds' interval."""
    figure = Figure(figsize=(7.5, 5.0), layout="constrained")
    ax = figure.add_subplot()
    pts = [p for p in summary["points"] if p["mass_flow_index"] is not None]
    ax.errorbar([p["half_angle"] for p in pts], [p["mass_flow_index"] for p in pts],
                yerr=[p["index_error"] or 0.0 for p in pts], fmt="o", color="tab:blue", capsize=3,
                label="DEM mass-flow index")
    ax.axhline(summary["mass_flow_threshold"], color="0.4", ls="--",
               label=f"mass flow above {summary['mass_flow_threshold']:g}")
    like = [r for r in summary.get("field_comparison", []) if r["field_index"] is not None]
    if like:
        ax.plot([r["half_angle"] for r in like], [r["field_index"] for r in like], "s", mfc="none",
                color="tab:green", label="radial field's index over the same bands (like with like)")
    ft = summary.get("field_transition", {}).get("transition_angle")
    if ft is not None:
        ax.axvline(ft, color="tab:green", ls="-.", label=f"radial field's transition {ft:.1f}° (same index, same bands)")
    th = summary["theory"]
    m = summary["material"]
    if th["mass_flow_limit"] is not None:
        ax.axvline(th["mass_flow_limit"], color="tab:red",
                   label=f"radial-field mass-flow limit {th['mass_flow_limit']:.1f}° (φ = {m['phi']:.1f}°, "
                         f"φ_w = {m['phi_w']:.1f}°)")
        if th["mass_flow_limit_band"] is not None:
            ax.axvspan(*th["mass_flow_limit_band"], color="tab:red", alpha=0.15, label="± calibration error")
    if th["velocity_limit"] is not None:
        ax.axvline(th["velocity_limit"], color="tab:red", ls=":",
                   label=f"velocity limit {th['velocity_limit']:.1f}° (diagnostic)")
    if th["arnold_mclean"] is not None:
        ax.axvline(th["arnold_mclean"], color="tab:orange", ls="--",
                   label=f"Arnold-McLean {th['arnold_mclean']:.1f}° (closed form)")
    if th.get("chart_limit") is not None:
        ax.axvline(th["chart_limit"], color="tab:purple", ls="--",
                   label=f"Jenike's chart {th['chart_limit']:.1f}° ± {th['chart_limit_error']:.1f}° (read)")
        ax.axvspan(th["chart_limit"] - th["chart_limit_error"], th["chart_limit"] + th["chart_limit_error"],
                   color="tab:purple", alpha=0.15)
    dem = summary["dem_transition"]
    if dem["transition_angle"] is not None:
        interval = dem.get("transition_seed_interval")
        ax.axvline(dem["transition_angle"], color="tab:blue", ls="-.",
                   label=f"DEM transition {dem['transition_angle']:.1f}°" + (
                       f" (seeds {interval[0]:.1f}-{interval[1]:.1f}°)" if interval else
                       f" ({dem['transition_range'][0]:g}-{dem['transition_range'][1]:g}°)"))
        if interval:
            ax.axvspan(*interval, color="tab:blue", alpha=0.15)
    _dress(figure, ax, summary, "hopper half-angle θ_w (degrees from vertical)",
           "mass-flow index (wall / centre mean speed)",
           f"Mass flow or funnel flow: DEM against the radial field ({summary['geometry']})")
    ax.legend(fontsize="small")
    return figure


def profiles_figure(summary: dict) -> Figure:
    """The radial velocity profile F(θ)/F(θ_ref) of every DEM point in mass flow (with the height slabs' standard
    error) against the radial field's f(θ)/f(θ_ref) at the calibrated φ, φ_w (hopper.crosscheck.profiles)."""
    import math

    from hopper.flow.discharge import radial_field

    figure = Figure(figsize=(7.5, 5.0), layout="constrained")
    ax = figure.add_subplot()
    m = summary["material"]
    pts = [p for p in summary["points"] if p["flow_pattern"] == "mass" and p.get("velocity_profile")]
    colours = itertools.cycle(f"C{k}" for k in range(10))
    for p in pts:
        c = next(colours)
        prof = p["velocity_profile"]
        ax.errorbar(prof["theta"], prof["velocity_ratio"], yerr=prof["velocity_ratio_error"], fmt="o", color=c,
                    capsize=2, label=f"DEM {p['half_angle']:g}°")
        try:
            field = radial_field(m["phi"], m["phi_w"], p["half_angle"], summary["geometry"])
        except HopperError:
            continue
        theta = np.linspace(0.0, math.radians(p["half_angle"]), 60)
        reference = field.velocity(np.array([math.radians(prof["theta_reference"])]))[0]
        ax.plot(np.degrees(theta), field.velocity(theta) / reference, color=c,
                label=f"radial field {p['half_angle']:g}°")
    _dress(figure, ax, summary, "angle from the axis θ (degrees)",
           "radial velocity profile F(θ) = −u_ρ ρ^(1+m), 1 next to the axis",
           f"Velocity profiles: DEM against the radial field (φ = {m['phi']:.1f}°, φ_w = {m['phi_w']:.1f}°)")
    if pts:
        ax.legend(fontsize="x-small", ncols=2)
    return figure


def discharge_figure(summary: dict) -> Figure:
    """V/√(g D) against half-angle: the models for the calibrated φ, φ_w (hopper.charts.discharge) scored against
    the DEM points in mass flow; the DEM points in funnel flow drawn apart, not scored."""
    pts = [p for p in summary["points"] if p["dimensionless_discharge"] is not None]
    mass = [MeasuredPoint(p["half_angle"], p["dimensionless_discharge"], "DEM, mass flow",
                          p["dimensionless_discharge_error"]) for p in pts if p["flow_pattern"] == "mass"]
    top = max([p["half_angle"] for p in summary["points"]] + [10.0]) + 5.0
    m = summary["material"]
    chart = discharge_chart((m["phi"],), m["phi_w"], summary["geometry"], list(np.arange(1.0, min(top, 89.0), 1.0)),
                            MODELS, summary["outlet"], summary["particle_diameter"], mass or None)
    ax = chart.figure.axes[0]
    funnel = [p for p in pts if p["flow_pattern"] != "mass"]
    if funnel:
        ax.errorbar([p["half_angle"] for p in funnel], [p["dimensionless_discharge"] for p in funnel],
                    yerr=[p["dimensionless_discharge_error"] or 0.0 for p in funnel], fmt="s", color="0.5",
                    mfc="none", capsize=3, label="DEM, funnel flow (not scored)")
        ax.legend(fontsize="small", ncol=2)
    chart.figure.suptitle(_dem_label(summary), fontsize="small")
    return chart.figure


def fields_figure(summary: dict, fields: dict) -> Figure:
    """One panel per half-angle: the time-averaged downward velocity (DEM) over that on the axis at the same height,
    cell by cell (the mass-flow index compares speeds; along a wall the two differ by up to cos θ_w), on the (r, h)
    grid of the steady window, with the hopper wall; a stagnant zone shows as a dark layer on the wall."""
    angles = [t for t in sorted(fields)]
    cols = min(4, max(1, len(angles)))
    rows = (len(angles) + cols - 1) // cols
    figure = Figure(figsize=(3.0 * cols + 1.0, 3.2 * rows), layout="constrained")
    axes = figure.subplots(rows, cols, squeeze=False)
    image = None
    r0, h_c = 0.5 * summary["outlet"], summary["converging_height"]
    for ax, t in zip(axes.flat, angles):
        f = fields[t]
        down = np.clip(-f["v_vertical"], 0.0, None)
        axis = down[0, :]
        with np.errstate(invalid="ignore", divide="ignore"):
            ratio = np.where(axis > 0, down / axis, np.nan)
        down = np.where(f["solid_fraction"] > 0.05, ratio, np.nan)
        c = f["r_centres"][1] - f["r_centres"][0] if len(f["r_centres"]) > 1 else 1.0
        image = ax.imshow(down.T, origin="lower", extent=(0, f["r_centres"][-1] + c / 2, 0, f["h_centres"][-1] + c / 2),
                          cmap="viridis", vmin=0.0, vmax=1.2, aspect="equal")
        tan_t = np.tan(np.radians(t))
        ax.plot([r0, r0 + h_c * tan_t, r0 + h_c * tan_t], [0.0, h_c, f["h_centres"][-1]], color="k", lw=1.0)
        filled = f["h_centres"][np.any(f["solid_fraction"] > 0.05, axis=0)]
        h_top = (filled.max() if len(filled) else f["h_centres"][-1]) + c
        ax.set_ylim(0.0, h_top)
        ax.set_xlim(0.0, r0 + min(h_top, h_c) * tan_t + c)
        ax.set_title(f"{t:g}°", fontsize="small")
        ax.tick_params(labelsize="x-small")
    for ax in list(axes.flat)[len(angles):]:
        ax.set_visible(False)
    if image is not None:
        figure.colorbar(image, ax=axes, shrink=0.8, label="downward velocity / that on the axis at the same height "
                                                          "(DEM)")
    figure.suptitle(f"Velocity fields in the steady window (DEM; {summary['scene']}): r and h in m", fontsize="small")
    return figure


def save_sweep_charts(summary: dict, fields: dict, output: str) -> None:
    """The charts of a sweep in its directory `output` (hopper.crosscheck.sweep.OUTPUTS): index.png, discharge.png,
    profiles.png and, where any run wrote its fields (fields: half-angle → the first seed's fields or None),
    fields.png."""
    save_figure(index_figure(summary), os.path.join(output, "index.png"))
    save_figure(discharge_figure(summary), os.path.join(output, "discharge.png"))
    save_figure(profiles_figure(summary), os.path.join(output, "profiles.png"))
    drawn = {t: f for t, f in fields.items() if f is not None}
    if drawn:
        save_figure(fields_figure(summary, drawn), os.path.join(output, "fields.png"))


def outlets_figure(summary: dict) -> Figure:
    """A sweep over outlets (hopper.crosscheck.outlets): V/√(g D) of the DEM (the seeds' mean with its error) against
    D/d per half-angle, Beverloo's form fitted to it, C_∞ (1 − k d/D)^n, and C_∞ itself, the DEM's D/d → ∞ limit,
    beside each continuum model's value there (markers at the right edge)."""
    symbol = "B" if summary["geometry"] == "wedge" else "D"
    figure = Figure(figsize=(8.0, 5.0), layout="constrained")
    ax = figure.subplots()
    colours = itertools.cycle(f"C{i}" for i in range(10))
    top = max(summary["outlets"]) * 1.15
    for fit, colour in zip(summary["fits"], colours):
        t = fit["half_angle"]
        pts = [p for p in summary["points"] if p["half_angle"] == t and p["dimensionless_discharge"] is not None]
        ax.errorbar([p["outlet_ratio"] for p in pts], [p["dimensionless_discharge"] for p in pts],
                    yerr=[p["dimensionless_discharge_error"] or 0.0 for p in pts], fmt="o", color=colour, capsize=3,
                    label=f"DEM {t:g}° ({'/'.join(fit['flow_patterns'])} flow)")
        if fit["c_infinity"] is None:
            continue
        r = np.linspace(max(fit["beverloo_k"] * 1.05, min(summary["outlets"]) * 0.8), top, 200)
        ax.plot(r, fit["c_infinity"] * np.clip(1.0 - fit["beverloo_k"] / r, 0.0, None) ** fit["exponent"],
                color=colour, lw=1.2, label=f"fit {t:g}°: C_∞ = {fit['c_infinity']:.3f} ± {fit['c_infinity_error']:.3f}, "
                                          f"k = {fit['beverloo_k']:.2f} ± {fit['beverloo_k_error']:.2f}")
        ax.axhline(fit["c_infinity"], color=colour, ls=":", lw=1.0)
        for (model, limit), marker in zip(fit["continuum_limits"].items(), "v^<>"):
            if limit["value"] is not None:
                ax.plot([top], [limit["value"]], marker=marker, color=colour, mfc="none", ls="none",
                        label=f"{model} as {symbol}/d → ∞, {t:g}°")
    ax.set_xlim(0.0, top * 1.03)
    ax.legend(fontsize="x-small", ncol=2)
    _dress(figure, ax, summary, f"outlet size {symbol}/d (particle diameters)", f"V/√(g {symbol})",
           f"Discharge against outlet size: DEM and Beverloo's form fitted (φ = {summary['material']['phi']:.1f}°, "
           f"φ_w = {summary['material']['phi_w']:.1f}°)")
    return figure


def save_outlet_charts(summary: dict, output: str) -> None:
    """The chart of a sweep over outlets in its directory `output`: outlets.png (outlets_figure)."""
    save_figure(outlets_figure(summary), os.path.join(output, "outlets.png"))
