"""Walls: an extruded segment (a 3D slot hopper's side) is the 2D segment in the x–z plane at every y."""
import math

import numpy as np
from hypothesis import given, settings, strategies as st

from hopper.dem.walls import Wall, wall_distance, wall_reff

coord = st.floats(-3.0, 3.0)


@settings(max_examples=200, deadline=None)
@given(ax=coord, az=coord, bx=coord, bz=coord, px=coord, py=st.floats(-1e3, 1e3), pz=coord)
def test_extruded_segment_is_the_planar_segment_at_every_depth(ax, az, bx, bz, px, py, pz):
    """Distance and normal of (x, y, z) from the segment (a_x, a_z)-(b_x, b_z) extruded along y are those of
    (x, z) from the 2D segment (a, b) in the x–y plane (z there standing for the height), whatever y; the normal
    has no y component; the rolling arm is R (a flat wall)."""
    if math.hypot(bx - ax, bz - az) < 1e-3:
        return
    d3, nx3, ny3, nz3 = wall_distance(Wall("extruded", (ax, az), (bx, bz)).packed(), px, py, pz)
    d2, nx2, ny2, _ = wall_distance(Wall("segment", (ax, az), (bx, bz)).packed(), px, pz, 0.0)
    assert (d3, nx3, ny3, nz3) == (d2, nx2, 0.0, ny2)
    # by the definition: the nearest point of the segment, t clamped to [0, 1]
    e = np.array([bx - ax, bz - az])
    t = min(max(np.dot([px - ax, pz - az], e) / np.dot(e, e), 0.0), 1.0)
    assert math.isclose(d3, math.hypot(px - ax - t * e[0], pz - az - t * e[1]), rel_tol=1e-9, abs_tol=1e-12)
    assert wall_reff(Wall("extruded", (ax, az), (bx, bz)).packed(), 0.5, px, py, pz) == 0.5
