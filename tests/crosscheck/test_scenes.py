"""Swept scenes: the hopper volume, the fill height kept across half-angles, the scenes a sweep refuses."""
import copy
import math
import pathlib

import numpy as np
import pytest

from hopper.crosscheck import scenes
from hopper.dem.scene import load_scene, scene_from_dict
from hopper.errors import InvalidInput

EXAMPLES = pathlib.Path(__file__).parent.parent.parent / "examples"
CONE = load_scene(EXAMPLES / "crosscheck-cone.toml")


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("top", [0.3, 1.0, 1.7])
def test_hopper_volume_is_the_integral_of_the_section(dim, top):
    """V(top) = ∫ A(h) dh with A = π r(h)² (cone) or 2 r(h) (wedge), r = r0 + h tan θ below H, r(H) above."""
    r0, tan_t, height = 0.2, 0.6, 1.0
    h = np.linspace(0.0, top, 200001)
    r = r0 + np.minimum(h, height) * tan_t
    area = math.pi * r**2 if dim == 3 else 2.0 * r
    assert scenes.hopper_volume("cone" if dim == 3 else "wedge", r0, tan_t, height, top) == pytest.approx(np.trapezoid(area, h), rel=1e-9)


@pytest.mark.parametrize("path", sorted(EXAMPLES.glob("crosscheck-*.toml")), ids=lambda p: p.name)
@pytest.mark.parametrize("half_angle", [10.0, 25.0, 45.0])
def test_every_half_angle_is_filled_to_the_same_height(path, half_angle):
    """The swept scene's particles fill the hopper to the height the given scene's do, to the sampling error of their
    sizes (three standard errors of the total particle volume, over the section at that height), with the outlet,
    converging height, material and seed kept, and walls tall enough for the pour."""
    base = load_scene(path)
    nu = 0.6 if base.dim == 3 else 0.8
    swept = scenes.at_half_angle(base, half_angle, nu)
    h_base, h_swept = scenes.fill_height(base, nu), scenes.fill_height(swept, nu)
    vol = swept.radii() ** swept.dim
    spread = 3.0 * np.std(vol) / np.mean(vol) / math.sqrt(swept.count)  # relative, of the total volume
    total = scenes.hopper_volume(swept.geometry, 0.5 * swept.outlet, math.tan(swept.theta), swept.height, h_swept)
    section = 2 * swept.top_radius if swept.plane_flow else math.pi * swept.top_radius**2
    assert swept.count != base.count or half_angle == base.half_angle_deg
    assert abs(h_swept - h_base) <= spread * total / section
    assert (swept.outlet, swept.height, swept.seed, swept.particle_law) == (base.outlet, base.height, base.seed,
                                                                            base.particle_law)
    assert swept.half_angle_deg == half_angle and swept.bin_height >= base.bin_height
    assert swept.run["stop_after_window"] is False  # the sweep sets it, not the scene


def test_quick_scene_has_fewer_particles():
    assert scenes.quick(CONE).count == scenes.QUICK_PARTICLES[3] < CONE.count


def _with(**tables):
    data = copy.deepcopy(CONE.to_dict())
    for table, values in tables.items():
        data.setdefault(table, {}).update(values)
    return data


@pytest.mark.parametrize("change, says", [
    ({"hopper": {"half_angle": 90.0, "width": 0.06, "height": None}}, "flat-bottomed bin"),
    ({"fill": {"bottom": 0.004}}, "fill.bottom is set"),
    ({"measure": {"fields": False}}, "measure.fields = false"),
])
def test_scenes_a_sweep_cannot_change_are_refused(change, says):
    data = _with(**change)
    data["hopper"] = {k: v for k, v in data["hopper"].items() if v is not None}
    with pytest.raises(InvalidInput, match=says):
        scenes.check_sweepable(scene_from_dict(data))


def test_a_scene_too_big_at_a_wide_angle_names_the_angle():
    with pytest.raises(InvalidInput, match="swept to 85°"):
        scenes.at_half_angle(CONE, 85.0, 0.6)


@pytest.mark.parametrize("angle", [0.0, 90.0, -5.0])
def test_half_angle_out_of_range(angle):
    with pytest.raises(InvalidInput, match="between 0 and 90"):
        scenes.at_half_angle(CONE, angle, 0.6)


def test_a_sweep_warns_of_clogging_where_the_literature_says_it_happens():
    """2D discs: at any slot width (Janda et al. 2008); 3D: below D/d = 4.94 (Zuriguel et al. 2005), not above."""
    wedge = load_scene(str(EXAMPLES / "crosscheck-wedge.toml"))
    (text,) = scenes.clogging_warnings(wedge)
    assert "8 disc diameters" in text and "Janda" in text
    cone = load_scene(str(EXAMPLES / "crosscheck-cone.toml"))
    assert cone.outlet / cone.diameter == pytest.approx(8.0) and scenes.clogging_warnings(cone) == []
    data = cone.to_dict()
    data["hopper"]["outlet"] = 4.5 * cone.diameter
    data["particles"]["count"] = 500  # what the narrower hopper holds
    (narrow,) = scenes.clogging_warnings(scene_from_dict(data))
    assert "4.5 particle diameters" in narrow and "Zuriguel" in narrow


def test_another_seed_changes_the_fill_and_nothing_else():
    cone = load_scene(str(EXAMPLES / "crosscheck-cone.toml"))
    assert scenes.with_seed(cone, cone.seed) is cone
    other = scenes.with_seed(cone, cone.seed + 1)
    assert other.seed == cone.seed + 1
    assert {**other.to_dict(), "scene": None} == {**cone.to_dict(), "scene": None}


def test_a_steep_slot_hopper_is_poured_whole_and_easier_fills_are_unchanged(monkeypatch):
    """The slot hopper swept to 65° (seed 1, the calibrated ν of docs/crosscheck.md) stopped its pour at 10737 of
    10809 particles under LAMMPS's 200 misses in a row: most of the pour box lies outside the steep walls. It is poured
    whole now, and a fill that succeeded before is bit-identical under the old limit (the limit only ends a pour)."""
    from hopper.dem import fill

    slot = load_scene(EXAMPLES / "crosscheck-slot.toml")
    steep = scenes.with_seed(scenes.at_half_angle(slot, 65.0, 0.5197), 1)
    assert len(steep.build(refresh=False).x) == steep.count
    easy = scenes.at_half_angle(slot, 35.0, 0.5197)
    now = easy.build(refresh=False).x.copy()
    monkeypatch.setattr(fill, "MAX_TRIES_PER_PARTICLE", 200)
    with pytest.raises(InvalidInput, match="only 10737 of 10809"):
        steep.build(refresh=False)
    assert np.array_equal(easy.build(refresh=False).x, now)


WEDGE = load_scene(EXAMPLES / "crosscheck-wedge.toml")
"""The slot of discs: its calibrated stiffness presses a fill 32 slot widths deep together by more than the limit."""


def test_a_deep_fill_is_stiffened_just_enough_and_the_time_step_follows():
    """At B/d = 32 the unstiffened estimate is above MAX_STATIC_OVERLAP; stiffened, K grows by δ/δ_max (linear
    springs, δ ∝ 1/K), every seed's estimate falls just below δ_max (within 1 %, the rounding of K up at three figures), the
    other constants of the law are kept, and the time step (steps_per_collision) falls as t_c ∝ 1/√K at fixed
    restitution (eq. 13.2)."""
    from hopper.dem.scene import MAX_STATIC_OVERLAP, unchecked_scene

    soft = WEDGE.particle_law.stiffness
    stiff = scenes.at_outlet(WEDGE, 32.0, 15.0, 0.8, seeds=[1, 2, 3])
    k_new = stiff.particle_law.stiffness
    data = stiff.to_dict()
    data["contact"]["stiffness"] = soft  # the scene as it was before the stiffening
    before = unchecked_scene(data).static_overlap()["contact"]
    assert before > MAX_STATIC_OVERLAP  # the case the sweep refused
    assert scenes.stiffen(data, MAX_STATIC_OVERLAP, [1, 2, 3]) == {"contact": soft}  # the wall takes [contact]'s K
    assert data["contact"]["stiffness"] == k_new
    worst = max(unchecked_scene({**data, "scene": {**data["scene"], "seed": s}}).static_overlap()["contact"]
                for s in (1, 2, 3))
    assert 0.99 * MAX_STATIC_OVERLAP < worst < MAX_STATIC_OVERLAP
    assert k_new / soft == pytest.approx(before / MAX_STATIC_OVERLAP, rel=0.01)
    data["contact"]["stiffness"] = soft
    soft_scene = unchecked_scene(data)  # scene_from_dict refuses it
    assert stiff.wall_law.stiffness == k_new and stiff.particle_law.friction == soft_scene.particle_law.friction
    assert stiff.particle_law.restitution == soft_scene.particle_law.restitution
    assert stiff.time_step() / soft_scene.time_step() == pytest.approx(math.sqrt(soft / k_new), rel=1e-9)


def test_an_outlet_whose_fill_passes_keeps_its_stiffness():
    """The points a sweep ran before the stiffening are the ones it runs now: below the limit nothing changes."""
    for ratio in (6.0, 24.0):
        swept = scenes.at_outlet(WEDGE, ratio, 15.0, 0.8, seeds=[1, 2, 3])
        assert swept.particle_law.stiffness == WEDGE.particle_law.stiffness
        assert swept.to_dict()["contact"] == WEDGE.to_dict()["contact"]


def test_hertz_contacts_are_stiffened_by_the_three_halves_power_and_a_wall_of_its_own_separately():
    """δ ∝ (F/K)^(2/3) for Hertz: K grows by (δ/δ_max)^(3/2); a [wall_contact] with its own, softer stiffness is
    raised on its own estimate."""
    from hopper.dem.scene import unchecked_scene

    data = WEDGE.to_dict()
    data["contact"].update(hertz=True, stiffness=2.0e7, hertz_reference_speed=1.0)
    data["wall_contact"] = {**data.get("wall_contact", {}), "hertz": True, "stiffness": 1.0e7}
    before = unchecked_scene(data).static_overlap()
    target = 0.5 * min(before.values())
    raised = scenes.stiffen(data, target, [WEDGE.seed])
    assert set(raised) == {"contact", "wall_contact"}
    for table, k0 in (("contact", 2.0e7), ("wall_contact", 1.0e7)):
        assert data[table]["stiffness"] / k0 == pytest.approx((before[table] / target) ** 1.5, rel=0.01)
        assert 0.99 * target < unchecked_scene(data).static_overlap()[table] < target


@pytest.mark.parametrize("value", [0.0, -0.001, 0.011, float("nan")])
def test_a_max_overlap_outside_the_scene_limit_is_refused(value):
    with pytest.raises(InvalidInput, match="--max-overlap"):
        scenes.at_outlet(WEDGE, 12.0, 15.0, 0.8, max_overlap=value)


def test_a_large_outlet_past_the_work_limit_is_refused_or_given_the_limit_asked_for():
    """The 25° cone at D/d = 24 (about 108,000 spheres) may take more than MAX_PARTICLE_STEPS at its step limits:
    refused by default, naming the key; with max_particle_steps it gets that limit, and only it: the 16 d scene,
    within the package's limit, is the same scene with or without the option (its points stay valid)."""
    from hopper.dem.budget import MAX_PARTICLE_STEPS, worst_work

    with pytest.raises(InvalidInput, match="D/d = 24 .*raise run.max_particle_steps"):
        scenes.at_outlet(CONE, 24.0, 25.0, 0.6)
    big = scenes.at_outlet(CONE, 24.0, 25.0, 0.6, max_particle_steps=4e11)
    assert big.run["max_particle_steps"] == 4e11 and MAX_PARTICLE_STEPS < worst_work(big) <= 4e11
    assert (scenes.at_outlet(CONE, 16.0, 25.0, 0.6, max_particle_steps=4e11).to_dict()
            == scenes.at_outlet(CONE, 16.0, 25.0, 0.6).to_dict())
    with pytest.raises(InvalidInput, match="--max-particle-steps"):
        scenes.at_outlet(CONE, 16.0, 25.0, 0.6, max_particle_steps=1e10)
