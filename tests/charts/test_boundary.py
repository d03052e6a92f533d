"""`hopper chart boundary`: the figure's curves and labels, and the image the command writes."""
import numpy as np
import pytest
from click.testing import CliRunner

from hopper.charts.boundary import boundary_chart
from hopper.cli import main
from hopper.stress.jenike_chart import chart_limit, chart_lines
from hopper.stress.limits import arnold_mclean_half_angle, critical_half_angle


def test_curves_are_the_limits_and_the_regions_are_labelled():
    figure = boundary_chart(phis=(30.0, 40.0), phi_ws=[0.0, 15.0, 35.0])
    ax = figure.axes[0]
    assert ax.get_xlabel().startswith("wall friction angle") and ax.get_ylabel().startswith("hopper half-angle")
    texts = {t.get_text() for t in ax.texts}
    assert {"MASS FLOW", "FUNNEL FLOW"} <= texts
    solid, dashed = ax.lines[0], ax.lines[1]
    assert solid.get_linestyle() == "-" and dashed.get_linestyle() == "--"
    assert solid.get_ydata()[1] == pytest.approx(critical_half_angle(30.0, 15.0))
    assert dashed.get_ydata()[1] == pytest.approx(arnold_mclean_half_angle(30.0, 15.0))
    assert np.isnan(solid.get_ydata()[2])      # φ_w = 35° ≥ φ = 30°: no curve
    assert tuple(figure.get_size_inches()) == (7.0, 5.0)


def test_a_wedge_draws_jenikes_plane_flow_lines(tmp_path):
    """The wedge's radial field gives no plane-flow limit: the chart draws Jenike's plane-flow lines (Schulze), which
    pass through the chart reading at φ = 40°, φ_w = 20° (34.9°)."""
    figure = boundary_chart(phis=(40.0,), phi_ws=(10.0, 20.0), geometry="wedge")
    x, y = figure.axes[0].lines[0].get_data()
    assert list(x) == [10.0, 20.0] and y[1] == chart_limit(40.0, 20.0, "wedge").critical_half_angle
    assert len(figure.axes[0].lines) == 1 and "plane flow" in figure.axes[0].get_title()
    corner = next(c for c in chart_lines("wedge") if c.phi == 40.0)  # turns horizontal at 37.06°: drawn down to 0
    x, y = boundary_chart(phis=(40.0,), geometry="wedge").axes[0].lines[0].get_data()
    k = list(x).index(corner.phi_w[-1])
    assert (x[k + 1], y[k], y[k + 1]) == (corner.phi_w[-1], corner.theta[-1], 0.0)
    result = CliRunner().invoke(main, ["chart", "boundary", "-o", str(tmp_path / "w.png"), "--geometry", "wedge"])
    assert result.exit_code == 0 and (tmp_path / "w.png").exists()


def test_command_writes_a_png_of_the_stated_size(tmp_path):
    out = tmp_path / "boundary.png"
    result = CliRunner().invoke(main, ["chart", "boundary", "-o", str(out), "--phi", "40", "--phi-w", "0:20:10"])
    assert result.exit_code == 0, result.output
    data = out.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    width, height = int.from_bytes(data[16:20], "big"), int.from_bytes(data[20:24], "big")
    assert (width, height) == (840, 600)


def test_bad_extension_exits_2_with_one_line(tmp_path):
    result = CliRunner().invoke(main, ["chart", "boundary", "-o", str(tmp_path / "b.jpg"), "--phi", "40"])
    assert result.exit_code == 2 and len(result.output.strip().splitlines()) == 1
