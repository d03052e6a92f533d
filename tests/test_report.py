"""The design report (hopper/report.py): Markdown with its PNGs, and the self-contained HTML page opened in a real
headless browser (Debian's chromium): the title and the main numbers in the DOM, the charts drawn where the page
puts them (non-blank image regions in a screenshot), and no request for anything outside the file."""
import os
import re
import shutil
import subprocess

import matplotlib.image as mpimg
import numpy as np
import pytest
from click.testing import CliRunner

from hopper.cli import main
from hopper.design import run_design
from hopper.scene import default_scene

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync", "--hide-scrollbars",
         "--window-size=1200,6000"]


def test_markdown_report_has_its_charts_beside_it(tmp_path):
    out = tmp_path / "report.md"
    r = CliRunner().invoke(main, ["design", "--report", str(out)])
    assert r.exit_code == 0, r.output
    text = out.read_text()
    images = re.findall(r"!\[[^\]]*\]\(([^)]+)\)", text)
    assert len(images) == 4 and "mass-flow limit" in text
    for image in images:
        assert (tmp_path / image).read_bytes()[:4] == b"\x89PNG"


def test_a_report_without_the_flow_pattern_says_it_was_not_asked(tmp_path):
    """analysis.flow_pattern = false: the report is written and says the flow pattern was not asked, in its
    results and beside the wall loads (which would otherwise have used the answer)."""
    scene = tmp_path / "scene.toml"
    scene.write_text('[material]\nphi = 30.0\nphi_w = 12.0\nbulk_density = 1500.0\n[hopper]\ngeometry = "cone"\n'
                     'half_angle = 15.0\noutlet = 0.1\nbin_width = 0.5\nbin_height = 1.0\n[analysis]\n'
                     'flow_pattern = false\ndischarge = false\nregime = false\n')
    out = tmp_path / "report.md"
    r = CliRunner().invoke(main, ["design", str(scene), "--report", str(out)])
    assert r.exit_code == 0, r.output
    text = out.read_text()
    assert "| flow pattern | not asked (analysis.flow_pattern = false) |" in text
    assert "Wall normal stress along the hopper and the bin; the flow pattern: not asked" in text


def test_the_report_draws_the_wall_loads_the_design_computed(tmp_path, monkeypatch):
    """The wall-stress chart is the design's own profile (its wall-loads step), drawn, not solved again: with the
    solver gone after the design ran, the report still draws it, point for point the step's profile."""
    from hopper import report
    from hopper.stress import walls

    design = run_design(default_scene())
    profile = design.steps["wall_loads"].profile
    assert design.steps["wall_loads"].peak.stress == pytest.approx(
        float(max(profile.wall_normal_kpa.max(), profile.slice_wall_normal_kpa.max())))

    def solved_again(*args, **kwargs):
        raise AssertionError("the report solved the wall loads again")

    monkeypatch.setattr(walls, "wall_loads", solved_again)
    figures = {key: fig for key, _, fig in report._figures(design)}
    line = figures["wall_stress"].axes[0].get_lines()[0]
    np.testing.assert_allclose(line.get_xdata(), profile.wall_normal_kpa[np.asarray(profile.region) == "hopper"])


def test_the_report_draws_each_chart_once(tmp_path, monkeypatch):
    """Saving a chart draws it once: no measuring pass of a layout engine (constrained layout drew every chart
    twice, docs/benchmarks.md "Start-up")."""
    from matplotlib.figure import Figure

    from hopper.report import write_report

    drawn, draw = [], Figure.draw

    def counted(self, renderer):
        drawn.append(id(self))
        return draw(self, renderer)

    monkeypatch.setattr(Figure, "draw", counted)
    written = write_report(run_design(default_scene()), str(tmp_path / "report.html"))
    assert len(written["charts"]) == 4 and len(drawn) == 4 and len(set(drawn)) == 4


def test_a_report_path_that_cannot_be_written_is_refused_before_the_work(tmp_path, user_error):
    user_error(CliRunner().invoke(main, ["design", "--report", str(tmp_path / "r.pdf")]), "extension")
    user_error(CliRunner().invoke(main, ["design", "--report", str(tmp_path / "missing" / "r.html")]), "directory")


def test_a_full_disk_leaves_no_half_markdown_report(tmp_path, monkeypatch, user_error):
    """The disk fills up as the page is written, after the charts: one line, exit 2, and neither the page nor a
    chart left (the PNGs used to stay without their page)."""
    import builtins
    import errno

    from hopper import files

    class Full:
        def __init__(self, fh):
            self.fh = fh

        def __enter__(self):
            return self

        def __exit__(self, *exc):
            self.fh.close()

        def write(self, data):
            if data[:2] in ("# ", b"# "):  # the page, not a PNG
                raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
            return self.fh.write(data)
    monkeypatch.setattr(files, "open", lambda *a, **k: Full(builtins.open(*a, **k)), raising=False)
    user_error(CliRunner().invoke(main, ["design", "--report", str(tmp_path / "r.md")]), "No space left")
    assert not (tmp_path / "r.md").exists() and not list(tmp_path.rglob("*.png")) and not list(
        tmp_path.rglob(".*"))


@pytest.mark.parametrize("name", ["r.md", "r.html"])
def test_a_non_finite_result_writes_no_report(tmp_path, monkeypatch, user_error, name):
    from hopper import design
    to_dict = design.Design.to_dict
    monkeypatch.setattr(design.Design, "to_dict", lambda self: {**to_dict(self), "bulk_density": float("nan")})
    user_error(CliRunner().invoke(main, ["design", "--report", str(tmp_path / name)]), "nan")
    assert os.listdir(tmp_path) == []


def test_the_report_never_replaces_its_scene(tmp_path, user_error):
    scene = tmp_path / "design.html"
    shutil.copy(os.path.join(os.path.dirname(__file__), "..", "examples", "design-glass-beads-cone.toml"), scene)
    text = scene.read_bytes()
    user_error(CliRunner().invoke(main, ["design", str(scene), "--report", str(scene)]), "is the input")
    assert scene.read_bytes() == text


@pytest.mark.skipif(CHROMIUM is None and os.environ.get("CI") != "true",
                    reason="no chromium here (.ci/run installs Debian's chromium)")
def test_html_report_in_a_headless_browser(tmp_path):
    assert CHROMIUM, "chromium is missing: .ci/run installs it with apt-get"
    from hopper.report import write_report

    design = run_design(default_scene())
    page = tmp_path / "report.html"
    write_report(design, str(page))
    html = page.read_text()
    assert "http://" not in html and "https://" not in html  # self-contained: nothing to fetch
    profile = ["--user-data-dir=" + str(tmp_path / "profile")]
    dom = subprocess.run([CHROMIUM, *FLAGS, *profile, "--dump-dom", page.as_uri()], capture_output=True, text=True,
                         timeout=120).stdout
    assert "<title>hopper design: glass beads</title>" in dom
    flow = design.steps["flow_pattern"]
    assert f"{flow.mass_flow_limit:.2f}°" in dom and "mass flow" in dom
    assert f"{design.steps['wall_loads'].profile.switch_stress_kpa:.4g} kPa" in dom
    rects = [tuple(map(int, r.split(","))) for r in re.findall(r'data-rect="([\d,.-]+)"', dom)]
    assert len(rects) == 4
    shot = tmp_path / "shot.png"
    subprocess.run([CHROMIUM, *FLAGS, *profile, f"--screenshot={shot}", page.as_uri()], capture_output=True,
                   timeout=120, check=True)
    image = mpimg.imread(shot)[..., :3]
    for left, top, width, height in rects:
        region = image[top:top + height, left:left + width]
        assert region.size and region.std() > 0.05, (left, top, width, height)  # drawn, not blank
        assert np.mean(region < 0.5) > 0.005  # dark lines and text of a chart


def test_the_mass_flow_chart_legend_covers_none_of_the_chart(tmp_path):
    """The legend of the report's mass-flow boundary sits under the plot: it overlaps neither its FUNNEL FLOW label
    nor the axes (it used to be drawn over the label)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    from hopper import report
    figures = {key: fig for key, _, fig in report._figures(run_design(default_scene()))}
    fig = figures["mass_flow"]
    FigureCanvasAgg(fig).draw()
    renderer = fig.canvas.get_renderer()
    ax = fig.axes[0]
    legends = [fig.legends[0]] if fig.legends else [ax.get_legend()]
    box = legends[0].get_window_extent(renderer)
    label = next(t for t in ax.texts if t.get_text() == "FUNNEL FLOW").get_window_extent(renderer)
    assert not box.overlaps(label) and not box.overlaps(ax.get_window_extent(renderer))


@pytest.mark.parametrize("phi", [32.0, 40.0])
@pytest.mark.parametrize("frac", [0.1, 0.37, 0.62, 0.85])
def test_the_mass_flow_chart_samples_follow_the_boundary_closer_than_seven_even_ones(phi, frac):
    """The report's mass-flow boundary, drawn through `mass_flow_wall_angles` (five angles closer together where it
    bends, and the design's own φ_w), lies closer to the boundary through 49 limits than one through 7 evenly
    spaced angles, and passes through the design's φ_w (φ ≥ 30°: the limits come from the cheap descent search)."""
    from hopper.report import mass_flow_wall_angles
    from hopper.stress.limits import critical_half_angle

    top = min(0.9 * phi, 40.0)
    dense = np.linspace(0.0, top, 49)
    truth = np.array([critical_half_angle(phi, float(w)) for w in dense])

    def off(angles):
        limits = np.array([critical_half_angle(phi, float(w)) for w in angles])
        return np.max(np.abs(np.interp(dense, angles, limits) - truth))

    angles = mass_flow_wall_angles(phi, frac * phi)
    assert angles[0] == 0.0 and angles[-1] == top and np.any(angles == frac * phi)
    assert np.all(np.diff(angles) > 0)
    assert off(angles) < off(np.linspace(0.0, top, 7))


def test_the_mass_flow_chart_of_the_default_design_finds_five_new_limits():
    """Speed (issue 22): the chart reuses the limit the design found at its φ_w and finds five more, not six (the
    seven evenly spaced angles it had); each costs 0.04–0.08 s at φ = 25°, where the bisection finds them."""
    from hopper import report
    from hopper.stress import limits

    limits.existence_limit.cache_clear()
    design = run_design(default_scene())
    before = limits._existence_limit.cache_info().misses
    report._figures(design)
    assert limits._existence_limit.cache_info().misses - before == 5
