"""The design report of `hopper design --report FILE`: one self-contained HTML page (charts embedded as PNG data,
no network access) or Markdown with the PNGs in a folder beside it. Inputs, results, the mass-flow chart with this
design marked, the wall-stress profile, the velocity profile, the discharge against half-angle, and the assumptions
and sources of each model."""
from __future__ import annotations

import base64
import html
import io
import json
import os
from pathlib import Path

from hopper import __version__
from hopper.design import FLOW_PATTERN_NOT_ASKED, summary_lines
from hopper.errors import HopperError, InvalidInput
from hopper.files import check_directory, check_output, write_text, write_together

REPORT_FORMATS = {".html": "html", ".md": "markdown"}
#: the charts a report can hold (_figures), by key: a Markdown report writes KEY.png beside it
CHART_KEYS = ("mass_flow", "wall_stress", "velocity", "discharge")

ASSUMPTIONS = {
    "flow_pattern": "Jenike's conical criterion: mass flow up to the largest half-angle with a radial stress field "
                    "(docs/reference.md §3.1); Arnold–McLean's closed form where it decides (§3.1); no plane-flow "
                    "criterion from the radial field (§3.3)",
    "discharge": "mcjs: the radial field with inertia averaged over the section (§9); hour-glass: Davidson & "
                 "Nedderman, smooth walls (§4.3, recalled assumptions); Johanson (1965) (§4.4, recalled); Beverloo "
                 "(1961) with the Rose–Tanaka factor (§4.1–4.2); the size term D − k d in every model where the particle "
                 "diameter is known (§4.8); the recommended rate and its band from the models' measured errors "
                 "against DEM (§4.9)",
    "wall_loads": "radial stress field σ_n = ρ_b g r N_w (§2.4); slice method with the passive wall ratio F (§5, "
                  "§6.2); EN 1991-4's filling load F_f on the slice (§6.4), alone in the hopper in funnel flow; "
                  "Janssen in the bin with Jaky's K0 (§6.6)",
    "outlet": "Jenike's flow factor from the radial field (§12.1), H(θ) (§12.2), critical outlet (§12.3), rathole "
              "function (§12.4)",
    "funnel_flow": "Nedderman & Tüzün's kinematic model, B from the scene (§7)",
    "regime": "dimensional analysis of Brennen (2005) §13.3 and §13.6: Campbell's stiffness parameter, the critical "
              "solids fraction, the Bagnold and Stokes numbers at the outlet (hopper/regime.py)",
    "dem": "soft-particle DEM (§11); DEM values, not measurements",
}


def check_report(path: str) -> str:
    """The format of a report path (.html or .md), checked before any work; Markdown also needs its image folder."""
    fmt = check_output(path, REPORT_FORMATS, "report")
    if fmt == "markdown":
        check_directory(_image_folder(path), "report images")
    return fmt


def report_files(path: str) -> list[str]:
    """Every file the report at `path` may write: the page and, for Markdown, the PNGs of CHART_KEYS beside it."""
    if check_report(path) == "html":
        return [path]
    return [path] + [os.path.join(_image_folder(path), f"{key}.png") for key in CHART_KEYS]


def _image_folder(path: str) -> str:
    p = Path(path)
    return str(p.with_name(p.stem + "_files"))


#: the mass-flow chart's samples of φ_w besides the design's own (`mass_flow_wall_angles`)
MASS_FLOW_SAMPLES = 5


def mass_flow_wall_angles(phi: float, wall_angle: float):
    """The wall friction angles (deg) at which the report's mass-flow chart finds the limit: MASS_FLOW_SAMPLES from
    0 to top = min(0.9 φ, 40°) at top · sin(π k / (2 (n − 1))), closer together towards the top, where the boundary
    bends (the limit falls ever faster as φ_w approaches φ), and the design's own φ_w, whose limit the design has
    already found.

    Drawn through these, the boundary lies closer to the true curve (a polyline through 49 limits) than through the
    7 evenly spaced angles the chart had, for fewer new limits (5, not 6, for the default design, whose φ_w = 15° was
    one of the 7). Measured (2026-12-21, φ = 25°, 27°, 32°, 40°, the design's φ_w anywhere on a 25-point grid): at most
    0.62, 1.15, 1.41, 1.39 px off at the report's 80 dpi, against 0.71, 1.31, 1.67, 1.61 px for the 7."""
    import numpy as np

    top = min(0.9 * phi, 40.0)
    angles = top * np.sin(np.linspace(0.0, 0.5 * np.pi, MASS_FLOW_SAMPLES))
    angles[-1] = top  # sin(π/2) is 1 to round-off only
    return np.unique(np.append(angles, wall_angle)) if 0.0 < wall_angle < top else angles


def _figures(design) -> list[tuple[str, str, object]]:
    """(key, caption, Figure) of the report's charts; a chart that does not apply is left out."""
    import numpy as np

    from hopper.charts.discharge import discharge_chart
    from hopper.charts.layout import legend_below
    from hopper.flow import MODELS

    scene = design.scene
    m, h = scene.material, scene.hopper
    figures = []
    if not h.flat_bottom:
        if h.geometry == "cone":
            from hopper.charts.boundary import boundary_chart

            fig = boundary_chart((m.phi,), mass_flow_wall_angles(m.phi, m.wall_angle), "cone")
            caption = "Mass-flow boundary (radial field, Arnold–McLean dashed) with this design marked"
        else:
            from hopper.charts.design import design_chart

            fig = design_chart(m.phi, "wedge", np.linspace(1.0, 60.0, 30), np.linspace(0.0, min(0.9 * m.phi, 40),
                                                                                         21))
            caption = ("Flow-factor chart of plane flow with Jenike's plane-flow mass-flow line (the radial field "
                       "gives none), this design marked")
        fig.axes[0].plot([m.wall_angle] if h.geometry == "cone" else [h.half_angle],
                         [h.half_angle] if h.geometry == "cone" else [m.wall_angle], "*", color="k", markersize=14,
                         label="this design")
        legend_below(fig)  # a legend inside covered the chart's FUNNEL FLOW label
        figures.append(("mass_flow", caption, fig))
    step = design.ran.get("wall_loads")
    loads = None if step is None else step.profile
    if loads is not None:  # the profile the design's wall loads were read from (None outside mass flow)
        from hopper.charts.walls import wall_stress_figure

        figures.append(("wall_stress", "Wall normal stress along the hopper and the bin"
                        + ("" if "flow_pattern" in design.steps else f"; the flow pattern: {FLOW_PATTERN_NOT_ASKED}"),
                        wall_stress_figure(loads)))
    if not h.flat_bottom:
        from hopper.charts.velocity import velocity_profile_figure

        try:
            figures.append(("velocity", "Radial velocity profile f(θ)/f(0) of the radial field across the hopper",
                            velocity_profile_figure(m.phi, m.wall_angle, h.half_angle, h.geometry)))
        except HopperError:
            pass
    half_angles = np.arange(3.0, 60.01, 3.0)
    chart = discharge_chart((m.phi,), m.wall_angle, h.geometry, half_angles, MODELS, h.outlet, m.particle_diameter)
    if not h.flat_bottom:
        chart.figure.axes[0].axvline(h.half_angle, color="k", linestyle=":", label="this design")
        chart.figure.axes[0].legend(fontsize="small", ncol=2)
    figures.append(("discharge", "Dimensionless discharge against half-angle, every model", chart.figure))
    return figures


#: zlib's level for the report's PNGs: the same pixels as PIL's default (zlib's 6), encoded in 27 ms instead of 40 ms
#: for the default design's four charts (3.7–9.1 ms a chart instead of 6.5–12.7 ms), 1.5 % more bytes (155 kB
#: instead of 153 kB); measured 2026-12-21, five encodings each
PNG_COMPRESS_LEVEL = 1


def _png(figure) -> bytes:
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    FigureCanvasAgg(figure)
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=80, pil_kwargs={"compress_level": PNG_COMPRESS_LEVEL})
    return buffer.getvalue()


def write_report(design, path: str) -> dict:
    """Write the report to `path` (.html or .md); returns what was written."""
    fmt = check_report(path)
    figures = [(key, caption, _png(fig)) for key, caption, fig in _figures(design)]
    data = design.to_dict()
    title = f"hopper design: {design.scene.material.name or design.scene.path}"
    if fmt == "html":
        write_text(path, _html(title, design, data, figures), "report")
        return {"report": path, "format": "html", "charts": [k for k, _, _ in figures]}
    folder = _image_folder(path)
    targets = [os.path.join(folder, f"{key}.png") for key, _, _ in figures]
    names = [os.path.relpath(target, os.path.dirname(os.path.abspath(path))) for target in targets]
    page = _markdown(title, design, data, figures, names).encode("utf-8")
    try:
        os.makedirs(folder, exist_ok=True)
    except OSError as exc:
        raise InvalidInput(f"report images {folder!r}: {exc.strerror or exc}") from None
    write_together({**{target: png for target, (_, _, png) in zip(targets, figures)}, path: page}, "report")
    return {"report": path, "format": "markdown", "charts": [k for k, _, _ in figures]}


def _inputs(design) -> list[tuple[str, str]]:
    d = design.scene.to_dict()
    return [(k, "" if v is None else json.dumps(v, ensure_ascii=False) if isinstance(v, (list, dict)) else str(v))
            for k, v in d.items()]


def _html(title: str, design, data: dict, figures) -> str:
    e = html.escape
    parts = [f"<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'><title>{e(title)}</title>",
             "<style>body{font-family:sans-serif;max-width:1000px;margin:2em auto;color:#222}"
             "table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:3px 8px;text-align:left}"
             "img{max-width:100%;display:block;margin:1em 0}.caption{color:#555;font-size:90%}</style></head><body>",
             f"<h1>{e(title)}</h1>", f"<p>hopper {e(__version__)} — every number with the model that "
             "produced it, its stated error and its time.</p>", "<h2>Results</h2><table id='results'>"]
    for section, text in summary_lines(design):
        parts.append(f"<tr><th>{e(section)}</th><td>{e(text)}</td></tr>")
    parts.append("</table><h2>Charts</h2>")
    for key, caption, png in figures:
        data64 = base64.b64encode(png).decode("ascii")
        parts.append(f"<figure><img id='chart-{key}' class='chart' alt='{e(caption)}' "
                     f"src='data:image/png;base64,{data64}'><figcaption class='caption'>{e(caption)}</figcaption>"
                     "</figure>")
    parts.append("<h2>Inputs</h2><table id='inputs'>")
    for key, value in _inputs(design):
        parts.append(f"<tr><th>{e(key)}</th><td>{e(value)}</td></tr>")
    parts.append("</table><h2>Assumptions and sources</h2><ul>")
    for name, step in design.ran.items():
        parts.append(f"<li><b>{e(name.replace('_', ' '))}</b> ({e(step.model)}): {e(ASSUMPTIONS.get(name, ''))}</li>")
    parts.append("</ul><p>The equations and their sources: docs/reference.md in the hopper repository.</p>")
    parts.append("<script>for (const img of document.querySelectorAll('img.chart')) {"
                 "const r = img.getBoundingClientRect();"
                 "img.dataset.rect = [r.left, r.top, r.width, r.height].map(Math.round).join(',');}</script>")
    parts.append("</body></html>")
    return "\n".join(parts)


def _markdown(title: str, design, data: dict, figures, names) -> str:
    lines = [f"# {title}", "", f"hopper {__version__}: every number with the model that produced it, its "
             "stated error and its time.", "", "## Results", "", "| | |", "|---|---|"]
    lines += [f"| {section} | {text.replace('|', '/')} |" for section, text in summary_lines(design)]
    lines += ["", "## Charts", ""]
    lines += [f"![{caption}]({name})\n\n*{caption}*\n" for (key, caption, _), name in zip(figures, names)]
    lines += ["## Inputs", "", "| key | value |", "|---|---|"]
    lines += [f"| {k} | {v.replace('|', '/')} |" for k, v in _inputs(design)]
    lines += ["", "## Assumptions and sources", ""]
    lines += [f"* **{n.replace('_', ' ')}** ({step.model}): {ASSUMPTIONS.get(n, '')}" for n, step in design.ran.items()]
    lines += ["", "The equations and their sources: docs/reference.md in the hopper repository."]
    return "\n".join(lines) + "\n"

