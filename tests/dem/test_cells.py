"""Cell-list neighbour lists equal the O(N²) definition (periodic along y too, and the shear cell's box: periodic
along x, y and z with a sheared, Lees–Edwards, image across y)."""
import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from hopper.dem.cells import FROZEN, SHIFT_X, brute_force_pairs, build_neighbours, grid
from hopper.errors import InvalidInput


def _pairs(nb_start, nb_j):
    return {(i, int(j)) for i in range(len(nb_start) - 1) for j in nb_j[nb_start[i]:nb_start[i + 1]]}


@settings(max_examples=40, deadline=None)
@given(n=st.integers(1, 300), seed=st.integers(0, 2**31), dim=st.sampled_from([2, 3]),
       dispersity=st.floats(0, 0.5), skin=st.floats(0.01, 0.5), density=st.floats(0.05, 1.0),
       outside=st.booleans())
def test_cell_list_neighbours_equal_brute_force(n, seed, dim, dispersity, skin, density, outside):
    rng = np.random.default_rng(seed)
    rad = 0.5 * (1 + dispersity * rng.uniform(-1, 1, n))
    side = (n / density) ** (1 / dim)
    x = np.zeros((n, 3))
    x[:, :dim] = rng.uniform(0, side, (n, dim))
    lo, hi = np.zeros(3), np.full(3, side)
    if outside:  # some particles beyond the grid: they are clamped into the edge cells
        hi = hi * 0.6
    g = grid(lo, hi, 2 * rad.max() + skin, dim)
    active = np.ones(n, np.int8)
    nb_start, nb_j, _, _ = build_neighbours(g, x, rad, active, skin)
    assert _pairs(nb_start, nb_j) == brute_force_pairs(x, rad, skin)


def test_inactive_particles_are_left_out():
    rng = np.random.default_rng(1)
    n = 200
    x = np.zeros((n, 3))
    x[:, :3] = rng.uniform(0, 6, (n, 3))
    rad = np.full(n, 0.5)
    active = (rng.random(n) < 0.7).astype(np.int8)
    g = grid(np.zeros(3), np.full(3, 6.0), 1.2, 3)
    nb_start, nb_j, _, _ = build_neighbours(g, x, rad, active, 0.2)
    keep = np.nonzero(active)[0]
    want = {(int(keep[i]), int(keep[j])) for i, j in brute_force_pairs(x[keep], rad[keep], 0.2)}
    assert _pairs(nb_start, nb_j) == want



@settings(max_examples=40, deadline=None)
@given(n=st.integers(1, 300), seed=st.integers(0, 2**31), dispersity=st.floats(0, 0.5), skin=st.floats(0.01, 0.5),
       cells=st.integers(3, 8), slack=st.floats(0.0, 0.9), density=st.floats(0.05, 1.0))
def test_periodic_neighbours_equal_brute_force_minimum_image(n, seed, dispersity, skin, cells, slack, density):
    """Periodic along y (any period of at least 3 cells): the cell list finds exactly the pairs within reach of the
    nearest image, those across y = ±L/2 included."""
    rng = np.random.default_rng(seed)
    rad = 0.5 * (1 + dispersity * rng.uniform(-1, 1, n))
    cell = 2 * rad.max() + skin
    period = (cells + slack) * cell * (1 + 1e-12)  # (3 cell)/cell may round below 3: keep `cells` whole cells
    side = math.sqrt(n * period / density) / period  # x and z extents for the density asked
    x = np.column_stack([rng.uniform(0, side, n), rng.uniform(-period / 2, period / 2, n), rng.uniform(0, side, n)])
    lo = np.array([0.0, -period / 2, 0.0])
    hi = np.array([side, period / 2, side])
    g = grid(lo, hi, cell, 3, period)
    nb_start, nb_j, _, _ = build_neighbours(g, x, rad, np.ones(n, np.int8), skin)
    pairs = [tuple(sorted(p)) for p in _pairs(nb_start, nb_j)]
    assert len(pairs) == len(set(pairs))  # no pair twice (the stencil never meets a cell twice)
    assert set(pairs) == brute_force_pairs(x, rad, skin, period)


def test_a_pair_across_the_periodic_boundary_is_found_only_with_the_period():
    x = np.array([[0.0, 1.9, 0.0], [0.0, -1.9, 0.0]])
    rad = np.full(2, 0.5)
    lo, hi = np.array([-2.0, -2.0, -2.0]), np.array([2.0, 2.0, 2.0])
    for period, want in ((4.0, {(0, 1)}), (0.0, set())):
        nb_start, nb_j, _, _ = build_neighbours(grid(lo, hi, 1.2, 3, period), x, rad, np.ones(2, np.int8), 0.2)
        assert _pairs(nb_start, nb_j) == want == brute_force_pairs(x, rad, 0.2, period)


def test_a_period_shorter_than_three_cells_is_refused():
    with pytest.raises(InvalidInput, match="fewer than 3"):
        grid(np.array([0.0, -1.0, 0.0]), np.array([5.0, 1.0, 5.0]), 1.2, 3, 2.0)


@settings(max_examples=40, deadline=None)
@given(n=st.integers(1, 300), seed=st.integers(0, 2**31), dim=st.sampled_from([2, 3]),
       dispersity=st.floats(0, 0.5), skin=st.floats(0.01, 0.5), cells=st.integers(3, 6), density=st.floats(0.05, 1.0),
       shift=st.floats(0.0, 1.0))
def test_sheared_periodic_neighbours_equal_brute_force(n, seed, dim, dispersity, skin, cells, density, shift):
    """The shear cell's box, periodic along x (and z in 3D) and along y through an image shifted by SHIFT_X along x
    (Lees–Edwards, any shift): the cell list finds exactly the pairs within reach of the nearest image, each once."""
    rng = np.random.default_rng(seed)
    rad = 0.5 * (1 + dispersity * rng.uniform(-1, 1, n))
    cell = 2 * rad.max() + skin
    side = max((n / density) ** (1 / dim), cells * cell * (1 + 1e-12))
    box = np.array([side, side * 1.1, side if dim == 3 else 1.0])
    x = np.zeros((n, 3))
    x[:, :dim] = rng.uniform(0, 1, (n, dim)) * box[:dim]
    g = grid(np.zeros(3), box, cell, dim, box[1], period_x=box[0], period_z=box[2] if dim == 3 else 0.0)
    g[SHIFT_X] = shift * box[0]
    nb_start, nb_j, _, _ = build_neighbours(g, x, rad, np.ones(n, np.int8), skin)
    pairs = [tuple(sorted(p)) for p in _pairs(nb_start, nb_j)]
    assert len(pairs) == len(set(pairs))
    assert set(pairs) == brute_force_pairs(x, rad, skin, box[1], period_x=box[0],
                                           period_z=box[2] if dim == 3 else 0.0, shift_x=shift * box[0])


def test_frozen_particles_pair_with_free_ones_only():
    rng = np.random.default_rng(2)
    n = 200
    x = rng.uniform(0, 6, (n, 3))
    rad = np.full(n, 0.5)
    active = np.where(rng.random(n) < 0.5, FROZEN, 1).astype(np.int8)
    nb_start, nb_j, _, _ = build_neighbours(grid(np.zeros(3), np.full(3, 6.0), 1.2, 3), x, rad, active, 0.2)
    want = {(i, j) for i, j in brute_force_pairs(x, rad, 0.2) if not active[i] == active[j] == FROZEN}
    assert any(active[i] != active[j] for i, j in want) and _pairs(nb_start, nb_j) == want
