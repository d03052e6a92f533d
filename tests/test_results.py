"""hopper/results.py: the status vocabulary of an answer, and the status of an exception read from its type only."""
import pytest

from hopper import errors
from hopper.results import STATUSES, Outcome, applies_status, outcome_of, status_of


def test_the_vocabulary_is_fixed_and_a_reason_comes_exactly_with_a_status_that_is_not_an_answer():
    assert STATUSES == ("answered", "not_applicable", "failed", "skipped")
    assert Outcome("m").answered and Outcome("m", "failed", "why").reason == "why"
    for bad in ({"status": "ok"}, {"status": "answered", "reason": "why"}, {"status": "failed"}):
        with pytest.raises(ValueError):
            Outcome("m", **bad)
    assert Outcome("m", error=0.1).timed(2.0) == Outcome("m", error=0.1, seconds=2.0)


@pytest.mark.parametrize("exc, status", [
    (errors.SolverFailure("x"), "failed"), (errors.NonFiniteResult("x"), "failed"),
    (errors.NoRadialField("x"), "not_applicable"), (errors.NoMassFlowLimit("x"), "not_applicable"),
    (errors.OutsideChart("x"), "not_applicable"), (errors.NotApplicable("x"), "not_applicable"),
    (errors.InvalidInput("x"), "skipped"), (errors.RougherWall("x"), "skipped"), (errors.HopperError("x"), "failed"),
])
def test_the_status_of_an_exception_is_its_types(exc, status):
    assert status_of(exc) == status


def test_the_message_decides_nothing():
    """A SolverFailure whose message reads like another status is still a failure, and the reverse."""
    assert status_of(errors.SolverFailure("does not apply: not applicable, skipped")) == "failed"
    assert status_of(errors.NoRadialField("the solver did not converge")) == "not_applicable"
    out = outcome_of("model", errors.SolverFailure(""))
    assert (out.status, out.reason) == ("failed", "SolverFailure")  # never a blank reason


def test_a_model_that_applies_answered():
    assert (applies_status(True), applies_status(False)) == ("answered", "not_applicable")
