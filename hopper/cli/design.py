"""CLI: `hopper design [SCENE.toml]`, the main job: one hopper, one material, only the models it needs, one report."""
import click

from hopper.cli import options as opt
from hopper.cli.app import document, emit, main


@main.command("design")
@click.argument("scene_file", required=False, type=click.Path(dir_okay=False))
@click.option("--report", "report", default=None, metavar="FILE",
              help="write the design report: FILE.html (one self-contained page) or FILE.md (PNGs beside it)")
@opt.JSON
def design_command(scene_file: str | None, report: str | None, as_json: bool) -> None:
    """Design one hopper from a scene file (TOML; the built-in glass-bead cone without one): flow pattern and its
    margin, discharge by every applicable model, wall loads, outlet, regime checks, and a report.

    Exit status: 0 done, each step answered or saying why not ("not answered: ...", its status in the JSON:
    answered, not_applicable, failed or skipped); 2 bad input."""
    import sys

    from hopper.cli import progress
    from hopper.design import run_design, summary_lines
    from hopper.scene import default_scene, load

    if report is not None:
        from hopper.files import check_not_inputs
        from hopper.report import report_files

        check_not_inputs(report_files(report), [scene_file], "report")  # before the work, not after
    scene = load(scene_file) if scene_file else default_scene()
    design = run_design(scene, progress=(lambda name: click.echo(f"… {name}", err=True))
                        if scene.analysis["dem"] and progress.shown(as_json) else None)
    data = design.to_dict()
    m, h = scene.material, scene.hopper
    head = (f"hopper design: {m.name or scene.path} — {h.geometry}, φ = {m.phi:g}°, φ_w = "
            + (f"{m.phi_w:g}°" if m.phi_w is not None else "from a table")
            + f", half-angle {h.half_angle:g}°, outlet {h.outlet:g} m, ρ_b = {m.bulk_density:g} kg/m³")
    lines = [head] + [f"{section:<18} {text}" for section, text in summary_lines(design)]
    document(data, plane=h.geometry == "wedge")  # a non-finite number refused before the report is written
    if report is not None:
        from hopper.report import write_report

        info = write_report(design, report)
        data["report"] = info["report"]
        lines.append(f"{'report':<18} wrote {info['report']} ({info['format']}, charts: {', '.join(info['charts'])})")
    emit(data, as_json, "\n".join(lines), plane=h.geometry == "wedge")
    sys.stdout.flush()
