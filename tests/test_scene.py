"""Design scenes (hopper/scene.py): the examples parse, and bad scenes are refused naming the key and its range."""
import copy
import pathlib

import pytest
from click.testing import CliRunner

from hopper.cli import main
from hopper.errors import InvalidInput
from hopper.scene import default_scene, load, scene_from_dict

EXAMPLES = sorted((pathlib.Path(__file__).parent.parent / "examples").glob("design-*.toml"))
GOOD = {"material": {"phi": 30.0, "phi_w": 12.0, "bulk_density": 1500.0},
        "hopper": {"geometry": "cone", "half_angle": 20.0, "outlet": 0.05}}


def _with(change: dict, remove: tuple = ()) -> dict:
    data = copy.deepcopy(GOOD)
    for table, values in change.items():
        data.setdefault(table, {}).update(values)
    for table, key in remove:
        del data[table][key]
    return data


@pytest.mark.parametrize("path", EXAMPLES, ids=[p.name for p in EXAMPLES])
def test_every_example_scene_parses(path):
    scene = load(str(path))
    assert scene.material.phi > 0 and scene.hopper.outlet > 0


def test_the_default_scene_is_the_glass_bead_cone():
    s = default_scene()
    assert (s.material.phi, s.material.phi_w, s.hopper.half_angle, s.hopper.geometry) == (25.0, 15.0, 20.0, "cone")


BAD = [
    (_with({"material": {"colour": "red"}}), "material.colour"),
    (_with({"hopper": {"cone_angle": 3}}), "hopper.cone_angle"),
    ({**GOOD, "results": {}}, "unknown table [results]"),
    (_with({}, remove=(("material", "phi"),)), "missing key material.phi"),
    (_with({}, remove=(("material", "bulk_density"),)), "missing key material.bulk_density"),
    (_with({}, remove=(("hopper", "outlet"),)), "missing key hopper.outlet"),
    ({"material": GOOD["material"]}, "missing table [hopper]"),
    (_with({"material": {"phi": 95.0}}), "material.phi"),
    (_with({"material": {"phi": "30"}}), "material.phi must be a number"),
    (_with({"material": {"phi_w": 35.0}}), "material.phi_w"),
    (_with({"material": {"wall_friction": [[1.0, 10.0], [2.0, 12.0]]}}), "phi_w or wall_friction"),
    (_with({"material": {"bulk_density": -5.0}}), "material.bulk_density"),
    (_with({"material": {"particle_density": 1000.0}}), "exceeds particle_density"),
    (_with({"material": {"flow_function": [[1.0, 0.5]]}}), "material.flow_function"),
    (_with({"material": {"flow_function": [[1, 0.5], [2, 1]], "flowability": 3.0}}), "not both"),
    # measured points are checked as the outlet design reads them, whether or not the outlet is asked for
    (_with({"material": {"flow_function": [[1.0, -0.5], [5.0, 1.2]]}}), "material.flow_function point 1"),
    (_with({"material": {"flow_function": [[1.0, 2.0], [5.0, 6.0]]}}), "material.flow_function point 1"),
    (_with({"material": {"flow_function": [[5.0, 0.5], [1.0, 0.8]]}}), "material.flow_function: σ1 must increase"),
    (_with({"material": {"wall_friction": [[10.0, 15.0], [1.0, 12.0]]}}, remove=(("material", "phi_w"),)),
     "material.wall_friction: σ1 must increase"),
    (_with({"hopper": {"bin_height": 0.0}}), "hopper.bin_height"),
    (_with({"analysis": {"wall_loads": True}, "hopper": {"bin_width": 0.3}}),
     "analysis.wall_loads = true needs hopper.bin_width and hopper.bin_height"),
    (_with({"hopper": {"geometry": "pyramid"}}), "hopper.geometry"),
    (_with({"hopper": {"half_angle": 0.0}}), "hopper.half_angle"),
    (_with({"hopper": {"half_angle": 120.0}}), "hopper.half_angle"),
    (_with({"hopper": {"half_angle": True}}), "hopper.half_angle must be a number"),
    (_with({"hopper": {"bin_width": 0.01}}), "hopper.bin_width"),
    (_with({"hopper": {"half_angle": 90.0}}), "hopper.bin_width"),
    (_with({"fluid": {"viscosity": 0.0}}), "fluid.viscosity"),
    (_with({"analysis": {"outlet": True}}), "analysis.outlet = true needs"),
    (_with({"analysis": {"dem": "yes"}}), "analysis.dem must be true or false"),
    (_with({"analysis": {"dem": True}}), "analysis.dem = true needs the DEM table"),
    ({"scene": {"dimension": 3}, "particles": {}}, "this is a DEM scene"),
    # names are printed in one-line headers: no newline or other control character
    (_with({"material": {"name": "beads\nregime  all fine"}}), "material.name must be one line"),
    (_with({"material": {"source": "a\rb"}}), "material.source must be one line"),
    (_with({"material": {"name": "a\u2028b"}}), "U+2028"),
    (_with({"fluid": {"name": 5}}), "fluid.name must be text"),
    ({**GOOD, "contact": 5}, "[contact] must be a table"),
    (_with({"material": {"annulus_k": -1.0}}), "material.annulus_k = -1 is outside"),
    (_with({"material": {"annulus_k": "big"}}), "material.annulus_k must be a number"),
]


@pytest.mark.parametrize("data, word", BAD, ids=[w for _, w in BAD])
def test_bad_scenes_are_refused_naming_the_key(data, word):
    with pytest.raises(InvalidInput) as caught:
        scene_from_dict(data)
    assert word in str(caught.value)


def test_bad_scene_files_exit_2_with_one_line(tmp_path, user_error):
    bad = tmp_path / "bad.toml"
    bad.write_text('[material]\nphi = 30\nphi_w = 12\nbulk_density = 1500\n[hopper]\ngeometry = "cone"\n'
                   'half_angle = 20\noutlet = -1\n')
    user_error(CliRunner().invoke(main, ["design", str(bad)]), "hopper.outlet")
    (tmp_path / "junk.toml").write_bytes(b"\xff\xfe\x00garbage")
    user_error(CliRunner().invoke(main, ["design", str(tmp_path / "junk.toml")]), "scene file")
    user_error(CliRunner().invoke(main, ["design", str(tmp_path / "missing.toml")]), "not found")


DESIGN_WITH_DEM = ('[material]\nphi = 25.0\nphi_w = 15.0\nbulk_density = 1500.0\nparticle_diameter = 0.004\n'
                   'particle_density = 2500.0\n[hopper]\ngeometry = "wedge"\nhalf_angle = 20.0\noutlet = 0.032\n'
                   'bin_width = 0.12\nbin_height = 0.06\n[particles]\ncount = 200\n[contact]\n'
                   'stiffness = 1.0e6\nfriction = 0.5\n[run]\ndischarge_time = 1.0\n')


def test_dem_run_calibrate_and_crosscheck_read_a_design_scene_alike(tmp_path, monkeypatch, user_error):
    """One reader (hopper.scene.load_dem_scene) for the three DEM commands: a design scene with DEM tables is the
    same DEM scene in `dem calibrate` and `crosscheck` as in `dem run`, and a bad DEM table is refused by all three
    with the same message."""
    from hopper.crosscheck import sweep
    from hopper.dem import calibrate
    from hopper.errors import HopperError
    from hopper.scene import load_dem_scene

    path = tmp_path / "both.toml"
    path.write_text(DESIGN_WITH_DEM)
    seen = []

    def stop(scene, *args, **kwargs):
        seen.append(scene)
        raise HopperError("stopped by the test")

    monkeypatch.setattr(calibrate, "calibrate", stop)
    user_error(CliRunner().invoke(main, ["dem", "calibrate", str(path)]), "stopped by the test")
    assert seen == [load_dem_scene(str(path))]
    base = sweep.base_scene(str(path), False)
    assert (base.dim, base.count, base.particle_law) == (2, 200, seen[0].particle_law)
    path.write_text(DESIGN_WITH_DEM.replace("friction = 0.5", "friction = -0.5"))
    for args in (["dem", "run"], ["dem", "calibrate"], ["crosscheck", "--half-angles", "20", "-o",
                                                          str(tmp_path / "o")]):
        user_error(CliRunner().invoke(main, [*args, str(path)]), "contact.friction must not be negative")


def test_one_file_serves_hopper_design_and_hopper_dem_run(tmp_path):
    """A design scene with DEM tables runs in `hopper dem run`; today's DEM scenes still load unchanged there."""
    from hopper.dem.scene import load_scene
    from hopper.scene import load_dem_scene

    path = tmp_path / "both.toml"
    path.write_text(DESIGN_WITH_DEM)
    dem = load_dem_scene(str(path))
    assert (dem.dim, dem.count, dem.diameter, dem.density) == (2, 200, 0.004, 2500.0)
    assert load_scene(str(EXAMPLES[0].parent / "dem-wedge.toml")) == load_dem_scene(str(EXAMPLES[0].parent
                                                                                         / "dem-wedge.toml"))
    with pytest.raises(InvalidInput, match=r"DEM table \[particles\]"):
        load_dem_scene(str(EXAMPLES[0]))


@pytest.mark.parametrize("change, says", [
    ({"hopper": {"bin_height": None}}, "needs hopper.bin_width and hopper.bin_height"),
    ({"hopper": {"bin_width": None, "bin_height": None}}, "needs hopper.bin_width and hopper.bin_height"),
    ({"particles": {"count": 200, "diameter": 0.01}}, "particles.diameter: a design scene takes"),
    ({"particles": {"count": 200, "density": 900.0}}, "particles.density: a design scene takes"),
])
def test_the_dem_of_a_design_scene_invents_and_overrides_nothing(change, says):
    """No bin height of 0 and no converging height of 4 outlets stand in for a missing bin, and a diameter or density
    in [particles] is refused rather than silently replaced by [material]'s."""
    data = {"material": {"phi": 25.0, "phi_w": 15.0, "bulk_density": 1500.0, "particle_diameter": 0.004,
                         "particle_density": 2500.0},
            "hopper": {"geometry": "wedge", "half_angle": 20.0, "outlet": 0.032, "bin_width": 0.12, "bin_height": 0.06},
            "particles": {"count": 200}, "contact": {"stiffness": 1.0e6, "friction": 0.5},
            "run": {"discharge_time": 1.0}, "analysis": {"dem": True}}
    scene_from_dict(data)
    for table, values in change.items():
        data[table] = {k: v for k, v in {**data[table], **values}.items() if v is not None}
    with pytest.raises(InvalidInput, match=says):
        scene_from_dict(data)


def test_the_fluid_is_echoed_with_where_it_came_from():
    """Air stands in for a missing [fluid]: the scene's JSON says so, and says "given" for one in the file."""
    assert "the default (no [fluid] given)" in default_scene().to_dict()["fluid_name"]
    given = scene_from_dict({"material": {"phi": 30.0, "phi_w": 10.0, "bulk_density": 1500.0},
                             "hopper": {"geometry": "cone", "half_angle": 15.0, "outlet": 0.1},
                             "fluid": {"density": 1000.0, "viscosity": 1e-3}})
    assert given.to_dict()["fluid_name"] == "given in [fluid]"


def test_the_material_holds_its_wall_friction_and_flow_function_as_the_outlet_design_takes_them():
    """Built once when the scene is read (hopper.outlet.flowfunction); the scene's JSON is what it was (the given
    points, in order, and the given φ_w), and the models read the same values from the objects."""
    from hopper.outlet.flowfunction import FlowFunction, WallFriction

    table = _with({"material": {"wall_friction": [[1.0, 14.0], [4.0, 11.0]], "flow_function": [[1, 0.5], [4, 1.5]],
                                "source": "a shear test"}}, remove=(("material", "phi_w"),))
    m = scene_from_dict(table).material
    assert isinstance(m.wall_friction, WallFriction) and isinstance(m.flow_function, FlowFunction)
    assert (m.phi_w, m.wall_angle, m.wall_friction.at(2.5), m.flowability) == (None, 14.0, 12.5, None)
    assert m.flow_function.strength(2.5) == pytest.approx(1.0) and m.flow_function.source == "a shear test"
    d = scene_from_dict(table).to_dict()
    assert (d["phi_w"], d["wall_friction_points"]) == (None, [{"consolidation_stress": 1.0, "phi_w": 14.0},
                                                              {"consolidation_stress": 4.0, "phi_w": 11.0}])
    given = scene_from_dict(_with({"material": {"flowability": 4.0}}))
    assert (given.material.phi_w, given.material.wall_angle, given.material.flowability) == (12.0, 12.0, 4.0)
    assert given.material.flow_function.strength(8.0) == 2.0 and scene_from_dict(GOOD).material.flow_function is None
    assert (given.to_dict()["phi_w"], given.to_dict()["wall_friction_points"]) == (12.0, [])
