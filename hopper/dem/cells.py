"""Cell lists and Verlet neighbour lists (with a skin) for the DEM kernels.

Particles are binned into cubic cells of edge ≥ 2 R_max + skin by a counting sort (so a cell's members are
contiguous in memory); the neighbour list of particle i holds every j > i with |x_i − x_j| < R_i + R_j + skin,
found in the 3×3×3 (3×3 in 2D) block of cells around i. This is O(N) per build. The list stays valid until some
particle has moved more than skin/2 since the build, which the integrator checks every step.

Positions outside the grid are clamped into the edge cells: clamping never increases the index distance of two
particles, so no neighbour is missed. Along y the box may instead be periodic with period L_y (a 3D slot hopper's
periodic depth): the cells then tile L_y exactly, the cell index and the 3-row stencil wrap modulo n_y (n_y ≥
MIN_PERIODIC_CELLS, so that the stencil never meets a cell twice) and separations are taken to the nearest image,
`minimum_image`, the hook a sheared (Lees–Edwards) image would extend. A touching pair's history row is carried from the old list to the new one at
every build (hopper.dem.history.carry_rows). Partners are int32 indices.
"""
from __future__ import annotations

import math

import numba as nb
import numpy as np

from hopper.errors import InvalidInput

#: a periodic axis needs at least 3 cells: the stencil's rows cy − 1, cy, cy + 1 must be distinct cells
MIN_PERIODIC_CELLS = 3
#: grid slots: the period along y and its inverse (both 0 without one)
PERIOD_Y, INV_PERIOD_Y = 7, 8


def grid(lo: np.ndarray, hi: np.ndarray, cell: float, dim: int, period_y: float = 0.0) -> np.ndarray:
    """Cell-grid parameters [lo_x, lo_y, lo_z, 1/size, n_x, n_y, n_z, L_y, 1/L_y] covering the box lo..hi (n_z = 1
    in 2D; L_y = 1/L_y = 0 without a period). With period_y = L_y > 0 the box is periodic along y: hi_y − lo_y must
    be L_y, and the cells (of edge size ≥ cell) tile it exactly."""
    ext = np.asarray(hi, float) - lo
    if period_y > 0.0:
        if not math.isclose(ext[1], period_y, rel_tol=1e-12):
            raise ValueError("a periodic box spans one period along y")
        ny = int(math.floor(period_y / cell))
        if ny < MIN_PERIODIC_CELLS:
            raise InvalidInput(f"a periodic length of {period_y:g} holds {ny} cells of {cell:g}, fewer than "
                               f"{MIN_PERIODIC_CELLS}")
        size = period_y / ny
        n = np.maximum(1, np.floor(ext / size)).astype(int)
        n[1] = ny
        return np.array([lo[0], lo[1], lo[2], 1.0 / size, n[0], n[1], n[2], period_y, 1.0 / period_y])
    n = np.maximum(1, np.floor(ext / cell)).astype(int)
    if dim == 2:
        n[2] = 1
    # the cells may be a little larger than `cell` so that they tile the box exactly
    size = max(cell, float(np.max(ext[:dim] / n[:dim])))
    return np.array([lo[0], lo[1], lo[2], 1.0 / size, n[0], n[1], n[2], 0.0, 0.0], dtype=np.float64)


@nb.njit(cache=True, fastmath=True, inline="always")
def minimum_image(dy, g):
    """The separation dy along y taken to the nearest periodic image, dy − k L_y with k = rint(dy/L_y), and k (the
    periods it was moved by). Exact without a period (L_y = 1/L_y = 0: k = 0). A Lees–Edwards boundary would also
    shift dx, and the relative velocity, by k times its offset."""
    k = np.rint(dy * g[INV_PERIOD_Y])
    return dy - k * g[PERIOD_Y], k


@nb.njit(cache=True, fastmath=True, inline="always")
def wrap(y, g):
    """The shift s = L_y floor((y − lo_y)/L_y) that brings y − s into the periodic box [lo_y, lo_y + L_y) (0
    without a period)."""
    return g[PERIOD_Y] * math.floor((y - g[1]) * g[INV_PERIOD_Y])


@nb.njit(cache=True, fastmath=True, inline="always")
def stencil_rows(g, cy):
    """The rows of the 3-row stencil about row cy along y, as range(first, stop) to be taken modulo n_y: clamped
    to the grid, or wrapping when y is periodic."""
    if g[PERIOD_Y] > 0.0:
        return cy - 1, cy + 2
    return max(cy - 1, 0), min(cy + 2, int(g[5]))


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
    if g[PERIOD_Y] > 0.0:
        cy = cy % ny
    else:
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
        b0, b1 = stencil_rows(g, cy)
        k = nb_start[i] if fill_pass else 0
        for cc in range(max(cz - 1, 0), min(cz + 2, nz)):
            for row in range(b0, b1):
                base = (cc * ny + row % ny) * nx
                c0 = base + max(cx - 1, 0)
                c1 = base + min(cx + 1, nx - 1)
                for p in range(start[c0], start[c1 + 1]):
                    j = order[p]
                    if j <= i:
                        continue
                    dx = x[j, 0] - xi
                    dy, _ = minimum_image(x[j, 1] - yi, g)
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


def brute_force_pairs(x: np.ndarray, rad: np.ndarray, skin: float, period_y: float = 0.0) -> set[tuple[int, int]]:
    """Every pair i < j with |x_i − x_j| < R_i + R_j + skin, by the O(N²) definition, the y separation taken to the
    nearest image if y has period period_y > 0 (for tests)."""
    sep = x[:, None, :] - x[None, :, :]
    if period_y > 0.0:
        sep[..., 1] -= period_y * np.round(sep[..., 1] / period_y)
    d = np.linalg.norm(sep, axis=-1)
    cut = rad[:, None] + rad[None, :] + skin
    i, j = np.nonzero(np.triu(d < cut, k=1))
    return set(zip(i.tolist(), j.tolist()))
