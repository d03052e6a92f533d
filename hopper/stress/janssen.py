"""Janssen's stresses in a vertical bin section above a hopper.

Slice balance [D] (derived here; the same closed form as EN 1991-4 eqs. 5.1-5.6 as coded in two public
implementations, docs/reference.md §6.4 [C]; the method is Janssen's, 1895, Z. Ver. dt. Ing. 39 [R for the citation]).
A horizontal slice of the bin, cross-section A and wetted perimeter U, at depth z below a flat free surface
carries the mean vertical stress sigma_v; the wall carries p_h = K sigma_v and the friction tau_w = mu p_h:

    A d(sigma_v)/dz = rho_b g A - mu K sigma_v U
    sigma_v(z) = rho_b g z0 (1 - exp(-z/z0)),   z0 = A / (K mu U),   sigma_v(0) = 0
    p_h(z) = K sigma_v -> rho_b g A / (mu U)  as z -> infinity;   p_h ~ K rho_b g z  for z << z0

A/U = D/4 for a circular bin of diameter D; A/U = B/2 for a plane bin of width B (per unit length, two walls).
Stresses in Pa, lengths in m, density in kg/m^3. Filling (static) pressures: no discharge magnifiers, no patch loads.
"""
import math
import sys
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hopper.defaults import GRAVITY
from hopper.errors import InvalidInput
from hopper.validation import finite, positive


def _exprel(x: float) -> float:
    if abs(x) < sys.float_info.epsilon:
        return 1.0
    if x > 717.0:
        return math.inf
    try:
        return math.expm1(x) / x
    except OverflowError:  # e^x beyond the largest float: C's expm1 gives inf there
        return math.inf


def exprel(x: ArrayLike) -> NDArray[np.float64]:
    """(e^x − 1)/x, 1 at x = 0, elementwise [-]: scipy.special.exprel's definition (1 for |x| below the machine
    epsilon, inf above x = 717, else expm1(x)/x with the C library's expm1, scipy/special/special/exprel.h), equal
    to it bit for bit (tests/stress/test_janssen.py), without importing scipy.special (half a second of start-up)."""
    x = np.asarray(x, dtype=float)
    return np.array([_exprel(v) for v in x.ravel().tolist()]).reshape(x.shape)


SECTIONS = ("circular", "plane")

JAKY_SOURCE = (
    "Jaky (1944) at-rest ratio K0 = 1 - sin(phi) [S]: the formula as read in the abstract of ASTM paper STP28745S "
    "('the Jaky equation K0 = 1 - sin phi'), the attribution to Jaky (1944) in Michalowski (2005), J. Geotech. "
    "Geoenviron. Eng. 131(11), 1429, doi:10.1061/(ASCE)1090-0241(2005)131:11(1429)"
)
"""Source of the default lateral pressure ratio. EN 1991-4's K = 1.1 (1 - sin phi_i) is only recalled [R], not used."""


def jaky_lateral_ratio(phi: float) -> float:
    """Jaky's at-rest lateral pressure ratio K0 = 1 - sin(phi) (phi in degrees); source: JAKY_SOURCE."""
    return 1.0 - math.sin(math.radians(phi))


@dataclass(frozen=True)
class JanssenBin:
    """A vertical bin section filled with a cohesionless bulk solid (Janssen's slice model, see module docstring).

    section: "circular" (width = diameter D) or "plane" (width = B, per unit length);
    lateral_ratio K = p_h / sigma_v; wall_friction mu = tan(phi_w); lateral_ratio_source says where K came from.
    """

    section: str
    width_m: float
    density_kg_m3: float
    lateral_ratio: float
    wall_friction: float
    lateral_ratio_source: str

    def __post_init__(self) -> None:
        if self.section not in SECTIONS:
            raise InvalidInput(f"section must be one of {', '.join(SECTIONS)}, got {self.section!r}")
        positive("bin_width", self.width_m, " m")
        positive("density", self.density_kg_m3, " kg/m³")
        positive("lateral_ratio", self.lateral_ratio)
        if finite("wall_friction", self.wall_friction) < 0.0:
            raise InvalidInput(f"wall_friction = {self.wall_friction:g} must not be negative")

    @property
    def hydraulic_radius_m(self) -> float:
        """A/U in m: D/4 (circular) or B/2 (plane, two walls per unit length)."""
        return self.width_m / (4.0 if self.section == "circular" else 2.0)

    @property
    def characteristic_depth_m(self) -> float:
        """Janssen depth z0 = A/(K mu U) in m (infinite for a frictionless wall)."""
        decay = self.lateral_ratio * self.wall_friction / self.hydraulic_radius_m
        return math.inf if decay == 0.0 else 1.0 / decay

    @property
    def asymptotic_wall_normal_pa(self) -> float:
        """Deep-bin wall pressure p_h(inf) = rho_b g A/(mu U) in Pa (infinite for a frictionless wall)."""
        return self.lateral_ratio * self.density_kg_m3 * GRAVITY * self.characteristic_depth_m

    def vertical_stress_pa(self, depth_m: ArrayLike) -> NDArray[np.float64]:
        """Mean vertical stress sigma_v(z) = rho_b g z (1 - exp(-z/z0))/(z/z0) in Pa; z >= 0 in m."""
        z = np.asarray(depth_m, dtype=float)
        decay = self.lateral_ratio * self.wall_friction / self.hydraulic_radius_m
        return self.density_kg_m3 * GRAVITY * z * exprel(-decay * z)

    def wall_normal_pa(self, depth_m: ArrayLike) -> NDArray[np.float64]:
        """Wall normal (horizontal) pressure p_h = K sigma_v in Pa."""
        return self.lateral_ratio * self.vertical_stress_pa(depth_m)

    def wall_shear_pa(self, depth_m: ArrayLike) -> NDArray[np.float64]:
        """Wall friction traction tau_w = mu p_h in Pa."""
        return self.wall_friction * self.wall_normal_pa(depth_m)
