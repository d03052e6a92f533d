"""The design chart (hopper/charts/design.py): flow-factor contours with the mass-flow boundaries the tables give."""
import numpy as np
import pytest

from hopper.charts.design import _boundary, design_chart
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
    """A wedge's boundary is Jenike's plane-flow line (φ = 25°, φ_w = 15°: 43.0°); the flow factor of mass flow is not
    contoured beyond it (as hopper outlet and the flow-factor table refuse it there)."""
    phi_ws = np.array([10.0, 15.0, 20.0])
    boundary = _boundary(25.0, phi_ws, lambda p, w: chart_limit(p, w, "wedge").critical_half_angle)
    assert boundary[1] == chart_limit(25.0, 15.0, "wedge").critical_half_angle
    figure = design_chart(25.0, "wedge", np.linspace(5.0, 60.0, 23), phi_ws)
    assert _line(figure, "mass-flow limit (Jenike's")[1] == boundary[1]
    contours = [c for c in figure.axes[0].collections if hasattr(c, "get_paths")]
    xs = np.concatenate([p.vertices[:, 0] for c in contours for p in c.get_paths() if len(p.vertices)] or [[0.0]])
    assert xs.max() <= boundary.max() + 2.5  # one grid step (2.5°) of contour interpolation at most
