"""CLI: `hopper chart boundary|discharge|velocity` (PNG, SVG or PDF by the output's extension)."""
import click

from hopper import defaults
from hopper.cli import options as opt
from hopper.cli.app import chart, emit
from hopper.files import FIGURE_FORMATS, check_not_inputs, check_output


@chart.command("boundary")
@opt.output("boundary.png")
@opt.GEOMETRY
@click.option("--phi", "phis", type=float, multiple=True,
              help="internal friction angles (repeat; default 30 40 50 60) [deg]")
@opt.angle_range("--phi-w", "0:40:2.5", "wall friction angles")
@opt.JSON
def boundary_command(output, geometry, phis, phi_w, as_json):
    """Jenike-style mass-flow boundary: half-angle against wall friction, a curve per phi, Arnold–McLean dashed."""
    check_output(output, FIGURE_FORMATS)
    from hopper.charts.boundary import boundary_chart
    from hopper.charts.output import save_figure
    from hopper.cli.stress import wrote
    from hopper.tables import parse_range

    phis, phi_ws = phis or (30.0, 40.0, 50.0, 60.0), parse_range("phi_w", phi_w)
    info = save_figure(boundary_chart(phis, phi_ws, geometry), output)
    emit({**info, "model": "Jenike's mass-flow boundary (hopper.charts.boundary)", "geometry": geometry,
          "phi": list(phis), "phi_w": list(phi_ws)}, as_json, wrote(info))


@chart.command("discharge")
@opt.output("discharge.png")
@opt.GEOMETRY
@click.option("--phi", "phis", type=float, multiple=True,
              help="internal friction angles (repeat; default 20 25) [deg]")
@opt.PHI_W
@opt.angle_range("--half-angle", "1:60:1", "half-angles")
@click.option("--points", type=click.Path(dir_okay=False), default=None,
              help="CSV with half_angle_deg,dimensionless_discharge,source to overlay and score")
@opt.OUTLET
@opt.PARTICLE_DIAMETER
@opt.ANNULUS_K
@opt.JSON
def discharge_chart_command(output, geometry, phis, phi_w, half_angle, points, outlet, particle_diameter, annulus_k,
                            as_json):
    """V/√(g d_o) against half-angle for every model (curves for phi = 20° and 25° by default), with measured
    points from --points overlaid and each curve scored against them (RMS and max relative error)."""
    check_output(output, FIGURE_FORMATS)
    check_not_inputs([output], [points])
    from hopper.charts.discharge import discharge_chart
    from hopper.charts.output import save_figure
    from hopper.cli.stress import wrote
    from hopper.flow import MODELS
    from hopper.flow.measured import read_points
    from hopper.tables import parse_range

    measured = read_points(points) if points else None
    result = discharge_chart(phis or (20.0, defaults.PHI), phi_w, geometry, parse_range("half_angle", half_angle),
                             MODELS, outlet, particle_diameter, measured, annulus_k)
    info = save_figure(result.figure, output)
    info.update(model="discharge models (hopper.flow.discharge)", geometry=geometry,
                phi=list(phis or (20.0, defaults.PHI)), phi_w=phi_w, outlet=outlet, particle_diameter=particle_diameter,
                annulus_k=annulus_k if particle_diameter is not None else None,
                scores=[s.to_dict() for s in result.scores])
    lines = [wrote(info)]
    for s in result.scores:
        if s.rms_relative_error is None:
            lines.append(f"{s.model:<24} no point where the model applies ({s.points_not_applicable} skipped)")
        else:
            lines.append(f"{s.model:<24} RMS {100 * s.rms_relative_error:6.1f}%   max {100 * s.max_relative_error:6.1f}%"
                         f"   ({s.points_scored} points, {s.points_not_applicable} not applicable)")
    emit(info, as_json, "\n".join(lines))


@chart.command("velocity")
@opt.output("velocity.png")
@opt.CASE
@opt.JSON
def velocity_command(output, geometry, phi, phi_w, half_angle, as_json):
    """Radial velocity profile across the hopper and the streamlines of the radial field."""
    check_output(output, FIGURE_FORMATS)
    from hopper.charts.output import save_figure
    from hopper.charts.velocity import velocity_chart
    from hopper.cli.stress import limit_line, wrote
    from hopper.flow.discharge import radial_field  # cached: the chart solved the same field

    info = save_figure(velocity_chart(phi, phi_w, half_angle, geometry), output)
    limit, limit_text = limit_line(radial_field(phi, phi_w, half_angle, geometry))
    emit({**info, "model": "radial stress field (hopper.stress.radial)", "geometry": geometry, "phi": phi,
          "phi_w": phi_w, "half_angle": half_angle, **limit}, as_json, f"{wrote(info)}\n{limit_text}")
