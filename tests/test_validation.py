"""The physical ranges (hopper/validation.py): one definition per quantity, which the API's checks and the scene
readers share, so a value is accepted or refused alike from a Python call and from a scene file."""
import copy
import math

import pytest

from hopper import validation
from hopper.errors import InvalidInput
from hopper.flow.discharge import discharge
from hopper.outlet.flowfunction import FlowFunction
from hopper.scene import scene_from_dict
from hopper.stress.walls import wall_loads
from hopper.validation import Range

SCENE = {"material": {"phi": 30.0, "phi_w": 12.0, "bulk_density": 1500.0},
         "hopper": {"geometry": "cone", "half_angle": 20.0, "outlet": 0.05}}
HOPPER = dict(phi=30.0, phi_w=12.0, half_angle=20.0, outlet=0.05)


def test_a_range_holds_its_closed_ends_and_not_its_open_ones():
    closed, half_open = Range(1.0, 2.0, " m"), Range(0.0, 90.0, "°", (False, True))
    assert 1.0 in closed and 2.0 in closed and 0.999 not in closed and 2.001 not in closed
    assert 0.0 not in half_open and 90.0 in half_open and math.nan not in closed
    assert (str(closed), str(half_open)) == ("[1 m, 2 m]", "(0°, 90°]")
    with pytest.raises(InvalidInput, match=r"depth = 3 m is outside its physical range \[1 m, 2 m\]"):
        closed.check("depth", 3.0)


def _scene(table: str, key: str, value: float) -> dict:
    data = copy.deepcopy(SCENE)
    data[table][key] = value
    return data


# (scene table, key, the API call taking the same quantity, a value): the values sit on both sides of each bound,
# and where the scene and the API disagreed until 2026-12 (a bulk density below 1 kg/m³, an outlet above 1 km, a
# flowability above 1e6: scenes refused them, the API took them) the shared range decides both alike
SAME = [
    ("material", "bulk_density", lambda v: discharge("hourglass", **HOPPER, density=v), v)
    for v in (0.5, 1e-3, 9e-4, 3e4, 3.1e4)
] + [
    ("material", "particle_density", lambda v: validation.bulk_density(v, "particle_density"), v)
    for v in (1e4, 3.1e4)
] + [
    ("hopper", "outlet", lambda v: discharge("hourglass", **{**HOPPER, "outlet": v}), v) for v in (5e3, 1e4, 2e4)
] + [
    ("hopper", "half_angle", lambda v: discharge("hourglass", **{**HOPPER, "half_angle": v}), v)
    for v in (0.01, 0.005, 89.9)
] + [
    ("material", "phi", lambda v: discharge("hourglass", **{**HOPPER, "phi": v}), v) for v in (89.0, 90.0)
] + [
    ("material", "phi_w", lambda v: discharge("hourglass", **{**HOPPER, "phi_w": v}), v) for v in (0.0, -0.5)
] + [
    ("material", "flowability", lambda v: FlowFunction(flowability=v), v) for v in (2e6, 1.0, 1.5)
] + [
    ("hopper", "bin_height", lambda v: wall_loads(30.0, 12.0, 20.0, "cone", 0.05, 0.3, v, 1500.0), v)
    for v in (2e3, 2e4)
]


@pytest.mark.parametrize("table, key, api, value", SAME, ids=[f"{k}={v:g}" for _, k, _, v in SAME])
def test_a_value_is_treated_alike_in_a_scene_file_and_in_the_api(table, key, api, value):
    def accepted(run) -> bool:
        try:
            run()
        except InvalidInput:
            return False
        return True

    data = _scene(table, key, value)
    if key == "bin_height":
        data["hopper"]["bin_width"] = 0.3
    in_scene = accepted(lambda: scene_from_dict(data))
    assert in_scene == accepted(lambda: api(value))
    if not in_scene:  # the scene names its key, and the range where the API's message names one
        with pytest.raises(InvalidInput) as from_scene:
            scene_from_dict(data)
        with pytest.raises(InvalidInput) as from_api:
            api(value)
        assert f"{table}.{key}" in str(from_scene.value)
        named = [str(r) for r in vars(validation).values() if isinstance(r, Range) and str(r) in str(from_api.value)]
        assert all(bounds in str(from_scene.value) for bounds in named)


def test_a_count_takes_numpy_integers_and_refuses_bools_and_floats():
    """np.arange and friends give numpy integers: wall_loads(..., rows=np.int64(5)) was refused as 'not an integer'."""
    import numpy as np

    from hopper.validation import count

    assert count("rows", np.int64(5), 2, 10) == 5 and type(count("rows", np.int64(5), 2, 10)) is int
    for bad in (True, np.bool_(True), 2.0, "5"):
        with pytest.raises(InvalidInput, match="rows must be an integer"):
            count("rows", bad, 0, 10)
