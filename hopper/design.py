"""`hopper design`: the whole analysis of one hopper, answering only what the scene asks, each question with the
cheapest model that answers it, every number with its model, its stated error and its time.

Model choice, per question:
* flow pattern (cone): Arnold–McLean's closed form answers when the hopper is clearly inside or outside mass flow:
  the radial-field limit is never below θ_AM and for φ ≥ 30° at most AM_GAP above it (tests/stress/test_limits.py).
  Otherwise, and below φ = 30°, the radial field's existence limit is solved (a few ms); θ_AM ≤ 0 is no limit. A
  cone whose field's velocity vanishes inside the hopper (stagnant wall material, mcjs does not apply) is funnel
  flow, and a limit search that fails leaves the pattern undetermined. Where that path finds a field, every criterion
  of hopper.stress.criteria is reported, and a half-angle inside their spread has an uncertain pattern (below φ = 28°
  the spread, not a solver tolerance, is the margin's error: docs/reference.md §3.6). A wedge has no plane-flow
  limit from the radial field (docs/reference.md §3.3): its limit is read from Jenike's plane-flow chart
  (hopper.stress.jenike_chart, §3.5) with the reading error, undetermined outside the charts. A flat
  bottom (half-angle 90°) always holds a stagnant zone: funnel flow.
* discharge: the closed forms (hour-glass, Johanson, Beverloo) and `mcjs` (the radial field with inertia, a few ms),
  in mass flow; in funnel flow only Beverloo (its Rose–Tanaka factor is 1, the flat-bottom form, once the wall is
  flatter than the stagnant zone); none where the particles cannot pass the outlet (≤ k d) or are not denser than
  the fluid. It leads with the recommended one, the model with the smallest measured error against the DEM evidence
  for the scene (in the flow pattern the DEM found there, where a sweep measured it), with its band
  (hopper.flow.recommend), whose rate the regime checks take; the outlet and regime steps qualify it (`qualified`).
* wall loads: the radial field, the slice method, EN 1991-4's filling load and Janssen (hopper.stress.walls), the
  peak over them; in funnel flow the filling load and Janssen; Janssen alone for a flat bottom; a wall-friction
  table's φ_w at the stress the loads act at (WallFriction.at_load).
* outlet: Jenike's design (hopper.outlet.design) against arching in mass flow, against ratholes in funnel flow.
* funnel-flow field: the kinematic model (FiPy) for a flat-bottomed bin.
* regime: the dimensional checks of hopper.regime at the outlet, before the quasi-static results are trusted.
* DEM: only when [analysis] dem = true.

Every step answers with its typed result (hopper.steps), which carries its Outcome (hopper.results: the model, the
status "answered", "not_applicable", "failed" or "skipped", why, the stated error, the time); `Design.to_dict` (the
JSON of `hopper design --json`), the text summary and the report are written from them. A step stopped by a
HopperError keeps the status of the exception's type and its message, and the design goes on; a flow pattern that
could not be found is "undetermined" for the steps after it, never an assumed mass flow.
"""
from __future__ import annotations

import functools
import math
import time
from dataclasses import dataclass, field, replace

from hopper.errors import HopperError, InvalidInput, NoMassFlowLimit, NoRadialField, SolverFailure
from hopper.results import ANSWERED, FAILED, NOT_APPLICABLE, SKIPPED, Outcome, outcome_of, status_of
from hopper.scene import DesignScene, dem_scene_dict, lacking
from hopper.steps import (AssumedPattern, Dem, Discharge, FlowPattern, FunnelFlow, Outlet, PeakWallStress, Regime,
                          Unanswered, WallAngle, WallLoads)

AM_GAP = {30.0: 1.2, 40.0: 0.35, 50.0: 0.15, 60.0: 0.07}
"""The largest gap (deg) between the radial-field limit and Arnold–McLean for φ_w = 0–0.9 φ (measured, docs/reference.md §3.6)."""


def am_gap(phi: float) -> float | None:
    """The bound on limit − θ_AM at φ (deg), the measured gap of the nearest tabulated φ at or below it; None below
    30° (there Arnold–McLean does not describe the limit)."""
    below = [p for p in AM_GAP if p <= phi]
    return AM_GAP[max(below)] if below else None


@dataclass
class Design:
    """Everything `hopper design` asked of one scene: each step's typed result (hopper.steps) by name, in the order
    run, those not answered among them with their status and reason."""

    scene: DesignScene
    steps: dict = field(default_factory=dict)

    @property
    def ran(self) -> dict:
        """The steps that ran to their typed result, whatever its status (an undetermined flow pattern fails)."""
        return {n: s for n, s in self.steps.items() if not isinstance(s, Unanswered)}

    @property
    def skipped(self) -> dict:
        """{name: reason} of the steps that did not run to a result: skipped, or stopped by an exception."""
        return {n: s.outcome.reason for n, s in self.steps.items() if isinstance(s, Unanswered)}

    @property
    def not_asked(self) -> dict:
        """{name: what it needs} of the answers the scene lacks the data for (hopper.scene.lacking; so not asked,
        and not run); the funnel-flow field only for a flat bottom, the one hopper it answers for."""
        s = self.scene
        return {name: f"needs {need}" for name, need in lacking(s.material, s.hopper).items()
                if name != "funnel_flow" or s.hopper.flat_bottom}

    def to_dict(self) -> dict:
        answered = self.ran
        return {"model": "hopper design", "scene": self.scene.to_dict(),
                **{name: step.to_dict() for name, step in self.steps.items()},
                "skipped": self.skipped, "not_asked": self.not_asked,
                "steps": [{"name": n, "model": s.model, "seconds": s.seconds, "status": s.status}
                          for n, s in answered.items()],
                "total_time": sum(s.seconds for s in answered.values())}


#: the model of each step, named where the step did not get far enough to name its own (skipped or failed)
STEP_MODELS = {
    "flow_pattern": "flow pattern (Arnold–McLean, the radial stress field or Jenike's plane-flow chart)",
    "discharge": "discharge models (hopper.flow.recommend)",
    "wall_loads": "radial stress field, slice method (discharge), EN 1991-4's filling load and Janssen "
                  "(hopper.stress.walls)",
    "outlet": "Jenike outlet design (hopper.outlet.design)",
    "funnel_flow": "kinematic model (hopper.flow.kinematic)",
    "regime": "dimensional analysis at the outlet (Brennen 2005, §13.3, §13.6)",
    "dem": "DEM (hopper.dem; DEM values, not measurements)",
}


def _timed(name: str, run, skips: bool = False):
    """The typed result of run() with the time it took (s) in its outcome; a HopperError it raises becomes an
    Unanswered step with the status of its type (hopper.results.status_of) and its message. InvalidInput is bad input
    (exit 2 in the CLI) unless the step `skips`: then it names what the scene does not give that step's model."""
    start = time.perf_counter()
    try:
        result = run()
    except HopperError as exc:
        if isinstance(exc, InvalidInput) and not skips:
            raise
        result = Unanswered(outcome_of(STEP_MODELS[name], exc))
    return replace(result, outcome=result.outcome.timed(time.perf_counter() - start))


RADIAL_MODEL = "radial stress field existence limit (Jenike)"


def _verdict(model: str, pattern: str, limit: float | None, half_angle: float, margin_error: float | None,
             reasons: list[str], uncertain: bool = False, status: str = ANSWERED) -> FlowPattern:
    """The flow-pattern result: the pattern, the mass-flow limit (deg) and the margin to it, whether the evidence
    leaves the pattern uncertain, and why; `status` not answered (an undetermined pattern) takes the reasons as its
    reason."""
    reason = "; ".join(reasons) or None
    return FlowPattern(Outcome(model, status, None if status == ANSWERED else reason,
                               None if limit is None else margin_error),
                       pattern, uncertain, limit, None if limit is None else limit - half_angle, reason)


#: below this φ (deg) the existence limit is ill-conditioned and the criteria's spread is the margin's error
#: (docs/reference.md §3.1, §3.6: for 25° ≤ φ ≲ 28° the limit is edge-limited, quoted to ±0.1° as a number only)
ILL_CONDITIONED_BELOW_PHI = 28.0


def _with_criteria(result: FlowPattern, phi: float, phi_w: float, half_angle: float) -> FlowPattern:
    """The verdict with every mass-flow criterion of hopper.stress.criteria beside it and their spread; uncertain if
    the half-angle lies inside the spread, and below φ = 28° the spread as the margin's error."""
    from hopper.stress.criteria import mass_flow_criteria

    criteria = mass_flow_criteria(phi, phi_w)
    spread = criteria.spread
    outcome, uncertain, reason = result.outcome, result.uncertain, result.reason
    if spread is not None and phi < ILL_CONDITIONED_BELOW_PHI and result.mass_flow_limit is not None:
        outcome = replace(outcome, error=spread[1] - spread[0])
    if criteria.inside_spread(half_angle):
        uncertain = True
        reason = "; ".join(filter(None, [
            f"uncertain: the half-angle {half_angle:g}° lies inside the spread of the mass-flow criteria, "
            f"{spread[0]:.2f}°–{spread[1]:.2f}° ({criteria.summary()}; docs/reference.md §3.6)", reason]))
    return replace(result, outcome=outcome, uncertain=uncertain, reason=reason, criteria=criteria)


def _wedge_pattern(phi: float, phi_w: float, half_angle: float) -> FlowPattern:
    """A wedge's flow pattern from Jenike's plane-flow boundary line (hopper.stress.jenike_chart), with the chart's
    reading and interpolation error as the margin's error; uncertain within that error of the line; undetermined,
    saying why, outside the charts."""
    from hopper.errors import AboveChartLine, OutsideChart
    from hopper.stress.jenike_chart import chart_limit

    try:
        chart = chart_limit(phi, phi_w, "wedge")
    except AboveChartLine as exc:
        return _verdict("Jenike's plane-flow boundary chart, pixel-read (hopper.stress.jenike_chart)", "funnel", None,
                        half_angle, None, [f"Jenike's plane-flow chart gives mass flow at no half-angle: {exc}"])
    except OutsideChart as exc:
        return _verdict("none", "undetermined", None, half_angle, None, [
            "the wedge radial field gives no plane-flow mass-flow limit (docs/reference.md §3.3) and Jenike's "
            f"plane-flow chart does not cover this material: {exc}"], status=NOT_APPLICABLE)
    limit, error = chart.critical_half_angle, chart.error
    pattern, uncertain = chart.pattern_at(half_angle)
    reasons = [f"read from {', '.join(chart.sources)}"]
    if uncertain:
        reasons.insert(0, f"uncertain: the half-angle {half_angle:g}° lies within the chart's error (±{error:.2f}°) "
                          "of Jenike's plane-flow boundary")
    return _verdict("Jenike's plane-flow boundary chart, pixel-read (hopper.stress.jenike_chart)", pattern, limit,
                    half_angle, error, reasons, uncertain)


def _stagnant_wall(phi: float, phi_w: float, half_angle: float) -> tuple[str, str, str] | None:
    """Where the radial field exists at this cone's half-angle: None if its velocity stays positive up to the wall,
    else ("funnel", why, "answered"): f(θ) vanishes inside the hopper, the material next to the wall is stagnant and
    `mcjs` does not apply (docs/reference.md §2.5, §9.4), which is funnel flow whatever the existence criterion says;
    ("undetermined", why, status) when the field at this half-angle does not exist or does not converge, the status
    of the exception's type. The field is the discharge step's (hopper.flow.discharge.radial_field_checked, cached),
    so `mcjs` does not solve it again."""
    from hopper.flow.discharge import radial_field_checked

    try:
        zero = radial_field_checked(phi, phi_w, half_angle, "cone").velocity_zero_angle
    except (NoRadialField, SolverFailure) as exc:
        return "undetermined", f"the radial field at this half-angle could not be solved: {exc}", status_of(exc)
    if zero is None:
        return None
    why = (f"the field's velocity vanishes at θ = {zero:.2f}° inside this hopper (half-angle {half_angle:g}°): the "
           "material next to the wall is stagnant and mcjs does not apply (docs/reference.md §2.5), so it is funnel "
           "flow although the radial field exists there")
    return "funnel", why, ANSWERED


def _arnold_mclean(phi: float, phi_w: float) -> tuple[float | None, str | None]:
    """Arnold–McLean's limit (deg) where it is one, else None and why (hopper.stress.limits.arnold_mclean_limit)."""
    from hopper.stress.limits import arnold_mclean_limit

    try:
        return arnold_mclean_limit(phi, phi_w), None
    except (NoMassFlowLimit, NoRadialField) as exc:
        return None, str(exc)


def flow_pattern(scene: DesignScene) -> FlowPattern:
    """Mass or funnel flow, with the margin to the mass-flow limit (deg), the model that decided it and the φ_w it
    took (a table's at its lowest stress: the outlet, where the stresses are small, governs the mass-flow limit;
    Material.wall_angle)."""
    m = scene.material
    source = ("given (material.phi_w)" if m.phi_w is not None else
              f"material.wall_friction at its lowest stress, {m.wall_friction.points[0][0]:g} kPa (the outlet governs "
              "the mass-flow limit)")
    return replace(_flow_pattern(scene), wall=WallAngle(m.wall_angle, source))


def _flow_pattern(scene: DesignScene) -> FlowPattern:
    """Mass or funnel flow, with the margin to the mass-flow limit (deg) and the model that decided it.

    Decided by exception type and result, never by message text: no radial field at any half-angle (NoRadialField)
    is funnel flow; a solver that fails (SolverFailure) leaves it undetermined with the reason and status "failed";
    a field whose velocity vanishes inside the hopper is funnel flow (`_stagnant_wall`), as a flat bottom is."""
    from hopper.stress.limits import existence_limit

    m, h = scene.material, scene.hopper
    if h.flat_bottom:
        return _verdict("flat bottom", "funnel", None, h.half_angle, None,
                        ["a flat bottom (half-angle 90°) holds a stagnant zone beside the outlet"])
    if h.geometry == "wedge":
        return _wedge_pattern(m.phi, m.wall_angle, h.half_angle)
    gap = am_gap(m.phi)
    am, am_reason = _arnold_mclean(m.phi, m.wall_angle)
    if gap is not None and am is not None and (h.half_angle <= am or h.half_angle > am + gap):
        model = f"Arnold–McLean closed form (the radial-field limit lies within [θ_AM, θ_AM + {gap:g}°] for φ ≥ 30°)"
        if h.half_angle > am + gap:
            return _verdict(model, "funnel", am, h.half_angle, gap, ["beyond the mass-flow limit"])
        stagnant = _stagnant_wall(m.phi, m.wall_angle, h.half_angle)
        if stagnant is not None:
            return _verdict(model, stagnant[0], am, h.half_angle, gap, [stagnant[1]], status=stagnant[2])
        return _verdict(model, "mass", am, h.half_angle, gap,
                        [f"mass flow by a margin of at least this (the limit is at most {gap:g}° higher)"])
    notes = [] if am_reason is None or m.phi < 30.0 else [am_reason]
    try:
        limit = existence_limit(m.phi, m.wall_angle, "cone")
    except NoRadialField as exc:
        return _verdict(RADIAL_MODEL, "funnel", None, h.half_angle, None, [str(exc), *notes])
    except SolverFailure as exc:
        return _verdict(RADIAL_MODEL, "undetermined", None, h.half_angle, None, [str(exc)], status=FAILED)
    margin_error = (0.001 if m.phi >= 28.0 else 0.1) if m.phi >= 25.0 else None
    if m.phi < 25.0:
        notes.append("below φ = 25° the existence limit is indicative only (docs/reference.md §3.1): its error is the "
                     "spread of the criteria")
    if limit is None:
        notes.append(f"the conical radial field exists up to 89.9° (φ = {m.phi:g}°, φ_w = {m.wall_angle:g}°): "
                     "no existence limit below a flat bottom")
    if limit is not None and h.half_angle > limit:
        return _with_criteria(_verdict(RADIAL_MODEL, "funnel", limit, h.half_angle, margin_error, notes),
                              m.phi, m.wall_angle, h.half_angle)
    stagnant = _stagnant_wall(m.phi, m.wall_angle, h.half_angle)
    pattern, status = ("mass", ANSWERED) if stagnant is None else (stagnant[0], stagnant[2])
    return _with_criteria(_verdict(RADIAL_MODEL, pattern, limit, h.half_angle, margin_error,
                                   notes if stagnant is None else [stagnant[1], *notes], status=status),
                          m.phi, m.wall_angle, h.half_angle)


def discharge(scene: DesignScene, pattern: str, uncertain: bool = False) -> Discharge:
    """Every discharge model of the flow pattern (hopper.flow.recommend.models_for), the spread of their rates, and
    the recommended one with its error band from the measured errors (hopper.flow.recommend, docs/reference.md
    §4.9); the size term D − k d where the particle diameter is known. Not applicable, saying why, where no model
    gives a rate."""
    from hopper.flow.recommend import models_for, recommended_discharge

    m, h, f = scene.material, scene.hopper, scene.fluid
    half = min(h.half_angle, 89.99) if h.flat_bottom else h.half_angle
    if m.particle_density is not None and m.particle_density <= f.density:
        why = (f"the particles (ρ_s = {m.particle_density:g} kg/m³) are not denser than the fluid (ρ_f = "
               f"{f.density:g} kg/m³): buoyancy stops them discharging under gravity, no model gives a rate")
        return Discharge(Outcome(", ".join(models_for(pattern)), NOT_APPLICABLE, why), (), None, None, why)
    found, recommendation = recommended_discharge(pattern, uncertain, checked=True, geometry=h.geometry, phi=m.phi,
                                                  phi_w=m.wall_angle, half_angle=half, outlet=h.outlet,
                                                  density=m.bulk_density, particle_diameter=m.particle_diameter,
                                                  annulus_k=m.annulus_k)
    model = ", ".join(models_for(recommendation.flow_pattern))
    rates = [r.mass_flow_rate_kg_s for r in found if r.applies]
    spread = max(rates) / min(rates) if len(rates) > 1 else None
    reasons = {r.reason for r in found}
    why = None if rates else reasons.pop() if len(reasons) == 1 else "no model applies to this hopper"
    outcome = (Outcome(model, error=recommendation.relative_error) if rates else
               Outcome(model, NOT_APPLICABLE, why))
    return Discharge(outcome, tuple(found), recommendation, spread, why)


def wall_angle_used(scene: DesignScene, stress_of, what: str) -> WallAngle:
    """φ_w for a load (deg), where it came from and the stress it was read at from a table: the given φ_w, or the
    table's at the stress `what` the load acts at (WallFriction.at_load; stress_of(φ_w) in kPa)."""
    phi_w, stress = scene.material.wall_friction.at_load(stress_of)
    if stress is None:
        return WallAngle(phi_w, "given (material.phi_w)")
    return WallAngle(phi_w, f"material.wall_friction at the stress it acts at: {what}, {stress:.4g} kPa", stress)


def wall_loads(scene: DesignScene, pattern: str) -> WallLoads:
    """The peak wall normal stress and where it acts, and the switch stress; φ_w from a table at the peak stress.
    Heights are above the hopper's (virtual) apex, for a flat bottom above the bin floor. The profile along the wall
    (hopper.stress.walls.WallLoads, 101 rows) in mass flow, None otherwise (a flat bottom: Janssen's bin alone;
    funnel flow: the filling load and Janssen, which need no radial field)."""
    import numpy as np

    m, h = scene.material, scene.hopper
    if h.flat_bottom:
        from hopper.stress.janssen import JAKY_SOURCE, JanssenBin, jaky_lateral_ratio

        section = "circular" if h.geometry == "cone" else "plane"

        def peak(phi_w: float) -> float:
            return float(JanssenBin(section, h.bin_width, m.bulk_density, jaky_lateral_ratio(m.phi),
                                    math.tan(math.radians(phi_w)), JAKY_SOURCE).wall_normal_pa(h.bin_height)) / 1e3

        wall = wall_angle_used(scene, peak, "Janssen's wall normal stress at the bottom of the bin")
        return WallLoads(Outcome("Janssen (bin wall, at its bottom)"), PeakWallStress(peak(wall.phi_w), 0.0,
                                                                                      "the bin floor", "bin"),
                         wall, "a flat bottom: Janssen's bin pressure")
    if pattern == "funnel":
        from hopper.stress.walls import filling_loads_checked

        def filled(phi_w: float):
            return filling_loads_checked(m.phi, phi_w, h.half_angle, h.geometry, h.outlet, h.bin_width,
                                         h.bin_height, m.bulk_density, rows=101)

        def funnel_peak(phi_w: float) -> tuple[float, float, str]:
            f = filled(phi_w)
            hopper, bin_ = f.hopper_wall_normal_pa / 1e3, f.bin_wall_normal_pa / 1e3
            i, j = int(np.argmax(hopper)), int(np.argmax(bin_))
            transition = f.filling_slice.transition_height_m
            if hopper[i] >= bin_[j]:  # the hopper's top is F_f σ_vt ≥ 0.8 σ_vt: the bin's K σ_vt wins only if K > F_f
                return float(hopper[i]), float(f.heights_m[i]), "hopper"
            return float(bin_[j]), transition + h.bin_height - float(f.bin_depths_m[j]), "bin"

        wall = wall_angle_used(scene, lambda w: funnel_peak(w)[0], "the peak wall normal stress")
        stress, height, region = funnel_peak(wall.phi_w)
        return WallLoads(Outcome("EN 1991-4 filling load in the hopper, Janssen in the bin (hopper.stress.walls)"),
                         PeakWallStress(stress, height, "the hopper's virtual apex", region,
                                        "filling (EN 1991-4)" if region == "hopper" else None),
                         wall, "funnel flow: the hopper wall's passive (discharge) stresses do not develop; the hopper "
                               "carries its filling load (EN 1991-4's F_f), the bin Janssen's pressure")
    from hopper.stress.walls import wall_loads_checked

    @functools.lru_cache(maxsize=None)  # a table's φ_w: at_load solves the loads at the angle it returns, used below again
    def loads(phi_w: float):
        return wall_loads_checked(m.phi, phi_w, h.half_angle, h.geometry, h.outlet, h.bin_width, h.bin_height,
                                  m.bulk_density, rows=101)

    def peak_of(result) -> tuple[str, np.ndarray]:
        profiles = {"radial field": result.wall_normal_kpa, "slice method": result.slice_wall_normal_kpa,
                    "filling (EN 1991-4)": result.filling_wall_normal_kpa}
        return max(profiles.items(), key=lambda item: float(np.max(item[1])))

    wall = wall_angle_used(scene, lambda w: float(np.max(peak_of(loads(w))[1])), "the peak wall normal stress")
    result = loads(wall.phi_w)
    name, values = peak_of(result)
    i = int(np.argmax(values))
    return WallLoads(Outcome(STEP_MODELS["wall_loads"]),
                     PeakWallStress(float(values[i]), float(result.heights_m[i]), "the hopper's virtual apex",
                                    result.region[i], name), wall, "; ".join(result.caveats) or None, result)


def outlet(scene: DesignScene, pattern: str) -> Outlet:
    """Jenike's outlet design for the flow pattern found."""
    from hopper.outlet.design import outlet_design_checked

    m, h = scene.material, scene.hopper
    funnel = pattern == "funnel"
    bin_ = {}
    if funnel:  # the rathole design takes the consolidation at the bottom of the bin
        if h.bin_width is None or h.bin_height is None:
            raise InvalidInput("the funnel-flow outlet design (ratholes) needs hopper.bin_width and hopper.bin_height")
        bin_ = {"bin_width": h.bin_width, "bin_height": h.bin_height}
    design = outlet_design_checked(m.phi, m.wall_friction, min(h.half_angle, 89.99), h.geometry, m.flow_function,
                                   m.bulk_density, "funnel" if funnel else "mass", **bin_)
    return Outlet(Outcome(design.method), design)


def funnel_flow(scene: DesignScene) -> FunnelFlow:
    """The kinematic model's velocity field in a flat-bottomed bin."""
    from hopper.flow.kinematic import solve_kinematic

    m, h = scene.material, scene.hopper
    flow = solve_kinematic(h.geometry, h.bin_width, h.outlet, h.bin_height, m.b_coefficient, cells=100, steps=100)
    return FunnelFlow(Outcome(flow.model), flow)


def regime(scene: DesignScene, velocity: float | None) -> Regime:
    """The regime checks at the outlet (hopper.regime); not applicable without an outlet velocity."""
    from hopper import regime as checks_module

    m, h = scene.material, scene.hopper
    model = STEP_MODELS["regime"]
    if velocity is None:
        return Regime(Outcome("none", NOT_APPLICABLE, "no discharge model gave an outlet velocity"), None, None)
    rate, found = checks_module.checks(velocity, h.outlet, m.particle_diameter, m.particle_density, m.bulk_density,
                                       scene.fluid.viscosity, scene.contact, 3 if h.geometry == "cone" else 2)
    return Regime(Outcome(model), velocity, rate, tuple(found))


def _pattern_source(pattern: str, asked: bool) -> str:
    """Where the flow pattern a step's models assume came from (the `flow_pattern_source` beside it)."""
    origin = ("derived: the flow-pattern step" if asked else
              "derived by the flow-pattern model (analysis.flow_pattern = false, so not shown as a step)")
    return origin + ("; undetermined, so the mass-flow models answer" if pattern == "undetermined" else "")


def _outlet_velocity(scene: DesignScene, step) -> float | None:
    """The outlet velocity (m/s) of the discharge step's chosen rate (Discharge.chosen), None without one."""
    chosen = step.chosen if isinstance(step, Discharge) else None
    if chosen is None:
        return None
    h = scene.hopper
    return chosen.volumetric_flow_rate_m3_s / (math.pi * h.outlet**2 / 4 if h.geometry == "cone" else h.outlet)


def run_design(scene: DesignScene, progress=None) -> Design:
    """Answer what the scene asks (module docstring); progress(name) is called before each step. A step stopped by
    a HopperError is kept with its status and reason (hopper.results) and the design goes on; a flow pattern not
    found is "undetermined", never an assumed mass flow."""
    say = progress or (lambda name: None)
    design = Design(scene)
    a = scene.analysis
    pattern, assumed, uncertain = "mass", None, False
    if a["flow_pattern"] or a["discharge"] or a["wall_loads"] or a["outlet"]:  # the steps that depend on it
        say("flow pattern")
        step = _timed("flow_pattern", lambda: flow_pattern(scene))
        if a["flow_pattern"]:
            design.steps["flow_pattern"] = step
        pattern, uncertain = (step.flow_pattern, step.uncertain) if isinstance(step, FlowPattern) else \
            ("undetermined", False)
        assumed = AssumedPattern(pattern, _pattern_source(pattern, a["flow_pattern"]))

    def assuming(result):
        return replace(result, assumed=assumed) if hasattr(result, "assumed") else result

    velocity = None
    if a["discharge"]:
        say("discharge")
        step = design.steps["discharge"] = read_pattern(
            assuming(_timed("discharge", lambda: discharge(scene, pattern, uncertain))))
        velocity = _outlet_velocity(scene, step)
    for name, wanted, run in (("wall_loads", a["wall_loads"], lambda: wall_loads(scene, pattern)),
                              ("outlet", a["outlet"], lambda: outlet(scene, pattern))):
        if wanted:
            say(name.replace("_", " "))
            design.steps[name] = assuming(_timed(name, run, skips=True))  # a bin's size, a flow function
    if a["funnel_flow"]:
        if scene.hopper.flat_bottom:
            say("funnel-flow field")
            design.steps["funnel_flow"] = _timed("funnel_flow", lambda: funnel_flow(scene))
        else:
            design.steps["funnel_flow"] = Unanswered(Outcome(
                STEP_MODELS["funnel_flow"], SKIPPED, "the kinematic model is for flat-bottomed bins (half-angle 90°)"))
    if a["regime"]:
        say("regime")
        design.steps["regime"] = _timed("regime", lambda: regime(scene, velocity))
    if isinstance(design.steps.get("discharge"), Discharge):
        design.steps["discharge"] = qualified(scene, design.steps["discharge"], design.steps.get("outlet"),
                                              design.steps.get("regime"))
    if a["dem"]:
        say("DEM")
        design.steps["dem"] = _timed("dem", lambda: dem(scene))
    return design


def read_pattern(step):
    """The discharge step with the flow pattern its models took: the one the DEM evidence read where it differs from
    the flow-pattern step's (hopper.flow.recommend.evidence_pattern)."""
    rec = step.recommendation if isinstance(step, Discharge) else None
    if rec is None or rec.dem_flow_pattern is None:
        return step
    return replace(step, assumed=AssumedPattern(rec.flow_pattern, f"the DEM evidence: {rec.dem_flow_pattern}"))


def qualified(scene: DesignScene, step: Discharge, outlet_step, regime_step) -> Discharge:
    """The discharge step with what the outlet and regime steps say of its rates: an outlet narrower than the
    minimum outlet against arching gives no discharge until the arch is broken; a failed regime check puts the
    flow outside the DEM evidence (no interstitial fluid, quasi-static), on which the band rests. A step without a
    rate is left as it is."""
    if step.status != ANSWERED:
        return step
    notes = []
    if isinstance(outlet_step, Outlet) and outlet_step.design.min_outlet is not None \
            and scene.hopper.outlet < outlet_step.design.min_outlet:
        notes.append(f"the outlet step finds that the outlet {scene.hopper.outlet:g} m arches (minimum outlet "
                     f"{outlet_step.design.min_outlet:.4g} m): no discharge until the arch is broken; the rates are "
                     "those of an outlet that flows")
    if isinstance(regime_step, Regime) and regime_step.status == ANSWERED:
        from hopper.regime import FLUID_CONSEQUENCE

        if not regime_step.trusted:
            notes.append(f"the regime step finds {', '.join(c.replace('_', ' ') for c in regime_step.failed)} "
                         "failing: the DEM evidence of the band is quasi-static and without interstitial fluid, so "
                         "the band does not hold here (the regime step says how to read the rate)")
        elif any(c.verdict == "caution" and FLUID_CONSEQUENCE in c.consequence for c in regime_step.checks):
            notes.append("the regime step finds the interstitial fluid partly in play: the DEM evidence of the band "
                         "has no fluid, so read the rate and its band as an upper bound")
    return replace(step, qualifiers=tuple(notes)) if notes else step


def dem(scene: DesignScene) -> Dem:
    """The DEM run of the scene (hopper.dem): its rate, flow pattern and status; a run that measured no rate failed,
    with the DEM's reason."""
    from hopper.dem.scene import scene_from_dict
    from hopper.dem.simulate import Simulation

    run = Simulation(scene_from_dict(dem_scene_dict(scene))).run()
    model = STEP_MODELS["dem"]
    return Dem(Outcome(model) if run.measured else Outcome(model, FAILED, run.reason or run.status), run)


def _ms(seconds: float) -> str:
    return f"{seconds * 1e3:.1f} ms" if seconds < 1 else f"{seconds:.2f} s"


FLOW_PATTERN_NOT_ASKED = "not asked (analysis.flow_pattern = false)"


def summary_lines(design: Design) -> list[tuple[str, str]]:
    """(section, text) lines of the design's text summary (`hopper design`, and the report's results): flow pattern
    and margin, discharge by every model with their spread, peak wall stress and where, switch stress, outlet, regime
    checks, the steps not answered and why, time per step."""
    out = []
    steps = {n: s for n, s in design.steps.items() if not isinstance(s, Unanswered)}
    if "flow_pattern" in steps:
        out.append(("flow pattern", f"{_pattern_text(steps['flow_pattern'])} [{steps['flow_pattern'].model}]"))
    elif not design.scene.analysis["flow_pattern"]:
        out.append(("flow pattern", FLOW_PATTERN_NOT_ASKED))
    if "discharge" in steps:
        out += [("discharge", text) for text in _discharge_lines(steps["discharge"], design.scene.hopper.geometry)]
    if "wall_loads" in steps:
        out.append(("wall loads", f"{_wall_loads_text(steps['wall_loads'])} [{steps['wall_loads'].model}]"))
    if "outlet" in steps:
        out.append(("outlet", _outlet_text(steps["outlet"].design, design.scene.hopper.outlet)))
    if "funnel_flow" in steps:
        f = steps["funnel_flow"].flow
        contact = (f.wall_contact_reason if f.wall_contact_height_m is None
                   else f"the flowing zone reaches the wall at {f.wall_contact_height_m:.3g} m")
        out.append(("funnel-flow field", f"{contact} [{steps['funnel_flow'].model}]"))
        out += [("funnel-flow field", f"caveat: {c}") for c in f.caveats]
    if "regime" in steps:
        out += _regime_lines(steps["regime"])
    if "dem" in steps:
        r = steps["dem"].run
        unit = "kg/s" if design.scene.hopper.geometry == "cone" else "kg/(s·m)"
        rate = ("no rate" if r.mass_flow_rate is None else
                f"{r.mass_flow_rate:.4g} ± {r.mass_flow_rate_error:.2g} {unit}")
        out.append(("DEM", f"{rate} (DEM, {r.particles} particles), {r.flow_pattern} flow, {r.status}"))
    for name, reason in design.skipped.items():
        out.append((name.replace("_", " "), f"not answered: {reason}"))
    for name, need in design.not_asked.items():
        out.append((name.replace("_", " "), f"not asked: {need}"))
    out.append(("time per step", ", ".join(f"{n.replace('_', ' ')} {_ms(s.seconds)}" for n, s in steps.items())
                + f"; total {_ms(sum(s.seconds for s in steps.values()))}"))
    return out


def _pattern_text(r: FlowPattern) -> str:
    """The flow pattern and its margin to the mass-flow limit in words."""
    if r.mass_flow_limit is None:
        return f"{r.flow_pattern} flow" + (f": {r.reason}" if r.reason else "")
    word = "inside" if r.margin >= 0 else "beyond"
    despite = "although " if r.flow_pattern != "mass" and r.margin >= 0 else ""
    spread = None if r.criteria is None else r.criteria.spread
    if spread is not None and r.margin_error == spread[1] - spread[0]:  # the criteria's spread is the error (φ < 28°)
        below = r.margin_to_lowest  # below the lowest criterion every criterion gives mass flow
        error = (f" (the criteria spread over {spread[0]:.2f}°–{spread[1]:.2f}°"
                 + (f": {below:.2f}° below the lowest" if below > 0 else "") + ")")
    else:
        error = f" (±{r.margin_error:.3g}°)" if r.margin_error is not None else ""
    return (f"{r.flow_pattern} flow: {despite}{abs(r.margin):.2f}° {word} the mass-flow limit "
            f"{r.mass_flow_limit:.2f}°" + error + (f"; {r.reason}" if r.reason else ""))


def _discharge_lines(r: Discharge, geometry: str) -> list[str]:
    """The recommended rate and its band, every model's rate and their spread (or why there is none), the caveats."""
    unit, symbol = ("kg/s", "V/√(g d_o)") if geometry == "cone" else ("kg/(s·m)", "V/√(g B)")
    parts = [f"{x.model} {x.mass_flow_rate_kg_s:.4g} {unit} ({symbol} = {x.dimensionless_discharge:.3f})"
             if x.applies else f"{x.model}: does not apply" for x in r.results]
    spread = f"; spread ×{r.spread:.2f} (largest over smallest)" if r.spread is not None else ""
    from hopper.flow.recommend import format_band

    rec, out = r.recommendation, []
    if rec is not None and rec.model is not None:
        read = f"; flow pattern read: {rec.flow_pattern}, {rec.dem_flow_pattern}" if rec.dem_flow_pattern else ""
        out.append(f"recommended {format_band(rec, unit)}: {rec.reason}{read}")
    out.append(f"no rate: {r.reason}" if r.reason else "; ".join(parts) + spread)
    return out + [f"caveat: {c}" for c in dict.fromkeys([*r.qualifiers, *(c for x in r.results for c in x.caveats)])]


def _wall_loads_text(r: WallLoads) -> str:
    """The peak wall normal stress, where it acts and by which model, the φ_w a table gave, the switch stress, and the
    note on the model (funnel flow's loads, the discharge profiles' caveats)."""
    p, loads = r.peak, r.profile
    text = (f"peak wall normal stress {p.stress:.4g} kPa at {p.height:.3g} m above {p.datum} ({p.region}"
            + (f", {p.model})" if p.model else ")")
            + ("" if r.wall.stress is None else f" with φ_w = {r.wall.phi_w:.4g}° ({r.wall.source})"))
    if loads is not None and loads.switch_stress_kpa is not None:
        text += (f"; switch stress {loads.switch_stress_kpa:.4g} kPa at the transition "
                 f"({loads.switch_stress_radial_kpa:.4g} kPa with the radial field's ratio)")
    return text + (f"; {r.reason}" if r.reason else "")


def _outlet_text(d, outlet: float) -> str:
    """The outlet design (hopper.outlet.design.OutletDesign) against the scene's outlet (m) in words."""
    if d.min_outlet is not None:
        return (f"flow factor {d.flow_factor:.4g}, critical stress {d.critical_point.strength:.4g} kPa, minimum "
                f"outlet {d.min_outlet:.4g} m: the outlet {outlet:g} m "
                + ("does not arch" if outlet >= d.min_outlet else "ARCHES"))
    if d.rathole_diameter is not None:
        width = d.rathole_bounds["bin_diameter"]
        return f"critical rathole diameter {d.rathole_diameter:.4g} m (funnel flow)" + (
            f"; wider than the bin's {width:g} m: any rathole that fits in the bin is stable (design it "
            "for mass flow)" if d.rathole_diameter > width else "")
    return d.min_outlet_reason if d.flow_pattern == "mass" else d.rathole_diameter_reason


def _regime_lines(r: Regime) -> list[tuple[str, str]]:
    """The shear rate and every check's value and verdict (or why there are none), and the consequence of each
    check that fails or calls for caution."""
    if r.shear_rate is None:
        return [("regime", r.reason)]
    checks = ", ".join(f"{c.name.replace('_', ' ')} " + ("" if c.value is None else f"{c.value:.3g} ")
                       + ("" if c.extra.get("stokes_number") is None else
                          f"(= 9 × the Stokes number {c.extra['stokes_number']:.3g}: one group) ") + c.verdict
                       for c in r.checks)
    text = f"γ̇ ≈ {r.shear_rate:.3g} 1/s at the outlet: {checks}" + ("" if r.trusted else f"; {r.reason}")
    out = [("regime", text)]
    return out + [(f"  {c.name.replace('_', ' ')}", c.consequence) for c in r.checks
                  if c.verdict in ("fails", "caution")]
