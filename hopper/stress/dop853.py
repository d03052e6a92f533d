"""A compiled Dormand–Prince 8(5,3) integrator for the radial stress field ODEs.

The method, its coefficients and its error estimate are those of Hairer, Nørsett & Wanner, *Solving
Ordinary Differential Equations I* (2nd ed., 1993), §II.10, as implemented in SciPy's `DOP853`; the
coefficient tables are imported from SciPy so that there is one copy of them. Compiling the step loop
with numba makes one shot about a hundred times faster than `scipy.integrate.solve_ivp`, which is what
lets a field be solved to 1e-8 in well under a millisecond and a mass-flow limit in a few milliseconds.

The integration stops early, with a status, when the solution reaches the stress characteristic
(cos 2ψ = sin φ, where the ODEs are singular) or when the mean stress s stops being positive. With the velocity it
also integrates ln f, the log of the radial velocity profile, and stops where ψ reaches 135° (f = 0).
"""
import importlib.util
import math
from pathlib import Path

import numpy as np
from numba import njit

from hopper import kernel_cache  # noqa: F401  (before any kernel is compiled)
from hopper.stress import equations
from hopper.stress.equations import VELOCITY_POLE
from hopper.stress.outcomes import CHARACTERISTIC, NONPOSITIVE, POLE, REACHED, STEP_UNDERFLOW

rhs = njit(cache=True)(equations.rhs)  #: the right-hand side (s', ψ'), compiled


def _scipy_coefficients():
    """SciPy's table of DOP853 coefficients, scipy/integrate/_ivp/dop853_coefficients.py, loaded from its file (it
    needs only numpy), so that importing it does not import all of scipy.integrate (half a second of start-up)."""
    spec = importlib.util.find_spec("scipy")
    path = Path(spec.origin).parent / "integrate" / "_ivp" / "dop853_coefficients.py"
    module_spec = importlib.util.spec_from_file_location("hopper._dop853_coefficients", path)
    module = importlib.util.module_from_spec(module_spec)
    module_spec.loader.exec_module(module)
    return module


_dop = _scipy_coefficients()

N_STAGES = _dop.N_STAGES  #: stages of a DOP853 step (the work arrays of `step` have N_STAGES + 1 entries)
_N = N_STAGES
_A = np.ascontiguousarray(_dop.A[:_N, :_N])
_B = np.ascontiguousarray(_dop.B)
_C = np.ascontiguousarray(_dop.C[:_N])
_E3 = np.ascontiguousarray(_dop.E3)
_E5 = np.ascontiguousarray(_dop.E5)
_SAFETY, _MIN_FACTOR, _MAX_FACTOR = 0.9, 0.2, 10.0
CHARACTERISTIC_GAP = 1e-9  # S − cos 2ψ below which the solution is taken to be on the characteristic


@njit(cache=True)
def _hermite_peak(p0: float, d0: float, p1: float, d1: float, h: float) -> float:
    """Largest value on one step of the cubic Hermite interpolant through (p0, d0), (p1, d1)."""
    best = max(p0, p1)
    if not (d0 > 0.0 and d1 < 0.0):
        return best
    # p(u) = h00 p0 + h10 h d0 + h01 p1 + h11 h d1, u in [0, 1]; p'(u) = 0 is a quadratic a u² + b u + c
    a = 6.0 * (p0 - p1) + 3.0 * h * (d0 + d1)
    b = -6.0 * (p0 - p1) - 2.0 * h * (2.0 * d0 + d1)
    c = h * d0
    if abs(a) < 1e-300:
        roots = (-c / b, -1.0)
    else:
        disc = math.sqrt(max(b * b - 4.0 * a * c, 0.0))
        roots = ((-b - disc) / (2.0 * a), (-b + disc) / (2.0 * a))
    for u in roots:
        if 0.0 < u < 1.0:
            h00 = 2 * u ** 3 - 3 * u ** 2 + 1
            h10 = u ** 3 - 2 * u ** 2 + u
            h01 = -2 * u ** 3 + 3 * u ** 2
            h11 = u ** 3 - u ** 2
            best = max(best, h00 * p0 + h10 * h * d0 + h01 * p1 + h11 * h * d1)
    return best


@njit(cache=True)
def _velocity_rate(psi: float, m: int, with_velocity: bool) -> float:
    """(ln f)' = −(2 + m) tan 2ψ (docs/reference.md §2.5), or 0 when the velocity is not integrated."""
    return -(2.0 + m) * math.tan(2.0 * psi) if with_velocity else 0.0


@njit(cache=True)
def step(t: float, h: float, s: float, p: float, lf: float, fs: float, fp: float, fl: float, S: float, m: int,
         rtol: float, atol: float, with_velocity: bool, ks: np.ndarray, kp: np.ndarray, kl: np.ndarray
         ) -> tuple[float, float, float, float, float, float, float, bool, bool]:
    """One DOP853 step of length h from θ = t with state (s, ψ, ln f) and its rates (fs, fp, fl); ks, kp, kl are
    work arrays of length N_STAGES + 1.

    Returns (s, ψ, ln f, s', ψ', (ln f)' at t + h, the scaled error norm, whether the step is usable, whether the
    error estimates are finite). The error norm is inf where the step is not usable (not finite, s ≤ 0, or, with the
    velocity, ψ past 135°); a step is accepted where it is < 1.
    """
    ks[0], kp[0], kl[0] = fs, fp, fl
    for i in range(1, _N):
        ds = 0.0
        dp = 0.0
        for j in range(i):
            ds += _A[i, j] * ks[j]
            dp += _A[i, j] * kp[j]
        ks[i], kp[i] = rhs(t + _C[i] * h, s + h * ds, p + h * dp, S, m)
        kl[i] = _velocity_rate(p + h * dp, m, with_velocity)
    s_new, p_new, l_new = s, p, lf
    for i in range(_N):
        s_new += h * _B[i] * ks[i]
        p_new += h * _B[i] * kp[i]
        l_new += h * _B[i] * kl[i]
    fs_new, fp_new = rhs(t + h, s_new, p_new, S, m)
    fl_new = _velocity_rate(p_new, m, with_velocity)
    ks[_N], kp[_N], kl[_N] = fs_new, fp_new, fl_new
    e5s = e5p = e3s = e3p = e5l = e3l = 0.0
    for i in range(_N + 1):
        e5s += _E5[i] * ks[i]
        e5p += _E5[i] * kp[i]
        e3s += _E3[i] * ks[i]
        e3p += _E3[i] * kp[i]
        e5l += _E5[i] * kl[i]
        e3l += _E3[i] * kl[i]
    scale_s = atol + rtol * max(abs(s), abs(s_new))
    scale_p = atol + rtol * max(abs(p), abs(p_new))
    e5 = (e5s / scale_s) ** 2 + (e5p / scale_p) ** 2
    e3 = (e3s / scale_s) ** 2 + (e3p / scale_p) ** 2
    dims = 2.0
    if with_velocity:
        scale_l = atol + rtol * max(abs(lf), abs(l_new), 1.0)
        e5 += (e5l / scale_l) ** 2
        e3 += (e3l / scale_l) ** 2
        dims = 3.0
    errors_finite = math.isfinite(e5) and math.isfinite(e3)
    finite = errors_finite and s_new > 0.0
    if with_velocity and p_new >= VELOCITY_POLE:  # f vanishes inside this step: stop before it
        finite = False
    if not finite:
        err = math.inf
    elif e5 == 0.0 and e3 == 0.0:
        err = 0.0
    else:
        err = abs(h) * e5 / math.sqrt((e5 + 0.01 * e3) * dims)
    return s_new, p_new, l_new, fs_new, fp_new, fl_new, err, finite, errors_finite


@njit(cache=True)
def step_factor(err: float, finite: bool) -> float:
    """The step-size factor after a step with error norm err (accepted where err < 1), SciPy's DOP853 rule."""
    if finite and err < 1.0:
        return _MAX_FACTOR if err == 0.0 else min(_MAX_FACTOR, _SAFETY * err ** (-1.0 / 8.0))
    return _MIN_FACTOR if not finite else max(_MIN_FACTOR, _SAFETY * err ** (-1.0 / 8.0))


@njit(cache=True)
def first_step(theta0: float, theta1: float) -> float:
    """The first step: near the cone's axis the solution varies on the scale θ."""
    span = theta1 - theta0
    return min(span, max(theta0, 1e-3 * span))


@njit(cache=True)
def _integrate(theta0: float, theta1: float, s0: float, psi0: float, log_f0: float, S: float, m: int,
               rtol: float, atol: float, with_velocity: bool) -> tuple[int, float, float, float, float, int, int, float]:
    """The step loop of `integrate` and `integrate_with_velocity`: (s, ψ) and, with_velocity, ln f with
    (ln f)' = −(2 + m) tan 2ψ (docs/reference.md §2.5) as a third component under the same error control."""
    ks = np.empty(_N + 1)
    kp = np.empty(_N + 1)
    kl = np.empty(_N + 1)
    t, s, p, lf = theta0, s0, psi0, log_f0
    fs, fp = rhs(t, s, p, S, m)
    fl = _velocity_rate(p, m, with_velocity)
    nfev, nsteps = 1, 0
    psi_max = psi0
    h = first_step(theta0, theta1)
    h_min = 1e-14 * max(1.0, theta1)
    while True:
        if t + h > theta1:
            h = theta1 - t
        s_new, p_new, l_new, fs_new, fp_new, fl_new, err, finite, errors_finite = step(
            t, h, s, p, lf, fs, fp, fl, S, m, rtol, atol, with_velocity, ks, kp, kl)
        nfev += _N
        if finite and err < 1.0:
            psi_max = max(psi_max, _hermite_peak(p, fp, p_new, fp_new, h))
            t += h
            s, p, lf, fs, fp, fl = s_new, p_new, l_new, fs_new, fp_new, fl_new
            nsteps += 1
            if S - math.cos(2.0 * p) < CHARACTERISTIC_GAP:
                return CHARACTERISTIC, t, s, p, lf, nsteps, nfev, psi_max
            if t >= theta1:
                return REACHED, t, s, p, lf, nsteps, nfev, psi_max
        h *= step_factor(err, finite)
        if h < h_min:
            if with_velocity and VELOCITY_POLE - p < 1e-6:
                return POLE, t, s, p, lf, nsteps, nfev, psi_max
            if S - math.cos(2.0 * p) < 1e-4:
                return CHARACTERISTIC, t, s, p, lf, nsteps, nfev, psi_max
            if s <= 0.0 or not errors_finite:
                return NONPOSITIVE, t, s, p, lf, nsteps, nfev, psi_max
            return STEP_UNDERFLOW, t, s, p, lf, nsteps, nfev, psi_max


@njit(cache=True)
def integrate(theta0: float, theta1: float, s0: float, psi0: float, S: float, m: int,
              rtol: float, atol: float) -> tuple[int, float, float, float, int, int, float]:
    """Integrate (s, ψ) from θ0 to θ1 (rad): one shot of the radial-field shooting.

    Returns (status, θ_end, s_end, ψ_end, steps, evaluations, ψ_max); ψ_max is the largest ψ on the way, from the
    cubic Hermite interpolant of the steps in which ψ' changes sign.
    """
    status, t, s, p, _, nsteps, nfev, psi_max = _integrate(theta0, theta1, s0, psi0, 0.0, S, m, rtol, atol, False)
    return status, t, s, p, nsteps, nfev, psi_max


@njit(cache=True)
def integrate_with_velocity(theta0: float, theta1: float, s0: float, psi0: float, log_f0: float, S: float, m: int,
                            rtol: float, atol: float) -> tuple[int, float, float, float, float, int, int, float]:
    """Integrate (s, ψ, ln f) from θ0 to θ1 (rad); ln f is the log of the radial velocity profile (§2.5).

    Returns (status, θ_end, s, ψ, ln f, steps, evaluations, ψ_max). Status POLE: ψ reached 135° (where f vanishes)
    before θ1; θ_end is then within the step tolerance of that angle.
    """
    return _integrate(theta0, theta1, s0, psi0, log_f0, S, m, rtol, atol, True)
