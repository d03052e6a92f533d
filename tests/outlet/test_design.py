"""The outlet design (hopper/outlet/design.py, flowfunction.py): the critical point, the minimum outlet and the
rathole diameter follow their definitions, and bad input is refused. Flow functions here are synthetic, made for
the test (the README's worked example uses a published one)."""
import math

import pytest

from hopper.errors import InvalidInput, NoRadialField
from hopper.outlet.arching import flow_factor
from hopper.outlet.design import critical_point, outlet_design, rathole_function
from hopper.outlet.flowfunction import FlowFunction, WallFriction, parse_points
from hopper.stress.jenike_chart import chart_limit

COHESIVE = FlowFunction(points=((1.0, 0.8), (2.0, 1.1), (4.0, 1.6), (8.0, 2.5)))  # synthetic
G = 9.80665


def test_critical_point_lies_on_the_flow_function_and_the_flow_factor_line():
    d = outlet_design(40.0, 20.0, 20.0, "cone", COHESIVE)
    cp = d.critical_point
    ff = flow_factor(40.0, 20.0, 20.0).flow_factor
    assert d.flow_factor == pytest.approx(ff, rel=1e-14)
    assert cp.strength == pytest.approx(COHESIVE.strength(cp.consolidation_stress), rel=1e-14)
    assert cp.strength == pytest.approx(cp.consolidation_stress / ff, rel=1e-9)


def test_min_outlet_is_h_sigma_crit_over_rho_g_and_scales_with_it():
    a = outlet_design(40.0, 20.0, 20.0, "cone", COHESIVE, density=1000.0)
    assert a.min_outlet == pytest.approx(a.arching_function * a.critical_point.strength * 1e3 / (1000.0 * G),
                                         rel=1e-14)
    b = outlet_design(40.0, 20.0, 20.0, "cone", COHESIVE, density=2000.0)
    assert b.min_outlet == pytest.approx(a.min_outlet / 2, rel=1e-12)  # σ_crit does not depend on the density
    stronger = FlowFunction(points=tuple((s1, 2 * sc) for s1, sc in ((1.0, 0.4), (2.0, 0.55), (4.0, 0.8), (8, 1.25))))
    c = outlet_design(40.0, 20.0, 20.0, "cone", stronger, density=1000.0)
    assert c.min_outlet == pytest.approx(c.arching_function * c.critical_point.strength * 1e3 / (1000 * G))
    slot = outlet_design(40.0, 20.0, 20.0, "wedge", COHESIVE, density=1000.0)
    assert slot.arching_function == pytest.approx(1 + 20 / 200) and slot.min_outlet < a.min_outlet


def test_a_flow_function_below_the_line_everywhere_gives_no_critical_outlet():
    weak = FlowFunction(points=((1.0, 0.02), (4.0, 0.14), (8.0, 0.3)))  # synthetic: no cohesion, ff_c ≥ 26
    d = outlet_design(40.0, 20.0, 20.0, "cone", weak)
    assert d.min_outlet is None and d.min_outlet_reason.startswith("free flowing")
    assert outlet_design(40.0, 20.0, 20.0, "cone", FlowFunction(flowability=10.0)).min_outlet_reason.startswith(
        "free flowing")


def test_a_flow_function_above_the_line_over_the_data_says_so():
    strong = FlowFunction(points=((1.0, 0.9), (2.0, 1.8)))  # synthetic: σc = 0.9 σ1, above σ1/1.42
    d = outlet_design(40.0, 20.0, 20.0, "cone", strong)
    assert d.min_outlet is None and "beyond the data" in d.min_outlet_reason
    d = outlet_design(40.0, 20.0, 20.0, "cone", FlowFunction(flowability=1.2))
    assert d.min_outlet is None and "every outlet size" in d.min_outlet_reason


def test_the_crossing_at_the_largest_stress_is_taken():
    """A flow function that crosses the line twice (synthetic): the larger critical strength sizes the outlet."""
    wavy = FlowFunction(points=((1.0, 0.9), (2.0, 1.0), (4.0, 3.5), (8.0, 4.0)))
    cp = critical_point(wavy, lambda s1: 1.5)
    assert cp.consolidation_stress > 4.0 and cp.strength == pytest.approx(cp.consolidation_stress / 1.5)


def test_wall_friction_against_stress_reenters_the_flow_factor():
    wall = WallFriction(points=((0.5, 25.0), (8.0, 15.0)))
    d = outlet_design(40.0, wall, 20.0, "cone", COHESIVE)
    cp = d.critical_point
    assert cp.phi_w == pytest.approx(wall.at(cp.consolidation_stress))
    assert cp.flow_factor == pytest.approx(flow_factor(40.0, cp.phi_w, 20.0).flow_factor, rel=1e-12)
    assert cp.strength == pytest.approx(cp.consolidation_stress / cp.flow_factor, rel=1e-9)


def test_rathole_function_matches_schulzes_figure():
    """G(φ) (the cubic of Jenike's rathole function) against Schulze Fig. 10.19, read to ±0.05 (fit within 0.07)."""
    for phi, read in [(31, 2.51), (38, 3.31), (44, 4.12), (48, 4.74), (52, 5.46), (56, 6.36), (62, 8.24), (66, 9.85),
                      (68, 10.76)]:
        assert rathole_function(phi) == pytest.approx(read, abs=0.12)
    with pytest.raises(InvalidInput, match="30° ≤ φ ≤ 70°"):
        rathole_function(25.0)


def test_funnel_flow_gives_the_rathole_diameter_between_schulzes_bounds():
    d = outlet_design(40.0, 20.0, 35.0, "cone", COHESIVE, flow_pattern="funnel", bin_width=0.3, bin_height=0.6)
    b = d.rathole_bounds
    G_phi = rathole_function(40.0)
    assert d.flow_factor is None and d.min_outlet is None and "funnel" in d.flow_factor_reason
    assert d.rathole_diameter == pytest.approx(max(b["rathole_lower_bound"], b["rathole_upper_bound"]))
    assert b["rathole_upper_bound"] == pytest.approx(
        G_phi * COHESIVE.strength(b["rathole_consolidation_stress"]) * 1e3 / (1520 * G), rel=1e-12)
    ff_p = (1 + math.sin(math.radians(40))) / (4 * math.sin(math.radians(40))) * G_phi
    assert b["rathole_flow_factor"] == pytest.approx(max(ff_p, 1.7))
    slot = outlet_design(40.0, 20.0, 35.0, "wedge", COHESIVE, flow_pattern="funnel")
    assert slot.rathole_diameter is None and "doming" in slot.rathole_diameter_reason


def test_a_bin_deeper_than_the_flow_function_reaches_gives_the_rathole_diameters_floor_not_the_lower_bound():
    """Found in review: Janssen's σ1 beyond the last measured point skipped the upper bound, and the lower bound
    alone (about a quarter of the design value) was reported as the rathole diameter. Now none, with the floor the
    last measured σc gives, G σc(σ1,max)/(ρ_b g), or the lower bound if larger."""
    d = outlet_design(40.0, 20.0, 35.0, "cone", COHESIVE, flow_pattern="funnel", bin_width=1.0, bin_height=3.0)
    b = d.rathole_bounds
    assert d.rathole_diameter is None and b["rathole_consolidation_stress"] > 8.0
    floor = rathole_function(40.0) * COHESIVE.strength(8.0) * 1e3 / (1520 * G)
    assert b["rathole_diameter_at_least"] == pytest.approx(max(floor, b["rathole_lower_bound"]), rel=1e-12)
    assert b["rathole_diameter_at_least"] > b["rathole_lower_bound"] and "at least" in d.rathole_diameter_reason
    narrow = outlet_design(40.0, 20.0, 35.0, "cone", COHESIVE, flow_pattern="funnel", bin_width=0.2, bin_height=3.0)
    assert any("exceeds the bin's 0.2 m" in c for c in narrow.caveats)
    falling = FlowFunction(points=((1.0, 0.8), (2.0, 1.5), (4.0, 1.0)))  # synthetic: σc falls at the end
    none = outlet_design(40.0, 20.0, 35.0, "cone", falling, flow_pattern="funnel", bin_width=1.0, bin_height=5.0)
    assert "rathole_diameter_at_least" not in none.rathole_bounds and "no floor" in none.rathole_diameter_reason


def test_a_constant_flowability_against_the_rathole_flow_factor():
    """Below ff_p (2.295 at φ = 40°) the flow function lies above the rathole line at every stress: every rathole is
    stable, no diameter; above it there is no lower bound and the design value is the upper one, G (σ1/ff_c)/(ρ_b g)
    at Janssen's σ1."""
    sticky = outlet_design(40.0, 20.0, 35.0, "cone", FlowFunction(flowability=1.5), flow_pattern="funnel",
                           bin_width=20.0, bin_height=5.0)
    assert sticky.rathole_diameter is None and "every diameter are stable" in sticky.rathole_diameter_reason
    easy = outlet_design(40.0, 20.0, 35.0, "cone", FlowFunction(flowability=4.0), flow_pattern="funnel",
                         bin_width=2.0, bin_height=5.0)
    b = easy.rathole_bounds
    assert "rathole_lower_bound" not in b and any(c.startswith("lower bound: none: a constant flowability ff_c = 4 > ff_p")
                                                  for c in easy.caveats)
    assert easy.rathole_diameter == pytest.approx(
        rathole_function(40.0) * b["rathole_consolidation_stress"] / 4.0 * 1e3 / (1520 * G), rel=1e-12)


def test_a_wedge_beyond_jenikes_plane_flow_line_has_no_mass_flow_outlet_design():
    """Found in review: the wedge's radial field gives no mass-flow limit, so a 60° wedge got a mass-flow outlet. It
    now reads Jenike's plane-flow line (34.9° ± 0.3° at φ = 40°, φ_w = 20°): beyond it, refused as funnel flow; within
    its error, a caveat; off the chart, a caveat that the pattern is not known; inside, none."""
    limit = chart_limit(40.0, 20.0, "wedge")
    with pytest.raises(NoRadialField, match="plane-flow mass-flow limit"):
        outlet_design(40.0, 20.0, limit.critical_half_angle + limit.error + 0.1, "wedge", COHESIVE)
    edge = outlet_design(40.0, 20.0, limit.critical_half_angle, "wedge", COHESIVE)
    assert any("uncertain" in c for c in edge.caveats)
    assert not any("plane-flow" in c for c in outlet_design(40.0, 20.0, 20.0, "wedge", COHESIVE).caveats)
    off = outlet_design(20.0, 10.0, 20.0, "wedge", COHESIVE)
    assert any(c.startswith("whether this wedge discharges in mass flow is not known here") for c in off.caveats)
    with pytest.raises(NoRadialField, match="mass flow at no half-angle"):  # beyond the line's corner (37.06°)
        outlet_design(40.0, 38.0, 5.0, "wedge", COHESIVE)
    rising = WallFriction(points=((0.5, 10.0), (2.0, 30.0)))  # φ_w 10° at the lowest stress, 20.8° at σ1,crit
    with pytest.raises(NoRadialField, match="plane-flow mass-flow limit"):
        outlet_design(40.0, rising, 40.0, "wedge", FlowFunction(points=((1.0, 0.8), (10.0, 3.0), (30.0, 6.0))))


def test_the_rathole_lower_bound_is_jenikes_relation_at_the_rathole_flow_factor_crossing():
    """The lower bound D = G(φ) σc(σ1*)/(ρ_b g) at the crossing σc(σ1*) = σ1*/ff_p, ff_p = (1 + sin φ)/(4 sin φ) G(φ),
    worked by hand [D] on a straight flow function σc = a + b σ1 (synthetic), where the crossing is closed-form:
    σ1* = a/(1/ff_p − b). No published worked example of the rathole relation was found [N]; G itself is checked
    against Schulze's Fig. 10.19 above. A shallow bin keeps Janssen's upper bound below it, so it is the design."""
    a, b = 0.6, 0.2  # kPa, -
    line = FlowFunction(points=((1.0, a + b * 1.0), (8.0, a + b * 8.0)))
    for phi, density in ((40.0, 1520.0), (55.0, 800.0)):
        G_phi = rathole_function(phi)
        ff_p = max((1 + math.sin(math.radians(phi))) / (4 * math.sin(math.radians(phi))) * G_phi, 1.7)
        s1 = a / (1 / ff_p - b)
        expected = G_phi * (s1 / ff_p) * 1e3 / (density * G)  # σc(σ1*) = σ1*/ff_p, kPa → Pa
        d = outlet_design(phi, 20.0, 35.0, "cone", line, density=density, flow_pattern="funnel", bin_width=1.0,
                          bin_height=0.05)
        assert d.rathole_bounds["rathole_flow_factor"] == pytest.approx(ff_p, rel=1e-12)
        assert d.rathole_bounds["rathole_lower_bound"] == pytest.approx(expected, rel=1e-9)
        assert d.rathole_bounds["rathole_upper_bound"] < expected
        assert d.rathole_diameter == pytest.approx(expected, rel=1e-9)


def test_the_flow_factors_caveats_reach_the_design():
    """A 45° cone (φ = 25°, φ_w = 15°): H(θ) read beyond Jenike & Leser's 0–40° chart and a radial field whose
    velocity vanishes inside the hopper; the design is the flow factor's, so it carries both caveats, with or
    without a critical point; a 20° cone has neither."""
    ff = flow_factor(25.0, 15.0, 45.0, "cone")
    assert len(ff.caveats) == 2
    for material in (COHESIVE, FlowFunction(flowability=20.0)):  # a critical point, and none (free flowing)
        d = outlet_design(25.0, 15.0, 45.0, "cone", material)
        assert all(c in d.caveats for c in ff.caveats), d.caveats
        assert d.to_dict()["caveats"] == list(d.caveats)
    assert not any("chart" in c or "vanishes" in c for c in outlet_design(25.0, 15.0, 20.0, "cone", COHESIVE).caveats)


def test_mass_flow_design_beyond_the_limit_says_it_is_funnel_flow():
    with pytest.raises(NoRadialField, match="funnel flow"):
        outlet_design(40.0, 20.0, 31.0, "cone", COHESIVE)


@pytest.mark.parametrize("make, word", [
    (lambda: FlowFunction(points=((2.0, 1.0), (1.0, 0.8))), "increase strictly"),
    (lambda: FlowFunction(points=((1.0, -0.1), (2.0, 0.8))), "must not be negative"),
    (lambda: FlowFunction(points=((1.0, 1.5), (2.0, 1.8))), "exceeds σ1"),
    (lambda: FlowFunction(points=((1.0, 0.5),)), "at least two points"),
    (lambda: FlowFunction(flowability=1.0), "must exceed 1"),
    (lambda: FlowFunction(flowability=0.5), "must exceed 1"),
    (lambda: FlowFunction(), "not both"),
    (lambda: WallFriction(points=((1.0, 20.0), (1.0, 25.0))), "increase strictly"),
    (lambda: parse_points("flow_function", "1:2:3"), "is not x:y"),
    (lambda: parse_points("flow_function", "a:b"), "must be a number"),
    (lambda: outlet_design(40.0, 45.0, 20.0, "cone", COHESIVE), "phi_w"),
    (lambda: outlet_design(40.0, 20.0, 20.0, "cone", COHESIVE, flow_pattern="plug"), "flow_pattern"),
])
def test_bad_input_is_refused_naming_it(make, word):
    with pytest.raises(InvalidInput, match=word):
        make()


def test_the_caveats_are_those_of_the_answer_not_of_every_wall_angle_the_search_visits():
    """φ_w falling from 18° at 0.5 kPa to 10° at 10 kPa in a 40° cone (φ = 25°): at the low stresses the search visits
    the field's velocity vanishes inside the hopper, at the critical point (φ_w ≈ 16°) it does not, so the design
    carries no such note; its own flow factor's caveats are the design's."""
    from hopper.outlet.arching import flow_factor
    from hopper.outlet.flowfunction import FlowFunction, WallFriction

    wall = WallFriction(points=((0.5, 18.0), (10.0, 10.0)))
    d = outlet_design(25.0, wall, 40.0, "cone", FlowFunction(points=((1.0, 0.6), (5.0, 1.8), (10.0, 3.0))))
    assert flow_factor(25.0, 18.0, 40.0).caveats  # a visited φ_w has the note
    at_answer = flow_factor(25.0, d.critical_point.phi_w, 40.0)
    assert d.caveats == at_answer.caveats == ()


def test_a_wall_angle_without_a_field_above_the_critical_point_does_not_refuse_the_design():
    """--wall-friction 1:20,10:35, φ = 40°, a 20° cone: from about 4.5 kPa on φ_w leaves no radial field, but the
    critical point lies at σ1 < 1 kPa, where φ_w = 20° has one; the design answers there and says where the search
    stopped, instead of refusing it as beyond the mass-flow limit."""
    from hopper.outlet.arching import flow_factor
    from hopper.outlet.flowfunction import FlowFunction, WallFriction

    wall = WallFriction(points=((1.0, 20.0), (10.0, 35.0)))
    d = outlet_design(40.0, wall, 20.0, "cone", FlowFunction(points=((1.0, 0.6), (5.0, 1.8), (10.0, 3.0))))
    cp = d.critical_point
    assert cp.consolidation_stress < 1.0 and cp.phi_w == 20.0
    assert cp.strength == pytest.approx(cp.consolidation_stress / flow_factor(40.0, 20.0, 20.0).flow_factor)
    assert any("leaves no radial field" in c for c in d.caveats)


@pytest.mark.parametrize("g", [0.0, -9.81, float("nan")])
def test_a_gravity_outside_its_range_is_refused_not_a_negative_or_nan_outlet(g):
    """B_min = H σ_crit/(ρ_b g): a g of 0, below 0 or NaN gave a ZeroDivisionError, −0.217 m and NaN."""
    ff = FlowFunction(points=((1.0, 0.8), (2.0, 1.2), (5.0, 2.0), (10.0, 3.0)))
    with pytest.raises(InvalidInput, match=r"^g (=|must)"):
        outlet_design(40.0, 20.0, 20.0, "cone", ff, density=1000.0, g=g)
