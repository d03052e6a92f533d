"""Particle snapshots as extended XYZ (one file per frame), which OVITO and ParaView open directly.

Columns: species, position (3), velocity (3), angular velocity (3), radius, id (the particle's index at creation,
which follows it when the kernels renumber the particles, hopper.dem.ordering). The comment line carries the
time, the step and `pbc="F F F"` (no periodic boundaries), or for a box periodic along y (a 3D slot hopper's periodic
depth) `pbc="F T F"` with the cell grid's box as Lattice and Origin."""
from __future__ import annotations

import numpy as np

from hopper.dem.cells import INV_SIZE, LO, N_CELLS, PERIOD_Y
from hopper.dem.system import System
from hopper.files import write_text


def write_extxyz(path: str, system: System, time: float) -> None:
    """Write the particles in play to `path` (extended XYZ, atomically)."""
    a = system.arrays
    sel = np.nonzero(a["active"] == 1)[0]
    props = "species:S:1:pos:R:3:velo:R:3:omega:R:3:radius:R:1:id:I:1"
    species = "D" if system.dim == 2 else "S"
    g = a["g"]
    pbc = 'pbc="F F F"'
    if g[PERIOD_Y] > 0:
        ext = g[N_CELLS:N_CELLS + 3] / g[INV_SIZE:INV_SIZE + 3]
        ext[1] = g[PERIOD_Y]
        lo = g[LO:LO + 3]
        pbc = (f'Lattice="{ext[0]:.8g} 0 0 0 {ext[1]:.8g} 0 0 0 {ext[2]:.8g}" '
               f'Origin="{lo[0]:.8g} {lo[1]:.8g} {lo[2]:.8g}" pbc="F T F"')
    lines = [str(len(sel)), f'Properties={props} Time={time:.9g} Step={system.step} {pbc}']
    x, v, w, r, ids = a["x"][sel], a["v"][sel], a["w"][sel], a["rad"][sel], a["tag"][sel]
    for k, i in enumerate(ids):
        lines.append(f"{species} {x[k, 0]:.8g} {x[k, 1]:.8g} {x[k, 2]:.8g} {v[k, 0]:.6g} {v[k, 1]:.6g} "
                     f"{v[k, 2]:.6g} {w[k, 0]:.6g} {w[k, 1]:.6g} {w[k, 2]:.6g} {r[k]:.8g} {i}")
    write_text(path, "\n".join(lines) + "\n", "snapshot")


def read_extxyz(path: str) -> dict:
    """Read one frame written by write_extxyz (for tests and scripts): positions, velocities, radii, ids, time."""
    with open(path) as fh:
        n = int(fh.readline())
        comment = fh.readline()
        rows = [fh.readline().split() for _ in range(n)]
    data = np.array([[float(c) for c in row[1:]] for row in rows]).reshape(n, 11)
    time = float(comment.split("Time=")[1].split()[0])
    return {"x": data[:, 0:3], "v": data[:, 3:6], "omega": data[:, 6:9], "radius": data[:, 9],
            "id": data[:, 10].astype(int), "time": time}
