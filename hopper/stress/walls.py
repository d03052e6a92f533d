"""Wall stresses of a hopper under a vertical bin section: radial field, slice method, Janssen, switch stress.

Geometry (docs/reference.md §1): heights y are vertical distances above the (virtual) hopper apex; a wall point at height y
lies at slant distance r = y / cos(alpha) from the apex (alpha = half-angle). The hopper (a cone of outlet diameter
d_o under a circular bin of diameter D, or a wedge of slot width b under a plane bin of width B) runs from the outlet
at y_o = (d_o/2)/tan(alpha) to the transition at y_t = (D/2)/tan(alpha); the bin of height H runs from y_t to y_t + H.

Models (each named in the result's `methods`, with its equation, source and caveats):

* hopper, radial stress field (docs/reference.md §2.4 [D]): sigma_n = rho_b g r N_w, tau_w = sigma_n tan(phi_w), with
  N_w = field.wall_normal from `hopper.stress.radial.solve_radial_field`;
* hopper, slice method (docs/reference.md §5 [S]/[D]) with the passive wall ratio F (docs/reference.md §6.2 [D]) and Janssen's
  vertical stress at the transition as the surcharge (`hopper.stress.slice`);
* hopper, slice method with the radial field's own ratio F_radial = sigma_n / sigma_v,mean (derived in
  `hopper.stress.slice` [D]): the radial field far below the transition, plus the surcharge;
* hopper, filling: the slice method with EN 1991-4's filling ratio F_f and its effective wall friction mu_heff
  (docs/reference.md §6.4 [C], `hopper.stress.slice.filling_wall_ratio`): the load of the filled, not yet flowing
  hopper, which governs near the outlet where the discharge (passive) profile is lower; in a shallow hopper (EN's
  test) the load of discharge too;
* bin, Janssen (`hopper.stress.janssen`), lateral ratio K from Jaky unless given;
* switch stress = F x Janssen's sigma_v at the transition (the passive wall stress just below the transition, where
  the passive slice solution starts); the same with F_radial is reported beside it as switch_stress_radial_kpa.

Stresses are reported in kPa, lengths in m, angles in degrees.
"""
import math
from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hopper.errors import InvalidInput
from hopper.stress.janssen import GRAVITY, JAKY_SOURCE, JanssenBin, jaky_lateral_ratio
from hopper.stress.radial import solve_radial_field_checked
from hopper.stress.slice import (HopperSlice, effective_wall_friction, filling_wall_ratio, passive_wall_ratio_checked,
                                 radial_wall_ratio, steep_hopper)
from hopper.validation import (MAX_ROWS, bulk_density, count, finite, friction_pair, geometry as check_geometry,
                               half_angle as half_angle_check, in_open_range, length)

BIN_SECTION = {"cone": "circular", "wedge": "plane"}
"""The vertical bin above each hopper geometry: a circular bin over a cone, a plane bin over a wedge."""

METHODS = {
    "hopper_radial": {
        "equation": "sigma_n = rho_b g r N_w, tau_w = sigma_n tan(phi_w), r = h / cos(half_angle)",
        "source": "Jenike radial stress field, docs/reference.md §2.4 [D]; N_w from hopper.stress.radial",
        "caveats": "asymptotic flowing (passive) state near the apex: it ignores the surcharge from the bin and "
                   "the stress-free outlet, so it underestimates near the transition under a tall bin and "
                   "overestimates at the outlet",
    },
    "hopper_slice": {
        "equation": "d(sigma_v)/dy = -rho_b g + (n/y) sigma_v, n = k [F (1 + mu cot alpha) - 1] (k = 2 cone, "
                    "1 wedge), sigma_v(y_t) = Janssen sigma_v; sigma_n = F sigma_v, tau_w = mu sigma_n",
        "source": "Walker-type slice equation, docs/reference.md §5 (Tardos §4 [S], re-derived [D]); "
                  "F = passive wall ratio, docs/reference.md §6.2 [D]",
        "caveats": "F relates sigma_n to the vertical stress at the wall but is applied to the section mean "
                   "(distribution factor 1); equals EN 1991-4's discharge hopper form for cones (S = 2, "
                   "docs/reference.md §6.4 [C]); for wedges the slice derivation's n (ending in -1) is used, not EN's "
                   "S = 1 form, which is unverified",
    },
    "hopper_radial_slice": {
        "equation": "the slice equation with F_radial = N_w / (c cos alpha), c = [k N_w (1 + mu cot alpha)/cos alpha "
                    "- 1]/(k + 1) the radial field's sigma_v,mean/(rho_b g y); sigma_v(y_t) = Janssen sigma_v",
        "source": "derived here [D] from the slice balance (exact equilibrium) and the radial field; checked "
                  "against a quadrature of the field's vertical stress (tests/stress/test_walls.py)",
        "caveats": "assumes the radial field's cross-section distribution of stress holds up to the transition, "
                   "where the bin's (Janssen, active) state meets the hopper and it is least likely",
    },
    "hopper_filling": {
        "equation": "the slice equation with F_f = 1 - b/(1 + tan(alpha)/mu_heff), b = 0.2, so n = k (1 - b) mu_heff "
                    "cot(alpha); mu_heff = tan(phi_w) in a steep hopper (tan(alpha) < (1 - K)/(2 tan(phi_w))), "
                    "(1 - K)/(2 tan(alpha)) in a shallow one; sigma_v(y_t) = Janssen sigma_v; tau_w = mu_heff sigma_n",
        "source": "EN 1991-4:2006 §6.3.2 (filling) and eq. 6.26 (shallow mu_heff) as coded in GitHub "
                  "keipalahniuk/silo-calcs and sthanhe/engMan, docs/reference.md §6.4 [C]",
        "caveats": "b = 0.2 is the standard's empirical constant; no bottom-load magnifier (C_b = 1); the bin's K "
                   "sets the steep-hopper test; for wedges the slice form n = (1 - b) mu_heff cot(alpha) (k = 1), "
                   "1 above EN's general form with S = 1, which is unverified (docs/reference.md §6.4)",
    },
    "bin_janssen": {
        "equation": "sigma_v = rho_b g z0 (1 - exp(-z/z0)), z0 = A/(K mu U), p_h = K sigma_v, tau_w = mu p_h; "
                    "A/U = D/4 (circular), B/2 (plane)",
        "source": "Janssen's slice balance, derived [D]; same as EN 1991-4 eqs. 5.1-5.6 as coded (docs/reference.md §6.4 "
                  "[C]); K: " + JAKY_SOURCE + " unless given",
        "caveats": "filling pressures under a flat free surface; no discharge magnifiers (EN C_h, C_w) or patch "
                   "loads; the bin wall friction is taken as the hopper's, mu = tan(phi_w); Jaky's K0 is a "
                   "geotechnical at-rest ratio; EN 1991-4's K = 1.1 (1 - sin phi_i) is only recalled [R], not used",
    },
    "switch": {
        "equation": "sigma_n,switch = F sigma_v,Janssen(z = H_bin); switch_stress_radial uses F_radial",
        "source": "passive wall ratio F, docs/reference.md §6.2 [D], applied to Janssen's sigma_v at the transition; for "
                  "cones the same as EN 1991-4's discharge hopper pressure p_ne at the transition with C_b = 1 and "
                  "mu_heff = tan(phi_w) (docs/reference.md §6.4 [C])",
        "caveats": "assumes the passive (flowing) state reaches the transition and that the vertical stress at "
                   "the wall equals Janssen's cross-section mean; Walters' (1973) switch theory is not "
                   "available (docs/reference.md §6.5 [N])",
    },
}

SWITCH_METHOD = ("switch: passive wall ratio F (docs/reference.md §6.2 [D]) × Janssen σ_v at the transition; hopper "
                 "wall: radial stress field (docs/reference.md §2.4 [D]) and slice method (docs/reference.md §5 [D]) "
                 "in discharge, the slice method with EN 1991-4's F_f in filling (docs/reference.md §6.4 [C]); bin: "
                 "Janssen")


def radial_wall_stress_pa(wall_normal: float, density_kg_m3: float, half_angle: float,
                          height_m: ArrayLike) -> NDArray[np.float64]:
    """Radial-field wall normal stress sigma_n = rho_b g r N_w in Pa at heights y (m) above the apex.

    wall_normal: N_w = sigma_n / (rho_b g r) of the radial field; r = y / cos(half_angle) (half-angle in degrees).
    docs/reference.md §2.4 [D]. Linear in r: the radial field has no length scale.
    """
    slant = np.asarray(height_m, dtype=float) / math.cos(math.radians(half_angle))
    return density_kg_m3 * GRAVITY * slant * wall_normal


@dataclass(frozen=True)
class WallLoads:
    """Wall stresses along a hopper and the bin above it (module docstring); stresses in kPa, lengths in m.

    heights_m runs from the outlet up to the bin top: `rows` hopper rows (outlet to transition) then `rows` bin
    rows (transition to top), so the transition height appears twice, once per region (the stress jumps there).
    Each profile is the named hopper model in the hopper rows and Janssen in the bin rows:
    wall_normal_kpa / wall_shear_kpa: radial field; slice_*: slice method with the passive F;
    radial_slice_*: slice method with the radial field's F_radial; filling_*: the slice method with EN 1991-4's
    filling ratio F_f. steep: EN 1991-4's steep-hopper test; caveats: what the discharge profiles assume that this
    hopper may not give (a shallow hopper, a wedge beyond Jenike's plane-flow line).
    """

    geometry: str
    phi: float
    phi_w: float
    half_angle: float
    outlet_m: float
    bin_width_m: float
    bin_height_m: float
    density_kg_m3: float
    wall_normal_coefficient: float
    wall_shear_coefficient: float
    janssen: JanssenBin
    passive_slice: HopperSlice
    radial_slice: HopperSlice
    filling_slice: HopperSlice
    steep: bool
    caveats: tuple[str, ...]
    heights_m: NDArray[np.float64]
    region: tuple[str, ...]
    wall_normal_kpa: NDArray[np.float64]
    wall_shear_kpa: NDArray[np.float64]
    slice_wall_normal_kpa: NDArray[np.float64]
    slice_wall_shear_kpa: NDArray[np.float64]
    radial_slice_wall_normal_kpa: NDArray[np.float64]
    radial_slice_wall_shear_kpa: NDArray[np.float64]
    filling_wall_normal_kpa: NDArray[np.float64]
    filling_wall_shear_kpa: NDArray[np.float64]

    @property
    def outlet_height_m(self) -> float:
        """Height of the outlet above the virtual apex."""
        return float(self.heights_m[0])

    @property
    def transition_height_m(self) -> float:
        """Height of the hopper-bin transition above the apex (where the switch stress acts)."""
        return self.passive_slice.transition_height_m

    @property
    def hopper_height_m(self) -> float:
        """Vertical height of the hopper, outlet to transition."""
        return self.transition_height_m - self.outlet_height_m

    @property
    def transition_vertical_pa(self) -> float:
        """Janssen's mean vertical stress at the bottom of the bin (the hopper's surcharge), Pa."""
        return self.passive_slice.surcharge_pa

    @property
    def switch_stress_kpa(self) -> float:
        """Switch stress F x sigma_v,Janssen at the transition (kPa), F the passive wall ratio."""
        return self.passive_slice.wall_ratio * self.transition_vertical_pa / 1e3

    @property
    def switch_stress_radial_kpa(self) -> float:
        """The same with the radial field's ratio F_radial (kPa)."""
        return self.radial_slice.wall_ratio * self.transition_vertical_pa / 1e3

    @property
    def bin_wall_normal_at_transition_kpa(self) -> float:
        """Janssen's wall pressure K sigma_v at the bottom of the bin (kPa)."""
        return self.janssen.lateral_ratio * self.transition_vertical_pa / 1e3

    @property
    def distribution_factor(self) -> float:
        """F_radial / F: the radial field's vertical stress at the wall over its section mean (the factor the passive
        slice method sets to 1)."""
        return self.radial_slice.wall_ratio / self.passive_slice.wall_ratio

    def _janssen_depth(self) -> dict:
        """Janssen's depth z0 (m) and deep-bin wall pressure (kPa), or null with the reason for a frictionless wall."""
        if self.janssen.wall_friction == 0.0:
            return {"characteristic_depth": None, "janssen_asymptote": None, "janssen_asymptote_reason": (
                "a frictionless wall (φ_w = 0) carries no weight: no Janssen depth z0 and no asymptote, the bin "
                "pressure grows hydrostatically, K ρ_b g z")}
        return {"characteristic_depth": self.janssen.characteristic_depth_m,
                "janssen_asymptote": self.janssen.asymptotic_wall_normal_pa / 1e3}

    def to_dict(self) -> dict:
        """JSON-ready result under the JSON vocabulary (hopper.units): lengths in m, stresses in kPa, the profiles,
        the switch stress, the coefficients and the methods used."""
        bin_key = "bin_diameter" if self.geometry == "cone" else "bin_width"
        return {
            "model": "wall loads",
            "geometry": self.geometry,
            "phi": self.phi,
            "phi_w": self.phi_w,
            "half_angle": self.half_angle,
            "outlet": self.outlet_m,
            bin_key: self.bin_width_m,
            "bin_height": self.bin_height_m,
            "hopper_height": self.hopper_height_m,
            "outlet_height": self.outlet_height_m,
            "transition_height": self.transition_height_m,
            "density": self.density_kg_m3,
            "heights": self.heights_m,
            "region": list(self.region),
            "wall_normal_stress": self.wall_normal_kpa,
            "wall_shear_stress": self.wall_shear_kpa,
            "slice_wall_normal_stress": self.slice_wall_normal_kpa,
            "slice_wall_shear_stress": self.slice_wall_shear_kpa,
            "radial_slice_wall_normal_stress": self.radial_slice_wall_normal_kpa,
            "radial_slice_wall_shear_stress": self.radial_slice_wall_shear_kpa,
            "filling_wall_normal_stress": self.filling_wall_normal_kpa,
            "filling_wall_shear_stress": self.filling_wall_shear_kpa,
            "switch_stress": self.switch_stress_kpa,
            "switch_stress_radial": self.switch_stress_radial_kpa,
            "bin_wall_normal_at_transition": self.bin_wall_normal_at_transition_kpa,
            "transition_vertical_stress": self.transition_vertical_pa / 1e3,
            "wall_normal": self.wall_normal_coefficient,
            "wall_shear": self.wall_shear_coefficient,
            "wall_ratio": self.passive_slice.wall_ratio,
            "slice_exponent": self.passive_slice.exponent,
            "slice_wall_normal": self.passive_slice.radial_wall_normal_coefficient,
            **({} if self.passive_slice.radial_wall_normal_coefficient is not None else {"slice_wall_normal_reason": (
                f"the slice exponent n = {self.passive_slice.exponent:.4g} ≤ 1: the y^n term dominates far below the "
                "transition, so the slice solution has no part proportional to r to compare with N_w")}),
            "radial_wall_ratio": self.radial_slice.wall_ratio,
            "radial_slice_exponent": self.radial_slice.exponent,
            "distribution_factor": self.distribution_factor,
            "filling_wall_ratio": self.filling_slice.wall_ratio,
            "filling_slice_exponent": self.filling_slice.exponent,
            "effective_wall_friction": self.filling_slice.wall_friction,
            "steep_hopper": self.steep,
            "caveats": list(self.caveats),
            "lateral_ratio": self.janssen.lateral_ratio,
            "lateral_ratio_source": self.janssen.lateral_ratio_source,
            **self._janssen_depth(),
            "method": SWITCH_METHOD,
            "methods": METHODS,
        }


def outlet_from_hopper_height(hopper_height_m: float, bin_width_m: float, half_angle: float) -> float:
    """Outlet size d_o = D - 2 H_h tan(alpha) (m) of a hopper of vertical height H_h under a bin of width D."""
    hopper_height_m = length("hopper_height", hopper_height_m)
    bin_width_m = length("bin_width", bin_width_m)
    tan_alpha = math.tan(math.radians(half_angle_check(half_angle)))
    outlet = bin_width_m - 2.0 * hopper_height_m * tan_alpha
    if outlet <= 0.0:
        full = bin_width_m / (2.0 * tan_alpha)
        raise InvalidInput(f"hopper_height = {hopper_height_m:g} m leaves no outlet: the walls meet at {full:.4g} m")
    return outlet


def wall_loads(phi: float, phi_w: float, half_angle: float, geometry: str, outlet_m: float, bin_width_m: float,
               bin_height_m: float, density_kg_m3: float, rows: int = 11,
               lateral_ratio: float | None = None) -> WallLoads:
    """Wall normal and shear stresses of a hopper (radial field and slice method) and the bin above it (Janssen).

    phi, phi_w, half_angle in degrees; geometry "cone" (circular bin of diameter bin_width_m, outlet diameter
    outlet_m) or "wedge" (plane bin of width bin_width_m, slot width outlet_m); bin_height_m: height of the vertical
    section; density_kg_m3: bulk density; rows: heights per region (2 to MAX_ROWS); lateral_ratio: Janssen's K, default
    Jaky's 1 - sin(phi). Raises InvalidInput for bad input and NoRadialField beyond the radial field's limit.
    """
    geometry = check_geometry(geometry)
    phi, phi_w = friction_pair(phi, phi_w)
    half_angle = half_angle_check(half_angle)
    outlet_m = length("outlet", outlet_m)
    bin_width_m = length("bin_width", bin_width_m)
    if outlet_m >= bin_width_m:
        raise InvalidInput(f"outlet = {outlet_m:g} m must be smaller than the bin width {bin_width_m:g} m")
    bin_height_m = length("bin_height", bin_height_m)
    density_kg_m3 = bulk_density(density_kg_m3)
    rows = count("rows", rows, 2, MAX_ROWS)
    if lateral_ratio is not None:
        lateral_ratio = in_open_range("lateral_ratio", lateral_ratio, 0.0, 10.0)
    return wall_loads_checked(phi, phi_w, half_angle, geometry, outlet_m, bin_width_m, bin_height_m, density_kg_m3,
                              rows, lateral_ratio)


def wall_loads_checked(phi: float, phi_w: float, half_angle: float, geometry: str, outlet_m: float,
                       bin_width_m: float, bin_height_m: float, density_kg_m3: float, rows: int = 11,
                       lateral_ratio: float | None = None) -> WallLoads:
    """`wall_loads` of inputs already checked as it checks them (a hopper.scene.DesignScene's values, read within
    the same ranges of hopper.validation): no check is repeated on the design's path."""
    field = solve_radial_field_checked(phi, phi_w, half_angle, geometry=geometry, rtol=1e-10)
    wall_normal = finite("wall_normal", field.wall_normal)
    filled = filling_loads_checked(phi, phi_w, half_angle, geometry, outlet_m, bin_width_m, bin_height_m,
                                   density_kg_m3, rows, lateral_ratio)
    janssen, y_hopper, y_transition = filled.janssen, filled.heights_m, filled.filling_slice.transition_height_m

    def hopper_slice(wall_ratio: float) -> HopperSlice:
        return replace(filled.filling_slice, phi_w=phi_w, wall_ratio=wall_ratio)

    passive = hopper_slice(passive_wall_ratio_checked(phi, phi_w, half_angle))
    radial_slice = hopper_slice(radial_wall_ratio(wall_normal, phi_w, half_angle, geometry))
    bin_normal = filled.bin_wall_normal_pa

    def wall(hopper_normal_pa: NDArray[np.float64],
             mu: float = janssen.wall_friction) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """(sigma_n, tau_w) in kPa along the whole wall: the hopper model's (tau_w = mu sigma_n), then Janssen's."""
        normal = np.concatenate([hopper_normal_pa, bin_normal]) / 1e3
        shear = np.concatenate([mu * hopper_normal_pa, janssen.wall_friction * bin_normal]) / 1e3
        return normal, shear

    radial_n, radial_t = wall(radial_wall_stress_pa(wall_normal, density_kg_m3, half_angle, y_hopper))
    slice_n, slice_t = wall(passive.wall_normal_pa(y_hopper))
    hybrid_n, hybrid_t = wall(radial_slice.wall_normal_pa(y_hopper))
    filling_n, filling_t = wall(filled.hopper_wall_normal_pa, filled.filling_slice.wall_friction)
    return WallLoads(
        geometry=geometry, phi=phi, phi_w=phi_w, half_angle=half_angle, outlet_m=outlet_m,
        bin_width_m=bin_width_m, bin_height_m=bin_height_m, density_kg_m3=density_kg_m3,
        wall_normal_coefficient=wall_normal, wall_shear_coefficient=field.wall_shear,
        janssen=janssen, passive_slice=passive, radial_slice=radial_slice, filling_slice=filled.filling_slice,
        steep=filled.steep,
        caveats=discharge_caveats(phi, phi_w, half_angle, geometry, filled.steep, field.velocity_zero_angle),
        heights_m=np.concatenate([y_hopper, y_transition + bin_height_m - filled.bin_depths_m]),
        region=("hopper",) * rows + ("bin",) * rows,
        wall_normal_kpa=radial_n, wall_shear_kpa=radial_t, slice_wall_normal_kpa=slice_n, slice_wall_shear_kpa=slice_t,
        radial_slice_wall_normal_kpa=hybrid_n, radial_slice_wall_shear_kpa=hybrid_t,
        filling_wall_normal_kpa=filling_n, filling_wall_shear_kpa=filling_t,
    )


@dataclass(frozen=True)
class FillingLoads:
    """The filling load of a hopper and its bin, which needs no radial field (funnel flow has none): Janssen's bin,
    the slice method with EN 1991-4's F_f below it (hopper.stress.slice.filling_wall_ratio), `rows` heights (m)
    above the apex from the outlet to the transition and `rows` bin depths (m) from the bin's bottom to its top,
    the wall normal stress (Pa) at each, and EN's steep-hopper test."""

    janssen: JanssenBin
    filling_slice: HopperSlice
    steep: bool
    heights_m: NDArray[np.float64]
    bin_depths_m: NDArray[np.float64]

    @property
    def hopper_wall_normal_pa(self) -> NDArray[np.float64]:
        """sigma_n = F_f sigma_v along the hopper (Pa)."""
        return self.filling_slice.wall_normal_pa(self.heights_m)

    @property
    def bin_wall_normal_pa(self) -> NDArray[np.float64]:
        """Janssen's K sigma_v along the bin (Pa)."""
        return self.janssen.wall_normal_pa(self.bin_depths_m)


def filling_loads_checked(phi: float, phi_w: float, half_angle: float, geometry: str, outlet_m: float,
                          bin_width_m: float, bin_height_m: float, density_kg_m3: float, rows: int = 11,
                          lateral_ratio: float | None = None) -> FillingLoads:
    """The filling loads (FillingLoads) of inputs checked as `wall_loads` checks them; K Jaky's 1 - sin(phi) unless
    given. Angles in degrees, lengths in m, density in kg/m³."""
    if lateral_ratio is None:
        lateral_ratio, k_source = jaky_lateral_ratio(phi), JAKY_SOURCE
    else:
        k_source = "given by the user"
    tan_alpha = math.tan(math.radians(half_angle))
    y_transition = 0.5 * bin_width_m / tan_alpha
    janssen = JanssenBin(BIN_SECTION[geometry], bin_width_m, density_kg_m3, lateral_ratio,
                         math.tan(math.radians(phi_w)), k_source)
    mu_heff = effective_wall_friction(phi_w, half_angle, lateral_ratio)
    filling = HopperSlice(geometry, half_angle, math.degrees(math.atan(mu_heff)),
                          filling_wall_ratio(mu_heff, half_angle), density_kg_m3, y_transition,
                          float(janssen.vertical_stress_pa(bin_height_m)))
    return FillingLoads(janssen, filling, steep_hopper(phi_w, half_angle, lateral_ratio),
                        np.linspace(0.5 * outlet_m / tan_alpha, y_transition, rows),
                        np.linspace(bin_height_m, 0.0, rows))


def discharge_caveats(phi: float, phi_w: float, half_angle: float, geometry: str, steep: bool,
                      velocity_zero_angle: float | None = None) -> tuple[str, ...]:
    """What the discharge (passive and radial-field) profiles assume that this hopper may not give: a flowing wall.
    A radial field whose velocity vanishes inside the hopper (velocity_zero_angle, deg: the wall material is
    stagnant, docs/reference.md §2.5, which hopper design calls funnel flow in a cone); a shallow hopper by EN
    1991-4's test; a wedge beyond, or within the error of, Jenike's plane-flow line (its radial field exists beyond
    it, docs/reference.md §3.3; hopper.stress.jenike_chart.plane_flow_check)."""
    from hopper.errors import NoRadialField
    from hopper.stress.jenike_chart import plane_flow_check

    caveats = []
    if velocity_zero_angle is not None:
        caveats.append(f"the radial field's velocity vanishes at θ = {velocity_zero_angle:.2f}° inside the hopper: "
                       "the material next to the wall is stagnant (funnel flow in hopper design), so the discharge "
                       "profiles' flowing wall is not there; the filling profile still applies")
    if not steep:
        caveats.append("a shallow hopper by EN 1991-4's test tan(half-angle) ≥ (1 − K)/(2 tan φ_w): the wall "
                       "friction is only partly mobilised and the standard takes the filling load for discharge "
                       "too; the discharge profiles assume a wall the material slides along")
    if geometry == "wedge":
        try:
            caveats.extend(plane_flow_check(phi, phi_w, half_angle))
        except NoRadialField as exc:
            caveats.append(f"{exc}: the discharge profiles assume mass flow; the filling profile still applies")
    return tuple(caveats)
