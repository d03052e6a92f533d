"""A swept point as an ensemble of fill seeds: the statistics of hopper.crosscheck.ensemble against their
definitions, members without a flow pattern, and the seeds' interval of the transition."""
import math

import pytest

from hopper.crosscheck import ensemble


def _member(seed: int, index: float | None, rate: float | None = 0.8, pattern: str | None = "auto",
            status: str = "measured", half_angle: float = 20.0) -> dict:
    if pattern == "auto":
        pattern = None if index is None else ("mass" if index >= 0.3 else "funnel")
    return {"half_angle": half_angle, "particles": 500, "seed": seed, "dimensionless_discharge": rate,
            "dimensionless_discharge_error": None if rate is None else 0.02, "mass_flow_index": index,
            "index_error": None if index is None else 0.01, "flow_pattern": pattern,
            "flow_pattern_reason": None if pattern else "clogged: an arch", "mass_flow_rate": rate,
            "mass_flow_rate_error": None if rate is None else 0.02, "bulk_solid_fraction": 0.6, "status": status,
            "reason": "", "wall_time": 10.0, "steps": 1000, "run_end": "window passed", "source": "DEM"}


def test_mean_block_error_and_seed_scatter_follow_their_definitions():
    stats = ensemble.mean_with_errors([1.0, 2.0, 3.0], [0.1, 0.1, 0.1])
    assert stats["mean"] == 2.0
    assert stats["block_error"] == pytest.approx(math.sqrt(3 * 0.01) / 3)
    assert stats["seed_scatter"] == pytest.approx(1.0)  # sample standard deviation, n − 1
    assert stats["error"] == pytest.approx(1.0 / math.sqrt(3))  # the scatter's standard error dominates


def test_the_error_of_the_mean_is_never_below_the_runs_block_errors():
    """Three seeds that agree by chance: the scatter says 0, the block errors do not."""
    stats = ensemble.mean_with_errors([0.5, 0.5, 0.5], [0.03, 0.04, 0.05])
    assert stats["seed_scatter"] == 0.0
    assert stats["error"] == stats["block_error"] == pytest.approx(math.sqrt(0.03**2 + 0.04**2 + 0.05**2) / 3)


def test_one_seed_is_its_own_run_and_none_is_nothing():
    assert ensemble.mean_with_errors([0.4], [0.02]) == {"mean": 0.4, "error": 0.02, "block_error": 0.02,
                                                        "seed_scatter": None}
    assert set(ensemble.mean_with_errors([], []).values()) == {None}
    assert ensemble.mean_with_errors([0.4, 0.6], [0.02, None])["block_error"] is None


def test_a_clogged_member_is_left_out_of_the_mean_and_said():
    members = [_member(1, 0.40), _member(2, None, rate=None, status="clogged"), _member(3, 0.50)]
    p = ensemble.point(members, 0.3)
    assert p["mass_flow_index"] == pytest.approx(0.45) and p["members_with_flow_pattern"] == 2
    assert p["flow_pattern"] == "mass" and p["seed_flow_patterns"] == ["mass", None, "mass"]
    assert "1 of 3 seeds left out" in p["reason"] and "seed 2: clogged" in p["reason"]
    assert p["wall_time"] == 30.0 and p["seeds"] == [1, 2, 3] and p["members"] == members


def test_the_flow_pattern_is_the_mean_index_s_and_none_without_a_measured_member():
    assert ensemble.point([_member(1, 0.35), _member(2, 0.20)], 0.3)["flow_pattern"] == "funnel"  # mean 0.275
    clogged = ensemble.point([_member(1, None, rate=None, status="clogged")], 0.3)
    assert clogged["flow_pattern"] is None and clogged["mass_flow_index"] is None
    assert "no seed has a flow pattern" in clogged["flow_pattern_reason"]
    failed = ensemble.point([_member(1, None, rate=None, pattern="undetermined", status="failed")], 0.3)
    assert failed["flow_pattern"] == "undetermined"


def test_profiles_on_one_grid_are_averaged_bin_by_bin():
    a = {"theta": [5.0, 15.0], "velocity_ratio": [1.0, 0.6], "velocity_ratio_error": [0.01, 0.02],
         "theta_reference": 2.0}
    b = {**a, "velocity_ratio": [1.0, 0.8], "theta_reference": 3.0}
    members = [{**_member(1, 0.5), "velocity_profile": a}, {**_member(2, 0.5), "velocity_profile": b}]
    profile = ensemble.point(members, 0.3)["velocity_profile"]
    assert profile["velocity_ratio"] == pytest.approx([1.0, 0.7]) and profile["theta_reference"] == 2.5
    assert profile["velocity_ratio_error"][1] == pytest.approx(math.sqrt(2) * 0.1 / math.sqrt(2))


def test_the_transition_has_the_seeds_interval_around_the_mean_crossing():
    """Two seeds whose indices fall linearly through 0.3 at 25° and 27° (from 0.5 at 20° to 0.1 at 30°, shifted):
    each seed's crossing is found, the interval is [25, 27], and the mean's crossing lies inside it."""
    def index(seed, t):
        return 0.5 - 0.04 * (t - 20.0) + (0.04 * 2.0 if seed == 2 else 0.0)

    points = [ensemble.point([_member(s, index(s, t), half_angle=t) for s in (1, 2)], 0.3) for t in (20.0, 30.0)]
    out = ensemble.transition(points, 0.3)
    crossings = [s["transition_angle"] for s in out["seed_transitions"]]
    assert crossings == pytest.approx([25.0, 27.0])
    assert out["transition_seed_interval"] == pytest.approx([25.0, 27.0])
    assert out["transition_angle"] == pytest.approx(26.0)
    single = ensemble.transition([ensemble.point([_member(1, index(1, t), half_angle=t)], 0.3)
                                  for t in (20.0, 30.0)], 0.3)
    assert single["transition_seed_interval"] is None and "and two seeds" in \
        single["transition_seed_interval_reason"]


def test_a_seed_that_never_crosses_leaves_the_interval_open():
    """Found in review: two seeds cross at 35-38° and a third stays in mass flow to 40°: no closed interval (its end
    lies beyond the sweep), and the reason names the seed."""
    pts = [ensemble.point([_member(1, 0.5, half_angle=30.0), _member(2, 0.5, half_angle=30.0),
                           _member(3, 0.6, half_angle=30.0)], 0.3),
           ensemble.point([_member(1, 0.2, half_angle=40.0), _member(2, 0.25, half_angle=40.0),
                           _member(3, 0.42, half_angle=40.0)], 0.3)]
    out = ensemble.transition(pts, 0.3)
    assert out["transition_seed_interval"] is None
    assert "2 of 3 seeds cross" in out["transition_seed_interval_reason"]
    assert "seed 3: mass flow up to the largest half-angle" in out["transition_seed_interval_reason"]
