"""The recommendation rule (hopper.flow.recommend, docs/reference.md §4.9) on scenes inside and outside the evidence,
on made-up evidence rows (so that the rule, not the data, is tested) and on the package's evidence."""
import pytest
from hypothesis import given, settings, strategies as st

from hopper.flow.discharge import discharge
from hopper.flow.recommend import (HALF_ANGLE_TOLERANCE, PHI_TOLERANCE, EvidenceRow, band, format_recommendation,
                                   models_for, read_evidence, recommend, recommended_discharge)


def row(model, error, geometry="cone", pattern="mass", phi=30.0, angles=(10.0, 30.0), ratio=8.0, size="on"):
    """A made-up evidence row (synthetic, for the rule's tests only)."""
    return EvidenceRow(geometry, pattern, phi, 15.0, *angles, ratio, model, size, 1.5 if size == "on" else None,
                       error, error, 5, "DEM", "synthetic (made in this test)")


EVIDENCE = [row("mcjs", 0.30), row("johanson", 0.10), row("beverloo", 0.20), row("hourglass", 0.50),
            row("beverloo", 0.05, phi=45.0), row("johanson", 0.40, phi=45.0), row("mcjs", 0.9, phi=45.0),
            row("beverloo", 0.35, pattern="funnel", angles=(40.0, 50.0)),
            row("johanson", 0.25, size="off")]


def results(phi=30.0, half_angle=20.0, outlet=0.024, d=0.003, models=("mcjs", "hourglass", "johanson", "beverloo")):
    return [discharge(m, phi=phi, phi_w=15.0, half_angle=half_angle, outlet=outlet, particle_diameter=d)
            for m in models]


def test_inside_the_evidence_the_smallest_error_wins_and_sets_the_band():
    found = results()
    rec = recommend(found, "mass", evidence=EVIDENCE)
    johanson = next(r for r in found if r.model == "johanson")
    assert rec.covered and rec.outside == () and rec.model == "johanson" and rec.relative_error == 0.10
    assert rec.mass_flow_rate == johanson.mass_flow_rate_kg_s
    assert rec.band == pytest.approx((johanson.mass_flow_rate_kg_s / 1.1, johanson.mass_flow_rate_kg_s / 0.9))
    assert [e.model for e in rec.evidence] == ["johanson"]
    errors = {m["model"]: m["relative_error"] for m in rec.models}
    assert errors == {"mcjs": 0.30, "hourglass": 0.50, "johanson": 0.10, "beverloo": 0.20}


def test_a_model_that_gives_no_rate_is_not_recommended():
    """Only the models that give a rate count (here only mcjs and beverloo are given)."""
    rec = recommend(results(models=("mcjs", "beverloo")), "mass", evidence=EVIDENCE)
    assert rec.model == "beverloo" and rec.relative_error == 0.20 and rec.covered


def test_the_tolerances_are_the_edges_of_the_evidence():
    inside = recommend(results(phi=30.0 + PHI_TOLERANCE - 0.01), "mass", evidence=EVIDENCE)
    outside = recommend(results(phi=30.0 + PHI_TOLERANCE + 0.5), "mass", evidence=EVIDENCE)
    assert inside.covered and not outside.covered and outside.outside[0].startswith("φ = 33")
    assert recommend(results(half_angle=30.0 + HALF_ANGLE_TOLERANCE - 0.01), "mass", evidence=EVIDENCE).covered
    beyond = recommend(results(half_angle=30.0 + HALF_ANGLE_TOLERANCE + 1.0), "mass", evidence=EVIDENCE)
    assert not beyond.covered and beyond.outside[0].startswith("half-angle 33.5°")


def test_a_wall_friction_outside_the_evidence_is_not_covered():
    """Found in review: φ_w moves every model's rate (mcjs's by 40 % from 5° to 22°), so a row covers a scene only
    within PHI_TOLERANCE of its φ_w (15° in the made-up rows)."""
    def at(phi_w):
        return [discharge(m, phi=30.0, phi_w=phi_w, half_angle=20.0, outlet=0.024, particle_diameter=0.003)
                for m in ("mcjs", "hourglass", "johanson", "beverloo")]

    assert recommend(at(15.0 + PHI_TOLERANCE - 0.01), "mass", evidence=EVIDENCE).covered
    far = recommend(at(22.0), "mass", evidence=EVIDENCE)
    assert not far.covered and far.outside[0].startswith("φ_w = 22°")


def test_the_band_is_the_dem_rate_the_error_allows():
    """e = (model − DEM)/DEM: a DEM rate with e = +error or −error is the band's lower or upper end; from an error of
    100 % on (a model twice the DEM's rate or more) the DEM rate has no upper bound."""
    rate, error = 2.0, 0.25
    lo, hi = band(rate, error)
    assert (rate - lo) / lo == pytest.approx(error) and (rate - hi) / hi == pytest.approx(-error)
    assert band(rate, 1.2) == (pytest.approx(rate / 2.2), None)
    assert band(rate, 1.0) == (rate / 2.0, None) and band(rate, 0.0) == (rate, rate)


def test_outside_the_evidence_each_model_widens_to_its_worst_in_the_regime_and_the_smallest_wins():
    """D/d = 16: outside by a factor 2. In the cone mass-flow rows with the size term mcjs is at worst 0.9,
    johanson 0.4, beverloo 0.2 and the hour-glass 0.5, so beverloo is recommended at 0.2, although johanson has
    the smallest error (0.1) in the nearest rows (φ = 30°): it was 0.4 off elsewhere. The funnel-flow row (beverloo
    0.35) is another regime and widens nothing here."""
    rec = recommend(results(outlet=0.048), "mass", evidence=EVIDENCE)
    assert not rec.covered and rec.model == "beverloo" and rec.relative_error == 0.20
    assert rec.outside == ("D/d = 16 (evidence 8, covering 6.4–10)",) and "widened" in rec.reason
    assert {m["model"]: m["relative_error"] for m in rec.models} == {"mcjs": 0.9, "hourglass": 0.5, "johanson": 0.4,
                                                                     "beverloo": 0.2}
    assert [e.phi for e in rec.evidence] == [30.0]  # the nearest row of the model recommended
    near_45 = recommend(results(phi=41.0), "mass", evidence=EVIDENCE)  # nearer the φ = 45° rows
    assert not near_45.covered and near_45.model == "beverloo" and near_45.relative_error == 0.20
    assert [e.phi for e in near_45.evidence] == [45.0, 30.0]  # the nearest row, then the one that sets the error


def test_rows_of_another_geometry_or_size_term_widen_nothing():
    """The widening stays in the regime: a wedge row and a size-free row far worse than any cone row with the size
    term leave the cone's widened errors as they were; the size-free row widens the scene without a diameter."""
    bad = [*EVIDENCE, row("beverloo", 0.95, geometry="wedge"), row("mcjs", 0.95, geometry="wedge"),
           row("johanson", 0.99, size="off")]
    rec = recommend(results(outlet=0.048), "mass", evidence=bad)
    assert rec.model == "beverloo" and rec.relative_error == 0.20
    no_d = recommend(results(d=None, models=("mcjs", "johanson")), "mass", evidence=bad)
    assert no_d.model == "johanson" and no_d.relative_error == 0.99 and not no_d.covered


def test_covering_rows_of_models_that_give_no_rate_cover_nothing():
    """Found in review: an mcjs row covering the scene, where only johanson gives a rate, made the scene 'covered'
    with no model to recommend; johanson's own (farther) row answers, widened."""
    found = [discharge("johanson", phi=30.0, phi_w=15.0, half_angle=20.0, outlet=0.024, particle_diameter=0.003)]
    rec = recommend(found, "mass", evidence=[row("mcjs", 0.3), row("johanson", 0.2, phi=45.0)])
    assert rec.model == "johanson" and rec.relative_error == 0.2 and not rec.covered
    assert rec.outside == ("φ = 30° (evidence 45.0° ± 2.5°)",) and [e.model for e in rec.evidence] == ["johanson"]


def test_without_the_particle_diameter_the_size_free_rows_answer_and_never_cover():
    rec = recommend(results(d=None, models=("mcjs", "johanson")), "mass", evidence=EVIDENCE)
    assert rec.model == "johanson" and not rec.covered
    assert rec.outside == ("D/d unknown: the particle diameter is not given",)
    assert [e.size_term for e in rec.evidence] == ["off"]


def test_funnel_flow_uses_funnel_rows():
    funnel = recommend(results(half_angle=45.0, models=("beverloo",)), "funnel", evidence=EVIDENCE)
    assert funnel.covered and funnel.model == "beverloo" and funnel.relative_error == 0.35
    assert funnel.dem_flow_pattern is None and funnel.flow_pattern == "funnel"


def test_where_only_one_patterns_rows_cover_the_dem_decides_the_pattern():
    """The made-up sweep at φ = 30° measured mass flow at 10–30° and funnel flow at 40–50°: at 45° its funnel rows
    are read whatever the theory says (mass, undetermined, or uncertain), only the funnel-flow model counts, and the
    result says what the DEM found; at 20° an uncertain mass flow is settled by the mass-flow rows."""
    for theory, uncertain in (("mass", False), ("undetermined", False), ("funnel", True)):
        rec = recommend(results(half_angle=45.0), theory, uncertain, evidence=EVIDENCE)
        assert rec.covered and rec.flow_pattern == "funnel" and rec.model == "beverloo" and rec.relative_error == 0.35
        assert [m["model"] for m in rec.models] == ["beverloo"]
        if (theory, uncertain) != ("funnel", False):
            assert rec.dem_flow_pattern.startswith("the DEM sweeps found funnel flow")
    settled = recommend(results(), "mass", uncertain=True, evidence=EVIDENCE)
    assert settled.covered and settled.model == "johanson" and "uncertain" in settled.dem_flow_pattern
    assert recommend(results(half_angle=20.0), "funnel", evidence=EVIDENCE).flow_pattern == "mass"


def test_a_pattern_neither_theory_nor_the_dem_settles_is_never_covered():
    """Undetermined at φ = 38° (no row within 2.5°), and uncertain where both patterns' rows cover (a made-up
    funnel row from 30°): widened like any scene outside."""
    undetermined = recommend(results(phi=38.0), "undetermined", evidence=EVIDENCE)
    assert not undetermined.covered and undetermined.outside[0] == "flow pattern undetermined (evidence: mass flow)"
    steep = recommend(results(phi=38.0, half_angle=50.0), "undetermined", evidence=EVIDENCE)  # nearest: funnel rows
    assert not steep.covered and steep.flow_pattern == "funnel" and steep.model == "beverloo"
    assert steep.outside[0] == "flow pattern undetermined (evidence: funnel flow)"
    assert "nearest DEM sweep points are in funnel flow" in steep.dem_flow_pattern
    both = [*EVIDENCE, row("beverloo", 0.3, pattern="funnel", angles=(30.0, 50.0))]
    uncertain = recommend(results(half_angle=30.0), "mass", uncertain=True, evidence=both)
    assert not uncertain.covered and uncertain.outside == ("flow pattern uncertain (evidence: mass flow)",)
    assert recommend(results(half_angle=30.0), "mass", evidence=both).covered  # a certain theory picks among both
    neither = recommend(results(half_angle=30.0), "undetermined", evidence=both)
    assert not neither.covered and neither.outside == ("flow pattern undetermined (evidence: mass flow)",)


def test_the_pattern_read_ignores_k_and_needs_a_model_that_answers():
    """Found in review: a user's k (a term in the models' rates) kept the DEM from settling the pattern it saw; and
    an undetermined pattern without a particle diameter read the nearest funnel rows, where only Beverloo (which
    needs the diameter) answers, and gave no rate."""
    found = [discharge(m, phi=30.0, phi_w=15.0, half_angle=45.0, outlet=0.024, particle_diameter=0.003, annulus_k=1.2)
             for m in ("mcjs", "johanson", "beverloo")]
    rec = recommend(found, "mass", evidence=EVIDENCE)
    assert rec.flow_pattern == "funnel" and rec.model == "beverloo" and not rec.covered
    assert rec.outside == ("k = 1.2 (evidence k = 1.5)",)
    no_d = recommend(results(d=None, half_angle=36.0, models=("mcjs", "johanson")), "undetermined", evidence=EVIDENCE)
    assert no_d.flow_pattern == "mass" and no_d.model == "johanson"


def test_a_users_k_is_outside_evidence_measured_with_k_1_5():
    found = [discharge("johanson", phi=30.0, phi_w=15.0, half_angle=20.0, outlet=0.024, particle_diameter=0.003,
                       annulus_k=1.2)]
    rec = recommend(found, "mass", evidence=EVIDENCE)
    assert not rec.covered and rec.outside == ("k = 1.2 (evidence k = 1.5)",)


def test_no_evidence_no_recommendation():
    rec = recommend(results(), "mass", evidence=[row("mcjs", 0.3, geometry="wedge")])
    assert rec.model is None and rec.band is None and "no evidence" in rec.reason
    assert format_recommendation(rec, "kg/s") == [f"recommended: none ({rec.reason})"]


def test_the_recommendation_as_text_gives_the_band_and_says_when_outside():
    inside = recommend(results(), "mass", evidence=EVIDENCE)
    lo, hi = inside.band
    first = format_recommendation(inside, "kg/s")[0]
    assert first == (f"recommended: johanson {inside.mass_flow_rate:.4g} kg/s, band {lo:.4g}–{hi:.4g} kg/s "
                     "(RMS error 10.0 %)")
    outside = format_recommendation(recommend(results(outlet=0.048), "mass", evidence=EVIDENCE), "kg/s")
    assert outside[0].endswith("(RMS error 20.0 %), outside the evidence") and "widened" in outside[1]
    assert outside[2].startswith("  evidence: DEM, mass flow, 5 points, RMS 20.0 %: synthetic")
    wide = format_recommendation(recommend(results(outlet=0.048), "mass", evidence=[row("mcjs", 1.5)]), "kg/s")
    assert "no upper end (RMS error 150.0 %)" in wide[0]


def test_the_package_evidence_on_its_own_sweeps():
    """On the DEM sweeps' own scenes (D/d = 8, the size term on) the rule picks the model with the smallest error the
    table holds, at the largest error over the rows that cover the scene: Beverloo in the φ = 23.6° cone (8.7 %, the
    8 d point of the sweep over outlets at 20°; 8.3 % over the half-angle sweep), Johanson in the φ = 35.5° cone
    (9.1 %). Regression pins of docs/crosscheck.md's evidence table."""
    rows = read_evidence()
    assert {r.kind for r in rows} == {"DEM"}
    cone = dict(phi_w=14.82, outlet=0.024, particle_diameter=0.003)
    _, soft = recommended_discharge("mass", phi=23.56, half_angle=20.0, **cone)
    _, hard = recommended_discharge("mass", phi=35.45, half_angle=20.0, **{**cone, "phi_w": 16.7})
    assert soft.covered and soft.model == "beverloo" and soft.relative_error == pytest.approx(0.0875, abs=5e-4)
    assert hard.covered and hard.model == "johanson" and hard.relative_error == pytest.approx(0.0906, abs=5e-4)
    assert all("crosscheck" in e.source for e in soft.evidence + hard.evidence)


def test_the_package_evidence_reads_the_pattern_the_dem_found():
    """Found in review: the φ = 23.6° cone at 40° and D/d = 8 is mass flow by the radial field's existence limit
    (no Jenike chart below φ = 25°), but the DEM found funnel flow there (index 0.18); the 3D slot material at 45°
    is funnel flow by Jenike's plane-flow chart, and the DEM found mass flow at 30–65°. Each reads the rows of what
    the DEM found, covered. Regression pins of docs/crosscheck.md's evidence table."""
    _, cone = recommended_discharge("mass", phi=23.56, phi_w=14.82, half_angle=40.0, outlet=0.0184,
                                    particle_diameter=0.0023)
    assert cone.covered and cone.flow_pattern == "funnel" and cone.model == "beverloo"
    assert cone.relative_error == pytest.approx(0.058, abs=5e-4) and "(theory: mass)" in cone.dem_flow_pattern
    _, slot = recommended_discharge("funnel", geometry="wedge", phi=36.04, phi_w=16.7, half_angle=45.0,
                                    outlet=0.0184, particle_diameter=0.0023)
    assert slot.covered and slot.flow_pattern == "mass" and slot.model == "johanson"
    assert slot.relative_error == pytest.approx(0.136, abs=5e-4) and "(theory: funnel)" in slot.dem_flow_pattern


@settings(max_examples=40, deadline=None)
@given(geometry=st.sampled_from(["cone", "wedge"]), phi=st.floats(20.0, 50.0), wall=st.floats(0.1, 0.9),
       half_angle=st.floats(5.0, 60.0), outlet=st.floats(0.005, 0.5), d=st.one_of(st.none(), st.floats(1e-4, 1e-2)),
       theory=st.sampled_from(["mass", "funnel", "undetermined"]), uncertain=st.booleans())
def test_the_recommendation_keeps_its_invariants_on_any_scene(geometry, phi, wall, half_angle, outlet, d, theory,
                                                            uncertain):
    """On the package's evidence, whatever the scene: the recommended model has the smallest error shown beside it;
    the band brackets the rate and is the DEM rate that error allows; covered means nothing outside and the same
    flow pattern read as the rows it rests on; every model shown is one the read pattern asks."""
    results, rec = recommended_discharge(theory, uncertain, geometry=geometry, phi=phi, phi_w=wall * phi,
                                         half_angle=half_angle, outlet=outlet, particle_diameter=d)
    assert {r.model for r in results} == set(models_for(rec.flow_pattern))
    if rec.model is None:
        return
    errors = {m["model"]: m["relative_error"] for m in rec.models if m["relative_error"] is not None}
    assert rec.relative_error == errors[rec.model] == min(errors.values()) >= 0.0
    lo, hi = rec.band
    assert lo == pytest.approx(rec.mass_flow_rate / (1 + rec.relative_error))
    assert lo <= rec.mass_flow_rate and (hi is None or hi >= rec.mass_flow_rate)
    assert rec.covered == (rec.outside == ())
    assert rec.evidence and all(e.flow_pattern == rec.flow_pattern and e.model == rec.model for e in rec.evidence)


@pytest.mark.parametrize("pattern", ["Mass", "xyz", ""])
def test_an_unknown_flow_pattern_is_refused(pattern):
    """It was read as an undetermined pattern, printed as 'theory: xyz' and counted as a dimension outside the
    evidence."""
    from hopper.errors import InvalidInput
    from hopper.flow.recommend import recommended_discharge

    with pytest.raises(InvalidInput, match="flow_pattern"):
        recommended_discharge(pattern, geometry="cone", phi=25.0, phi_w=15.0, half_angle=20.0, outlet=0.05)
