"""DEM scenes: a TOML file (or a dict built in Python) → validated Scene → walls, particles and a System.

Scene frame (hopper.dem.walls): outlet centred on the origin, axis vertical (y up in 2D, z up in 3D). Angles in
degrees, SI units (or any consistent reduced set: the benchmark uses d = m = g = 1). In 2D the particles are discs
and every mass, force and flow rate is per metre of depth.

Geometries (hopper.geometry): in 2D a "wedge" (discs, plane flow); in 3D a "cone" (spheres, axisymmetric) or a
"wedge": a slot hopper of spheres, z up, x across the slot, y along it. Its outlet is the slot |x| < B/2 at z = 0,
its converging walls rise at θ_w from the vertical from x = ±B/2 to `height`, then vertical bin walls to
`bin_height`: the 2D wedge extruded along y over hopper.depth, which is periodic (depth_boundary = "periodic", y
wrapping with period depth) or closed by two flat walls at y = ±depth/2 with the wall law ("walls"). Its flow rate is
per metre of depth (the mass discharged over the depth) and its fields are in the flow plane (x, z), averaged over y.

Tables and keys (defaults in brackets; see examples/dem-wedge.toml):

[scene]         dimension (2 discs in a wedge, 3 spheres in a cone or a wedge: hopper.geometry), seed [0], gravity [9.80665], name
[particles]     count, diameter (mean, m), dispersity [0]: diameters uniform in d (1 ± dispersity), density (kg/m³)
[contact]       stiffness, friction, restitution [1] or damping_rate, tangential_stiffness_ratio [2/7],
                tangential_damping_ratio [0.5], hertz [false], hertz_reference_speed (m/s, needed with hertz),
                rolling_friction [0]: μ_r, the rolling torque capped at μ_r R* F_n (LAMMPS `rolling sds`;
                hopper.dem.contact), rolling_stiffness_ratio [2/7]: K_r/K, rolling_damping_ratio [0.5]: C_r/C,
                friction_limit ["compressive": μ max(F_n, 0); "absolute": μ |F_n| as LAMMPS], dashpot_onset
                ["weighted" on a contact's first and last step; "plain" as LAMMPS], torque_arm ["radius";
                "contact_point": R − δ/2 for pairs, as LAMMPS granular], tangential_history ["projected";
                "rotated": length kept, as LAMMPS granular] (hopper.dem.contact.ContactLaw)
[wall_contact]  the same keys; missing ones are taken from [contact]
[hopper]        geometry ["wedge" in 2D, "cone" in 3D; "wedge" in 3D is the slot hopper], half_angle (°), outlet (slot
                width in a wedge, diameter in a cone), height (converging section), bin_height [0]; or a
                flat-bottomed bin: half_angle = 90, width (bin width or diameter), bin_height, no height;
                3D wedge only: depth (m, the slot's length along y; required), depth_boundary ["periodic" | "walls"]
                (a periodic depth holds at least MIN_PERIODIC_CELLS cells of d_max + run.skin)
[[walls]]       extra walls: type = "plane" (point, normal) | "segment" (a, b: 2D) | "extruded" (a, b: (x, z), 3D,
                extruded along y) | "revolved" (a, b: (r, z), 3D)
[fill]          bottom [d_max], top [as needed], radius [wall radius − d_max; in a 3D wedge the half-width of the
                box, which spans the depth], velocity [0] (vertical),
                solid_fraction [0.2 in 3D, 0.3 in 2D: how loosely the particles are placed before they fall],
                settle_steps (fixed) or ke_threshold [1e-4] and settle_time_max [10 free-fall times]
[run]           dt or steps_per_collision [20], skin [0.2 d_max, at most d_max], discharge_time or discharge_steps,
                dashpot_velocity ["predicted": v(t) + dt F/m; "half_step": v(t + dt/2), as LAMMPS; integrate.py],
                reinsert [false], remove_below [−d_max], chunk_steps [200; the discharge is sampled once per chunk,
                at least MIN_DISCHARGE_CHUNKS times], stop_after_window [false: true ends the discharge once the
                steady window has passed, as `hopper crosscheck` does]
[measure]       window [[0.1, 0.6]]: fractions of the initial mass discharged, in [0, 1] (above 1 only with
                run.reinsert), fields [true], cell [2 d], mass_flow_threshold [0.3: Johanson's mass-flow index], band [2 d], blocks [8]

Every user error raises InvalidInput naming the key (e.g. "particles.diameter must be positive"). Numbers must be
TOML numbers (not strings or booleans). Before anything is allocated a scene is checked against the machine: the
memory it needs (RAM_FRACTION of the physical memory at most), the work it may take (MAX_PARTICLE_STEPS), the
distance a particle may move in one step (MAX_STEP_FRACTION of the smallest radius) and the static overlap its
weight presses into the contacts (MAX_STATIC_OVERLAP of the smallest diameter); the message says which limit and
which keys.
"""
from __future__ import annotations

import copy
import json
import math
import os
import tomllib
from dataclasses import dataclass

import numpy as np

from hopper.dem import measure
from hopper.dem.cells import MIN_PERIODIC_CELLS
from hopper.dem.history import POOL_GROWTH, row_width
from hopper.dem.contact import (DASHPOT_ONSETS, FRICTION_LIMITS, TANGENTIAL_HISTORIES, TORQUE_ARMS, ContactLaw,
                                angular_frequencies, collision_time_eq13_2)
from hopper.dem.fill import FILL_BATCH, random_fill
from hopper.dem.system import INERTIA_FACTOR, System, particle_mass
from hopper.dem.walls import Wall, pack, wall_distance
from hopper.errors import InvalidInput
from hopper.validation import text

#: standard acceleration of gravity, m/s² (3rd CGPM, 1901)
STANDARD_GRAVITY = 9.80665

# Resource and sanity limits (conventions of this package, not literature values):
#: most particle-steps a run may take (count × the upper bound on its steps): about 3 h at the 8-10 M
#: particle-steps/s measured on the 2-core development machine (docs/benchmarks.md, DEM speed)
MAX_PARTICLE_STEPS = 1.0e11
#: largest share of the machine's physical memory a run may need
RAM_FRACTION = 0.8
#: a particle may move at most this fraction of the smallest radius in one step (faster ones pass through contacts)
MAX_STEP_FRACTION = 0.1
#: the estimated static overlap under the fill's weight must stay below this fraction of the smallest diameter
MAX_STATIC_OVERLAP = 0.01
#: the discharge is sampled (once per run.chunk_steps) at least this many times
MIN_DISCHARGE_CHUNKS = 10
#: the settle phase ends at the latest after this many free-fall times (fill.settle_time_max overrides)
SETTLE_FREE_FALL_TIMES = 10.0
#: largest integer a scene may hold (TOML's own limit)
MAX_INT = 2**63 - 1
#: the kernels keep a particle's nearby walls in a 64-bit mask (63 walls)
MAX_WALLS = 63
#: ... less the hopper's own (at most 5; 7 in a 3D wedge with walled depth, which leaves 56)
MAX_EXTRA_WALLS = 58
#: hopper.geometry: the DEM's vocabulary is the design's (hopper.scene): plane flow is a "wedge"
GEOMETRIES = ("cone", "wedge")
#: hopper.depth_boundary of a 3D wedge
DEPTH_BOUNDARIES = ("periodic", "walls")
#: run.dashpot_velocity: the velocity the dashpots and the contact histories see (hopper.dem.integrate.advance)
DASHPOT_VELOCITIES = ("predicted", "half_step")

_KEYS = {
    "scene": {"dimension", "seed", "gravity", "name"},
    "particles": {"count", "diameter", "dispersity", "density"},
    "contact": {"stiffness", "friction", "restitution", "damping_rate", "tangential_stiffness_ratio",
                "tangential_damping_ratio", "hertz", "hertz_reference_speed", "rolling_friction",
                "rolling_stiffness_ratio", "rolling_damping_ratio", "friction_limit", "dashpot_onset", "torque_arm",
                "tangential_history"},
    "hopper": {"geometry", "half_angle", "outlet", "height", "bin_height", "width", "depth", "depth_boundary"},
    "fill": {"bottom", "top", "radius", "velocity", "solid_fraction", "settle_steps", "ke_threshold",
             "settle_time_max"},
    "run": {"dt", "steps_per_collision", "skin", "discharge_time", "discharge_steps", "reinsert", "remove_below",
            "chunk_steps", "dashpot_velocity", "stop_after_window"},
    "measure": {"window", "fields", "cell", "mass_flow_threshold", "band", "blocks"},
}
_KEYS["wall_contact"] = _KEYS["contact"]
_WALL_KEYS = {"type", "a", "b", "point", "normal", "name"}
_REQUIRED = {"scene": {"dimension"}, "particles": {"count", "diameter", "density"},
             "contact": {"stiffness", "friction"}, "hopper": {"half_angle", "outlet"}}


def _table(data: dict, name: str) -> dict:
    t = data.get(name, {})
    if not isinstance(t, dict):
        raise InvalidInput(f"[{name}] must be a table")
    unknown = set(t) - _KEYS[name]
    if unknown:
        raise InvalidInput(f"unknown key {name}.{sorted(unknown)[0]} (allowed: {', '.join(sorted(_KEYS[name]))})")
    missing = _REQUIRED.get(name, set()) - set(t)
    if missing:
        raise InvalidInput(f"missing key {name}.{sorted(missing)[0]}")
    return t


def _number(name: str, value) -> float:
    """A finite TOML number (int or float; not a string or a boolean) as float, or InvalidInput naming the key."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise InvalidInput(f"{name} must be a number, got {value!r}")
    try:
        x = float(value)
    except OverflowError:
        raise InvalidInput(f"{name} = {value} is too large") from None
    if not math.isfinite(x):
        raise InvalidInput(f"{name} must be a finite number, got {value!r}")
    return x


def _num(t: dict, table: str, key: str, default=None, *, pos=False, nonneg=False):
    if key not in t:
        return default
    x = _number(f"{table}.{key}", t[key])
    if pos and not x > 0:
        raise InvalidInput(f"{table}.{key} must be positive, got {x:g}")
    if nonneg and x < 0:
        raise InvalidInput(f"{table}.{key} must not be negative, got {x:g}")
    return x


def _int(t: dict, table: str, key: str, default=None, minimum: int = 1):
    if key not in t:
        return default
    v = t[key]
    if isinstance(v, bool) or not isinstance(v, int) or not minimum <= v <= MAX_INT:
        raise InvalidInput(f"{table}.{key} must be an integer ≥ {minimum}, got {v!r}")
    return v


def _text(t: dict, table: str, key: str) -> None:
    if key in t:
        text(f"{table}.{key}", t[key])


def _choice(t: dict, table: str, key: str, allowed: tuple[str, ...], default: str | None = None) -> str:
    v = t.get(key, default)
    if v not in allowed:
        raise InvalidInput(f"{table}.{key} must be one of {', '.join(repr(a) for a in allowed)}, got {v!r}")
    return v


def _bool(t: dict, table: str, key: str, default: bool) -> bool:
    v = t.get(key, default)
    if not isinstance(v, bool):
        raise InvalidInput(f"{table}.{key} must be true or false, got {v!r}")
    return v


def contact_laws(data: dict) -> tuple[ContactLaw, ContactLaw, float | None]:
    """The particle and the wall contact law of a scene's [contact] and [wall_contact] tables (the wall's missing
    keys taken from [contact]) and the Hertz reference speed (m/s, None for linear springs); InvalidInput names the
    key. The one check of these tables, for DEM scenes and for the DEM tables of a design scene (hopper.scene)."""
    ct = _table(data, "contact")
    law, v_ref = _law(ct, "contact")
    wall_law, v_ref_w = _law(_table(data, "wall_contact"), "wall_contact", ct)
    return law, wall_law, v_ref or v_ref_w


def _law(t: dict, table: str, base: dict | None = None) -> tuple[ContactLaw, float | None]:
    merged = dict(base or {})
    merged.update(t)
    if "restitution" in t and "damping_rate" in t:
        raise InvalidInput(f"{table}: give restitution or damping_rate, not both")
    if "restitution" in t:
        merged.pop("damping_rate", None)
    if "damping_rate" in t:
        merged.pop("restitution", None)
    kw = {}
    for key in ("stiffness", "friction", "restitution", "damping_rate", "tangential_stiffness_ratio",
                "tangential_damping_ratio", "rolling_friction", "rolling_stiffness_ratio", "rolling_damping_ratio"):
        if key in merged:
            kw[key] = _num(merged, table, key, nonneg=True)
    if "stiffness" not in kw or kw["stiffness"] <= 0:
        raise InvalidInput(f"{table}.stiffness must be positive")
    if "restitution" in kw and not 0 < kw["restitution"] <= 1:
        raise InvalidInput(f"{table}.restitution must be in (0, 1], got {kw['restitution']:g}")
    for key, allowed in (("friction_limit", FRICTION_LIMITS), ("dashpot_onset", DASHPOT_ONSETS),
                         ("torque_arm", TORQUE_ARMS), ("tangential_history", TANGENTIAL_HISTORIES)):
        if key in merged:
            kw[key] = _choice(merged, table, key, allowed)
    hertz = _bool(merged, table, "hertz", False)
    v_ref = _num(merged, table, "hertz_reference_speed", None, pos=True)
    if hertz and v_ref is None:
        raise InvalidInput(f"{table}.hertz_reference_speed is needed with hertz = true (it sets the time step)")
    try:
        return ContactLaw(hertz=hertz, **kw), v_ref
    except InvalidInput as exc:
        raise InvalidInput(f"{table}.{exc}") from None


@dataclass(frozen=True)
class Scene:
    """A validated scene. `data` is the normalised dict it came from (stored in checkpoints)."""

    data: dict
    dim: int
    seed: int
    gravity: float
    count: int
    diameter: float
    dispersity: float
    density: float
    particle_law: ContactLaw
    wall_law: ContactLaw
    hertz_speed: float | None
    half_angle_deg: float
    width: float | None
    outlet: float
    height: float
    bin_height: float
    extra_walls: tuple
    fill: dict
    run: dict
    measure: dict
    geometry: str = "cone"
    depth: float | None = None
    depth_boundary: str | None = None

    # ---------------------------------------------------------------- geometry
    @property
    def plane_flow(self) -> bool:
        """A wedge (plane flow): 2D discs, or 3D spheres in a slot hopper."""
        return self.geometry == "wedge"

    @property
    def plane_depth(self) -> float | None:
        """The depth the plane-flow areas, volumes and rates are taken over (m): hopper.depth in a 3D wedge, 1 in 2D
        (per metre of depth); None in a cone (hopper.dem.measure's `depth`)."""
        if not self.plane_flow:
            return None
        return self.depth if self.dim == 3 else 1.0

    @property
    def period_y(self) -> float:
        """The period along y (m): hopper.depth for a periodic depth, else 0 (no period)."""
        return self.depth if self.depth_boundary == "periodic" else 0.0

    @property
    def up(self) -> int:
        """The index of the vertical axis: y (1) in 2D, z (2) in 3D."""
        return self.dim - 1

    def flow_coordinates(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(radial, height) of positions x (n, 3): radial |x| in a wedge, √(x² + y²) in a cone; height above the
        outlet."""
        radial = np.abs(x[:, 0]) if self.plane_flow else np.hypot(x[:, 0], x[:, 1])
        return radial, x[:, self.up]

    @property
    def theta(self) -> float:
        return math.radians(self.half_angle_deg)

    @property
    def name(self) -> str:
        """scene.name, or "scene" when the scene has none."""
        return self.data["scene"].get("name", "scene")

    @property
    def flat(self) -> bool:
        """A flat-bottomed bin (half_angle = 90°) instead of a converging hopper."""
        return self.width is not None

    @property
    def top_radius(self) -> float:
        """Wall radius (a cone) or half-width (a wedge) at the top of the converging section (the bin's)."""
        if self.flat:
            return 0.5 * self.width
        return 0.5 * self.outlet + self.height * math.tan(self.theta)

    def section(self) -> tuple[float, float, float]:
        """The section the flow pattern is measured in: wall radius r_w(h) = r_base + h tan_t for 0 < h < h_ref.
        The converging section of a hopper; for a flat-bottomed bin the height (width − outlet)/2 above the floor,
        where a stagnant zone bounded at 45° would sit."""
        if self.flat:
            return self.top_radius, 0.0, 0.5 * (self.width - self.outlet)
        return 0.5 * self.outlet, math.tan(self.theta), self.height

    @property
    def wall_top(self) -> float:
        return self.height + self.bin_height

    @property
    def d_max(self) -> float:
        return self.diameter * (1.0 + self.dispersity)

    def profile(self) -> tuple[np.ndarray, np.ndarray]:
        """Wall radius (or half-width) against height: (heights, radii), piecewise linear."""
        r0 = 0.5 * self.outlet
        if self.flat:
            return np.array([0.0, self.wall_top]), np.array([self.top_radius, self.top_radius])
        h = [0.0, self.height] + ([self.wall_top] if self.bin_height > 0 else [])
        r = [r0, self.top_radius] + ([self.top_radius] if self.bin_height > 0 else [])
        return np.array(h), np.array(r)

    def wall_radius(self, height: np.ndarray | float) -> np.ndarray:
        h, r = self.profile()
        return np.interp(height, h, r)

    def walls(self) -> list[Wall]:
        """The hopper walls (a wedge's in the flow plane: segments in 2D, extruded along y in 3D; then the two end
        walls of a walled depth), then the plug across the outlet (index `plug_index`), then the extra [[walls]]."""
        r0, rt, H, top = 0.5 * self.outlet, self.top_radius, self.height, self.wall_top
        out: list[Wall] = []
        up = [0.0, 0.0, 0.0]
        up[self.up] = 1.0
        kind = ("segment" if self.dim == 2 else "extruded") if self.plane_flow else "revolved"
        if self.flat:
            sides = ((-1, "left"), (1, "right")) if self.plane_flow else ((1, ""),)
            for s, side in sides:
                tag = f"_{side}" if side else ""
                out.append(Wall(kind, (s * r0, 0.0), (s * rt, 0.0), f"hopper.floor{tag}"))
                out.append(Wall(kind, (s * rt, 0.0), (s * rt, top), f"hopper.bin{tag}"))
        elif self.plane_flow:
            for s, side in ((-1, "left"), (1, "right")):
                out.append(Wall(kind, (s * r0, 0.0), (s * rt, H), f"hopper.{side}"))
                if self.bin_height > 0:
                    out.append(Wall(kind, (s * rt, H), (s * rt, top), f"hopper.bin_{side}"))
        else:
            out.append(Wall(kind, (r0, 0.0), (rt, H), "hopper.cone"))
            if self.bin_height > 0:
                out.append(Wall(kind, (rt, H), (rt, top), "hopper.bin"))
        if self.depth_boundary == "walls":
            half = 0.5 * self.depth
            out.append(Wall("plane", (0.0, -half, 0.0), (0.0, 1.0, 0.0), "hopper.front"))
            out.append(Wall("plane", (0.0, half, 0.0), (0.0, -1.0, 0.0), "hopper.back"))
        out.append(Wall("plane", (0.0, 0.0, 0.0), tuple(up), "plug", removable=True))
        return out + list(self.extra_walls)

    @property
    def plug_index(self) -> int:
        return [w.removable for w in self.walls()].index(True)

    # ---------------------------------------------------------------- particles and time step
    @property
    def d_min(self) -> float:
        return self.diameter * (1.0 - self.dispersity)

    def radii(self) -> np.ndarray:
        rng = np.random.default_rng(self.seed)
        u = rng.uniform(-1.0, 1.0, self.count) if self.dispersity > 0 else np.zeros(self.count)
        return 0.5 * self.diameter * (1.0 + self.dispersity * u)

    def smallest_mass(self) -> float:
        """Mass of the smallest particle (kg, or kg/m in 2D); InvalidInput if it, or its moment of inertia, is not
        a usable floating-point number (diameter or density at the edge of the number range)."""
        r_min = 0.5 * self.d_min
        m = float(particle_mass(self.dim, np.array([r_min]), self.density)[0])
        inertia = INERTIA_FACTOR[self.dim] * m * r_min * r_min
        if not (m > 0 and math.isfinite(m) and inertia > 0 and math.isfinite(1.0 / inertia)):
            raise InvalidInput(f"particles.diameter = {self.diameter:g} m with particles.density = {self.density:g} "
                               f"kg/m³ gives a particle mass of {m:g} kg that cannot be computed with")
        return m

    def collision_time(self) -> dict:
        """Binary collision time t_c (eq. 13.2) of the fastest contact, and the stability limit 2/ω_max [D].

        The fastest contact is the smallest pair (particle–particle: reduced mass m_min/2; particle–wall:
        m_min). For Hertz the stiffness is the effective linear one at the overlap reached by a head-on impact
        at hertz_reference_speed [D: ½ m* v² = (2/5) K √R* δ^(5/2); K_eff = K √(R* δ)]."""
        r_min = 0.5 * self.d_min
        m_min = self.smallest_mass()
        alpha = INERTIA_FACTOR[self.dim]
        t_c, omega = math.inf, 0.0
        inertia = alpha * m_min * r_min * r_min
        # R*² (1/I_i + 1/I_j) for the rolling spring (contact.angular_frequencies); a wall is immovable. The wall
        # arm R* = 2ρR/(2ρ − R) exceeds R on a concave revolved wall of radius ρ > R (walls.wall_reff)
        rhos = [max(min(w.a[0], w.b[0]), r_min) for w in self.walls()
                if w.kind == "revolved" and max(w.a[0], w.b[0]) > r_min]
        r_wall = 2 * min(rhos) * r_min / (2 * min(rhos) - r_min) if rhos else r_min
        for table, law, meff, reff, arm2 in (
                ("contact", self.particle_law, 0.5 * m_min, 0.5 * r_min, (0.5 * r_min) ** 2 * 2.0 / inertia),
                ("wall_contact", self.wall_law, m_min, r_min, r_wall**2 / inertia)):
            k, c = law.stiffness, law.dashpot(meff)
            if law.hertz:
                delta = (1.25 * meff * self.hertz_speed**2 / (k * math.sqrt(reff))) ** 0.4
                k, c = k * math.sqrt(reff * delta), c * math.sqrt(reff * delta)
            if not (math.isfinite(meff * k) and meff * k > 0 and math.isfinite(c * c)):
                raise InvalidInput(f"{table}.stiffness = {law.stiffness:g} with particles of mass {m_min:g} kg is "
                                   "outside the range the time step can be computed for")
            if 4 * meff * k <= c * c:
                raise InvalidInput(f"{table}: the dashpot is over-critical (no rebound); lower damping_rate")
            wn, wt = angular_frequencies(law, meff, alpha, k, arm2)
            # eq. 13.2 is written for two equal particles, m_p = 2 m*
            t_c = min(t_c, collision_time_eq13_2(2.0 * meff, k, c))
            omega = max(omega, wn, wt)
        return {"t_c": t_c, "dt_stable": 2.0 / omega}

    def _dt_source(self) -> str:
        """Which keys set the time step (for messages)."""
        if self.run["dt"] is not None:
            return "run.dt"
        return ("t_c/run.steps_per_collision, t_c from contact.stiffness (wall_contact.stiffness), "
                "particles.diameter and particles.density")

    def time_step(self) -> float:
        tc = self.collision_time()
        dt = self.run["dt"]
        if dt is None:
            dt = tc["t_c"] / self.run["steps_per_collision"]
        key = "run.dt" if self.run["dt"] is not None else "run.steps_per_collision"
        if dt >= tc["dt_stable"]:
            raise InvalidInput(f"{key}: dt = {dt:.3g} s is above the stability limit 2/ω = {tc['dt_stable']:.3g} s "
                               f"(t_c = {tc['t_c']:.3g} s); use dt ≤ t_c/20")
        if not dt > 0:
            raise InvalidInput(f"{key}: the time step dt = {dt:g} s underflows ({self._dt_source()})")
        return dt

    # ---------------------------------------------------------------- how long a run may take
    def settle_time_limit(self) -> float:
        """Longest settle phase (s): fill.settle_time_max, or SETTLE_FREE_FALL_TIMES free-fall times."""
        f = self.fill
        return f["settle_time_max"] if f["settle_time_max"] is not None else (
            SETTLE_FREE_FALL_TIMES * self.free_fall_time())

    def step_limits(self) -> tuple[float, float]:
        """Upper bounds on the steps of the settle and the discharge phase, as floats (a scene that is refused may
        ask for more steps than any integer type holds)."""
        dt = self.time_step()
        f, r = self.fill, self.run
        settle = float(f["settle_steps"]) if f["settle_steps"] is not None else _ceil(self.settle_time_limit() / dt)
        discharge = (float(r["discharge_steps"]) if r["discharge_steps"] is not None
                     else _ceil(r["discharge_time"] / dt))
        return settle, discharge

    def check_work(self) -> None:
        """Refuse a run that may take more than MAX_PARTICLE_STEPS particle-steps, or whose discharge would be
        sampled fewer than MIN_DISCHARGE_CHUNKS times; the message names the keys behind the numbers."""
        settle, discharge = self.step_limits()
        dt = self.time_step()
        work = self.count * (settle + discharge)
        if not work <= MAX_PARTICLE_STEPS:
            if self.fill["settle_steps"] is not None:
                settle_src = "fill.settle_steps"
            elif self.fill["settle_time_max"] is not None:
                settle_src = "fill.settle_time_max"
            else:
                settle_src = (f"fill.settle_time_max, by default {SETTLE_FREE_FALL_TIMES:g} free-fall times from "
                              "fill.top under scene.gravity")
            dis_src = "run.discharge_steps" if self.run["discharge_steps"] is not None else "run.discharge_time"
            raise InvalidInput(
                f"the run may take up to {work:.3g} particle-steps (particles.count = {self.count} × "
                f"({settle:.3g} settle steps, from {settle_src}, + {discharge:.3g} discharge steps, from {dis_src}) "
                f"at dt = {dt:.3g} s, from {self._dt_source()}), more than the limit {MAX_PARTICLE_STEPS:.0e} "
                "(hours of computing); use fewer particles, a shorter run or a larger time step")
        chunks = discharge / self.run["chunk_steps"]
        if chunks < MIN_DISCHARGE_CHUNKS:
            raise InvalidInput(
                f"run.chunk_steps = {self.run['chunk_steps']}: the discharge ({discharge:.0f} steps) would be sampled "
                f"only {chunks:.3g} times; the rate needs at least {MIN_DISCHARGE_CHUNKS}, so use run.chunk_steps ≤ "
                f"{int(discharge // MIN_DISCHARGE_CHUNKS)}")

    # ---------------------------------------------------------------- how much memory a run needs
    def memory_estimate(self) -> dict[str, float]:
        """Peak memory of a run (bytes, an upper estimate), by what sets it: "particles" (particle_bytes: the
        particle arrays, wall-contact history, neighbour lists and snapshots, ∝ particles.count), "grid" (the cell
        lists, ∝ the volume of the hopper in particle sizes) and "fields" (the field accumulators, ∝
        1/measure.cell^2)."""
        n = float(self.count)
        r_max = 0.5 * self.d_max
        per_particle = particle_bytes(n, self.dim, self.d_max + self.run["skin"], self.d_min, len(self.walls()),
                                      row_width(self.particle_law.rolling_friction > 0),
                                      row_width(self.wall_law.rolling_friction > 0))
        fill_batch = FILL_BATCH * 6 * 8
        width = 2.0 * (self.top_radius + 2 * self.d_max)
        height = self.wall_top + 3 * self.d_max - self.run["remove_below"]
        cell = 2 * r_max + self.run["skin"]
        depth = self.depth if self.depth is not None else width  # the extent along y in 3D
        cells = (max(1.0, width / cell) * (max(1.0, depth / cell) if self.dim == 3 else 1.0)
                 * max(1.0, height / cell))
        fill_cells = (max(1.0, width / (2 * r_max)) * (max(1.0, depth / (2 * r_max)) if self.dim == 3 else 1.0)
                      * max(1.0, self.wall_top / (2 * r_max)))
        c = self.measure["cell"]
        field_size = measure.layout_size(max(1.0, _ceil(self.top_radius / c)), max(1.0, _ceil(self.wall_top / c)))
        w0, w1 = self.measure["window"]
        epochs = math.ceil((w1 - w0) / measure.EPOCH) + 1
        return {"particles": n * per_particle + fill_batch,
                "grid": 16.0 * cells + 8.0 * fill_cells,
                "fields": 8.0 * field_size * (epochs + 4) if self.measure["fields"] else 0.0}

    def check_memory(self) -> None:
        """Refuse a run that needs more than RAM_FRACTION of the machine's physical memory (check_fits_memory)."""
        need = self.memory_estimate()
        part = max(need, key=need.get)
        why = {"particles": f"particles.count = {self.count}",
               "grid": (f"cell lists for a hopper {max(self.wall_top, 2 * self.top_radius) / self.d_max:.3g} particle "
                        "diameters across (hopper.height, hopper.bin_height, hopper.width, hopper.depth, "
                        "particles.diameter, run.remove_below, run.skin)"),
               "fields": f"measure.cell = {self.measure['cell']:g} m"}[part]
        check_fits_memory(sum(need.values()), why)

    # ---------------------------------------------------------------- is the scene physical
    def check_speed(self) -> None:
        """Refuse particles that would move more than MAX_STEP_FRACTION of the smallest radius in one step: the
        fastest speed in the pour is that of a particle from the top of the fill reaching the plug,
        v = √(v_fill² + 2 g top) [energy]."""
        radius, bottom, top = self.fill_region()
        v0, g, dt = self.fill["velocity"], self.gravity, self.time_step()
        v = math.sqrt(v0 * v0 + 2.0 * g * top)
        limit = MAX_STEP_FRACTION * 0.5 * self.d_min
        if v * dt <= limit:
            return
        if v0 * v0 >= 2.0 * g * top:
            cause = f"fill.velocity = {v0:g} m/s"
            fix = f"keep |fill.velocity| below {max(limit / dt - math.sqrt(2 * g * top), 0.0):.3g} m/s"
        else:
            cause = f"scene.gravity = {g:g} m/s² (a fall from fill.top = {top:g} m)"
            fix = "lower scene.gravity or the fill"
        raise InvalidInput(f"{cause}: particles would reach {v:.3g} m/s and move {v * dt:.3g} m in one step of "
                           f"{dt:.3g} s, more than {MAX_STEP_FRACTION:g} of the smallest radius ({limit:.3g} m), and "
                           f"pass through the contacts; {fix}, or lower the time step ({self._dt_source()})")

    def static_overlap(self) -> dict[str, float]:
        """Estimated overlap of the contacts that carry the fill's weight, over the smallest diameter, per law [D].

        Vertical stress at the bottom of the bin p = g Σm / A (A = the widest cross-section, π r_top² in a cone,
        2 r_top L in a 3D wedge of depth L, 2 r_top per metre of depth in 2D; the weight of the fill spread over it, as with no wall friction), one contact per particle
        cross-section, F = p d^(dim−1); linear δ = F/K, Hertz δ = (F / (K √R*))^(2/3). An order-of-magnitude
        estimate: the largest overlaps of a settled fill are 3-20 times this one (force chains)."""
        mass = float(np.sum(particle_mass(self.dim, self.radii(), self.density)))
        area = measure.section_area(self.top_radius, self.plane_depth)
        force = self.gravity * mass / area * self.diameter ** (self.dim - 1)
        out = {}
        for table, law, reff in (("contact", self.particle_law, 0.25 * self.diameter),
                                 ("wall_contact", self.wall_law, 0.5 * self.diameter)):
            k = law.stiffness
            delta = (force / (k * math.sqrt(reff))) ** (2.0 / 3.0) if law.hertz else force / k
            out[table] = delta / self.d_min
        return out

    def check_static_overlap(self) -> None:
        for table, ratio in self.static_overlap().items():
            if not ratio < MAX_STATIC_OVERLAP:
                law = self.particle_law if table == "contact" else self.wall_law
                unit = "N/m² (hertz = true: F = K √(R* δ) δ)" if law.hertz else "N/m"
                raise InvalidInput(
                    f"{table}.stiffness = {law.stiffness:g} {unit} is too soft for this fill: its weight would press "
                    f"the contacts together by about {ratio:.3g} of the smallest diameter, more than "
                    f"{MAX_STATIC_OVERLAP:g}; stiffen it")

    # ---------------------------------------------------------------- fill
    def fill_region(self) -> tuple[float, float, float]:
        """(radius, bottom, top) of the pour region; `top` computed from the solid fraction if not given."""
        f = self.fill
        radius = f["radius"] if f["radius"] is not None else self.top_radius - self.d_max
        bottom = f["bottom"] if f["bottom"] is not None else self.d_max
        if f["top"] is not None:
            top = f["top"]
        else:
            need = self.count * float(np.mean(_volume(self.dim, self.radii()))) / f["solid_fraction"]
            hs = np.linspace(bottom, self.wall_top, 4001)
            width = np.minimum(self.wall_radius(hs) - 0.5 * self.d_max, radius)
            area = measure.section_area(width, self.plane_depth)
            vol = np.concatenate([[0.0], np.cumsum(0.5 * (area[1:] + area[:-1]) * np.diff(hs))])
            if not vol[-1] >= need:
                raise InvalidInput(
                    f"hopper.bin_height: the walls (top at {self.wall_top:g} m) cannot hold {self.count} particles "
                    f"poured at fill.solid_fraction = {f['solid_fraction']:g}; raise hopper.bin_height or "
                    "fill.solid_fraction")
            top = float(np.interp(need, vol, hs))
        if radius <= 0:
            raise InvalidInput("fill.radius must be positive")
        if not bottom < top:
            raise InvalidInput(f"fill.top ({top:g}) must be above fill.bottom ({bottom:g})")
        if top > self.wall_top:
            raise InvalidInput(f"fill.top = {top:g} m is above the top of the walls ({self.wall_top:g} m)")
        if radius + 0.5 * self.d_max > self.top_radius + 1e-12:
            raise InvalidInput(f"fill.radius = {radius:g} m: particles would overlap the walls "
                               f"(wall radius {self.top_radius:g} m)")
        if bottom < 0.5 * self.d_max:
            raise InvalidInput(f"fill.bottom = {bottom:g} m: particles would overlap the plug (outlet plane)")
        return radius, bottom, top

    def free_fall_time(self) -> float:
        radius, bottom, top = self.fill_region()
        v0 = abs(self.fill["velocity"])
        g = self.gravity
        return (-v0 + math.sqrt(v0 * v0 + 2 * g * top)) / g

    def system_args(self) -> dict:
        """Everything System.create needs besides the particles' positions and velocities."""
        radius, bottom, top = self.fill_region()
        up = self.up
        gravity = np.zeros(3)
        gravity[up] = -self.gravity
        lo = np.full(3, -self.top_radius - 2 * self.d_max)
        hi = np.full(3, self.top_radius + 2 * self.d_max)
        lo[up] = self.run["remove_below"] - self.d_max
        hi[up] = self.wall_top + 2 * self.d_max
        if self.depth is not None:  # a periodic box spans one period
            lo[1], hi[1] = -0.5 * self.depth, 0.5 * self.depth
        reinsert_box = None
        if self.run["reinsert"]:
            # put leaving particles back in the top tenth of the pour region, inside the walls there (the wall
            # radius grows with height, so the bottom of the band is its narrowest place)
            low = top - 0.1 * (top - bottom)
            reinsert_box = (min(radius, float(self.wall_radius(low)) - 0.5 * self.d_max), low, top)
            if self.depth is not None:
                reinsert_box += (self.depth,)
        insert_velocity = np.zeros(3)
        insert_velocity[up] = self.fill["velocity"]
        return dict(dim=self.dim, radii=self.radii(), density=self.density, walls=self.walls(),
                    particle_law=self.particle_law, wall_law=self.wall_law, dt=self.time_step(), gravity=gravity,
                    box_lo=lo, box_hi=hi, skin=self.run["skin"], outlet_level=0.0,
                    remove_level=self.run["remove_below"], seed=self.seed, reinsert_box=reinsert_box,
                    insert_velocity=tuple(insert_velocity), insert_every=self.run["chunk_steps"],
                    half_step=self.run["dashpot_velocity"] == "half_step", period_y=self.period_y)

    def build(self, refresh: bool = True) -> System:
        """Particles poured at random (no overlap) into the fill region, at rest or with fill.velocity (with
        `refresh` False: the arrays only, no neighbour lists or forces)."""
        args = self.system_args()
        radius, bottom, top = self.fill_region()
        rng = np.random.default_rng(self.seed + 1)
        pos = random_fill(self.dim, args["radii"], radius, bottom, top, pack(args["walls"]), self.profile(), rng,
                          key="fill", depth=self.depth or 0.0, periodic=self.period_y > 0)
        vel = np.zeros((self.count, 3))
        vel[:, self.up] = self.fill["velocity"]
        return System.create(positions=pos, velocities=vel, refresh=refresh, **args)

    def to_dict(self) -> dict:
        return copy.deepcopy(self.data)

    def fingerprint(self) -> str:
        return json.dumps(self.data, sort_keys=True)


def _ceil(x: float) -> float:
    return float(math.ceil(x)) if math.isfinite(x) else x


def physical_memory() -> int | None:
    """The machine's physical memory in bytes (os.sysconf), or None where the system does not say."""
    try:
        return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (AttributeError, ValueError, OSError):
        return None


def check_fits_memory(need: float, why: str) -> None:
    """Refuse work that needs `need` bytes, more than RAM_FRACTION of the machine's physical memory (os.sysconf):
    InvalidInput, `why` naming the input that sets the size. Nothing is refused where the system does not say."""
    ram = physical_memory()
    if ram is None or need <= RAM_FRACTION * ram:
        return
    raise InvalidInput(f"{why}: the run would need about {need / 2**30:.3g} GiB of memory, more than "
                       f"{RAM_FRACTION:.0%} of this machine's {ram / 2**30:.3g} GiB")


def particle_bytes(n: float, dim: int, reach: float, d_min: float, walls: int, pair_width: int, wall_width: int,
                   index_bytes: int = 4) -> float:
    """Peak bytes per particle of a DEM cell of n particles (an upper estimate): 8 (n, 3) and 4 (n,) float arrays,
    2 int8 and 2 int64 arrays, the rows of `walls` wall contacts, ~300 B of temporaries and snapshot text; and the
    neighbour list, at most (reach/r_min)^dim partners within reach = d_max + skin (solid fraction 1), each
    half-list pair an index (index_bytes) and a row number, twice during a rebuild, and at most every pair and wall
    contact a history row of pair_width or wall_width floats (POOL_GROWTH more while a pool grows)."""
    partners = min(n, (reach / (0.5 * d_min)) ** dim)
    return (8 * 24 + 4 * 8 + 2 + 2 * 8 + walls * (4 + (1 + POOL_GROWTH) * (4 + wall_width * 8)) + 300
            + (2 * (index_bytes + 4) + (1 + POOL_GROWTH) * (4 + pair_width * 8)) * 0.5 * partners)

def _volume(dim: int, r: np.ndarray) -> np.ndarray:
    return 4.0 / 3.0 * np.pi * r**3 if dim == 3 else np.pi * r**2


def _coords(name: str, value, n: int) -> tuple[float, ...]:
    """A list of n numbers (a point or a vector), or InvalidInput naming it."""
    if not isinstance(value, (list, tuple)) or len(value) != n:
        raise InvalidInput(f"{name} must be a list of {n} numbers, got {value!r}")
    return tuple(_number(f"{name}[{k}]", c) for k, c in enumerate(value))


def _extra_wall(w: dict, k: int, dim: int) -> Wall:
    name = f"walls[{k}]"
    if not isinstance(w, dict):
        raise InvalidInput(f"{name} must be a table")
    unknown = set(w) - _WALL_KEYS
    if unknown:
        raise InvalidInput(f"unknown key {name}.{sorted(unknown)[0]}")
    _text(w, name, "name")
    kind = w.get("type")
    if kind == "plane":
        keys, n = ("point", "normal"), 3
    elif kind in ("segment", "extruded", "revolved"):
        if (kind == "segment") != (dim == 2):
            raise InvalidInput(f"{name}.type = {kind!r} does not fit scene.dimension = {dim}")
        keys, n = ("a", "b"), 2
    else:
        raise InvalidInput(f"{name}.type must be plane, segment, extruded or revolved, got {kind!r}")
    for key in keys:
        if key not in w:
            raise InvalidInput(f"missing key {name}.{key} (a {kind} needs {' and '.join(keys)})")
    a, b = (_coords(f"{name}.{key}", w[key], n) for key in keys)
    return Wall(kind, a, b, w.get("name", name))


def _blocks_outlet(wall: Wall, r0: float, d_min: float) -> bool:
    """True if the wall leaves no gap of one particle diameter open across the outlet (sampled along x)."""
    row = wall.packed()
    xs = np.linspace(-r0, r0, 201)
    best = run = 0
    for s in xs:
        run = run + 1 if wall_distance(row, s, 0.0, 0.0)[0] > 0.5 * d_min else 0
        best = max(best, run)
    return best * (xs[1] - xs[0]) < d_min


def _geometry(ho: dict, dim: int, d_max: float) -> tuple[str, float | None, str | None]:
    """(geometry, depth, depth_boundary) of the [hopper] table: a 3D wedge needs hopper.depth (and may say
    hopper.depth_boundary); the other geometries take neither."""
    geometry = _choice(ho, "hopper", "geometry", GEOMETRIES, "cone" if dim == 3 else "wedge")
    if dim == 2 and geometry != "wedge":
        raise InvalidInput(f"hopper.geometry = {geometry!r}: discs (scene.dimension = 2) flow in a plane, the "
                           "geometry is \"wedge\"")
    if dim == 2 or geometry == "cone":
        for key in ("depth", "depth_boundary"):
            if key in ho:
                raise InvalidInput(f"hopper.{key} is only for a 3D wedge (scene.dimension = 3, hopper.geometry = "
                                   f"\"wedge\"){'; 2D is per metre of depth' if dim == 2 else ''}")
        return geometry, None, None
    if "depth" not in ho:
        raise InvalidInput("missing key hopper.depth (a 3D wedge's length along the slot, m)")
    depth = _num(ho, "hopper", "depth", pos=True)
    boundary = _choice(ho, "hopper", "depth_boundary", DEPTH_BOUNDARIES, "periodic")
    if boundary == "walls" and depth <= d_max:
        raise InvalidInput(f"hopper.depth = {depth:g} m must be longer than the largest particle ({d_max:g} m) "
                           "between its end walls")
    return geometry, depth, boundary


def scene_from_dict(data: dict) -> Scene:
    """Validate a scene dict (as parsed from TOML) and return a Scene; InvalidInput names the bad key."""
    if not isinstance(data, dict):
        raise InvalidInput("a scene must be a table")
    allowed = set(_KEYS) | {"walls"}
    unknown = set(data) - allowed
    if unknown:
        raise InvalidInput(f"unknown table [{sorted(unknown)[0]}] (allowed: {', '.join(sorted(allowed))})")
    sc = _table(data, "scene")
    _text(sc, "scene", "name")
    dim = sc["dimension"]
    if isinstance(dim, bool) or not isinstance(dim, int) or dim not in (2, 3):
        raise InvalidInput(f"scene.dimension must be the integer 2 (discs, wedge) or 3 (spheres, cone), got {dim!r}")
    seed = _int(sc, "scene", "seed", 0, minimum=0)
    gravity = _num(sc, "scene", "gravity", STANDARD_GRAVITY, pos=True)
    pa = _table(data, "particles")
    count = _int(pa, "particles", "count")
    diameter = _num(pa, "particles", "diameter", pos=True)
    dispersity = _num(pa, "particles", "dispersity", 0.0, nonneg=True)
    if dispersity >= 1:
        raise InvalidInput(f"particles.dispersity must be below 1, got {dispersity:g}")
    density = _num(pa, "particles", "density", pos=True)
    law, wall_law, hertz_speed = contact_laws(data)
    ho = _table(data, "hopper")
    outlet = _num(ho, "hopper", "outlet", pos=True)
    bin_height = _num(ho, "hopper", "bin_height", 0.0, nonneg=True)
    d_max = diameter * (1 + dispersity)
    half = _num(ho, "hopper", "half_angle")
    if half == 90.0:
        if "height" in ho:
            raise InvalidInput("hopper.height: a flat-bottomed bin (half_angle = 90) has no converging section")
        if "width" not in ho:
            raise InvalidInput("missing key hopper.width (needed with half_angle = 90)")
        width = _num(ho, "hopper", "width", pos=True)
        if width <= outlet:
            raise InvalidInput(f"hopper.width = {width:g} m must exceed hopper.outlet = {outlet:g} m")
        if bin_height <= 0:
            raise InvalidInput("hopper.bin_height must be positive for a flat-bottomed bin")
        height = 0.0
    else:
        if not 0.0 < half < 90.0:
            raise InvalidInput(f"hopper.half_angle = {half:g}° is outside its range (0°, 90°), or 90 for a "
                               "flat-bottomed bin")
        if "width" in ho:
            raise InvalidInput("hopper.width is only for flat-bottomed bins (half_angle = 90)")
        if "height" not in ho:
            raise InvalidInput("missing key hopper.height")
        height = _num(ho, "hopper", "height", pos=True)
        width = None
    if outlet <= d_max:
        raise InvalidInput(f"hopper.outlet = {outlet:g} m must be wider than the largest particle ({d_max:g} m)")
    geometry, depth, depth_boundary = _geometry(ho, dim, d_max)
    walls_in = data.get("walls", [])
    if not isinstance(walls_in, list):
        raise InvalidInput("[[walls]] must be an array of tables")
    most = min(MAX_EXTRA_WALLS, MAX_WALLS - 7) if depth_boundary == "walls" else MAX_EXTRA_WALLS
    if len(walls_in) > most:
        raise InvalidInput(f"[[walls]]: at most {most} extra walls, got {len(walls_in)}")
    extra = tuple(_extra_wall(w, k, dim) for k, w in enumerate(walls_in))
    for k, w in enumerate(extra):
        if _blocks_outlet(w, 0.5 * outlet, diameter * (1 - dispersity)):
            raise InvalidInput(f"walls[{k}] closes the outlet (less than one particle diameter stays open)")
    fi = _table(data, "fill")
    fill = {
        "bottom": _num(fi, "fill", "bottom", None),
        "top": _num(fi, "fill", "top", None),
        "radius": _num(fi, "fill", "radius", None, pos=True),
        "velocity": _num(fi, "fill", "velocity", 0.0),
        "solid_fraction": _num(fi, "fill", "solid_fraction", 0.2 if dim == 3 else 0.3, pos=True),
        "settle_steps": _int(fi, "fill", "settle_steps", None, minimum=0),
        "ke_threshold": _num(fi, "fill", "ke_threshold", 1e-4, pos=True),
        "settle_time_max": _num(fi, "fill", "settle_time_max", None, pos=True),
    }
    if fill["solid_fraction"] >= 0.5:
        raise InvalidInput("fill.solid_fraction must be below 0.5 (random placement cannot pack denser)")
    ru = _table(data, "run")
    run = {
        "dt": _num(ru, "run", "dt", None, pos=True),
        "steps_per_collision": _num(ru, "run", "steps_per_collision", 20.0, pos=True),
        "skin": _num(ru, "run", "skin", 0.2 * d_max, pos=True),
        "discharge_time": _num(ru, "run", "discharge_time", None, pos=True),
        "discharge_steps": _int(ru, "run", "discharge_steps", None),
        "reinsert": _bool(ru, "run", "reinsert", False),
        "remove_below": _num(ru, "run", "remove_below", -d_max),
        "chunk_steps": _int(ru, "run", "chunk_steps", 200),
        "dashpot_velocity": _choice(ru, "run", "dashpot_velocity", DASHPOT_VELOCITIES, "predicted"),
        "stop_after_window": _bool(ru, "run", "stop_after_window", False),
    }
    if run["discharge_time"] is None and run["discharge_steps"] is None:
        raise InvalidInput("missing key run.discharge_time (or run.discharge_steps)")
    if run["remove_below"] >= 0:
        raise InvalidInput("run.remove_below must be below the outlet (negative)")
    if run["skin"] > d_max:
        raise InvalidInput(f"run.skin = {run['skin']:g} m must not exceed the largest particle diameter "
                           f"({d_max:g} m): the neighbour lists grow as the skin cubed")
    if depth_boundary == "periodic":
        shortest = MIN_PERIODIC_CELLS * (d_max + run["skin"])
        if depth < shortest:
            raise InvalidInput(
                f"hopper.depth = {depth:g} m is too short for a periodic depth: the cell list needs at least "
                f"{MIN_PERIODIC_CELLS} cells of d_max + run.skin along it, {shortest:g} m "
                f"({shortest / diameter:.3g} d)")
    me = _table(data, "measure")
    window = me.get("window", [0.1, 0.6])
    top = math.inf if run["reinsert"] else 1.0
    if not isinstance(window, (list, tuple)) or len(window) != 2:
        raise InvalidInput(f"measure.window must be a list [start, end], got {window!r}")
    window = [_number(f"measure.window[{k}]", c) for k, c in enumerate(window)]
    if not 0 <= window[0] < window[1] <= top:
        raise InvalidInput(f"measure.window must be [start, end], fractions of the initial contents with "
                           f"0 ≤ start < end ≤ 1 (above 1 only with run.reinsert), got {window!r}")
    meas = {
        "window": [float(window[0]), float(window[1])],
        "fields": _bool(me, "measure", "fields", True),
        "cell": _num(me, "measure", "cell", 2.0 * diameter, pos=True),
        "mass_flow_threshold": _num(me, "measure", "mass_flow_threshold", measure.MASS_FLOW_INDEX_THRESHOLD,
                                    pos=True),
        "band": _num(me, "measure", "band", 2.0 * diameter, pos=True),
        "blocks": _int(me, "measure", "blocks", 8, minimum=2),
    }
    scene = Scene(copy.deepcopy(data), dim, seed, gravity, count, diameter, dispersity, density, law, wall_law,
                  hertz_speed, half, width, outlet, height, bin_height, extra, fill, run, meas, geometry, depth,
                  depth_boundary)
    scene.smallest_mass()  # a usable particle mass
    scene.check_memory()  # before anything of the size of the run is allocated
    scene.fill_region()  # validates the fill against the walls
    scene.time_step()  # validates dt
    scene.check_work()
    scene.check_speed()
    scene.check_static_overlap()
    return scene


def load_scene(path: str) -> Scene:
    """Read and validate a scene TOML file (UTF-8 text)."""
    try:
        with open(path, "rb") as fh:
            data = tomllib.load(fh)
    except FileNotFoundError:
        raise InvalidInput(f"scene file {path!r} not found") from None
    except OSError as exc:
        raise InvalidInput(f"scene file {path!r} cannot be read: {exc.strerror or exc}") from None
    except UnicodeDecodeError:
        raise InvalidInput(f"scene file {path!r} is not UTF-8 text (TOML files are UTF-8)") from None
    except tomllib.TOMLDecodeError as exc:
        raise InvalidInput(f"scene file {path!r} is not valid TOML: {exc}") from None
    return scene_from_dict(data)
