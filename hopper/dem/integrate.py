"""The time-stepping kernel: velocity Verlet for translation and rotation (as LAMMPS `fix nve/sphere`), Verlet
neighbour lists rebuilt when a particle has moved more than skin/2, particle–particle and particle–wall contacts
(hopper.dem.contact), outlet-crossing tallies, removal below the outlet and optional re-insertion at the top.
Along y the box may be periodic (the grid `g`, hopper.dem.cells): positions are wrapped into it after each drift
(their list reference x0 with them) and pair separations taken to the nearest image.

One call advances `nsteps` steps entirely in compiled code. Everything the next call needs (forces, lists,
history, counters, the random-number state) lives in the arrays, so a run split into calls, or stopped and resumed
from a checkpoint, is bit-for-bit the run done in one call.

Index slots of the small parameter and counter arrays are the constants below.
"""
from __future__ import annotations

import math

import numba as nb
import numpy as np

from hopper.dem.cells import (N_CELLS, PERIOD_Y, SHIFT_VX, _cell_index, bin_particles, build_neighbours, image,
                               periodic, stencil, wrap)
from hopper.dem.contact import (AN, AR, ARM, AT, BN, BR, BT, FABS, HERTZ, KN, KR, KT, MU, MUR, ONSET, ROTATE,
                                pair_force, rolling_torque)
from hopper.dem.history import NO_ROW, carry_rows, grow, release, release_all
from hopper.dem.ordering import cell_order, permute, renumber_touching
from hopper.dem.walls import wall_distance, wall_reff

# sim (float64): run constants; SORT: steps between two renumberings of the particles in cell order (0: never;
# hopper.dem.ordering)
DT, GX, GY, GZ, SKIN, OUTLET, REMOVE, AXIS, REINSERT, INSERT_EVERY, VIX, VIY, VIZ, HALF_STEP, SORT = range(15)
SIM_SIZE = 15
# ins (float64): insertion region [radius, bottom, top, depth, 0, 0]: |x| < radius (2D), a disc (3D, depth 0) or
# the box |x| < radius, |y| < depth/2 (3D slot hopper) at heights bottom..top, centred on the axis
# cnt (int64): counters; PAIR_FREE, WALL_FREE: the free rows of the pair and wall history pools (hopper.dem.history);
# NEXT_SORT: the step from which the next rebuild renumbers the particles
STEP, BUILDS, PENDING, LAST_INSERT, PSTEPS, FORCE_BUILD, NACTIVE, PAIR_FREE, WALL_FREE, NEXT_SORT = range(10)
CNT_SIZE = 10
# tally (float64): outlet crossings (net downward) and removals
CROSSED_MASS, CROSSED_COUNT, REMOVED_MASS, REMOVED_COUNT = range(4)
TALLY_SIZE = 4
#: virial (float64, pair_forces): Σ f_a l_b over the contacts (9 slots, row-major) and their number
VIRIAL_SIZE = 10
#: the mass of a frozen particle (hopper.dem.cells.FROZEN, the shear cell's plate): 2^200, so that with any
#: partner mass m ≪ 2^147 the reduced mass m·2^200/(m + 2^200) is m exactly (m + 2^200 rounds to 2^200, and the
#: product and quotient by a power of two are exact): a rigid body of infinite mass
RIGID_MASS = 2.0**200

PARK = 1.0e6  # where removed particles wait, far from everything (length units of the scene)
INSERT_TRIES = 20  # random positions tried per waiting particle and insertion round


@nb.njit(cache=True)
def uniform(rng):
    """splitmix64 (Steele, Lea & Flood 2014) on the one-word state rng[0]; a float in [0, 1)."""
    rng[0] += np.uint64(0x9E3779B97F4A7C15)
    z = rng[0]
    z = (z ^ (z >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
    z = (z ^ (z >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
    z = z ^ (z >> np.uint64(31))
    return float(z >> np.uint64(11)) * (1.0 / 9007199254740992.0)


@nb.njit(cache=True, fastmath=True)
def _wall_masks(x, rad, active, walls, skin, wmask):
    nw = walls.shape[0]
    for i in range(x.shape[0]):
        m = 0
        if active[i] == 1:
            for q in range(nw):
                if walls[q, 1] != 0.0:
                    d, nx, ny, nz = wall_distance(walls[q], x[i, 0], x[i, 1], x[i, 2])
                    if d < rad[i] + skin:
                        m |= 1 << q
        wmask[i] = m


@nb.njit(cache=True, fastmath=True)
def _free(g, x, rad, active, walls, start, order, px, py, pz, r, placed, nplaced):
    """True if a sphere of radius r at p touches no wall and no active particle."""
    for q in range(walls.shape[0]):
        if walls[q, 1] != 0.0:
            d, nx, ny, nz = wall_distance(walls[q], px, py, pz)
            if d < r:
                return False
    nx = int(g[N_CELLS])
    ny = int(g[N_CELLS + 1])
    nz = int(g[N_CELLS + 2])
    cx, cy, cz = _cell_index(g, px, py, pz)
    a0, a1 = stencil(g, cx, 0)
    b0, b1 = stencil(g, cy, 1)
    d0, d1 = stencil(g, cz, 2)
    for cc in range(d0, d1):
        for row in range(b0, b1):
            for ca in range(a0, a1):
                c = ((cc % nz) * ny + row % ny) * nx + ca % nx
                for p in range(start[c], start[c + 1]):
                    j = order[p]
                    dx, dy, dz, _ = image(x[j, 0] - px, x[j, 1] - py, x[j, 2] - pz, g)
                    s = r + rad[j]
                    if dx * dx + dy * dy + dz * dz < s * s:
                        return False
    for k in range(nplaced):
        j = placed[k]
        dx, dy, dz, _ = image(x[j, 0] - px, x[j, 1] - py, x[j, 2] - pz, g)
        s = r + rad[j]
        if dx * dx + dy * dy + dz * dz < s * s:
            return False
    return True


@nb.njit(cache=True, fastmath=True)
def _reinsert(g, x, v, w, rad, active, fresh, wslot, wph, wfree, walls, sim, ins, cnt, rng):
    """Put waiting (removed) particles back at random free places in the insertion box. Returns how many."""
    start, order = bin_particles(g, x, active)
    n = x.shape[0]
    placed = np.empty(cnt[PENDING], np.int64)
    nplaced = 0
    for i in range(n):
        if active[i] != 0 or nplaced == placed.shape[0]:
            continue
        for _ in range(INSERT_TRIES):
            h = ins[1] + uniform(rng) * (ins[2] - ins[1])
            if sim[AXIS] == 2.0 and ins[3] > 0.0:  # 3D slot hopper: uniform in the box
                px = ins[0] * (2.0 * uniform(rng) - 1.0)
                py = ins[3] * (uniform(rng) - 0.5)
                pz = h
            elif sim[AXIS] == 2.0:  # 3D: uniform in the disc of radius ins[0]
                rr = ins[0] * math.sqrt(uniform(rng))
                phi = 2.0 * math.pi * uniform(rng)
                px = rr * math.cos(phi)
                py = rr * math.sin(phi)
                pz = h
            else:
                px = ins[0] * (2.0 * uniform(rng) - 1.0)
                py = h
                pz = 0.0
            if _free(g, x, rad, active, walls, start, order, px, py, pz, rad[i], placed, nplaced):
                x[i, 0] = px
                x[i, 1] = py
                x[i, 2] = pz
                v[i, 0] = sim[VIX]
                v[i, 1] = sim[VIY]
                v[i, 2] = sim[VIZ]
                w[i, 0] = 0.0
                w[i, 1] = 0.0
                w[i, 2] = 0.0
                cnt[WALL_FREE] = release_all(wslot[i], wph, wfree, cnt[WALL_FREE])
                fresh[i] = 1
                active[i] = 1
                placed[nplaced] = i
                nplaced += 1
                break
    cnt[PENDING] -= nplaced
    cnt[NACTIVE] += nplaced
    cnt[LAST_INSERT] = cnt[STEP]
    return nplaced


@nb.njit(cache=True)
def rebuild(g, x, v, w, vp, wp, f, tq, x0, rad, mass, inv_mass, inv_inertia, active, fresh, tag, nb_start, nb_j,
            nb_slot, ph, pfree, wmask, wslot, wph, wfree, walls, sim, ins, cnt, rng):
    """(Re-insert if asked, renumber the particles in cell order when due (hopper.dem.ordering), then) rebuild the
    neighbour list and carry the contacts' history rows over. Returns the new (nb_start, nb_j, nb_slot)."""
    if sim[REINSERT] != 0.0 and cnt[PENDING] > 0:
        _reinsert(g, x, v, w, rad, active, fresh, wslot, wph, wfree, walls, sim, ins, cnt, rng)
    if sim[SORT] > 0.0 and cnt[STEP] >= cnt[NEXT_SORT]:
        perm = cell_order(g, x, active)
        for a in (x, v, w, vp, wp, f, tq):
            permute(a, perm)
        for b in (rad, mass, inv_mass, inv_inertia):
            permute(b, perm)
        for c in (active, fresh):
            permute(c, perm)
        permute(tag, perm)
        permute(wmask, perm)
        permute(wslot, perm)
        nb_start, nb_j, nb_slot = renumber_touching(perm, nb_start, nb_j, nb_slot, ph)
        cnt[NEXT_SORT] = cnt[STEP] + int(sim[SORT])
    new_start, new_j, _, _ = build_neighbours(g, x, rad, active, sim[SKIN])
    new_slot, cnt[PAIR_FREE] = carry_rows(nb_start, nb_j, nb_slot, new_start, new_j, fresh, ph, pfree)
    fresh[:] = 0
    _wall_masks(x, rad, active, walls, sim[SKIN], wmask)
    x0[:, :] = x
    cnt[BUILDS] += 1
    cnt[FORCE_BUILD] = 0
    return new_start, new_j, new_slot


@nb.njit(cache=True, fastmath=True)
def compute_forces(x, v, w, f, tq, rad, mass, active, nb_start, nb_j, nb_slot, ph, pfree, wmask, wslot, wph, wfree,
                   walls, pp, pw, sim, g, cnt):
    """Gravity, particle–particle and particle–wall contact forces and torques at the current state. A contact
    that closes takes a history row from its pool, one that opens gives it back (hopper.dem.history); returns the
    pools (ph, pfree, wph, wfree), new arrays if one had to grow. The contact loops stop before a particle whose
    contacts might find its pool empty; the pool grows and the loop goes on from that particle (so the loops
    themselves never replace an array, which keeps them as fast as over fixed arrays)."""
    n = x.shape[0]
    gx = sim[GX]
    gy = sim[GY]
    gz = sim[GZ]
    for i in range(n):
        m = mass[i]
        f[i, 0] = m * gx
        f[i, 1] = m * gy
        f[i, 2] = m * gz
        tq[i, 0] = 0.0
        tq[i, 1] = 0.0
        tq[i, 2] = 0.0
    ph, pfree = pair_forces(x, v, w, f, tq, rad, mass, nb_start, nb_j, nb_slot, ph, pfree, pp, sim, g, cnt,
                            np.zeros(0))
    i = _wall_contacts(0, x, v, w, f, tq, rad, mass, wmask, wslot, wph, wfree, walls, pw, sim, cnt)
    while i < n:
        wph, wfree, cnt[WALL_FREE] = grow(wph, wfree, cnt[WALL_FREE])
        i = _wall_contacts(i, x, v, w, f, tq, rad, mass, wmask, wslot, wph, wfree, walls, pw, sim, cnt)
    return ph, pfree, wph, wfree


@nb.njit(cache=True, fastmath=True)
def pair_forces(x, v, w, f, tq, rad, mass, nb_start, nb_j, nb_slot, ph, pfree, pp, sim, g, cnt, virial):
    """The particle–particle contact forces and torques of the neighbour list, added to f, tq (the hopper's and
    the shear cell's, hopper.dem.shearcell: one contact loop for both). A contact that closes takes a row of the
    pair pool (ph, pfree, cnt[PAIR_FREE]), one that opens gives it back; returns the pool (ph, pfree), new arrays
    if it had to grow. With a `virial` of VIRIAL_SIZE slots (else of none) the contacts' Σ f_a l_b (row-major,
    f the force on i, l = x_i − x_j through the nearest image) and their number are added to it."""
    n = x.shape[0]
    i = _pair_contacts(0, x, v, w, f, tq, rad, mass, nb_start, nb_j, nb_slot, ph, pfree, pp, sim, g, cnt, virial)
    while i < n:
        ph, pfree, cnt[PAIR_FREE] = grow(ph, pfree, cnt[PAIR_FREE])
        i = _pair_contacts(i, x, v, w, f, tq, rad, mass, nb_start, nb_j, nb_slot, ph, pfree, pp, sim, g, cnt,
                           virial)
    return ph, pfree


@nb.njit(cache=True, fastmath=True)
def _pair_contacts(first, x, v, w, f, tq, rad, mass, nb_start, nb_j, nb_slot, ph, pfree, pp, sim, g, cnt, virial):
    """The particle–particle contacts of particles first, first + 1, ... (forces and torques added to f, tq; the
    virial as pair_forces), the separations taken to the nearest image of the grid `g` (hopper.dem.cells.image),
    the relative velocity across a sheared (Lees–Edwards) y boundary corrected by −k SHIFT_VX along x. A frozen
    particle (the shear cell's plate) has a mass of RIGID_MASS, so that the reduced mass m* is its free partner's.
    Returns n when done, or the particle before which it stopped because its pool might run out."""
    n = x.shape[0]
    dt = sim[DT]
    kn, kt, an, bn, at, bt, mu, hertz = pp[KN], pp[KT], pp[AN], pp[BN], pp[AT], pp[BT], pp[MU], pp[HERTZ]
    kr, ar, br, mur, onset, fabs, rotate = pp[KR], pp[AR], pp[BR], pp[MUR], pp[ONSET], pp[FABS], pp[ROTATE]
    nfree = cnt[PAIR_FREE]
    half_overlap = 0.5 * pp[ARM]  # torque_arm "contact_point": lever R − δ/2
    need_reff = mur > 0.0
    plain = mur == 0.0 and hertz == 0.0  # R* is needed only for rolling resistance and the Hertz spring
    images = periodic(g)
    shear_vx = g[SHIFT_VX]
    tally = virial.shape[0] > 0
    for i in range(first, n):
        k0 = nb_start[i]
        k1 = nb_start[i + 1]
        if k0 == k1:
            continue
        if k1 - k0 > nfree:  # each pair of the row might close
            cnt[PAIR_FREE] = nfree
            return i
        xi = x[i, 0]
        yi = x[i, 1]
        zi = x[i, 2]
        ri = rad[i]
        mi = mass[i]
        vxi = v[i, 0]
        vyi = v[i, 1]
        vzi = v[i, 2]
        wi0 = w[i, 0]
        wi1 = w[i, 1]
        wi2 = w[i, 2]
        wxi = ri * wi0
        wyi = ri * wi1
        wzi = ri * wi2
        fxi = 0.0
        fyi = 0.0
        fzi = 0.0
        txi = 0.0
        tyi = 0.0
        tzi = 0.0
        for k in range(k0, k1):
            j = nb_j[k]
            dx = xi - x[j, 0]
            dy = yi - x[j, 1]
            dz = zi - x[j, 2]
            periods = 0.0
            if images:
                dx, dy, dz, periods = image(dx, dy, dz, g)
            r2 = dx * dx + dy * dy + dz * dz
            rj = rad[j]
            rs = ri + rj
            row = nb_slot[k]
            if r2 >= rs * rs:
                if row != NO_ROW:
                    nfree = release(ph, pfree, nfree, row)
                    nb_slot[k] = NO_ROW
                continue
            new = row == NO_ROW
            if new:
                nfree -= 1
                row = pfree[nfree]
                nb_slot[k] = row
            r = math.sqrt(r2)
            rinv = 1.0 / r
            nx = dx * rinv
            ny = dy * rinv
            nz = dz * rinv
            mj = mass[j]
            if need_reff:  # m* and R* with one division (rolling resistance needs R* on every contact)
                inv = 1.0 / ((mi + mj) * rs)
                meff = mi * mj * rs * inv
                reff = ri * rj * (mi + mj) * inv
            else:
                meff = mi * mj / (mi + mj)
                reff = 0.0 if plain else ri * rj / rs
            # sum of the two particles' R ω, crossed with n: rolling part of the contact-point velocity
            sx = wxi + rj * w[j, 0]
            sy = wyi + rj * w[j, 1]
            sz = wzi + rj * w[j, 2]
            vrx = vxi - v[j, 0] + (ny * sz - nz * sy)
            vry = vyi - v[j, 1] + (nz * sx - nx * sz)
            vrz = vzi - v[j, 2] + (nx * sy - ny * sx)
            if images:  # the partner's image moves at k SHIFT_VX along x relative to it
                vrx -= periods * shear_vx
            fx, fy, fz, ftx, fty, ftz, h0, h1, h2, fn = pair_force(
                kn, kt, an, bn, at, bt, mu, hertz, onset, fabs, rotate, meff, reff, rs - r, nx, ny, nz, vrx, vry, vrz,
                ph[row, 0], ph[row, 1], ph[row, 2], new, dt)
            if tally:
                virial[0] += fx * dx
                virial[1] += fx * dy
                virial[2] += fx * dz
                virial[3] += fy * dx
                virial[4] += fy * dy
                virial[5] += fy * dz
                virial[6] += fz * dx
                virial[7] += fz * dy
                virial[8] += fz * dz
                virial[9] += 1.0
            ph[row, 0] = h0
            ph[row, 1] = h1
            ph[row, 2] = h2
            fxi += fx
            fyi += fy
            fzi += fz
            f[j, 0] -= fx
            f[j, 1] -= fy
            f[j, 2] -= fz
            # torque on i: (−a_i n) × F_t; on j: (a_j n) × (−F_t); the lever a = R (or R − δ/2)
            cx = ny * ftz - nz * fty
            cy = nz * ftx - nx * ftz
            cz = nx * fty - ny * ftx
            ai = ri
            aj = rj
            if half_overlap != 0.0:
                ai -= half_overlap * (rs - r)
                aj -= half_overlap * (rs - r)
            if mur > 0.0:  # rolling resistance: its torque joins the tangential one (one update of tq[j])
                rtx, rty, rtz, h0, h1, h2 = rolling_torque(
                    kr, ar, br, mur, hertz, fabs, rotate, meff, reff, rs - r, fn, nx, ny, nz, wi0 - w[j, 0],
                    wi1 - w[j, 1], wi2 - w[j, 2], ph[row, 3], ph[row, 4], ph[row, 5], dt)
                ph[row, 3] = h0
                ph[row, 4] = h1
                ph[row, 5] = h2
                txi += rtx - ai * cx
                tyi += rty - ai * cy
                tzi += rtz - ai * cz
                tq[j, 0] -= aj * cx + rtx
                tq[j, 1] -= aj * cy + rty
                tq[j, 2] -= aj * cz + rtz
            else:
                txi -= ai * cx
                tyi -= ai * cy
                tzi -= ai * cz
                tq[j, 0] -= aj * cx
                tq[j, 1] -= aj * cy
                tq[j, 2] -= aj * cz
        f[i, 0] += fxi
        f[i, 1] += fyi
        f[i, 2] += fzi
        tq[i, 0] += txi
        tq[i, 1] += tyi
        tq[i, 2] += tzi
    cnt[PAIR_FREE] = nfree
    return n


@nb.njit(cache=True, fastmath=True)
def _wall_contacts(first, x, v, w, f, tq, rad, mass, wmask, wslot, wph, wfree, walls, pw, sim, cnt):
    """The particle–wall contacts of particles first, first + 1, ... (as _pair_contacts)."""
    n = x.shape[0]
    dt = sim[DT]
    kn, kt, an, bn, at, bt, mu, hertz = pw[KN], pw[KT], pw[AN], pw[BN], pw[AT], pw[BT], pw[MU], pw[HERTZ]
    kr, ar, br, mur, onset, fabs, rotate = pw[KR], pw[AR], pw[BR], pw[MUR], pw[ONSET], pw[FABS], pw[ROTATE]
    nfree = cnt[WALL_FREE]
    nw = walls.shape[0]
    for i in range(first, n):
        msk = wmask[i]
        if msk == 0:
            continue
        if nfree < nw:  # each of its walls might touch
            cnt[WALL_FREE] = nfree
            return i
        ri = rad[i]
        for q in range(nw):
            if (msk >> q) & 1 == 0:
                continue
            d, nx, ny, nz = wall_distance(walls[q], x[i, 0], x[i, 1], x[i, 2])
            row = wslot[i, q]
            if d >= ri:
                if row != NO_ROW:
                    nfree = release(wph, wfree, nfree, row)
                    wslot[i, q] = NO_ROW
                continue
            new = row == NO_ROW
            if new:
                nfree -= 1
                row = wfree[nfree]
                wslot[i, q] = row
            sx = ri * w[i, 0]
            sy = ri * w[i, 1]
            sz = ri * w[i, 2]
            vrx = v[i, 0] + (ny * sz - nz * sy)
            vry = v[i, 1] + (nz * sx - nx * sz)
            vrz = v[i, 2] + (nx * sy - ny * sx)
            fx, fy, fz, ftx, fty, ftz, h0, h1, h2, fn = pair_force(
                kn, kt, an, bn, at, bt, mu, hertz, onset, fabs, rotate, mass[i], ri, ri - d, nx, ny, nz, vrx, vry,
                vrz,
                wph[row, 0], wph[row, 1], wph[row, 2], new, dt)
            wph[row, 0] = h0
            wph[row, 1] = h1
            wph[row, 2] = h2
            f[i, 0] += fx
            f[i, 1] += fy
            f[i, 2] += fz
            tq[i, 0] -= ri * (ny * ftz - nz * fty)
            tq[i, 1] -= ri * (nz * ftx - nx * ftz)
            tq[i, 2] -= ri * (nx * fty - ny * ftx)
            if mur > 0.0:
                rtx, rty, rtz, h0, h1, h2 = rolling_torque(
                    kr, ar, br, mur, hertz, fabs, rotate, mass[i], wall_reff(walls[q], ri, x[i, 0], x[i, 1], x[i, 2]),
                    ri - d, fn, nx, ny, nz, w[i, 0], w[i, 1], w[i, 2], wph[row, 3], wph[row, 4], wph[row, 5], dt)
                wph[row, 3] = h0
                wph[row, 4] = h1
                wph[row, 5] = h2
                tq[i, 0] += rtx
                tq[i, 1] += rty
                tq[i, 2] += rtz
    cnt[WALL_FREE] = nfree
    return n


@nb.njit(cache=True, inline="always")
def kick(i, v, w, f, tq, a, b):
    """Half a velocity-Verlet kick of particle i: v += a F, ω += b T with a = dt/(2 m), b = dt/(2 I)."""
    v[i, 0] += a * f[i, 0]
    v[i, 1] += a * f[i, 1]
    v[i, 2] += a * f[i, 2]
    w[i, 0] += b * tq[i, 0]
    w[i, 1] += b * tq[i, 1]
    w[i, 2] += b * tq[i, 2]


@nb.njit(cache=True, inline="always")
def kick_and_predict(i, v, w, vp, wp, f, tq, a, b, predict):
    """The first half kick of particle i (kick, a = dt/(2 m), b = dt/(2 I)) and the velocities vp, wp its contacts
    see at t + dt: the prediction v(t) + dt F(t)/m, ω(t) + dt T(t)/I (predict True), or the half-step velocity
    v(t + dt/2), ω(t + dt/2), as LAMMPS `fix nve/sphere` (run.dashpot_velocity = "half_step")."""
    kick(i, v, w, f, tq, a, b)
    for c in range(3):
        vp[i, c] = v[i, c] + a * f[i, c] if predict else v[i, c]
        wp[i, c] = w[i, c] + b * tq[i, c] if predict else w[i, c]


@nb.njit(cache=True, inline="always")
def drift(i, x, v, dt):
    """The velocity-Verlet drift of particle i: x += dt v(t + dt/2)."""
    x[i, 0] += dt * v[i, 0]
    x[i, 1] += dt * v[i, 1]
    x[i, 2] += dt * v[i, 2]


@nb.njit(cache=True, fastmath=True)
def advance(x, v, w, vp, wp, f, tq, x0, rad, mass, inv_mass, inv_inertia, active, fresh, tag, nb_start, nb_j,
            nb_slot, ph, pfree, wmask, wslot, wph, wfree, walls, pp, pw, sim, g, ins, cnt, tally, rng, nsteps):
    """Advance up to `nsteps` velocity-Verlet steps, stopping after the first step that rebuilt the neighbour lists.
    Returns the (possibly rebuilt) neighbour arrays (nb_start, nb_j, nb_slot), the history pools (ph, pfree, wph,
    wfree: new arrays if one grew) and the number of steps done. Stopping there lets the caller drop
    the lists it passed in before the next rebuild, so that at most two generations of them (the old one and the one
    being built, which carry_rows needs together) are ever alive (System.advance loops until nsteps are done);
    the steps are the same whatever the split.

    The dashpots and the tangential history need the velocity at the new time t + dt, which velocity Verlet only
    knows after the forces; they get the prediction vp = v(t) + dt F(t)/m (error O(dt²), where the half-step
    velocity LAMMPS uses is O(dt) off), or with sim[HALF_STEP] (run.dashpot_velocity = "half_step") the half-step
    velocity v(t + dt/2), as LAMMPS `fix nve/sphere`. vp, wp are scratch arrays."""
    n = x.shape[0]
    dt = sim[DT]
    hdt = 0.5 * dt
    ax = int(sim[AXIS])
    outlet = sim[OUTLET]
    remove = sim[REMOVE]
    half_skin2 = 0.25 * sim[SKIN] * sim[SKIN]
    reinsert = sim[REINSERT] != 0.0
    insert_every = int(sim[INSERT_EVERY])
    predict = sim[HALF_STEP] == 0.0
    periodic = g[PERIOD_Y] > 0.0
    done = 0
    for _ in range(nsteps):
        rebuilt = False
        maxd2 = 0.0
        for i in range(n):
            if active[i] != 1:
                continue
            kick_and_predict(i, v, w, vp, wp, f, tq, inv_mass[i] * hdt, inv_inertia[i] * hdt, predict)
            h_old = x[i, ax]
            drift(i, x, v, dt)
            if periodic:  # back into the box, the list's reference with it (the displacement is unchanged)
                shift = wrap(x[i, 1], g)
                x[i, 1] -= shift
                x0[i, 1] -= shift
            h = x[i, ax]
            if h_old >= outlet and h < outlet:
                tally[CROSSED_MASS] += mass[i]
                tally[CROSSED_COUNT] += 1.0
            elif h_old < outlet and h >= outlet:
                tally[CROSSED_MASS] -= mass[i]
                tally[CROSSED_COUNT] -= 1.0
            if h < remove:
                tally[REMOVED_MASS] += mass[i]
                tally[REMOVED_COUNT] += 1.0
                active[i] = 0
                wmask[i] = 0
                cnt[WALL_FREE] = release_all(wslot[i], wph, wfree, cnt[WALL_FREE])
                x[i, 0] = PARK * (2.0 + i * 1e-3)
                x[i, 1] = PARK
                x[i, 2] = PARK
                for c in range(3):
                    v[i, c] = 0.0
                    w[i, c] = 0.0
                    vp[i, c] = 0.0
                    wp[i, c] = 0.0
                    f[i, c] = 0.0
                    tq[i, c] = 0.0
                cnt[NACTIVE] -= 1
                if reinsert:
                    cnt[PENDING] += 1
                continue
            dx = x[i, 0] - x0[i, 0]
            dy = x[i, 1] - x0[i, 1]
            dz = x[i, 2] - x0[i, 2]
            d2 = dx * dx + dy * dy + dz * dz
            if d2 > maxd2:
                maxd2 = d2
        if (maxd2 > half_skin2 or cnt[FORCE_BUILD] != 0
                or (reinsert and cnt[PENDING] > 0 and cnt[STEP] - cnt[LAST_INSERT] >= insert_every)):
            nb_start, nb_j, nb_slot = rebuild(g, x, v, w, vp, wp, f, tq, x0, rad, mass, inv_mass, inv_inertia, active,
                                              fresh, tag, nb_start, nb_j, nb_slot, ph, pfree, wmask, wslot, wph,
                                              wfree, walls, sim, ins, cnt, rng)
            rebuilt = True
        ph, pfree, wph, wfree = compute_forces(x, vp, wp, f, tq, rad, mass, active, nb_start, nb_j, nb_slot, ph, pfree,
                                               wmask, wslot, wph, wfree, walls, pp, pw, sim, g, cnt)
        for i in range(n):
            if active[i] != 1:
                continue
            kick(i, v, w, f, tq, inv_mass[i] * hdt, inv_inertia[i] * hdt)
        cnt[STEP] += 1
        cnt[PSTEPS] += cnt[NACTIVE]
        done += 1
        if rebuilt:
            break
    return nb_start, nb_j, nb_slot, ph, pfree, wph, wfree, done
