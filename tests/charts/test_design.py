"""The design chart (hopper/charts/design.py): flow-factor contours with the mass-flow boundaries the tables give."""
import numpy as np
import pytest

from hopper.charts.boundary import limit_curve
from hopper.charts.design import design_chart
from hopper.stress.criteria import lowest_limit
from hopper.stress.jenike_chart import chart_limit
from hopper.stress.limits import critical_half_angle


def _line(figure, label_start: str) -> np.ndarray:
    line = next(l for l in figure.axes[0].get_lines() if l.get_label().startswith(label_start))
    return np.asarray(line.get_xdata(), float)


def test_the_cone_chart_draws_the_field_limit_and_the_lowest_criterion():
    """φ = 25°: the field's existence limit and, left of it, the lowest criterion (hopper table critical's default);
    no line inside φ_w ≥ φ, which is shaded instead."""
    phi_ws = np.array([5.0, 15.0, 25.0, 30.0])
    figure = design_chart(25.0, "cone", np.linspace(5.0, 60.0, 12), phi_ws)
    field, lowest = _line(figure, "mass-flow limit (radial field)"), _line(figure, "every mass-flow criterion")
    assert field[1] == pytest.approx(critical_half_angle(25.0, 15.0)) and lowest[1] == lowest_limit(25.0, 15.0)
    assert lowest[1] < field[1] - 6.0
    assert np.isnan(field[2:]).all() and np.isnan(lowest[2:]).all()


def test_the_wedge_chart_draws_jenikes_plane_flow_line_and_no_flow_factor_beyond_it():
    """A wedge's boundary is Jenike's plane-flow line (φ = 25°: 43.0° at φ_w = 15°, its corner at φ_w ≈ 22°, funnel
    flow at every half-angle above); the flow factor of mass flow is contoured nowhere `hopper outlet` and the
    flow-factor table refuse it: each contour point lies left of the line (plus its error and one 1° grid step of
    interpolation) at its own φ_w, and none lies above the corner."""
    from hopper.stress.jenike_chart import plane_flow_check

    phi_ws = np.arange(4.0, 24.5, 1.0)
    boundary = limit_curve(lambda p, w: chart_limit(p, w, "wedge").critical_half_angle, 25.0, phi_ws)
    assert boundary[11] == chart_limit(25.0, 15.0, "wedge").critical_half_angle
    figure = design_chart(25.0, "wedge", np.arange(5.0, 60.5, 1.0), phi_ws)
    assert np.array_equal(_line(figure, "mass-flow limit (Jenike's"), boundary, equal_nan=True)
    points = np.concatenate([p.vertices for c in figure.axes[0].collections if hasattr(c, "get_paths")
                             for p in c.get_paths() if len(p.vertices)])
    drawn = np.isfinite(boundary)  # the chart reads φ_w = 6°–21.98° at φ = 25°; below it, off the chart: not masked
    first, last = phi_ws[drawn][0], phi_ws[drawn][-1]
    on_chart = points[(points[:, 1] >= first) & (points[:, 1] <= last)]
    line = np.interp(on_chart[:, 1], phi_ws[drawn], boundary[drawn] + 0.5)
    assert on_chart.size and np.all(on_chart[:, 0] <= line + 1.0)
    assert not np.any(points[:, 1] > last + 1.0)  # above the corner: no flow factor at any half-angle
    with pytest.raises(Exception):
        plane_flow_check(25.0, 23.0, 10.0)  # above the corner: funnel flow at any half-angle, so no contour there
