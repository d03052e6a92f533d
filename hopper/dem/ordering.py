"""Particles kept in cell order: every SORT_EVERY steps, at the next neighbour-list rebuild, the particles are
renumbered in the order of the cell list (hopper.dem.cells.bin_particles), so that a particle's neighbours sit
next to it in memory and the contact loop reads their positions and velocities, and adds to their forces, from
cache lines it has just used. LAMMPS does the same (`atom_modify sort`, by default every 1000 steps on bins of half
the neighbour cutoff; docs/reference.md §10.7).

A renumbering changes no physics, only the order in which a particle's contact forces are summed (so the round-off,
not the trajectory's statistics). Each particle keeps its identity in `tag` (its index at creation), which
snapshots write as its id; every per-particle array moves with it (`permute`), the contact histories stay in their
pool rows, and the touching pairs of the old neighbour list are renumbered (`renumber_touching`) so that
hopper.dem.history.carry_rows finds them in the new numbering.
"""
from __future__ import annotations

import numba as nb
import numpy as np

from hopper.dem.cells import bin_particles
from hopper.dem.history import NO_ROW, SLIDING_WIDTH

#: steps between two renumberings (LAMMPS `atom_modify sort`'s default interval, 1000 steps)
SORT_EVERY = 1000


@nb.njit(cache=True)
def cell_order(g, x, active) -> np.ndarray:
    """perm with perm[new] = old: the binned particles in cell order (hopper.dem.cells.bin_particles, in index
    order within a cell), then the others (out of play) in index order."""
    _, order = bin_particles(g, x, active)
    n = x.shape[0]
    perm = np.empty(n, np.int64)
    m = order.shape[0]
    perm[:m] = order
    k = m
    for i in range(n):
        if active[i] == 0:
            perm[k] = i
            k += 1
    return perm


@nb.njit(cache=True)
def permute(a, perm) -> None:
    """Rows of `a` (1-D or 2-D) renumbered in place: a[new] = a_old[perm[new]]."""
    a[:] = a[perm]  # advanced indexing makes a copy, so the rows do not overwrite each other


@nb.njit(cache=True)
def renumber_touching(perm, nb_start, nb_j, nb_slot, ph):
    """The touching pairs (slot ≠ NO_ROW) of a half neighbour list in the numbering perm (perm[new] = old), as a
    half list (each pair in the row of its lower new index, rows in no particular order) with their slots: what
    carry_rows needs of the old list. Pairs that do not touch carry no history and are dropped.

    A pair whose order the renumbering reverses (its particle i, whose contact the row describes, is now its j)
    has the tangential displacement of its history row (slots 0-2, hopper.dem.history) negated: it is the
    displacement of i relative to j, which changes sign when the two swap (the normal n and the contact-point
    velocity both do). The rolling displacement (slots 3-5) is not: its rate R* (ω_i − ω_j) × n changes sign
    twice. (LAMMPS stores a pair's history the same way, negated for the partner: fix neighbor/history.)"""
    n = perm.shape[0]
    new_of = np.empty(n, np.int64)
    for k in range(n):
        new_of[perm[k]] = k
    start = np.zeros(n + 1, np.int64)
    for i in range(n):
        for k in range(nb_start[i], nb_start[i + 1]):
            if nb_slot[k] != NO_ROW:
                start[min(new_of[i], new_of[nb_j[k]]) + 1] += 1
    for i in range(n):
        start[i + 1] += start[i]
    fill = start[:-1].copy()
    j = np.empty(start[n], np.int32)
    slot = np.empty(start[n], np.int32)
    for i in range(n):
        for k in range(nb_start[i], nb_start[i + 1]):
            if nb_slot[k] != NO_ROW:
                a = new_of[i]
                b = new_of[nb_j[k]]
                row = nb_slot[k]
                if a > b:
                    for c in range(SLIDING_WIDTH):
                        ph[row, c] = -ph[row, c]
                lo = min(a, b)
                j[fill[lo]] = max(a, b)
                slot[fill[lo]] = row
                fill[lo] += 1
    return start, j, slot
