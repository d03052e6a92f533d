"""CLI: `hopper discharge` (discharge rate by one model or all of them) and `hopper bench discharge`."""
import click

from hopper.cli import options as opt
from hopper.cli.app import bench, emit, main


def flow_pattern_of(geometry: str, phi: float, phi_w: float, half_angle: float, outlet: float,
                    density: float):
    """`hopper design`'s flow-pattern step (hopper.design.flow_pattern, a hopper.steps.FlowPattern) for this
    hopper."""
    from hopper.design import flow_pattern
    from hopper.scene import scene_from_dict

    scene = scene_from_dict({"material": {"phi": phi, "phi_w": phi_w, "bulk_density": density},
                             "hopper": {"geometry": geometry, "half_angle": half_angle, "outlet": outlet}},
                            "hopper discharge")
    return flow_pattern(scene)


def no_rate(results) -> None:
    """NotApplicable (exit 2, `hopper --help`) when no model of `results` gives a rate, with their reasons."""
    from hopper.errors import NotApplicable

    if not any(r.applies for r in results):
        by_reason: dict[str, list[str]] = {}
        for r in results:
            by_reason.setdefault(r.reason, []).append(r.model)
        raise NotApplicable("no discharge rate: " + "; ".join(f"{', '.join(models)}: {reason}"
                                                              for reason, models in by_reason.items()))


@main.command("discharge")
@opt.CASE
@opt.OUTLET
@opt.DENSITY
@opt.PARTICLE_DIAMETER
@opt.ANNULUS_K
@click.option("--model", type=click.Choice([*opt.DISCHARGE_MODELS, "all", "recommended"]), default="recommended",
              show_default=True, help="one discharge model, all of them, or the recommended one with its error band "
                                      "and the others beside it")
@opt.JSON
def discharge_command(geometry, phi, phi_w, half_angle, outlet, density, particle_diameter, annulus_k, model,
                      as_json):
    """Discharge rate of a hopper: V/√(g d_o), kg/s and m³/s (per metre of slot for a wedge).

    By default the recommended rate: the model with the smallest measured error against the DEM evidence for this
    hopper's flow pattern (the one the DEM found, where a sweep measured it), geometry and D/d, with the band of DEM
    rates that error allows, the others beside it (docs/reference.md §4.9); in funnel flow only Beverloo answers.
    No model gives a rate: exit 2, saying why.
    Defaults are the glass beads of Nguyen et al.'s comparison (phi = 25°, phi_w = 15°) in a 20° cone.
    """
    from hopper.flow.discharge import check_inputs, discharge, discharge_all, format_results

    kwargs = dict(geometry=geometry, phi=phi, phi_w=phi_w, half_angle=half_angle, outlet=outlet,
                  density=density, particle_diameter=particle_diameter, annulus_k=annulus_k)
    plane = geometry == "wedge"
    if model == "recommended":
        from hopper.flow.recommend import format_recommendation, recommended_discharge
        from hopper.validation import bulk_density, length

        check_inputs(geometry, phi, phi_w, half_angle)  # before the flow pattern, so that bad input names its option
        pattern = flow_pattern_of(geometry, phi, phi_w, half_angle, length("outlet", outlet), bulk_density(density))
        results, rec = recommended_discharge(pattern.flow_pattern, pattern.uncertain, **kwargs)
        no_rate(results)
        data = {"recommended": rec.to_dict(), "results": [r.to_dict() for r in results],
                "flow_pattern": pattern.flow_pattern, "flow_pattern_uncertain": pattern.uncertain,
                "flow_pattern_model": pattern.model}
        unit = "kg/(s·m)" if plane else "kg/s"
        text = "\n".join([*format_recommendation(rec, unit),
                          f"flow pattern: {pattern.flow_pattern}" + (" (uncertain)" if pattern.uncertain else "")
                          + f" [{pattern.model}]" + (f": {pattern.reason}" if pattern.reason else ""),
                          format_results(results, {m["model"]: m["relative_error"] for m in rec.models})])
        emit(data, as_json, text, plane=plane)
        return
    results = discharge_all(**kwargs) if model == "all" else [discharge(model, **kwargs)]
    no_rate(results)
    data = {"results": [r.to_dict() for r in results]} if model == "all" else results[0].to_dict()
    emit(data, as_json, format_results(results), plane=plane)


@main.command("discharge-evidence")
@click.argument("summaries", nargs=-1, type=click.Path(dir_okay=False))
@opt.output("", "the evidence CSV to write (hopper/data/discharge_evidence.csv to replace the package's); none: "
                "print only")
@click.option("--markdown", is_flag=True, help="print the per-model table of errors without and with the size term")
@click.option("--fits", is_flag=True,
              help="print the outlet sweeps instead: V/√(g D) against D/d, Beverloo's C_∞ and k fitted to each, and "
                   "each model's error across D/d without and with the size term (Markdown tables, the README's)")
@click.option("--points-out", type=click.Path(dir_okay=False), default="", metavar="CSV",
              help="also write the sweeps' DEM points in the form the package holds them "
                   "(hopper/data/crosscheck_dem_points.csv to replace the package's)")
@opt.JSON
def discharge_evidence_command(summaries, output, markdown, fits, points_out, as_json):
    """Each discharge model's RMS error against the DEM points of cross-check sweeps, per flow pattern, without and
    with the size term: the evidence the recommended rate rests on (hopper.crosscheck.evidence).

    SUMMARIES: sweeps' summary.json files (`hopper crosscheck`, with or without --outlets) or points CSVs in the
    package's form; none: the sweeps whose DEM points the package holds (hopper/data/crosscheck_dem_points.csv)."""
    from hopper.crosscheck.evidence import evidence_rows, markdown as table, points_csv, sweeps, to_csv
    from hopper.files import check_not_inputs, check_output, write_text

    for path, what in ((output, "--output"), (points_out, "--points-out")):
        if path:
            check_output(path, what=what)
    check_not_inputs([path for path in (output, points_out) if path], list(summaries), "--output/--points-out")
    found = sweeps(tuple(summaries))
    rows = [row for s in found for row in evidence_rows(s)] if output or not fits else []  # --fits alone: not needed
    if points_out:
        write_text(points_out, points_csv(found), "points CSV")
    if output:
        write_text(output, to_csv(rows), "evidence CSV")
    if fits:
        from hopper.crosscheck import outlet_evidence

        fitted = outlet_evidence.fit_rows(outlet_evidence.outlet_sweeps(found))
        emit({"outlet_sweeps": fitted}, as_json, outlet_evidence.markdown(fitted))
        return
    emit({"evidence": rows}, as_json, table(rows) if markdown else to_csv(rows).rstrip("\n"))


@bench.command("discharge")
@opt.MATERIAL
@click.option("--half-angle", "half_angles", type=float, multiple=True,
              help="half-angles to compare the models at (repeat; default 10 20 30) [deg]")
@opt.OUTLET
@opt.PARTICLE_DIAMETER
@click.option("--points", type=click.Path(dir_okay=False), default=None,
              help="measured points CSV (half_angle_deg,dimensionless_discharge,source) to score against")
@opt.repeats(20)
@opt.angle_range("--table-half-angle", "1:40:1", "rows of the timed mcjs table")
@opt.angle_range("--table-phi-w", "0.5:12.5:0.5", "columns of the timed mcjs table")
@click.option("--markdown", is_flag=True, help="print the docs' table of the models at these half-angles")
@opt.JSON
def bench_discharge_command(geometry, phi, phi_w, half_angles, outlet, particle_diameter, points, repeats,
                            table_half_angle, table_phi_w, markdown, as_json):
    """Time per evaluation of each discharge model, its difference from mcjs (and from --points), and the time of
    an mcjs design table (by default 40 half-angles × 25 wall friction angles = 1,000 cells)."""
    from hopper.bench.discharge import format_bench, format_markdown, run
    from hopper.flow.measured import read_points

    result = run(geometry, phi, phi_w, half_angles or (10.0, 20.0, 30.0), outlet, particle_diameter,
                 read_points(points) if points else None, repeats, table_half_angle, table_phi_w)
    emit(result.to_dict(), as_json, format_markdown(result) if markdown else format_bench(result),
         plane=geometry == "wedge")
