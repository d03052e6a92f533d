"""The discharge evidence (hopper.crosscheck.evidence): its DEM points are those of docs/crosscheck.md, the errors
without the size term reproduce the ones the sweeps printed there, and the package's table is what the command
regenerates."""
import re
from pathlib import Path

import pytest

from hopper.crosscheck import evidence
from hopper.errors import InvalidInput

DOCS = (Path(__file__).parents[2] / "docs" / "crosscheck.md").read_text(encoding="utf-8")
BLOCKS = [(command, body) for command, body in
          re.findall(r"<!-- measured: (hopper crosscheck .*?) -->\n(.*?)<!-- /measured -->", DOCS, re.S)
          if "--max-overlap" not in command]
"""The sweeps of docs/crosscheck.md that are evidence: all but the stiffness check, the discs again with stiffer
contacts (--max-overlap), which tests the DEM and would count those outlets twice."""


@pytest.fixture(scope="module")
def rows():
    return evidence.regenerate()


def _tables(body: str, outlets: bool) -> list[list[tuple]]:
    """The (half-angle, flow pattern, V/√(g D)) rows of one measured block as the docs print them: one table for a
    sweep over half-angles, one per outlet size (in increasing D/d) for a sweep over outlets."""
    ratio = r"([\d.]+) \| " if outlets else ""  # a sweep over outlets has a D/d column after the half-angle
    rows = re.findall(r"\| (\d+)° \| " + ratio + r"\d+ \| (?:\d/\d \| )?(mass|funnel) \| [\d. ±]+(?:\(s [\d.]+\) )?"
                      r"\| ([\d.]+) ± [\d.]+", body)  # an ensemble's table has a seeds column and the scatter (s …)
    if not outlets:
        return [[(float(t), pattern, float(v)) for t, pattern, v in rows]]
    return [[(float(t), pattern, float(v)) for t, r, pattern, v in rows if float(r) == size]
            for size in sorted({float(r) for _, r, _, _ in rows})]


def test_the_points_are_the_tables_of_docs_crosscheck():
    summaries = evidence.summaries_from_points()
    tables = [(table, body) for command, body in BLOCKS for table in _tables(body, "--outlets" in command)]
    assert len(summaries) == len(tables) and len(BLOCKS) >= 7
    for summary, (table, body) in zip(summaries, tables):
        assert [(p["half_angle"], p["flow_pattern"], round(p["dimensionless_discharge"], 3))  # as the tables print it
                for p in summary["points"]] == table
        phi, phi_w = re.search(r"φ = ([\d.]+) ± [\d.]+°, φ_w = ([\d.]+)", body).groups()
        assert {k: round(v, 2) for k, v in summary["material"].items()} == {"phi": float(phi), "phi_w": float(phi_w)}


def test_the_errors_are_those_the_sweeps_printed(rows):
    """Independent of this module: each sweep printed its models' RMS error, the older ones without the size term, the
    newer ones with it ("with the size term"), at the calibration's full precision; recomputed from the printed points
    and calibration they agree to 0.15 %."""
    expanded = [(command, body) for command, body in BLOCKS for _ in _tables(body, "--outlets" in command)]
    for (command, body), summary in zip(expanded, evidence.summaries_from_points()):
        if "--outlets" in command:  # it prints each model's error across D/d per half-angle, not per sweep
            continue
        printed = re.findall(r"\* (\w+) RMS ([\d.]+) %.*?mass flow(, with the size term)?", body)
        assert len(printed) >= 3
        for model, value, sized in printed:
            size = "on" if sized or model == "beverloo" else "off"
            ours = next(r["rms_relative_error"] for r in rows if r["source"] == summary["sweep"] and
                        r["flow_pattern"] == "mass" and r["model"] == model and r["size_term"] == size)
            assert ours == pytest.approx(float(value) / 100, abs=0.0015), (command, model)


def test_the_size_term_closes_most_of_the_continuum_models_gap_at_d_over_d_8(rows):
    """At D/d = 8 the factor (1 − 1.5/8)^(5/2) = 0.59 takes mcjs from 88 % too fast to within 15 % in the φ = 23.6°
    cone (the DEM evidence, docs/crosscheck.md)."""
    mcjs = {r["size_term"]: r["rms_relative_error"] for r in rows
            if r["model"] == "mcjs" and r["flow_pattern"] == "mass" and "-o cone3 " in r["source"]}
    assert mcjs["off"] > 0.8 and mcjs["on"] < 0.15


def test_the_package_table_is_what_the_command_regenerates(rows):
    stored = (Path(evidence.__file__).parents[1] / evidence.EVIDENCE_FILE).read_text(encoding="utf-8")
    assert stored == evidence.to_csv(rows)


def test_a_file_that_is_not_a_summary_is_refused(tmp_path):
    path = tmp_path / "summary.json"
    path.write_text('{"model": "dem"}')
    with pytest.raises(InvalidInput, match="not a `hopper crosscheck` summary"):
        evidence.read_summary(str(path))
    with pytest.raises(InvalidInput, match="not a readable"):
        evidence.read_summary(str(tmp_path / "missing.json"))


def test_the_package_points_go_round_through_their_csv():
    """points_csv writes what summaries_from_points reads: the package's DEM points come back the same."""
    from hopper.crosscheck import evidence

    sweeps = evidence.summaries_from_points()
    assert evidence.summaries_from_points(evidence.points_csv(sweeps)) == sweeps


def test_a_sweep_over_outlets_is_a_sweep_over_half_angles_per_outlet(tmp_path):
    """An outlet sweep's summary gives one evidence sweep per outlet size, each at its own D/d."""
    import json

    from hopper.crosscheck import evidence

    point = {"half_angle": 20.0, "dimensionless_discharge": 0.7, "dimensionless_discharge_error": 0.01,
             "flow_pattern": "mass", "source": "DEM"}
    summary = {"model": "crosscheck outlets", "scene": "s", "date": "today", "geometry": "cone",
               "material": {"phi": 25.0, "phi_w": 15.0}, "particle_diameter": 0.003, "outlets": [6.0, 8.0],
               "points": [{**point, "outlet_ratio": 6.0}, {**point, "outlet_ratio": 8.0, "dimensionless_discharge": 0.8}]}
    path = tmp_path / "summary.json"
    path.write_text(json.dumps(summary))
    six, eight = evidence.read_summary(str(path))
    assert six["outlet"] == pytest.approx(0.018) and eight["outlet"] == pytest.approx(0.024)
    assert [p["dimensionless_discharge"] for p in eight["points"]] == [0.8] and "D/d = 8" in eight["sweep"]
    rows = evidence.evidence_rows(six)
    assert rows and all(r["outlet_over_diameter"] == pytest.approx(6.0) for r in rows)
