"""Chart: dimensionless discharge against hopper half-angle (the theory side of Brennen's fig. 13.7).

Curves V/√(g d_o) (or V/√(g B)) against θ_w for each model and each φ at one φ_w; optional measured points from a
CSV (hopper.flow.measured) are overlaid and every (model, φ) curve is scored against them.
"""
from dataclasses import dataclass

import numpy as np
from matplotlib.figure import Figure

from hopper import validation
from hopper.charts.layout import single_axes
from hopper.flow import measured
from hopper.flow.correlations import BEVERLOO_K_SPHERES
from hopper.flow.discharge import MODELS, dimensionless
from hopper.tables import discharge_table

PHI_INDEPENDENT = ("beverloo",)  # Beverloo–Rose–Tanaka has no internal friction angle
Y_MAX = 4.0  # narrow hoppers (θ_w → 0) send every radial-flow model to infinity; show the design range

MODEL_STYLE = {"mcjs": "-", "hourglass": "--", "johanson": ":", "beverloo": "-."}


@dataclass(frozen=True)
class DischargeChart:
    """The figure and the scores of each curve against the measured points (empty without points)."""

    figure: Figure
    scores: list


def discharge_chart(phis=(20.0, 25.0), phi_w: float = 15.0, geometry: str = "cone", half_angles=None,
                    models=MODELS, outlet: float | None = None, particle_diameter: float | None = None,
                    points: list | None = None, annulus_k: float = BEVERLOO_K_SPHERES) -> DischargeChart:
    """Draw V/√(gD) against θ_w (deg) for `models` and each φ (deg); Beverloo only with outlet and particle size."""
    half_angles = (np.arange(1.0, 60.01, 1.0) if half_angles is None
                   else np.array([validation.half_angle(t) for t in half_angles]))
    phis = [validation.friction_pair(phi, phi_w)[0] for phi in phis]  # every curve's φ above φ_w
    phi_w = validation.wall_friction(phi_w)
    models = [m for m in models if m != "beverloo" or (outlet is not None and particle_diameter is not None)]
    figure, ax = single_axes(7.5, 5.0)
    colours = dict(zip(phis, ("tab:blue", "tab:red", "tab:green", "tab:purple", "tab:orange")))
    scores = []
    for phi in phis:
        for model in models:
            if model in PHI_INDEPENDENT and phi != phis[0]:
                continue  # the same curve for every φ: draw it once
            column = discharge_table(list(half_angles), [phi_w], phi, model, geometry, outlet, particle_diameter,
                                     annulus_k)
            values = np.array([np.nan if row[0] is None else row[0] for row in column.values])
            label = model if model in PHI_INDEPENDENT else f"{model}, φ = {phi:.3g}°"
            if points:
                score = measured.score(
                    f"{model} (φ = {phi:g}°)",
                    lambda t, m=model, p=phi: dimensionless(m, geometry, p, phi_w, t, outlet, particle_diameter,
                                                                annulus_k),
                    points)
                scores.append(score)
                if score.rms_relative_error is not None:
                    label += f" (RMS {100 * score.rms_relative_error:.0f}%)"
            colour = "0.3" if model in PHI_INDEPENDENT else colours[phi]
            ax.plot(half_angles, values, MODEL_STYLE[model], color=colour, label=label)
    if points:
        for source in dict.fromkeys(p.source for p in points):
            mine = [p for p in points if p.source == source]
            errors = [p.error or 0.0 for p in mine]
            ax.errorbar([p.half_angle_deg for p in mine], [p.dimensionless_discharge for p in mine],
                        yerr=errors if any(errors) else None, fmt="o", mfc="none", capsize=3, label=source)
    symbol = "d_o" if geometry == "cone" else "B"
    ax.set_xlabel("hopper half-angle θ_w (degrees from vertical)")
    ax.set_ylabel(f"dimensionless discharge V/√(g {symbol})")
    size = ("no size term (no particle diameter)" if outlet is None or particle_diameter is None else
            f"{'D' if geometry == 'cone' else 'B'}/d = {outlet / particle_diameter:.3g}, size term k = {annulus_k:g}")
    ax.set_title(f"Discharge of a {geometry} hopper, wall friction φ_w = {phi_w:.3g}°; {size}", fontsize="medium")
    ax.set_xlim(0.0, max(float(half_angles.max()), 1.0))
    ax.set_ylim(0.0, Y_MAX)
    ax.grid(alpha=0.3)
    ax.legend(fontsize="small", ncol=2)
    return DischargeChart(figure, scores)
