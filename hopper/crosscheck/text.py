"""The sweeps of hopper.crosscheck as text: the half-angle sweep's summary (sweep.summarise) and the sweep over outlet
sizes (outlets.run_outlet_sweep), for a terminal or as the docs' Markdown tables (`hopper crosscheck`, `--markdown`).
Every DEM point is labelled as a DEM result."""
from __future__ import annotations

import os

from hopper.flow.correlations import BEVERLOO_K_SPHERES


def _deg(x: float | None, fmt: str = "+.1f") -> str:
    return "n/a" if x is None else f"{format(x, fmt)}°"


def _value(value: float | None, error: float | None, scatter: float | None = None) -> str:
    """'x ± error' (3 decimals), with the seeds' scatter 's s' beside it where there are several seeds."""
    if value is None:
        return "n/a"
    return (f"{value:.3f}" + ("" if error is None else f" ± {error:.3f}")
            + ("" if scatter is None else f" (s {scatter:.3f})"))


def _points_table(s: dict, markdown: bool) -> list[str]:
    symbol = "B" if s["geometry"] == "wedge" else "d_o"
    head = ["half-angle", "particles", "seeds", "flow", "mass-flow index", f"V/√(g {symbol})", "wall time"]
    body = []
    for p in s["points"]:
        idx = _value(p["mass_flow_index"], p["index_error"], p["index_seed_scatter"])
        v = _value(p["dimensionless_discharge"], p["dimensionless_discharge_error"],
                   p["dimensionless_discharge_seed_scatter"])
        seeds = f"{p['members_with_flow_pattern']}/{len(p['seeds'])}"
        body.append([f"{p['half_angle']:g}°", str(p["particles"]), seeds, p["flow_pattern"] or "none", idx, v,
                     f"{p['wall_time']:.0f} s" + (f" ({p['reason']})" if p["reason"] else "")])
    return _table(head, body, markdown)


def _field_transition(s: dict, dem: dict) -> str:
    """The radial field's transition by the DEM's own criterion, and the DEM's minus it (like with like)."""
    ft = s["field_transition"]
    if ft["transition_angle"] is None:
        return f"none: {ft['transition_reason']}"
    text = (f"{ft['transition_angle']:.1f}° (the field's index over the same bands falls below "
            f"{s['mass_flow_threshold']:g})")
    if dem["transition_angle"] is not None:
        text += f"; DEM minus field {dem['transition_angle'] - ft['transition_angle']:+.1f}° (same criterion)"
    return text


def _like_with_like(row: dict) -> str:
    """One mass-flow point's DEM against the radial field on the same quantities (theory.field_comparison)."""
    err = f" ± {row['index_error']:.3f}" if row["index_error"] is not None else ""
    index = (f"index DEM {row['mass_flow_index']:.3f}{err}, field {row['field_index']:.3f} over the same bands"
             if row["field_index"] is not None else f"field index none: {row['field_index_reason']}")
    profile = (f"profile RMS(DEM − field, both 1 next to the axis) {row['profile_rms_difference']:.3f} ± "
               f"{row['profile_rms_difference_error']:.3f}" if row["profile_rms_difference"] is not None
               else f"profile: {row['profile_rms_difference_reason']}")
    return f"{index}; {profile}"


def format_summary(s: dict, output: str, markdown: bool = False) -> str:
    """The sweep for people (summary.json has every number); `markdown`: the points as the docs' table."""
    m, th, dem = s["material"], s["theory"], s["dem_transition"]
    lines = [f"material (calibrated)   φ = {m['phi']:.2f} ± {m['phi_error']:.2f}°, φ_w = {m['phi_w']:.2f} ± "
             f"{m['phi_w_error']:.2f}°, bulk density {m['bulk_density']:.4g} kg/m³"
             + (f"  (note: {m['calibration_message']})" if m["calibration_message"] else "")]
    table = _points_table(s, markdown)
    if markdown:
        lines[0] = "* " + " ".join(lines[0].split("  ")).replace("   ", " ").strip()
    lines += [""] + table + [""] if markdown else table
    start = len(lines)
    limit = (f"{th['mass_flow_limit']:.1f}°" + (f" (band {th['mass_flow_limit_band'][0]:.1f}-"
                                                 f"{th['mass_flow_limit_band'][1]:.1f}°)"
                                                 if th["mass_flow_limit_band"] else "")
             + (f"; {th['mass_flow_limit_reason']}" if th["mass_flow_limit_reason"] else "")
             if th["mass_flow_limit"] is not None else f"none: {th['mass_flow_limit_reason']}")
    diff = s["transition_differences"]
    interval = dem["transition_seed_interval"]
    transition = (f"{dem['transition_angle']:.1f}° (interpolated between {dem['transition_range'][0]:g}° and "
                  f"{dem['transition_range'][1]:g}°; "
                  + (f"seeds {interval[0]:.1f}-{interval[1]:.1f}°)" if interval is not None
                     else f"no seed interval: {dem['transition_seed_interval_reason']})")
                  if dem["transition_angle"] is not None else f"none: {dem['transition_reason']}")
    lines += [f"DEM transition          {transition} (mass flow if index >= {s['mass_flow_threshold']:g})",
              f"radial-field limit      {limit}",
              f"velocity limit          " + (f"{th['velocity_limit']:.1f}° (diagnostic)" if th["velocity_limit"]
                                             is not None else f"none: {th['velocity_limit_reason']}"),
              f"Arnold-McLean           " + (f"{th['arnold_mclean']:.1f}° (closed form)" if th["arnold_mclean"]
                                             is not None else f"none: {th['arnold_mclean_reason']}"),
              f"Jenike's chart          " + (f"{th['chart_limit']:.1f}° ± {th['chart_limit_error']:.1f}° (read from "
                                             f"{' and '.join(th['chart_limit_sources'])})" if th["chart_limit"]
                                             is not None else f"none: {th['chart_limit_reason']}"),
              f"field transition        {_field_transition(s, dem)}",
              f"DEM minus other criteria {_deg(diff['mass_flow_limit'])} (radial-field limit), "
              f"{_deg(diff['velocity_limit'])} (velocity limit), {_deg(diff['arnold_mclean'])} (Arnold-McLean), "
              f"{_deg(diff['chart_limit'])} (Jenike's chart): different criteria, not like with like"]
    if s["without_flow_pattern"]:
        lines.append("no flow pattern         " + ", ".join(f"{p['half_angle']:g}° seed {p['seed']} ({p['status']})"
                                                          for p in s["without_flow_pattern"])
                     + ": clogged, stalled or cut short, these runs are left out of the means and the transition")
    for row in s["field_comparison"]:
        lines.append(f"like with like {row['half_angle']:>5g}°  " + _like_with_like(row))
    for model, score in s["model_errors"].items():
        if score["rms_relative_error"] is None:
            lines.append(f"{model:<23} " + (f"does not apply: {score['reason']}" if score.get("reason") else
                                            "no DEM point in mass flow where it applies"))
        else:
            lines.append(f"{model:<23} RMS {100 * score['rms_relative_error']:.1f} %, max "
                         f"{100 * score['max_relative_error']:.1f} % against {score['points_scored']} DEM points in "
                         f"mass flow, with the size term (k = {BEVERLOO_K_SPHERES:g})")
    lines.append(f"wrote                   {os.path.join(output, 'points.csv')}, summary.json and the charts "
                 f"(this invocation: {s['wall_time']:.0f} s)")
    wall = sorted(p["wall_time"] for p in s["points"])
    lines.append(f"Wall time per point (DEM, median) {wall[len(wall) // 2]:.0f} s, longest {wall[-1]:.0f} s. "
                 f"Measured on {s['machine']}, {s['date']}.")
    if markdown:  # the lines under the table as a list, their labels run in
        lines[start:] = ["* " + " ".join(line.split()) for line in lines[start:]]
    return "\n".join(lines)


def format_outlet_summary(s: dict, output: str, markdown: bool = False) -> str:
    """The sweep over outlets for people: the points as a table, and per half-angle Beverloo's C_∞ and k fitted to
    them beside each continuum model's limit (hopper.crosscheck.beverloo_fit)."""
    m = s["material"]
    symbol = "B" if s["geometry"] == "wedge" else "D"
    head = ["half-angle", f"{symbol}/d", "particles", "seeds", "flow", "mass-flow index", f"V/√(g {symbol})",
            "wall time"]
    body = [[f"{p['half_angle']:g}°", f"{p['outlet_ratio']:g}", str(p["particles"]),
             f"{p['members_with_flow_pattern']}/{len(p['seeds'])}", p["flow_pattern"] or "none",
             _value(p["mass_flow_index"], p["index_error"], p["index_seed_scatter"]),
             _value(p["dimensionless_discharge"], p["dimensionless_discharge_error"],
                    p["dimensionless_discharge_seed_scatter"]), f"{p['wall_time']:.0f} s"] for p in s["points"]]
    lines = [f"material (calibrated)   φ = {m['phi']:.2f} ± {m['phi_error']:.2f}°, φ_w = {m['phi_w']:.2f} ± "
             f"{m['phi_w_error']:.2f}°; DEM points (not measurements), {s['fit_form']}", ""]
    lines += _table(head, body, markdown) + [""]
    lines += [line for line in (_stiffened(s, symbol), _work_raised(s, symbol)) if line]
    for f in s["fits"]:
        errors = "; ".join(f"{name} {_percent(e['off'])} → {_percent(e['on'])}" if name != "beverloo"
                           else f"{name} {_percent(e['on'])}" for name, e in f["model_errors"].items())
        lines.append(f"{f['half_angle']:g}° model errors across {symbol}/d (RMS, without → with the size term): "
                     f"{errors}")
        if f["c_infinity"] is None:
            lines.append(f"{f['half_angle']:g}°: no fit: {f['fit_reason']}")
            continue
        models = ", ".join(f"{name} {v['value']:.3f} ({100 * v['relative_difference']:+.0f} %)"
                           if v["value"] is not None else f"{name} n/a" for name, v in f["continuum_limits"].items())
        lines.append(f"{f['half_angle']:g}° ({'/'.join(f['flow_patterns'])} flow): C_∞ = {f['c_infinity']:.3f} ± "
                     f"{f['c_infinity_error']:.3f}, k = {f['beverloo_k']:.2f} ± {f['beverloo_k_error']:.2f} "
                     f"(χ²/dof {f['reduced_chi_squared']:.2g}, {f['points_fitted']} points); the models as D/d → ∞: "
                     f"{models}")
    lines.append(f"wrote {os.path.join(output, 'points.csv')}, summary.json and outlets.png (this invocation: "
                 f"{s['wall_time']:.0f} s). Measured on {s['machine']}, {s['date']}.")
    if markdown:
        lines = [("* " + line if line and not line.startswith("|") else line) for line in lines]
    return "\n".join(lines)


def _stiffened(s: dict, symbol: str) -> str:
    """The points whose contacts were stiffened to hold the static overlap (hopper.crosscheck.scenes.stiffen), or ""
    (none, or a summary written before the stiffness was recorded)."""
    keys = ("contact_stiffness", "wall_contact_stiffness")
    if "max_overlap" not in s:
        return ""
    raised = [f"{p['half_angle']:g}° at {symbol}/d {p['outlet_ratio']:g}: "
              + ", ".join(f"{key.removesuffix('_stiffness')} {p[key]:.3g}" for key in keys if p[key] != s[key])
              for p in s["points"] if any(p[key] != s[key] for key in keys)]
    if not raised:
        return ""
    return (f"stiffened to hold the estimated static overlap below {s['max_overlap']:g} d_min (--max-overlap; the "
            f"scene's stiffness: contact {s['contact_stiffness']:.3g}, wall_contact {s['wall_contact_stiffness']:.3g}): "
            + "; ".join(raised))


def _work_raised(s: dict, symbol: str) -> str:
    """The points whose work limit --max-particle-steps raised (hopper.crosscheck.scenes.allow_work), or ""."""
    raised = [f"{p['half_angle']:g}° at {symbol}/d {p['outlet_ratio']:g}" for p in s["points"]
              if p.get("max_particle_steps") is not None]
    if not raised:
        return ""
    return (f"work limit raised to {s['max_particle_steps']:.3g} particle-steps (--max-particle-steps) for: "
            + ", ".join(raised))


def _percent(score: dict) -> str:
    return "n/a" if score["rms_relative_error"] is None else f"{100 * score['rms_relative_error']:.0f} %"


def _table(head: list[str], body: list[list[str]], markdown: bool) -> list[str]:
    """A Markdown table, or columns aligned for a terminal (DEM points)."""
    if markdown:
        return (["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
                + ["| " + " | ".join(row) + " |" for row in body])
    widths = [max(len(h), *(len(row[i]) for row in body)) for i, h in enumerate(head)]
    return (["  ".join(h.rjust(w) for h, w in zip(head, widths)) + "  (DEM points)"]
            + ["  ".join(c.rjust(w) for c, w in zip(row, widths)) for row in body])
