"""The recommendation rule (hopper.flow.recommend, docs/reference.md §4.9) on scenes inside and outside the evidence,
on made-up evidence rows (so that the rule, not the data, is tested) and on the package's evidence."""
import pytest

from hopper.flow.discharge import discharge
from hopper.flow.recommend import (HALF_ANGLE_TOLERANCE, PHI_TOLERANCE, EvidenceRow, format_recommendation,
                                   read_evidence, recommend, recommended_discharge)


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
    assert rec.band == pytest.approx((0.9 * johanson.mass_flow_rate_kg_s, 1.1 * johanson.mass_flow_rate_kg_s))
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


def test_outside_the_evidence_the_nearest_rows_pick_and_the_band_widens():
    """D/d = 16: outside by a factor 2; the nearest rows (φ = 30°) pick johanson, and its band widens to the largest
    error johanson shows in any row with the size term (0.40 at φ = 45°)."""
    rec = recommend(results(outlet=0.048), "mass", evidence=EVIDENCE)
    assert not rec.covered and rec.model == "johanson" and rec.relative_error == 0.40
    assert rec.outside == ("D/d = 16 (evidence 8, within a factor 1.25)",) and "widened" in rec.reason
    near_45 = recommend(results(phi=41.0), "mass", evidence=EVIDENCE)  # nearer the φ = 45° rows: beverloo 0.05 there,
    assert not near_45.covered and near_45.model == "beverloo"  # widened to its worst anywhere, the funnel row's
    assert near_45.relative_error == 0.35 and [e.phi for e in near_45.evidence] == [45.0]


def test_without_the_particle_diameter_the_size_free_rows_answer_and_never_cover():
    rec = recommend(results(d=None, models=("mcjs", "johanson")), "mass", evidence=EVIDENCE)
    assert rec.model == "johanson" and not rec.covered
    assert rec.outside == ("D/d unknown: the particle diameter is not given",)
    assert [e.size_term for e in rec.evidence] == ["off"]


def test_funnel_flow_uses_funnel_rows_and_an_undetermined_pattern_is_never_covered():
    funnel = recommend(results(half_angle=45.0, models=("beverloo",)), "funnel", evidence=EVIDENCE)
    assert funnel.covered and funnel.model == "beverloo" and funnel.relative_error == 0.35
    undetermined = recommend(results(), "undetermined", evidence=EVIDENCE)
    assert not undetermined.covered and "flow pattern undetermined" in undetermined.outside[0]
    uncertain = recommend(results(), "mass", uncertain=True, evidence=EVIDENCE)
    assert not uncertain.covered and uncertain.relative_error == 0.40  # widened like any scene outside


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
    assert first == (f"recommended: johanson {inside.mass_flow_rate:.4g} kg/s, band {lo:.4g}–{hi:.4g} kg/s (± 10.0 %)")
    outside = format_recommendation(recommend(results(outlet=0.048), "mass", evidence=EVIDENCE), "kg/s")
    assert outside[0].endswith("(± 40.0 %), outside the evidence") and "widened" in outside[1]
    assert outside[2].startswith("  evidence: DEM, mass flow, 5 points, RMS 10.0 %: synthetic")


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
