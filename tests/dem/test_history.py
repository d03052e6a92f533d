"""The contact-history pool: rows follow their pair through rebuilds, are given back zeroed, grow without loss;
a system keeping rows for touching contacts only gives the forces of one keeping a row for every list pair."""
import copy
import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from hopper.dem import integrate as K
from hopper.dem.history import (NO_ROW, POOL_START, carry_rows, empty_pool, grow, pool_is_consistent, release_all,
                                row_width)
from hopper.dem.scene import scene_from_dict
from hopper.dem.walls import wall_distance


def _pool(rows: np.ndarray, slots: np.ndarray):
    """A pool whose rows `slots` (≥ 0) hold `rows[slot]`, the others free."""
    hist, free = empty_pool(rows.shape[1], len(rows))
    held = slots[slots != NO_ROW]
    hist[held] = rows[held]
    stack = np.array([r for r in range(len(rows) - 1, -1, -1) if r not in set(held.tolist())], np.int32)
    free[:len(stack)] = stack
    return hist, free, len(stack)


def test_rows_are_carried_to_the_same_pair_and_released_for_fresh_and_dropped_pairs():
    rows = np.arange(1.0, 19.0).reshape(6, 3)
    old_start = np.array([0, 2, 3, 3])
    old_j = np.array([1, 2, 2])
    old_slot = np.array([4, 1, 2], np.int32)
    hist, free, nfree = _pool(rows, old_slot)
    new_start = np.array([0, 1, 2, 2])
    new_j = np.array([2, 2])  # pair (0, 1) gone (its row is given back), (0, 2) and (1, 2) kept
    fresh = np.zeros(3, np.int8)
    slot, nfree = carry_rows(old_start, old_j, old_slot, new_start, new_j, fresh, hist, free)
    # renumbered in list order: the pairs' histories now in rows 0 and 1, the rest zero and free from row 2 up
    assert slot.tolist() == [0, 1] and np.array_equal(hist[[0, 1]], rows[[1, 2]]) and not hist[2:].any()
    assert pool_is_consistent(slot, hist, free, nfree) and free[nfree - 1] == 2
    fresh[2] = 1  # a particle put back since: its pairs start without history
    slot2, nfree = carry_rows(new_start, new_j, slot, new_start, new_j, fresh, hist, free)
    assert slot2.tolist() == [NO_ROW, NO_ROW] and not hist.any() and nfree == len(rows)
    assert pool_is_consistent(slot2, hist, free, nfree)


@settings(max_examples=60, deadline=None)
@given(cap=st.integers(1, 40), seed=st.integers(0, 2**31), width=st.sampled_from([3, 6]))
def test_renumbering_puts_the_rows_in_list_order_keeping_each_pairs_history(cap, seed, width):
    """Any assignment of rows to pairs (a list with more pairs than rows, some without one): after carry_rows onto
    the same list, pair k's history is what it was, in rows 0, 1, ... in list order, the other rows zero."""
    rng = np.random.default_rng(seed)
    pairs = cap + int(rng.integers(0, 10))
    used = int(rng.integers(0, cap + 1))
    slot = np.full(pairs, NO_ROW, np.int32)
    slot[rng.choice(pairs, used, replace=False)] = rng.permutation(cap)[:used]
    rows = rng.uniform(-1, 1, (cap, width))
    hist, free, nfree = _pool(rows, slot)
    start = np.array([0, pairs])  # one particle, partners 1 ... pairs
    partners = np.arange(1, pairs + 1)
    fresh = np.zeros(pairs + 1, np.int8)
    new, nfree = carry_rows(start, partners, slot, start, partners, fresh, hist, free)
    held = slot != NO_ROW
    assert np.array_equal(new[held], np.arange(used)) and (new[~held] == NO_ROW).all()
    assert np.array_equal(hist[:used], rows[slot[held]]) and not hist[used:].any()
    assert pool_is_consistent(new, hist, free, nfree)


def test_a_full_pool_grows_keeping_its_rows_and_free_stack():
    hist, free = empty_pool(6, 4)
    hist[:] = np.arange(24.0).reshape(4, 6)
    free[0] = 2  # one row free (zeroed), three held
    hist[2] = 0.0
    new_hist, new_free, nfree = grow(hist, free, 1)
    assert new_hist.shape == (6, 6) and nfree == 3
    assert np.array_equal(new_hist[:4], hist) and not new_hist[4:].any()
    assert sorted(new_free[:nfree].tolist()) == [2, 4, 5] and new_free[nfree - 1] == 4  # lowest new row on top
    assert pool_is_consistent(np.array([0, 1, 3], np.int32), new_hist, new_free, nfree)


def test_releasing_a_particles_contacts_zeroes_their_rows():
    hist, free = empty_pool(3, 3)
    nfree = 0
    hist[:] = 1.0
    slots = np.array([2, NO_ROW, 0], np.int32)
    hist[1] = 0.0
    free[0], nfree = 1, 1
    nfree = release_all(slots, hist, free, nfree)
    assert nfree == 3 and (slots == NO_ROW).all() and not hist.any()


@pytest.mark.parametrize("damage", ["twice", "out of range", "lost", "free not zero", "stack too long"])
def test_a_damaged_pool_is_recognised(damage):
    rows = np.ones((4, 3))
    slots = np.array([0, NO_ROW, 3], np.int32)
    hist, free, nfree = _pool(rows, slots)
    assert pool_is_consistent(slots, hist, free, nfree)
    if damage == "twice":
        slots[1] = 0
    elif damage == "out of range":
        slots[1] = 4
    elif damage == "lost":
        nfree -= 1
    elif damage == "free not zero":
        hist[free[0]] = 1.0
    else:
        nfree = 5
    assert not pool_is_consistent(slots, hist, free, nfree)


def test_row_widths():
    assert row_width(False) == 3 and row_width(True) == 6


#: a small 3D cone with rolling resistance on pairs and walls (reduced units: d = 1, m = 1, g = 1)
CONE = {
    "scene": {"dimension": 3, "seed": 3, "gravity": 1.0},
    "particles": {"count": 300, "diameter": 1.0, "dispersity": 0.2, "density": 6 / math.pi},
    "contact": {"stiffness": 2.0e4, "restitution": 0.5, "friction": 0.5, "rolling_friction": 0.1},
    "wall_contact": {"friction": 0.3, "rolling_friction": 0.2},
    "hopper": {"half_angle": 25.0, "outlet": 4.0, "height": 6.0, "bin_height": 30.0},
    "fill": {"solid_fraction": 0.2},
    "run": {"discharge_time": 10.0},
}


def _touching(a: dict) -> tuple[np.ndarray, np.ndarray]:
    """Which list pairs and which particle–wall pairs overlap at the current positions (by the definitions)."""
    x, rad = a["x"], a["rad"]
    i = np.repeat(np.arange(len(rad)), np.diff(a["nb_start"]))
    j = a["nb_j"]
    pairs = np.linalg.norm(x[i] - x[j], axis=1) < rad[i] + rad[j]
    n, nw = a["wslot"].shape
    walls = np.zeros((n, nw), bool)
    for p in range(n):
        for q in range(nw):
            if (a["wmask"][p] >> q) & 1:
                walls[p, q] = wall_distance(a["walls"][q], *x[p])[0] < rad[p]
    return pairs, walls


def _repooled(system, pair_rows: int, wall_rows: int):
    """A copy of the system whose history pools have these capacities (the rows in use kept)."""
    from hopper.dem.system import System
    a = {k: v.copy() for k, v in system.arrays.items()}
    for slots, hist, free, count, size in (("nb_slot", "ph", "pfree", K.PAIR_FREE, pair_rows),
                                           ("wslot", "wph", "wfree", K.WALL_FREE, wall_rows)):
        held = a[slots][a[slots] != NO_ROW]
        big, big_free = empty_pool(a[hist].shape[1], size)
        big[held] = a[hist][held]
        stack = np.setdiff1d(np.arange(size), held)[::-1].astype(np.int32)
        big_free[:len(stack)] = stack
        a[hist], a[free], a["cnt"][count] = big, big_free, len(stack)
    return System(system.dim, a)


def test_rows_are_held_by_the_touching_contacts_only_and_their_number_does_not_change_the_run():
    """A cone settling with rolling resistance on pairs and walls, stepped from pools of 4 rows that must grow and
    from pools sized once to a row per list pair and per particle–wall pair (what a dense history takes): the same
    trajectories bit for bit; and after the steps a contact holds a row exactly when its surfaces overlap at the
    positions of the last force computation, every row held once or free and zero."""
    built = scene_from_dict(copy.deepcopy(CONE)).build()
    n, nw = built.arrays["wslot"].shape
    pairs = 8 * n  # more list pairs than a 3D packing has
    small, large = _repooled(built, 4, 4), _repooled(built, pairs, n * nw)
    small.advance(4000)
    large.advance(4000)
    for k in ("x", "v", "w", "f", "tq"):
        assert np.array_equal(small.arrays[k], large.arrays[k]), k
    s = small.arrays
    assert s["ph"].shape[0] > 4 and s["wph"].shape[0] > 4  # both grew
    assert large.arrays["ph"].shape[0] == pairs and large.arrays["wph"].shape[0] == n * nw  # neither did
    touch_pairs, touch_walls = _touching(s)
    assert np.array_equal(s["nb_slot"] != NO_ROW, touch_pairs) and 0 < touch_pairs.sum() < len(touch_pairs)
    assert np.array_equal(s["wslot"] != NO_ROW, touch_walls) and touch_walls.any()
    assert pool_is_consistent(s["nb_slot"], s["ph"], s["pfree"], int(s["cnt"][K.PAIR_FREE]))
    assert pool_is_consistent(s["wslot"], s["wph"], s["wfree"], int(s["cnt"][K.WALL_FREE]))
    assert np.any(s["ph"][:, 3:]) and np.any(s["wph"][:, 3:])  # the rolling slots are in use


def test_a_new_system_starts_with_small_pools():
    s = scene_from_dict(copy.deepcopy(CONE)).build().arrays
    assert s["ph"].shape == (POOL_START, 6) and s["wph"].shape == (POOL_START, 6)
