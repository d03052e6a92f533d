"""What a DEM calibration does (hopper.dem.calibrate): its Protocol, the quick one (`--quick`), the checks of its
ranges, and what is known of its repeatability (the spread of φ over fill seeds and the quick protocol's bias,
measured: DEM results, docs/reference.md §13.4).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace

from hopper.errors import InvalidInput

# Protocol constants: conventions of this package (none is a literature value unless its source is named)
#: the largest inertial number of a quasi-static measurement (GDR MiDi 2004, Eur. Phys. J. E 14, 341, §3.2: μ_eff
#: "remains approximately shear rate independent in the quasi-static regime (I < 10⁻³)" [S-exc])
MAX_INERTIAL_NUMBER = 1.0e-3
#: the second rate is this fraction of the first
SLOW_FACTOR = 0.5
#: the cell is first sheared at this inertial number to reach a steady state cheaply
PRESHEAR_INERTIAL_NUMBER = 1.0e-2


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
