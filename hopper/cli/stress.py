"""`hopper stress`, `hopper critical-angle`, `hopper chart stress` and `hopper bench stress`."""
import click

from hopper.cli import options as opt
from hopper.cli.app import bench, chart, emit, main
from hopper.files import FIGURE_FORMATS, check_output


def limit_line(field) -> tuple[dict, str]:
    """The cone's mass-flow limit and this hopper's margin to it (JSON and a text line)."""
    from hopper.errors import HopperError
    from hopper.stress.limits import critical_half_angle

    if field.geometry != "cone":  # Jenike's plane-flow line instead (docs/reference.md §3.3, §3.5)
        chart, text = _chart_limit(field.phi, field.phi_w, "wedge")
        if chart is None:
            reason = f"no plane-flow mass-flow limit from the radial field, and Jenike's plane-flow chart: {text}"
            return {"mass_flow_limit": None, "margin": None, "mass_flow_limit_reason": reason}, reason
        pattern, uncertain = chart.pattern_at(field.half_angle)
        limit, error = chart.critical_half_angle, chart.error
        margin = limit - field.half_angle
        where = (f"{margin:.2f}° inside it" if margin >= 0 else f"{-margin:.2f}° beyond it") + (
            ", within the chart's error: its flow pattern is uncertain" if uncertain else
            ": funnel flow" if pattern == "funnel" else "")
        return ({"mass_flow_limit": limit, "mass_flow_limit_error": error, "margin": margin},
                f"mass-flow limit (Jenike's plane-flow chart; the radial field gives none): {text}; this hopper is "
                + where)
    try:
        limit = critical_half_angle(field.phi, field.phi_w)
    except HopperError as exc:
        return {"mass_flow_limit": None, "margin": None, "mass_flow_limit_reason": str(exc)}, str(exc)
    margin = limit - field.half_angle
    data = {"mass_flow_limit": limit, "margin": margin}
    text = (f"mass-flow limit (largest half-angle with a radial field): {limit:.2f}°; this hopper is {margin:.2f}° "
            "inside it")
    spread, _ = _criteria_spread(field.phi, field.phi_w, data)
    if spread is not None and field.half_angle >= spread[0]:
        text += (f", but not below every criterion: the mass-flow criteria spread over {spread[0]:.2f}°–"
                 f"{spread[1]:.2f}° (hopper critical-angle), so its flow pattern is uncertain")
    return data, text


@main.command("stress")
@opt.CASE
@click.option("--rtol", type=click.FloatRange(1e-14, 1e-3), default=1e-10, show_default=True,
              help="relative tolerance of the integration [-]")
@opt.rows(11, "angles of the profile from the axis to the wall")
@opt.JSON
def stress(geometry: str, phi: float, phi_w: float, half_angle: float, rtol: float, rows: int, as_json: bool) -> None:
    """Jenike's radial stress field: stresses, velocity profile and wall stresses (over ρ_b g r)."""
    import math

    from hopper.stress.radial import solve_radial_field

    field = solve_radial_field(phi, phi_w, half_angle, geometry, rtol)
    profile = field.profile(rows)
    limit, limit_text = limit_line(field)
    data = {**field.to_dict(), **limit, "profile": profile}
    velocity = (f"f vanishes at θ = {field.velocity_zero_angle:.3f}°: no converging radial flow beyond it"
                if field.velocity_zero_angle is not None
                else f"f(θ_w)/f(0) = {float(field.velocity(field.theta_w)):.4f}")
    lines = [
        f"Radial stress field, {geometry}, φ = {phi:g}°, φ_w = {phi_w:g}°, half-angle {half_angle:g}°",
        "stresses over ρ_b g r (r = distance from the apex), compressive positive",
        f"  mean stress on the axis   s_axis      = {field.s_axis:.10g}",
        f"  wall normal stress        σ_n/ρ_b g r = {field.wall_normal:.10g}",
        f"  wall shear stress         τ_w/ρ_b g r = {field.wall_shear:.10g}  (τ_w/σ_n = tan φ_w to "
        f"{field.info.wall_friction_residual:.1e})",
        f"  σ1 to wall normal         β_w         = {math.degrees(field.beta_w):.4f}°",
        f"  largest ψ in the hopper   ψ_max       = {field.psi_max:.4f}°",
        f"  velocity profile          {velocity}",
        f"  solver: {field.info.method}, {field.info.shots} shots, {field.info.rhs_evaluations} evaluations; "
        f"{field.info.message}",
        "",
        f"{'θ [deg]':>9} {'s':>10} {'ψ [deg]':>9} {'σ_rr':>10} {'σ_θθ':>10} {'σ_rθ':>10} {'σ_φφ':>10} {'f/f(0)':>8}",
    ]
    for i in range(rows):
        hoop = f"{profile['sigma_pp'][i]:10.5f}" if "sigma_pp" in profile else f"{'—':>10}"
        lines.append(f"{profile['theta'][i]:9.3f} {profile['s'][i]:10.5f} {profile['psi'][i]:9.3f} "
                     f"{profile['sigma_rr'][i]:10.5f} {profile['sigma_tt'][i]:10.5f} {profile['sigma_rt'][i]:10.5f} "
                     f"{hoop} {profile['velocity_ratio'][i]:8.4f}")
    if field.m == 0:
        lines.append("(σ_φφ is not part of the plane-flow field)")
    lines.append(limit_text)
    emit(data, as_json, "\n".join(lines))


@main.command("critical-angle")
@opt.MATERIAL
@opt.JSON
def critical_angle(geometry: str, phi: float, phi_w: float, as_json: bool) -> None:
    """Mass-flow limit: cone, the largest half-angle with a radial stress field; wedge, Jenike's chart [deg]."""
    from hopper.errors import HopperError, NoMassFlowLimit
    from hopper.stress.limits import arnold_mclean_limit, critical_half_angle, velocity_limit

    data = {"geometry": geometry, "phi": phi, "phi_w": phi_w}
    lines = [f"Mass-flow limit, {geometry}, φ = {phi:g}°, φ_w = {phi_w:g}°"]
    found, chart_text = _chart_limit(phi, phi_w, geometry)
    chart = None if found is None else found.to_dict()
    if geometry == "wedge":
        data.update(chart or {"critical_half_angle": None, "reason": chart_text,
                              "method": "Jenike's plane-flow chart (hopper/data/jenike_boundary.csv)"})
        lines.append(f"  critical half-angle (Jenike's plane-flow chart): {chart_text}")
    else:
        data.update(method="largest half-angle with a radial stress field (Jenike)", chart=chart)
        if chart is None:
            data["chart_reason"] = chart_text
        try:
            limit = critical_half_angle(phi, phi_w, geometry)
            data.update(critical_half_angle=limit, reason=None)
            lines.append(f"  critical half-angle (radial field exists up to): {limit:.2f}°")
        except NoMassFlowLimit as exc:
            data.update(critical_half_angle=None, reason=str(exc), existence_limit=None)
            lines.append(f"  critical half-angle: none — {exc}")
        lines.append(f"  Jenike's conical chart (an independent check):   {chart_text}")
    if geometry == "cone":
        try:
            data["arnold_mclean"] = arnold_mclean_limit(phi, phi_w)
            lines.append(f"  Arnold–McLean closed form:                       {data['arnold_mclean']:.2f}°")
        except HopperError as exc:
            data.update(arnold_mclean=None, arnold_mclean_reason=str(exc))
            lines.append(f"  Arnold–McLean: {exc}")
    try:
        velocity = velocity_limit(phi, phi_w, geometry)
        data.update(velocity_limit=velocity, velocity_limit_reason=None if velocity is not None else
                    "the velocity profile does not vanish inside the hopper below the existence limit")
        lines.append("  velocity profile f(θ) first vanishes inside the hopper at: "
                     + (f"{velocity:.2f}° (diagnostic, not Jenike's criterion)" if velocity is not None
                        else "never below the existence limit"))
    except HopperError as exc:  # NoMassFlowLimit: f vanishes at the wall at every half-angle, mass flow at none, 0°
        data.update(velocity_limit=0.0 if isinstance(exc, NoMassFlowLimit) else None, velocity_limit_reason=str(exc))
        lines.append(f"  velocity profile: {exc}")
    if geometry == "cone":
        lines.append(_spread_line(phi, phi_w, data))
    emit(data, as_json, "\n".join(lines))


def _criteria_spread(phi: float, phi_w: float, data: dict) -> tuple[tuple[float, float] | None, str]:
    """The spread of the cone's mass-flow criteria (hopper.stress.criteria; added to `data`), or None, and why not."""
    from hopper.errors import HopperError
    from hopper.stress.criteria import mass_flow_criteria

    try:
        criteria = mass_flow_criteria(phi, phi_w)
    except HopperError as exc:
        data.update(limit_spread=None, limit_spread_reason=str(exc))
        return None, str(exc)
    data.update({k: v for k, v in criteria.to_dict().items() if v is not None or k != "limit_spread_reason"})
    return criteria.spread, data.get("limit_spread_reason") or ""


def _spread_line(phi: float, phi_w: float, data: dict) -> str:
    """The spread of the criteria as `hopper design` reads it: below its smallest value every criterion gives mass
    flow, inside it the flow pattern is uncertain."""
    spread, why = _criteria_spread(phi, phi_w, data)
    if spread is None:
        return f"  spread of the criteria: none — {why}"
    if spread[0] == 0.0:
        none = [c["criterion"] for c in data["criteria"] if c["mass_flow_limit"] == 0.0]
        return (f"  spread of the criteria: 0°–{spread[1]:.2f}°: the {' and '.join(none)} "
                f"criteri{'a give' if len(none) > 1 else 'on gives'} mass flow at no half-angle, so no half-angle has "
                "mass flow by every criterion (hopper design; docs/reference.md §3.6)")
    return (f"  spread of the criteria: {spread[0]:.2f}°–{spread[1]:.2f}°: every criterion gives mass flow below "
            f"{spread[0]:.2f}°, and a half-angle inside the spread has an uncertain flow pattern (hopper design; "
            "docs/reference.md §3.6)")


def _chart_limit(phi: float, phi_w: float, geometry: str):
    """Jenike's mass-flow limit read off his chart (a hopper.stress.jenike_chart.ChartLimit and a text), or None and
    the reason (the chart's range) outside it."""
    from hopper.errors import OutsideChart
    from hopper.stress.jenike_chart import chart_limit

    try:
        result = chart_limit(phi, phi_w, geometry)
    except OutsideChart as exc:
        return None, f"none — {exc}"
    return result, (f"{result.critical_half_angle:.1f}° ± {result.error:.1f}° (reading "
                              f"{result.reading_error:.2f}°, interpolation {result.interpolation_error:.2f}°; "
                              f"{'; '.join(result.sources)})")


@chart.command("stress")
@opt.CASE
@opt.output("stress-field.png")
@opt.JSON
def chart_stress(geometry: str, phi: float, phi_w: float, half_angle: float, output: str, as_json: bool) -> None:
    """Stress components, principal-stress angle and velocity profile across the hopper."""
    check_output(output, FIGURE_FORMATS)
    from hopper.charts.field import stress_field_figure
    from hopper.charts.output import save_figure
    from hopper.stress.radial import solve_radial_field

    field = solve_radial_field(phi, phi_w, half_angle, geometry)
    info = save_figure(stress_field_figure(field), output)
    limit, limit_text = limit_line(field)
    emit({**info, **field.to_dict(), **limit}, as_json, f"{wrote(info)}\n{limit_text}")


def wrote(info: dict) -> str:
    """The one line a chart command prints."""
    return f"wrote {info['output']} ({info['format']}, {info['image_width']}x{info['image_height']} px)"


@bench.command("stress")
@opt.output("bench-stress.png", "where to save the work-precision plot (.png, .svg or .pdf)")
@opt.repeats(7)
@click.option("--markdown", is_flag=True, help="print the docs' work-precision table (Markdown)")
@opt.JSON
def bench_stress(output: str, repeats: int, markdown: bool, as_json: bool) -> None:
    """Work-precision table of the radial-field solvers against a tight-tolerance reference."""
    check_output(output, FIGURE_FORMATS)  # before minutes of work, not after
    from hopper.bench.stress import format_markdown, format_table, run_stress_bench
    from hopper.charts.output import save_figure
    from hopper.charts.work_precision import work_precision_figure

    result = run_stress_bench(repeats=repeats)
    info = save_figure(work_precision_figure(result), output)
    text = format_markdown(result) if markdown else format_table(result) + "\n" + wrote(info)
    emit({**result, "output": info["output"]}, as_json, text)


@bench.command("startup")
@opt.repeats(7)
@click.option("--markdown", is_flag=True, help="print the docs' start-up table (Markdown)")
@opt.JSON
def bench_startup(repeats: int, markdown: bool, as_json: bool) -> None:
    """Start-up: whole-process times of the single answers, a 30 × 30 table and the default design with its report,
    warm, against `python -c "import numpy"` run alternately with them."""
    from hopper.bench.startup import format_markdown, run_startup_bench

    result = run_startup_bench(repeats)
    emit(result, as_json, format_markdown(result))


@bench.command("limits")
@click.option("--markdown", is_flag=True, help="print the table as Markdown (docs/benchmarks.md; the plain output "
              "is the same table)")
@opt.JSON
def bench_limits(markdown: bool, as_json: bool) -> None:
    """The conical mass-flow limit against Arnold–McLean's closed form over φ × φ_w, and the time per limit."""
    from hopper.bench.limits import format_markdown, run_limits_bench

    result = run_limits_bench()
    emit(result, as_json, format_markdown(result))
