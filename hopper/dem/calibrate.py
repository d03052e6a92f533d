"""Calibration of a DEM material for the radial stress field: its effective angle of internal friction φ (Jenike's
δ), its wall friction angle φ_w and its bulk density in steady flow, measured with the scene's own contact laws
(`hopper dem calibrate SCENE.toml`; docs/reference.md §13 writes the derivation out with its sources). The cells
are those of hopper.dem.shearcell.

**φ from steady simple shear.** A Lees–Edwards cell of the scene's particles (discs in 2D, spheres in 3D; the
scene's diameters, dispersity, density and [contact] law; no gravity) is compacted isotropically to the pressure
P, then sheared at constant normal stress σ_yy = P at the shear rate γ̇ of the inertial number I = γ̇ d / √(P/ρ_s)
(d the mean diameter, ρ_s the particle density; GDR MiDi 2004): first at I = 1e-2 to reach a steady state cheaply,
then at I = 1e-3 (quasi-static: μ_eff does not depend on the rate below it, GDR MiDi 2004 [S-exc]) and at a second,
slower rate I/2. The time-averaged stress tensor of each block of strain (virial, hopper.dem.shearcell) gives,
under the Jenike–Shield assumptions,

    sin φ = (σ_1 − σ_3)/(σ_1 + σ_3)      [D; Jenike's effective yield locus, docs/reference.md §13.1]

with σ_1, σ_3 = (σ_xx + σ_yy)/2 ± √(((σ_xx − σ_yy)/2)² + σ_xy²), the principal stresses of the flow plane (x, y).
The assumptions:
(1) the steady-state (effective) yield locus is a straight line through the origin: the material is cohesionless
    and φ does not depend on the stress level (with rigid grains P is the only stress scale; with soft ones φ may
    depend on the stiffness number κ, which is reported);
(2) Mohr–Coulomb: yield depends on σ_1 and σ_3, not on the intermediate stress (σ_zz in 3D simple shear); this is
    what lets a plane-strain measurement serve Jenike's cone, whose hoop stress is set equal to σ_1 (§2.1);
(3) coaxiality of the principal axes of stress and strain rate: in simple shear it makes σ_xx = σ_yy, and then
    sin φ = σ_xy/σ_yy, not tan φ.
The misalignment (principal_angle, 45° if coaxial), the normal-stress difference and in 3D the intermediate stress
parameter b = (σ_2 − σ_3)/(σ_1 − σ_3) are reported, to show how far the DEM material is from (2) and (3). Should
σ_zz fall outside [σ_3, σ_1], φ is taken from the extreme principal stresses of the full tensor (`phi_plane`).

**φ_w from a layer sliding along a wall.** A layer six (spheres) or eight (discs) diameters deep, periodic along
the wall, lies on a flat plane with the scene's [wall_contact] law under a rigid rough plate (the top layer of the
compacted packing, frozen). The plate carries the normal load σ_w (servo) and moves along the wall, first three
diameters at I = 1e-2 (run-in), then at V = I √(P/ρ_s); at each load (0.5, 1 and 2 P) the wall's shear and normal
stresses, the sums of the particle–wall contact forces over the wall area, are averaged over the sliding. The wall
yield locus τ_w = a + σ_w tan φ_w is fitted by least squares (every load alike) with and without its intercept a;
φ_w is the slope through the origin, and the intercept and its error say whether the locus passes through it.
Every wall contact obeys |F_t| ≤ μ_w max(F_n, 0) (hopper.dem.contact; μ_w |F_n| with friction_limit "absolute"),
so τ_w ≤ μ_w Σ max(F_n, 0)/A at every step and φ_w ≤ arctan μ_w up to the tensile dashpot forces
(`friction_bound`; docs/reference.md §13.3); equality needs every wall contact to slide. `slip` is the mean
velocity along the wall of the particles touching it, over V: near 1 the layer slides on the wall; well below 1 it
shears inside (a wall rougher than the material), and φ_w is then set by the material's strength next to the wall.

**Bulk density** in steady flow: solid fraction × ρ_s (the area fraction for discs, per unit depth as the rest of
the 2D DEM), from the same blocks as φ.

**Errors** are standard errors of the means of consecutive blocks of equal strain (per rate) or sliding distance
(per load), which treats the blocks as independent (docs/reference.md §13.4: the block length against the
correlation of the stress). The two rates must agree within two combined standard errors (`rates_agree`); `phi`
is their inverse-variance weighted mean. The error is that of one packing: the spread of φ over fill seeds, and
`--quick`'s bias against the full protocol, measured on one sphere material (PHI_SEED_SPREAD, QUICK_PHI_BIAS;
DEM), are stated beside it, not added to it.

Units: SI (or the scene's consistent set); stresses in Pa inside, kPa in the results' JSON.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, replace
from typing import Callable

import numpy as np

from hopper.dem import shearcell as S
from hopper.dem.contact import ContactLaw, collision_time_eq13_2
from hopper.dem.history import row_width
from hopper.dem.measure import section_area
from hopper.dem.scene import MAX_PARTICLE_STEPS, MAX_STATIC_OVERLAP, Scene, check_fits_memory, particle_bytes
from hopper.dem.simulate import Interrupted, sigint_deferred
from hopper.dem.system import particle_mass
from hopper.errors import InvalidInput, SolverFailure

# Protocol constants: conventions of this module (none is a literature value unless its source is named)
#: the largest inertial number of a quasi-static measurement (GDR MiDi 2004, Eur. Phys. J. E 14, 341, §3.2: μ_eff
#: "remains approximately shear rate independent in the quasi-static regime (I < 10⁻³)" [S-exc])
MAX_INERTIAL_NUMBER = 1.0e-3
#: the second rate is this fraction of the first
SLOW_FACTOR = 0.5
#: the cell is first sheared at this inertial number to reach a steady state cheaply
PRESHEAR_INERTIAL_NUMBER = 1.0e-2
#: compaction closes the cell at most at this strain rate, as an inertial number
COMPACTION_INERTIAL_NUMBER = 1.0e-2
#: the normal-stress servo relaxes a stress error over this many binary collision times
SERVO_COLLISIONS = 10.0
#: the default pressure is the scene's stress level, raised where needed so that the stiffness number κ is at most
#: this (a unit of strain at I = 1e-3 costs about 20 √κ / I time steps)
MAX_STIFFNESS_NUMBER = 1000.0
#: particles are placed at random at this solid fraction before compaction
INITIAL_SOLID_FRACTION = {2: 0.4, 3: 0.25}
#: expected jammed solid fraction (only to size the cells)
DENSE_SOLID_FRACTION = {2: 0.8, 3: 0.6}
#: wall cell: layer depth (mean diameters) and plate depth (largest diameters)
WALL_LAYER_DEPTH = {2: 8.0, 3: 6.0}
PLATE_DEPTH = 1.0
#: the compaction has settled when the controlled stress is within this fraction of the target ...
SETTLED_STRESS = 0.05
#: ... and the kinetic (momentum-flux) part of the pressure below this fraction of the target
SETTLED_KINETIC = 1.0e-3
#: the compaction may take at most this many times the steps of closing the cell at the capped rate
COMPACTION_STEPS_FACTOR = 20.0
#: a Hertz contact's time step is taken at this multiple of the overlap under the mean contact force
HERTZ_OVERLAP_FACTOR = 10.0
#: chunk of steps between checks during compaction
CHUNK = 1000


@dataclass(frozen=True)
class Protocol:
    """What a calibration does. pressure (Pa) None: the scene's stress level (`scene_stress`), raised to keep the
    stiffness number at most MAX_STIFFNESS_NUMBER. Strains are shear strains per rate; slides are in mean
    diameters per load; loads are multiples of the pressure."""

    pressure: float | None = None
    inertial_number: float = MAX_INERTIAL_NUMBER
    slow_factor: float = SLOW_FACTOR
    particles: int | None = None
    wall_particles: int | None = None
    preshear_strain: float = 1.0
    transient_strain: float = 0.1
    strain: float = 1.0
    blocks: int = 5
    loads: tuple[float, ...] = (0.5, 1.0, 2.0)
    run_in_slide: float = 3.0
    transient_slide: float = 0.2
    slide: float = 0.6
    wall_blocks: int = 3
    wall: bool = True
    quick: bool = False  # `--quick`: its results state QUICK_PHI_BIAS in their message

    def bulk_count(self, dim: int) -> int:
        return self.particles if self.particles is not None else (600 if dim == 2 else 400)

    def wall_count(self, dim: int) -> int:
        return self.wall_particles if self.wall_particles is not None else (300 if dim == 2 else 400)

    def to_dict(self) -> dict:
        return {"pressure_requested": None if self.pressure is None else self.pressure / 1e3,
                "pressure_requested_reason": "" if self.pressure is not None else
                "not given: the scene's stress level (pressure_source)",
                "particles_reason": "" if self.particles is not None else
                "not given: the default for the scene's dimension (the calibration's particles)",
                "wall_particles_reason": "" if self.wall_particles is not None else
                "not given: the default for the scene's dimension (the wall test's particles)",
                "inertial_number": self.inertial_number, "slow_factor": self.slow_factor,
                "particles": self.particles, "wall_particles": self.wall_particles,
                "preshear_strain": self.preshear_strain, "transient_strain": self.transient_strain,
                "strain": self.strain, "blocks": self.blocks, "load_factors": list(self.loads),
                "run_in_slide": self.run_in_slide, "transient_slide": self.transient_slide, "slide": self.slide,
                "wall_blocks": self.wall_blocks, "quick": self.quick}


#: a first look: fewer particles, shorter strains (`--quick`)
QUICK = Protocol(particles=None, wall_particles=None, preshear_strain=0.6, transient_strain=0.05, strain=0.3,
                 blocks=3, run_in_slide=2.0, transient_slide=0.1, slide=0.3, wall_blocks=3, quick=True)
QUICK_PARTICLES = {2: 300, 3: 250}
QUICK_WALL_PARTICLES = {2: 150, 3: 300}


def quick_protocol(dim: int) -> Protocol:
    return replace(QUICK, particles=QUICK_PARTICLES[dim], wall_particles=QUICK_WALL_PARTICLES[dim])


# Repeatability, measured (DEM results of this contact model, not corrections): `hopper dem calibrate` without its
# wall test (Protocol(wall=False), which leaves φ unchanged: the bulk cell runs first, from its own seed) on one
# material only, REPEATABILITY_MATERIAL, at its default pressure; 2026-12-20, docs/reference.md §13.4 gives the runs
# and the commands. Discs: not measured.
REPEATABILITY_MATERIAL = ("the spheres of examples/crosscheck-cone.toml (μ* 0.4, μ_r 0.05, stiffness number "
                          "1000)")
#: --quick's bias on φ (deg): the mean φ of the quick protocol minus that of the full one over the same fill seeds
#: (scene.seed), and its standard error
QUICK_PHI_BIAS = {3: (0.79, 0.54)}
#: the spread of φ (deg) over fill seeds, per protocol: the sample standard deviation, and the seeds it is of
PHI_SEED_SPREAD = {3: {"full": (0.61, 6), "quick": (1.17, 6)}}


def _protocol_name(protocol: Protocol) -> str:
    return "quick" if protocol.quick else "full"


def quick_bias(protocol: Protocol, dim: int) -> dict:
    """What is known of the bias of a quick calibration's φ (QUICK_PHI_BIAS): quick_bias and quick_bias_error (deg)
    with their reasons ("" when measured), and `note`, the sentence a quick result carries in its message."""
    if not protocol.quick:
        return _no_bias("the full protocol (no --quick)", "")
    bias, error = QUICK_PHI_BIAS[3]
    quick, full = (PHI_SEED_SPREAD[3][name][0] for name in ("quick", "full"))
    measured = (f"{bias:+.1f} ± {error:.1f}° from the full protocol's on {REPEATABILITY_MATERIAL}, and it scattered "
                f"over fill seeds by {quick:.1f}° against the full protocol's {full:.1f}° (DEM, docs/reference.md "
                "§13.4)")
    advice = "; its stated error leaves both out: calibrate without --quick for a φ to design with"
    if dim not in QUICK_PHI_BIAS:
        return _no_bias("not measured for discs",
                        f"quick protocol, a first look: its bias is not measured for discs (spheres: {measured})"
                        + advice)
    return {"quick_bias": bias, "quick_bias_error": error, "quick_bias_reason": "", "quick_bias_error_reason": "",
            "note": f"quick protocol, a first look: its φ came out {measured}" + advice}


def _no_bias(reason: str, note: str) -> dict:
    return {"quick_bias": None, "quick_bias_error": None, "quick_bias_reason": reason,
            "quick_bias_error_reason": reason, "note": note}


def seed_spread(protocol: Protocol, dim: int) -> dict:
    """The protocol's spread of φ over fill seeds (PHI_SEED_SPREAD, deg) as phi_seed_spread with its reason, and
    `note`, the sentence error_method ends with: the stated phi_error is the block error of one seed."""
    if dim not in PHI_SEED_SPREAD:
        return {"phi_seed_spread": None, "phi_seed_spread_reason": "not measured for discs",
                "note": "; not included: the spread over fill seeds (scene.seed), not measured for discs"}
    spread, seeds = PHI_SEED_SPREAD[dim][_protocol_name(protocol)]
    return {"phi_seed_spread": spread, "phi_seed_spread_reason": "",
            "note": (f"; not included: the spread over fill seeds (scene.seed), a standard deviation of {spread:.1f}° "
                     f"over {seeds} seeds on {REPEATABILITY_MATERIAL} (phi_seed_spread; DEM, docs/reference.md "
                     "§13.4)")}


# ---------------------------------------------------------------------------------------------- stress → φ
def jenike_angle(sigma: np.ndarray, dim: int) -> dict:
    """φ (deg) from a compressive-positive stress tensor under the Jenike–Shield assumptions (module docstring):
    sin φ = (σ_1 − σ_3)/(σ_1 + σ_3) with the principal stresses of the flow plane (x, y); in 3D the full tensor's
    if σ_zz lies outside them. Also: stress_ratio σ_xy/σ_yy (μ_eff of the μ(I) literature), principal_angle (deg,
    of σ_1 from the flow direction x; 45° when coaxial in simple shear), normal_stress_difference
    (σ_xx − σ_yy)/σ_yy, intermediate (3D: b = (σ_2 − σ_3)/(σ_1 − σ_3) of the full tensor)."""
    s = 0.5 * (sigma + sigma.T)
    sxx, syy, sxy = s[0, 0], s[1, 1], s[0, 1]
    centre = 0.5 * (sxx + syy)
    radius = math.hypot(0.5 * (sxx - syy), sxy)
    s1, s3 = centre + radius, centre - radius
    plane = True
    out = {"intermediate": None, "intermediate_reason": "plane flow (discs): no intermediate principal stress"}
    if dim == 3:
        ev = np.linalg.eigvalsh(s)
        e3, e2, e1 = ev
        out["intermediate"] = float((e2 - e3) / (e1 - e3)) if e1 > e3 else None
        out["intermediate_reason"] = "" if e1 > e3 else "σ_1 = σ_3: b = (σ_2 − σ_3)/(σ_1 − σ_3) is undefined"
        if not s3 <= s[2, 2] <= s1:
            s1, s3, plane = float(e1), float(e3), False
    if not centre > 0:
        raise SolverFailure("the sheared cell carries no compressive stress (σ_xx + σ_yy ≤ 0): no steady flow")
    out.update(phi=math.degrees(math.asin(min(1.0, (s1 - s3) / (s1 + s3)))), stress_ratio=abs(sxy) / syy,
               principal_angle=math.degrees(0.5 * math.atan2(2.0 * abs(sxy), sxx - syy)),
               normal_stress_difference=(sxx - syy) / syy, phi_plane=plane)
    return out


def _mean_error(values) -> tuple[float, float]:
    a = np.asarray(values, float)
    return float(a.mean()), float(a.std(ddof=1) / math.sqrt(len(a))) if len(a) > 1 else math.inf


# ---------------------------------------------------------------------------------------------- the material
def scene_stress(scene: Scene) -> float:
    """The scene's stress level (Pa): the weight of its fill over the hopper's widest cross-section, g Σm / A
    (A = π r_top² in a cone, 2 r_top L in a 3D wedge of depth L, 2 r_top per unit depth in 2D), the estimate behind
    Scene.static_overlap."""
    mass = float(np.sum(particle_mass(scene.dim, scene.radii(), scene.density)))
    area = section_area(scene.top_radius, scene.plane_depth)
    return scene.gravity * mass / area


def _overlap(law: ContactLaw, dim: int, d: float, pressure: float) -> float:
    """Overlap of two mean particles (R* = d/4) pressed by the mean contact force P d^(dim−1) [D]."""
    force = pressure * d ** (dim - 1)
    if law.hertz:
        return (force / (law.stiffness * math.sqrt(0.25 * d))) ** (2.0 / 3.0)
    return force / law.stiffness


def stiffness_number(law: ContactLaw, dim: int, d: float, pressure: float) -> float:
    """κ = d/δ: the mean diameter over the overlap under the mean contact force (linear: κ = K/(P d^(dim−2)))."""
    return d / _overlap(law, dim, d, pressure)


def pressure_for_stiffness(law: ContactLaw, dim: int, d: float, kappa: float) -> float:
    """The pressure (Pa) at which stiffness_number is kappa."""
    delta = d / kappa
    force = law.stiffness * math.sqrt(0.25 * d) * delta**1.5 if law.hertz else law.stiffness * delta
    return force / d ** (dim - 1)


def check_material(scene: Scene) -> None:
    """Refuse a material that cannot flow steadily: contacts that dissipate nothing (restitution 1, no damping rate,
    no friction, no rolling resistance) heat up under shear without end."""
    law = scene.particle_law
    damped = law.damping_rate is not None and law.damping_rate > 0 or law.damping_rate is None and law.restitution < 1
    if not damped and law.friction == 0 and law.rolling_friction == 0:
        raise InvalidInput("contact.restitution = 1 with contact.friction = 0: the contacts dissipate no energy, so "
                           "shearing heats the material without end and there is no steady flow to measure φ in; "
                           "give contact.restitution < 1 or a friction")


def time_step(scene: Scene, pressure: float) -> float:
    """The scene's time step (docs/reference.md §11.3); for Hertz contacts no larger than t_c/steps_per_collision at
    HERTZ_OVERLAP_FACTOR times the overlap under the mean contact force (the shear cell's contacts may be pressed
    harder than the scene's reference impact)."""
    dt = scene.time_step()
    law = scene.particle_law
    if law.hertz:
        m = float(particle_mass(scene.dim, np.array([0.5 * scene.d_min]), scene.density)[0])
        reff = 0.25 * scene.d_min
        delta = HERTZ_OVERLAP_FACTOR * _overlap(law, scene.dim, scene.diameter, pressure)
        h = math.sqrt(reff * delta)
        tc = collision_time_eq13_2(m, law.stiffness * h, law.dashpot(0.5 * m) * h)
        steps = scene.run["steps_per_collision"]
        dt = min(dt, tc / steps)
    return dt


def _radii(scene: Scene, n: int, rng: np.random.Generator) -> np.ndarray:
    u = rng.uniform(-1.0, 1.0, n) if scene.dispersity > 0 else np.zeros(n)
    return 0.5 * scene.diameter * (1.0 + scene.dispersity * u)


def _volumes(dim: int, r: np.ndarray) -> float:
    return float(np.sum(np.pi * r**2 if dim == 2 else 4.0 / 3.0 * np.pi * r**3))


# ---------------------------------------------------------------------------------------------- results
@dataclass(frozen=True)
class RateResult:
    """The steady state at one shear rate: φ (deg) and the stress state, from `blocks` blocks of equal strain."""

    inertial_number: float
    shear_rate: float  # 1/s
    strain: float
    steps: int
    phi: float
    phi_error: float
    stress_ratio: float
    stress_ratio_error: float
    solid_fraction: float
    solid_fraction_error: float
    normal_stress: float  # Pa, mean σ_yy (the servo's target on average)
    principal_angle: float  # deg
    normal_stress_difference: float
    intermediate: float | None
    intermediate_reason: str  # why intermediate is None ("" when it is not)
    kinetic_fraction: float  # kinetic part of σ_yy over σ_yy
    coordination_number: float
    phi_plane: bool
    block_phi: tuple[float, ...]

    def to_dict(self) -> dict:
        d = {k: getattr(self, k) for k in self.__dataclass_fields__}
        d["normal_stress"] = self.normal_stress / 1e3
        d["block_phi"] = list(self.block_phi)
        return d


@dataclass(frozen=True)
class WallLoad:
    """Sliding along the wall at one normal load (stresses in Pa)."""

    normal_stress: float
    shear_stress: float
    shear_stress_error: float
    friction_ratio: float  # τ_w/σ_w
    friction_ratio_error: float
    friction_bound: float  # μ_w Σ max(F_n, 0) / Σ F_n: τ_w/σ_w cannot exceed it
    slip: float
    inertial_number: float
    steps: int

    def to_dict(self) -> dict:
        d = {k: getattr(self, k) for k in self.__dataclass_fields__}
        d["wall_normal_stress"] = d.pop("normal_stress") / 1e3
        d["wall_shear_stress"] = d.pop("shear_stress") / 1e3
        d["wall_shear_stress_error"] = d.pop("shear_stress_error") / 1e3
        return d


@dataclass(frozen=True)
class WallResult:
    """The wall yield locus: τ_w = σ_w tan φ_w through the origin, and the fit with an intercept."""

    phi_w: float
    phi_w_error: float
    slope: float
    slope_error: float
    intercept: float  # Pa
    intercept_error: float  # Pa
    through_origin: bool
    loads: tuple[WallLoad, ...]
    particles: int
    plate_particles: int
    sliding_velocity: float  # m/s

    def to_dict(self) -> dict:
        return {"phi_w": self.phi_w, "phi_w_error": self.phi_w_error, "fit_slope": self.slope,
                "fit_slope_error": self.slope_error, "fit_intercept": self.intercept / 1e3,
                "fit_intercept_error": self.intercept_error / 1e3, "through_origin": self.through_origin,
                "loads": [w.to_dict() for w in self.loads], "particles": self.particles,
                "plate_particles": self.plate_particles, "sliding_velocity": self.sliding_velocity}


#: the wall yield locus misses the origin only where its intercept exceeds this many of its own standard errors
INTERCEPT_SIGNIFICANCE = 2.0


#: the resolution (deg) φ_w is reported to (`hopper dem calibrate` prints two decimals): an intercept that moves φ_w
#: at the smallest load by less than this does not matter to any answer [D, a convention]
PHI_W_RESOLUTION = 0.01


def passes_through_origin(fit: dict, smallest_load: float) -> bool:
    """True unless the intercept a of fit_wall_locus both is significant, |a| > INTERCEPT_SIGNIFICANCE × its
    standard error, and matters: the wall friction angle at the smallest normal stress σ_min (Pa) of the affine fit,
    atan(a/σ_min + b), differs from the through-origin φ_w = atan b_0 by PHI_W_RESOLUTION or more (docs/reference.md
    §13.3). Significance alone is not enough: every wall contact at its Coulomb limit makes τ_w/σ_w exact to rounding,
    so the fit resolves intercepts of 1e-4 of the loads that change φ_w by thousandths of a degree."""
    if abs(fit["intercept"]) <= INTERCEPT_SIGNIFICANCE * fit["intercept_error"]:
        return True
    at_smallest = math.degrees(math.atan(fit["intercept"] / smallest_load + fit["slope"]))
    return abs(at_smallest - math.degrees(math.atan(fit["slope0"]))) < PHI_W_RESOLUTION


def fit_wall_locus(sigma: np.ndarray, tau: np.ndarray, tau_error: np.ndarray) -> dict:
    """Least squares of τ = b σ (through the origin) and τ = a + b σ, every load weighted alike (as in a wall
    friction test). The errors are the larger of the propagated errors of the τ (σ is the servo's, far better
    known) and the scatter of the loads about the line (which also catches loads that did not reach the same
    state). Returns slope0, slope0_error, slope, slope_error, intercept, intercept_error."""
    s, t, e = (np.asarray(v, float) for v in (sigma, tau, tau_error))
    n = len(s)
    sxx = float(np.sum(s * s))
    b0 = float(np.sum(s * t) / sxx)
    var0 = float(np.sum(s * s * e * e)) / sxx**2
    if n > 1:
        var0 = max(var0, float(np.sum((t - b0 * s) ** 2)) / (n - 1) / sxx)
    out = {"slope0": b0, "slope0_error": math.sqrt(var0)}
    sm = float(np.mean(s))
    sdev = s - sm
    ss = float(np.sum(sdev * sdev))
    if n >= 2 and ss > 0:
        b = float(np.sum(sdev * t) / ss)
        a = float(np.mean(t)) - b * sm
        # propagated: b = Σ c_k τ_k with c = (σ − σ̄)/Σ(σ − σ̄)², a = Σ (1/n − σ̄ c_k) τ_k
        c = sdev / ss
        vb, va = float(np.sum(c * c * e * e)), float(np.sum((1.0 / n - sm * c) ** 2 * e * e))
        if n > 2:
            r2 = float(np.sum((t - a - b * s) ** 2)) / (n - 2)
            vb, va = max(vb, r2 / ss), max(va, r2 * (1.0 / n + sm * sm / ss))
        out.update(slope=b, slope_error=math.sqrt(vb), intercept=a, intercept_error=math.sqrt(va))
    else:
        out.update(slope=b0, slope_error=out["slope0_error"], intercept=0.0, intercept_error=math.inf)
    return out


NO_WALL_TEST = "no wall test (protocol.wall = false)"


@dataclass(frozen=True)
class Calibration:
    """φ, φ_w and the bulk density of a scene's material (degrees, kg/m³), with the protocol that measured them."""

    dim: int
    phi: float
    phi_error: float
    rates: tuple[RateResult, ...]
    rates_agree: bool
    bulk_density: float
    bulk_density_error: float
    solid_fraction: float
    solid_fraction_error: float
    pressure: float  # Pa
    pressure_source: str
    scene_stress: float  # Pa
    stiffness_number: float
    particles: int
    dt: float
    wall: WallResult | None
    wall_friction: float
    protocol: Protocol
    particle_law: ContactLaw
    wall_law: ContactLaw
    density: float
    diameter: float
    dispersity: float
    seed: int
    wall_time: float
    message: str = ""
    steps: int = 0

    def to_dict(self) -> dict:
        fast, slow = self.rates
        wall = self.wall.to_dict() if self.wall is not None else None
        spread = seed_spread(self.protocol, self.dim)
        return {
            "model": ("hopper DEM calibration: Lees-Edwards simple shear at constant normal stress (phi, bulk density) "
                      "and a layer sliding along a flat wall under several normal loads (phi_w); "
                      "docs/reference.md §13"),
            "phi": self.phi, "phi_error": self.phi_error,
            "phi_w": wall["phi_w"] if wall else None, "phi_w_error": wall["phi_w_error"] if wall else None,
            "phi_w_reason": "" if wall else NO_WALL_TEST, "phi_w_error_reason": "" if wall else NO_WALL_TEST,
            "bulk_density": self.bulk_density, "bulk_density_error": self.bulk_density_error,
            "solid_fraction": self.solid_fraction, "solid_fraction_error": self.solid_fraction_error,
            "inertial_number": fast.inertial_number,
            "phi_fast": fast.phi, "phi_fast_error": fast.phi_error,
            "phi_slow": slow.phi, "phi_slow_error": slow.phi_error, "inertial_number_slow": slow.inertial_number,
            "rates_agree": self.rates_agree,
            "error_method": (f"standard error of the means of {self.protocol.blocks} consecutive blocks of "
                             f"{self.protocol.strain / self.protocol.blocks:.3g} shear strain per rate "
                             f"({self.protocol.wall_blocks} blocks of "
                             f"{self.protocol.slide / self.protocol.wall_blocks:.3g} diameters of sliding per wall "
                             "load); phi, solid fraction and bulk density: inverse-variance weighted means of the "
                             "two rates" + spread["note"]),
            "rates": [r.to_dict() for r in self.rates],
            "wall": wall, "wall_reason": "" if wall else NO_WALL_TEST,
            "wall_friction_coefficient": self.wall_friction,
            "phi_w_bound": math.degrees(math.atan(self.wall_friction)),
            "pressure": self.pressure / 1e3, "pressure_source": self.pressure_source,
            "scene_stress": self.scene_stress / 1e3, "stiffness_number": self.stiffness_number,
            "dimension": self.dim, "particles": self.particles, "dt": self.dt, "steps": self.steps,
            "wall_time": self.wall_time, "message": self.message,
            **{k: v for k, v in quick_bias(self.protocol, self.dim).items() if k != "note"},
            **{k: v for k, v in spread.items() if k != "note"},
            "parameters": {"contact": self.particle_law.to_dict(), "wall_contact": self.wall_law.to_dict(),
                           "density": self.density, "particle_diameter": self.diameter,
                           "dispersity": self.dispersity, "protocol": self.protocol.to_dict(),
                           "seed": self.seed, "wall_seed": self.seed + 1},
        }


# ---------------------------------------------------------------------------------------------- protocol
class _Progress:
    """The steps of one phase (`phase`, for a progress bar), taken CHUNK at a time with progress(steps, phase,
    particles in the cell) after each: between compiled calls, where calibrate acts on Ctrl-C."""

    def __init__(self, callback: Callable[[int, str, int], None] | None, phase: str):
        self.callback = callback
        self.phase = phase
        self.steps = 0

    def advance(self, cell: S.ShearCell, n: int) -> None:
        while n > 0:
            k = min(n, CHUNK)
            cell.advance(k)
            self.steps += k
            n -= k
            if self.callback is not None:
                self.callback(k, self.phase, len(cell.a["x"]))


def _run_blocks(cell: S.ShearCell, steps: int, blocks: int, progress: _Progress) -> list[dict]:
    """Advance `steps` steps in `blocks` equal blocks and return the block means (ShearCell.stop_measuring)."""
    out = []
    per = max(1, steps // blocks)
    for _ in range(blocks):
        cell.start_measuring()
        progress.advance(cell, per)
        out.append(cell.stop_measuring())
    return out


def _compact(cell: S.ShearCell, mode: int, target: float, gain: float, rate_max: float, max_steps: int,
             progress: _Progress, what: str) -> None:
    """Close the cell under the servo until the controlled stress is within SETTLED_STRESS of the target and the
    motion has died down (SETTLED_KINETIC); SolverFailure if max_steps pass first."""
    cell.set_servo(mode, target, gain, rate_max)
    done = 0
    while done < max_steps:
        cell.start_measuring()
        progress.advance(cell, CHUNK)
        done += CHUNK
        m = cell.stop_measuring()
        if mode == S.ISOTROPIC:
            total = m["contact_stress"] + m["kinetic_stress"]
            sigma = float(np.trace(total[:cell.dim, :cell.dim])) / cell.dim
            kinetic = float(np.trace(m["kinetic_stress"][:cell.dim, :cell.dim])) / cell.dim
        else:
            sigma = m["top_fy"] / cell.area
            kinetic = abs(float(m["kinetic_stress"][1, 1]))
        if abs(sigma / target - 1.0) < SETTLED_STRESS and kinetic < SETTLED_KINETIC * target:
            return
    raise SolverFailure(f"{what}: the compaction to {target / 1e3:.4g} kPa did not settle within {max_steps} steps")


def _servo(kappa: float, tc: float, rate_max: float) -> tuple[float, float]:
    """Gain and cap of the normal-stress servo: a stress error relaxes over SERVO_COLLISIONS collision times for a
    packing whose modulus is about κ P (the linear-spring estimate z ν K/(π d^(dim−2)) ≈ K/d^(dim−2) [D])."""
    return 1.0 / (kappa * SERVO_COLLISIONS * tc), rate_max


def bulk_cell(scene: Scene, n: int, pressure: float, dt: float,
              progress: Callable[[int, str, int], None] | None = None) -> tuple[S.ShearCell, dict]:
    """A Lees–Edwards cell of n of the scene's particles compacted isotropically to `pressure` (Pa), at rest and
    not yet sheared; with its servo settings (gain, cap, inertial time tg = d √(ρ_s/P), steps taken)."""
    dim, d, rho = scene.dim, scene.diameter, scene.density
    law = scene.particle_law
    rng = np.random.default_rng(scene.seed)
    rad = _radii(scene, n, rng)
    skin = scene.run["skin"]
    rcut = 2.0 * float(rad.max()) + skin
    side = (_volumes(dim, rad) / DENSE_SOLID_FRACTION[dim]) ** (1.0 / dim)
    if side < 4.0 * rcut:
        raise InvalidInput(f"the shear cell of {n} particles would be {side / d:.3g} diameters across, less than "
                           "four neighbour ranges (2 × the largest radius + run.skin): use more particles")
    side0 = side * (DENSE_SOLID_FRACTION[dim] / INITIAL_SOLID_FRACTION[dim]) ** (1.0 / dim)
    box = np.array([side0, side0, side0 if dim == 3 else 1.0])
    x, placed = S.random_placement(rad, np.zeros(3), box, dim, True,
                                   np.array([(scene.seed * 0x9E3779B97F4A7C15 + 7) % 2**64], np.uint64))
    if placed < n:
        raise SolverFailure(f"random placement of {n} particles in the shear cell failed after {placed}")
    cell = S.ShearCell.of_scene(scene, x, rad, dt, box, le=True)
    tg = d * math.sqrt(rho / pressure)  # the inertial time: I = γ̇ tg
    kappa = stiffness_number(law, dim, d, pressure)
    gain, cap = _servo(kappa, scene.collision_time()["t_c"], COMPACTION_INERTIAL_NUMBER / tg)
    counter = _Progress(progress, "compacting the shear cell")
    _compact(cell, S.ISOTROPIC, pressure, gain, cap, int(compaction_limit(_closing_strain(dim, True), tg, dt)),
             counter, "shear cell")
    cell.set_servo(S.AXIAL, pressure, gain, cap)
    return cell, {"gain": gain, "cap": cap, "tg": tg, "steps": counter.steps, "pressure": pressure}


def shear(cell: S.ShearCell, servo: dict, inertial_number: float, strain: float, blocks: int = 1,
          progress: Callable[[int, str, int], None] | None = None) -> list[dict]:
    """Shear the cell at constant σ_yy at the inertial number given, for `strain`, in `blocks` blocks (their means:
    ShearCell.stop_measuring)."""
    rate = inertial_number / servo["tg"]
    cell.set_servo(S.AXIAL, servo["pressure"], servo["gain"], servo["cap"])
    cell.set_shear_rate(rate)
    counter = _Progress(progress, f"shearing at I = {inertial_number:.3g}")
    out = _run_blocks(cell, int(strain / (rate * cell.c[S.DT])), blocks, counter)
    servo["steps"] += counter.steps
    return out


def measure_phi(scene: Scene, protocol: Protocol, pressure: float, dt: float,
                progress: Callable[[int, str, int], None] | None = None
                ) -> tuple[tuple[RateResult, RateResult], int, int]:
    """φ at the protocol's two rates in a Lees–Edwards cell at normal stress `pressure` (Pa). Returns the two
    RateResults, the particle count and the steps taken."""
    n = protocol.bulk_count(scene.dim)
    cell, servo = bulk_cell(scene, n, pressure, dt, progress)
    shear(cell, servo, PRESHEAR_INERTIAL_NUMBER, protocol.preshear_strain, 1, progress)
    results = []
    for inertial in (protocol.inertial_number, protocol.inertial_number * protocol.slow_factor):
        shear(cell, servo, inertial, protocol.transient_strain, 1, progress)
        blocks = shear(cell, servo, inertial, protocol.strain, protocol.blocks, progress)
        results.append(_rate_result(blocks, scene.dim, inertial, inertial / servo["tg"], dt, n))
    return (results[0], results[1]), n, servo["steps"]


def _rate_result(blocks: list[dict], dim: int, inertial: float, rate: float, dt: float, n: int) -> RateResult:
    angles = []
    for b in blocks:
        angles.append(jenike_angle(b["contact_stress"] + b["kinetic_stress"], dim))
    mean_sigma = sum(b["contact_stress"] + b["kinetic_stress"] for b in blocks) / len(blocks)
    mean_kin = sum(b["kinetic_stress"] for b in blocks) / len(blocks)
    whole = jenike_angle(mean_sigma, dim)
    phi, phi_e = _mean_error([a["phi"] for a in angles])
    mu, mu_e = _mean_error([a["stress_ratio"] for a in angles])
    nu, nu_e = _mean_error([b["solid_fraction"] for b in blocks])
    steps = sum(b["steps"] for b in blocks)
    return RateResult(
        inertial_number=inertial, shear_rate=rate, strain=steps * rate * dt, steps=steps, phi=phi, phi_error=phi_e,
        stress_ratio=mu, stress_ratio_error=mu_e, solid_fraction=nu, solid_fraction_error=nu_e,
        normal_stress=float(mean_sigma[1, 1]), principal_angle=whole["principal_angle"],
        normal_stress_difference=whole["normal_stress_difference"], intermediate=whole["intermediate"],
        intermediate_reason=whole["intermediate_reason"],
        kinetic_fraction=float(mean_kin[1, 1] / mean_sigma[1, 1]),
        coordination_number=2.0 * float(np.mean([b["contacts"] for b in blocks])) / n,
        phi_plane=all(a["phi_plane"] for a in angles), block_phi=tuple(a["phi"] for a in angles))


def wall_cell(scene: Scene, n: int, load: float, pressure: float, dt: float,
              progress: Callable[[int, str, int], None] | None = None) -> tuple[S.ShearCell, dict]:
    """A layer of n of the scene's particles on a flat wall of its [wall_contact] law, compacted under the
    frictionless piston to the normal stress `load` (Pa) and at rest; the servo is set for `pressure` (Pa, the
    stiffness number of the cell). Returns the cell and its servo settings (gain, cap, tg, steps)."""
    dim, d, rho = scene.dim, scene.diameter, scene.density
    law = scene.particle_law
    rng = np.random.default_rng(scene.seed + 1)
    rad = _radii(scene, n, rng)
    skin = scene.run["skin"]
    rcut = 2.0 * float(rad.max()) + skin
    depth = WALL_LAYER_DEPTH[dim] * d + PLATE_DEPTH * scene.d_max
    width_area = _volumes(dim, rad) / (DENSE_SOLID_FRACTION[dim] * depth)  # L_x (2D) or L_x L_z (3D)
    lx = width_area if dim == 2 else math.sqrt(width_area)
    if lx < 4.0 * rcut:
        raise InvalidInput(f"the wall cell of {n} particles would be {lx / d:.3g} diameters wide, less than four "
                           "neighbour ranges: use more wall particles")
    h0 = depth * DENSE_SOLID_FRACTION[dim] / INITIAL_SOLID_FRACTION[dim]
    box = np.array([lx, h0, lx if dim == 3 else 1.0])
    x, placed = S.random_placement(rad, np.zeros(3), box, dim, False,
                                   np.array([((scene.seed + 1) * 0x9E3779B97F4A7C15 + 7) % 2**64], np.uint64))
    if placed < n:
        raise SolverFailure(f"random placement of {n} particles in the wall cell failed after {placed}")
    cell = S.ShearCell.of_scene(scene, x, rad, dt, box, le=False)
    cell.c[S.PISTON] = 1.0
    cell.refresh()
    tg = d * math.sqrt(rho / pressure)
    kappa = stiffness_number(law, dim, d, pressure)
    # the servo strains the whole layer affinely, so its response is that of the bulk cell
    gain, cap = _servo(kappa, scene.collision_time()["t_c"], COMPACTION_INERTIAL_NUMBER / tg)
    counter = _Progress(progress, "compacting the wall cell")
    _compact(cell, S.AXIAL, load, gain, cap, int(compaction_limit(_closing_strain(dim, False), tg, dt)), counter,
             "wall cell")
    return cell, {"gain": gain, "cap": cap, "tg": tg, "steps": counter.steps, "pressure": pressure}


def measure_phi_w(scene: Scene, protocol: Protocol, pressure: float, dt: float,
                  progress: Callable[[int, str, int], None] | None = None) -> tuple[WallResult, int]:
    """φ_w from a layer sliding along a flat wall of the scene's [wall_contact] law at the protocol's loads (times
    `pressure`, Pa). Returns the WallResult and the steps taken."""
    d, rho = scene.diameter, scene.density
    n = protocol.wall_count(scene.dim)
    loads = [f * pressure for f in protocol.loads]
    cell, servo = wall_cell(scene, n, loads[0], pressure, dt, progress)
    counter = _Progress(progress, "sliding along the wall")
    plate = cell.freeze_top(PLATE_DEPTH * scene.d_max)
    velocity = protocol.inertial_number * math.sqrt(pressure / rho)
    # run in at the faster preshear rate (the layer starts sliding, or shearing, within about a diameter), then slide
    # at the measuring rate
    fast = PRESHEAR_INERTIAL_NUMBER * math.sqrt(pressure / rho)
    free = cell.a["kind"] == 0
    cell.a["v"][free, 0] = fast * cell.a["x"][free, 1] / cell.c[S.LY]
    cell.set_plate_velocity(fast)
    cell.set_servo(S.AXIAL, loads[0], servo["gain"], servo["cap"])
    counter.advance(cell, int(protocol.run_in_slide * d / (fast * dt)))
    cell.a["v"][free, 0] *= velocity / fast
    cell.set_plate_velocity(velocity)
    mu_w = scene.wall_law.friction
    results = []
    for load in loads:
        cell.set_servo(S.AXIAL, load, servo["gain"], servo["cap"])
        counter.advance(cell, int(protocol.transient_slide * d / (velocity * dt)))
        steps = int(protocol.slide * d / (velocity * dt))
        blocks = _run_blocks(cell, steps, protocol.wall_blocks, counter)
        area = cell.area
        tau = [b["wall_fx"] / area for b in blocks]
        sig = [-b["wall_fy"] / area for b in blocks]
        ratio = [t / s for t, s in zip(tau, sig)]
        t_mean, t_err = _mean_error(tau)
        r_mean, r_err = _mean_error(ratio)
        # the Coulomb limit of each contact: μ_w max(F_n, 0), or μ_w |F_n| with friction_limit "absolute"
        limit = "wall_fn_absolute" if scene.wall_law.friction_limit == "absolute" else "wall_fn_positive"
        fn_pos = sum(b[limit] for b in blocks)
        fn = -sum(b["wall_fy"] for b in blocks)
        contacts = sum(b["wall_contacts"] for b in blocks)
        slip = sum(b["wall_contact_vx"] for b in blocks) / contacts / velocity if contacts > 0 else 0.0
        results.append(WallLoad(normal_stress=float(np.mean(sig)), shear_stress=t_mean, shear_stress_error=t_err,
                                friction_ratio=r_mean, friction_ratio_error=r_err,
                                friction_bound=mu_w * fn_pos / fn, slip=slip,
                                inertial_number=velocity / math.sqrt(float(np.mean(sig)) / rho),
                                steps=sum(b["steps"] for b in blocks)))
    sigma = np.array([r.normal_stress for r in results])
    tau = np.array([r.shear_stress for r in results])
    fit = fit_wall_locus(sigma, tau, np.array([r.shear_stress_error for r in results]))
    slope0 = fit["slope0"]
    wall = WallResult(
        phi_w=math.degrees(math.atan(slope0)), phi_w_error=math.degrees(fit["slope0_error"] / (1.0 + slope0**2)),
        slope=fit["slope"], slope_error=fit["slope_error"], intercept=fit["intercept"],
        intercept_error=fit["intercept_error"], through_origin=passes_through_origin(fit, float(sigma.min())),
        loads=tuple(results), particles=n, plate_particles=plate, sliding_velocity=velocity)
    return wall, servo["steps"] + counter.steps


def default_pressure(scene: Scene) -> tuple[float, str]:
    """The scene's stress level, or the pressure of stiffness number MAX_STIFFNESS_NUMBER if that is higher."""
    p = scene_stress(scene)
    kappa = stiffness_number(scene.particle_law, scene.dim, scene.diameter, p)
    if kappa <= MAX_STIFFNESS_NUMBER:
        return p, "the scene's stress level (weight of the fill over the widest cross-section)"
    return (pressure_for_stiffness(scene.particle_law, scene.dim, scene.diameter, MAX_STIFFNESS_NUMBER),
            f"raised from the scene's stress level {p / 1e3:.3g} kPa (stiffness number {kappa:.3g}) to stiffness "
            f"number {MAX_STIFFNESS_NUMBER:g}, to bound the cost; give --pressure to choose")


def _closing_strain(dim: int, bulk: bool) -> float:
    """The logarithmic strain that closes a cell from INITIAL_SOLID_FRACTION to DENSE_SOLID_FRACTION: the bulk cell
    shrinks along every axis (ln(L_0/L) = ln(ν_dense/ν_0)/dim), the wall cell along its height only."""
    strain = math.log(DENSE_SOLID_FRACTION[dim] / INITIAL_SOLID_FRACTION[dim])
    return strain / dim if bulk else strain


def compaction_limit(closing_strain: float, tg: float, dt: float) -> float:
    """Most steps a compaction may take before it fails (SolverFailure): COMPACTION_STEPS_FACTOR times the steps
    of closing the cell by `closing_strain` at the capped rate COMPACTION_INERTIAL_NUMBER / tg (tg = d √(ρ_s/P),
    the inertial time), plus 50 chunks. A float: a refused protocol may plan more steps than an integer holds."""
    return COMPACTION_STEPS_FACTOR * closing_strain * tg / COMPACTION_INERTIAL_NUMBER / dt + 50 * CHUNK


def _shear_steps(scene: Scene, protocol: Protocol, pressure: float, dt: float) -> tuple[float, float]:
    """The steps of the bulk cell's shearing (preshear, then each rate's transient and measurement) and of the
    wall cell's sliding (run-in, then each load's transient and measurement): strain / (I / tg) / dt each."""
    tg = scene.diameter * math.sqrt(scene.density / pressure)
    bulk = protocol.preshear_strain * tg / PRESHEAR_INERTIAL_NUMBER / dt
    for inertial in (protocol.inertial_number, protocol.inertial_number * protocol.slow_factor):
        bulk += (protocol.transient_strain + protocol.strain) * tg / inertial / dt
    wall = 0.0
    if protocol.wall:
        slide = len(protocol.loads) * (protocol.transient_slide + protocol.slide)
        wall = (slide / protocol.inertial_number + protocol.run_in_slide / PRESHEAR_INERTIAL_NUMBER) * tg / dt
    return bulk, wall


def planned_steps(scene: Scene, protocol: Protocol, pressure: float, dt: float) -> int:
    """The steps of the shearing and sliding phases (for progress bars; the compactions come on top)."""
    return int(sum(_shear_steps(scene, protocol, pressure, dt)))


def planned_work(scene: Scene, protocol: Protocol, pressure: float, dt: float) -> dict[str, float]:
    """What a calibration plans, before it runs: the steps of shearing and sliding (`steps`), the most steps its
    compactions may take (`compaction_steps`, compaction_limit) and the particle-steps of both cells together
    (`particle_steps`, each cell's particles × its steps)."""
    bulk, wall = _shear_steps(scene, protocol, pressure, dt)
    tg = scene.diameter * math.sqrt(scene.density / pressure)
    compact_bulk = compaction_limit(_closing_strain(scene.dim, True), tg, dt)
    compact_wall = compaction_limit(_closing_strain(scene.dim, False), tg, dt) if protocol.wall else 0.0
    n_wall = protocol.wall_count(scene.dim) if protocol.wall else 0
    return {"steps": bulk + wall, "compaction_steps": compact_bulk + compact_wall,
            "particle_steps": protocol.bulk_count(scene.dim) * (bulk + compact_bulk) + n_wall * (wall + compact_wall)}


def check_work(scene: Scene, protocol: Protocol, pressure: float, dt: float) -> None:
    """Refuse a calibration that plans more than MAX_PARTICLE_STEPS particle-steps (the budget of a `dem run`),
    before any cell is built; the message gives the planned numbers and the options behind them."""
    plan = planned_work(scene, protocol, pressure, dt)
    if plan["particle_steps"] <= MAX_PARTICLE_STEPS:
        return
    raise InvalidInput(
        f"the calibration plans {plan['steps']:.3g} steps of shearing and sliding and up to "
        f"{plan['compaction_steps']:.3g} of compaction at dt = {dt:.3g} s, {plan['particle_steps']:.3g} "
        f"particle-steps with {protocol.bulk_count(scene.dim)} particles in the shear cell, more than the limit "
        f"{MAX_PARTICLE_STEPS:.0e} (hours of computing): the steps grow with --strain, as 1/--inertial-number and as "
        f"1/√--pressure (the inertial time d √(ρ_s/P) = {scene.diameter * math.sqrt(scene.density / pressure):.3g} s)"
        "; use a shorter strain, a higher inertial number or pressure, or fewer --particles")


def memory_estimate(scene: Scene, protocol: Protocol) -> float:
    """Peak memory (bytes, an upper estimate) of the larger of the two cells, which live one after the other:
    hopper.dem.scene.particle_bytes with the cell's 64-bit neighbour indices and two wall-contact rows per particle
    (hopper.dem.shearcell), plus its cell list (three int64 per particle at most)."""
    dim = scene.dim
    n = float(max(protocol.bulk_count(dim), protocol.wall_count(dim) if protocol.wall else 0))
    width = row_width(scene.particle_law.rolling_friction > 0 or scene.wall_law.rolling_friction > 0)
    return n * (particle_bytes(n, dim, scene.d_max + scene.run["skin"], scene.d_min, 2, width, width,
                               index_bytes=8) + 3 * 8)


def check_memory(scene: Scene, protocol: Protocol) -> None:
    """Refuse a calibration whose cells need more than the share of the machine's memory a `dem run` may take
    (hopper.dem.scene.check_fits_memory)."""
    n = max(protocol.bulk_count(scene.dim), protocol.wall_count(scene.dim) if protocol.wall else 0)
    check_fits_memory(memory_estimate(scene, protocol), f"--particles: a shear cell of {n} particles")


def check_pressure(scene: Scene, pressure: float) -> None:
    """Refuse a pressure (Pa) that presses two mean particles together by more than MAX_STATIC_OVERLAP of the
    smallest diameter (_overlap under the mean contact force P d^(dim−1)), the limit a scene's fill obeys
    (hopper.dem.scene): deeper, the contact law no longer describes touching grains, and the cell's neighbour
    lists grow towards every pair."""
    law, d = scene.particle_law, scene.diameter
    overlap = _overlap(law, scene.dim, d, pressure)
    if overlap <= MAX_STATIC_OVERLAP * scene.d_min:
        return
    most = pressure_for_stiffness(law, scene.dim, d, d / (MAX_STATIC_OVERLAP * scene.d_min))
    raise InvalidInput(f"--pressure {pressure / 1e3:.3g} kPa would press the contacts together by "
                       f"{overlap / scene.d_min:.3g} of the smallest diameter (stiffness number "
                       f"{stiffness_number(law, scene.dim, d, pressure):.3g}), more than {MAX_STATIC_OVERLAP:g}: "
                       f"give at most {most / 1e3:.3g} kPa or stiffer contacts")


def plan(scene: Scene, protocol: Protocol) -> tuple[float, str, float]:
    """Check a calibration before it runs (the protocol, the material, the pressure, the memory and the work) and
    return its pressure (Pa), where the pressure came from and the time step (s)."""
    check_protocol(protocol)
    check_material(scene)
    if protocol.pressure is not None:
        pressure, source = protocol.pressure, "given (--pressure)"
        check_pressure(scene, pressure)
    else:
        pressure, source = default_pressure(scene)
    dt = time_step(scene, pressure)
    check_memory(scene, protocol)
    check_work(scene, protocol, pressure, dt)
    return pressure, source, dt


def calibrate(scene: Scene, protocol: Protocol | None = None,
              progress: Callable[[int, str, int], None] | None = None) -> Calibration:
    """Measure φ, φ_w and the bulk density of the scene's material (module docstring).

    progress(steps, phase, particles) is called after every CHUNK steps. Ctrl-C is acted on there (a
    KeyboardInterrupt raised inside a compiled call would surface as a SystemError): Interrupted is raised."""
    start = time.perf_counter()
    protocol = protocol or Protocol()
    pressure, source, dt = plan(scene, protocol)
    with sigint_deferred() as stop:
        def chunk_done(k: int, phase: str, particles: int) -> None:
            if stop.requested:
                raise Interrupted(None)
            if progress is not None:
                progress(k, phase, particles)

        rates, n, steps = measure_phi(scene, protocol, pressure, dt, chunk_done)
        wall = None
        if protocol.wall:
            wall, wall_steps = measure_phi_w(scene, protocol, pressure, dt, chunk_done)
            steps += wall_steps
        if stop.requested:  # Ctrl-C during the last chunk
            raise Interrupted(None)
    fast, slow = rates
    diff_error = math.hypot(fast.phi_error, slow.phi_error)
    agree = abs(fast.phi - slow.phi) <= 2.0 * diff_error
    phi, phi_e = _weighted([fast.phi, slow.phi], [fast.phi_error, slow.phi_error])
    nu, nu_e = _weighted([fast.solid_fraction, slow.solid_fraction],
                         [fast.solid_fraction_error, slow.solid_fraction_error])
    message = ""
    if not agree:
        message = (f"the two rates disagree: φ = {fast.phi:.2f} ± {fast.phi_error:.2f}° at I = "
                   f"{fast.inertial_number:.3g} and {slow.phi:.2f} ± {slow.phi_error:.2f}° at I = "
                   f"{slow.inertial_number:.3g}; the flow may not be steady yet (raise --strain)")
    if wall is not None and wall_message(wall):
        message += ("; " if message else "") + wall_message(wall)
    if protocol.quick:
        message += ("; " if message else "") + quick_bias(protocol, scene.dim)["note"]
    if scene.dim == 2 and scene.dispersity == 0:
        message += ("; " if message else "") + ("monodisperse discs crystallise under shear: φ is that of the "
                                                 "crystallised packing")
    return Calibration(
        dim=scene.dim, phi=phi, phi_error=phi_e, rates=rates, rates_agree=agree,
        bulk_density=nu * scene.density, bulk_density_error=nu_e * scene.density, solid_fraction=nu,
        solid_fraction_error=nu_e, pressure=pressure, pressure_source=source, scene_stress=scene_stress(scene),
        stiffness_number=stiffness_number(scene.particle_law, scene.dim, scene.diameter, pressure), particles=n,
        dt=dt, wall=wall, wall_friction=scene.wall_law.friction, protocol=protocol, particle_law=scene.particle_law,
        wall_law=scene.wall_law, density=scene.density, diameter=scene.diameter, dispersity=scene.dispersity,
        seed=scene.seed, wall_time=time.perf_counter() - start, message=message, steps=steps)


#: below this slip (at any load) the layer is said not to slide on the wall
MIN_SLIP = 0.8


def wall_message(wall: WallResult) -> str:
    """What to make of a wall result whose layer does not slide on the wall (slip < MIN_SLIP), or whose locus
    misses the origin; "" when neither."""
    slip = min(load.slip for load in wall.loads)
    if slip < MIN_SLIP:
        return (f"the layer does not slide on the wall (slip {slip:.2f}): the wall is about as rough as the material "
                "or rougher, the layer shears next to it, and φ_w is that layer's strength, not a property of the "
                "wall (Jenike's theory needs φ_w < φ)")
    if not wall.through_origin:
        return (f"the wall yield locus misses the origin (intercept {wall.intercept / 1e3:.3g} ± "
                f"{wall.intercept_error / 1e3:.2g} kPa): the loads did not reach the same sliding state")
    return ""


def _weighted(values, errors) -> tuple[float, float]:
    v, e = np.asarray(values, float), np.asarray(errors, float)
    if not np.all(np.isfinite(e) & (e > 0)):
        return float(v.mean()), float(np.max(e))
    w = 1.0 / e**2
    return float(np.sum(w * v) / np.sum(w)), float(1.0 / math.sqrt(np.sum(w)))


def check_protocol(p: Protocol) -> None:
    """Refuse a protocol outside its ranges (InvalidInput naming the option)."""
    if p.pressure is not None and not (math.isfinite(p.pressure) and p.pressure > 0):
        raise InvalidInput(f"pressure must be a positive number, got {p.pressure!r}")
    if not (0 < p.inertial_number <= MAX_INERTIAL_NUMBER):
        raise InvalidInput(f"inertial_number = {p.inertial_number:g} is outside (0, {MAX_INERTIAL_NUMBER:g}]: above "
                           "it the flow is not quasi-static (GDR MiDi 2004)")
    if not 0 < p.slow_factor < 1:
        raise InvalidInput(f"slow_factor must be in (0, 1), got {p.slow_factor:g}")
    if not (p.strain > 0 and p.slide > 0 and p.preshear_strain >= 0 and p.transient_strain >= 0):
        raise InvalidInput("strain and slide must be positive")
    if p.blocks < 2 or p.wall_blocks < 2:
        raise InvalidInput("blocks and wall_blocks must be at least 2 (the errors come from them)")
    if len(p.loads) < 2 or min(p.loads) <= 0:
        raise InvalidInput("loads: at least two positive normal loads are needed for the wall yield locus")
