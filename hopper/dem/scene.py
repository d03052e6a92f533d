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
                steady window has passed, as `hopper crosscheck` does], max_particle_steps [MAX_PARTICLE_STEPS:
                the most particle-steps the run may take at its step limits (hopper.dem.budget)]
[measure]       window [[0.1, 0.6]]: fractions of the initial mass discharged, in [0, 1] (above 1 only with
                run.reinsert), fields [true], cell [2 d], mass_flow_threshold [0.3: Johanson's mass-flow index], band [2 d], blocks [8]

Every user error raises InvalidInput naming the key (e.g. "particles.diameter = 0 m is outside its physical range
[1e-09 m, 10000 m]": the lengths, the particle density and gravity are held to the physical ranges of
hopper.validation, as in a design scene and the API). Numbers must be TOML numbers (not strings or booleans); each
table is read by hopper.dem.scene_schema. Before anything is allocated
a scene is checked against the machine: the memory it needs and the work it may take (hopper.dem.budget), the
distance a particle may move in one step (MAX_STEP_FRACTION of the smallest radius) and the static overlap its
weight presses into the contacts (MAX_STATIC_OVERLAP of the smallest diameter); the message says which limit and
which keys. This module holds the Scene: its geometry and walls, particles and time step, fill and System.
"""
from __future__ import annotations

import copy
import json
import math
from dataclasses import dataclass

import numpy as np

from hopper.dem import measure
from hopper.dem.budget import check_memory, check_work
from hopper.dem.contact import ContactLaw, angular_frequencies, collision_time_eq13_2, damping_rates, stable_step
from hopper.dem.fill import random_fill
from hopper.dem.scene_schema import read_scene
from hopper.dem.system import INERTIA_FACTOR, System, particle_mass
from hopper.dem.walls import Wall, pack
from hopper.errors import InvalidInput
from hopper.schema import read_toml

# Resource and sanity limits (conventions of this package, not literature values):
#: a particle may move at most this fraction of the smallest radius in one step (faster ones pass through contacts)
MAX_STEP_FRACTION = 0.1
#: the estimated static overlap under the fill's weight must stay below this fraction of the smallest diameter
MAX_STATIC_OVERLAP = 0.01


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
        """Binary collision time t_c (eq. 13.2) of the fastest contact, and the stability limit [D]: the smallest
        contact.stable_step over the normal and the tangential (with rolling) motion of both contact laws, 2/ω
        undamped, shortened by each dashpot; `dt_limit_by` names the motion that sets it.

        The fastest contact is the smallest pair (particle–particle: reduced mass m_min/2; particle–wall:
        m_min). For Hertz the stiffness is the effective linear one at the overlap reached by a head-on impact
        at hertz_reference_speed [D: ½ m* v² = (2/5) K √R* δ^(5/2); K_eff = K √(R* δ)]."""
        r_min = 0.5 * self.d_min
        m_min = self.smallest_mass()
        alpha = INERTIA_FACTOR[self.dim]
        t_c, stable, limit_by = math.inf, math.inf, ""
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
            gn, gt = damping_rates(law, meff, alpha, c, arm2)
            if not math.isfinite(gt):
                raise InvalidInput(f"{table}: the tangential or rolling dashpot (tangential_damping_ratio = "
                                   f"{law.tangential_damping_ratio:g}, rolling_damping_ratio = "
                                   f"{law.rolling_damping_ratio:g}) is outside the range a time step can be found for")
            # eq. 13.2 is written for two equal particles, m_p = 2 m*
            t_c = min(t_c, collision_time_eq13_2(2.0 * meff, k, c))
            for motion, omega, gamma in (("normal spring and dashpot", wn, gn),
                                         ("tangential and rolling springs and dashpots (tangential_damping_ratio, "
                                          "rolling_damping_ratio)", wt, gt)):
                step = stable_step(omega, gamma) if omega > 0 else math.inf
                if step < stable:
                    stable, limit_by = step, f"{table}'s {motion}"
        return {"t_c": t_c, "dt_stable": stable, "dt_limit_by": limit_by}

    def dt_source(self) -> str:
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
            raise InvalidInput(f"{key}: dt = {dt:.3g} s is above the stability limit {tc['dt_stable']:.3g} s set by "
                               f"{tc['dt_limit_by']} (t_c = {tc['t_c']:.3g} s); use a smaller time step")
        if not dt > 0:
            raise InvalidInput(f"{key}: the time step dt = {dt:g} s underflows ({self.dt_source()})")
        return dt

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
                           f"pass through the contacts; {fix}, or lower the time step ({self.dt_source()})")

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


def _volume(dim: int, r: np.ndarray) -> np.ndarray:
    return 4.0 / 3.0 * np.pi * r**3 if dim == 3 else np.pi * r**2


def unchecked_scene(data: dict) -> Scene:
    """The Scene of a dict whose tables read (hopper.dem.scene_schema; InvalidInput names the bad key) without the
    checks of the whole scene that scene_from_dict adds: to estimate what a scene would cost or how far its fill
    would press its contacts before it is made acceptable (hopper.crosscheck.scenes). Not for running."""
    return Scene(copy.deepcopy(data), **read_scene(data))


def scene_from_dict(data: dict) -> Scene:
    """Validate a scene dict (as parsed from TOML) and return a Scene; InvalidInput names the bad key. Each table is
    read by hopper.dem.scene_schema, then the whole scene is checked: its particle mass, memory (before anything of the
    run's size is allocated), fill, time step, work, speed and static overlap."""
    scene = unchecked_scene(data)
    scene.smallest_mass()  # a usable particle mass
    check_memory(scene)  # before anything of the size of the run is allocated
    scene.fill_region()  # validates the fill against the walls
    scene.time_step()  # validates dt
    check_work(scene)
    scene.check_speed()
    scene.check_static_overlap()
    return scene


def load_scene(path: str) -> Scene:
    """Read and validate a scene TOML file (UTF-8 text; hopper.schema.read_toml)."""
    return scene_from_dict(read_toml(path))
