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
                 help="Q, per metre of depth for a wedge [default: report v/Q] [m³/s]"),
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


def _units(flow, normalised: bool) -> str:
    if not normalised:
        return "m/s"
    return "1/m, v/Q" if flow.geometry == "wedge" else "1/m², v/Q"


def _table(flow, rows: int, normalised: bool) -> str:
    import numpy as np

    d = flow.diagnostics
    unit = _units(flow, normalised)
    across = "x" if flow.geometry == "wedge" else "r"
    inward = np.max(-flow.horizontal_velocity_m_s * np.sign(flow.x_m), axis=1)
    q = "Q = 1 (velocities are v/Q)" if normalised else f"Q = {flow.flow_rate:g} {flow.flow_rate_unit}"
    contact = (f"z = {flow.wall_contact_height_m:.4g} m" if flow.wall_contact_height_m is not None
               else f"— ({flow.wall_contact_reason})")
    error = ("not computed (the series would be too long)" if d.reference_error_top is None else
             f"{d.reference_error_top:.2e} at the top, {d.reference_error_field:.2e} max over z ≥ 0.1 H")
    lines = [
        f"{flow.model}: {flow.geometry}, bin {flow.bin_width_m:g} m, outlet {flow.outlet_m:g} m, "
        f"B = {flow.b_coefficient_m:g} m, {q}",
        f"outlet condition {flow.source}" + (f" (virtual origin {flow.virtual_origin_m:.4g} m below the outlet)"
                                             if flow.source == "point" else "")
        + f"; {flow.scheme}, {flow.cells} cells x {flow.steps} steps ({d.outlet_cells:.3g} cells across the outlet)",
        f"plug velocity far above the outlet: {flow.plug_velocity_m_s:.6g} {unit}",
        f"flowing zone (v ≥ {flow.stagnant_fraction:g} v_centre) reaches the wall at {contact}",
        "",
        f"{'z_m':>8} {'v_centre':>12} {'v_wall':>12} {'v_wall/v_c':>10} {'stagnant_' + across + '_m':>14} "
        f"{'max_inward_u':>12}",
    ]
    for i in np.unique(np.linspace(0, flow.steps, rows).round().astype(int)):
        boundary = "wall" if flow.flowing_at_wall[i] else f"{flow.stagnant_boundary_m[i]:.4f}"
        u = "-" if i == 0 and flow.source == "orifice" else f"{inward[i]:.4g}"  # the outlet's edge is a jump in v
        lines.append(f"{flow.z_m[i]:8.4f} {flow.centre_velocity_m_s[i]:12.6g} {flow.wall_velocity_m_s[i]:12.6g} "
                     f"{flow.wall_velocity_m_s[i] / flow.centre_velocity_m_s[i]:10.4f} {boundary:>14} {u:>12}")
    lines += [
        "",
        f"velocities in {unit}; u = +B dv/d{across} points to the centre line (converging flow)",
        f"accuracy: flux drift {d.flux_drift:.1e}, min v/max v {d.min_velocity_ratio:.1e}, error vs the exact "
        f"series {error}",
        f"time: solve {d.solve_seconds * 1e3:.1f} ms, reference {d.reference_seconds * 1e3:.1f} ms; "
        "--json gives the fields",
    ]
    return "\n".join(lines)


@main.command("kinematic")
@_options
@opt.rows(11, "heights in the table and in the JSON fields")
@opt.JSON
def kinematic(rows: int, as_json: bool, flow_rate: float | None, **options) -> None:
    """Funnel flow in a flat-bottomed bin by the kinematic model (Nedderman & Tüzün 1979), solved with FiPy."""
    flow = _solve(flow_rate, **options)
    emit(flow.to_dict(levels=rows), as_json, _table(flow, rows, flow_rate is None),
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
    emit({**info, "wall_contact_height": flow.wall_contact_height_m, "wall_contact_reason": flow.wall_contact_reason},
         as_json,
         f"{wrote(info)}: {flow.geometry}, {flow.cells} cells x {flow.steps} steps{contact}")


def _bench_table(result: dict) -> str:
    from hopper.bench import measured_on

    case = result["case"]
    lines = [
        f"Kinematic model work-precision ({result['geometry']}): error against the analytic point sink "
        f"(docs/reference.md §7), lengths in m with B = 1 m: bin {case['bin_width']:g}, height {case['height']:g}, "
        f"virtual origin {case['virtual_origin']:g} below the outlet; median of {result['repeats']} runs",
        "error_top: max|v - v_exact|/max v_exact at the top; error_field: max over all heights; order: against half "
        "the cells and half the steps",
        f"{'scheme':>15} {'solver':>10} {'cells':>6} {'steps':>6} {'median_ms':>10} {'error_top':>10} "
        f"{'error_field':>11} {'order':>6}",
    ]
    for r in result["results"]:
        order = "" if r["order"] is None else f"{r['order']:.2f}"
        lines.append(f"{r['scheme']:>15} {r['solver']:>10} {r['cells']:6d} {r['steps']:6d} "
                     f"{r['median_time'] * 1e3:10.2f} {r['error_top']:10.2e} {r['error_field']:11.2e} {order:>6}")
    lines.append(measured_on(result))
    return "\n".join(lines)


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
    from hopper.bench.kinematic import format_markdown, work_precision

    result = {**work_precision(geometry, cells, steps, repeats=repeats, fipy_max_steps=fipy_max_steps), **machine()}
    emit(result, as_json, format_markdown(result) if markdown else _bench_table(result))
