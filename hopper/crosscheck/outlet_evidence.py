"""The outlet sweeps among the DEM points the package holds (hopper/data/crosscheck_dem_points.csv, or a points CSV
of its form): V/√(g D) against D/d per sweep and half-angle, Beverloo's form fitted to each (C_∞, k;
hopper.crosscheck.beverloo_fit) and each model's error across D/d without and with the size term. `hopper
discharge-evidence --fits` prints them as the README's tables. Every point is a DEM result of this project's contact
model, not a measurement.

A sweep over outlets is stored one outlet per label, "COMMAND (DATE, SEEDS), D/d = R"
(hopper.crosscheck.evidence.read_summary); the labels of one sweep share what comes before ", D/d =".
"""
from __future__ import annotations

import re

from hopper.crosscheck.beverloo_fit import fits

#: how an outlet sweep's label ends (one label per outlet size)
OUTLET_LABEL = re.compile(r"^(?P<sweep>.+), D/d = (?P<ratio>[0-9.]+)$")
#: the models' names in the tables
MODEL_NAMES = {"mcjs": "mcjs", "hourglass": "hour-glass", "johanson": "Johanson", "beverloo": "Beverloo"}
#: the models without particle size, whose own limit as D/d → ∞ is put beside C_∞
CONTINUUM = ("mcjs", "hourglass", "johanson")


def outlet_sweeps(summaries: list[dict]) -> list[dict]:
    """The outlet sweeps of `summaries` (hopper.crosscheck.evidence.summaries_from_points): per sweep its geometry,
    material, particle diameter and points, each with its outlet_ratio; sweeps over half-angles are left out."""
    found: dict[str, dict] = {}
    for s in summaries:
        m = OUTLET_LABEL.match(s["sweep"])
        if m is None:
            continue
        sweep = found.setdefault(m["sweep"], {"sweep": m["sweep"], "geometry": s["geometry"],
                                              "material": s["material"], "particle_diameter": s["particle_diameter"],
                                              "points": []})
        sweep["points"] += [{**p, "outlet_ratio": float(m["ratio"])} for p in s["points"]]
    return list(found.values())


def fit_rows(sweeps: list[dict]) -> list[dict]:
    """One row per sweep and half-angle, by geometry, φ and half-angle: its sweep, geometry, material and points
    (outlet_ratio, V/√(g D), error, flow pattern), with hopper.crosscheck.beverloo_fit.fits (C_∞, k, χ²/dof, the
    continuum limits, the models' errors across D/d)."""
    rows = []
    for s in sweeps:
        m = s["material"]
        for fit in fits(s["points"], s["geometry"], m["phi"], m["phi_w"], s["particle_diameter"]):
            mine = sorted((p for p in s["points"] if p["half_angle"] == fit["half_angle"]),
                          key=lambda p: p["outlet_ratio"])
            rows.append({"sweep": s["sweep"], "geometry": s["geometry"], "phi": m["phi"], "phi_w": m["phi_w"],
                         **fit, "points": mine})
    return sorted(rows, key=lambda row: (row["geometry"], row["phi"], row["half_angle"]))


def _name(row: dict) -> str:
    return f"{row['geometry']} {row['half_angle']:g}°, φ {row['phi']:.1f}°"


def _pm(value: float | None, error: float | None, digits: int) -> str:
    return "n/a" if value is None else f"{value:.{digits}f} ± {error:.{digits}f}"


def _rms(score: dict) -> str:
    return "n/a" if score["rms_relative_error"] is None else f"{100 * score['rms_relative_error']:.0f}"


def _relative(limit: dict) -> str:
    return "n/a" if limit["relative_difference"] is None else f"{100 * limit['relative_difference']:+.0f} %"


def _before_after(model: str, errors: dict) -> str:
    """RMS % without → with the size term; one number for Beverloo (it has the term in its formula) and "n/a" for
    a model that gives no rate for these points."""
    if model == "beverloo" or errors["off"]["rms_relative_error"] is None:
        return _rms(errors["on"])
    return f"{_rms(errors['off'])} → {_rms(errors['on'])}"


def points_table(rows: list[dict]) -> str:
    """V/√(g D) (V/√(g B) for a slot) of each sweep's points, a row per D/d and a column per sweep and half-angle;
    "f" marks a point in funnel flow."""
    ratios = sorted({p["outlet_ratio"] for row in rows for p in row["points"]})
    lines = ["| D/d (B/d) | " + " | ".join(_name(row) for row in rows) + " |", "|---" * (len(rows) + 1) + "|"]
    for r in ratios:
        cells = []
        for row in rows:
            p = next((p for p in row["points"] if p["outlet_ratio"] == r), None)
            cells.append("" if p is None else _pm(p["dimensionless_discharge"], p["dimensionless_discharge_error"], 3)
                         + (" f" if p["flow_pattern"] == "funnel" else ""))
        lines.append(f"| {r:g} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def fits_table(rows: list[dict]) -> str:
    """Per sweep and half-angle: the D/d range, Beverloo's fit (C_∞ = V/√(g D) as D/d → ∞, k, χ²/dof), each
    continuum model's own limit against C_∞, and each model's RMS error across D/d without → with the size term
    (Beverloo has it in its formula)."""
    head = ["DEM sweep", "D/d", "C_∞", "k", "χ²/dof", "continuum models at D/d → ∞, vs C_∞",
            *(f"{MODEL_NAMES[m]} RMS %" for m in MODEL_NAMES)]
    lines = ["| " + " | ".join(head) + " |", "|---" * len(head) + "|"]
    for row in rows:
        ratios = [p["outlet_ratio"] for p in row["points"]]
        limit = ", ".join(f"{MODEL_NAMES[m]} {_relative(row['continuum_limits'][m])}" for m in CONTINUUM)
        chi2 = "n/a" if row["reduced_chi_squared"] is None else f"{row['reduced_chi_squared']:.1f}"
        errors = [_before_after(m, row["model_errors"][m]) for m in MODEL_NAMES]
        lines.append(f"| {_name(row)} | {min(ratios):g}–{max(ratios):g} | "
                     f"{_pm(row['c_infinity'], row['c_infinity_error'], 3)} | "
                     f"{_pm(row['beverloo_k'], row['beverloo_k_error'], 2)} | {chi2} | {limit} | "
                     + " | ".join(errors) + " |")
    return "\n".join(lines)


def markdown(rows: list[dict]) -> str:
    """The two tables, the points and then the fits, each with what it holds."""
    return "\n".join([points_table(rows), "",
                      "V/√(g D) (V/√(g B) for slots) of the DEM points: the mean over the sweep's fill seeds with "
                      "its standard error; f: funnel flow.", "",
                      fits_table(rows), "",
                      "Beverloo's form V/√(g D) = C_∞ (1 − k d/D)^n fitted to each column (n = 5/2 cone, 3/2 slot); "
                      "the models' RMS errors across D/d without → with the size term D − k d, k = 1.5. "
                      "DEM results of this project's contact model, not measurements."])
