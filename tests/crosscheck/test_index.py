"""The mass-flow index: its classification on synthetic velocity fields, and the transition angle of a sweep."""
import math

import numpy as np
import pytest

from hopper.crosscheck import index
from hopper.dem import measure

R0, TAN_T, HEIGHT, BAND = 3.0, math.tan(math.radians(30.0)), 12.0, 2.0


def _cone_accumulator(velocity):
    """Particles on a lattice filling a 3D cone section (wall radius R0 + h TAN_T, 0 < h < HEIGHT), d = 1, each with
    the velocity velocity(x) (x: (3,) position); the sampled field accumulator and its layout."""
    pts = []
    for h in np.arange(0.25, HEIGHT, 0.5):
        rw = R0 + h * TAN_T
        for px in np.arange(-rw + 0.25, rw, 0.5):
            for py in np.arange(-rw + 0.25, rw, 0.5):
                if math.hypot(px, py) < rw - 0.5:
                    pts.append((px, py, h))
    x = np.array(pts)
    v = np.array([velocity(p) for p in x])
    n = len(x)
    layout = measure.field_layout(3, 1.0, R0 + HEIGHT * TAN_T + 1.0, HEIGHT + 1.0)
    acc = np.zeros(layout["size"])
    measure.sample(x, v, np.full(n, 0.5), np.ones(n), np.ones(n, np.int8), 3, False, 1.0, layout["nr"], layout["nh"],
                   R0, TAN_T, HEIGHT, BAND, acc)
    return acc, layout


APEX = np.array([0.0, 0.0, -R0 / TAN_T])  # the cone's virtual apex


def _radial(p, f=lambda theta: 1.0):
    """Radial flow towards the apex, speed f(θ)/ρ² (continuity of an incompressible radial flow, Brennen §13.4)."""
    d = p - APEX
    rho = float(np.linalg.norm(d))
    theta = math.atan2(math.hypot(d[0], d[1]), d[2])
    return -f(theta) * d / rho**3


def test_plug_flow_is_mass_flow():
    acc, layout = _cone_accumulator(lambda p: np.array([0.0, 0.0, -0.3]))
    mfi = measure.flow_pattern(acc, layout, index.MASS_FLOW_INDEX_THRESHOLD)["flow_pattern_metric"]
    assert mfi == pytest.approx(1.0, rel=1e-12) and index.flow_pattern(mfi) == index.MASS


def test_radial_flow_index_is_cos_squared_of_the_angle_from_the_axis():
    """Uniform radial flow: the speed at polar angle θ, at one height, is cos²θ times that on the axis (speed ∝ 1/ρ²,
    ρ = z'/cos θ), so the wall band (θ between the band's inner edge and θ_w) gives cos²θ_w ≤ MFI ≤ cos²θ_band."""
    acc, layout = _cone_accumulator(_radial)
    mfi = measure.flow_pattern(acc, layout, index.MASS_FLOW_INDEX_THRESHOLD)["flow_pattern_metric"]
    theta_w = math.atan(TAN_T)
    h_lo = measure.SLAB_LO * HEIGHT  # the band is widest in angle at the lowest slab
    theta_band = math.atan((R0 + h_lo * TAN_T - BAND) / (h_lo - APEX[2]))
    assert math.cos(theta_w) ** 2 <= mfi <= math.cos(theta_band) ** 2
    assert index.flow_pattern(mfi) == index.MASS


def test_a_stagnant_wall_layer_is_funnel_flow():
    """Radial flow in a core, at rest within three diameters of the wall: MFI = 0, funnel flow."""
    def velocity(p):
        h = p[2]
        at_rest = math.hypot(p[0], p[1]) > R0 + h * TAN_T - 3.0
        return np.zeros(3) if at_rest else _radial(p)

    acc, layout = _cone_accumulator(velocity)
    mfi = measure.flow_pattern(acc, layout, index.MASS_FLOW_INDEX_THRESHOLD)["flow_pattern_metric"]
    assert mfi == 0.0 and index.flow_pattern(mfi) == index.FUNNEL
    # the stagnant layer is there in the velocity field a run writes (fields.csv), read back as the chart reads it
    f = measure.read_fields_csv(measure.fields_csv(measure.fields(acc, layout, depth=None)))
    for j, h in enumerate(f["h_centres"]):
        if 1.0 < h < HEIGHT - 1.0:
            outer = [i for i, r in enumerate(f["r_centres"]) if f["solid_fraction"][i, j] > 0][-1]  # the cell at the wall
            assert f["v_vertical"][outer, j] == 0.0 and f["v_vertical"][0, j] < 0.0


def test_no_index_is_undetermined():
    assert index.flow_pattern(None) == index.UNDETERMINED
    assert index.flow_pattern(float("nan")) == index.UNDETERMINED


def test_transition_is_interpolated_between_the_neighbours():
    t = index.transition([10, 20, 30, 40], [0.9, 0.7, 0.1, 0.05], threshold=0.3)
    assert t["transition_range"] == [20, 30]
    assert t["transition_angle"] == pytest.approx(20 + 10 * (0.7 - 0.3) / (0.7 - 0.1))


def test_transition_skips_points_without_an_index_and_sorts():
    t = index.transition([40, 10, 25, 30], [0.05, 0.9, None, 0.2], threshold=0.3)
    assert t["transition_range"] == [10, 30]


@pytest.mark.parametrize("indices, says", [([0.9, 0.8], "mass flow up to the largest"),
                                           ([0.1, 0.05], "funnel flow already at the smallest"),
                                           ([None, None], "no point has")])
def test_no_transition_says_why(indices, says):
    t = index.transition([10, 20], indices, threshold=0.3)
    assert t["transition_angle"] is None and t["transition_range"] is None and says in t["transition_reason"]
