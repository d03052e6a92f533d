"""The mass-flow criteria side by side (hopper/stress/criteria.py): where they agree, where they spread, and what
the spread means for a verdict (docs/reference.md §3.6)."""
import math

import pytest

from hopper.stress.criteria import lowest_limit, mass_flow_criteria


@pytest.mark.parametrize("phi, phi_w", [(30.0, 10.0), (40.0, 20.0), (50.0, 30.0)])
def test_above_phi_30_the_criteria_agree_within_the_arnold_mclean_gap(phi, phi_w):
    """For φ ≥ 30° the existence limit lies at most 1.2° above Arnold–McLean (tests/stress/test_limits.py) and the
    velocity profile does not vanish below it: the spread is that narrow."""
    c = mass_flow_criteria(phi, phi_w)
    lo, hi = c.spread
    assert 0.0 <= hi - lo <= 1.2 + 0.5  # plus the chart's reading error (about ±0.3°, docs/reference.md §3.5)
    assert hi - c.values["existence"] <= 0.5 and c.values["arnold_mclean"] - lo <= 0.5


def test_below_phi_28_the_existence_limit_is_ill_conditioned_and_the_spread_is_the_error():
    """φ = 25° → 26° (φ_w = 15°) moves the existence limit by about 4° and Arnold–McLean by under 1°; the criteria
    span more than 5° at φ = 25°, and a half-angle inside that span has an uncertain pattern, one outside it not."""
    a, b = mass_flow_criteria(25.0, 15.0), mass_flow_criteria(26.0, 15.0)
    assert a.values["existence"] - b.values["existence"] > 3.0
    assert abs(a.values["arnold_mclean"] - b.values["arnold_mclean"]) < 1.0
    lo, hi = a.spread
    assert hi - lo > 5.0
    assert a.values["arnold_mclean"] <= a.values["velocity"] <= a.values["existence"]
    assert a.inside_spread(0.5 * (lo + hi)) and not a.inside_spread(lo - 1.0) and not a.inside_spread(hi + 1.0)


def test_a_dem_transition_widens_the_spread_and_every_missing_criterion_says_why():
    c = mass_flow_criteria(25.0, 15.0, dem_transition=39.7)
    assert c.spread[0] == 39.7
    d = mass_flow_criteria(30.0, 15.0).to_dict()
    for row in d["criteria"]:
        assert (row["mass_flow_limit"] is None) == (row["mass_flow_limit_reason"] is not None), row
    assert {row["criterion"] for row in d["criteria"]} == {"existence", "velocity", "arnold_mclean", "chart", "dem"}


def test_a_field_up_to_89_9_degrees_bounds_the_spread_from_above():
    """φ = 20°, φ_w = 18°: the field exists up to 89.9° (no existence limit), and its velocity stays positive; both
    say the limit is at least 89.9°, so the spread runs from Arnold–McLean to 89.9° and a 60° cone is uncertain,
    not mass flow with certainty."""
    c = mass_flow_criteria(20.0, 18.0)
    assert c.values.keys() == {"arnold_mclean"}
    lo, hi = c.spread
    assert lo == c.values["arnold_mclean"] and hi == 89.9 and c.inside_spread(60.0)
    assert "existence ≥ 89.90°" in c.summary()


def test_where_fields_come_and_go_below_the_existence_limit_the_velocity_criterion_still_gives_its_value():
    """φ = 24°, φ_w = 7.2°: no field 0.01° below the existence limit 81.99°, where the velocity search starts (it
    raised SolverFailure there, and the criterion was missing); the criterion is the velocity limit, inside the
    spread, between Arnold–McLean and the existence limit, as at φ = 25° (above)."""
    from hopper.stress.limits import velocity_limit

    c = mass_flow_criteria(24.0, 7.2)
    assert c.values["velocity"] == velocity_limit(24.0, 7.2)
    assert c.values["arnold_mclean"] <= c.values["velocity"] <= c.values["existence"]
    assert c.inside_spread(c.values["velocity"])


@pytest.mark.parametrize("phi, phi_w", [(25.0, 15.0), (25.0, 5.0), (22.0, 10.0), (20.0, 5.0), (30.0, 10.0),
                                        (40.0, 20.0), (50.0, 30.0), (60.0, 40.0)])
def test_the_lowest_limit_is_the_lower_end_of_the_spread(phi, phi_w):
    """lowest_limit searches the velocity criterion only below the other criteria's lowest; it must give the spread's
    lower end that mass_flow_criteria finds with every criterion searched in full (to the velocity search's 0.005°),
    never above the existence limit."""
    c = mass_flow_criteria(phi, phi_w)
    assert lowest_limit(phi, phi_w) == pytest.approx(c.spread[0], abs=0.011)
    existence = c.criteria[0].value if c.criteria[0].value is not None else c.criteria[0].at_least
    assert lowest_limit(phi, phi_w) <= existence


def test_no_radial_field_at_any_half_angle_is_mass_flow_at_none():
    """φ = 60°, φ_w = 50°: no radial field at any half-angle (Arnold–McLean negative, off Jenike's chart): the existence
    criterion's limit is 0°, mass flow at no half-angle, and so is the lowest."""
    c = mass_flow_criteria(60.0, 50.0)
    assert c.values["existence"] == 0.0 and "no radial stress field" in c.criteria[0].reason
    assert c.spread[0] == 0.0 and lowest_limit(60.0, 50.0) == 0.0


@pytest.mark.parametrize("phi, phi_w, error", [(30.0, 35.0, "smaller than phi"), (float("nan"), 10.0, "finite"),
                                               ("x", 10.0, "number")])
def test_bad_angles_are_refused_by_the_criteria(phi, phi_w, error):
    """A rougher wall, NaN or text: the package's error, not a math domain error or a bogus 0° from a NaN ψ_w."""
    from hopper.errors import InvalidInput

    for f in (lowest_limit, mass_flow_criteria):
        with pytest.raises(InvalidInput, match=error):
            f(phi, phi_w)
    assert lowest_limit("40", 20) == lowest_limit(40.0, 20.0)


def test_a_limit_known_only_as_a_bound_is_no_limit():
    """φ = 18°: the field exists up to 89.9° and no other criterion answers (Arnold–McLean none, off the chart), so
    the lowest limit is only a bound, 89.9° or above: no limit, as --criterion existence says, not a value of 89.9."""
    from hopper.errors import NoMassFlowLimit

    c = mass_flow_criteria(18.0, 6.0)
    assert all(x.value is None for x in c.criteria)
    with pytest.raises(NoMassFlowLimit, match="at or above 89.9"):
        lowest_limit(18.0, 6.0)


@pytest.mark.parametrize("phi, phi_w", [(40.0, 35.0), (45.0, 37.0), (50.0, 39.0)])
def test_a_wall_where_the_velocity_vanishes_at_every_half_angle_gives_mass_flow_at_none(phi, phi_w):
    """ψ_w = 90° + β_w ≥ 135° (docs/reference.md §2.5): f(θ) vanishes at the wall whatever the half-angle, so the
    velocity criterion gives mass flow at no half-angle (a limit of 0°) and no half-angle has mass flow by every
    criterion, though the field exists and Arnold–McLean and the chart give a few degrees. hopper design calls such a
    cone funnel flow at any half-angle (its stagnant wall), so the lowest limit must not be those few degrees: 0°."""
    sin_phi = math.sin(math.radians(phi))
    beta_w = 0.5 * (math.radians(phi_w) + math.asin(math.sin(math.radians(phi_w)) / sin_phi))
    assert 90.0 + math.degrees(beta_w) >= 135.0
    c = mass_flow_criteria(phi, phi_w)
    assert c.values["velocity"] == 0.0 and c.spread[0] == 0.0 and c.values["existence"] > 1.0
    assert lowest_limit(phi, phi_w) == 0.0
