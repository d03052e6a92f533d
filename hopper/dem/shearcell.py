"""Periodic shear cells for calibrating a DEM material (hopper.dem.calibrate; docs/reference.md §13).

Two cells share one compiled kernel, and it is the hopper's where the physics is the same: the neighbour search
(hopper.dem.cells, with the cell's box as its periodic images), the particle–particle contact loop
(hopper.dem.integrate.pair_forces, with the scene's packed law: normal, tangential and rolling, every contact
option) and the velocity-Verlet step (hopper.dem.integrate.kick_and_predict, drift and kick: the dashpots and the
histories see the predicted velocity v(t) + dt F(t)/m, or with run.dashpot_velocity = "half_step" the half-step
velocity, docs/reference.md §11.2). What is the cell's own is its boundary: the Lees–Edwards image (set into the
grid as its SHIFT_X, SHIFT_VX), the walls, the servo and the measurements. So a material is sheared with the law
and the integrator of its scene:

* **bulk** (`le = True`): a box periodic in x (and z in 3D) and, through Lees–Edwards images, in y. The image of the
  box above is displaced by `offset` in x and moves at U = γ̇ L_y (Lees & Edwards 1972): a particle leaving through
  the top re-enters at the bottom with x − offset and v_x − U, and a pair across the y boundary is seen through the
  shifted image, its relative velocity corrected by ∓U. Velocities are lab velocities; the mean flow is the affine
  profile u(y) = γ̇ (y − L_y/2) e_x that the boundary drives. Gravity is absent.
* **wall** (`le = False`): periodic in x (and z); a flat plane at y = 0 with the scene's wall law below, and on top
  either a frictionless piston plane at y = L_y (for compaction) or a rigid plate of frozen particles (`kind` 1;
  hopper.dem.cells.FROZEN, of mass hopper.dem.integrate.RIGID_MASS and zero inverse mass and inertia, so that the
  hopper's step moves them at their velocity) moving at the plate velocity, whose lower face carries the load. The
  layer is sheared along the wall.

**Normal stress control** (servo). The cell height follows ε̇ = clip(G (σ − σ*)/σ*, ±ε̇_max): every free particle's
y (all coordinates in the isotropic mode) is scaled by s = 1 + ε̇ dt about y = 0 and so is L_y (the plate is shifted
rigidly with the top). σ is σ_yy of the bulk (virial, below), the mean pressure tr σ / D in the isotropic mode, or
the load on the piston or the plate over the wall area. With a proportional gain the time average of σ is σ*.

**Stress** (compressive positive, docs/reference.md §1) by the virial of the contact forces and the momentum flux
[Irving–Kirkwood, standard; e.g. Christoffersen, Mehrabadi & Nemat-Nasser 1981 for the contact part, R]:

    σ_ab = (1/V) [ Σ_contacts f_a l_b + Σ_i m_i v'_a v'_b ],     v' = v − u(y)

f the force on particle i from j, l = x_i − x_j the branch vector (through the nearest image), V the box volume
(area in 2D: discs are per unit depth). Particle volumes over V give the solid fraction.

**Neighbour lists** (hopper.dem.cells): cells of edge ≥ 2 R_max + skin tiling the box (along y in the wall cell, the
particles' extent); a pair is listed if its nearest image is within R_i + R_j + skin.
Displacements are tracked relative to the affine motion of the box (shear and dilation); the list is rebuilt when
2 max|u_non-affine| + r_cut (γ̇ Δt + Σ |ln s|) reaches the skin, which bounds the relative motion of every pair
(across the Lees–Edwards boundary too: the shifted image moves with the affine field). Contact histories
(tangential and rolling) are the history pools of the hopper kernels (hopper.dem.history): a touching contact holds
a row, carried over to the new list at a rebuild. The pair pool grows as the hopper's does; the wall pool holds a
row per particle and plane, so the wall loop never finds it empty.

Array slots are the constants below. Units are those of the scene (SI, or any consistent set).
"""
from __future__ import annotations

import math

import numba as nb
import numpy as np

from hopper.dem import integrate as K
from hopper.dem.cells import (FROZEN, INV_PERIOD_X, INV_PERIOD_Y, INV_PERIOD_Z, MIN_PERIODIC_CELLS, PERIOD_X,
                              PERIOD_Y, PERIOD_Z, SHIFT_VX, SHIFT_X, build_neighbours, tile, GRID_SIZE)
from hopper.dem.contact import MUR, contact_force
from hopper.dem.history import NO_ROW, carry_rows, empty_pool, release, release_all, row_width
from hopper.dem.integrate import (PAIR_FREE, RIGID_MASS, VIRIAL_SIZE, WALL_FREE, drift, kick, kick_and_predict,
                                  pair_forces, uniform)
from hopper.errors import SolverFailure

# c (float64): the cell's parameters and state
# (DT is the time step, as sim[DT]; the skin is sim[SKIN])
(LX, LY, LZ, OFFSET, RATE, DT, DIM, LE, MODE, TARGET, GAIN, RATE_MAX, PISTON, SINCE, RCUT, MEASURE,
 BUILDS) = range(17)
C_SIZE = 17
#: servo modes
OFF, AXIAL, ISOTROPIC = 0, 1, 2
#: below this fraction of the target stress the servo closes the cell at its largest rate (a convention)
APPROACH = 0.5
# inst (float64): the instantaneous state after the last step
SIG = 0  # 9 slots: contact part of σ (row-major xx, xy, xz, yx, ...)
KIN = 9  # 9 slots: kinetic part of σ
(TOP_FX, TOP_FY, WALL_FX, WALL_FY, WALL_FZ, WALL_FN_POS, WALL_FN_ABS, CONTACTS, WALL_CONTACTS, SLIP_V,
 VOLUME) = range(18, 29)
INST_SIZE = 29
# acc (float64): sums over the steps measured: SAMPLES, then the INST slots, then 1/V
SAMPLES = 0
INV_VOLUME = INST_SIZE + 1
ACC_SIZE = INST_SIZE + 2
# sim, cnt: the hopper's run constants and counters (hopper.dem.integrate; the cell uses DT, SKIN and HALF_STEP, and the
# free rows of its pools, PAIR_FREE and WALL_FREE); g: the hopper's cell grid (hopper.dem.cells)




@nb.njit(cache=True)
def random_placement(rad, lo, hi, dim, le, rng):
    """Random positions without overlaps (random sequential addition) in the box lo..hi, periodic in x (and z in
    3D) and, if le, in y; otherwise kept inside lo[1] + R < y < hi[1] − R. Returns (positions, placed count)."""
    n = rad.shape[0]
    x = np.zeros((n, 3))
    lx = hi[0] - lo[0]
    ly = hi[1] - lo[1]
    lz = hi[2] - lo[2]
    for i in range(n):
        ok = False
        for _ in range(10000):
            px = lo[0] + uniform(rng) * lx
            if le:
                py = lo[1] + uniform(rng) * ly
            else:
                py = lo[1] + rad[i] + uniform(rng) * (ly - 2.0 * rad[i])
            pz = lo[2] + uniform(rng) * lz if dim == 3 else 0.0
            ok = True
            for j in range(i):
                dx = px - x[j, 0]
                dx -= lx * math.floor(dx / lx + 0.5)
                dy = py - x[j, 1]
                if le:
                    dy -= ly * math.floor(dy / ly + 0.5)
                dz = 0.0
                if dim == 3:
                    dz = pz - x[j, 2]
                    dz -= lz * math.floor(dz / lz + 0.5)
                s = rad[i] + rad[j]
                if dx * dx + dy * dy + dz * dz < s * s:
                    ok = False
                    break
            if ok:
                x[i, 0] = px
                x[i, 1] = py
                x[i, 2] = pz
                break
        if not ok:
            return x, i
    return x, n

@nb.njit(cache=True)
def _set_images(g, c):
    """The periodic images of the cell's box into the grid g (hopper.dem.cells.image): periodic along x (and z in
    3D) and, in the bulk cell, along y through the image above displaced by the offset and moving at U = γ̇ L_y."""
    g[PERIOD_X] = c[LX]
    g[INV_PERIOD_X] = 1.0 / c[LX]
    if c[DIM] == 3.0:
        g[PERIOD_Z] = c[LZ]
        g[INV_PERIOD_Z] = 1.0 / c[LZ]
    if c[LE] != 0.0:
        g[PERIOD_Y] = c[LY]
        g[INV_PERIOD_Y] = 1.0 / c[LY]
        g[SHIFT_X] = c[OFFSET]
        g[SHIFT_VX] = c[RATE] * c[LY]


@nb.njit(cache=True)
def build_list(x, rad, kind, c, g, skin):
    """The half neighbour list (CSR: nb_start, nb_j) of the cell by the hopper's search (hopper.dem.cells), the
    grid g tiling the box (along y in the wall cell, the particles' extent), the plate's particles FROZEN (never
    paired with each other)."""
    _set_images(g, c)
    n = x.shape[0]
    lo = np.zeros(3)
    ext = np.array([c[LX], c[LY], c[LZ]])
    if c[LE] == 0.0:
        lo[1] = x[:, 1].min()
        ext[1] = x[:, 1].max() - lo[1]
    if tile(g, lo, ext, c[RCUT], int(c[DIM])) < MIN_PERIODIC_CELLS:
        raise SolverFailure("the shear cell has become narrower than three neighbour ranges")
    active = np.ones(n, np.int8)
    for i in range(n):
        if kind[i] != 0:
            active[i] = FROZEN
    nb_start, nb_j, _, _ = build_neighbours(g, x, rad, active, skin)
    return nb_start, nb_j


@nb.njit(cache=True, fastmath=True, inline="always")
def _wall_contact(law, i, q, d, ny, x, v, w, f, tq, rad, mass, wslot, wph, wfree, cnt, dt):
    """Contact of particle i with a plane y = const whose normal (0, ny, 0) points to the particle (R* = R_i, as
    hopper.dem.walls.wall_reff for planes); returns the contact flag and the force on i (touching, fx, fy, fz).
    The contact's history row is wslot[i, q] of the wall pool (wph, wfree, cnt[WALL_FREE])."""
    ri = rad[i]
    row = wslot[i, q]
    if d >= ri:
        if row != NO_ROW:
            cnt[WALL_FREE] = release(wph, wfree, cnt[WALL_FREE], row)
            wslot[i, q] = NO_ROW
        return False, 0.0, 0.0, 0.0
    new = row == NO_ROW
    if new:
        cnt[WALL_FREE] -= 1
        row = wfree[cnt[WALL_FREE]]
        wslot[i, q] = row
    # contact-point velocity v + R n × ω (hopper/dem/integrate.py)
    vrx = v[i, 0] + ri * (ny * w[i, 2])
    vry = v[i, 1]
    vrz = v[i, 2] - ri * (ny * w[i, 0])
    fx, fy, fz, ftx, fty, ftz, tx, ty, tz = contact_force(law, mass[i], ri, ri - d, 0.0, ny, 0.0, vrx, vry, vrz,
                                                          w[i, 0], w[i, 1], w[i, 2], wph, row, new, dt)
    f[i, 0] += fx
    f[i, 1] += fy
    f[i, 2] += fz
    # torque (−R n) × F_t with n = (0, ny, 0), and the rolling torque
    tq[i, 0] += tx - ri * (ny * ftz)
    tq[i, 1] += ty
    tq[i, 2] += tz + ri * (ny * ftx)
    return True, fx, fy, fz


@nb.njit(cache=True, fastmath=True)
def compute_forces(x, v, w, f, tq, rad, mass, kind, nb_start, nb_j, nb_slot, ph, pfree, wslot, wph, wfree, cnt,
                   pp, pw, pl, sim, g, c, inst):
    """Contact forces and torques at the current state (velocities v, w as given: the predicted ones): the pairs by
    the hopper's contact loop (hopper.dem.integrate.pair_forces, through the grid g's images), the contact part of
    the stress (its virial), the loads on the top (piston or plate) and on the bottom wall, into inst. A contact
    that closes takes a row of its pool, one that opens gives it back; returns the pair pool (ph, pfree), new
    arrays if it grew (the wall pool has a row for every particle and plane)."""
    n = x.shape[0]
    dt = c[DT]
    for i in range(n):
        for a in range(3):
            f[i, a] = 0.0
            tq[i, a] = 0.0
    virial = np.zeros(VIRIAL_SIZE)
    ph, pfree = pair_forces(x, v, w, f, tq, rad, mass, nb_start, nb_j, nb_slot, ph, pfree, pp, sim, g, cnt, virial)
    wfx = wfy = wfz = wfn = wfa = nwall = slip = 0.0
    top_fx = top_fy = 0.0
    if c[LE] == 0.0:
        for i in range(n):
            if kind[i] != 0:
                continue
            touch, fx, fy, fz = _wall_contact(pw, i, 0, x[i, 1], 1.0, x, v, w, f, tq, rad, mass, wslot, wph, wfree,
                                              cnt, dt)
            if touch:
                wfx += fx
                wfy += fy
                wfz += fz
                wfn += max(fy, 0.0)
                wfa += abs(fy)
                nwall += 1.0
                slip += v[i, 0]
            if c[PISTON] != 0.0:
                touch, fx, fy, fz = _wall_contact(pl, i, 1, c[LY] - x[i, 1], -1.0, x, v, w, f, tq, rad, mass, wslot,
                                                  wph, wfree, cnt, dt)
                top_fx -= fx
                top_fy -= fy
        for i in range(n):
            if kind[i] != 0:
                top_fx += f[i, 0]
                top_fy += f[i, 1]
    volume = c[LX] * c[LY] * (c[LZ] if c[DIM] == 3.0 else 1.0)
    inv = 1.0 / volume
    inst[SIG + 0] = virial[0] * inv
    inst[SIG + 1] = virial[1] * inv
    inst[SIG + 2] = virial[2] * inv
    inst[SIG + 3] = virial[3] * inv
    inst[SIG + 4] = virial[4] * inv
    inst[SIG + 5] = virial[5] * inv
    inst[SIG + 6] = virial[6] * inv
    inst[SIG + 7] = virial[7] * inv
    inst[SIG + 8] = virial[8] * inv
    inst[TOP_FX] = top_fx
    inst[TOP_FY] = top_fy
    inst[WALL_FX] = -wfx  # on the wall
    inst[WALL_FY] = -wfy
    inst[WALL_FZ] = -wfz
    inst[WALL_FN_POS] = wfn
    inst[WALL_FN_ABS] = wfa
    inst[CONTACTS] = virial[9]
    inst[WALL_CONTACTS] = nwall
    inst[SLIP_V] = slip
    inst[VOLUME] = volume
    return ph, pfree


@nb.njit(cache=True, fastmath=True)
def _kinetic(x, v, mass, kind, c, inst):
    """Kinetic part of σ: Σ m v' v' / V with v' = v − γ̇ (y − L_y/2) e_x (free particles)."""
    rate = c[RATE]
    h = 0.5 * c[LY]
    k0 = k1 = k2 = k4 = k5 = k8 = 0.0
    for i in range(x.shape[0]):
        if kind[i] != 0:
            continue
        u0 = v[i, 0] - rate * (x[i, 1] - h)
        u1 = v[i, 1]
        u2 = v[i, 2]
        m = mass[i]
        k0 += m * u0 * u0
        k1 += m * u0 * u1
        k2 += m * u0 * u2
        k4 += m * u1 * u1
        k5 += m * u1 * u2
        k8 += m * u2 * u2
    inv = 1.0 / inst[VOLUME]
    inst[KIN + 0] = k0 * inv
    inst[KIN + 1] = k1 * inv
    inst[KIN + 2] = k2 * inv
    inst[KIN + 3] = k1 * inv
    inst[KIN + 4] = k4 * inv
    inst[KIN + 5] = k5 * inv
    inst[KIN + 6] = k2 * inv
    inst[KIN + 7] = k5 * inv
    inst[KIN + 8] = k8 * inv


@nb.njit(cache=True, fastmath=True)
def _servo_stress(c, inst):
    """The stress the servo controls (compressive positive)."""
    if c[LE] == 0.0:
        area = c[LX] * (c[LZ] if c[DIM] == 3.0 else 1.0)
        return inst[TOP_FY] / area
    syy = inst[SIG + 4] + inst[KIN + 4]
    if c[MODE] == ISOTROPIC:
        p = inst[SIG + 0] + inst[KIN + 0] + syy
        if c[DIM] == 3.0:
            p += inst[SIG + 8] + inst[KIN + 8]
        return p / c[DIM]
    return syy


@nb.njit(cache=True, fastmath=True)
def advance(x, v, w, vp, wp, f, tq, u, rad, mass, inv_mass, inv_inertia, kind, nb_start, nb_j, nb_slot, ph, pfree,
            wslot, wph, wfree, cnt, pp, pw, pl, sim, g, c, inst, acc, nsteps):
    """Advance nsteps velocity-Verlet steps with the hopper's step functions (hopper.dem.integrate.kick_and_predict,
    drift and kick: the contacts see the predicted velocity, or with sim[HALF_STEP] the half-step one; the plate's
    zero inverse mass keeps it at its velocity). Returns the neighbour arrays and the pair pool (nb_start, nb_j,
    nb_slot, ph, pfree): new arrays after a rebuild or a growth."""
    n = x.shape[0]
    dt = c[DT]
    hdt = 0.5 * dt
    dim3 = c[DIM] == 3.0
    le = c[LE] != 0.0
    predict = sim[K.HALF_STEP] == 0.0
    for _ in range(nsteps):
        rate = c[RATE]
        h = 0.5 * c[LY]
        maxu2 = 0.0
        for i in range(n):
            kick_and_predict(i, v, w, vp, wp, f, tq, inv_mass[i] * hdt, inv_inertia[i] * hdt, predict)
            u[i, 0] += dt * (v[i, 0] - rate * (x[i, 1] - h))
            u[i, 1] += dt * v[i, 1]
            u[i, 2] += dt * v[i, 2]
            drift(i, x, v, dt)
            d2 = u[i, 0] * u[i, 0] + u[i, 1] * u[i, 1] + u[i, 2] * u[i, 2]
            if d2 > maxu2:
                maxu2 = d2
        # the image above moves on by U dt
        if le:
            c[OFFSET] = (c[OFFSET] + rate * c[LY] * dt) % c[LX]
            c[SINCE] += abs(rate) * dt
        # normal stress servo: an affine dilation of the cell
        mode = c[MODE]
        if mode != OFF:
            target = c[TARGET]
            sigma = _servo_stress(c, inst)
            # far below the target (a loose packing, no contact network) the cell closes at the capped rate
            e = -c[RATE_MAX] if sigma < APPROACH * target else c[GAIN] * (sigma - target) / target
            e = min(max(e, -c[RATE_MAX]), c[RATE_MAX])
            s = 1.0 + e * dt
            if le:
                for i in range(n):
                    x[i, 1] *= s
                c[LY] *= s
                if mode == ISOTROPIC:
                    for i in range(n):
                        x[i, 0] *= s
                        x[i, 2] *= s
                    c[LX] *= s
                    c[OFFSET] *= s
                    if dim3:
                        c[LZ] *= s
            else:
                shift = (s - 1.0) * c[LY]
                for i in range(n):
                    if kind[i] != 0:
                        x[i, 1] += shift
                    else:
                        x[i, 1] *= s
                c[LY] *= s
            c[SINCE] += abs(e) * dt
        # periodic images
        lx = c[LX]
        ly = c[LY]
        lz = c[LZ]
        for i in range(n):
            if le:
                if x[i, 1] >= ly:
                    x[i, 1] -= ly
                    x[i, 0] -= c[OFFSET]
                    v[i, 0] -= rate * ly
                    vp[i, 0] -= rate * ly
                elif x[i, 1] < 0.0:
                    x[i, 1] += ly
                    x[i, 0] += c[OFFSET]
                    v[i, 0] += rate * ly
                    vp[i, 0] += rate * ly
            x[i, 0] -= lx * math.floor(x[i, 0] / lx)
            if dim3:
                x[i, 2] -= lz * math.floor(x[i, 2] / lz)
        _set_images(g, c)
        if 2.0 * math.sqrt(maxu2) + c[RCUT] * c[SINCE] > sim[K.SKIN]:
            new_start, new_j = build_list(x, rad, kind, c, g, sim[K.SKIN])
            nb_slot, cnt[PAIR_FREE] = carry_rows(nb_start, nb_j, nb_slot, new_start, new_j, np.zeros(n, np.int8), ph,
                                                 pfree)
            nb_start = new_start
            nb_j = new_j
            u[:, :] = 0.0
            c[SINCE] = 0.0
            c[BUILDS] += 1.0
        ph, pfree = compute_forces(x, vp, wp, f, tq, rad, mass, kind, nb_start, nb_j, nb_slot, ph, pfree, wslot, wph,
                                   wfree, cnt, pp, pw, pl, sim, g, c, inst)
        for i in range(n):
            kick(i, v, w, f, tq, inv_mass[i] * hdt, inv_inertia[i] * hdt)
        _kinetic(x, v, mass, kind, c, inst)
        if c[MEASURE] != 0.0:
            acc[SAMPLES] += 1.0
            for q in range(INST_SIZE):
                acc[1 + q] += inst[q]
            acc[INV_VOLUME] += 1.0 / inst[VOLUME]
    return nb_start, nb_j, nb_slot, ph, pfree


class ShearCell:
    """The arrays of one cell and the calls that advance, control and measure it.

    dim 2 (discs, per unit depth) or 3 (spheres); radii and density give the masses (hopper.dem.system);
    box = (L_x, L_y, L_z) (L_z ignored in 2D); le: Lees–Edwards bulk cell, else the wall cell (bottom wall at y = 0,
    piston at y = L_y). The piston is frictionless and otherwise has the particle law. half_step: the dashpots and
    histories see the half-step velocity (run.dashpot_velocity = "half_step", LAMMPS) instead of the prediction.
    """

    def __init__(self, dim: int, positions: np.ndarray, radii: np.ndarray, density: float, particle_law,
                 wall_law, dt: float, skin: float, box, le: bool, half_step: bool = False):
        import dataclasses

        from hopper.dem.system import INERTIA_FACTOR, particle_mass

        n = len(radii)
        self.dim = dim
        rad = np.ascontiguousarray(radii, float)
        mass = particle_mass(dim, rad, density)
        c = np.zeros(C_SIZE)
        c[LX], c[LY], c[LZ] = box[0], box[1], (box[2] if dim == 3 else 1.0)
        c[DT] = dt
        c[DIM] = dim
        c[LE] = 1.0 if le else 0.0
        c[RCUT] = 2.0 * float(rad.max()) + skin
        piston_law = dataclasses.replace(particle_law, friction=0.0)
        width = row_width(particle_law.packed()[MUR] > 0.0 or wall_law.packed()[MUR] > 0.0)
        wph, wfree = empty_pool(width, 2 * n)
        sim = np.zeros(K.SIM_SIZE)
        sim[K.DT] = dt
        sim[K.SKIN] = skin
        sim[K.HALF_STEP] = 1.0 if half_step else 0.0
        cnt = np.zeros(K.CNT_SIZE, np.int64)
        cnt[WALL_FREE] = 2 * n
        self.a = dict(
            x=np.ascontiguousarray(positions, float).copy(), v=np.zeros((n, 3)), w=np.zeros((n, 3)),
            vp=np.zeros((n, 3)), wp=np.zeros((n, 3)), f=np.zeros((n, 3)), tq=np.zeros((n, 3)), u=np.zeros((n, 3)),
            rad=rad, mass=mass, inv_mass=1.0 / mass, inv_inertia=1.0 / (INERTIA_FACTOR[dim] * mass * rad**2),
            kind=np.zeros(n, np.int8), nb_start=np.zeros(n + 1, np.int64), nb_j=np.zeros(0, np.int32),
            nb_slot=np.zeros(0, np.int32), ph=np.zeros((0, width)), pfree=np.zeros(0, np.int32),
            wslot=np.full((n, 2), NO_ROW, np.int32), wph=wph, wfree=wfree, cnt=cnt,
            pp=np.array(particle_law.packed()),
            pw=np.array(wall_law.packed()), pl=np.array(piston_law.packed()), sim=sim, g=np.zeros(GRID_SIZE), c=c,
            inst=np.zeros(INST_SIZE), acc=np.zeros(ACC_SIZE))
        self.particle_volume = float(np.sum(np.pi * rad**2 if dim == 2 else 4.0 / 3.0 * np.pi * rad**3))
        self.refresh()

    @classmethod
    def of_scene(cls, scene, positions: np.ndarray, radii: np.ndarray, dt: float, box, le: bool) -> "ShearCell":
        """A cell of the scene's material (hopper.dem.scene.Scene: dimension, density, [contact], [wall_contact],
        run.skin) stepped with the scene's integrator (run.dashpot_velocity)."""
        return cls(scene.dim, positions, radii, scene.density, scene.particle_law, scene.wall_law, dt,
                   scene.run["skin"], box, le, half_step=scene.run["dashpot_velocity"] == "half_step")

    _ORDER = ("x", "v", "w", "vp", "wp", "f", "tq", "u", "rad", "mass", "inv_mass", "inv_inertia", "kind",
              "nb_start", "nb_j", "nb_slot", "ph", "pfree", "wslot", "wph", "wfree", "cnt", "pp", "pw", "pl", "sim",
              "g", "c", "inst", "acc")
    _FORCES = ("x", "v", "w", "f", "tq", "rad", "mass", "kind", "nb_start", "nb_j", "nb_slot", "ph", "pfree",
               "wslot", "wph", "wfree", "cnt", "pp", "pw", "pl", "sim", "g", "c", "inst")

    def refresh(self) -> None:
        """Rebuild the neighbour list, forget the pairs' contact histories (the walls' are kept) and recompute the
        forces now (after a change made by hand)."""
        a = self.a
        a["nb_start"], a["nb_j"] = build_list(a["x"], a["rad"], a["kind"], a["c"], a["g"], a["sim"][K.SKIN])
        pairs = a["nb_j"].shape[0]
        a["nb_slot"] = np.full(pairs, NO_ROW, np.int32)
        a["ph"], a["pfree"] = empty_pool(a["wph"].shape[1], pairs)
        a["cnt"][PAIR_FREE] = pairs
        a["u"][:] = 0.0
        a["c"][SINCE] = 0.0
        a["ph"], a["pfree"] = compute_forces(*(a[k] for k in self._FORCES))
        _kinetic(a["x"], a["v"], a["mass"], a["kind"], a["c"], a["inst"])

    def advance(self, nsteps: int) -> None:
        a = self.a
        a["nb_start"], a["nb_j"], a["nb_slot"], a["ph"], a["pfree"] = advance(*(a[k] for k in self._ORDER),
                                                                             int(nsteps))

    # ------------------------------------------------------------------ control
    @property
    def c(self) -> np.ndarray:
        return self.a["c"]

    @property
    def box(self) -> tuple[float, float, float]:
        c = self.a["c"]
        return float(c[LX]), float(c[LY]), float(c[LZ])

    @property
    def area(self) -> float:
        """Wall area (per unit depth in 2D)."""
        c = self.a["c"]
        return float(c[LX] * (c[LZ] if self.dim == 3 else 1.0))

    def set_shear_rate(self, rate: float) -> None:
        """Impose γ̇ at the Lees–Edwards boundary; the free particles' velocities get the change of the affine
        profile, (γ̇_new − γ̇_old)(y − L_y/2), so that the flow starts at the new rate."""
        a = self.a
        free = a["kind"] == 0
        a["v"][free, 0] += (rate - a["c"][RATE]) * (a["x"][free, 1] - 0.5 * a["c"][LY])
        a["c"][RATE] = rate

    def set_servo(self, mode: int, target: float = 0.0, gain: float = 0.0, rate_max: float = 0.0) -> None:
        """Normal stress control: mode OFF, AXIAL (σ_yy, or the top load in the wall cell) or ISOTROPIC (mean
        pressure, bulk only); target in Pa; gain: strain rate per relative error (1/s); rate_max: its cap (1/s)."""
        c = self.a["c"]
        c[MODE], c[TARGET], c[GAIN], c[RATE_MAX] = mode, target, gain, rate_max

    def freeze_top(self, depth: float) -> int:
        """Wall cell: the particles within `depth` of the piston become the rigid plate (of mass RIGID_MASS, zero
        inverse mass and inertia: the step moves them at their velocity); the piston goes. Returns how many
        particles the plate holds."""
        a = self.a
        top = a["c"][LY]
        plate = (a["x"][:, 1] + a["rad"] > top - depth)
        a["kind"][plate] = 1
        a["v"][plate] = 0.0
        a["w"][plate] = 0.0
        a["mass"][plate] = RIGID_MASS
        a["inv_mass"][plate] = 0.0
        a["inv_inertia"][plate] = 0.0
        a["c"][PISTON] = 0.0
        top = a["wslot"][:, 1].copy()
        a["cnt"][WALL_FREE] = release_all(top, a["wph"], a["wfree"], a["cnt"][WALL_FREE])
        a["wslot"][:, 1] = top
        self.refresh()
        return int(plate.sum())

    def set_plate_velocity(self, vx: float) -> None:
        """The plate moves at vx along x (its velocity, kept by its zero inverse mass)."""
        a = self.a
        plate = a["kind"] != 0
        a["v"][plate, 0] = vx

    # ------------------------------------------------------------------ measurement
    def start_measuring(self) -> None:
        self.a["acc"][:] = 0.0
        self.a["c"][MEASURE] = 1.0

    def stop_measuring(self) -> dict:
        """Means over the steps since start_measuring: stress (3×3, contact and kinetic, Pa), wall and top loads
        (N, or N/m in 2D), contacts, solid fraction, and the number of steps."""
        a = self.a
        a["c"][MEASURE] = 0.0
        acc = a["acc"]
        k = acc[SAMPLES]
        if k == 0:
            raise ValueError("nothing measured")
        m = acc[1:1 + INST_SIZE] / k
        return {"steps": int(k), "contact_stress": m[SIG:SIG + 9].reshape(3, 3).copy(),
                "kinetic_stress": m[KIN:KIN + 9].reshape(3, 3).copy(),
                "top_fx": m[TOP_FX], "top_fy": m[TOP_FY], "wall_fx": m[WALL_FX], "wall_fy": m[WALL_FY],
                "wall_fz": m[WALL_FZ], "wall_fn_positive": m[WALL_FN_POS], "wall_fn_absolute": m[WALL_FN_ABS],
                "contacts": m[CONTACTS],
                "wall_contacts": m[WALL_CONTACTS], "wall_contact_vx": m[SLIP_V],
                "solid_fraction": self.particle_volume * acc[INV_VOLUME] / k}

    def stress(self) -> np.ndarray:
        """The instantaneous stress (contact and kinetic parts, 3×3, compressive positive)."""
        inst = self.a["inst"]
        return (inst[SIG:SIG + 9] + inst[KIN:KIN + 9]).reshape(3, 3).copy()

    def solid_fraction(self) -> float:
        return self.particle_volume / float(self.a["inst"][VOLUME])

    def kinetic_energy(self) -> float:
        a = self.a
        free = a["kind"] == 0
        rate, h = a["c"][RATE], 0.5 * a["c"][LY]
        vv = a["v"][free].copy()
        vv[:, 0] -= rate * (a["x"][free, 1] - h)
        inertia = 1.0 / a["inv_inertia"][free]
        return float(0.5 * np.sum(a["mass"][free] * np.sum(vv**2, axis=1))
                     + 0.5 * np.sum(inertia * np.sum(a["w"][free] ** 2, axis=1)))
