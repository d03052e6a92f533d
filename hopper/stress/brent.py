"""Brent's root finder and Brent's bounded minimiser for the radial-field shooting (no SciPy import, so that a
solve starts in a fraction of a second).

Both are the algorithms of R. P. Brent, *Algorithms for Minimization without Derivatives* (Prentice-Hall 1973):
`root` is zeroin (ch. 4: bisection safeguarding secant and inverse quadratic interpolation), `minimize` is localmin
(ch. 5: golden section safeguarding parabolic interpolation), with the tolerances of SciPy's `brentq` and
`fminbound` (x within xtol + rtol·|x|; x within sqrt(ε)|x| + xatol/3). tests/stress/test_brent.py checks both
against SciPy's implementations. A method that does not converge raises SolverFailure; it never returns a guess.
"""
from __future__ import annotations

import math
from collections.abc import Callable

from hopper.errors import InvalidInput, SolverFailure

_EPS = 2.220446049250313e-16
_GOLDEN = 0.5 * (3.0 - math.sqrt(5.0))


def root(f: Callable[[float], float], a: float, b: float, xtol: float = 2e-12, rtol: float = 4 * _EPS,
         maxiter: int = 200) -> float:
    """x in [a, b] with f(x) = 0 to within xtol + rtol·|x|, for f(a) and f(b) of opposite signs (Brent's zeroin)."""
    fa, fb = f(a), f(b)
    if fa == 0.0:
        return a
    if fb == 0.0:
        return b
    if (fa > 0.0) == (fb > 0.0):
        raise SolverFailure(f"root: f({a:.6g}) = {fa:.3g} and f({b:.6g}) = {fb:.3g} do not bracket a root")
    c, fc = a, fa
    d = e = b - a
    for _ in range(maxiter):
        if (fb > 0.0) == (fc > 0.0):
            c, fc = a, fa
            d = e = b - a
        if abs(fc) < abs(fb):
            a, b, c = b, c, b
            fa, fb, fc = fb, fc, fb
        tol = 0.5 * (xtol + rtol * abs(b))
        half = 0.5 * (c - b)
        if abs(half) <= tol or fb == 0.0:
            return b
        if abs(e) >= tol and abs(fa) > abs(fb):
            s = fb / fa
            if a == c:  # secant
                p, q = 2.0 * half * s, 1.0 - s
            else:  # inverse quadratic interpolation
                q, r = fa / fc, fb / fc
                p = s * (2.0 * half * q * (q - r) - (b - a) * (r - 1.0))
                q = (q - 1.0) * (r - 1.0) * (s - 1.0)
            if p > 0.0:
                q = -q
            else:
                p = -p
            if 2.0 * p < min(3.0 * half * q - abs(tol * q), abs(e * q)):
                e, d = d, p / q
            else:
                d = e = half
        else:
            d = e = half
        a, fa = b, fb
        b += d if abs(d) > tol else math.copysign(tol, half)
        fb = f(b)
    raise SolverFailure(f"root: Brent's method did not converge in {maxiter} iterations on [{a:.6g}, {b:.6g}]")


def minimize(f: Callable[[float], float], a: float, b: float, xatol: float = 1e-5, maxiter: int = 500,
             start: tuple[float, float] | None = None) -> tuple[float, float]:
    """(x, f(x)) of a local minimum of f on [a, b], x to within sqrt(ε)|x| + xatol/3 (Brent's localmin).

    `start` = (x0, f(x0)), a point inside (a, b) where f is already known (the lowest of a bracketing scan), is the
    first point instead of the golden-section one: one evaluation fewer, and the search begins where f is lowest."""
    if start is None:
        x = a + _GOLDEN * (b - a)
        fx = f(x)
    else:
        x, fx = start
        if not a < x < b:
            raise InvalidInput(f"minimize: the start {x!r} is not inside ({a!r}, {b!r})")
    w = v = x
    fw = fv = fx
    d = e = 0.0
    for _ in range(maxiter):
        middle = 0.5 * (a + b)
        tol1 = math.sqrt(_EPS) * abs(x) + xatol / 3.0
        tol2 = 2.0 * tol1
        if abs(x - middle) <= tol2 - 0.5 * (b - a):
            return x, fx
        golden = True
        if abs(e) > tol1:  # try a parabola through x, w, v
            r = (x - w) * (fx - fv)
            q = (x - v) * (fx - fw)
            p = (x - v) * q - (x - w) * r
            q = 2.0 * (q - r)
            if q > 0.0:
                p = -p
            q = abs(q)
            r, e = e, d
            if abs(p) < abs(0.5 * q * r) and q * (a - x) < p < q * (b - x):
                d = p / q
                u = x + d
                if u - a < tol2 or b - u < tol2:
                    d = tol1 if middle >= x else -tol1
                golden = False
        if golden:
            e = (b - x) if x < middle else (a - x)
            d = _GOLDEN * e
        u = x + (d if abs(d) >= tol1 else math.copysign(tol1, d))
        fu = f(u)
        if fu <= fx:
            if u < x:
                b = x
            else:
                a = x
            v, fv, w, fw, x, fx = w, fw, x, fx, u, fu
        else:
            if u < x:
                a = u
            else:
                b = u
            if fu <= fw or w == x:
                v, fv, w, fw = w, fw, u, fu
            elif fu <= fv or v == x or v == w:
                v, fv = u, fu
    raise SolverFailure(f"minimize: Brent's method did not converge in {maxiter} iterations on [{a:.6g}, {b:.6g}]")
