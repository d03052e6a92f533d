"""The cells of a DEM calibration (hopper.dem.calibrate) and what is done in them: the Lees–Edwards cell compacted
isotropically and sheared at constant normal stress (φ), the layer on a flat wall compacted under the piston and
slid along it at several loads (φ_w), each in chunks between which progress is told and Ctrl-C acted on. The cells
are hopper.dem.shearcell's; the protocol constants below are conventions of this package.
"""
from __future__ import annotations

import math
from typing import Callable

import numpy as np

from hopper.dem import shearcell as S
from hopper.dem.calibration_maps import fit_wall_locus, jenike_angle, mean_error, passes_through_origin, stiffness_number
from hopper.dem.calibration_protocol import PRESHEAR_INERTIAL_NUMBER, Protocol
from hopper.dem.calibration_results import RateResult, WallLoad, WallResult
from hopper.dem.scene import Scene
from hopper.errors import InvalidInput, SolverFailure

#: compaction closes the cell at most at this strain rate, as an inertial number
COMPACTION_INERTIAL_NUMBER = 1.0e-2
#: the normal-stress servo relaxes a stress error over this many binary collision times
SERVO_COLLISIONS = 10.0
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
#: chunk of steps between checks during compaction
CHUNK = 1000


def _radii(scene: Scene, n: int, rng: np.random.Generator) -> np.ndarray:
    u = rng.uniform(-1.0, 1.0, n) if scene.dispersity > 0 else np.zeros(n)
    return 0.5 * scene.diameter * (1.0 + scene.dispersity * u)


def _volumes(dim: int, r: np.ndarray) -> float:
    return float(np.sum(np.pi * r**2 if dim == 2 else 4.0 / 3.0 * np.pi * r**3))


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
    _compact(cell, S.ISOTROPIC, pressure, gain, cap, int(compaction_limit(compaction_strain(dim, True), tg, dt)),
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
    phi, phi_e = mean_error([a["phi"] for a in angles])
    mu, mu_e = mean_error([a["stress_ratio"] for a in angles])
    nu, nu_e = mean_error([b["solid_fraction"] for b in blocks])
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
    _compact(cell, S.AXIAL, load, gain, cap, int(compaction_limit(compaction_strain(dim, False), tg, dt)), counter,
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
        t_mean, t_err = mean_error(tau)
        r_mean, r_err = mean_error(ratio)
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


def compaction_strain(dim: int, bulk: bool) -> float:
    """The logarithmic strain that closes a cell from INITIAL_SOLID_FRACTION to DENSE_SOLID_FRACTION: the bulk cell
    shrinks along every axis (ln(L_0/L) = ln(ν_dense/ν_0)/dim), the wall cell along its height only."""
    strain = math.log(DENSE_SOLID_FRACTION[dim] / INITIAL_SOLID_FRACTION[dim])
    return strain / dim if bulk else strain


def compaction_limit(closing_strain: float, tg: float, dt: float) -> float:
    """Most steps a compaction may take before it fails (SolverFailure): COMPACTION_STEPS_FACTOR times the steps
    of closing the cell by `closing_strain` at the capped rate COMPACTION_INERTIAL_NUMBER / tg (tg = d √(ρ_s/P),
    the inertial time), plus 50 chunks. A float: a refused protocol may plan more steps than an integer holds."""
    return COMPACTION_STEPS_FACTOR * closing_strain * tg / COMPACTION_INERTIAL_NUMBER / dt + 50 * CHUNK
