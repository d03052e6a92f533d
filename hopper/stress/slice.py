"""Wall stress ratios and the Walker-type slice solution for the stresses in a converging hopper.

Passive wall stress ratio, docs/reference.md §6.2 [D] (Mohr circle of a yielding wall element; the same expression is
EN 1991-4's F_e as coded in two public implementations, docs/reference.md §6.4 [C]):

    eps = phi_w + arcsin(sin phi_w / sin phi)                  (= 2 beta_w of the radial field, docs/reference.md §2.3)
    F   = sigma_n / sigma_v = (1 + sin phi cos eps) / (1 - sin phi cos(2 alpha + eps))     alpha = half-angle

Slice equation, docs/reference.md §5 (Tardos, "Stresses in Bins and Hoppers" §4 [S]; re-derived here [D]): for a horizontal
slice at height y above the apex, with sigma_n = F sigma_v and tau_w = mu sigma_n (mu = tan phi_w),

    d(sigma_v)/dy = -rho_b g + (n/y) sigma_v,     n = k [F (1 + mu cot alpha) - 1],   k = 2 cone, 1 wedge
    sigma_v(y) = rho_b g h/(n-1) [(y/h) - (y/h)^n] + sigma_vt (y/h)^n,    sigma_v(h) = sigma_vt (the surcharge)

(k is Tardos's m; this package's m is 1 for a cone and 0 for a wedge, so k = m + 1.) For cones this is EN 1991-4's
hopper form with S = 2 [D]; for wedges the slice derivation's "-1" is used, not the EN S = 1 form, which
docs/reference.md §6.4 marks as unverified.

Wall ratios: the passive F (discharge), the radial field's own F_radial, and EN 1991-4's filling ratio F_f with its
effective wall friction mu_heff and steep-hopper test (filling_wall_ratio, effective_wall_friction, steep_hopper;
docs/reference.md §6.4 [C]).

The slice balance is the exact vertical equilibrium of a slice when sigma_v is the cross-section mean of the
vertical stress; only the closure sigma_n = F sigma_v is an assumption. The passive F relates sigma_n to the vertical
stress *at the wall*, so using it with the mean sets Walker's distribution factor to 1. The radial stress field
(sigma = rho_b g r ...) has its own exact ratio [D, derived here; checked against a quadrature of the field's
sigma_zz over a horizontal section in tests/stress/test_walls.py]: with sigma_mean = rho_b g y c,
sigma_n = rho_b g y N_w / cos(alpha) and the slice balance,

    c = [k N_w (1 + mu cot alpha) / cos(alpha) - 1] / (k + 1),    F_radial = N_w / (c cos alpha)

and the slice solution with F_radial tends to the radial field's wall stress far below the transition (n - 1 = 1/c).
Stresses in Pa, lengths in m, angles in degrees at the public edge.
"""
import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hopper.errors import InvalidInput
from hopper.stress.janssen import GRAVITY, exprel
from hopper.validation import (finite, friction_pair, geometry as check_geometry, half_angle as half_angle_check,
                               in_open_range, positive, wall_friction as wall_friction_angle)

SLICE_FACTOR = {"cone": 2, "wedge": 1}
"""Tardos's m (docs/reference.md §5): 2 for the axisymmetric (cone) slice, 1 for the plane (wedge) slice."""


def passive_wall_ratio(phi: float, phi_w: float, half_angle: float) -> float:
    """Passive wall stress ratio F = sigma_n / sigma_v(at the wall) at a yielding hopper wall (docs/reference.md §6.2 [D]).

    phi: effective angle of internal friction, phi_w: wall friction angle, half_angle: hopper half-angle from the
    vertical; all in degrees. Dimensionless.
    """
    phi, phi_w = friction_pair(phi, phi_w)
    return passive_wall_ratio_checked(phi, phi_w, half_angle_check(half_angle))


def passive_wall_ratio_checked(phi: float, phi_w: float, half_angle: float) -> float:
    """`passive_wall_ratio` of angles already checked as it checks them (hopper.stress.walls.wall_loads_checked)."""
    alpha = math.radians(half_angle)
    sin_phi = math.sin(math.radians(phi))
    eps = math.radians(phi_w) + math.asin(math.sin(math.radians(phi_w)) / sin_phi)
    return (1.0 + sin_phi * math.cos(eps)) / (1.0 - sin_phi * math.cos(2.0 * alpha + eps))


FILLING_B = 0.2
"""EN 1991-4's empirical b of the filling hopper pressure ratio F_f (§6.3.2 as coded in GitHub
keipalahniuk/silo-calcs, sample/silo_calcs.py, and sthanhe/engMan, @Silo/Silo.m; docs/reference.md §6.4 [C])."""


def filling_wall_ratio(wall_friction: float, half_angle: float) -> float:
    """EN 1991-4's filling hopper pressure ratio F_f = sigma_n / sigma_v = 1 - b / (1 + tan(alpha) / mu_heff), b = 0.2
    (FILLING_B, docs/reference.md §6.4 [C]); 1 on a frictionless wall (mu_heff = 0). wall_friction: mu_heff, the
    wall friction the filling mobilises (effective_wall_friction); half_angle alpha in degrees. Dimensionless.

    With the slice equation's n = k [F (1 + mu cot alpha) - 1] it gives n = k (1 - b) mu cot alpha [D]: for a cone
    the filling exponent silo-calcs codes, S (1 - b) mu cot beta with S = 2; for a wedge the slice form, 1 above what
    EN's general form n = S (F mu cot beta + F) - 2 gives with S = 1 (docs/reference.md §6.4, unverified)."""
    if finite("wall_friction", wall_friction) < 0.0:
        raise InvalidInput(f"wall_friction = {wall_friction:g} must not be negative (it is mu_heff = tau_w/sigma_n)")
    if wall_friction == 0.0:
        return 1.0
    return 1.0 - FILLING_B / (1.0 + math.tan(math.radians(half_angle_check(half_angle))) / wall_friction)


def steep_hopper(phi_w: float, half_angle: float, lateral_ratio: float) -> bool:
    """EN 1991-4's steep-hopper test tan(alpha) < (1 - K) / (2 mu), mu = tan(phi_w) (docs/reference.md §6.4 [C]):
    a steep hopper's wall friction is fully mobilised; a shallow one's is not (effective_wall_friction). Angles in
    degrees, K the bin's lateral pressure ratio."""
    mu = math.tan(math.radians(wall_friction_angle(phi_w)))
    lateral_ratio, half_angle = in_open_range("lateral_ratio", lateral_ratio, 0.0, 10.0), half_angle_check(half_angle)
    return math.tan(math.radians(half_angle)) * 2.0 * mu < 1.0 - lateral_ratio


def effective_wall_friction(phi_w: float, half_angle: float, lateral_ratio: float) -> float:
    """EN 1991-4's mu_heff: tan(phi_w) in a steep hopper (steep_hopper); (1 - K) / (2 tan(alpha)) in a shallow one,
    where the wall friction is only partly mobilised (eq. 6.26 as coded in silo-calcs; docs/reference.md §6.4 [C]),
    never below 0 (a user's K ≥ 1, outside the standard's range). Angles in degrees; dimensionless."""
    if steep_hopper(phi_w, half_angle, lateral_ratio):
        return math.tan(math.radians(phi_w))
    return max(0.0, (1.0 - lateral_ratio) / (2.0 * math.tan(math.radians(half_angle))))


def radial_mean_vertical_coefficient(wall_normal: float, phi_w: float, half_angle: float, geometry: str) -> float:
    """c = sigma_v,mean / (rho_b g y) of a radial stress field with wall coefficient N_w (module docstring [D]).

    c = [k N_w (1 + mu cot alpha)/cos(alpha) - 1]/(k + 1), k = 2 cone, 1 wedge; angles in degrees.
    """
    k = SLICE_FACTOR[check_geometry(geometry)]
    alpha = math.radians(half_angle)
    mu = math.tan(math.radians(phi_w))
    return (k * wall_normal * (1.0 + mu / math.tan(alpha)) / math.cos(alpha) - 1.0) / (k + 1.0)


def radial_wall_ratio(wall_normal: float, phi_w: float, half_angle: float, geometry: str) -> float:
    """F_radial = sigma_n / sigma_v,mean of a radial stress field, N_w / (c cos alpha) (module docstring [D])."""
    c = radial_mean_vertical_coefficient(wall_normal, phi_w, half_angle, geometry)
    return wall_normal / (c * math.cos(math.radians(half_angle)))


@dataclass(frozen=True)
class HopperSlice:
    """Slice-method stresses in a conical or wedge hopper below a surcharge (see the module docstring).

    wall_ratio: F = sigma_n / sigma_v (e.g. passive_wall_ratio or radial_wall_ratio); transition_height_m: h, the
    apex-to-transition height; surcharge_pa: sigma_vt, the mean vertical stress delivered at y = h (e.g. Janssen's
    at the bottom of the bin); angles in degrees.
    """

    geometry: str
    half_angle: float
    phi_w: float
    wall_ratio: float
    density_kg_m3: float
    transition_height_m: float
    surcharge_pa: float

    def __post_init__(self) -> None:
        check_geometry(self.geometry)
        half_angle_check(self.half_angle)
        wall_friction_angle(self.phi_w)
        positive("wall_ratio", self.wall_ratio)
        positive("density", self.density_kg_m3, " kg/m³")
        positive("transition_height", self.transition_height_m, " m")
        if finite("surcharge", self.surcharge_pa) < 0.0:
            raise InvalidInput(f"surcharge = {self.surcharge_pa:g} Pa must not be negative")

    @property
    def wall_friction(self) -> float:
        """mu = tan(phi_w)."""
        return math.tan(math.radians(self.phi_w))

    @property
    def exponent(self) -> float:
        """n = k [F (1 + mu cot alpha) - 1], k = 2 cone, 1 wedge."""
        cot = 1.0 / math.tan(math.radians(self.half_angle))
        return SLICE_FACTOR[self.geometry] * (self.wall_ratio * (1.0 + self.wall_friction * cot) - 1.0)

    @property
    def radial_wall_normal_coefficient(self) -> float | None:
        """sigma_n / (rho_b g r) of the slice solution far below the transition with no surcharge, F cos(alpha)/(n-1)
        (the y^1 term of the closed form), for comparison with the radial field's N_w; None when n <= 1, where the
        y^n term dominates and the slice solution has no part proportional to r."""
        n = self.exponent
        return self.wall_ratio * math.cos(math.radians(self.half_angle)) / (n - 1.0) if n > 1.0 else None

    def vertical_stress_pa(self, height_m: ArrayLike) -> NDArray[np.float64]:
        """Mean vertical stress sigma_v(y) in Pa at heights 0 < y <= h above the apex (closed form above).

        Written as -rho_b g y ln(t) exprel((n-1) ln t) + sigma_vt t^n with t = y/h, which is exact at n = 1
        (where the closed form's 1/(n-1) is 0/0) and free of cancellation near it.
        """
        y = np.asarray(height_m, dtype=float)
        log_t = np.log(y / self.transition_height_m)
        n = self.exponent
        return (-self.density_kg_m3 * GRAVITY * y * log_t * exprel((n - 1.0) * log_t)
                + self.surcharge_pa * np.exp(n * log_t))

    def wall_normal_pa(self, height_m: ArrayLike) -> NDArray[np.float64]:
        """Wall normal stress sigma_n = F sigma_v in Pa."""
        return self.wall_ratio * self.vertical_stress_pa(height_m)

    def wall_shear_pa(self, height_m: ArrayLike) -> NDArray[np.float64]:
        """Wall shear stress tau_w = mu sigma_n in Pa."""
        return self.wall_friction * self.wall_normal_pa(height_m)
