"""Cell lists and Verlet neighbour lists (with a skin) for the DEM kernels: the hopper's (hopper.dem.integrate) and
the shear cell's (hopper.dem.shearcell), one neighbour search and one image hook for both.

Particles are binned into cells of edge ≥ 2 R_max + skin by a counting sort (so a cell's members are
contiguous in memory); the neighbour list of particle i holds every j > i with |x_i − x_j| < R_i + R_j + skin,
found in the 3×3×3 (3×3 in 2D) block of cells around i. This is O(N) per build. The list stays valid until some
particle has moved more than skin/2 since the build, which the integrator checks every step (the shear cell: its
own bound, hopper.dem.shearcell).

Positions outside the grid are clamped into the edge cells: clamping never increases the index distance of two
particles, so no neighbour is missed. Any axis may instead be periodic with period L (a 3D slot hopper's periodic
depth along y; the shear cell's box along x, y and z): the cells then tile L exactly, the cell index and the
3-cell stencil wrap modulo n (n ≥ MIN_PERIODIC_CELLS, so that the stencil never meets a cell twice) and
separations are taken to the nearest image, `image`. Along y the image may also be sheared (Lees & Edwards 1972,
the shear cell's bulk): the image above, at y + L_y, is displaced by SHIFT_X along x and moves at SHIFT_VX, so a
pair across the y boundary has its x separation and its x relative velocity corrected by ∓ the shift, and the
stencil rows across that boundary are searched about x ± SHIFT_X. A touching pair's history row is carried from the
old list to the new one at every build (hopper.dem.history.carry_rows). Partners are int32 indices.

A particle is in play (active 1), out (0: not binned) or FROZEN (2): binned and paired, but not with another
frozen one (the shear cell's rigid plate).
"""
from __future__ import annotations

import math

import numba as nb
import numpy as np

from hopper.errors import InvalidInput

#: a periodic axis needs at least 3 cells: the stencil's cells c − 1, c, c + 1 must be distinct cells
MIN_PERIODIC_CELLS = 3
#: grid slots (float64): the box corner (3), the inverse cell edges (3) and the cell counts (3) along x, y, z
LO, INV_SIZE, N_CELLS = 0, 3, 6
#: the periods along x, y, z, each followed by its inverse (both 0 on an axis that is not periodic)
PERIOD = 9
PERIOD_X, INV_PERIOD_X, PERIOD_Y, INV_PERIOD_Y, PERIOD_Z, INV_PERIOD_Z = range(PERIOD, PERIOD + 6)
#: Lees–Edwards: the x displacement of the image above (y + L_y) and its x velocity (0 without shear)
SHIFT_X, SHIFT_VX = 15, 16
GRID_SIZE = 17
#: a particle binned and paired, but not with another FROZEN one (active flag)
FROZEN = 2


def grid(lo: np.ndarray, hi: np.ndarray, cell: float, dim: int, period_y: float = 0.0, *, period_x: float = 0.0,
         period_z: float = 0.0) -> np.ndarray:
    """Cell-grid parameters (GRID_SIZE slots, above) covering the box lo..hi with cells of edge ≥ cell (n_z = 1 in
    2D). An axis with a period L > 0 is periodic: hi − lo must be L along it, and its cells tile it exactly."""
    g = np.zeros(GRID_SIZE)
    lo = np.asarray(lo, float)
    ext = np.asarray(hi, float) - lo
    for a, period in enumerate((period_x, period_y, period_z)):
        if period > 0.0:
            if not math.isclose(ext[a], period, rel_tol=1e-12):
                raise ValueError("a periodic box spans one period")
            g[PERIOD + 2 * a] = period
            g[PERIOD + 2 * a + 1] = 1.0 / period
    fewest = tile(g, lo, ext, cell, dim)
    if fewest < MIN_PERIODIC_CELLS:
        short = min(p for p in (period_x, period_y, period_z) if p > 0.0)
        raise InvalidInput(f"a periodic length of {short:g} holds {fewest} cells of {cell:g}, fewer than "
                           f"{MIN_PERIODIC_CELLS}")
    return g


@nb.njit(cache=True)
def tile(g, lo, ext, cell, dim):
    """Fill the grid g's corner lo, cell edges and cell counts for a box of extents ext (a periodic axis, with
    g[PERIOD + 2a] = L > 0, spans L) with cells of edge ≥ cell: n = ⌊L/cell⌋ cells of L/n on a periodic axis; the
    other axes share one edge, the largest periodic one, with n = max(1, ⌊ext/edge⌋) cells, or without a period
    n_a = max(1, ⌊ext_a/cell⌋) cells of max(cell, max_a ext_a/n_a) (n_z = 1 in 2D). Returns the fewest cells along
    a periodic axis (2^30 without one)."""
    fewest = 1 << 30
    size = 0.0
    for a in range(3):
        period = g[PERIOD + 2 * a]
        if period > 0.0:
            n = int(math.floor(period / cell))
            fewest = min(fewest, n)
            n = max(n, 1)
            g[N_CELLS + a] = n
            g[INV_SIZE + a] = 1.0 / (period / n)
            size = max(size, period / n)
    count = size
    if size == 0.0:  # no period: cubic cells, a little larger than `cell` so that they tile the box exactly
        count = cell
        size = cell
        for a in range(dim):
            size = max(size, ext[a] / max(1.0, math.floor(ext[a] / cell)))
    for a in range(3):
        g[LO + a] = lo[a]
        if g[PERIOD + 2 * a] > 0.0:
            continue
        g[N_CELLS + a] = 1.0 if (dim == 2 and a == 2) else max(1.0, math.floor(ext[a] / count))
        g[INV_SIZE + a] = 1.0 / size
    return fewest


@nb.njit(cache=True, fastmath=True, inline="always")
def image(dx, dy, dz, g):
    """The separation (dx, dy, dz) taken to the nearest periodic image of the grid g, and k, the periods along y it
    was moved by: dy − k L_y with k = rint(dy/L_y); Lees–Edwards, dx − k SHIFT_X (a relative velocity then needs
    − k SHIFT_VX along x); then dx − L_x rint(dx/L_x) and dz − L_z rint(dz/L_z). Exact on an axis without a
    period (L = 1/L = 0)."""
    k = np.rint(dy * g[INV_PERIOD_Y])
    dy -= k * g[PERIOD_Y]
    dx -= k * g[SHIFT_X]
    dx -= g[PERIOD_X] * np.rint(dx * g[INV_PERIOD_X])
    dz -= g[PERIOD_Z] * np.rint(dz * g[INV_PERIOD_Z])
    return dx, dy, dz, k


@nb.njit(cache=True, inline="always")
def periodic(g):
    """Whether any axis of the grid g is periodic."""
    return g[PERIOD_X] > 0.0 or g[PERIOD_Y] > 0.0 or g[PERIOD_Z] > 0.0


@nb.njit(cache=True, fastmath=True, inline="always")
def wrap(y, g):
    """The shift s = L_y floor((y − lo_y)/L_y) that brings y − s into the periodic box [lo_y, lo_y + L_y) (0
    without a period)."""
    return g[PERIOD_Y] * math.floor((y - g[LO + 1]) * g[INV_PERIOD_Y])


@nb.njit(cache=True, fastmath=True, inline="always")
def stencil(g, c, a):
    """The cells of the 3-cell stencil about cell c along axis a, as range(first, stop) to be taken modulo n_a:
    clamped to the grid, or wrapping when the axis is periodic."""
    if g[PERIOD + 2 * a] > 0.0:
        return c - 1, c + 2
    return max(c - 1, 0), min(c + 2, int(g[N_CELLS + a]))


@nb.njit(cache=True, fastmath=True, inline="always")
def _axis_cell(g, u, a):
    """The cell of coordinate u along axis a: wrapped on a periodic axis, else clamped to the grid."""
    c = int(math.floor((u - g[LO + a]) * g[INV_SIZE + a]))
    n = int(g[N_CELLS + a])
    if g[PERIOD + 2 * a] > 0.0:
        return c % n
    return min(max(c, 0), n - 1)


@nb.njit(cache=True, fastmath=True, inline="always")
def _cell_index(g, x, y, z):
    return _axis_cell(g, x, 0), _axis_cell(g, y, 1), _axis_cell(g, z, 2)


@nb.njit(cache=True, fastmath=True, inline="always")
def stencil_columns(g, x, cx, row):
    """The stencil's cells along x (stencil) for the row `row` along y (before it is taken modulo n_y) of a
    particle at x in column cx: about cx, or, for a row across a sheared y boundary, about the column of x + SHIFT_X
    (the row below y = lo_y, seen through the image below) or x − SHIFT_X (above)."""
    if g[SHIFT_X] != 0.0 and (row < 0 or row >= int(g[N_CELLS + 1])):
        cx = _axis_cell(g, x + g[SHIFT_X] if row < 0 else x - g[SHIFT_X], 0)
    return stencil(g, cx, 0)


@nb.njit(cache=True)
def bin_particles(g, x, active):
    """Counting sort of the particles in play and the frozen ones into cells. Returns (cell_start[n_cells+1],
    order)."""
    nx = int(g[N_CELLS])
    ny = int(g[N_CELLS + 1])
    nz = int(g[N_CELLS + 2])
    ncell = nx * ny * nz
    n = x.shape[0]
    cell_of = np.empty(n, np.int64)
    start = np.zeros(ncell + 1, np.int64)
    for i in range(n):
        if active[i] != 0:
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
    nx = int(g[N_CELLS])
    ny = int(g[N_CELLS + 1])
    nz = int(g[N_CELLS + 2])
    n = x.shape[0]
    for i in range(n):
        if active[i] == 0:
            continue
        frozen = active[i] == FROZEN
        xi = x[i, 0]
        yi = x[i, 1]
        zi = x[i, 2]
        ri = rad[i] + skin
        cx, cy, cz = _cell_index(g, xi, yi, zi)
        b0, b1 = stencil(g, cy, 1)
        d0, d1 = stencil(g, cz, 2)
        k = nb_start[i] if fill_pass else 0
        for cc in range(d0, d1):
            for row in range(b0, b1):
                base = ((cc % nz) * ny + row % ny) * nx
                a0, a1 = stencil_columns(g, xi, cx, row)
                for col in range(a0, a1):
                    c = base + col % nx
                    for p in range(start[c], start[c + 1]):
                        j = order[p]
                        if j <= i or (frozen and active[j] == FROZEN):
                            continue
                        dx, dy, dz, _ = image(x[j, 0] - xi, x[j, 1] - yi, x[j, 2] - zi, g)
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


def brute_force_pairs(x: np.ndarray, rad: np.ndarray, skin: float, period_y: float = 0.0, *, period_x: float = 0.0,
                      period_z: float = 0.0, shift_x: float = 0.0) -> set[tuple[int, int]]:
    """Every pair i < j with |x_i − x_j| < R_i + R_j + skin, by the O(N²) definition, the separation taken to the
    nearest image of the periods given (0: not periodic) and, across y, of the image shifted by shift_x along x
    (for tests)."""
    sep = x[:, None, :] - x[None, :, :]
    if period_y > 0.0:
        k = np.round(sep[..., 1] / period_y)
        sep[..., 1] -= period_y * k
        sep[..., 0] -= shift_x * k
    for a, period in ((0, period_x), (2, period_z)):
        if period > 0.0:
            sep[..., a] -= period * np.round(sep[..., a] / period)
    d = np.linalg.norm(sep, axis=-1)
    cut = rad[:, None] + rad[None, :] + skin
    i, j = np.nonzero(np.triu(d < cut, k=1))
    return set(zip(i.tolist(), j.tolist()))
