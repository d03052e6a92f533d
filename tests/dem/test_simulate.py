"""Whole runs of small 2D scenes: reproducibility, checkpoint-resume, Beverloo's slot range, re-insertion; and of a
small 3D slot hopper (spheres in a wedge): its rate per metre of depth and its depth boundaries."""
import copy
import math

import numpy as np
import pytest

from hopper.dem import integrate as K
from hopper.dem.measure import BEVERLOO_K_RANGE, beverloo
from hopper.dem.scene import scene_from_dict
from hopper.dem.simulate import MAX_OVERLAP, Simulation
from hopper.dem.system import particle_mass

# reduced units: d = 1, disc mass π/4 ρ d² = 1, g = 1, K = 2e4 m g/d
SMALL = {
    "scene": {"dimension": 2, "seed": 7, "gravity": 1.0},
    "particles": {"count": 250, "diameter": 1.0, "dispersity": 0.2, "density": 4 / math.pi},
    "contact": {"stiffness": 2.0e4, "restitution": 0.5, "friction": 0.5},
    "wall_contact": {"friction": 0.3},
    "hopper": {"half_angle": 25.0, "outlet": 6.0, "height": 15.0, "bin_height": 30.0},
    "fill": {"solid_fraction": 0.4, "ke_threshold": 1e-3},
    "run": {"discharge_time": 15.0},
}

#: a slot hopper (spheres in a wedge, 3D) in reduced units (d = m = g = 1): slot 6 d, depth 4 d, periodic
SLOT = {
    "scene": {"dimension": 3, "seed": 7, "gravity": 1.0},
    "particles": {"count": 500, "diameter": 1.0, "dispersity": 0.1, "density": 6 / math.pi},
    "contact": {"stiffness": 2.0e4, "restitution": 0.5, "friction": 0.5},
    "wall_contact": {"friction": 0.3},
    "hopper": {"geometry": "wedge", "half_angle": 25.0, "outlet": 6.0, "height": 10.0, "bin_height": 30.0,
               "depth": 4.0},
    "fill": {"ke_threshold": 1e-3},
    "run": {"discharge_time": 40.0},
}


def slot(depth: float = 4.0, boundary: str = "periodic", **changes):
    """SLOT with hopper.depth = depth (125 spheres per d of depth: the same fill height) and depth_boundary."""
    d = copy.deepcopy(SLOT)
    d["hopper"].update(depth=depth, depth_boundary=boundary)
    d["particles"]["count"] = int(round(125 * depth))
    for path, value in changes.items():
        table, key = path.split("__")
        d.setdefault(table, {})[key] = value
    return scene_from_dict(d)


def scene(**changes):
    d = copy.deepcopy(SMALL)
    for path, value in changes.items():
        table, key = path.split("__")
        if value is None:
            d[table].pop(key, None)
        else:
            d.setdefault(table, {})[key] = value
    return scene_from_dict(d)


def test_same_seed_same_trajectory_other_seed_another():
    a, b = Simulation(scene()), Simulation(scene())
    c = Simulation(scene(scene__seed=8))
    for s in (a, b, c):
        s.run(stop_after_steps=3000)
    assert np.array_equal(a.system.x, b.system.x) and np.array_equal(a.system.w, b.system.w)
    assert not np.array_equal(a.system.x, c.system.x)


def test_steps_are_the_same_however_the_kernel_calls_are_split():
    """System.advance calls the kernel once per neighbour-list rebuild (integrate.advance returns after each, so
    that at most two list generations are alive): 3000 steps in one call, in 3000 calls of one step, or in calls of
    97 give the same state bit for bit, and the kernel does stop at rebuilds (more calls than one)."""
    systems = [scene().build() for _ in range(3)]
    calls = []
    kernel = K.advance

    def counting(*args):
        calls.append(args[-1])
        return kernel(*args)

    K.advance = counting
    try:
        systems[0].advance(3000)
        rebuild_calls = len(calls)
        for _ in range(3000):
            systems[1].advance(1)
        for _ in range(3000 // 97):
            systems[2].advance(97)
        systems[2].advance(3000 % 97)
    finally:
        K.advance = kernel
    assert rebuild_calls > 1
    for other in systems[1:]:
        for key, value in systems[0].arrays.items():
            assert np.array_equal(value, other.arrays[key]), key


def test_checkpoint_resume_equals_the_uninterrupted_run(tmp_path):
    sc = scene(run__discharge_time=4.0)
    full = Simulation(sc)
    whole = full.run()
    path = str(tmp_path / "ck.npz")
    first = Simulation(sc)
    assert first.run(checkpoint=path, stop_after_steps=full.open_step // 2) is None  # killed in the fill
    assert first.phase == "settle"
    second = Simulation.resume(sc, path)
    more = full.open_step - second.system.step + 3000
    assert second.run(checkpoint=path, stop_after_steps=more) is None  # killed in the discharge
    assert second.phase == "discharge"
    resumed = Simulation.resume(sc, path).run()
    keep = lambda r: {k: v for k, v in r.to_dict().items() if "per_second" not in k and k != "wall_time"}
    assert keep(resumed) == keep(whole)
    assert whole.discharged_mass > 0


def test_checkpoint_of_another_scene_is_refused(tmp_path):
    from hopper.errors import InvalidInput
    path = str(tmp_path / "ck.npz")
    Simulation(scene()).run(checkpoint=path, stop_after_steps=100)
    with pytest.raises(InvalidInput, match="checkpoint"):
        Simulation.resume(scene(scene__seed=3), path)


def test_flat_bottomed_2d_silo_discharges_within_beverloo_slot_range():
    """Beverloo's slot form per unit length, W = C_slot ρ_2D √g (B − k d)^{3/2} with C_slot = 1.03 and k = 1.0-1.5
    (Mathews & Wu 2016, docs/reference.md §4.1), ρ_2D = disc density × areal solid fraction of the settled fill.

    Tolerance: C_slot was fitted to 3D slots of spheres, not to 2D discs, and Mathews et al. (2013) found Beverloo
    ~10 % high for their flat-bottomed tests; so the DEM rate must lie in [0.8 W(k=1.5), 1.2 W(k=1.0)] — the k band
    widened by 20 % each way for the 2D conversion. (Measured: 0.95 W(k=1.5), 16.8 ± 0.5 against 17.7.) A flat
    floor leaves stagnant corners: funnel flow."""
    sc = scene(particles__count=600, hopper__half_angle=90, hopper__height=None, hopper__width=24.0,
               hopper__outlet=8.0, hopper__bin_height=200.0, run__discharge_time=60.0, measure__window=[0.1, 0.5])
    r = Simulation(sc).run()
    rho2d = r.bulk_solid_fraction * sc.density
    lo = beverloo(True, rho2d, 1.0, 8.0, 1.0, BEVERLOO_K_RANGE[1])["mass_flow_rate"]
    hi = beverloo(True, rho2d, 1.0, 8.0, 1.0, BEVERLOO_K_RANGE[0])["mass_flow_rate"]
    assert 0.7 < r.bulk_solid_fraction < 0.9
    assert 0.8 * lo <= r.mass_flow_rate <= 1.2 * hi
    assert r.flow_pattern == "funnel"
    assert r.mass_flow_rate_error is not None and r.mass_flow_rate_error < 0.1 * r.mass_flow_rate
    from hopper.dem.simulate import format_run  # a flat bottom has no Rose–Tanaka entry to print

    text = format_run({**r.to_dict(), "engine": "hopper"}, plane=True)
    assert "flat bottom, C = 1.03" in text and "Rose-Tanaka" not in text


@pytest.mark.parametrize("dim", [2, 3])
def test_reinsertion_keeps_the_particles_in_play_and_inside_the_walls(dim):
    d = copy.deepcopy(SMALL)
    d["run"].update(reinsert=True, discharge_time=12.0)
    d["measure"] = {"window": [0.1, 1.5]}
    if dim == 3:
        d["scene"]["dimension"] = 3
        d["particles"].update(density=6 / math.pi, dispersity=0.1)
        d["fill"] = {"ke_threshold": 1e-3}
    sim = Simulation(scene_from_dict(d))
    r = sim.run()
    s = sim.system
    assert r.discharged_mass > 0.5 * sim.m0  # a good part of the contents went through the outlet ...
    assert s.n_active + s.cnt[K.PENDING] == 250  # ... and came back (or waits to)
    assert s.n_active > 200
    live = s.in_play()
    h = s.x[live, dim - 1]
    radial = np.hypot(s.x[live, 0], s.x[live, 1]) if dim == 3 else np.abs(s.x[live, 0])
    inside = radial + s.rad[live] <= sim.scene.wall_radius(np.clip(h, 0, None)) + 0.01
    assert np.all(inside | (h < 0))


def test_settled_3d_fill_rests_on_small_overlaps_and_the_walls_carry_its_weight():
    """A cone fill at rest: every overlap is of the size weight/K (K = 2e4 m g/d: well below 1 % of d), and the
    vertical force the walls and the plug exert equals the weight of the fill (static equilibrium), averaged over
    400 steps (the fill still rocks in its contacts: at the kinetic-energy threshold 1e-6 m g d per particle the
    instantaneous net force is up to 3e-3 of the weight; measured: its mean 3e-4)."""
    d = copy.deepcopy(SMALL)
    d["scene"]["dimension"] = 3
    d["particles"].update(count=300, density=6 / math.pi, dispersity=0.1)
    d["hopper"].update(half_angle=30.0, outlet=4.0, height=6.0, bin_height=25.0)
    d["fill"] = {"ke_threshold": 1e-6}
    sim = Simulation(scene_from_dict(d))
    s = sim.system
    while not sim._settled():
        s.advance(500)
    x, r = s.x, s.rad
    dist = np.linalg.norm(x[:, None] - x[None], axis=-1) + 10 * np.eye(len(r))
    overlap = np.max(r[:, None] + r[None] - dist)
    assert 0 < overlap < 0.01
    weight = float(np.sum(s.mass))
    # net force on the particles = gravity + contacts; at rest it vanishes, so the walls carry the weight
    net = []
    for _ in range(400):
        s.advance(1)
        net.append(float(np.sum(s.f[:, 2])))
    assert abs(float(np.mean(net))) < 1e-3 * weight


def test_python_example_runs():
    import importlib.util
    import os
    path = os.path.join(os.path.dirname(__file__), "..", "..", "examples", "dem_python_scene.py")
    spec = importlib.util.spec_from_file_location("dem_python_scene", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    d = mod.main(150)
    assert d["mass_flow_rate"] > 0 and d["flow_pattern"] == "mass"  # steep (20°), smooth (μ_w = 0.2) wedge


def test_a_clogged_outlet_gives_no_rate_and_says_so():
    """An outlet of 2 diameters (1.7 of the largest) arches at once: the run stops when nothing has left for 20
    transit times, with particles at rest over the opening; no rate, status "clogged", no flow-pattern verdict."""
    r = Simulation(scene(hopper__outlet=2.0, run__discharge_time=200.0)).run()
    assert r.mass_flow_rate is None and r.mass_flow_rate_error is None and r.window is None and not r.measured
    assert r.status == "clogged" and "clogged" in r.reason and "clogged" in r.run_end
    assert r.discharged_fraction < 0.1
    assert r.flow_pattern == "undetermined" and "no samples" in r.flow_pattern_reason


def test_a_fill_opened_before_it_settled_says_so(tmp_path):
    """fill.settle_steps = 3000 (a quarter of a free-fall time) opens the outlet while the poured fill still falls:
    the kinetic energy per particle at the opening is far above fill.ke_threshold, the result is not `settled` and
    its text says so. The criterion's own settling meets the threshold. A checkpoint of the older layout (six
    scalars) resumes with `settled` unknown."""
    from hopper.dem.simulate import format_run

    early = Simulation(scene(fill__settle_steps=3000, run__discharge_time=2.0)).run()
    assert early.settled is False and early.settle_kinetic_energy > 10 * early.settle_kinetic_energy_threshold
    text = format_run({**early.to_dict(), "engine": "hopper"}, plane=True)
    assert "caveat: the fill had not settled when the outlet opened" in text
    sim = Simulation(scene(run__discharge_time=2.0))
    settled = sim.run()
    assert settled.settled is True
    assert "had not settled" not in format_run({**settled.to_dict(), "engine": "hopper"}, plane=True)
    path = str(tmp_path / "old.npz")
    state = sim.state_dict()
    state["meta_scalars"] = state["meta_scalars"][:6]
    np.savez(path, **state)
    assert Simulation.resume(sim.scene, path).result().settled is None


def test_a_flow_that_stops_beside_the_outlet_is_stalled():
    """A flat-bottomed bin keeps a heap on its floor beside the outlet: with the window's end at 100 % of the
    contents the window is never reached, and the run says the flow stopped (not that the outlet clogged)."""
    sc = scene(particles__count=300, hopper__half_angle=90, hopper__height=None, hopper__width=24.0,
               hopper__outlet=6.0, hopper__bin_height=100.0, run__discharge_time=200.0, measure__window=[0.1, 1.0])
    r = Simulation(sc).run()
    assert r.status == "stalled" and r.mass_flow_rate is None and "flow stopped" in r.reason
    assert 0.5 < r.discharged_fraction < 1.0


def test_particles_through_the_plug_fail_the_run(monkeypatch):
    """Were the per-step displacement check off, a fill poured at 1e6 would pass through the plug in one step:
    the run stops before the discharge, saying so, instead of reporting the flow of what is left."""
    from hopper.dem.scene import Scene
    from hopper.dem.simulate import DemRunFailed
    monkeypatch.setattr(Scene, "check_speed", lambda self: None)
    with pytest.raises(DemRunFailed, match="passed through the plug or the walls"):
        Simulation(scene(fill__velocity=-1e6)).run()


def test_a_fill_compressed_beyond_max_overlap_fails_the_run(monkeypatch):
    """The settled fill's largest overlap (about 2e-3 of a diameter here) is checked against MAX_OVERLAP before
    the outlet opens (a lowered limit stands for a too soft contact law)."""
    from hopper.dem import simulate
    monkeypatch.setattr(simulate, "MAX_OVERLAP", 1e-4)
    with pytest.raises(simulate.DemRunFailed, match="compressed beyond"):
        Simulation(scene()).run()


def test_ctrl_c_in_a_run_saves_the_checkpoint_and_restores_the_handler(tmp_path):
    """SIGINT during Simulation.run is taken at the next chunk boundary: the checkpoint is written, Interrupted
    (a KeyboardInterrupt) raised, the previous handler back in place; the checkpoint continues the same run."""
    import os
    import signal

    from hopper.dem.simulate import Interrupted
    sc = scene(run__discharge_time=4.0)
    path = str(tmp_path / "ck.npz")
    sim = Simulation(sc)
    before = signal.getsignal(signal.SIGINT)
    calls = []

    def progress(n):
        calls.append(n)
        if len(calls) == 5:
            os.kill(os.getpid(), signal.SIGINT)
    with pytest.raises(Interrupted) as info:
        sim.run(progress=progress, checkpoint=path)
    assert info.value.checkpoint == path and len(calls) == 5 and sim.system.step == 5 * sim.chunk
    assert signal.getsignal(signal.SIGINT) is before
    resumed = Simulation.resume(sc, path)
    assert resumed.system.step == sim.system.step
    assert np.array_equal(resumed.system.x, sim.system.x)


def test_ctrl_c_in_the_last_chunk_is_an_interrupted_run_not_a_finished_one(tmp_path):
    """SIGINT during the chunk that ends the run: Interrupted (the CLI exits 130), not a result as if nothing had
    happened (the old loop ended on the phase and never looked at the request)."""
    import os
    import signal

    from hopper.dem.simulate import Interrupted
    sim = Simulation(scene(run__discharge_time=4.0))

    def progress(n):
        if sim.phase == "done":
            os.kill(os.getpid(), signal.SIGINT)
    with pytest.raises(Interrupted):
        sim.run(progress=progress)
    assert sim.phase == "done"


def test_the_static_overlap_estimate_is_the_scale_of_the_settled_overlaps():
    """Scene.static_overlap (the fill's weight over the widest section, one contact per particle cross-section)
    is a lower-end estimate: the settled fill's largest overlap lies between it and 30 times it (force chains
    carry several times the mean force; measured 3.3 times here, 13-20 in the examples)."""
    from hopper.dem import measure
    sim = Simulation(scene())
    s = sim.system
    while not sim._settled():
        s.advance(sim.chunk)
    a = s.arrays
    pair, wall = measure.max_overlap(a["x"], a["rad"], a["active"], a["nb_start"], a["nb_j"], a["wmask"], a["walls"],
                                     a["g"])
    est = sim.scene.static_overlap()  # over the smallest diameter; max_overlap: over the pair's smaller one
    assert est["contact"] <= max(pair, wall) <= 30 * est["contact"]


def test_the_slot_rate_per_metre_of_depth_does_not_depend_on_the_periodic_depth():
    """A periodic depth of 4 d and of 8 d (twice the spheres, the same fill height): the same discharge rate per
    metre of depth within two combined standard errors (the rate is W/L, the mass discharged over the depth)."""
    a, b = (Simulation(slot(depth)).run() for depth in (4.0, 8.0))
    assert a.status == b.status == "measured"
    assert abs(a.mass_flow_rate - b.mass_flow_rate) < 2 * math.hypot(a.mass_flow_rate_error, b.mass_flow_rate_error)
    # per metre of depth: the discharged mass over the depth, the same fill at either depth
    total = float(np.sum(particle_mass(3, slot(8.0).radii(), 6 / math.pi)))
    assert b.discharged_mass == pytest.approx(total / 8.0, rel=0.05)


@pytest.mark.parametrize("boundary", ["walls", "periodic"])
def test_a_slot_keeps_its_spheres_within_its_depth(boundary):
    """Walled depth: no centre ever gets past y = ±(L/2 − R (1 − MAX_OVERLAP)) (through an end wall), at any chunk
    of the pour and the discharge; periodic depth: every centre stays in [−L/2, L/2)."""
    sc = slot(4.0, boundary)
    sim = Simulation(sc)
    worst = []

    def check(_):
        a = sim.system.arrays
        live = a["active"] == 1
        y, r = a["x"][live, 1], a["rad"][live]
        if len(y):
            worst.append(float(np.max(np.abs(y) + (r * (1 - MAX_OVERLAP) if boundary == "walls" else 0.0))))

    r = sim.run(progress=check)
    assert r.status == "measured" and r.mass_flow_rate > 0
    assert len(worst) > 100 and max(worst) <= 0.5 * sc.depth


@pytest.mark.parametrize("boundary", ["periodic", "walls"])
def test_slot_reinsertion_keeps_the_spheres_in_play_inside_the_walls_and_the_depth(boundary):
    """run.reinsert in a slot: the spheres that leave come back (into the box |x| < radius, |y| < L/2 at the top of
    the pour) and stay inside the inclined walls and the depth."""
    sc = slot(4.0, boundary, run__reinsert=True, run__discharge_time=30.0, measure__window=[0.1, 1.5])
    sim = Simulation(sc)
    r = sim.run()
    s = sim.system
    assert r.discharged_mass * sc.depth > 0.5 * sim.m0  # per metre of depth: a good part went through ...
    assert s.n_active + s.cnt[K.PENDING] == sc.count and s.n_active > 0.8 * sc.count  # ... and came back
    live = s.in_play()
    radial, h = sc.flow_coordinates(s.x[live])
    assert np.all((radial + s.rad[live] <= sc.wall_radius(np.clip(h, 0, None)) + 0.01) | (h < 0))
    assert np.all(np.abs(s.x[live, 1]) <= 0.5 * sc.depth)
