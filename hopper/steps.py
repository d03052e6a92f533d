"""The typed result of each step of `hopper design` (hopper.design): each carries its Outcome (hopper.results: model,
status, reason, stated error, time) and its own fields, built from the models' typed results, and writes the step's
JSON (`to_dict`: the model, the time, the status, then its fields; units in hopper.units).

A step the design did not answer (skipped, or stopped by an exception) is an `Unanswered` with its status and reason.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

from hopper.results import ANSWERED, NOT_APPLICABLE, Outcome, applies_status

if TYPE_CHECKING:  # the models' own results, imported only for their names (each step imports its model lazily)
    from hopper.dem.simulate import DemResult
    from hopper.flow.discharge import DischargeResult
    from hopper.flow.kinematic import KinematicFlow
    from hopper.flow.recommend import Recommendation
    from hopper.outlet.design import OutletDesign
    from hopper.regime import Check
    from hopper.stress import walls
    from hopper.stress.criteria import MassFlowCriteria


class StepResult:
    """What every step's result shares: its Outcome (`outcome`), read through `model`, `seconds` and `status`."""

    outcome: Outcome

    @property
    def model(self) -> str:
        return self.outcome.model

    @property
    def seconds(self) -> float:
        return self.outcome.seconds

    @property
    def status(self) -> str:
        return self.outcome.status

    def _head(self) -> dict:
        return {"model": self.model, "seconds": self.seconds, "status": self.status}


@dataclass(frozen=True)
class Unanswered(StepResult):
    """A step the design did not answer: skipped (the scene lacks what its model needs) or stopped by the exception
    that set its status (hopper.results.status_of), with the reason."""

    outcome: Outcome

    def to_dict(self) -> dict:
        return {**self._head(), "reason": self.outcome.reason}


@dataclass(frozen=True)
class AssumedPattern:
    """The flow pattern a step's models assume and where it came from (the step's `flow_pattern_source`)."""

    flow_pattern: str
    source: str

    def to_dict(self) -> dict:
        return {"flow_pattern": self.flow_pattern, "flow_pattern_source": self.source}


def _assumed(assumed: AssumedPattern | None) -> dict:
    return {} if assumed is None else assumed.to_dict()


@dataclass(frozen=True)
class WallAngle:
    """The wall friction angle φ_w a step took (deg), where it came from, and the stress it was read at from a
    wall-friction table (kPa; None when φ_w is given)."""

    phi_w: float
    source: str
    stress: float | None = None

    def to_dict(self) -> dict:
        return {"phi_w": self.phi_w, **({} if self.stress is None else {"phi_w_stress": self.stress}),
                "phi_w_source": self.source}


@dataclass(frozen=True)
class FlowPattern(StepResult):
    """The flow pattern ("mass", "funnel" or "undetermined"), whether the evidence leaves it uncertain, the mass-flow
    limit (deg), the margin limit − half-angle (deg) and its error (deg), why, the φ_w it took, and beside it the
    cone's mass-flow criteria (hopper.stress.criteria.MassFlowCriteria) where the radial-field path found a field.
    The outcome's error is the margin's."""

    outcome: Outcome
    flow_pattern: str
    uncertain: bool
    mass_flow_limit: float | None
    margin: float | None
    reason: str | None
    wall: WallAngle | None = None
    criteria: MassFlowCriteria | None = None

    @property
    def margin_error(self) -> float | None:
        return self.outcome.error

    @property
    def margin_to_lowest(self) -> float | None:
        """The lowest criterion − half-angle (deg): how far below the angle under which every criterion gives mass
        flow the hopper is (negative above it); None without the criteria's spread."""
        spread = None if self.criteria is None else self.criteria.spread
        if spread is None or self.mass_flow_limit is None or self.margin is None:
            return None
        return spread[0] - (self.mass_flow_limit - self.margin)

    def to_dict(self) -> dict:
        return {**self._head(), "flow_pattern": self.flow_pattern, "flow_pattern_uncertain": self.uncertain,
                "mass_flow_limit": self.mass_flow_limit, "margin": self.margin, "margin_error": self.margin_error,
                "margin_to_lowest_criterion": self.margin_to_lowest,
                "reason": self.reason, **({} if self.criteria is None else self.criteria.to_dict()),
                **({} if self.wall is None else {"phi_w": self.wall.phi_w, "phi_w_source": self.wall.source})}


@dataclass(frozen=True)
class Discharge(StepResult):
    """Every discharge model's result (hopper.flow.discharge.DischargeResult), the spread of their rates (largest
    over smallest), the recommendation (hopper.flow.recommend.Recommendation; None when no model is run), why no
    model gives a rate (None when one does), the flow pattern the models assume, and what later steps say of the
    rates (`qualifiers`: an outlet that arches, a regime the evidence does not hold in). The outcome's error is the
    recommended rate's relative error."""

    outcome: Outcome
    results: tuple[DischargeResult, ...]
    recommendation: Recommendation | None
    spread: float | None
    reason: str | None
    assumed: AssumedPattern | None = None
    qualifiers: tuple[str, ...] = ()

    @property
    def chosen(self) -> DischargeResult | None:
        """The result whose rate the regime checks take: the recommended model's, else the first that applies."""
        applying = [r for r in self.results if r.applies]
        rec = self.recommendation
        return next((r for r in applying if rec is not None and r.model == rec.model),
                    applying[0] if applying else None)

    def to_dict(self) -> dict:
        rec = self.recommendation
        return {**self._head(), "recommended": None if rec is None else rec.to_dict(),
                "results": [{**r.to_dict(), "status": applies_status(r.applies)} for r in self.results],
                "spread": self.spread, "reason": self.reason, "qualifiers": list(self.qualifiers),
                **_assumed(self.assumed)}


@dataclass(frozen=True)
class PeakWallStress:
    """Where the wall normal stress is largest: its value (kPa), its height (m) above `datum`, the region (hopper or
    bin) and the model that gives it there (None for Janssen's bin)."""

    stress: float
    height: float
    datum: str
    region: str
    model: str | None = None


@dataclass(frozen=True)
class WallLoads(StepResult):
    """The peak wall normal stress and where it acts; the switch stress at the transition (kPa, the slice method's
    and the radial field's ratio's) and the transition's height (m); the φ_w the loads took; a note on the model
    (None when there is nothing to add); the profile along the wall they were read from (hopper.stress.walls.WallLoads,
    None outside mass flow; not part of to_dict), and the flow pattern assumed."""

    outcome: Outcome
    peak: PeakWallStress
    wall: WallAngle
    reason: str | None
    profile: walls.WallLoads | None = None
    assumed: AssumedPattern | None = None

    def to_dict(self) -> dict:
        p, loads = self.peak, self.profile
        hopper = {} if loads is None else {"switch_stress_radial": loads.switch_stress_radial_kpa,
                                           "transition_height": loads.transition_height_m}
        return {**self._head(), "peak_wall_normal_stress": p.stress, "peak_height": p.height,
                "peak_height_datum": p.datum, "peak_region": p.region,
                **({} if p.model is None else {"peak_model": p.model}),
                "switch_stress": None if loads is None else loads.switch_stress_kpa, **hopper,
                **self.wall.to_dict(), "reason": self.reason, **_assumed(self.assumed)}


#: the OutletDesign keys the design's outlet step leaves out: the scene's own inputs, and the model (its method is
#: the step's model)
OUTLET_INPUTS = ("model", "geometry", "phi", "half_angle", "density")


@dataclass(frozen=True)
class Outlet(StepResult):
    """Jenike's outlet design (hopper.outlet.design.OutletDesign) for the flow pattern found; its own flow_pattern is
    the design it made, `assumed` adds where that came from."""

    outcome: Outcome
    design: OutletDesign
    assumed: AssumedPattern | None = None

    def to_dict(self) -> dict:
        source = {} if self.assumed is None else {"flow_pattern_source": self.assumed.source}
        return {**self._head(), **{k: v for k, v in self.design.to_dict().items() if k not in OUTLET_INPUTS},
                **source}


@dataclass(frozen=True)
class FunnelFlow(StepResult):
    """The kinematic model's field in a flat-bottomed bin (hopper.flow.kinematic.KinematicFlow)."""

    outcome: Outcome
    flow: KinematicFlow

    def to_dict(self) -> dict:
        f = self.flow
        return {**self._head(), "wall_contact_height": f.wall_contact_height_m,
                "wall_contact_reason": f.wall_contact_reason,
                "reference_error_top": f.diagnostics.reference_error_top, "caveats": list(f.caveats), "reason": None}


@dataclass(frozen=True)
class Regime(StepResult):
    """The regime checks at the outlet (hopper.regime.Check) at the outlet velocity (m/s) and shear rate (1/s) of the
    discharge found; not applicable, with the reason, when no discharge model gave a velocity."""

    outcome: Outcome
    outlet_velocity: float | None
    shear_rate: float | None
    checks: tuple[Check, ...] = ()

    @property
    def failed(self) -> list[str]:
        """The names of the checks whose verdict is "fails"."""
        return [c.name for c in self.checks if c.verdict == "fails"]

    @property
    def trusted(self) -> bool:
        """True when no check fails: the quasi-static results hold at this outlet."""
        return not self.failed

    @property
    def reason(self) -> str:
        """Why the quasi-static prediction is not trusted ("" when it is), or why there are no checks."""
        if self.status != ANSWERED:
            return self.outcome.reason
        return "" if self.trusted else ("failed: " + ", ".join(self.failed)
                                        + " — the quasi-static prediction does not account for this")

    def to_dict(self) -> dict:
        if self.status == NOT_APPLICABLE:
            return {**self._head(), "shear_rate": None, "shear_rate_reason": self.reason, "checks": [],
                    "reason": self.reason}
        return {**self._head(), "shear_rate": self.shear_rate, "outlet_velocity": self.outlet_velocity,
                "checks": [c.to_dict() for c in self.checks], "trusted": self.trusted, "reason": self.reason}


@dataclass(frozen=True)
class Dem(StepResult):
    """The DEM run of the scene (hopper.dem.simulate.DemResult; DEM values, not measurements). Its JSON keeps the
    DEM's own `status` (its measurement's, e.g. "measured"), which the step's outcome status does not replace."""

    outcome: Outcome
    run: DemResult

    def to_dict(self) -> dict:
        r = self.run
        return {"model": self.model, "seconds": self.seconds, "mass_flow_rate": r.mass_flow_rate,
                "mass_flow_rate_error": r.mass_flow_rate_error, "flow_pattern": r.flow_pattern,
                "flow_pattern_metric": r.flow_pattern_metric, "status": r.status, "reason": r.reason,
                "particles": r.particles, "wall_time": r.wall_time}
