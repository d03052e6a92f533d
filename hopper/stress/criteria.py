"""The criteria for a cone's mass-flow limit side by side, and their spread as the model uncertainty of the verdict.

Three criteria come from the mechanics of `hopper` (docs/reference.md §3.6):

* existence: the largest half-angle with a radial stress field (Jenike's criterion, hopper.stress.limits);
* velocity: the smallest half-angle at which the field's velocity profile f(θ) vanishes inside the hopper, so that
  the material next to the wall is stagnant (hopper.stress.limits.velocity_limit);
* Arnold–McLean: the closed form fitted to Jenike's boundary (a limit only where it is positive);

Jenike's own boundary line as drawn on his charts (hopper.stress.jenike_chart, pixel-read, φ = 25°–60°), and a fifth where a DEM cross-check measured one (the half-angle where the DEM's mass-flow index crosses its
threshold, hopper.crosscheck.index). For φ ≳ 30° they agree within about a degree; below φ ≈ 28° the existence limit
is ill-conditioned (docs/reference.md §3.6) and the criteria spread over tens of degrees (φ = 25°, φ_w = 15°:
Arnold–McLean 40.2°, velocity 44.0°, existence 46.5°). The spread [min, max] of the criteria that give a value is
then the honest error of the limit, not the numerical tolerance of any one of them; a half-angle inside it has an
uncertain flow pattern.
"""
from __future__ import annotations

from dataclasses import dataclass

from hopper.errors import HopperError

#: the criteria in the order they are reported, with the words a summary uses for them
LABELS = {"existence": "existence", "velocity": "velocity", "arnold_mclean": "Arnold–McLean",
          "chart": "Jenike's chart", "dem": "DEM"}


#: the largest half-angle (deg) the radial-field criteria are evaluated to: a field up to it means a limit at or above
TOP = 89.9


@dataclass(frozen=True)
class Criterion:
    """One criterion's mass-flow limit (deg), or None with the reason it gives none; `at_least` (deg) where the
    criterion says the limit lies at or above that angle without locating it (a field up to 89.9°, a velocity that
    stays positive up to the existence limit)."""

    name: str
    value: float | None
    reason: str | None = None
    at_least: float | None = None


@dataclass(frozen=True)
class MassFlowCriteria:
    """The criteria of a cone's mass-flow limit at one φ, φ_w (deg) and their spread."""

    phi: float
    phi_w: float
    criteria: tuple[Criterion, ...]

    @property
    def values(self) -> dict[str, float]:
        return {c.name: c.value for c in self.criteria if c.value is not None}

    @property
    def spread(self) -> tuple[float, float] | None:
        """(lowest, highest) limit over the criteria that give one (deg), a criterion that puts the limit at or above
        an angle counting with that angle; None if fewer than two criteria say anything."""
        values = [c.value if c.value is not None else c.at_least for c in self.criteria]
        values = [v for v in values if v is not None]
        return (min(values), max(values)) if len(values) >= 2 else None

    def inside_spread(self, half_angle: float) -> bool:
        """True if the half-angle (deg) lies within the spread: the criteria disagree on its flow pattern."""
        spread = self.spread
        return spread is not None and spread[0] <= half_angle <= spread[1]

    def summary(self) -> str:
        """The criteria in words: 'existence 46.47°, velocity 44.03°, ...', 'existence ≥ 89.9°' for a bound."""
        return ", ".join(f"{LABELS[c.name]} {c.value:.2f}°" if c.value is not None else
                         f"{LABELS[c.name]} ≥ {c.at_least:.2f}°" for c in self.criteria
                         if c.value is not None or c.at_least is not None)

    def to_dict(self) -> dict:
        spread = self.spread
        return {"criteria": [{"criterion": c.name, "mass_flow_limit": c.value, "mass_flow_limit_reason": c.reason,
                              "at_least": c.at_least} for c in self.criteria],
                "limit_spread": list(spread) if spread is not None else None,
                "limit_spread_reason": None if spread is not None else
                "fewer than two criteria give a mass-flow limit here"}


def lowest_limit(phi: float, phi_w: float) -> float:
    """The lower end of a cone's mass-flow criteria (deg in, deg out): MassFlowCriteria.spread[0] of
    `mass_flow_criteria` without a DEM transition (the one criterion's limit where only one answers), below which
    every criterion gives mass flow. The velocity criterion is searched only below the others' lowest, which is all
    that can lower it: four times cheaper at φ ≥ 30°, where its profile stays positive. NoRadialField where no
    criterion gives a limit; NoMassFlowLimit where every one that answers puts it at or above TOP only (a field up to
    89.9°: mass flow at every half-angle). 0° where the velocity profile vanishes at the wall at every half-angle:
    mass flow at none."""
    from hopper.errors import NoMassFlowLimit, NoRadialField
    from hopper.validation import friction_pair

    phi, phi_w = friction_pair(phi, phi_w)
    others = _searchless_criteria(phi, phi_w)
    values = [c.value if c.value is not None else c.at_least for c in others]
    values = [v for v in values if v is not None]
    if not values:
        raise NoRadialField("no mass-flow criterion gives a limit: " + "; ".join(c.reason for c in others if c.reason))
    lowest = min(values)
    if lowest == 0.0:  # no radial field at any half-angle: mass flow at none, nothing lower to search for
        return 0.0
    velocity = _velocity_criterion(phi, phi_w, up_to=lowest)
    if velocity.value is not None:
        return min(lowest, velocity.value)
    if not any(c.value is not None for c in others):
        raise NoMassFlowLimit(f"every mass-flow criterion that answers puts the limit at or above {lowest:g}° (the "
                              f"conical radial field exists up to {TOP:g}°): mass flow at every half-angle")
    return lowest


def _velocity_criterion(phi: float, phi_w: float, up_to: float | None = None,
                        at_least: float | None = None) -> Criterion:
    """The velocity criterion (hopper.stress.limits.velocity_limit, searched below `up_to`): a limit of 0°, mass flow
    at no half-angle, where the profile vanishes at the wall at every half-angle (ψ_w ≥ 135°, NoMassFlowLimit)."""
    from hopper.errors import NoMassFlowLimit
    from hopper.stress.limits import velocity_limit

    return _criterion("velocity", lambda: velocity_limit(phi, phi_w, "cone", up_to=up_to), at_least,
                      none_at=NoMassFlowLimit)


def _criterion(name: str, compute, at_least: float | None = None,
               none_at: type[HopperError] | None = None) -> Criterion:
    """The criterion's limit, or None with the reason; a None answer (no limit below `at_least`) keeps `at_least`;
    the error `none_at`, where the criterion says that no half-angle gives mass flow, is a limit of 0° with its
    reason."""
    try:
        value = compute()
    except HopperError as exc:
        return Criterion(name, 0.0 if none_at is not None and isinstance(exc, none_at) else None, str(exc))
    if value is None:
        return Criterion(name, None, {
            "existence": f"the conical radial field exists up to {TOP:g}°",
            "velocity": "the velocity profile stays positive up to the existence limit"}[name], at_least)
    return Criterion(name, value)


def mass_flow_criteria(phi: float, phi_w: float, dem_transition: float | None = None) -> MassFlowCriteria:
    """Every criterion's limit for a cone (deg in, deg out), with the DEM's transition if one was measured."""
    from hopper.validation import friction_pair

    phi, phi_w = friction_pair(phi, phi_w)
    existence, arnold_mclean, chart = _searchless_criteria(phi, phi_w)
    top = existence.value if existence.value is not None else existence.at_least
    criteria = (existence,
                _velocity_criterion(phi, phi_w, at_least=top),
                arnold_mclean, chart,
                Criterion("dem", dem_transition, None if dem_transition is not None else
                          "no DEM cross-check of this material was given"))
    return MassFlowCriteria(phi, phi_w, criteria)


def _searchless_criteria(phi: float, phi_w: float) -> tuple[Criterion, Criterion, Criterion]:
    """The existence, Arnold–McLean and chart criteria of a cone (deg): all but the velocity search and the DEM."""
    from hopper.errors import NoRadialField
    from hopper.stress.jenike_chart import chart_limit
    from hopper.stress.limits import arnold_mclean_limit, existence_limit

    return (_criterion("existence", lambda: existence_limit(phi, phi_w, "cone"), TOP, none_at=NoRadialField),
            _criterion("arnold_mclean", lambda: arnold_mclean_limit(phi, phi_w)),
            _criterion("chart", lambda: chart_limit(phi, phi_w, "cone").critical_half_angle))
