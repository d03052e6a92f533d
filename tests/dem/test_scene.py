"""Scene files: the examples load; bad scenes are refused with a message naming the key; dt is checked."""
import copy
import glob
import math
import os
import tomllib

import pytest

from hopper.dem.scene import load_scene, scene_from_dict
from hopper.dem.simulate import Simulation
from hopper.errors import InvalidInput

from .test_simulate import SLOT, SMALL, slot

EXAMPLES = sorted(glob.glob(os.path.join(os.path.dirname(__file__), "..", "..", "examples", "dem-*.toml")))


def edit(**changes):
    d = copy.deepcopy(SMALL)
    for path, value in changes.items():
        table, key = path.split("__")
        d.setdefault(table, {})[key] = value
    return d


@pytest.mark.parametrize("path", EXAMPLES, ids=os.path.basename)
def test_examples_load(path):
    sc = load_scene(path)
    assert sc.time_step() < sc.collision_time()["t_c"] / 19.9
    assert len(sc.walls()) >= 3


@pytest.mark.parametrize("changes, key", [
    ({"particles__diameter": -1.0}, "particles.diameter"),
    ({"particles__count": 0}, "particles.count"),
    ({"particles__colour": "red"}, "particles.colour"),
    ({"hopper__outlet": -2.0}, "hopper.outlet"),
    ({"hopper__half_angle": 95.0}, "hopper.half_angle"),
    ({"contact__restitution": 1.5}, "contact.restitution"),
    ({"contact__stiffness": 0.0}, "contact.stiffness"),
    ({"wall_contact__friction": -0.1}, "wall_contact.friction"),
    ({"contact__rolling_friction": -0.1}, "contact.rolling_friction"),  # μ_r < 0
    ({"wall_contact__rolling_friction": -1.0}, "wall_contact.rolling_friction"),
    ({"contact__rolling_stiffness_ratio": -1.0}, "contact.rolling_stiffness_ratio"),
    ({"contact__rolling_damping_ratio": "0.5"}, "contact.rolling_damping_ratio"),
    ({"contact__tangential_damping_ratio": 1e308}, "contact: the tangential or rolling dashpot"),  # NaN positions
    ({"scene__dimension": 4}, "scene.dimension"),
    ({"fill__radius": 20.0}, "fill.radius"),  # particles would overlap the walls
    ({"fill__bottom": 0.1}, "fill.bottom"),  # particles would overlap the plug
    ({"fill__top": 80.0}, "fill.top"),  # above the walls
    ({"hopper__bin_height": 1.0}, "hopper.bin_height"),  # too short to hold the pour
    ({"run__dt": 0.01}, "run.dt"),  # above the stability limit
    ({"run__steps_per_collision": 1.0}, "run.steps_per_collision"),
    ({"measure__window": [0.5, 0.2]}, "measure.window"),
    ({"measure__window": [0.1, 5.0]}, "measure.window"),  # fractions of the contents: at most 1 ...
    ({"measure__window": [-0.1, 0.5]}, "measure.window"),
    ({"measure__window": [0.1, "0.5"]}, r"measure.window\[1\]"),
    ({"run__remove_below": 1.0}, "run.remove_below"),
    ({"scene__dimension": 2.0}, "scene.dimension"),  # an integer, not a float
    ({"scene__dimension": True}, "scene.dimension"),
    ({"scene__name": 5}, "scene.name"),
    ({"scene__name": "cone\nrate  9 kg/s"}, "scene.name must be one line"),
    ({"hopper__half_angle": "20"}, "hopper.half_angle"),  # a number, not a string ...
    ({"hopper__half_angle": True}, "hopper.half_angle"),  # ... nor a boolean
    ({"particles__density": "2500"}, "particles.density"),
    ({"contact__friction": False}, "contact.friction"),
    ({"fill__velocity": [1.0]}, "fill.velocity"),
    ({"particles__count": 1e3}, "particles.count"),
    ({"particles__count": 2**63}, "particles.count"),
    ({"particles__diameter": 10**400}, "particles.diameter"),
    ({"run__skin": 5.0}, "run.skin"),  # more than a diameter: neighbour lists ∝ skin³
])
def test_bad_scenes_are_refused_naming_the_key(changes, key):
    with pytest.raises(InvalidInput, match=key.replace(".", r"\.")):
        scene_from_dict(edit(**changes))


def test_a_window_above_one_needs_reinsertion():
    """With re-insertion more than the initial contents can pass the outlet, so the window may end above 1."""
    assert scene_from_dict(edit(measure__window=[0.1, 1.5], run__reinsert=True)).measure["window"] == [0.1, 1.5]


def test_unknown_table_and_missing_key_are_named():
    d = edit()
    d["particle"] = {}
    with pytest.raises(InvalidInput, match=r"\[particle\]"):
        scene_from_dict(d)
    d = edit()
    del d["particles"]["density"]
    with pytest.raises(InvalidInput, match=r"particles\.density"):
        scene_from_dict(d)


def test_a_wall_across_the_outlet_is_refused_and_one_beside_it_accepted():
    d = edit()
    d["walls"] = [{"type": "segment", "a": [-10.0, 0.0], "b": [10.0, 0.0]}]
    with pytest.raises(InvalidInput, match=r"walls\[0\].*outlet"):
        scene_from_dict(d)
    d["walls"] = [{"type": "segment", "a": [-3.0, 0.0], "b": [-2.5, 0.0]}]  # a lip: 5.5 of the 6 stay open
    assert len(scene_from_dict(d).walls()) == len(scene_from_dict(edit()).walls()) + 1
    d["walls"] = [{"type": "revolved", "a": [0.0, 0.0], "b": [1.0, 0.0]}]
    with pytest.raises(InvalidInput, match=r"walls\[0\]\.type"):
        scene_from_dict(d)


def test_time_step_is_t_c_over_n():
    sc = scene_from_dict(edit(run__steps_per_collision=40.0))
    assert sc.time_step() == pytest.approx(sc.collision_time()["t_c"] / 40)
    # the stability limit (contact.stable_step) is refused exactly at the boundary
    lim = sc.collision_time()["dt_stable"]
    with pytest.raises(InvalidInput, match="run.dt"):
        scene_from_dict(edit(run__dt=lim * 1.0001))
    assert scene_from_dict(edit(run__dt=lim * 0.5)).time_step() == lim * 0.5


def test_a_dashpot_too_stiff_for_the_time_step_is_refused_naming_it():
    """The explicit step is stable to (2/ω)(√(1 + ζ²) − ζ) (contact.stable_step): a tangential dashpot 40 times the
    normal one at ε = 0.1 shortens it below t_c/20, the default step, so the scene is refused naming the tangential
    dashpot; LAMMPS's default ratio 0.5 leaves it several times above t_c/20. The closed form meets its limits: 2/ω
    undamped, 2/γ for a dashpot that dominates."""
    from hopper.dem.contact import stable_step

    assert stable_step(3.0, 0.0) == pytest.approx(2.0 / 3.0)
    assert stable_step(1.0, 1e8) == pytest.approx(2e-8, rel=1e-6)
    with pytest.raises(InvalidInput, match="tangential and rolling springs and dashpots"):
        scene_from_dict(edit(contact__tangential_damping_ratio=40.0, contact__restitution=0.1))
    ok = scene_from_dict(edit(contact__restitution=0.1))
    assert ok.collision_time()["dt_stable"] > 3 * ok.collision_time()["t_c"] / 20


def test_flat_bottomed_bin_needs_a_width():
    with pytest.raises(InvalidInput, match="hopper.width"):
        d = edit(hopper__half_angle=90)
        del d["hopper"]["height"]
        scene_from_dict(d)


def test_toml_errors_are_input_errors(tmp_path):
    p = tmp_path / "bad.toml"
    p.write_text("[scene\n")
    with pytest.raises(InvalidInput, match="TOML"):
        load_scene(str(p))
    with pytest.raises(InvalidInput, match="not found"):
        load_scene(str(tmp_path / "missing.toml"))


@pytest.mark.parametrize("path, slabs", [
    # steep (20°), fairly smooth (μ_w = 0.2) wedge: everything moves, the wall band nearly as fast as the core (a
    # tenth of the discs reaches only the lowest slabs): mass flow
    ("dem-wedge.toml", None),
    # a tenth of the cone's 6000 spheres fills only the bottom of its 0.025 m converging section, below most of
    # the slabs (0.2-0.8 H): at most one slab has particles at the wall and on the axis (none, or one, depending on
    # the last bits of the trajectory), so the verdict rests on little or nothing
    ("dem-cone.toml", 1),
])
def test_tiny_versions_of_the_examples_discharge(path, slabs):
    """The example scenes with a tenth of their particles and a short discharge (the full runs take minutes)."""
    with open(os.path.join(os.path.dirname(EXAMPLES[0]), path), "rb") as fh:
        d = tomllib.load(fh)
    d["particles"]["count"] //= 10
    d["run"]["discharge_time"] = 0.3
    r = Simulation(scene_from_dict(d)).run()
    assert r.status == "measured" and r.mass_flow_rate > 0 and r.discharged_mass > 0
    if slabs is None:
        assert r.flow_pattern == "mass" and r.slab_ratios and min(r.slab_ratios) > 0.3
    else:
        assert len(r.slab_ratios) <= slabs
        assert (r.flow_pattern == "undetermined") == (not r.slab_ratios)


def test_hertz_time_step_uses_the_reference_speed():
    with pytest.raises(InvalidInput, match="hertz_reference_speed"):
        scene_from_dict(edit(contact__hertz=True))
    sc = scene_from_dict(edit(contact__hertz=True, contact__hertz_reference_speed=2.0, contact__stiffness=1e6,
                              wall_contact__stiffness=1e6, particles__dispersity=0.0))
    # t_c from the linear stiffness K √(R* δ_max) at the overlap of an impact at the reference speed; a faster
    # reference speed stiffens the contact and shortens t_c (as t_c ∝ v^(−1/5) for Hertz)
    faster = scene_from_dict(edit(contact__hertz=True, contact__hertz_reference_speed=2.0 * 32,
                                  contact__stiffness=1e6, wall_contact__stiffness=1e6, particles__dispersity=0.0))
    assert faster.collision_time()["t_c"] == pytest.approx(sc.collision_time()["t_c"] / 2, rel=0.02)
    assert sc.time_step() == pytest.approx(sc.collision_time()["t_c"] / 20)


@pytest.mark.parametrize("changes, message", [
    ({"hopper__depth": None}, "missing key hopper.depth"),
    ({"hopper__depth": -4.0}, r"hopper.depth = -4 m is outside its physical range \[1e-09 m, 10000 m\]"),
    ({"hopper__depth_boundary": "open"}, "hopper.depth_boundary must be one of 'periodic', 'walls'"),
    ({"hopper__geometry": "slot"}, "hopper.geometry must be one of 'cone', 'wedge'"),
    # the cell list needs 3 cells of d_max + skin = 1.1 + 0.22 along the period: 3.96 (d = 1)
    ({"hopper__depth": 3.9}, r"hopper.depth = 3.9 m is too short for a periodic depth.* 3.96 m \(3.96 d\)"),
    ({"hopper__depth": 1.0, "hopper__depth_boundary": "walls"}, "hopper.depth = 1 m must be longer"),
    ({"walls": [{"type": "segment", "a": [0, 0], "b": [1, 1]}]}, r"walls\[0\].type = 'segment'"),
])
def test_bad_slot_scenes_are_refused_naming_the_key(changes, message):
    d = copy.deepcopy(SLOT)
    for path, value in changes.items():
        if "__" not in path:
            d[path] = value
            continue
        table, key = path.split("__")
        if value is None:
            d[table].pop(key)
        else:
            d[table][key] = value
    with pytest.raises(InvalidInput, match=message):
        scene_from_dict(d)


@pytest.mark.parametrize("dim, changes, key", [
    (3, {"geometry": "cone", "depth": 4.0}, "hopper.depth"),
    (3, {"depth_boundary": "walls"}, "hopper.depth_boundary"),  # a cone by default
    (2, {"depth": 4.0}, "hopper.depth"),
    (2, {"geometry": "cone"}, "hopper.geometry"),
])
def test_depth_keys_belong_to_the_3d_wedge_only(dim, changes, key):
    d = copy.deepcopy(SLOT if dim == 3 else SMALL)
    d["hopper"] = {k: v for k, v in d["hopper"].items() if k not in ("geometry", "depth")} | changes
    with pytest.raises(InvalidInput, match=key):
        scene_from_dict(d)


def test_the_slot_geometry():
    """The slot's walls are the 2D wedge's, extruded along y (with end walls at y = ±L/2 for a walled depth); the
    plug is the plane z = 0; the geometry words are the design side's."""
    periodic = slot(4.0)
    walled = slot(4.0, "walls")
    two_d = scene_from_dict(SMALL)
    assert (periodic.geometry, periodic.plane_flow, periodic.period_y) == ("wedge", True, 4.0)
    assert (walled.period_y, two_d.geometry, two_d.plane_flow) == (0.0, "wedge", True)
    cone = copy.deepcopy(SLOT)
    del cone["hopper"]["geometry"], cone["hopper"]["depth"]
    assert (scene_from_dict(cone).geometry, scene_from_dict(cone).plane_flow) == ("cone", False)  # 3D's default
    sides = [(w.kind, w.a, w.b) for w in periodic.walls() if w.name.startswith("hopper.")]
    r0, rt = 3.0, 3.0 + 10.0 * math.tan(math.radians(25.0))
    assert sides == [("extruded", (-r0, 0.0), (-rt, 10.0)), ("extruded", (-rt, 10.0), (-rt, 40.0)),
                     ("extruded", (r0, 0.0), (rt, 10.0)), ("extruded", (rt, 10.0), (rt, 40.0))]
    ends = [(w.kind, w.a, w.b) for w in walled.walls() if w.name in ("hopper.front", "hopper.back")]
    assert ends == [("plane", (0.0, -2.0, 0.0), (0.0, 1.0, 0.0)), ("plane", (0.0, 2.0, 0.0), (0.0, -1.0, 0.0))]
    plug = periodic.walls()[periodic.plug_index]
    assert (plug.kind, plug.b) == ("plane", (0.0, 0.0, 1.0))


@pytest.mark.parametrize("changes, key, bounds", [
    ({"particles__density": 5e-4}, "particles.density", "[0.001 kg/m³, 30000 kg/m³]"),
    ({"particles__diameter": 2e4}, "particles.diameter", "[1e-09 m, 10000 m]"),
    ({"hopper__outlet": 2e4}, "hopper.outlet", "[1e-09 m, 10000 m]"),
    ({"scene__gravity": 2e3}, "scene.gravity", "[0.001 m/s², 1000 m/s²]"),
    ({"hopper__half_angle": 0.005}, "hopper.half_angle", "[0.01°, 90°), or 90 for a flat-bottomed bin"),
])
def test_a_dem_scene_holds_its_quantities_to_the_ranges_of_the_api_and_the_design_scene(changes, key, bounds):
    """The DEM's particles, hopper and gravity take the physical ranges of hopper.validation, as a design scene
    (whose [material] gives the DEM its particles) and the API do: a value one of them refuses, the DEM refuses."""
    from hopper.dem.scene_schema import read_scene

    with pytest.raises(InvalidInput) as caught:
        read_scene(edit(**changes))
    assert f"{key} = " in str(caught.value) and bounds in str(caught.value)
