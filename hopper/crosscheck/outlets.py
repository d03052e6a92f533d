"""`hopper crosscheck --outlets`: the DEM over outlet sizes at fixed half-angles, and Beverloo's law fitted to it.

Each half-angle is run at several outlet sizes R = D/d (B/d for a slot), keeping the converging height and the
fill height in outlet diameters (hopper.crosscheck.scenes.at_outlet), each from the sweep's fill seeds
(hopper.crosscheck.ensemble). Per half-angle the dimensionless discharges V/√(g D) of the points are fitted, by
weighted least squares with the points' errors, to Beverloo's form (Beverloo, Leniger & van de Velde 1961, Chem.
Eng. Sci. 15, 260–269; docs/reference.md §4.1):

    cone:  W = C ρ_b √g (D − k d)^(5/2)   ⇔   V/√(g D) = C_∞ (1 − k/R)^(5/2),   C_∞ = 4 C/π,
    slot:  W = C ρ_b √g (B − k d)^(3/2) per metre of slot   ⇔   V/√(g B) = C_∞ (1 − k/R)^(3/2),   C_∞ = C,

with V = W/(ρ_b A_o) as the DEM points define it (hopper.crosscheck.points). C_∞ is the DEM's dimensionless discharge
extrapolated to D/d → ∞, the limit the continuum models describe, and k the empty-annulus size correction of this
material. Each continuum model's V/√(g D) at the calibrated φ, φ_w without any size term is put beside C_∞: the
theory's error in its own limit, measured. All points are DEM results of this contact model, not measurements.
"""
from __future__ import annotations

import csv
import io
import math
import os
import time
from collections.abc import Callable, Sequence

import numpy as np

from hopper import files
from hopper.provenance import machine
from hopper.crosscheck import ensemble, index, points, scenes, sweep
from hopper.crosscheck.engines import EngineChoice
from hopper.dem.scene import MAX_STATIC_OVERLAP, Scene
from hopper.errors import HopperError, InvalidInput
from hopper.flow import MODELS


def check_outlets(ratios: Sequence[float]) -> list[float]:
    """Distinct outlet sizes in particle diameters (> 1), sorted; InvalidInput for fewer than three (two constants
    are fitted) or one out of range."""
    for r in ratios:
        if not (math.isfinite(r) and r > 1.0):
            raise InvalidInput(f"--outlets: {r:g} is not an outlet size in particle diameters (need more than 1)")
    out = sorted(set(ratios))
    if len({f"{r:g}" for r in out}) < len(out):
        raise InvalidInput("--outlets: two sizes agree to six significant figures (their runs would share a file)")
    if len(out) < 3:
        raise InvalidInput(f"--outlets: {len(out)} distinct sizes; the fit of C and k needs at least 3")
    return out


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


def run_outlet_sweep(scene_file: str, half_angles: Sequence[float], outlets: Sequence[float], output: str,
                     jobs: int = 1, quick: bool = False, calibration_file: str | None = None,
                     progress: Callable[[str], None] | None = None, calibrator: Callable | None = None,
                     on_point: Callable[[int, int], None] | None = None, seeds: int | None = None,
                     scheduler=None, engines: EngineChoice | None = None,
                     charts: Callable[[dict, str], None] | None = None,
                     max_overlap: float | None = None, max_particle_steps: float | None = None) -> dict:
    """The sweep over outlet sizes (module docstring) with hopper.crosscheck.sweep's directory, resume, seeds,
    executors and engines (hopper.crosscheck.engines: the large outlets may run in LAMMPS); returns the summary
    (also summary.json, and points.csv with a row per half-angle and outlet); charts(summary, output) writes its
    chart (hopper.charts.crosscheck.save_outlet_charts; None: no chart). Where an outlet's deeper fill would press the
    contacts together by `max_overlap` of the smallest diameter or more (None: the most a scene accepts,
    MAX_STATIC_OVERLAP), its contacts are stiffened just enough
    (hopper.crosscheck.scenes.stiffen); each point records the stiffness it ran with. An outlet whose run may take
    more than the package's work limit at its step limits gets `max_particle_steps` as its own (None: it is refused;
    hopper.crosscheck.scenes.allow_work)."""
    say = progress or (lambda msg: None)
    half_angles = sweep.check_half_angles(half_angles)
    outlets = check_outlets(outlets)
    max_overlap = scenes.check_max_overlap(max_overlap)
    max_particle_steps = scenes.check_max_particle_steps(max_particle_steps)
    setup = sweep.prepare(scene_file, output, quick, calibration_file, seeds, jobs, say, calibrator,
                          identity_extra={"outlets": outlets, "max_overlap": max_overlap,
                                          "max_particle_steps": max_particle_steps}, warn_clogging=False,
                          identity_defaults={"max_overlap": MAX_STATIC_OVERLAP, "max_particle_steps": None})
    base, cal = setup.base, setup.calibration
    at = {(t, r): scenes.at_outlet(base, r, t, cal["solid_fraction"], max_overlap, setup.seeds, max_particle_steps)
          for t in half_angles for r in outlets}
    for r in outlets:  # clogging depends on the outlet: warn for each size that the literature says may clog
        for warning in scenes.clogging_warnings(at[(half_angles[0], r)]):
            say(f"crosscheck: warning: {warning}")
    swept = {sweep.Run(t, s, r): scenes.with_seed(at[(t, r)], s)
             for t in half_angles for r in outlets for s in setup.seeds}
    start = time.perf_counter()
    engines = engines or EngineChoice()
    records, _ = sweep.run_all(output, swept, setup.threshold, jobs, scheduler, say, on_point, engines)
    pts = [{**ensemble.point([records[sweep.Run(t, s, r)] for s in setup.seeds], setup.threshold), "outlet_ratio": r,
            **stiffness_of(at[(t, r)]), "max_particle_steps": at[(t, r)].run["max_particle_steps"]}
           for t in half_angles for r in outlets]
    geometry = base.geometry
    summary = {"model": "crosscheck outlets", "scene": base.name, "geometry": geometry, "engine": engines.describe(),
               "quick": quick, "seeds": setup.seeds, "outlets": outlets,
               "material": {k: cal[k] for k in ("phi", "phi_error", "phi_w", "phi_w_error", "bulk_density",
                                                "solid_fraction")},
               "particle_diameter": base.diameter, "density": base.density,
               "mass_flow_threshold": setup.threshold, "max_overlap": max_overlap, **stiffness_of(base),
               "max_particle_steps": max_particle_steps,
               "fit_form": ("V/√(g D) = C_∞ (1 − k d/D)^n, n = 5/2 (cone) or 3/2 (slot per metre): Beverloo's "
                            "W = C ρ_b √g (D − k d)^n"),
               "fits": fits(pts, geometry, cal["phi"], cal["phi_w"], base.diameter), "points": pts,
               "source": points.source(base.name), "wall_time": time.perf_counter() - start, **machine()}
    sweep.check_finite(summary)
    files.write_text(os.path.join(output, "points.csv"), outlet_points_csv(pts), "points.csv")
    sweep.write_json(os.path.join(output, "summary.json"), summary, "summary.json")
    if charts is not None:
        charts(summary, output)
    return summary


def stiffness_of(scene: Scene) -> dict[str, float]:
    """The normal stiffness of a scene's [contact] and [wall_contact] laws (N/m, per metre of depth for discs, or
    N/m² for Hertz), as {table}_stiffness."""
    return {"contact_stiffness": scene.particle_law.stiffness, "wall_contact_stiffness": scene.wall_law.stiffness}


#: points.csv of a sweep over outlets
OUTLET_COLUMNS = ("half_angle_deg", "outlet_ratio", "dimensionless_discharge", "error", "seed_scatter",
                  "flow_pattern", "mass_flow_index", "index_error", "source")


def outlet_points_csv(pts: list[dict]) -> str:
    """One row per half-angle and outlet with a discharge rate (OUTLET_COLUMNS)."""
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(OUTLET_COLUMNS)
    for p in pts:
        if p["dimensionless_discharge"] is None:
            continue
        writer.writerow([f"{p['half_angle']:g}", f"{p['outlet_ratio']:g}", points.cell(p["dimensionless_discharge"]),
                         points.cell(p["dimensionless_discharge_error"]),
                         points.cell(p["dimensionless_discharge_seed_scatter"]), p["flow_pattern"] or index.UNDETERMINED,
                         points.cell(p["mass_flow_index"]), points.cell(p["index_error"]), p["source"]])
    return buffer.getvalue()
