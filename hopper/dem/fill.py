"""Initial placement for deposition: random sequential addition of non-overlapping particles inside a fill region
(a cylinder in a 3D cone, a box in a 3D slot hopper, a rectangle in 2D) that lies inside the hopper walls, periodic
along y if the slot's depth is. O(N) with a cell grid."""
from __future__ import annotations

import math

import numba as nb
import numpy as np

from hopper.dem.walls import wall_distance
from hopper.errors import InvalidInput

#: failed candidates in a row after which the pour stops. The candidates are drawn in the pour region's bounding box,
#: and below a steep wall most of that box lies outside the hopper: in the slot hopper swept to 65°
#: (examples/crosscheck-slot.toml, fill.solid_fraction 0.2) 200 misses in a row (LAMMPS's `create_atoms ... maxtry
#: 200` of hopper/dem/cone-hopper.lmp) stopped the pour at 10737 of 10809 particles, 2000 placed them all. A fill that
#: succeeds with fewer misses in a row is the same with this limit (the candidate stream and each particle's first
#: accepted candidate do not depend on it).
MAX_TRIES_PER_PARTICLE = 2000
#: candidate positions drawn per batch (so that the fill's memory does not grow with the particle count)
FILL_BATCH = 1 << 16


@nb.njit(cache=True)
def _rsa(cand, rad, walls, prof_h, prof_r, lo, inv, nc, out, head, nxt, state, max_tries, plane, period):
    """Accept candidates in order, continuing from `state` = [placed, tries since the last placement] (updated).
    Returns False once no more can be placed (all placed, or max_tries failures in a row). cand: (n_cand, 3);
    out: (n, 3); head (cells), nxt (n): the cell lists of the particles placed so far. plane: the wall profile is
    against |x| (a wedge), else against √(x² + y²); period > 0: y is periodic with it (the cells tile it)."""
    n = rad.shape[0]
    placed = state[0]
    tries = state[1]
    dim3 = nc[2] > 1
    going = True
    for c in range(cand.shape[0]):
        if placed == n:
            going = False
            break
        tries += 1
        if tries > max_tries:
            going = False
            break
        r = rad[placed]
        px = cand[c, 0]
        py = cand[c, 1]
        pz = cand[c, 2]
        radial = abs(px) if plane else math.sqrt(px * px + py * py)
        height = pz if dim3 else py
        if radial + r > np.interp(height, prof_h, prof_r):
            continue
        ok = True
        for q in range(walls.shape[0]):
            if walls[q, 1] != 0.0:
                d, a, b, e = wall_distance(walls[q], px, py, pz)
                if d < r:
                    ok = False
                    break
        if not ok:
            continue
        cx = min(max(int((px - lo[0]) * inv), 0), nc[0] - 1)
        cy = min(max(int((py - lo[1]) * inv), 0), nc[1] - 1)
        cz = min(max(int((pz - lo[2]) * inv), 0), nc[2] - 1)
        y0, y1 = (cy - 1, cy + 2) if period > 0.0 else (max(cy - 1, 0), min(cy + 2, nc[1]))
        for kz in range(max(cz - 1, 0), min(cz + 2, nc[2])):
            for ky in range(y0, y1):
                for kx in range(max(cx - 1, 0), min(cx + 2, nc[0])):
                    j = head[(kz * nc[1] + ky % nc[1]) * nc[0] + kx]
                    while j >= 0 and ok:
                        dx = out[j, 0] - px
                        dy = out[j, 1] - py
                        if period > 0.0:
                            dy -= period * np.rint(dy / period)
                        dz = out[j, 2] - pz
                        s = r + rad[j]
                        if dx * dx + dy * dy + dz * dz < s * s:
                            ok = False
                        j = nxt[j]
        if not ok:
            continue
        out[placed, 0] = px
        out[placed, 1] = py
        out[placed, 2] = pz
        cell = (cz * nc[1] + cy) * nc[0] + cx
        nxt[placed] = head[cell]
        head[cell] = placed
        placed += 1
        tries = 0
    state[0] = placed
    state[1] = tries
    return going and placed < n


def random_fill(dim: int, radii: np.ndarray, radius: float, bottom: float, top: float, walls: np.ndarray,
                profile: tuple[np.ndarray, np.ndarray], rng: np.random.Generator, key: str = "fill",
                depth: float = 0.0, periodic: bool = False) -> np.ndarray:
    """Positions (n, 3) of non-overlapping particles in the region |radial| < radius, bottom < height < top, each
    inside the wall profile (radial + R_i ≤ wall radius at its height) and clear of every enabled wall. With a
    depth (3D slot hopper) the region is the box |x| < radius, |y| < depth/2 (radial = |x|), periodic along y with
    `periodic` (no overlap with the images either).

    Raises InvalidInput naming `key` if the region cannot hold them."""
    n = len(radii)
    rmax = float(np.max(radii))
    cell = 2.0 * rmax
    period = depth if periodic else 0.0
    if period > 0.0:  # cells that tile the period
        cell = period / max(1, math.floor(period / cell))
    if depth > 0.0:
        lo = np.array([-radius, -0.5 * depth, bottom])
        ext = np.array([2 * radius, depth, top - bottom])
    elif dim == 3:
        lo = np.array([-radius, -radius, bottom])
        ext = np.array([2 * radius, 2 * radius, top - bottom])
    else:
        lo = np.array([-radius, bottom, -1.0])
        ext = np.array([2 * radius, top - bottom, 2.0])
    nc = np.maximum(1, (ext / cell).astype(np.int64))
    if period > 0.0:
        nc[1] = max(1, round(period / cell))
    if dim == 2:
        nc[2] = 1
    out = np.zeros((n, 3))
    head = -np.ones(int(np.prod(nc)), np.int64)
    nxt = -np.ones(n, np.int64)
    state = np.zeros(2, np.int64)
    rad = np.ascontiguousarray(radii, float)
    prof_h, prof_r = (np.ascontiguousarray(p, float) for p in profile)
    budget = MAX_TRIES_PER_PARTICLE * n + 1000
    drawn = 0
    going = True
    while going and drawn < budget:
        m = min(FILL_BATCH, budget - drawn)
        drawn += m
        u = rng.random((m, 3))  # the batches concatenate to the one stream rng.random((budget, 3)) would give
        cand = np.empty((m, 3))
        if depth > 0.0:
            cand[:, 0] = -radius + 2 * radius * u[:, 0]
            cand[:, 1] = depth * (u[:, 1] - 0.5)
            cand[:, 2] = bottom + (top - bottom) * u[:, 2]
        elif dim == 3:
            rr = radius * np.sqrt(u[:, 0])
            phi = 2 * np.pi * u[:, 1]
            cand[:, 0] = rr * np.cos(phi)
            cand[:, 1] = rr * np.sin(phi)
            cand[:, 2] = bottom + (top - bottom) * u[:, 2]
        else:
            cand[:, 0] = -radius + 2 * radius * u[:, 0]
            cand[:, 1] = bottom + (top - bottom) * u[:, 1]
            cand[:, 2] = 0.0
        going = _rsa(cand, rad, walls, prof_h, prof_r, lo, 1.0 / cell, nc, out, head, nxt, state,
                     MAX_TRIES_PER_PARTICLE, dim == 2 or depth > 0.0, period)
    placed = int(state[0])
    if placed < n:
        raise InvalidInput(f"{key}: only {placed} of {n} particles fit in the fill region without overlap; "
                           "make it taller (fill.top) or use fewer particles")
    return out
