"""`hopper chart discharge`: curves equal the models, measured points are overlaid and scored."""
import json

import numpy as np
import pytest
from click.testing import CliRunner

from hopper.charts.discharge import discharge_chart
from hopper.cli import main
from hopper.flow.discharge import dimensionless
from hopper.flow.measured import MeasuredPoint

SYNTHETIC = [MeasuredPoint(10.0, 1.5, "synthetic, made in this test"), MeasuredPoint(20.0, 1.2, "synthetic, made in this test")]


def test_curves_labels_and_scores():
    chart = discharge_chart(phis=(20.0, 25.0), half_angles=[10.0, 20.0, 30.0], points=SYNTHETIC)
    ax = chart.figure.axes[0]
    assert ax.get_xlabel().startswith("hopper half-angle") and "V/√(g d_o)" in ax.get_ylabel()
    mcjs = [line for line in ax.lines if line.get_label().startswith("mcjs, φ = 25°")][0]
    assert mcjs.get_ydata()[1] == pytest.approx(dimensionless("mcjs", "cone", 25.0, 15.0, 20.0))
    score = {s.model: s for s in chart.scores}["mcjs (φ = 25°)"]
    errors = [(dimensionless("mcjs", "cone", 25.0, 15.0, p.half_angle_deg) - p.dimensionless_discharge)
              / p.dimensionless_discharge for p in SYNTHETIC]
    assert score.rms_relative_error == pytest.approx(np.sqrt(np.mean(np.square(errors))))
    assert score.max_relative_error == pytest.approx(max(map(abs, errors)))
    assert len(chart.scores) == 6        # three models (no beverloo without a particle size) × two φ
    assert tuple(chart.figure.get_size_inches()) == (7.5, 5.0)


def test_command_overlays_a_csv_and_prints_scores(tmp_path):
    points = tmp_path / "points.csv"
    points.write_text("half_angle_deg,dimensionless_discharge,source\n15,1.3,synthetic (test)\n")
    out = tmp_path / "d.svg"
    result = CliRunner().invoke(main, ["chart", "discharge", "-o", str(out), "--half-angle", "10:30:10",
                                       "--points", str(points), "--json"])
    assert result.exit_code == 0, result.output
    data = json.loads(result.output)
    assert data["format"] == "svg" and out.read_text().lstrip().startswith("<?xml")
    # three φ-dependent models × two φ, and Beverloo (the default particle size) once
    assert "hopper half-angle" in out.read_text() and len(data["scores"]) == 7


def test_bad_points_file_exits_2_with_one_line(tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("half_angle_deg,dimensionless_discharge\n10,1\n")
    result = CliRunner().invoke(main, ["chart", "discharge", "-o", str(tmp_path / "d.png"), "--points", str(bad)])
    assert result.exit_code == 2 and len(result.output.strip().splitlines()) == 1


def test_a_curve_whose_phi_is_below_the_wall_angle_is_refused(tmp_path, user_error):
    """φ_w ≥ φ has no answer from any φ-dependent model; one such φ among several is refused, not drawn empty."""
    result = CliRunner().invoke(main, ["chart", "discharge", "-o", str(tmp_path / "d.png"), "--phi", "10", "--phi",
                                       "25", "--phi-w", "15"])
    user_error(result)
    assert "phi = 10°" in result.output and not (tmp_path / "d.png").exists()
