"""Jenike's radial stress field in conical and wedge hoppers, solved by shooting from the axis.

The equations, the axis and wall conditions are in `hopper.stress.equations` (docs/reference.md §2, [D]).

Shooting parameter. The field starts on the axis with ψ = π/2 + a θ and s(0) = 1/((3+2m)S − 1 + 2(1+m)S a);
we shoot on x = a θ_w, the change of ψ across the hopper that the axis slope alone would give, because
the small-angle structure of the problem makes x, not a, of order one: for θ_w → 0 the equations reduce,
with θ = θ_w ξ and s = θ_w ŝ(ξ), to a problem independent of θ_w whose solution has ψ rising by about
β_w from axis to wall. So x₀ = β_w is the starting estimate, and the residual

    G(x) = ψ(θ_w; x) − ψ_w

is bracketed by stepping outwards from x₀ (a handful of shots), then converged with Brent's method.
A trajectory that runs into the stress characteristic before the wall never reaches it: G is undefined
there (such a shot is no solution, and G jumps across the edge x* of the defined set, so a sign change
across x* is no root). Near x* the field passes close to the characteristic; see `explore`.

Which solution. G rises from negative values at small x (large axis stress) and, in a cone, levels off
for x → ∞ (s(0) → 0) after a slight maximum. Near the mass-flow limit that maximum gives a second root at
larger x, with a smaller axis stress. We return the first root, the one with the largest s(0): it is
the branch that continues the small-angle solution (the only root for narrow hoppers) continuously
up to the limit, where the two roots merge. The diagnostics say when a second root exists. Where G stays
negative for every x, no radial field exists and `NoRadialField` says why.

The shooting itself (the problem, G, the walk that brackets its root, Brent) is hopper.stress.shooting, which the
mass-flow limits (hopper.stress.limits) share; the limit a NoRadialField names comes from there.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from typing import Callable

import numpy as np

from hopper.defaults import GEOMETRY_M
from hopper.errors import InvalidInput, NoRadialField, SolverFailure
from hopper.stress import kernels, outcomes
from hopper.stress.equations import VELOCITY_POLE_DEG, axis_stress, wall_beta
from hopper.stress.limits import no_field_reason
from hopper.stress.shooting import PLATEAU_X, Problem, Shooter, find_root, make_problem, problem_checked
from hopper.validation import MAX_ROWS, count, friction_pair, geometry as check_geometry, half_angle as half_angle_check

PROFILE_TOLERANCES = (1e-11, 1e-15)
"""(rtol, atol) of the profile integrations s(θ), ψ(θ), ln f(θ) from the converged axis state."""


@dataclass(frozen=True)
class SolverInfo:
    """Diagnostics of a radial-field solve (like scipy's OdeResult)."""

    method: str
    rtol: float
    shots: int
    rhs_evaluations: int
    wall_residual: float         #: |ψ(θ_w) − ψ_w| (rad)
    wall_friction_residual: float  #: | |σ_rθ|/σ_θθ − tan φ_w | at the wall
    second_solution: bool        #: a second root (smaller axis stress) exists; the first is returned
    message: str

    def to_dict(self) -> dict:
        return dict(self.__dict__)


@dataclass(frozen=True)
class RadialField:
    """A converged radial stress field. The fields (phi, phi_w, half_angle, psi_max) and to_dict() are in degrees; the
    derived properties theta_w and beta_w, the θ arguments of the profile methods and the ψ that psi(θ) returns are in
    radians, as the ODEs take them (compare psi(θ) with math.radians(psi_max), not with psi_max).

    Stress coefficients are stresses over ρ_b g r (r = distance from the apex), compressive-positive.
    """

    geometry: str
    phi: float            #: effective angle of internal friction (deg)
    phi_w: float          #: wall friction angle (deg)
    half_angle: float     #: hopper half-angle θ_w from the vertical (deg)
    axis_slope: float     #: a = ψ'(0) (rad/rad)
    s_axis: float         #: mean stress σ/(ρ_b g r) on the axis, σ = (σ1 + σ3)/2 in the meridian plane
    s_wall: float         #: s(θ_w)
    wall_normal: float    #: σ_n/(ρ_b g r) on the wall (= σ_θθ at θ_w)
    wall_shear: float     #: τ_w/(ρ_b g r) on the wall (|σ_rθ| at θ_w); τ_w = σ_n tan φ_w
    psi_max: float        #: the largest ψ in the hopper (deg); f vanishes inside where it reaches 135°
    info: SolverInfo

    @property
    def m(self) -> int:
        return GEOMETRY_M[self.geometry]

    @property
    def theta_w(self) -> float:
        """Half-angle in rad."""
        return math.radians(self.half_angle)

    @property
    def beta_w(self) -> float:
        """Angle between the major principal stress and the wall normal at the wall (rad)."""
        return wall_beta(math.radians(self.phi), math.radians(self.phi_w))

    @property
    def _S(self) -> float:
        return math.sin(math.radians(self.phi))

    @cached_property
    def _start(self) -> tuple[Problem, float, float]:
        """The field's problem and its converged axis state (s, ψ) at θ0 (the start of every profile integration)."""
        problem = Problem(math.radians(self.phi), math.radians(self.phi_w), self.theta_w, self.m, self.info.rtol)
        return (problem, *problem.start(self.axis_slope * self.theta_w))

    @cached_property
    def _velocity_zero(self) -> float | None:
        """θ (rad) where ψ first reaches 135° and f vanishes, or None: one integration across the hopper."""
        problem, s0, psi0 = self._start
        out = kernels.integrate_with_velocity(problem.theta0, self.theta_w, s0, psi0, 0.0, problem.S, self.m,
                                             *PROFILE_TOLERANCES)
        if out[0] == outcomes.POLE:
            return out[1]
        self._check(out[0], self.theta_w, out[1])
        return None

    def _check(self, status: int, target: float, reached: float) -> None:
        if status not in (outcomes.REACHED, outcomes.POLE):
            raise SolverFailure(f"the profile of the converged field (φ = {self.phi:g}°, φ_w = {self.phi_w:g}°, "
                                f"{self.half_angle:g}° {self.geometry}) stopped at θ = {reached:.6g} rad before "
                                f"{target:.6g} rad (integrator status {status})")

    def tabulate(self, theta) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(s, ψ, ln f) at the angles θ (rad, any order, 0 ≤ θ ≤ θ_w), integrated node to node by the compiled
        DOP853 from the converged axis state; ln f = −inf from `velocity_zero_angle` on (f = 0 there).

        Between the axis and θ0 = 1e-7 θ_w the regular series start (s(0), ψ = π/2 + aθ) is used."""
        t = self._angles(theta)
        problem, s, psi = self._start
        nodes, back = np.unique(np.clip(t, problem.theta0, self.theta_w), return_inverse=True)
        out = np.empty((3, nodes.size))
        zero = self._velocity_zero
        here, log_f = problem.theta0, 0.0
        for i, target in enumerate(nodes):
            if zero is None or target < zero:
                status, reached, s, psi, log_f, *_ = kernels.integrate_with_velocity(
                    here, target, s, psi, log_f, problem.S, self.m, *PROFILE_TOLERANCES)
            else:
                status, reached, s, psi, *_ = kernels.integrate(here, target, s, psi, problem.S, self.m,
                                                               *PROFILE_TOLERANCES)
                log_f = -math.inf
            if target > here:
                self._check(status if status != outcomes.POLE else outcomes.REACHED, target, reached)
            here = target
            out[:, i] = s, psi, log_f
        return out[0][back].reshape(t.shape), out[1][back].reshape(t.shape), out[2][back].reshape(t.shape)

    @property
    def velocity_zero_angle(self) -> float | None:
        """The angle (deg) where the radial velocity profile f first vanishes (ψ = 135°), or None.

        Beyond it the radial field's isotropy relation gives no converging radial flow: the
        material there would be stagnant.
        """
        zero = self._velocity_zero
        return None if zero is None else math.degrees(zero)

    @property
    def theta(self) -> np.ndarray:
        """A dense grid of θ on [0, θ_w] (rad), 201 points."""
        return np.linspace(0.0, self.theta_w, 201)

    def _angles(self, theta) -> np.ndarray:
        """θ (rad) as an array, refused (InvalidInput) outside the hopper [0, θ_w] or if not finite."""
        t = np.asarray(theta, dtype=float)
        if not np.all(np.isfinite(t)) or np.any(t < 0.0) or np.any(t > self.theta_w * (1 + 1e-12)):
            raise InvalidInput(f"θ must lie in the hopper, 0 ≤ θ ≤ θ_w = {self.theta_w:.6g} rad "
                               f"({self.half_angle:g}°); got {theta!r}")
        return t

    def s(self, theta) -> np.ndarray:
        """s(θ) = σ/(ρ_b g r) at θ (rad)."""
        return self.tabulate(theta)[0]

    def psi(self, theta) -> np.ndarray:
        """ψ(θ): angle from e_r to the major principal stress, in radians (θ in radians, 0 ≤ θ ≤ θ_w)."""
        return self.tabulate(theta)[1]

    def stress(self, theta) -> dict[str, np.ndarray]:
        """The stress components over ρ_b g r at θ (rad): sigma_rr, sigma_tt, sigma_rt, and for a cone the hoop stress
        sigma_pp = s(1 + sin φ), the major principal stress by Haar–von Kármán (docs/reference.md §2.1; a wedge's
        out-of-plane stress is not part of its plane-strain field)."""
        s, psi, _ = self.tabulate(theta)
        S = self._S
        hoop = {"sigma_pp": s * (1 + S)} if self.m == 1 else {}
        return {
            "sigma_rr": s * (1 + S * np.cos(2 * psi)),
            "sigma_tt": s * (1 - S * np.cos(2 * psi)),
            "sigma_rt": s * S * np.sin(2 * psi),
            **hoop,
        }

    def velocity(self, theta) -> np.ndarray:
        """Radial velocity profile f(θ)/f(0) from the isotropy (coaxiality) relation, docs/reference.md §2.5 [D]:

        u_r = −f(θ)/r^(1+m), f'/f = −(2 + m) tan 2ψ; f = 0 from `velocity_zero_angle` on.
        """
        return np.exp(self.tabulate(theta)[2])

    def to_dict(self) -> dict:
        """The field's numbers under the JSON vocabulary (hopper.units); angles in degrees."""
        return {
            "model": "radial stress field (Jenike; Mohr–Coulomb, " + ("hoop stress = major principal stress)"
                                                                    if self.geometry == "cone" else "plane strain)"),
            "geometry": self.geometry,
            "phi": self.phi,
            "phi_w": self.phi_w,
            "half_angle": self.half_angle,
            "s_axis": self.s_axis,
            "s_wall": self.s_wall,
            "wall_normal": self.wall_normal,
            "wall_shear": self.wall_shear,
            "axis_slope": self.axis_slope,
            "beta_w": math.degrees(self.beta_w),
            "psi_max": self.psi_max,
            "velocity_zero_angle": self.velocity_zero_angle,
            **({} if self.velocity_zero_angle is not None else {"velocity_zero_angle_reason": (
                f"ψ stays below {VELOCITY_POLE_DEG:g}° inside the hopper: the velocity profile does not vanish")}),
            "solver": self.info.to_dict(),
        }

    def profile(self, rows: int) -> dict[str, np.ndarray]:
        """The field at `rows` angles from the axis to the wall: θ and ψ in degrees, the stresses over ρ_b g r
        (σ_φφ only for the cone) and the velocity ratio f(θ)/f(0)."""
        theta = np.linspace(0.0, self.theta_w, count("rows", rows, 2, MAX_ROWS))
        comps = self.stress(theta)
        return {"theta": np.degrees(theta), "s": self.s(theta), "psi": np.degrees(self.psi(theta)), **comps,
                "velocity_ratio": self.velocity(theta)}


_WELL_CONDITIONED = 1e-9   # beyond this residual the result says it is ill-conditioned


def solve_radial_field(phi: float, phi_w: float, half_angle: float, geometry: str = "cone",
                       rtol: float = 1e-10, integrator: Callable | None = None) -> RadialField:
    """Solve Jenike's radial stress field for a cohesionless Mohr–Coulomb material.

    phi: effective angle of internal friction (deg), phi_w: wall friction angle (deg, 0 ≤ φ_w < φ),
    half_angle: hopper half-angle from the vertical (deg), geometry: "cone" or "wedge",
    rtol: relative tolerance of the integration (the results are accurate to about 10·rtol),
    integrator: a replacement for `dop853.integrate` with its signature (see hopper.stress.reference).

    Raises InvalidInput for bad input and NoRadialField where no radial field exists.
    """
    p = make_problem(phi, phi_w, half_angle, geometry, rtol)
    (phi, phi_w), half_angle = friction_pair(phi, phi_w), half_angle_check(half_angle)  # the validated floats
    return _solve(p, phi, phi_w, half_angle, check_geometry(geometry), integrator)


def solve_radial_field_checked(phi: float, phi_w: float, half_angle: float, geometry: str = "cone",
                               rtol: float = 1e-10, integrator: Callable | None = None) -> RadialField:
    """`solve_radial_field` of inputs already checked as it checks them (hopper.flow.discharge.radial_field_checked,
    hopper.stress.walls.wall_loads_checked); NoRadialField where no radial field exists."""
    return _solve(problem_checked(phi, phi_w, half_angle, geometry, rtol), phi, phi_w, half_angle, geometry,
                  integrator)


def _solve(p: Problem, phi: float, phi_w: float, half_angle: float, geometry: str,
           integrator: Callable | None) -> RadialField:
    """The radial field of the Problem p (phi, phi_w, half_angle in degrees as given, for the result)."""
    G = Shooter(p, integrator or kernels.integrate)
    root, _ = find_root(G, p)
    if root is None:
        raise NoRadialField(no_field_reason(phi, phi_w, half_angle, geometry))
    x, residual, second = root.x, root.residual, root.second
    _, _, s_w, psi_end, _, _, psi_max = root.state
    if not second and p.m == 1:
        g_inf = G(PLATEAU_X)
        second = not math.isnan(g_inf) and g_inf < 0.0
    S = p.S
    wall_normal = s_w * (1.0 - S * math.cos(2.0 * psi_end))
    wall_shear = abs(s_w * S * math.sin(2.0 * psi_end))
    friction_residual = abs(wall_shear / wall_normal - math.tan(p.phi_w))
    a = x / p.theta_w
    info = SolverInfo(
        method="shooting (" + ("numba DOP853" if integrator is None else getattr(integrator, "name", "custom"))
               + ") + Brent", rtol=p.rtol, shots=G.shots, rhs_evaluations=G.nfev,
        wall_residual=abs(residual), wall_friction_residual=friction_residual, second_solution=second,
        message=_message(second, abs(residual), friction_residual),
    )
    return RadialField(geometry=geometry, phi=float(phi), phi_w=float(phi_w), half_angle=float(half_angle),
                       axis_slope=a, s_axis=axis_stress(a, S, p.m), s_wall=s_w, wall_normal=wall_normal,
                       wall_shear=wall_shear, psi_max=math.degrees(psi_max), info=info)


def _message(second: bool, residual: float, friction_residual: float) -> str:
    """The solver's verdict: 'converged', 'ill-conditioned' where the wall condition ψ(θ_w) = ψ_w (rad) or the wall
    friction |σ_rθ|/σ_θθ = tan φ_w it stands for is met only to more than 1e-9 (near φ_w → φ a residual in ψ grows
    by d tan/dψ into the friction), and the second solution where there is one."""
    text = "converged"
    if residual > _WELL_CONDITIONED or friction_residual > _WELL_CONDITIONED:
        text += (f"; ill-conditioned: the wall condition is met only to {residual:.1e} rad and the wall friction to "
                 f"{friction_residual:.1e} in tan φ_w (the field passes close to the stress characteristic)")
    if second:
        text += ("; a second solution with a smaller axis stress exists near this mass-flow limit, the one "
                 "continuous with the small-angle solution is returned")
    return text
