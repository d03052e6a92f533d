"""Flow functions and wall-friction tables (hopper.outlet.flowfunction): the cost of a lookup and the most points.

The outlet design's search for the critical point evaluates the flow function at 9 points per measured interval, so
a lookup that read every point made the design quadratic in the points (a 2,000-point flow function took 37 s, a
20,000-point one over 150 s); a lookup is now a bisection, and a table holds at most MAX_POINTS points."""
import tomllib

import pytest

from hopper.errors import InvalidInput
from hopper.outlet.flowfunction import MAX_POINTS, FlowFunction, WallFriction
from hopper.scene import scene_from_dict


class _Pair(tuple):
    """A point (x, y) that counts how often it is read element by element."""

    reads = 0

    def __iter__(self):
        _Pair.reads += 1
        return super().__iter__()


def _points(n: int, y0: float, slope: float) -> tuple:
    return tuple(_Pair((1.0 + k, y0 + slope * (1.0 + k))) for k in range(n))


@pytest.mark.parametrize("make, lookup", [
    (lambda pts: FlowFunction(points=pts), lambda f, s: f.strength(s)),
    (lambda pts: WallFriction(points=pts), lambda f, s: f.at(s)),
])
def test_a_lookup_does_not_read_every_point(make, lookup):
    """The points are tabulated once, then bisected: a lookup reads a few points (the first two, for the extension
    below the data), not all of them."""
    n, lookups = MAX_POINTS, 100
    table = make(_points(n, 0.5, 0.01))
    lookup(table, 2.5)
    _Pair.reads = 0
    for k in range(lookups):
        lookup(table, 1.0 + k * (n - 1) / lookups)
    assert _Pair.reads <= 2 * lookups


def test_lookups_interpolate_between_the_points():
    ff = FlowFunction(points=((1.0, 0.75), (2.0, 1.0), (4.0, 1.5)))
    assert ff.strength(3.0) == pytest.approx(1.25) and ff.strength(0.5) == pytest.approx(0.625)
    wall = WallFriction(points=((1.0, 20.0), (3.0, 30.0)))
    assert wall.at(2.0) == pytest.approx(25.0) and wall.at(10.0) == 30.0


@pytest.mark.parametrize("make, key", [
    (lambda pts: FlowFunction(points=pts), "flow_function"),
    (lambda pts: WallFriction(points=pts), "wall_friction"),
])
def test_more_than_max_points_are_refused(make, key):
    make(_points(MAX_POINTS, 0.5, 0.01))
    with pytest.raises(InvalidInput, match=f"{key}: {MAX_POINTS + 1} points, more than {MAX_POINTS}"):
        make(_points(MAX_POINTS + 1, 0.5, 0.01))


def test_a_design_scene_holds_no_more_points_than_the_command_line():
    pts = ", ".join(f"[{1.0 + k}, {0.5 + 0.25 * (1.0 + k)}]" for k in range(MAX_POINTS + 1))
    data = tomllib.loads(f"""
[material]
phi = 40.0
phi_w = 20.0
bulk_density = 1200.0
flow_function = [{pts}]
[hopper]
geometry = "cone"
half_angle = 20.0
outlet = 0.2
""")
    with pytest.raises(InvalidInput, match=f"material.flow_function: {MAX_POINTS + 1} points"):
        scene_from_dict(data)


@pytest.mark.parametrize("points, says", [
    (((1.0, float("nan")), (2.0, 1.0), (5.0, 2.0)), "σc must be a finite number"),  # passed both range checks
    ("1:0.5,2:1", "parse_points"),  # a text is not pairs
    (((1.0, 0.5), (2.0,)), "pairs"),
])
def test_points_that_are_not_finite_pairs_are_refused(points, says):
    """A NaN σc made the outlet design say 'free flowing'; a text of points failed with a bare ValueError."""
    with pytest.raises(InvalidInput, match=says):
        FlowFunction(points=points)
