"""What a DEM calibration found (hopper.dem.calibrate): the steady state at each shear rate, the wall loads and
the wall yield locus, the Calibration with its JSON (stresses in Pa inside, kPa in to_dict) and its text summary
(`format_calibration`, what `hopper dem calibrate` prints).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from hopper.dem.calibration_protocol import Protocol, quick_bias, seed_spread
from hopper.dem.contact import ContactLaw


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


def _g(x, fmt: str = ".3g") -> str:
    return "n/a" if x is None else format(x, fmt)


def format_calibration(r: dict) -> str:
    """The calibration for people, from its JSON (Calibration.to_dict, which has every number): what `hopper dem
    calibrate` prints."""
    fast, slow = r["rates"]
    agree = "the rates agree" if r["rates_agree"] else "THE RATES DISAGREE"
    lines = [
        f"φ (effective angle of internal friction)  {r['phi']:.2f} ± {r['phi_error']:.2f}°   (I = "
        f"{fast['inertial_number']:.3g}: {fast['phi']:.2f} ± {fast['phi_error']:.2f}°; I = "
        f"{slow['inertial_number']:.3g}: {slow['phi']:.2f} ± {slow['phi_error']:.2f}°; {agree})",
    ]
    wall = r["wall"]
    if wall is not None:
        origin = "passes through the origin" if wall["through_origin"] else "does NOT pass through the origin"
        slips = ", ".join(f"{w['slip']:.2f}" for w in wall["loads"])
        lines.append(
            f"φ_w (wall friction angle)                 {wall['phi_w']:.2f} ± {wall['phi_w_error']:.2f}°   (bound "
            f"arctan μ_w = {r['phi_w_bound']:.2f}°; wall yield locus τ_w = a + b σ_w: b = {wall['fit_slope']:.4f} "
            f"± {wall['fit_slope_error']:.2g}, a = {wall['fit_intercept']:.3g} ± {wall['fit_intercept_error']:.2g} "
            f"kPa, {origin}; slip {slips})")
        loads = "; ".join(f"{w['wall_normal_stress']:.4g} kPa: τ_w/σ_w = {w['friction_ratio']:.4f} ± "
                          f"{w['friction_ratio_error']:.2g}" for w in wall["loads"])
        lines.append(f"wall loads                                {loads}")
    lines += [
        f"bulk density (steady flow)                {r['bulk_density']:.4g} ± {r['bulk_density_error']:.2g} kg/m³  "
        f"(solid fraction {r['solid_fraction']:.4f} ± {r['solid_fraction_error']:.2g}"
        f"{', area fraction of discs per unit depth' if r['dimension'] == 2 else ''})",
        f"stress state (I = {fast['inertial_number']:.3g})                σ_xy/σ_yy = {fast['stress_ratio']:.4f} ± "
        f"{fast['stress_ratio_error']:.2g}; major principal axis {fast['principal_angle']:.1f}° from the flow "
        f"(45° if coaxial); (σ_xx − σ_yy)/σ_yy = {fast['normal_stress_difference']:.3f}"
        + (f"; b = (σ_2 − σ_3)/(σ_1 − σ_3) = {_g(fast['intermediate'], '.2f')}" if r["dimension"] == 3 else ""),
        f"cell                                      {r['particles']} {'discs' if r['dimension'] == 2 else 'spheres'}"
        f", P = {r['pressure']:.4g} kPa ({r['pressure_source']}), stiffness number κ = {r['stiffness_number']:.3g}, "
        f"dt = {r['dt']:.3g} s",
        f"run                                       {r['steps']} steps, {r['wall_time']:.0f} s wall; errors: "
        f"{r['error_method']}",
    ]
    if r["message"]:
        lines.append(f"note                                      {r['message']}")
    return "\n".join(lines)
