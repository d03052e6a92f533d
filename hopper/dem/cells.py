"""Cell lists and Verlet neighbour lists (with a skin) for the DEM kernels.

Particles are binned into cubic cells of edge ≥ 2 R_max + skin by a counting sort (so a cell's members are
contiguous in memory); the neighbour list of particle i holds every j > i with |x_i − x_j| < R_i + R_j + skin,
found in the 3×3×3 (3×3 in 2D) block of cells around i. This is O(N) per build. The list stays valid until some
particle has moved more than skin/2 since the build, which the integrator checks every step.

Positions outside the grid are clamped into the edge cells: clamping never increases the index distance of two
particles, so no neighbour is missed. A touching pair's history row is carried from the old list to the new one at
every build (hopper.dem.history.carry_rows). Partners are int32 indices.
"""
from __future__ import annotations

import math

import numba as nb
import numpy as np


def grid(lo: np.ndarray, hi: np.ndarray, cell: float, dim: int) -> np.ndarray:
    """Cell-grid parameters [lo_x, lo_y, lo_z, 1/cell, n_x, n_y, n_z] covering the box lo..hi (n_z = 1 in 2D)."""
    n = np.maximum(1, np.floor((np.asarray(hi, float) - lo) / cell)).astype(int)
    if dim == 2:
        n[2] = 1
    # the cells may be a little larger than `cell` so that they tile the box exactly
    size = max(cell, float(np.max((np.asarray(hi, float) - lo)[:dim] / n[:dim])))
    return np.array([lo[0], lo[1], lo[2], 1.0 / size, n[0], n[1], n[2]], dtype=np.float64)


@nb.njit(cache=True, fastmath=True, inline="always")
def _cell_index(g, x, y, z):
    inv = g[3]
    nx = int(g[4])
    ny = int(g[5])
    nz = int(g[6])
    cx = int(math.floor((x - g[0]) * inv))
    cy = int(math.floor((y - g[1]) * inv))
    cz = int(math.floor((z - g[2]) * inv))
    cx = min(max(cx, 0), nx - 1)
    cy = min(max(cy, 0), ny - 1)
    cz = min(max(cz, 0), nz - 1)
    return cx, cy, cz


@nb.njit(cache=True)
def bin_particles(g, x, active):
    """Counting sort of the active particles into cells. Returns (cell_start[n_cells+1], order)."""
    nx = int(g[4])
    ny = int(g[5])
    nz = int(g[6])
    ncell = nx * ny * nz
    n = x.shape[0]
    cell_of = np.empty(n, np.int64)
    start = np.zeros(ncell + 1, np.int64)
    for i in range(n):
        if active[i] == 1:
            cx, cy, cz = _cell_index(g, x[i, 0], x[i, 1], x[i, 2])
            c = (cz * ny + cy) * nx + cx
            cell_of[i] = c
            start[c + 1] += 1
        else:
            cell_of[i] = -1
    for c in range(ncell):
        start[c + 1] += start[c]
    fill = start[:-1].copy()
    order = np.empty(start[ncell], np.int64)
    for i in range(n):
        c = cell_of[i]
        if c >= 0:
            order[fill[c]] = i
            fill[c] += 1
    return start, order


@nb.njit(cache=True, fastmath=True)
def _scan(g, x, rad, active, skin, start, order, nb_start, nb_j, fill_pass):
    """One pass over all pairs: count neighbours per particle (fill_pass False) or write them (True)."""
    nx = int(g[4])
    ny = int(g[5])
    nz = int(g[6])
    n = x.shape[0]
    for i in range(n):
        if active[i] != 1:
            continue
        xi = x[i, 0]
        yi = x[i, 1]
        zi = x[i, 2]
        ri = rad[i] + skin
        cx, cy, cz = _cell_index(g, xi, yi, zi)
        k = nb_start[i] if fill_pass else 0
        for cc in range(max(cz - 1, 0), min(cz + 2, nz)):
            for cb in range(max(cy - 1, 0), min(cy + 2, ny)):
                base = (cc * ny + cb) * nx
                c0 = base + max(cx - 1, 0)
                c1 = base + min(cx + 1, nx - 1)
                for p in range(start[c0], start[c1 + 1]):
                    j = order[p]
                    if j <= i:
                        continue
                    dx = x[j, 0] - xi
                    dy = x[j, 1] - yi
                    dz = x[j, 2] - zi
                    cut = ri + rad[j]
                    if dx * dx + dy * dy + dz * dz < cut * cut:
                        if fill_pass:
                            nb_j[k] = j
                        k += 1
        if not fill_pass:
            nb_start[i + 1] = k


@nb.njit(cache=True)
def build_neighbours(g, x, rad, active, skin):
    """Half neighbour list in CSR form: row i is nb_j[nb_start[i]:nb_start[i+1]] (all j > i within reach)."""
    n = x.shape[0]
    start, order = bin_particles(g, x, active)
    nb_start = np.zeros(n + 1, np.int64)
    dummy = np.empty(0, np.int64)
    _scan(g, x, rad, active, skin, start, order, nb_start, dummy, False)
    for i in range(n):
        nb_start[i + 1] += nb_start[i]
    nb_j = np.empty(nb_start[n], np.int32)  # particle indices (< 2^31): half the memory of int64
    _scan(g, x, rad, active, skin, start, order, nb_start, nb_j, True)
    return nb_start, nb_j, start, order


def brute_force_pairs(x: np.ndarray, rad: np.ndarray, skin: float) -> set[tuple[int, int]]:
    """Every pair i < j with |x_i − x_j| < R_i + R_j + skin, by the O(N²) definition (for tests)."""
    d = np.linalg.norm(x[:, None, :] - x[None, :, :], axis=-1)
    cut = rad[:, None] + rad[None, :] + skin
    i, j = np.nonzero(np.triu(d < cut, k=1))
    return set(zip(i.tolist(), j.tolist()))
