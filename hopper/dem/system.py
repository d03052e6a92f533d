"""The particle system: every array the kernels need, built once from particles, walls and laws, advanced in
compiled chunks, saved to and restored from a checkpoint file (numpy .npz) exactly."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hopper.dem import integrate as K
from hopper.dem.cells import grid
from hopper.dem.history import NO_ROW, empty_pool, release_all, row_width
from hopper.dem.contact import ContactLaw
from hopper.dem.ordering import SORT_EVERY
from hopper.dem.walls import Wall, pack
from hopper.errors import InvalidInput
from hopper.files import write_atomically

#: I = α m R²: solid spheres (3D) and discs (2D)
INERTIA_FACTOR = {3: 2.0 / 5.0, 2: 1.0 / 2.0}

_ARRAYS = ("x", "v", "w", "vp", "wp", "f", "tq", "x0", "rad", "mass", "inv_mass", "inv_inertia", "active", "fresh",
           "tag", "nb_start", "nb_j", "nb_slot", "ph", "pfree", "wmask", "wslot", "wph", "wfree", "walls", "pp", "pw", "sim",
           "g", "ins", "cnt", "tally", "rng")
#: the arguments of K.rebuild
_REBUILD = ("g", "x", "v", "w", "vp", "wp", "f", "tq", "x0", "rad", "mass", "inv_mass", "inv_inertia", "active", "fresh",
            "tag", "nb_start", "nb_j", "nb_slot", "ph", "pfree", "wmask", "wslot", "wph", "wfree", "walls", "sim", "ins",
            "cnt", "rng")
#: the arrays K.advance may replace (new lists at a rebuild, grown history pools), in the order it returns them
_REPLACED = ("nb_start", "nb_j", "nb_slot", "ph", "pfree", "wph", "wfree")


def particle_mass(dim: int, radius: np.ndarray, density: float) -> np.ndarray:
    """Sphere mass ρ (4/3) π R³ (kg), or for a disc the mass per unit depth ρ π R² (kg/m)."""
    return density * (4.0 / 3.0 * np.pi * radius**3 if dim == 3 else np.pi * radius**2)


class KernelState:
    """What hopper.dem.simulate reads of a system from its kernel arrays `self.arrays` (the slots of
    hopper.dem.integrate): shared by System and the LAMMPS-driven hopper.dem.lammps_engine.LammpsSystem."""

    arrays: dict

    @property
    def step(self) -> int:
        return int(self.arrays["cnt"][K.STEP])

    @property
    def dt(self) -> float:
        """Time step (s)."""
        return float(self.arrays["sim"][K.DT])

    @property
    def particle_steps(self) -> int:
        return int(self.arrays["cnt"][K.PSTEPS])

    def index_of(self, ids) -> np.ndarray | int:
        """The rows where the particles of id(s) `ids` (their indices at creation) are now (the rows move when the
        particles are renumbered in cell order, hopper.dem.ordering)."""
        rows = np.empty_like(self.arrays["tag"])
        rows[self.arrays["tag"]] = np.arange(len(rows))
        found = rows[ids]
        return int(found) if np.ndim(found) == 0 else found

    def by_id(self, name: str) -> np.ndarray:
        """A copy of the per-particle array `name` with row k the particle of id k (the order of creation)."""
        return self.arrays[name][self.index_of(np.arange(len(self.arrays["tag"])))]

    def in_play(self) -> np.ndarray:
        return self.arrays["active"] == 1

    def kinetic_energy(self) -> float:
        """Translational plus rotational kinetic energy Σ ½ m v² + ½ I ω² of the particles in play (J, or J/m in
        2D), with I = α m R² (INERTIA_FACTOR)."""
        a = self.arrays
        m = self.in_play()
        inertia = 1.0 / a["inv_inertia"][m]
        return float(0.5 * np.sum(a["mass"][m] * np.sum(a["v"][m] ** 2, axis=1))
                     + 0.5 * np.sum(inertia * np.sum(a["w"][m] ** 2, axis=1)))


@dataclass
class System(KernelState):
    """All kernel arrays (see hopper.dem.integrate for the slots) plus the dimension (2 discs, 3 spheres)."""

    dim: int
    arrays: dict

    def __getattr__(self, name: str):
        try:
            return self.__dict__["arrays"][name]
        except KeyError:
            raise AttributeError(name) from None

    @classmethod
    def create(cls, dim: int, positions: np.ndarray, radii: np.ndarray, density: float, walls: list[Wall],
               particle_law: ContactLaw, wall_law: ContactLaw, dt: float, gravity: np.ndarray, box_lo, box_hi,
               skin: float, outlet_level: float = -np.inf, remove_level: float = -np.inf, seed: int = 0,
               velocities: np.ndarray | None = None, reinsert_box: tuple | None = None,
               insert_velocity=(0.0, 0.0, 0.0), insert_every: int = 1000, refresh: bool = True,
               half_step: bool = False, period_y: float = 0.0, sort_every: int = SORT_EVERY) -> "System":
        """A system at rest (or with `velocities`), its forces computed and its neighbour list built (unless
        `refresh` is False: then only the arrays, as a template to check a checkpoint against).

        reinsert_box = (radius, bottom, top) or (radius, bottom, top, depth): particles that fall below remove_level
        are put back at random free places with |x| < radius (a disc in 3D; with a depth, the box |y| < depth/2)
        and bottom < height < top, moving at insert_velocity.
        half_step: the dashpots and histories see the half-step velocity (LAMMPS) instead of the prediction.
        period_y > 0: the box is periodic along y with that period (box_lo[1] = −period_y/2, box_hi[1] = period_y/2;
        hopper.dem.cells.grid).
        sort_every: the particles are renumbered in cell order at the first rebuild from step sort_every on, and
        so on every sort_every steps (hopper.dem.ordering; 0: never): the arrays' row i is then the particle whose
        id is tag[i] (its index in `positions`; `index_of`), which it is until the first renumbering."""
        n = len(radii)
        if len(walls) > 63:
            raise InvalidInput("walls: at most 63 walls (the kernels keep a particle's nearby walls in a 64-bit mask)")
        x = np.zeros((n, 3))
        x[:, :dim] = np.asarray(positions, float)[:, :dim]
        rad = np.ascontiguousarray(radii, float)
        mass = particle_mass(dim, rad, density)
        alpha = INERTIA_FACTOR[dim]
        v = np.zeros((n, 3))
        if velocities is not None:
            v[:, :dim] = np.asarray(velocities, float)[:, :dim]
        sim = np.zeros(K.SIM_SIZE)
        sim[K.DT] = dt
        sim[K.GX:K.GZ + 1] = gravity
        sim[K.SKIN] = skin
        sim[K.OUTLET] = outlet_level if np.isfinite(outlet_level) else -1e300
        sim[K.REMOVE] = remove_level if np.isfinite(remove_level) else -1e300
        sim[K.AXIS] = dim - 1
        sim[K.REINSERT] = 1.0 if reinsert_box is not None else 0.0
        sim[K.INSERT_EVERY] = insert_every
        sim[K.VIX:K.VIZ + 1] = insert_velocity
        sim[K.HALF_STEP] = 1.0 if half_step else 0.0
        if sort_every < 0:
            raise InvalidInput(f"sort_every must not be negative, got {sort_every}")
        sim[K.SORT] = sort_every
        ins = np.zeros(6)
        if reinsert_box is not None:
            ins[:len(reinsert_box)] = reinsert_box
        lo = np.asarray(box_lo, float).copy()
        hi = np.asarray(box_hi, float).copy()
        if dim == 2:
            lo[2], hi[2] = -1.0, 1.0
        packed_walls = pack(walls)
        ph, pfree = empty_pool(row_width(particle_law.rolling_friction > 0))
        wph, wfree = empty_pool(row_width(wall_law.rolling_friction > 0))
        cnt = np.zeros(K.CNT_SIZE, np.int64)
        cnt[K.NACTIVE] = n
        cnt[K.FORCE_BUILD] = 1
        cnt[K.PAIR_FREE] = len(pfree)
        cnt[K.WALL_FREE] = len(wfree)
        cnt[K.NEXT_SORT] = sort_every
        arrays = dict(
            x=x, v=v, w=np.zeros((n, 3)), vp=v.copy(), wp=np.zeros((n, 3)), f=np.zeros((n, 3)), tq=np.zeros((n, 3)),
            x0=x.copy(), rad=rad,
            mass=mass, inv_mass=1.0 / mass, inv_inertia=1.0 / (alpha * mass * rad**2),
            active=np.ones(n, np.int8), fresh=np.zeros(n, np.int8), tag=np.arange(n, dtype=np.int64),
            nb_start=np.zeros(n + 1, np.int64), nb_j=np.zeros(0, np.int32), nb_slot=np.zeros(0, np.int32),
            ph=ph, pfree=pfree, wmask=np.zeros(n, np.int64),
            wslot=np.full((n, packed_walls.shape[0]), NO_ROW, np.int32), wph=wph, wfree=wfree, walls=packed_walls,
            pp=np.array(particle_law.packed()), pw=np.array(wall_law.packed()), sim=sim,
            g=grid(lo, hi, 2.0 * float(rad.max()) + skin, dim, period_y), ins=ins, cnt=cnt, tally=np.zeros(K.TALLY_SIZE),
            rng=np.array([(seed * 0x9E3779B97F4A7C15 + 1) % 2**64], np.uint64))
        system = cls(dim, arrays)
        if refresh:
            system.refresh()
        return system

    def refresh(self) -> None:
        """Rebuild the lists and recompute the forces now (after walls or particles were changed by hand)."""
        a = self.arrays
        a["nb_start"], a["nb_j"], a["nb_slot"] = K.rebuild(*(a[k] for k in _REBUILD))
        self.compute_forces(a["v"], a["w"], a["f"], a["tq"])

    def compute_forces(self, v: np.ndarray, w: np.ndarray, f: np.ndarray, tq: np.ndarray) -> None:
        """Forces and torques (into f, tq) at the current positions and lists with velocities v, w, advancing the
        contact histories by one step (K.compute_forces; a grown history pool replaces the old one)."""
        a = self.arrays
        a["ph"], a["pfree"], a["wph"], a["wfree"] = K.compute_forces(
            a["x"], v, w, f, tq, a["rad"], a["mass"], a["active"], a["nb_start"], a["nb_j"], a["nb_slot"], a["ph"],
            a["pfree"], a["wmask"], a["wslot"], a["wph"], a["wfree"], a["walls"], a["pp"], a["pw"], a["sim"], a["g"],
            a["cnt"])

    def advance(self, nsteps: int) -> None:
        """Advance nsteps steps in compiled code, one kernel call per neighbour-list rebuild (K.advance returns after
        each, and the old lists are let go here before the next is built: at most two generations in memory)."""
        a = self.arrays
        left = int(nsteps)
        while left > 0:
            *replaced, done = K.advance(*(a[k] for k in _ARRAYS), left)
            a.update(zip(_REPLACED, replaced))
            left -= done

    def set_wall_enabled(self, index: int, enabled: bool) -> None:
        """Switch a wall on or off (e.g. remove the plug); the lists are rebuilt at the next step."""
        a = self.arrays
        a["walls"][index, 1] = 1.0 if enabled else 0.0
        column = a["wslot"][:, index].copy()
        a["cnt"][K.WALL_FREE] = release_all(column, a["wph"], a["wfree"], a["cnt"][K.WALL_FREE])
        a["wslot"][:, index] = column
        a["cnt"][K.FORCE_BUILD] = 1

    @property
    def n_active(self) -> int:
        return int(self.arrays["cnt"][K.NACTIVE])

    def state_dict(self, prefix: str = "sys_") -> dict:
        return {prefix + k: v for k, v in self.arrays.items()} | {prefix + "dim": np.array(self.dim)}

    @classmethod
    def from_state_dict(cls, data, prefix: str = "sys_") -> "System":
        arrays = {k: np.ascontiguousarray(data[prefix + k]) for k in _ARRAYS}
        return cls(int(data[prefix + "dim"]), arrays)


def save_npz(path: str, data: dict) -> None:
    """Write a checkpoint atomically (a killed run never leaves a half-written file, a failed write no file)."""
    def write(tmp: str) -> None:
        with open(tmp, "wb") as fh:
            np.savez(fh, **data)

    write_atomically(path, write, "checkpoint")
