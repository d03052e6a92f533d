"""Chart: wall normal stress against height above the apex for a hopper under a bin (matplotlib, Agg)."""
import numpy as np
from matplotlib.figure import Figure

from hopper.charts.layout import single_axes
from hopper.stress.walls import WallLoads


def wall_stress_figure(loads: WallLoads) -> Figure:
    """Figure of sigma_n (kPa, x) against height above the apex (m, y): hopper by the radial field and by the slice
    method (discharge) and in filling (EN 1991-4's F_f), bin by Janssen, the switch stress marked at the transition."""
    fig, ax = single_axes(6.4, 6.0)
    region = np.asarray(loads.region)
    hopper, bin_ = region == "hopper", region == "bin"
    y = loads.heights_m
    ax.plot(loads.wall_normal_kpa[hopper], y[hopper], color="C0",
            label=f"hopper, radial stress field (N_w = {loads.wall_normal_coefficient:.4g})")
    ax.plot(loads.slice_wall_normal_kpa[hopper], y[hopper], color="C1", linestyle="--",
            label=f"hopper, slice method, passive F = {loads.passive_slice.wall_ratio:.3g} (n = "
                  f"{loads.passive_slice.exponent:.3g}) + Janssen surcharge")
    ax.plot(loads.radial_slice_wall_normal_kpa[hopper], y[hopper], color="C4", linestyle="-.",
            label=f"hopper, slice method, radial-field F = {loads.radial_slice.wall_ratio:.3g} (n = "
                  f"{loads.radial_slice.exponent:.3g}) + Janssen surcharge")
    ax.plot(loads.filling_wall_normal_kpa[hopper], y[hopper], color="C5", linestyle=":",
            label=f"hopper, filling, EN 1991-4 F_f = {loads.filling_slice.wall_ratio:.3g} (n = "
                  f"{loads.filling_slice.exponent:.3g}) + Janssen surcharge")
    ax.plot(loads.wall_normal_kpa[bin_], y[bin_], color="C2",
            label=f"bin, Janssen (K = {loads.janssen.lateral_ratio:.3g})")
    ax.axhline(loads.transition_height_m, color="0.6", linewidth=0.8, linestyle=":")
    ax.annotate("transition", (0.0, loads.transition_height_m), xytext=(4, 3), textcoords="offset points",
                fontsize="small", color="0.4")
    ax.plot([loads.switch_stress_kpa], [loads.transition_height_m], marker="o", color="C3", linestyle="none",
            label=f"switch stress {loads.switch_stress_kpa:.3g} kPa (F × Janssen σ_v)")
    ax.set_xlabel("wall normal stress σ_n (kPa)")
    ax.set_ylabel("height above the hopper apex (m)")
    ax.set_xlim(left=0.0)
    ax.set_title(f"{loads.geometry}: φ = {loads.phi:g}°, φ_w = {loads.phi_w:g}°, half-angle {loads.half_angle:g}°, "
                 f"ρ_b = {loads.density_kg_m3:g} kg/m³", fontsize="medium")
    ax.legend(fontsize="small", loc="best")
    ax.grid(True, alpha=0.3)
    return fig
