"""An answer with its status: what every step of `hopper design` says about how it answered (compare scipy's
OdeResult, whose `status` and `message` say whether the solver succeeded), so that a verdict is read from a status or
an exception's type, never from message text.

The status vocabulary (STATUSES):
* "answered": the model gave its result (reason None);
* "not_applicable": the model does not hold for these inputs (no radial field, outside a chart, no particles that
  can pass the outlet...): reason says why;
* "failed": the model applies but its numerical method did not converge or gave no finite result (SolverFailure,
  NonFiniteResult): reason is the solver's message;
* "skipped": the question was not answered because the scene does not give what the model needs, or the model is not
  made for this hopper: reason says what is missing.
"""
from __future__ import annotations

from dataclasses import dataclass, replace

from hopper.errors import (HopperError, InvalidInput, NoMassFlowLimit, NoRadialField, NonFiniteResult, NotApplicable,
                           OutsideChart, SolverFailure)

ANSWERED, NOT_APPLICABLE, FAILED, SKIPPED = "answered", "not_applicable", "failed", "skipped"
STATUSES = (ANSWERED, NOT_APPLICABLE, FAILED, SKIPPED)

#: the status of a step stopped by each exception type (the first match in this order; any other HopperError fails)
STATUS_OF_ERROR: tuple[tuple[type[HopperError], str], ...] = (
    (SolverFailure, FAILED), (NonFiniteResult, FAILED),
    (NoRadialField, NOT_APPLICABLE), (NoMassFlowLimit, NOT_APPLICABLE), (OutsideChart, NOT_APPLICABLE),
    (NotApplicable, NOT_APPLICABLE), (InvalidInput, SKIPPED))


@dataclass(frozen=True)
class Outcome:
    """How one model answered: the model, its status (STATUSES), why when not answered (None when answered), the
    error it states for its headline number where it has one (in that number's unit), and the time it took (s)."""

    model: str
    status: str = ANSWERED
    reason: str | None = None
    error: float | None = None
    seconds: float = 0.0

    def __post_init__(self):
        if self.status not in STATUSES:
            raise ValueError(f"status {self.status!r} is not one of {', '.join(STATUSES)}")
        if (self.status == ANSWERED) != (self.reason is None):
            raise ValueError(f"status {self.status!r} with reason {self.reason!r}: a reason is given exactly when "
                             "the model did not answer")

    @property
    def answered(self) -> bool:
        return self.status == ANSWERED

    def timed(self, seconds: float) -> Outcome:
        """This outcome with the time it took (s)."""
        return replace(self, seconds=seconds)


def status_of(exc: HopperError) -> str:
    """The status of a model stopped by `exc`, by its type (STATUS_OF_ERROR): never by its message."""
    return next((status for kind, status in STATUS_OF_ERROR if isinstance(exc, kind)), FAILED)


def outcome_of(model: str, exc: HopperError) -> Outcome:
    """The outcome of `model` stopped by `exc`: its status by type, its message as the reason."""
    return Outcome(model, status_of(exc), str(exc) or type(exc).__name__)


def applies_status(applies: bool) -> str:
    """The status of a model result that says whether it applies (hopper.flow.discharge.DischargeResult.applies)."""
    return ANSWERED if applies else NOT_APPLICABLE
