"""CLI: `hopper outlet` (Jenike's outlet design), `hopper chart design`, `hopper chart flow-function` and
`hopper bench outlet`."""
import click

from hopper.cli import options as opt
from hopper.cli.app import bench, chart, emit, main
from hopper.files import FIGURE_FORMATS, check_output

FLOW_FUNCTION = click.option("--flow-function", "flow_function", default=None, metavar="S1:SC,S1:SC,...",
                             help="the flow function as measured points σ1:σc, σ1 increasing [kPa]")
FLOWABILITY = click.option("--flowability", type=float, default=None,
                           help="or a constant flowability ff_c = σ1/σc > 1 [-]")
WALL_FRICTION = click.option("--wall-friction", "wall_friction", default=None, metavar="S1:PHI_W,...",
                             help="wall friction angle against consolidation stress, points σ1:φ_w (instead of "
                                  "--phi-w) [kPa:deg]")
FLOW_PATTERN = click.option("--flow-pattern", type=click.Choice(["mass", "funnel"]), default="mass",
                            show_default=True,
                            help="mass: size the outlet against arching; funnel: against ratholes (cones)")

BIN_WIDTH = click.option("--bin-width", "--bin-diameter", "bin_width", type=float, default=None,
                         help="bin diameter, needed with --flow-pattern funnel (no default stands in for it) [m]")
BIN_HEIGHT = click.option("--bin-height", type=float, default=None,
                          help="height of the vertical bin section, needed with --flow-pattern funnel [m]")

_design_options = opt.options(opt.CASE, opt.DENSITY, FLOW_FUNCTION, FLOWABILITY, WALL_FRICTION, FLOW_PATTERN,
                              BIN_WIDTH, BIN_HEIGHT)


def _given(name: str) -> bool:
    """True if the command line (or the environment) gave the option `name`, False if click used its default."""
    ctx = click.get_current_context(silent=True)
    return ctx is not None and ctx.get_parameter_source(name) not in (None, click.core.ParameterSource.DEFAULT)


def _design(geometry, phi, phi_w, half_angle, density, flow_function, flowability, wall_friction, flow_pattern,
            bin_width, bin_height):
    from hopper.errors import InvalidInput
    from hopper.outlet.design import outlet_design
    from hopper.outlet.flowfunction import FlowFunction, WallFriction, parse_points

    if flow_function is None and flowability is None:
        raise InvalidInput("give the flow function: --flow-function s1:sc,... or --flowability FFC")
    if flow_function is not None and flowability is not None:
        raise InvalidInput(f"--flow-function {flow_function} and --flowability {flowability:g}: give the flow "
                           "function one way (points σ1:σc, or a constant flowability), not both")
    if wall_friction is not None and _given("phi_w"):
        raise InvalidInput(f"--phi-w {phi_w:g} and --wall-friction {wall_friction}: give the wall friction one way "
                           "(an angle, or points σ1:φ_w)")
    material = (FlowFunction(points=parse_points("flow_function", flow_function)) if flow_function is not None
                else FlowFunction(flowability=flowability))
    wall = (WallFriction(points=parse_points("wall_friction", wall_friction)) if wall_friction is not None
            else WallFriction(angle=phi_w))
    return outlet_design(phi, wall, half_angle, geometry, material, density, flow_pattern, bin_width, bin_height)


@main.command("outlet")
@_design_options
@opt.JSON
def outlet(as_json: bool, **options) -> None:
    """Jenike's outlet design: flow factor, critical stress and minimum outlet against arching (mass flow), or the
    critical rathole diameter (funnel flow). Stresses in kPa."""
    from hopper.outlet.design import format_design

    design = _design(**options)
    emit(design.to_dict(), as_json, format_design(design))


@chart.command("design")
@opt.output("design.png")
@opt.GEOMETRY
@opt.PHI
@opt.angle_range("--half-angle", "1:60:1", "half-angles of the chart")
@opt.angle_range("--phi-w", "0:40:1", "wall friction angles of the chart")
@opt.JSON
def chart_design(output: str, geometry: str, phi: float, half_angle: str, phi_w: str, as_json: bool) -> None:
    """Jenike-style design chart for one φ: flow-factor contours over half-angle × φ_w with the mass-flow boundary."""
    check_output(output, FIGURE_FORMATS)
    import time

    from hopper.charts.design import design_chart
    from hopper.charts.output import save_figure
    from hopper.cli.stress import wrote
    from hopper.tables import parse_range
    from hopper.validation import friction_pair

    friction_pair(phi, 0.0)
    half_angles, phi_ws = parse_range("half_angle", half_angle), parse_range("phi_w", phi_w)
    start = time.perf_counter()
    figure = design_chart(phi, geometry, half_angles, phi_ws)
    info = {**save_figure(figure, output), "seconds": time.perf_counter() - start}
    emit(info, as_json, f"{wrote(info)} in {info['seconds']:.1f} s")


@chart.command("flow-function")
@opt.output("flow-function.png")
@_design_options
@opt.JSON
def chart_flow_function(output: str, as_json: bool, **options) -> None:
    """The flow function with the flow-factor line and the critical point marked."""
    check_output(output, FIGURE_FORMATS)
    from hopper.charts.design import flow_function_chart
    from hopper.charts.output import save_figure
    from hopper.cli.stress import wrote
    from hopper.outlet.design import format_design

    design = _design(**options)
    info = save_figure(flow_function_chart(design), output)
    emit({**info, **design.to_dict()}, as_json, f"{wrote(info)}\n{format_design(design)}")


@bench.command("outlet")
@opt.repeats(20)
@click.option("--markdown", is_flag=True, help="print the docs' work-precision table of the flow factor")
@opt.JSON
def bench_outlet(repeats: int, markdown: bool, as_json: bool) -> None:
    """Work-precision of the flow factor against a tight-tolerance reference, and the time of a 100 × 100 chart."""
    from hopper.bench.outlet import format_markdown, run_outlet_bench

    result = run_outlet_bench(repeats)
    emit(result, as_json, format_markdown(result))

