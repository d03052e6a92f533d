"""Jenike's mass-flow boundary read off his charts (hopper/stress/jenike_chart.py, hopper/data/jenike_boundary.csv):
the readings against the charts' physics (monotonic in φ_w, plane flow steeper-allowed than cones), the interpolation
contract, the refusal outside the charts, and the cone lines against the radial field (docs/reference.md §3.5)."""
import dataclasses
import re

import pytest

from hopper.errors import AboveChartLine, InvalidInput, OutsideChart
from hopper.stress.jenike_chart import _interpolate, chart_limit, chart_lines
from hopper.stress.limits import arnold_mclean_half_angle, existence_limit
from hopper.units import UNITS

GEOMETRIES = ("cone", "wedge")
FIRST_FIGURE = {"cone": 30, "wedge": 38}  # Schulze Figs. 10.30–10.37 cones, 10.38–10.45 plane flow, φ = 25°–60°


@pytest.mark.parametrize("geometry", GEOMETRIES)
def test_every_chart_is_read_and_every_row_names_its_figure(geometry):
    lines = chart_lines(geometry)
    assert [line.phi for line in lines] == [25.0, 30.0, 35.0, 40.0, 45.0, 50.0, 55.0, 60.0]
    for line in lines:
        figure = FIRST_FIGURE[geometry] + int(line.phi - 25) // 5
        assert line.source == f"Schulze, Powders and Bulk Solids, Fig. 10.{figure}, pixel-read"
        assert len(line.phi_w) >= 15 and all(u > 0 for u in line.uncertainty)


def test_every_csv_row_has_its_source():
    from importlib.resources import files
    text = files("hopper").joinpath("data/jenike_boundary.csv").read_text(encoding="utf-8")
    rows = [line for line in text.splitlines() if not line.startswith("#")][1:]  # [0]: the header
    assert len(rows) > 400
    assert all(re.search(r'"Schulze, Powders and Bulk Solids, Fig\. 10\.(3\d|4[0-5]), pixel-read"$', r) for r in rows)


@pytest.mark.parametrize("geometry", GEOMETRIES)
def test_the_limit_falls_as_the_wall_gets_rougher(geometry):
    for line in chart_lines(geometry):
        assert all(a > b for a, b in zip(line.theta, line.theta[1:])), line.phi


def test_plane_flow_allows_steeper_walls_than_cones():
    """At the same φ, φ_w the wedge limit lies above the cone's by more than both readings' uncertainties (by 5°–12°
    for φ ≥ 30°, the plane-flow rule of thumb of docs/reference.md §3.3)."""
    for cone, wedge in zip(chart_lines("cone"), chart_lines("wedge")):
        for phi_w in (w for w in cone.phi_w if wedge.covers(w)):
            (tc, uc, _), (tw, uw, _) = cone.at(phi_w), wedge.at(phi_w)
            assert tw - tc > uc + uw, (cone.phi, phi_w)


@pytest.mark.parametrize("geometry", GEOMETRIES)
def test_interpolation_reproduces_the_readings_at_the_nodes(geometry):
    for line in chart_lines(geometry):
        for phi_w, theta, u in zip(line.phi_w, line.theta, line.uncertainty):
            if phi_w >= line.phi:  # the φ = 25° cone line reaches φ_w = φ; hopper refuses φ_w ≥ φ (RougherWall)
                continue
            result = chart_limit(line.phi, phi_w, geometry)
            assert (result.critical_half_angle, result.reading_error, result.interpolation_error) == (theta, u, 0.0)
            assert result.sources == (line.source,)


@pytest.mark.parametrize("geometry", GEOMETRIES)
def test_interpolation_between_charts_lies_between_them_and_names_both(geometry):
    lines = {line.phi: line for line in chart_lines(geometry)}
    result = chart_limit(42.0, 20.5, geometry)
    lo, hi = sorted((lines[40.0].at(20.5)[0], lines[45.0].at(20.5)[0]))
    assert lo < result.critical_half_angle < hi
    assert result.interpolation_error > 0 and result.error == result.reading_error + result.interpolation_error
    assert result.sources == (lines[40.0].source, lines[45.0].source)


def test_the_interpolation_error_estimate_is_exact_for_a_quadratic():
    """|θ − θ_lin| = (x − x_i)(x_i+1 − x)|θ[x_i−1, x_i, x_i+1]| holds exactly when θ is quadratic, on uneven nodes."""
    xs, f = [25.0, 30.0, 40.0, 45.0], (lambda x: 60.0 - 0.8 * x + 0.006 * x * x)
    value, reading, error = _interpolate(xs, [f(x) for x in xs], [0.3, 0.3, 0.4, 0.4], 33.0)
    assert abs(value - f(33.0)) == pytest.approx(error, rel=1e-9) and error > 0
    assert reading == pytest.approx(0.3 + 0.1 * 3 / 10)


@pytest.mark.parametrize("phi, phi_w, geometry", [
    (20.0, 5.0, "wedge"),   # below the charts' φ
    (65.0, 5.0, "cone"),    # above them
    (40.0, 38.0, "wedge"),  # above the plane-flow corner: the chart's line is horizontal
    (40.0, 2.0, "wedge"),   # below the line's read range (it leaves the chart at θ = 60°)
    (25.0, 3.0, "cone"),
    (57.0, 43.0, "wedge"),  # between two charts, one of which does not reach this φ_w
])
def test_outside_the_charts_it_refuses(phi, phi_w, geometry):
    with pytest.raises(OutsideChart):
        chart_limit(phi, phi_w, geometry)


def test_beyond_a_horizontal_corner_is_an_answer_not_a_gap():
    """Above the corner where a line turns horizontal the chart gives mass flow at no half-angle (AboveChartLine, an
    OutsideChart); between two charts only when both lines are beyond their corners (35° and 40°: 32.02° and 37.06°);
    with one line beyond its corner and the other reading on (45°, 50°) or below a line's read range it is a gap."""
    with pytest.raises(AboveChartLine):
        chart_limit(40.0, 37.5, "wedge")
    with pytest.raises(AboveChartLine):
        chart_limit(37.5, 37.2, "wedge")
    for phi, phi_w in ((47.5, 42.5), (40.0, 2.0)):
        with pytest.raises(OutsideChart) as gap:
            chart_limit(phi, phi_w, "wedge")
        assert not isinstance(gap.value, AboveChartLine)


def test_invalid_inputs_are_invalid_input_not_outside_chart():
    with pytest.raises(InvalidInput):
        chart_limit(40.0, 40.0, "wedge")
    with pytest.raises(InvalidInput):
        chart_limit(40.0, 20.0, "pyramid")


def test_result_is_a_frozen_dataclass_with_registered_keys():
    result = chart_limit(40.0, 20.0, "wedge")
    with pytest.raises(dataclasses.FrozenInstanceError):
        result.critical_half_angle = 0.0
    data = result.to_dict()
    assert data["critical_half_angle"] == result.critical_half_angle and data["model"] == "jenike_chart"
    assert data["critical_half_angle_error"] == pytest.approx(result.error)
    assert set(data) <= set(UNITS)


#: the bound on |chart − radial field| beyond the reading uncertainty, deg (docs/reference.md §3.5, measured: at most
#: 0.25° for φ = 35°–60°); at φ = 30° the chart follows Arnold–McLean (the field's s(0) → 0 limit) instead
FIELD_BOUND = 0.3
AM_BOUND_30 = 0.2


def test_cone_charts_agree_with_the_radial_field_for_phi_at_least_35():
    for line in chart_lines("cone"):
        if line.phi < 35:
            continue
        for phi_w, theta, u in zip(line.phi_w, line.theta, line.uncertainty):
            assert abs(theta - existence_limit(line.phi, phi_w)) <= u + FIELD_BOUND, (line.phi, phi_w)


def test_cone_chart_at_phi_30_follows_arnold_mclean_below_the_existence_limit():
    line = next(line for line in chart_lines("cone") if line.phi == 30)
    for phi_w, theta, u in zip(line.phi_w, line.theta, line.uncertainty):
        assert abs(theta - arnold_mclean_half_angle(30.0, phi_w)) <= u + AM_BOUND_30, phi_w
        assert theta < existence_limit(30.0, phi_w), phi_w
