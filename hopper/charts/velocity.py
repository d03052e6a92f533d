"""Chart: the radial field's velocity profile across the hopper and its streamlines (like Brennen's fig. 13.8).

Left: f(θ)/f(0) against θ/θ_w, the radial velocity profile from the isotropy relation (docs/reference.md §2.5), for
several wall friction angles. Right: a vertical section of the hopper; the flow is radial (u_θ = 0), so the
streamlines are rays to the apex. They are drawn at equal increments of the flux ∫ f sin^m θ dθ (each pair of
neighbours carries the same share of the discharge), over a colour map of the speed |u_r| ∝ f(θ)/r^(1+m).
"""
import numpy as np
from matplotlib.colors import LogNorm
from matplotlib.figure import Figure

from hopper.charts.layout import single_axes
from hopper.errors import HopperError
from hopper.flow.discharge import radial_field

STREAMLINES = 10  # flux intervals per half of the section
SPEED_FLOOR = 1e-4  # lower end of the logarithmic speed scale (f = 0 where a wall layer is stagnant)


def velocity_chart(phi: float = 25.0, phi_w: float = 15.0, half_angle: float = 20.0, geometry: str = "cone",
                   profile_phi_ws=None) -> Figure:
    """Velocity profile (left, one curve per φ_w in profile_phi_ws plus phi_w) and streamlines (right)."""
    field = radial_field(phi, phi_w, half_angle, geometry)  # raises NoRadialField with the reason
    figure = Figure(figsize=(11.0, 5.0), layout="constrained")
    left, right = figure.subplots(1, 2, gridspec_kw={"width_ratios": [1.0, 1.1]})

    xi = np.linspace(0.0, 1.0, 201)
    wall_angles = sorted({*(profile_phi_ws if profile_phi_ws is not None else (0.5 * phi_w, 1.5 * phi_w)), phi_w})
    for w in wall_angles:
        if w >= phi:
            continue
        try:
            f = radial_field(phi, float(w), half_angle, geometry)
        except HopperError:
            continue
        style = "-" if w == phi_w else "--"
        left.plot(xi, f.velocity(xi * f.theta_w), style, label=f"φ_w = {w:g}°")
    left.set_xlabel("θ / θ_w (axis 0, wall 1)")
    left.set_ylabel("radial velocity f(θ) / f(0)")
    left.set_title(f"Velocity across a {geometry}, φ = {phi:g}°, θ_w = {half_angle:g}°")
    left.set_xlim(0.0, 1.0)
    left.set_ylim(bottom=0.0)
    left.grid(alpha=0.3)
    left.legend(fontsize="small")

    theta = np.linspace(0.0, field.theta_w, 401)
    f = field.velocity(theta)
    flux = np.concatenate([[0.0], np.cumsum(0.5 * (f[1:] * np.sin(theta[1:]) ** field.m
                                                  + f[:-1] * np.sin(theta[:-1]) ** field.m) * np.diff(theta))])
    levels = np.interp(np.linspace(0.0, flux[-1], STREAMLINES + 1), flux, theta)
    r_exit, r_top = 1.0, 6.0
    r = np.linspace(r_exit, r_top, 120)
    signed = np.linspace(-field.theta_w, field.theta_w, 161)
    rr, tt = np.meshgrid(r, signed)
    speed = field.velocity(np.abs(signed))[:, None] / rr ** (1 + field.m)
    speed = np.maximum(speed / speed.max(), SPEED_FLOOR)
    mesh = right.pcolormesh(rr * np.sin(tt), rr * np.cos(tt), speed, shading="gouraud", cmap="viridis",
                            norm=LogNorm(vmin=max(SPEED_FLOOR, float(speed.min())), vmax=1.0), rasterized=True)
    figure.colorbar(mesh, ax=right, label="speed |u_r| / max (log scale)")
    for t in levels:
        for sign in (-1.0, 1.0):
            right.plot(sign * np.sin(t) * np.array([r_exit, r_top]), np.cos(t) * np.array([r_exit, r_top]),
                       color="white", lw=0.8)
    for sign in (-1.0, 1.0):
        right.plot(sign * np.sin(field.theta_w) * np.array([0.0, r_top]), np.cos(field.theta_w) * np.array([0.0, r_top]),
                   color="black", lw=2.0)
    right.set_aspect("equal")
    right.set_xlabel("x / r_e (horizontal)")
    right.set_ylabel("z / r_e (height above the apex)")
    right.set_title(f"Streamlines, equal flux intervals (φ_w = {phi_w:g}°)")
    return figure


def velocity_profile_figure(phi: float, phi_w: float, half_angle: float, geometry: str) -> Figure:
    """f(θ)/f(0) against θ/θ_w (docs/reference.md §2.5) at one half-angle, the profile panel of `velocity_chart`
    alone (the design report's; the field is hopper.flow.discharge.radial_field's, cached, so a design that solved
    it does not solve it again)."""
    field = radial_field(phi, phi_w, half_angle, geometry)
    xi = np.linspace(0.0, 1.0, 101)
    figure, ax = single_axes(6.0, 4.0)
    ax.plot(xi, field.velocity(xi * field.theta_w), "-", color="tab:blue")
    ax.set_xlabel("θ / θ_w (axis 0, wall 1)")
    ax.set_ylabel("radial velocity f(θ) / f(0)")
    ax.set_xlim(0.0, 1.0)
    ax.set_ylim(bottom=0.0)
    ax.grid(alpha=0.3)
    ax.set_title(f"Velocity across the {geometry}, φ = {phi:g}°, φ_w = {phi_w:g}°, θ_w = {half_angle:g}°")
    return figure
