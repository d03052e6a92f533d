"""Walls: planes, line segments (2D, extruded along z), segments in the x–z plane extruded along y (3D slot
hoppers) and segments revolved about the z axis (3D: cone, cylinder, annulus). Walls are static and rigid; a particle touches a wall when its centre is closer than its radius.

DEM scene frame: the outlet is centred on the origin, the axis is vertical (y up for 2D discs, z up for 3D
spheres; in a 3D slot hopper x is across the slot and y along it); the virtual apex of a hopper of half-angle θ_w and outlet radius r_0 is at height −r_0/tan θ_w.

Packed wall row (float64, WALL_SIZE): [type, enabled, a0, a1, a2, b0, b1, b2]
  PLANE:     point a, unit normal b (the side the particles are on); signed distance, one-sided.
  SEGMENT:   end points a, b in the x–y plane (2D scenes); distance to the segment, two-sided.
  REVOLVED:  meridian end points (r, z) = (a0, a1), (b0, b1), revolved about z; distance to that surface.
  EXTRUDED:  end points (x, z) = (a0, a1), (b0, b1) in the x–z plane (3D), extruded along y; distance to that flat
             strip, two-sided (the 2D SEGMENT's law in the flow plane of a 3D wedge).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numba as nb
import numpy as np

from hopper.errors import InvalidInput
from hopper.validation import finite

PLANE, SEGMENT, REVOLVED, EXTRUDED = 0, 1, 2, 3
#: the kinds of the packed row
KINDS = {"plane": PLANE, "segment": SEGMENT, "revolved": REVOLVED, "extruded": EXTRUDED}
WALL_SIZE = 8


@dataclass(frozen=True)
class Wall:
    """A wall: kind 'plane' (a = point, b = normal), 'segment' (2D, a and b end points), 'extruded' (3D, a = (x, z)
    and b = (x, z) end points in the x–z plane, extruded along y) or 'revolved' (3D, a = (r, z) and b = (r, z) of a
    meridian segment). `name` is for messages and snapshots; `removable` marks the
    plug that is taken away to open the outlet."""

    kind: str
    a: tuple[float, ...]
    b: tuple[float, ...]
    name: str = "wall"
    removable: bool = False

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise InvalidInput(f"{self.name}.type must be plane, segment, extruded or revolved, got {self.kind!r}")
        for label, p in (("a", self.a), ("b", self.b)):
            for k, c in enumerate(p):
                finite(f"{self.name}.{label}[{k}]", c)
        if self.kind == "plane" and math.hypot(*self.b) == 0.0:
            raise InvalidInput(f"{self.name}.normal must not be zero")
        if self.kind != "plane" and tuple(self.a) == tuple(self.b):
            raise InvalidInput(f"{self.name}: the two end points coincide")
        if self.kind == "revolved" and (self.a[0] < 0 or self.b[0] < 0):
            raise InvalidInput(f"{self.name}: a revolved segment needs radii r >= 0")

    def packed(self) -> np.ndarray:
        row = np.zeros(WALL_SIZE)
        row[0] = KINDS[self.kind]
        row[1] = 1.0
        a = np.zeros(3)
        b = np.zeros(3)
        a[: len(self.a)] = self.a
        b[: len(self.b)] = self.b
        if self.kind == "plane":
            b /= np.linalg.norm(b)
        row[2:5] = a
        row[5:8] = b
        return row


def pack(walls: list[Wall]) -> np.ndarray:
    """All walls as one (n_walls, WALL_SIZE) array (at least one row, so the kernels never see an empty array)."""
    if not walls:
        row = np.zeros((1, WALL_SIZE))
        return row  # enabled = 0: an inert placeholder
    return np.ascontiguousarray(np.array([w.packed() for w in walls]))


@nb.njit(cache=True, fastmath=True, inline="always")
def _segment_2d(px, py, ax, ay, bx, by):
    ex = bx - ax
    ey = by - ay
    t = ((px - ax) * ex + (py - ay) * ey) / (ex * ex + ey * ey)
    if t < 0.0:
        t = 0.0
    elif t > 1.0:
        t = 1.0
    dx = px - (ax + t * ex)
    dy = py - (ay + t * ey)
    d = math.sqrt(dx * dx + dy * dy)
    if d > 0.0:
        return d, dx / d, dy / d
    return d, 0.0, 1.0


@nb.njit(cache=True, fastmath=True)
def wall_reff(row, radius, x, y, z):
    """Effective radius R* of a particle of `radius` at (x, y, z) touching wall `row`, as LAMMPS's granular walls
    take it (region_cone.cpp, region_cylinder.cpp `surface_interior`/`surface_exterior` and granular_model.cpp
    `check_contact`, lammps/lammps, [C]): R* = R R_c/(R + R_c) with R_c = −2 ρ on a revolved (curved) wall, ρ the
    wall radius at the nearest point (a concave sphere of the same mean curvature; only where ρ > R, so that
R ≤ R* < 2R), R_c = 0 (R* = R) on planes,
    segments, extruded segments and the outside of a cylinder (beyond its ends, or r > ρ). Used for the rolling arm of wall contacts."""
    if row[0] != REVOLVED:
        return radius
    r = math.sqrt(x * x + y * y)
    ex = row[5] - row[2]
    ez = row[6] - row[3]
    t = ((r - row[2]) * ex + (z - row[3]) * ez) / (ex * ex + ez * ez)
    outside = t < 0.0 or t > 1.0
    t = min(max(t, 0.0), 1.0)
    rho = row[2] + t * ex
    if rho <= radius or (ex == 0.0 and (outside or r > rho)):  # LAMMPS: a cylinder's outside is flat (R_c = 0)
        return radius
    rc = -2.0 * rho
    return radius * rc / (radius + rc)


@nb.njit(cache=True, fastmath=True)
def wall_distance(row, x, y, z):
    """Distance from the point (x, y, z) to wall `row` and the unit normal from the wall to the point.

    Returns (d, nx, ny, nz); for a plane d is signed (negative behind it)."""
    kind = row[0]
    if kind == PLANE:
        nx = row[5]
        ny = row[6]
        nz = row[7]
        d = (x - row[2]) * nx + (y - row[3]) * ny + (z - row[4]) * nz
        return d, nx, ny, nz
    if kind == SEGMENT:
        d, nx, ny = _segment_2d(x, y, row[2], row[3], row[5], row[6])
        return d, nx, ny, 0.0
    if kind == EXTRUDED:
        d, nx, nz = _segment_2d(x, z, row[2], row[3], row[5], row[6])
        return d, nx, 0.0, nz
    r = math.sqrt(x * x + y * y)
    d, nr, nz = _segment_2d(r, z, row[2], row[3], row[5], row[6])
    if r > 0.0:
        return d, nr * x / r, nr * y / r, nz
    return d, nr, 0.0, nz
