"""Carlson's symmetric elliptic integrals R_F and R_D, and from them the hour-glass wedge's exit integral
∫₀^θ √(cos t) dt in closed form, in pure Python (no SciPy import on a wedge's discharge: scipy.integrate costs half a
second of start-up).

R_F(x, y, z) = ½ ∫₀^∞ dt / √((t + x)(t + y)(t + z)),  R_D(x, y, z) = (3/2) ∫₀^∞ dt / (√((t + x)(t + y)) (t + z)^(3/2)),
computed by Carlson's duplication theorem and the fifth-order series that ends it (Carlson 1995, Numer. Algorithms
10, 13–26; DLMF §19.36(i); the iteration and the series constants as in Press et al., Numerical Recipes, 2nd ed.,
§6.11, rf and rd, whose stopping tolerances 0.0025 and 0.0015 leave a relative error below about 1e-16).

The integral: with t = 2u, √(cos 2u) = √(1 − 2 sin² u), so ∫₀^θ √(cos t) dt = 2 E(θ/2 | m = 2), Legendre's incomplete
integral of the second kind with parameter m = k² = 2, and (DLMF 19.25.9, in the form of Numerical Recipes eq.
6.11.20) E(φ | m) = sin φ R_F(cos² φ, 1 − m sin² φ, 1) − (m/3) sin³ φ R_D(cos² φ, 1 − m sin² φ, 1). For 0 ≤ θ ≤ 90°,
1 − 2 sin²(θ/2) = cos θ ≥ 0, so every argument is real and non-negative.
"""
from __future__ import annotations

import math

_RF_TOLERANCE = 0.0025
_RD_TOLERANCE = 0.0015


def carlson_rf(x: float, y: float, z: float) -> float:
    """R_F(x, y, z) for x, y, z ≥ 0, at most one of them zero (Carlson 1995)."""
    while True:
        sx, sy, sz = math.sqrt(x), math.sqrt(y), math.sqrt(z)
        lam = sx * (sy + sz) + sy * sz
        x, y, z = 0.25 * (x + lam), 0.25 * (y + lam), 0.25 * (z + lam)
        mean = (x + y + z) / 3.0
        dx, dy, dz = (mean - x) / mean, (mean - y) / mean, (mean - z) / mean
        if max(abs(dx), abs(dy), abs(dz)) <= _RF_TOLERANCE:
            break
    e2 = dx * dy - dz * dz
    e3 = dx * dy * dz
    return (1.0 + (e2 / 24.0 - 0.1 - 3.0 / 44.0 * e3) * e2 + e3 / 14.0) / math.sqrt(mean)


def carlson_rd(x: float, y: float, z: float) -> float:
    """R_D(x, y, z) for x, y ≥ 0 (at most one zero) and z > 0 (Carlson 1995)."""
    total, factor = 0.0, 1.0
    while True:
        sx, sy, sz = math.sqrt(x), math.sqrt(y), math.sqrt(z)
        lam = sx * (sy + sz) + sy * sz
        total += factor / (sz * (z + lam))
        factor *= 0.25
        x, y, z = 0.25 * (x + lam), 0.25 * (y + lam), 0.25 * (z + lam)
        mean = 0.2 * (x + y + 3.0 * z)
        dx, dy, dz = (mean - x) / mean, (mean - y) / mean, (mean - z) / mean
        if max(abs(dx), abs(dy), abs(dz)) <= _RD_TOLERANCE:
            break
    c1, c2, c3, c4 = 3.0 / 14.0, 1.0 / 6.0, 9.0 / 22.0, 3.0 / 26.0
    c5, c6 = 0.25 * c3, 1.5 * c4
    ea = dx * dy
    eb = dz * dz
    ec = ea - eb
    ed = ea - 6.0 * eb
    ee = ed + ec + ec
    series = (1.0 + ed * (-c1 + c5 * ed - c6 * dz * ee) + dz * (c2 * ee + dz * (-c3 * ec + dz * c4 * ea)))
    return 3.0 * total + factor * series / (mean * math.sqrt(mean))


def sqrt_cos_integral(theta: float) -> float:
    """∫₀^θ √(cos t) dt for 0 ≤ θ ≤ π/2 (rad) = 2 E(θ/2 | 2) (module docstring)."""
    phi = 0.5 * theta
    s, c = math.sin(phi), math.cos(phi)
    y = max(math.cos(theta), 0.0)  # 1 − 2 sin² φ, clipped at the round-off below zero at θ = π/2
    return 2.0 * (s * carlson_rf(c * c, y, 1.0) - (2.0 / 3.0) * s ** 3 * carlson_rd(c * c, y, 1.0))
