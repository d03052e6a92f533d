"""Fixed chart margins (hopper/charts/layout.py): every label of the report's charts, and of the charts drawn on the
same margins, lies inside its figure and clear of the axes and of the other labels (nothing cut off, nothing drawn
over), with the legend under the axes where the report puts it there."""
from pathlib import Path

import numpy as np
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.transforms import Bbox

from hopper import report
from hopper.charts.boundary import boundary_chart
from hopper.charts.design import design_chart
from hopper.charts.layout import legend_below, single_axes
from hopper.charts.velocity import velocity_profile_figure
from hopper.design import run_design
from hopper.scene import default_scene, load

ROOT = Path(__file__).resolve().parents[2]


def _boxes(figure) -> dict:
    """The window extents (pixels) of the axes and of each label group of a drawn single-axes figure."""
    FigureCanvasAgg(figure).draw()
    r = figure.canvas.get_renderer()
    ax = figure.axes[0]

    def union(texts):
        boxes = [t.get_window_extent(r) for t in texts if t.get_visible() and t.get_text()]
        return Bbox.union(boxes) if boxes else None

    def shown(axis):  # the tick labels matplotlib draws: those of the ticks inside the view
        lo, hi = sorted(axis.get_view_interval())
        return [t for t, v in zip(axis.get_ticklabels(), axis.get_ticklocs()) if lo - 1e-9 * (hi - lo) <= v <=
                hi + 1e-9 * (hi - lo)]

    boxes = {"axes": ax.get_window_extent(r), "title": union([ax.title]), "x label": union([ax.xaxis.label]),
             "y label": union([ax.yaxis.label]), "x ticks": union(shown(ax.xaxis)), "y ticks": union(shown(ax.yaxis))}
    for i, legend in enumerate(figure.legends):
        boxes[f"figure legend {i}"] = legend.get_window_extent(r)
    return {name: box for name, box in boxes.items() if box is not None}


def _assert_laid_out(figure) -> None:
    boxes = _boxes(figure)
    inside = figure.bbox.padded(0.5)
    for name, box in boxes.items():
        assert inside.containsx(box.x0) and inside.containsx(box.x1), (name, box, figure.bbox)
        assert inside.containsy(box.y0) and inside.containsy(box.y1), (name, box, figure.bbox)
    names = list(boxes)
    for i, a in enumerate(names):
        for b in names[i + 1:]:
            assert not boxes[a].overlaps(boxes[b]), (a, b, boxes[a], boxes[b])


@pytest.fixture(scope="module")
def report_figures():
    return {key: fig for key, _, fig in report._figures(run_design(default_scene()))}


@pytest.mark.parametrize("key", report.CHART_KEYS)
def test_every_label_of_the_reports_charts_is_inside_and_clear(report_figures, key):
    _assert_laid_out(report_figures[key])


def test_a_tall_silos_charts_are_laid_out_too(tmp_path):
    """Four-character tick labels (heights to 36 m, stresses to 320 kPa): the cohesive-powder example in an 8 m ×
    25 m bin."""
    text = (ROOT / "examples" / "design-cohesive-powder.toml").read_text()
    scene = tmp_path / "tall.toml"
    scene.write_text(text.replace("bin_width = 1.0", "bin_width = 8.0").replace("bin_height = 2.0", "bin_height = 25.0"))
    figures = report._figures(run_design(load(str(scene))))
    assert len(figures) == 4
    for _, _, figure in figures:
        _assert_laid_out(figure)


def test_the_mass_flow_legend_sits_under_the_x_label(report_figures):
    boxes = _boxes(report_figures["mass_flow"])
    assert boxes["figure legend 0"].y1 < boxes["x label"].y0


def test_a_wedge_reports_charts_are_laid_out_too():
    _assert_laid_out(design_chart(35.0, "wedge", np.linspace(1.0, 60.0, 6), np.linspace(0.0, 30.0, 4)))
    _assert_laid_out(velocity_profile_figure(32.5, 17.25, 22.5, "wedge"))


def test_the_boundary_charts_four_curves_are_laid_out():
    _assert_laid_out(boundary_chart(phi_ws=np.arange(0.0, 40.01, 10.0)))


@pytest.mark.parametrize("entries, rows", [(3, 1), (4, 2), (7, 3)])
def test_a_legend_below_raises_the_axes_by_its_rows(entries, rows):
    figure, ax = single_axes(7.0, 5.0)
    for k in range(entries):
        ax.plot([0, 1], [k, k], label=f"line {k}")
    ax.set(xlabel="wall friction angle φ_w (degrees)", ylabel="hopper half-angle θ_w (degrees)", title="a chart")
    ax.legend()
    bottom = figure.subplotpars.bottom
    legend_below(figure, ncol=3)
    assert ax.get_legend() is None and len(figure.legends) == 1
    assert figure.subplotpars.bottom > bottom
    _assert_laid_out(figure)
    boxes = _boxes(figure)
    assert boxes["figure legend 0"].y1 < boxes["x label"].y0
    assert len({round(t.get_window_extent().y0) for t in figure.legends[0].get_texts()}) == rows


def test_a_legend_below_without_entries_leaves_the_figure_as_it_was():
    figure, ax = single_axes(7.0, 5.0)
    ax.plot([0, 1], [0, 1])
    bottom = figure.subplotpars.bottom
    legend_below(figure)
    assert figure.subplotpars.bottom == bottom and not figure.legends
