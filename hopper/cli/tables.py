"""CLI: `hopper table KIND` (design tables as Markdown, CSV or JSON)."""
import click

from hopper.cli import options as opt
from hopper.cli.app import emit, main, out

from hopper.tables import CRITERIA, FORMATS, KINDS, WALL_QUANTITIES

#: the options each kind of table reads (the others are refused when given, not ignored)
OPTIONS_OF = {"critical": {"criterion"},
              "discharge": {"half_angle", "model", "outlet", "particle_diameter", "annulus_k"},
              "wall-stress": {"half_angle", "quantity"}, "flow-factor": {"half_angle"}}


@main.command("table")
@click.argument("kind", type=click.Choice(KINDS))
@opt.GEOMETRY
@click.option("--phi", default=None, metavar="START:STOP:STEP",
              help="a range for `critical` (default 30:60:10), else one value (default 25) [deg]")
@opt.angle_range("--phi-w", "5:25:5", "wall friction angles")
@opt.angle_range("--half-angle", "5:40:5", "half-angles (discharge, wall-stress, flow-factor)")
@opt.MODEL
@opt.OUTLET
@opt.PARTICLE_DIAMETER
@opt.ANNULUS_K
@click.option("--quantity", type=click.Choice(list(WALL_QUANTITIES)), default="normal", show_default=True,
              help="wall-stress: normal σ_n or shear τ_w, over ρ_b g r")
@click.option("--criterion", type=click.Choice(CRITERIA), default="lowest", show_default=True,
              help="critical, cone: the half-angle below which every mass-flow criterion gives mass flow (lowest: "
                   "the radial field's existence and velocity limits, Arnold–McLean, Jenike's chart; what hopper "
                   "design calls mass flow), or the radial field's existence limit alone, several degrees higher "
                   "below phi ≈ 28° (existence) [-]")
@click.option("--format", "fmt", type=click.Choice(FORMATS), default="markdown", show_default=True,
              help="how to print the table (--json is the same as --format json)")
@opt.JSON
def table_command(kind, geometry, phi, phi_w, half_angle, model, outlet, particle_diameter, annulus_k, quantity,
                  criterion, fmt, as_json):
    """Design tables: critical half-angle over phi × phi_w; discharge, wall-stress coefficient or Jenike's flow
    factor over half-angle × phi_w. Ranges are start:stop:step in degrees (stop included)."""
    from hopper.errors import InvalidInput
    from hopper.tables import critical_table, discharge_table, flow_factor_table, parse_range, wall_stress_table

    def one(name: str, text: str) -> float:
        values = parse_range(name, text)
        if len(values) != 1:
            raise InvalidInput(f"{name} must be one number for this table, got the range {text!r}")
        return values[0]

    given = click.get_current_context().get_parameter_source
    shared = {"kind", "geometry", "phi", "phi_w", "fmt", "as_json"}
    for name in ("half_angle", "model", "outlet", "particle_diameter", "annulus_k", "quantity", "criterion"):
        if name not in OPTIONS_OF[kind] | shared and given(name) is click.core.ParameterSource.COMMANDLINE:
            raise InvalidInput(f"--{name.replace('_', '-')} does not apply to the {kind} table")
    if kind == "critical" and geometry == "wedge" and given("criterion") is click.core.ParameterSource.COMMANDLINE:
        raise InvalidInput("--criterion is for a cone: a wedge's critical half-angle is Jenike's plane-flow line")
    phi_ws = parse_range("phi_w", phi_w)
    if kind == "critical":
        table = critical_table(parse_range("phi", phi or "30:60:10"), phi_ws, geometry, criterion)
    else:
        half_angles = parse_range("half_angle", half_angle)
        if kind == "discharge":
            table = discharge_table(half_angles, phi_ws, one("phi", phi or "25"), model, geometry, outlet,
                                    particle_diameter, annulus_k)
        elif kind == "flow-factor":
            table = flow_factor_table(half_angles, phi_ws, one("phi", phi or "25"), geometry)
        else:
            table = wall_stress_table(half_angles, phi_ws, one("phi", phi or "25"), geometry, quantity)
    if as_json or fmt == "json":
        emit(table.to_dict(), True, "", units={"values": table.value_unit})
    else:
        out(table.render(fmt).rstrip("\n"))
