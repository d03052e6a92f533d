"""Calibration of a DEM material for the radial stress field: its effective angle of internal friction φ (Jenike's
δ), its wall friction angle φ_w and its bulk density in steady flow, measured with the scene's own contact laws
(`hopper dem calibrate SCENE.toml`; docs/reference.md §13 writes the derivation out with its sources). This module
plans a calibration (its pressure, the checks of its work and memory) and runs it; what it does is
hopper.dem.calibration_protocol, its cells (on hopper.dem.shearcell's) hopper.dem.calibration_cells, the maps from a
stress to φ and from the wall loads to φ_w hopper.dem.calibration_maps, what it found hopper.dem.calibration_results.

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
from typing import Callable

from hopper.dem.budget import MAX_PARTICLE_STEPS, check_fits_memory, particle_bytes
from hopper.dem.calibration_cells import compaction_limit, compaction_strain, measure_phi, measure_phi_w
from hopper.dem.calibration_maps import (contact_overlap, pressure_for_stiffness, scene_stress, stiffness_number,
                                         time_step, weighted_mean)
from hopper.dem.calibration_protocol import PRESHEAR_INERTIAL_NUMBER, Protocol, check_protocol, quick_bias
from hopper.dem.calibration_results import Calibration, wall_message
from hopper.dem.history import row_width
from hopper.dem.scene import MAX_STATIC_OVERLAP, Scene
from hopper.dem.simulate import Interrupted, sigint_deferred
from hopper.errors import InvalidInput

#: the default pressure is the scene's stress level, raised where needed so that the stiffness number κ is at most
#: this (a unit of strain at I = 1e-3 costs about 20 √κ / I time steps)
MAX_STIFFNESS_NUMBER = 1000.0


def check_material(scene: Scene) -> None:
    """Refuse a material that cannot flow steadily: contacts that dissipate nothing (restitution 1, no damping rate,
    no friction, no rolling resistance) heat up under shear without end."""
    law = scene.particle_law
    damped = law.damping_rate is not None and law.damping_rate > 0 or law.damping_rate is None and law.restitution < 1
    if not damped and law.friction == 0 and law.rolling_friction == 0:
        raise InvalidInput("contact.restitution = 1 with contact.friction = 0: the contacts dissipate no energy, so "
                           "shearing heats the material without end and there is no steady flow to measure φ in; "
                           "give contact.restitution < 1 or a friction")


def default_pressure(scene: Scene) -> tuple[float, str]:
    """The scene's stress level, or the pressure of stiffness number MAX_STIFFNESS_NUMBER if that is higher."""
    p = scene_stress(scene)
    kappa = stiffness_number(scene.particle_law, scene.dim, scene.diameter, p)
    if kappa <= MAX_STIFFNESS_NUMBER:
        return p, "the scene's stress level (weight of the fill over the widest cross-section)"
    return (pressure_for_stiffness(scene.particle_law, scene.dim, scene.diameter, MAX_STIFFNESS_NUMBER),
            f"raised from the scene's stress level {p / 1e3:.3g} kPa (stiffness number {kappa:.3g}) to stiffness "
            f"number {MAX_STIFFNESS_NUMBER:g}, to bound the cost; give --pressure to choose")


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
    compact_bulk = compaction_limit(compaction_strain(scene.dim, True), tg, dt)
    compact_wall = compaction_limit(compaction_strain(scene.dim, False), tg, dt) if protocol.wall else 0.0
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
    hopper.dem.budget.particle_bytes with the cell's 64-bit neighbour indices and two wall-contact rows per particle
    (hopper.dem.shearcell), plus its cell list (three int64 per particle at most)."""
    dim = scene.dim
    n = float(max(protocol.bulk_count(dim), protocol.wall_count(dim) if protocol.wall else 0))
    width = row_width(scene.particle_law.rolling_friction > 0 or scene.wall_law.rolling_friction > 0)
    return n * (particle_bytes(n, dim, scene.d_max + scene.run["skin"], scene.d_min, 2, width, width,
                               index_bytes=8) + 3 * 8)


def check_memory(scene: Scene, protocol: Protocol) -> None:
    """Refuse a calibration whose cells need more than the share of the machine's memory a `dem run` may take
    (hopper.dem.budget.check_fits_memory)."""
    n = max(protocol.bulk_count(scene.dim), protocol.wall_count(scene.dim) if protocol.wall else 0)
    check_fits_memory(memory_estimate(scene, protocol), f"--particles: a shear cell of {n} particles")


def check_pressure(scene: Scene, pressure: float) -> None:
    """Refuse a pressure (Pa) that presses two mean particles together by more than MAX_STATIC_OVERLAP of the
    smallest diameter (contact_overlap under the mean contact force P d^(dim−1)), the limit a scene's fill obeys
    (hopper.dem.scene): deeper, the contact law no longer describes touching grains, and the cell's neighbour
    lists grow towards every pair."""
    law, d = scene.particle_law, scene.diameter
    overlap = contact_overlap(law, scene.dim, d, pressure)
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

    progress(steps, phase, particles) is called after every hopper.dem.calibration_cells.CHUNK steps. Ctrl-C is
    acted on there (a KeyboardInterrupt raised inside a compiled call would surface as a SystemError): Interrupted is
    raised."""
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
    phi, phi_e = weighted_mean([fast.phi, slow.phi], [fast.phi_error, slow.phi_error])
    nu, nu_e = weighted_mean([fast.solid_fraction, slow.solid_fraction],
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


