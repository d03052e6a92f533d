"""CLI: `hopper design [SCENE.toml]`, the main job: one hopper, one material, only the models it needs, one report."""
import click

from hopper.cli import options as opt
from hopper.cli.app import document, emit, main


def _ms(seconds: float) -> str:
    return f"{seconds * 1e3:.1f} ms" if seconds < 1 else f"{seconds:.2f} s"


FLOW_PATTERN_NOT_ASKED = "not asked (analysis.flow_pattern = false)"


def summary_lines(design) -> list[tuple[str, str]]:
    """(section, text) lines of the summary: flow pattern and margin, discharge by every model with their spread,
    peak wall stress and where, switch stress, outlet, regime checks, time per step."""
    out = []
    steps = design.steps
    if "flow_pattern" in steps:
        r = steps["flow_pattern"].result
        if r["mass_flow_limit"] is not None:
            word = "inside" if r["margin"] >= 0 else "beyond"
            despite = "although " if r["flow_pattern"] != "mass" and r["margin"] >= 0 else ""
            text = (f"{r['flow_pattern']} flow: {despite}{abs(r['margin']):.2f}° {word} the mass-flow limit "
                    f"{r['mass_flow_limit']:.2f}°" + (f" (±{r['margin_error']:.3g}°)" if r["margin_error"] is not None
                                                      else "") + (f"; {r['reason']}" if r["reason"] else ""))
        else:
            text = f"{r['flow_pattern']} flow" + (f": {r['reason']}" if r["reason"] else "")
        out.append(("flow pattern", f"{text} [{steps['flow_pattern'].model}]"))
    elif not design.scene.analysis["flow_pattern"]:
        out.append(("flow pattern", FLOW_PATTERN_NOT_ASKED))
    if "discharge" in steps:
        r = steps["discharge"].result
        cone = design.scene.hopper.geometry == "cone"
        unit, symbol = ("kg/s", "V/√(g d_o)") if cone else ("kg/(s·m)", "V/√(g B)")
        parts = [f"{x['model']} {x['mass_flow_rate']:.4g} {unit} ({symbol} = {x['dimensionless_discharge']:.3f})"
                 if x["applies"] else f"{x['model']}: does not apply" for x in r["results"]]
        spread = f"; spread ×{r['spread']:.2f} (largest over smallest)" if r["spread"] is not None else ""
        rec = r.get("recommended")
        if rec and rec["model"] is not None:
            lo, hi = rec["mass_flow_rate_band"]
            out.append(("discharge", f"recommended {rec['model']} {rec['mass_flow_rate']:.4g} {unit}, band "
                                     f"{lo:.4g}–{hi:.4g} {unit} (± {100 * rec['relative_error']:.1f} %): {rec['reason']}"))
        out.append(("discharge", f"no rate: {r['reason']}" if r["reason"] else "; ".join(parts) + spread))
        out += [("discharge", f"caveat: {c}") for c in dict.fromkeys(c for x in r["results"] for c in x["caveats"])]
    if "wall_loads" in steps:
        r = steps["wall_loads"].result
        text = (f"peak wall normal stress {r['peak_wall_normal_stress']:.4g} kPa at {r['peak_height']:.3g} m above "
                f"{r['peak_height_datum']} ({r['peak_region']}" + (f", {r['peak_model']})" if r.get("peak_model")
                                                                    else ")")
                + ("" if "phi_w_stress" not in r else f" with φ_w = {r['phi_w']:.4g}° ({r['phi_w_source']})"))
        if r["switch_stress"] is not None:
            text += (f"; switch stress {r['switch_stress']:.4g} kPa at the transition "
                     f"({r['switch_stress_radial']:.4g} kPa with the radial field's ratio)")
        out.append(("wall loads", f"{text} [{steps['wall_loads'].model}]"))
    if "outlet" in steps:
        r = steps["outlet"].result
        if r["min_outlet"] is not None:
            text = (f"flow factor {r['flow_factor']:.4g}, critical stress {r['critical_stress']:.4g} kPa, minimum "
                    f"outlet {r['min_outlet']:.4g} m: the outlet {design.scene.hopper.outlet:g} m "
                    + ("does not arch" if design.scene.hopper.outlet >= r["min_outlet"] else "ARCHES"))
        elif r["rathole_diameter"] is not None:
            text = f"critical rathole diameter {r['rathole_diameter']:.4g} m (funnel flow)" + (
                f"; wider than the bin's {r['bin_width']:g} m: any rathole that fits in the bin is stable (design it "
                "for mass flow)" if r["rathole_diameter"] > r["bin_width"] else "")
        else:
            text = r["min_outlet_reason"] if r["flow_pattern"] == "mass" else r["rathole_diameter_reason"]
        out.append(("outlet", text))
    if "funnel_flow" in steps:
        r = steps["funnel_flow"].result
        contact = (r["wall_contact_reason"] if r["wall_contact_height"] is None
                   else f"the flowing zone reaches the wall at {r['wall_contact_height']:.3g} m")
        out.append(("funnel-flow field", f"{contact} [{steps['funnel_flow'].model}]"))
    if "regime" in steps:
        r = steps["regime"].result
        if r["shear_rate"] is None:
            out.append(("regime", r["reason"]))
        else:
            checks = ", ".join(f"{c['name'].replace('_', ' ')} "
                               + ("" if c["value"] is None else f"{c['value']:.3g} ")
                               + ("" if c.get("stokes_number") is None else
                                  f"(= 9 × the Stokes number {c['stokes_number']:.3g}: one group) ") + c["verdict"]
                               for c in r["checks"])
            out.append(("regime", f"γ̇ ≈ {r['shear_rate']:.3g} 1/s at the outlet: {checks}"
                                  + ("" if r["trusted"] else f"; {r['reason']}")))
            for c in r["checks"]:
                if c["verdict"] in ("fails", "caution"):
                    out.append((f"  {c['name'].replace('_', ' ')}", c["consequence"]))
    if "dem" in steps:
        r = steps["dem"].result
        unit = "kg/s" if design.scene.hopper.geometry == "cone" else "kg/(s·m)"
        rate = ("no rate" if r["mass_flow_rate"] is None else
                f"{r['mass_flow_rate']:.4g} ± {r['mass_flow_rate_error']:.2g} {unit}")
        out.append(("DEM", f"{rate} (DEM, {r['particles']} particles), {r['flow_pattern']} flow, {r['status']}"))
    for name, reason in design.skipped.items():
        out.append((name.replace("_", " "), f"not answered: {reason}"))
    out.append(("time per step", ", ".join(f"{n.replace('_', ' ')} {_ms(s.seconds)}" for n, s in steps.items())
                + f"; total {_ms(sum(s.seconds for s in steps.values()))}"))
    return out


@main.command("design")
@click.argument("scene_file", required=False, type=click.Path(dir_okay=False))
@click.option("--report", "report", default=None, metavar="FILE",
              help="write the design report: FILE.html (one self-contained page) or FILE.md (PNGs beside it)")
@opt.JSON
def design_command(scene_file: str | None, report: str | None, as_json: bool) -> None:
    """Design one hopper from a scene file (TOML; the built-in glass-bead cone without one): flow pattern and its
    margin, discharge by every applicable model, wall loads, outlet, regime checks, and a report."""
    import sys

    from hopper.cli import progress
    from hopper.design import run_design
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
