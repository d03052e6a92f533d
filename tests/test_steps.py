"""hopper/steps.py: each step's JSON from its typed result: the model, the time and the status first, a key left out
where the model has no such quantity, the regime's verdict from its checks, the DEM's own status kept."""
from types import SimpleNamespace

from hopper.regime import Check
from hopper.results import Outcome
from hopper.steps import Dem, Regime, Unanswered, WallAngle


def test_an_unanswered_step_says_its_status_and_why():
    step = Unanswered(Outcome("Jenike outlet design", "skipped", "needs hopper.bin_height", seconds=0.5))
    assert step.to_dict() == {"model": "Jenike outlet design", "seconds": 0.5, "status": "skipped",
                              "reason": "needs hopper.bin_height"}


def test_a_given_wall_angle_has_no_stress_it_was_read_at():
    assert "phi_w_stress" not in WallAngle(20.0, "given").to_dict()
    assert WallAngle(20.0, "table", 1.5).to_dict()["phi_w_stress"] == 1.5


def _check(name: str, verdict: str) -> Check:
    return Check(name, 1.0, "> 1", verdict, "why", "source")


def test_the_regime_is_trusted_unless_a_check_fails():
    ok = Regime(Outcome("m"), 0.3, 6.0, (_check("bagnold_number", "ok"), _check("solids_fraction", "caution")))
    bad = Regime(Outcome("m"), 0.3, 6.0, (_check("bagnold_number", "fails"), _check("solids_fraction", "fails")))
    assert ok.trusted and ok.reason == "" and ok.to_dict()["trusted"] is True
    assert not bad.trusted and bad.reason.startswith("failed: bagnold_number, solids_fraction")
    none = Regime(Outcome("none", "not_applicable", "no velocity"), None, None)
    assert none.to_dict()["shear_rate_reason"] == "no velocity" and "trusted" not in none.to_dict()


def test_the_dem_step_keeps_the_dems_own_status():
    run = SimpleNamespace(mass_flow_rate=None, mass_flow_rate_error=None, flow_pattern="mass", flow_pattern_metric=0.9,
                          status="window not reached", reason="short", particles=300, wall_time=1.0)
    step = Dem(Outcome("DEM", "failed", "short"), run)
    assert step.status == "failed" and step.to_dict()["status"] == "window not reached"
