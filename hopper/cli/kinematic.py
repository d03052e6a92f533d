"""CLI: `hopper kinematic` (funnel-flow velocity field), `hopper chart kinematic` and `hopper bench kinematic`."""
import click

from hopper import defaults
from hopper.cli import options as opt
from hopper.cli.app import bench, chart, emit, main
from hopper.files import FIGURE_FORMATS, check_output
from hopper.flow import KINEMATIC_SCHEMES, KINEMATIC_SOURCES

#: the options shared by `kinematic` and `chart kinematic` (lengths in metres)
_options = opt.options(
    opt.GEOMETRY,
    opt.BIN_WIDTH,
    click.option("--outlet", type=float, default=defaults.OUTLET, show_default=True,
                 help="outlet diameter (cone) or slot width (wedge), centred in the flat floor [m]"),
    click.option("--height", type=float, default=defaults.BIN_HEIGHT, show_default=True,
                 help="height above the outlet to solve up to [m]"),
    click.option("--b-coefficient", "b_coefficient", type=float, required=True,
                 help="kinematic constant B, required: B ≈ 2-3 particle diameters is only recalled "
                      "(docs/reference.md §7 [R]) and Choi et al. (2005) find it varies with height [m]"),
    click.option("--flow-rate", type=float, default=None,
                 help="Q, per metre of depth for a wedge (m²/s there) [default: report v/Q] [m³/s]"),
    click.option("--outlet-condition", "source", type=click.Choice(KINEMATIC_SOURCES), default="orifice",
                 show_default=True,
                 help="uniform velocity over the outlet, or a point sink below it with the outlet's spread"),
    click.option("--scheme", type=click.Choice(KINEMATIC_SCHEMES), default="crank-nicolson", show_default=True,
                 help="z-marching: backward Euler (order 1, v ≥ 0 always) or Crank-Nicolson (order 2)"),
    click.option("--cells", type=int, default=200, show_default=True,
                 help="cells across the bin (wedge) or its radius (cone)"),
    click.option("--steps", type=int, default=200, show_default=True, help="uniform steps in z"),
    click.option("--stagnant-fraction", type=float, default=0.01, show_default=True,
                 help="stagnant zone: v below this fraction of the centre-line v (a definition) [-]"),
)


def _solve(flow_rate: float | None, **options):
    from hopper.flow.kinematic import solve_kinematic

    return solve_kinematic(flow_rate=1.0 if flow_rate is None else flow_rate, **options)


@main.command("kinematic")
@_options
@opt.rows(11, "heights in the table and in the JSON fields")
@opt.JSON
def kinematic(rows: int, as_json: bool, flow_rate: float | None, **options) -> None:
    """Funnel flow in a flat-bottomed bin by the kinematic model (Nedderman & Tüzün 1979), solved with FiPy."""
    from hopper.flow.kinematic import format_kinematic

    flow = _solve(flow_rate, **options)
    emit(flow.to_dict(levels=rows), as_json, format_kinematic(flow, rows, flow_rate is None),
         plane=flow.geometry == "wedge", units=flow.units(flow_rate is None))


@chart.command("kinematic")
@_options
@opt.output("kinematic.png")
@opt.JSON
def kinematic_chart(output: str, as_json: bool, flow_rate: float | None, **options) -> None:
    """Chart of the kinematic-model velocity field: contours of v, streamlines and the stagnant-zone boundary."""
    check_output(output, FIGURE_FORMATS)
    from hopper.charts.kinematic import kinematic_figure
    from hopper.charts.output import save_figure
    from hopper.cli.stress import wrote

    flow = _solve(flow_rate, **options)
    info = save_figure(kinematic_figure(flow), output)
    contact = (f"; {flow.wall_contact_reason}" if flow.wall_contact_height_m is None
               else f"; flowing zone meets the wall at z = {flow.wall_contact_height_m:.4g} m")
    emit({**info, "model": flow.model, "wall_contact_height": flow.wall_contact_height_m,
          "wall_contact_reason": flow.wall_contact_reason, "caveats": list(flow.caveats)}, as_json,
         "\n".join([f"{wrote(info)}: {flow.geometry}, {flow.cells} cells x {flow.steps} steps{contact}",
                    *(f"caveat: {c}" for c in flow.caveats)]))


@bench.command("kinematic")
@opt.GEOMETRY
@click.option("--cells", "cells", type=click.IntRange(4, 100000), multiple=True, default=(50, 100, 200, 400),
              show_default=True, help="grid sizes (repeat the option)")
@click.option("--steps", "steps", type=click.IntRange(1, 100000), multiple=True, default=(25, 50, 100, 200, 400),
              show_default=True, help="z-step counts (repeat the option)")
@click.option("--fipy-max-steps", type=click.IntRange(0, 100000), default=25, show_default=True,
              help="also time FiPy's per-step solve up to this many steps (it is slow)")
@opt.repeats(3)
@click.option("--markdown", is_flag=True, help="print the docs' convergence table (Markdown)")
@opt.JSON
def bench_kinematic(geometry: str, cells: tuple[int, ...], steps: tuple[int, ...], fipy_max_steps: int,
                    repeats: int, markdown: bool, as_json: bool) -> None:
    """Work-precision table of the kinematic solver: error against the analytic point sink versus time."""
    from hopper.provenance import machine
    from hopper.bench.kinematic import format_bench, format_markdown, work_precision

    result = {**work_precision(geometry, cells, steps, repeats=repeats, fipy_max_steps=fipy_max_steps), **machine()}
    emit(result, as_json, format_markdown(result) if markdown else format_bench(result))
