"""What the radial stress field says about a swept hopper, for a calibrated material (φ ± σ_φ, φ_w ± σ_φw, deg).

Cone: the mass-flow limit is the existence limit of the radial field (hopper.stress.limits.existence_limit; below
φ ≈ 28° it can jump by tens of degrees within a degree of φ, docs/reference.md §3, and the band shows it); its band
is the range of the limit over the centre and the four corners (φ ± σ_φ, φ_w ± σ_φw) of the calibration's
one-standard-error box (a bound where the limit is monotonic in each angle, as it is for φ ≳ 28°). The velocity limit, where the field's
velocity profile first vanishes inside the hopper, is reported beside it as a diagnostic. Wedge: the radial field
gives no plane-flow limit (hopper.stress.limits.plane_flow_limit says why). For both geometries Jenike's own
boundary line, read off his charts (hopper.stress.jenike_chart: the charts of φ = 25°–60°), is given beside it with
its reading and interpolation error and the figures it was read from: the published plane-flow boundary the DEM of a
wedge is compared with.
"""
from __future__ import annotations

import itertools

from hopper.errors import HopperError
from hopper.flow import MODELS, measured
from hopper.flow.discharge import dimensionless


def mass_flow_limit(geometry: str, phi: float, phi_error: float, phi_w: float, phi_w_error: float) -> dict:
    """mass_flow_limit (deg or None), mass_flow_limit_band ([lo, hi] or None), mass_flow_limit_reason,
    velocity_limit (deg or None) with velocity_limit_reason, for a cone Arnold & McLean's closed form
    (arnold_mclean, deg or None, with arnold_mclean_reason), and Jenike's chart (chart_limit with chart_limit_error,
    deg, and chart_limit_sources, the figures; or None with chart_limit_reason)."""
    from hopper.stress.jenike_chart import chart_limit
    from hopper.stress.limits import arnold_mclean_limit, critical_half_angle, velocity_limit

    out: dict = {"mass_flow_limit": None, "mass_flow_limit_band": None, "mass_flow_limit_reason": "",
                 "velocity_limit": None, "velocity_limit_reason": "", "arnold_mclean": None,
                 "arnold_mclean_reason": "a closed form for cones only" if geometry == "wedge" else "",
                 "chart_limit": None, "chart_limit_error": None, "chart_limit_sources": None,
                 "chart_limit_reason": ""}
    try:
        chart = chart_limit(phi, phi_w, geometry)
        out.update(chart_limit=chart.critical_half_angle, chart_limit_error=chart.error,
                   chart_limit_sources=list(chart.sources), chart_limit_reason=chart.method)
    except HopperError as exc:
        out["chart_limit_reason"] = str(exc)
    if geometry == "cone":
        try:
            out["arnold_mclean"] = arnold_mclean_limit(phi, phi_w)
        except HopperError as exc:
            out["arnold_mclean_reason"] = str(exc)
    try:
        out["mass_flow_limit"] = critical_half_angle(phi, phi_w, geometry)
    except HopperError as exc:
        out["mass_flow_limit_reason"] = str(exc)
    if out["mass_flow_limit"] is not None:
        corners = []
        for p, w in itertools.product((phi - phi_error, phi + phi_error), (phi_w - phi_w_error, phi_w + phi_w_error)):
            try:
                corners.append(critical_half_angle(p, max(w, 0.0), geometry))
            except HopperError as exc:
                out["mass_flow_limit_reason"] = f"band incomplete at φ = {p:.2f}°, φ_w = {w:.2f}°: {exc}"
        if corners:
            out["mass_flow_limit_band"] = [min(corners + [out["mass_flow_limit"]]),
                                           max(corners + [out["mass_flow_limit"]])]
    try:
        out["velocity_limit"] = velocity_limit(phi, phi_w, geometry)
        if out["velocity_limit"] is None:
            out["velocity_limit_reason"] = "the velocity profile stays positive up to the existence limit"
    except HopperError as exc:
        out["velocity_limit_reason"] = str(exc)
    return out


def model_errors(points: list[dict], geometry: str, phi: float, phi_w: float, outlet: float,
                 particle_diameter: float, size_term: bool = True, flow_pattern: str = "mass") -> dict:
    """RMS and max relative error of each discharge model (hopper.flow.MODELS) against the DEM points of one flow
    pattern (records with a dimensionless discharge): {model: Score.to_dict()}. size_term: the continuum models take
    the effective outlet D − k d (hopper.flow.size); False scores them without it (Beverloo has it in its formula)."""
    mass = [measured.MeasuredPoint(p["half_angle"], p["dimensionless_discharge"], p["source"]) for p in points
            if p["flow_pattern"] == flow_pattern and p["dimensionless_discharge"] is not None]
    out = {}
    for model in MODELS:
        d = particle_diameter if size_term or model == "beverloo" else None
        try:
            score = measured.score(model, lambda t, m=model, d=d: dimensionless(m, geometry, phi, phi_w, t, outlet, d),
                                   mass)
        except HopperError as exc:  # the material itself is outside the model (e.g. φ_w ≥ φ)
            out[model] = {"model": model, "points_scored": 0, "points_not_applicable": len(mass),
                          "rms_relative_error": None, "max_relative_error": None, "reason": str(exc),
                          "rms_relative_error_reason": str(exc), "max_relative_error_reason": str(exc)}
            continue
        out[model] = score.to_dict()
    return out


def field_comparison(points: list[dict], geometry: str, phi: float, phi_w: float, outlet: float, height: float,
                     band: float) -> list[dict]:
    """Like against like, for every DEM point in mass flow (hopper.crosscheck.profiles): its mass-flow index against
    the index the radial field at the calibrated φ, φ_w predicts over the same bands and slabs (`field_index`,
    `index_difference` = DEM − field), and its velocity profile F(θ)/F(θ_ref) against the field's f(θ)/f(θ_ref), both
    normalised next to the axis (`profile_rms_difference` with its error), each null with its reason where it cannot
    be had."""
    import math

    from hopper.crosscheck.profiles import Profile, field_index, profile_difference
    from hopper.flow.discharge import radial_field

    m = 1 if geometry == "cone" else 0
    rows = []
    for p in points:
        if p["flow_pattern"] != "mass":
            continue
        row = {"half_angle": p["half_angle"], "mass_flow_index": p["mass_flow_index"], "index_error": p["index_error"],
               "field_index": None, "index_difference": None, "field_index_reason": ""}
        profile = p.get("velocity_profile")
        try:
            field = radial_field(phi, phi_w, p["half_angle"], geometry)
        except HopperError as exc:
            why = f"no radial field at the calibrated φ, φ_w: {exc}"
            rows.append({**row, "field_index_reason": why, "profile_rms_difference": None,
                         "profile_rms_difference_error": None, "profile_rms_difference_reason": why})
            continue
        row["field_index"] = field_index(field.velocity, m, math.radians(p["half_angle"]), outlet, height, band)
        row["index_difference"] = p["mass_flow_index"] - row["field_index"]
        if profile is None:
            rows.append({**row, "profile_rms_difference": None, "profile_rms_difference_error": None,
                         "profile_rms_difference_reason": "the point has no DEM velocity profile (no fields, or "
                                                          "too few slabs with particles on the axis)"})
            continue
        rows.append({**row, **profile_difference(Profile.from_dict(profile), field.velocity)})
    return rows


def field_transition(half_angles: list[float], geometry: str, phi: float, phi_w: float, outlet: float,
                     height: float, band: float, threshold: float, step: float = 1.0) -> dict:
    """Where the index the radial field predicts over the DEM's bands (hopper.crosscheck.profiles.field_index) falls
    below `threshold`, over the swept range of half-angles in steps of `step` (deg): the DEM's own criterion applied
    to the theory, so that the DEM's transition and this one are like with like. index.transition's keys; half-angles
    without a field are skipped, and say so if none has one."""
    import math

    import numpy as np

    from hopper.crosscheck import index
    from hopper.crosscheck.profiles import field_index
    from hopper.flow.discharge import radial_field

    m = 1 if geometry == "cone" else 0
    grid = np.arange(min(half_angles), max(half_angles) + 0.5 * step, step)
    values = []
    for t in grid:
        try:
            f = radial_field(phi, phi_w, float(t), geometry).velocity
        except HopperError:
            values.append(None)
            continue
        values.append(field_index(f, m, math.radians(float(t)), outlet, height, band))
    found = index.transition([float(t) for t in grid], values, threshold)
    missing = [float(t) for t, v in zip(grid, values) if v is None]
    if len(missing) == len(values):
        return {**found, "transition_reason": "no radial field at the calibrated φ, φ_w at any swept half-angle"}
    if missing and found["transition_angle"] is None:
        found["transition_reason"] += f" (no radial field at {missing[0]:g}°–{missing[-1]:g}°)"
    return found

