"""The shooting of the radial stress field (hopper.stress.radial, whose docstring explains it): the problem in
radians, the wall residual G(x) = ψ(θ_w; x) − ψ_w of one shot from the axis, the walk that brackets its first root
and Brent's method that converges it. Below both the solver (hopper.stress.radial) and the mass-flow limits
(hopper.stress.limits), which shoot the same way.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field as dc_field
from typing import Callable

import numpy as np

from hopper.defaults import GEOMETRY_M
from hopper.stress import brent, kernels, outcomes
from hopper.stress.equations import axis_slope_min, axis_stress, wall_beta
from hopper.validation import friction_pair, geometry as check_geometry, half_angle as half_angle_check, in_open_range

#: start the cone just off its regular singular point; the neglected series terms are O((θ0/θ_w)²)
AXIS_OFFSET = 1e-7
PLATEAU_X = 1e4  # x beyond which G(x) of a cone has levelled off to its s(0) → 0 limit


@dataclass(frozen=True)
class Problem:
    """A radial-field problem in radians: S = sin φ, m, θ_w, ψ_w, and the integration tolerance."""

    phi: float
    phi_w: float
    theta_w: float
    m: int
    rtol: float

    @property
    def S(self) -> float:
        return math.sin(self.phi)

    @property
    def beta_w(self) -> float:
        return wall_beta(self.phi, self.phi_w)

    @property
    def psi_w(self) -> float:
        return 0.5 * math.pi + self.beta_w

    @property
    def theta0(self) -> float:
        return AXIS_OFFSET * self.theta_w if self.m == 1 else 0.0

    @property
    def x_min(self) -> float:
        """Smallest x with a positive, finite axis stress."""
        return axis_slope_min(self.S, self.m) * self.theta_w

    def start(self, x: float) -> tuple[float, float]:
        """(s, ψ) at θ0 for the shooting parameter x = a θ_w."""
        a = x / self.theta_w
        return axis_stress(a, self.S, self.m), 0.5 * math.pi + a * self.theta0


@dataclass
class Shooter:
    """Evaluates the wall residual G(x) and counts shots and right-hand-side evaluations.

    Each x is integrated once: a shot asked for again (Brent's method re-evaluates the ends of the bracket the walk
    found, and the converged x to read its state) is the stored one, the same numbers without the integration."""

    problem: Problem
    integrate: Callable = kernels.integrate
    shots: int = 0
    nfev: int = 0
    last: tuple = dc_field(default=())
    _done: dict = dc_field(default_factory=dict, repr=False, compare=False)  #: x → the integrator's output

    def __call__(self, x: float) -> float:
        p = self.problem
        s0, psi0 = p.start(x)
        if not 0.0 < s0 < math.inf:  # x at or below x_min: the axis stress would be infinite or negative
            return math.nan
        out = self._done.get(x)
        if out is None:
            atol = 1e-6 * p.rtol * min(1.0, p.theta_w)
            out = self._done[x] = self.integrate(p.theta0, p.theta_w, s0, psi0, p.S, p.m, p.rtol, atol)
            self.shots += 1
            self.nfev += out[5]
        status, psi_end = out[0], out[3]
        self.last = (x, *out)
        if status == outcomes.REACHED:
            return psi_end - p.psi_w
        # on the characteristic, with s ≤ 0 or by step underflow: the trajectory never reached the wall
        return math.nan


def make_problem(phi: float, phi_w: float, half_angle: float, geometry: str, rtol: float) -> Problem:
    """Validate degrees-in inputs once and return the radian Problem."""
    phi, phi_w = friction_pair(phi, phi_w)
    geometry = check_geometry(geometry)
    return problem_checked(phi, phi_w, half_angle_check(half_angle), geometry, in_open_range("rtol", rtol, 1e-15, 1e-2))


def problem_checked(phi: float, phi_w: float, half_angle: float, geometry: str, rtol: float) -> Problem:
    """The radian Problem of degrees-in inputs already checked as `make_problem` checks them."""
    return Problem(math.radians(phi), math.radians(phi_w), math.radians(half_angle), GEOMETRY_M[geometry], rtol)


@dataclass(frozen=True)
class Exploration:
    """What a walk over the shooting parameter found: a bracket of the first root, or the supremum of G.

    Sign convention, the same everywhere (here, `find_root` and hopper.stress.limits): a radial field exists where
    G = ψ(θ_w) − ψ_w ≥ 0 for some shot that reaches the wall; G < 0 for every such shot means no field. `sup` is
    always a residual actually computed, never a stand-in.
    """

    bracket: tuple[float, float] | None  #: (x with G < 0, x with G ≥ 0), both reaching the wall
    sup: float                           #: the largest G seen (rad); ≥ 0 whenever bracket is not None
    second_root: bool                    #: G comes back below zero beyond the bracket (cone near its limit)
    near_edge: bool = False              #: bracketed next to the edge x*, where a sign change may be noise
    below: float = -math.inf             #: G at the bracket's lower end (< 0): the largest G known to be reliable


#: halvings towards the edge x* of the trajectories that reach the wall: 2^-36 of the last step keeps the shots
#: clear of the band, about 1e-13 wide, next to x* where G is round-off noise
_EDGE_BISECTIONS = 36


def explore(G: Callable[[float], float], p: Problem) -> Exploration:
    """Bracket the first root of G(x) in a few shots, or find that G < 0 wherever it is defined.

    G is defined (not NaN) on an interval x_min < x < x*: beyond x* the trajectory meets the stress
    characteristic before the wall, where the ODEs are singular (for the cone x* may be infinite).
    From the small-angle estimate x0 = β_w we step down until G < 0, then up with doubling steps until
    G ≥ 0. If a step lands beyond x*, we bisect towards x*; if the steps reach the cone's plateau
    (x → ∞, s(0) → 0), a bounded Brent search finds the slight maximum of G before it.
    """
    x_min = p.x_min
    x = max(p.beta_w, x_min + 0.5 * abs(x_min) + 1e-3)
    g = G(x)
    right = None  # (x, G) with G ≥ 0 met while stepping down: the nearest one above the first G < 0
    for _ in range(60):
        if g < 0.0:
            break
        if g >= 0.0:
            right = (x, g)
        x = x_min + 0.25 * (x - x_min)
        g = G(x)
    else:
        return Exploration(None, -math.inf, False)
    if right is not None:
        return Exploration((x, right[0]), right[1], False, below=g)
    samples = [(x, g)]
    step = max(p.beta_w, 0.1)
    while x < PLATEAU_X:
        x_next = x + step
        step *= 2.0
        g_next = G(x_next)
        if math.isnan(g_next):
            return _towards_edge(G, samples, x_next)
        if g_next >= 0.0:
            return Exploration((x, x_next), g_next, False, below=samples[-1][1])
        x = x_next
        samples.append((x, g_next))
    return _over_the_hump(G, samples)


def _towards_edge(G: Callable[[float], float], samples: list, beyond: float) -> Exploration:
    """Bisect between the last defined sample and `beyond` (undefined) towards the edge x*."""
    lo = samples[-1][0]
    hi = beyond
    for _ in range(_EDGE_BISECTIONS):
        mid = 0.5 * (lo + hi)
        g = G(mid)
        if math.isnan(g):
            hi = mid
        elif g >= 0.0:
            return Exploration((lo, mid), g, False, near_edge=True, below=samples[-1][1])
        else:
            lo = mid
            samples.append((mid, g))
    return _over_the_hump(G, samples)


def _over_the_hump(G: Callable[[float], float], samples: list) -> Exploration:
    """G < 0 at every sample: look for an interior maximum of G; a positive one brackets two roots."""
    i = max(range(len(samples)), key=lambda k: samples[k][1])
    best = samples[i][1]
    if 0 < i < len(samples) - 1:
        lo, hi = samples[i - 1][0], samples[i + 1][0]
        x_top, minus_g = brent.minimize(lambda v: -G(v), lo, hi, xatol=1e-10 * hi)
        if -minus_g >= 0.0:
            return Exploration((lo, x_top), -minus_g, True, below=samples[i - 1][1])
        best = max(best, -minus_g)
    return Exploration(None, best, False)


@dataclass(frozen=True)
class Root:
    """A converged shot: x = ψ'(0) θ_w, its wall residual (rad), the final integrator state, second root?"""

    x: float
    residual: float
    state: tuple  #: (status, θ_end, s_end, ψ_end, steps, evaluations, ψ_max) of the converged shot
    second: bool


_ACCEPTED = 1e-6           # |ψ(θ_w) − ψ_w| (rad) up to which a converged shot is a field


def find_root(G: Shooter, p: Problem, found: Exploration | None = None) -> tuple[Root | None, Exploration]:
    """Bracket (`explore`, unless `found` is given) and converge (Brent) the first root of G; None: no field.

    Inside the bracket, trajectories that meet the characteristic count as overshoots (G := 1) for Brent; the
    converged shot must reach the wall with |G| ≤ 1e-6, so a bracket that straddles such a trajectory, or
    round-off noise next to the edge x*, does not pass as a field.
    """
    found = found or explore(G, p)
    if found.bracket is None:
        return None, found
    lo, hi = found.bracket

    def overshoot_if_undefined(x: float) -> float:
        g = G(x)
        return 1.0 if math.isnan(g) else g

    x = brent.root(overshoot_if_undefined, lo, hi, xtol=1e-15 * max(1.0, abs(hi)), rtol=4 * np.finfo(float).eps,
                   maxiter=200)
    residual = G(x)
    state = G.last[1:]
    if state[0] != outcomes.REACHED or not abs(residual) <= _ACCEPTED:
        return None, found
    return Root(x, residual, state, found.second_root), found
