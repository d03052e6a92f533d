"""Renumbering the particles in cell order (hopper.dem.ordering): a permutation into cell order, the touching
pairs and their histories carried into the new numbering, and no change of the physics beyond the order of the
sums (forces, torques and short trajectories by particle id)."""
import math

import numpy as np
import pytest

from hopper.dem import integrate as K
from hopper.dem.cells import bin_particles
from hopper.dem.history import NO_ROW
from hopper.dem.ordering import SORT_EVERY, cell_order, renumber_touching
from hopper.dem.scene import scene_from_dict
from hopper.dem.simulate import Simulation
from hopper.dem.system import System

#: a small 3D cone with friction and rolling resistance, reduced units (d = m = g = 1)
CONE = {
    "scene": {"dimension": 3, "seed": 3, "gravity": 1.0},
    "particles": {"count": 400, "diameter": 1.0, "dispersity": 0.1, "density": 6 / math.pi},
    "contact": {"stiffness": 2.0e4, "restitution": 0.5, "friction": 0.5, "rolling_friction": 0.1},
    "wall_contact": {"friction": 0.3},
    "hopper": {"half_angle": 25.0, "outlet": 5.0, "height": 8.0, "bin_height": 12.0},
    "fill": {"ke_threshold": 1e-3},
    "run": {"discharge_time": 10.0},
}


#: steps of the pour after which the fill is falling onto the cone and colliding (measured: 351 touching pairs, 76
#: wall contacts, sliding displacements up to 6e-3 d, a rebuild every ~40 steps)
POURED = 6000


def poured(steps: int) -> System:
    """The cone's fill after `steps` steps (falling and colliding: many sliding and rolling histories)."""
    system = Simulation(scene_from_dict(CONE)).system
    system.advance(steps)
    return system


def copy_of(system: System, sort_now: bool) -> System:
    """A copy whose next rebuild renumbers the particles (sort_now) or never does."""
    a = {k: np.array(v, copy=True) for k, v in system.arrays.items()}
    if sort_now:
        a["cnt"][K.NEXT_SORT] = a["cnt"][K.STEP]
    else:
        a["sim"][K.SORT] = 0.0
    return System(system.dim, a)


def test_cell_order_puts_the_binned_particles_in_cell_order_and_the_others_last():
    s = poured(0)
    a = s.arrays
    active = a["active"].copy()
    active[::7] = 0  # some out of play
    perm = cell_order(a["g"], a["x"], active)
    assert np.array_equal(np.sort(perm), np.arange(len(perm)))
    _, order = bin_particles(a["g"], a["x"], active)
    assert np.array_equal(perm[:len(order)], order)
    assert np.array_equal(perm[len(order):], np.nonzero(active == 0)[0])


def test_renumbered_touching_pairs_keep_their_rows_and_flip_the_sliding_history_of_reversed_pairs():
    """A random half list with random slots under a random permutation: every touching pair, named by its old
    particles, keeps its row; a pair whose order is reversed has its tangential history (slots 0-2) negated and
    its rolling history (3-5) kept; no pair without a row survives."""
    rng = np.random.default_rng(5)
    n = 60
    pairs = sorted({tuple(sorted(rng.choice(n, 2, replace=False))) for _ in range(300)})
    start = np.zeros(n + 1, np.int64)
    for i, _ in pairs:
        start[i + 1] += 1
    start = np.cumsum(start)
    nb_j = np.array([j for _, j in pairs], np.int32)
    touching = rng.random(len(pairs)) < 0.4
    slot = np.full(len(pairs), NO_ROW, np.int32)
    slot[touching] = rng.permutation(int(touching.sum())).astype(np.int32)
    ph = rng.standard_normal((int(touching.sum()), 6))
    before = ph.copy()
    perm = rng.permutation(n)
    new_of = np.argsort(perm)
    s2, j2, slot2 = renumber_touching(perm, start, nb_j, slot, ph)
    got = {}
    for i in range(n):
        for k in range(s2[i], s2[i + 1]):
            assert j2[k] > i
            got[(int(perm[i]), int(perm[j2[k]]))] = int(slot2[k])
    want = {}
    for (i, j), row in zip(pairs, slot):
        if row != NO_ROW:
            reversed_ = new_of[i] > new_of[j]
            want[(j, i) if reversed_ else (i, j)] = int(row)
            sign = -1.0 if reversed_ else 1.0
            assert np.array_equal(ph[row, :3], sign * before[row, :3]) and np.array_equal(ph[row, 3:], before[row, 3:])
    assert got == want


def test_a_renumbering_changes_no_force_and_no_torque():
    """From one state of a pouring fill (sliding, rolling and wall contacts with history), the forces and torques
    computed after a rebuild with and without a renumbering are the same particle by particle to round-off (only
    the order of the sums differs; measured 4e-17 of the largest force, 9e-17 of the largest torque); the
    renumbered particles are in cell order. Were a reversed pair's sliding history not negated, its tangential
    force would point the wrong way (measured: this test then fails by 0.23 of the largest force, and the next
    one by 0.018 d)."""
    s = poured(POURED)
    assert s.arrays["cnt"][K.NEXT_SORT] > SORT_EVERY  # renumbered already
    plain, sorted_ = copy_of(s, False), copy_of(s, True)
    for system in (plain, sorted_):
        system.refresh()
    rows = sorted_.index_of(plain.arrays["tag"])
    for key in ("f", "tq"):
        a, b = plain.arrays[key], sorted_.arrays[key][rows]
        assert np.abs(a - b).max() <= 1e-12 * np.abs(a).max(), key
    assert not np.array_equal(plain.arrays["tag"], sorted_.arrays["tag"])
    held = plain.arrays["nb_slot"][plain.arrays["nb_slot"] != NO_ROW]
    assert len(held) > 100 and np.abs(plain.arrays["ph"][held, :3]).max() > 1e-3  # sliding histories to carry
    assert np.count_nonzero(sorted_.arrays["nb_slot"] != NO_ROW) == np.count_nonzero(plain.arrays["nb_slot"] != NO_ROW)
    b = sorted_.arrays
    _, order = bin_particles(b["g"], b["x"], b["active"])
    assert np.array_equal(order, np.arange(len(order)))


def test_runs_with_and_without_renumbering_agree_particle_by_particle_over_a_short_run():
    """300 steps of the pouring fill renumbered every 50 steps and never: positions by particle id agree to 1e-9 d
    (round-off grows along a collisional trajectory; measured 1.6e-14 d over 7 rebuilds) and the same contacts touch."""
    s = poured(POURED)
    never, often = copy_of(s, False), copy_of(s, True)
    often.arrays["sim"][K.SORT] = 50
    never.advance(300)
    often.advance(300)
    assert often.arrays["cnt"][K.NEXT_SORT] > often.step - 50  # it did renumber on the way
    assert np.abs(never.by_id("x") - often.by_id("x")).max() < 1e-9
    assert np.count_nonzero(never.arrays["nb_slot"] != NO_ROW) == np.count_nonzero(often.arrays["nb_slot"] != NO_ROW)


def test_a_negative_interval_is_refused():
    from hopper.errors import InvalidInput
    sc = scene_from_dict(CONE)
    with pytest.raises(InvalidInput, match="sort_every"):
        System.create(positions=np.zeros((sc.count, 3)), refresh=False, sort_every=-1, **sc.system_args())


def test_a_snapshot_names_each_particle_by_its_id_after_a_renumbering(tmp_path):
    """The extended XYZ ids are the particles' indices at creation: after a renumbering each id still carries the
    radius the scene gave that particle (the radii are polydisperse) and the position `by_id` gives it."""
    from hopper.dem.snapshot import read_extxyz, write_extxyz
    s = copy_of(poured(POURED), True)
    s.refresh()
    assert not np.array_equal(s.arrays["tag"], np.arange(len(s.arrays["tag"])))
    path = str(tmp_path / "frame.xyz")
    write_extxyz(path, s, 0.0)
    frame = read_extxyz(path)
    radii = scene_from_dict(CONE).radii()
    assert np.allclose(frame["radius"], radii[frame["id"]], rtol=1e-7, atol=0)  # written to 8 digits
    assert np.allclose(frame["x"], s.by_id("x")[frame["id"]], rtol=1e-7, atol=1e-7)
