"""CLI: `hopper walls` (wall stress table) and `hopper chart wall-stress` (wall normal stress against height)."""
import click

from hopper import defaults
from hopper.cli import options as opt
from hopper.cli.app import chart, emit, main
from hopper.files import FIGURE_FORMATS, check_output

_options = opt.options(
    opt.CASE,
    click.option("--outlet", type=float, default=None,
                 help=f"outlet diameter or slot width [default: {defaults.OUTLET:g}, or from --hopper-height] [m]"),
    click.option("--hopper-height", type=float, default=None,
                 help="vertical hopper height; sets the outlet from the bin width and half-angle [m]"),
    opt.BIN_WIDTH,
    opt.BIN_HEIGHT,
    opt.DENSITY,
    click.option("--lateral-ratio", type=float, default=None,
                 help="Janssen's K in the bin [default: Jaky's 1 − sin φ] [-]"),
)
"""The options shared by `walls` and `chart wall-stress` (defaults: glass beads in a 20° cone)."""


def _loads(geometry: str, phi: float, phi_w: float, half_angle: float, outlet: float | None,
           hopper_height: float | None, bin_width: float, bin_height: float, density: float,
           lateral_ratio: float | None, rows: int):
    from hopper.stress.walls import outlet_from_hopper_height, wall_loads

    if outlet is not None and hopper_height is not None:
        raise click.UsageError("give --outlet or --hopper-height, not both")
    if hopper_height is not None:
        outlet = outlet_from_hopper_height(hopper_height, bin_width, half_angle)
    return wall_loads(phi, phi_w, half_angle, geometry, defaults.OUTLET if outlet is None else outlet, bin_width,
                      bin_height, density, rows=rows, lateral_ratio=lateral_ratio)


def _table(loads) -> str:
    from hopper.stress.janssen import JAKY_SOURCE

    d = loads.to_dict()
    bin_name = "circular bin D" if loads.geometry == "cone" else "plane bin B"
    k_name = "Jaky, 1 − sin φ" if loads.janssen.lateral_ratio_source == JAKY_SOURCE else "given"
    lines = [
        f"Wall stresses: {loads.geometry}, φ = {loads.phi:g}°, φ_w = {loads.phi_w:g}°, half-angle "
        f"{loads.half_angle:g}°, outlet {loads.outlet_m:.4g} m, {bin_name} = {loads.bin_width_m:g} m, bin height "
        f"{loads.bin_height_m:g} m, hopper height {loads.hopper_height_m:.4g} m, ρ_b = {loads.density_kg_m3:g} kg/m³",
        f"radial field: N_w = σ_n/(ρ_b g r) = {loads.wall_normal_coefficient:.6g}, "
        f"τ_w/(ρ_b g r) = {loads.wall_shear_coefficient:.6g}",
        f"slice method: passive F = {loads.passive_slice.wall_ratio:.6g} (n = {loads.passive_slice.exponent:.6g}); "
        f"radial-field F = {loads.radial_slice.wall_ratio:.6g} (n = {loads.radial_slice.exponent:.6g}, "
        f"distribution factor {loads.distribution_factor:.4g})",
        f"filling (EN 1991-4, slice): F_f = {loads.filling_slice.wall_ratio:.6g} (n = "
        f"{loads.filling_slice.exponent:.6g}, μ_heff = {loads.filling_slice.wall_friction:.4g}, "
        + ("steep hopper)" if loads.steep else "shallow hopper: wall friction partly mobilised)"),
        f"bin (Janssen): K = {loads.janssen.lateral_ratio:.4g} ({k_name}), "
        + (f"z0 = {d['characteristic_depth']:.4g} m, p_h(deep) = {d['janssen_asymptote']:.4g} kPa"
           if d["janssen_asymptote"] is not None else d["janssen_asymptote_reason"]),
        "",
        "heights above the virtual apex; stresses in kPa; tau_w = tan(phi_w) sigma_n; "
        "bin rows: Janssen in every column",
        f"{'height_m':>9} {'region':>6} {'sigma_n':>9} {'tau_w':>9} {'slice_sigma_n':>14} {'slice_tau_w':>12} "
        f"{'radial_slice_sigma_n':>21} {'filling_sigma_n':>16}",
        f"{'':>9} {'':>6} {'(radial field)':>19} {'(slice, passive F)':>27} {'(slice, radial F)':>21} "
        f"{'(slice, F_f)':>16}",
    ]
    for row in zip(loads.heights_m, loads.region, loads.wall_normal_kpa, loads.wall_shear_kpa,
                   loads.slice_wall_normal_kpa, loads.slice_wall_shear_kpa, loads.radial_slice_wall_normal_kpa,
                   loads.filling_wall_normal_kpa):
        lines.append(f"{row[0]:9.4f} {row[1]:>6} {row[2]:9.4f} {row[3]:9.4f} {row[4]:14.4f} {row[5]:12.4f} "
                     f"{row[6]:21.4f} {row[7]:16.4f}")
    lines += [
        "",
        f"switch stress at the transition (h = {loads.transition_height_m:.4g} m above the apex): "
        f"{loads.switch_stress_kpa:.4g} kPa = F × Janssen σ_v ({d['transition_vertical_stress']:.4g} kPa); "
        f"with the radial-field F: {loads.switch_stress_radial_kpa:.4g} kPa; bin wall pressure there "
        f"{loads.bin_wall_normal_at_transition_kpa:.4g} kPa",
        f"method: {d['method']}; --json gives every method's source and caveats",
        *(f"caveat: {c}" for c in loads.caveats),
    ]
    return "\n".join(lines)


@main.command("walls")
@_options
@opt.rows(11, "heights per region (hopper, bin)")
@opt.JSON
def walls(as_json: bool, **options) -> None:
    """Wall normal and shear stress (kPa) along a hopper and its bin, in discharge (radial field, slice method) and
    filling (EN 1991-4's F_f), and the switch stress at the transition."""
    loads = _loads(**options)
    emit(loads.to_dict(), as_json, _table(loads))


@chart.command("wall-stress")
@_options
@opt.rows(101, "heights per region (hopper, bin)")
@opt.output("wall-stress.png")
@opt.JSON
def wall_stress(output: str, as_json: bool, **options) -> None:
    """Chart of wall normal stress against height above the apex (hopper: radial field, slice method and filling load;
    bin: Janssen)."""
    check_output(output, FIGURE_FORMATS)
    from hopper.charts.output import save_figure
    from hopper.charts.walls import wall_stress_figure
    from hopper.cli.stress import wrote

    loads = _loads(**options)
    info = save_figure(wall_stress_figure(loads), output)
    emit({**info, "switch_stress": loads.switch_stress_kpa, "transition_height": loads.transition_height_m},
         as_json, f"{wrote(info)}: switch stress {loads.switch_stress_kpa:.4g} kPa at "
                  f"{loads.transition_height_m:.4g} m")
