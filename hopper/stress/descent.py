"""The angle at which a radial-field trajectory comes back down to the wall value ψ_w: one integration per axis state.

A trajectory of the radial-field ODEs (hopper.stress.equations) is fixed by its axis slope a alone: it does not
depend on θ_w, which enters the shooting only as the end point (and through the start θ0 = 1e-7 θ_w, whose effect is
of the order of the neglected series terms, (θ0/θ_w)²). In a cone ψ rises from π/2 on the axis above ψ_w and comes
back down; the wall condition ψ(θ_w; a) = ψ_w is met on the way down at θ_w = θ_down(a), and a field exists at every
θ_w in [θ_up(a), θ_down(a)] on which the trajectory stays off the stress characteristic. So the largest half-angle
with a field is max_a θ_down(a) when every trajectory comes down cleanly (docs/reference.md §3.1, the fold: there
∂ψ/∂a = 0 at the wall, the two roots of G(x; θ_w) merge). `descent` computes θ_down(a) in one integration, with
the DOP853 steps of hopper.stress.dop853, located inside its step by the cubic Hermite interpolant and one Newton
correction on a re-integrated partial step.
"""
import math

import numpy as np
from numba import njit

from hopper import kernel_cache  # noqa: F401  (before any kernel is compiled)
from hopper.stress import dop853
from hopper.stress.dop853 import rhs
from hopper.stress.outcomes import BELOW, CUT, DESCENDED, OPEN

_N = dop853.N_STAGES


@njit(cache=True)
def _hermite_crossing(p0: float, d0: float, p1: float, d1: float, h: float, level: float) -> float:
    """u in [0, 1] where the cubic Hermite interpolant through (p0, d0), (p1, d1) over a step h falls to `level`
    (p0 ≥ level > p1): bisection, 40 halvings (u to 1e-12)."""
    lo, hi = 0.0, 1.0
    for _ in range(40):
        u = 0.5 * (lo + hi)
        value = ((2 * u ** 3 - 3 * u ** 2 + 1) * p0 + (u ** 3 - 2 * u ** 2 + u) * h * d0
                 + (-2 * u ** 3 + 3 * u ** 2) * p1 + (u ** 3 - u ** 2) * h * d1)
        if value >= level:
            lo = u
        else:
            hi = u
    return 0.5 * (lo + hi)


@njit(cache=True)
def descent(theta0: float, theta_max: float, s0: float, psi0: float, S: float, m: int, psi_w: float,
            rtol: float, atol: float) -> tuple[int, float, float, int]:
    """Integrate (s, ψ) from θ0 (rad) until ψ, having reached ψ_w, falls back below it.

    Returns (status, θ, ψ_max, evaluations): with status DESCENDED, θ = θ_down where ψ = ψ_w on the way down (rad,
    the Hermite estimate refined by one Newton step θ − (ψ(θ) − ψ_w)/ψ'(θ) on a re-integrated partial step);
    otherwise θ is where the integration stopped (see the status constants). ψ_max is the largest ψ at a step end.
    """
    ks = np.empty(_N + 1)
    kp = np.empty(_N + 1)
    kl = np.empty(_N + 1)
    t, s, p = theta0, s0, psi0
    fs, fp = rhs(t, s, p, S, m)
    nfev = 1
    above = p >= psi_w
    psi_max = p
    h = dop853.first_step(theta0, theta_max)
    h_min = 1e-14 * max(1.0, theta_max)
    while True:
        if t + h > theta_max:
            h = theta_max - t
        s_new, p_new, _, fs_new, fp_new, _, err, finite, _ = dop853.step(
            t, h, s, p, 0.0, fs, fp, 0.0, S, m, rtol, atol, False, ks, kp, kl)
        nfev += _N
        if finite and err < 1.0:
            if above and p_new < psi_w:
                u = _hermite_crossing(p, fp, p_new, fp_new, h, psi_w)
                s_u, p_u, _, _, fp_u, _, _, _, _ = dop853.step(t, u * h, s, p, 0.0, fs, fp, 0.0, S, m, rtol, atol,
                                                              False, ks, kp, kl)
                return DESCENDED, t + u * h - (p_u - psi_w) / fp_u, psi_max, nfev + _N
            t += h
            s, p, fs, fp = s_new, p_new, fs_new, fp_new
            psi_max = max(psi_max, p)
            if S - math.cos(2.0 * p) < dop853.CHARACTERISTIC_GAP:
                return CUT, t, psi_max, nfev
            above = above or p >= psi_w
            if not above and fp < 0.0:
                return BELOW, t, psi_max, nfev
            if t >= theta_max:
                return OPEN, t, psi_max, nfev
        h *= dop853.step_factor(err, finite)
        if h < h_min:
            return CUT, t, psi_max, nfev
