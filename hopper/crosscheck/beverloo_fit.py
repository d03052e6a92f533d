"""Beverloo's law fitted to DEM points over outlet sizes, and the continuum models beside it.

Per half-angle the dimensionless discharges V/√(g D) of the points, each at its outlet size R = D/d (B/d for a
slot), are fitted by weighted least squares with the points' errors to Beverloo's form (Beverloo, Leniger & van de
Velde 1961, Chem. Eng. Sci. 15, 260–269; docs/reference.md §4.1):

    cone:  W = C ρ_b √g (D − k d)^(5/2)   ⇔   V/√(g D) = C_∞ (1 − k/R)^(5/2),   C_∞ = 4 C/π,
    slot:  W = C ρ_b √g (B − k d)^(3/2) per metre of slot   ⇔   V/√(g B) = C_∞ (1 − k/R)^(3/2),   C_∞ = C,

with V = W/(ρ_b A_o) as the DEM points define it (hopper.crosscheck.points). C_∞ is the DEM's dimensionless discharge
extrapolated to D/d → ∞, the limit the continuum models describe, and k the empty-annulus size correction of the
material. Each continuum model's V/√(g D) at the calibrated φ, φ_w without any size term is put beside C_∞: the
theory's error in its own limit, measured; and each model's error against the points across D/d, without and with
the size term (hopper.flow.size).
"""
from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from hopper.errors import HopperError
from hopper.flow import MODELS


def exponent(geometry: str) -> float:
    """n of (1 − k/R)^n: 5/2 for a cone, 3/2 for a slot per metre."""
    return 2.5 if geometry == "cone" else 1.5


def fit_beverloo(ratios: Sequence[float], values: Sequence[float], errors: Sequence[float], n: float) -> dict:
    """C_∞ and k of V/√(g D) = C_∞ (1 − k/R)^n by weighted least squares (scipy.optimize.curve_fit, the errors
    absolute), with their standard errors and the reduced χ²; None with the reason for fewer than three points or a
    fit that fails."""
    from scipy.optimize import curve_fit

    r, v, e = (np.asarray(x, float) for x in (ratios, values, errors))
    out = {"c_infinity": None, "c_infinity_error": None, "beverloo_k": None, "beverloo_k_error": None,
           "reduced_chi_squared": None, "points_fitted": int(r.size), "fit_reason": None}
    if r.size < 3:
        return {**out, "fit_reason": f"{r.size} points with a discharge rate; the fit needs at least 3"}

    def model(x, c, k):
        return c * np.clip(1.0 - k / x, 1e-12, None) ** n

    try:
        (c, k), cov = curve_fit(model, r, v, p0=(float(np.max(v)), 1.5), sigma=e, absolute_sigma=True,
                                bounds=((0.0, -np.inf), (np.inf, float(np.min(r)) * 0.999)))
    except (RuntimeError, ValueError) as exc:
        return {**out, "fit_reason": f"the fit did not converge ({exc})"}
    if not np.all(np.isfinite(cov)):
        return {**out, "fit_reason": "the fit's covariance is not finite (the points do not fix both C and k)"}
    chi2 = float(np.sum(((v - model(r, c, k)) / e) ** 2)) / (r.size - 2) if r.size > 2 else None
    return {**out, "c_infinity": float(c), "c_infinity_error": float(math.sqrt(cov[0, 0])), "beverloo_k": float(k),
            "beverloo_k_error": float(math.sqrt(cov[1, 1])), "reduced_chi_squared": chi2}


def continuum_limits(geometry: str, phi: float, phi_w: float, half_angle: float) -> dict:
    """Each model's V/√(g D) at the calibrated φ, φ_w as D/d → ∞ (no size term; Beverloo's with k d/D → 0), or None
    with the reason where it does not apply."""
    from hopper.flow import correlations
    from hopper.flow.discharge import M_OF, dimensionless

    out = {}
    for model in MODELS:
        try:
            if model == "beverloo":
                value = correlations.beverloo(M_OF[geometry], math.radians(half_angle), 1.0, 0.0)
            else:
                value = dimensionless(model, geometry, phi, phi_w, half_angle)
            out[model] = {"value": value, "reason": None}
        except HopperError as exc:
            out[model] = {"value": None, "reason": str(exc)}
    return out


def errors_across_outlets(pts: list[dict], geometry: str, phi: float, phi_w: float, particle_diameter: float) -> dict:
    """Each model's RMS and max relative error (model/DEM − 1) over the points (each at its own D/d) without and with
    the size term (hopper.flow.size; Beverloo has it in its formula): {model: {"off": {...}, "on": {...}}}, each
    {"rms_relative_error", "max_relative_error", "points_scored", "reason"}."""
    from hopper.flow.discharge import dimensionless

    out: dict = {}
    for model in MODELS:
        out[model] = {}
        for term in ("off", "on"):
            d = particle_diameter if term == "on" or model == "beverloo" else None
            errors, reason = [], None
            for p in pts:
                try:
                    value = dimensionless(model, geometry, phi, phi_w, p["half_angle"],
                                          p["outlet_ratio"] * particle_diameter, d)
                except HopperError as exc:
                    reason = str(exc)
                    continue
                errors.append(value / p["dimensionless_discharge"] - 1.0)
            out[model][term] = {"rms_relative_error": float(np.sqrt(np.mean(np.square(errors)))) if errors else None,
                                "max_relative_error": float(np.max(np.abs(errors))) if errors else None,
                                "points_scored": len(errors), "reason": None if errors else reason or "no point"}
    return out


def fits(points_: list[dict], geometry: str, phi: float, phi_w: float, particle_diameter: float) -> list[dict]:
    """Per half-angle: the Beverloo fit of its points (those with a dimensionless discharge and an error), the flow
    patterns of its points, each continuum model's limit beside C_∞ (`relative_difference` = model/C_∞ − 1), and each
    model's error against the points across D/d without and with the size term (errors_across_outlets)."""
    rows = []
    for t in sorted({p["half_angle"] for p in points_}):
        mine = [p for p in points_ if p["half_angle"] == t and p["dimensionless_discharge"] is not None
                and p["dimensionless_discharge_error"]]
        fit = fit_beverloo([p["outlet_ratio"] for p in mine], [p["dimensionless_discharge"] for p in mine],
                           [p["dimensionless_discharge_error"] for p in mine], exponent(geometry))
        limits = continuum_limits(geometry, phi, phi_w, t)
        for entry in limits.values():
            known = entry["value"] is not None and fit["c_infinity"]
            entry["relative_difference"] = entry["value"] / fit["c_infinity"] - 1.0 if known else None
        rows.append({"half_angle": t, "flow_patterns": sorted({p["flow_pattern"] or "none" for p in points_
                                                               if p["half_angle"] == t}),
                     "exponent": exponent(geometry), **fit, "continuum_limits": limits,
                     "model_errors": errors_across_outlets(mine, geometry, phi, phi_w, particle_diameter)})
    return rows
