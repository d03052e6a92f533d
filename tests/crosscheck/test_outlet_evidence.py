"""The outlet sweeps among the package's DEM points (hopper.crosscheck.outlet_evidence): grouped back into sweeps
from their per-outlet labels, Beverloo's C and k recovered from exact points of its form, and the package's fits the
same as each sweep printed in docs/crosscheck.md from its unrounded points."""
import json
import re
from pathlib import Path

import pytest
from click.testing import CliRunner

from hopper.cli import main
from hopper.crosscheck import evidence, outlet_evidence
from hopper.crosscheck.evidence import POINT_COLUMNS

DOCS = (Path(__file__).parents[2] / "docs" / "crosscheck.md").read_text(encoding="utf-8")


def _csv(rows: list[tuple]) -> str:
    return "\n".join([",".join(POINT_COLUMNS), *(",".join(f'"{c}"' if isinstance(c, str) and "," in c else str(c)
                                                          for c in row) for row in rows)]) + "\n"


def test_exact_beverloo_points_are_one_sweep_per_label_and_give_back_c_and_k():
    """Two half-angles of an outlet sweep whose points lie on V/√(g D) = C_∞ (1 − k/R)^(5/2) exactly (errors 1e-4),
    beside a sweep over half-angles that is left out: one row per half-angle, C_∞ and k to 1e-5, χ² ≈ 0."""
    d, truth = 0.003, {20.0: (1.05, 1.3), 30.0: (0.9, 1.6)}
    rows = [("hopper crosscheck a half-angle sweep (2026-12-21)", "cone", 24.0, 15.0, 0.024, d, 20, 0.7, 0.01, "mass")]
    for t, (c, k) in truth.items():
        for r in (6, 8, 12, 16, 24):
            v = c * (1 - k / r) ** 2.5
            rows.append((f"hopper crosscheck an outlet sweep (2026-12-21, 3 seeds), D/d = {r}", "cone", 24.0, 15.0,
                         r * d, d, t, f"{v:.9f}", 1e-4, "mass" if t == 20.0 else "funnel"))
    sweeps = outlet_evidence.outlet_sweeps(evidence.summaries_from_points(_csv(rows)))
    assert [s["sweep"] for s in sweeps] == ["hopper crosscheck an outlet sweep (2026-12-21, 3 seeds)"]
    fitted = outlet_evidence.fit_rows(sweeps)
    assert [row["half_angle"] for row in fitted] == [20.0, 30.0]
    for row in fitted:
        c, k = truth[row["half_angle"]]
        assert row["c_infinity"] == pytest.approx(c, rel=1e-5) and row["beverloo_k"] == pytest.approx(k, rel=1e-5)
        assert row["reduced_chi_squared"] == pytest.approx(0.0, abs=1e-3)
        assert [p["outlet_ratio"] for p in row["points"]] == [6, 8, 12, 16, 24]
    table = outlet_evidence.points_table(fitted)
    last = " | ".join(f"{c * (1 - k / 24) ** 2.5:.3f} ± 0.000" for c, k in truth.values())
    assert table.count("\n") == 1 + 5 and table.endswith(f"| 24 | {last} f |")  # header, rule, five D/d


def test_the_package_s_fits_are_those_the_sweeps_printed():
    """Independent of this module's grouping: each outlet sweep of docs/crosscheck.md printed its fit per half-angle
    from its unrounded points ("20° (mass flow): C_∞ = 1.057 ± 0.006, k = 1.28 ± 0.03"); refitted from the package's
    points (six significant figures) they agree to the last printed digit, within one unit of it."""
    printed = {}
    for command, body in re.findall(r"<!-- measured: (hopper crosscheck [^\n]*--outlets[^\n]*) -->\n(.*?)<!-- /measured -->",
                                    DOCS, re.S):
        if "--max-overlap" in command:  # the stiffness check, not in the package's points
            continue
        phi = float(re.search(r"φ = ([\d.]+) ±", body).group(1))
        for t, c, ce, k, ke in re.findall(r"\* (\d+)° \([^)]*flow\): C_∞ = ([\d.]+) ± ([\d.]+), k = ([\d.]+) ± ([\d.]+)",
                                          body):
            printed[(round(phi, 1), float(t))] = tuple(map(float, (c, ce, k, ke)))
    fitted = outlet_evidence.fit_rows(outlet_evidence.outlet_sweeps(evidence.summaries_from_points()))
    assert len(fitted) == len(printed) >= 7
    for row in fitted:
        c, ce, k, ke = printed[(round(row["phi"], 1), row["half_angle"])]
        assert row["c_infinity"] == pytest.approx(c, abs=1e-3) and row["c_infinity_error"] == pytest.approx(ce, abs=1e-3)
        assert row["beverloo_k"] == pytest.approx(k, abs=1e-2) and row["beverloo_k_error"] == pytest.approx(ke, abs=1e-2)


def test_the_command_prints_the_tables_and_its_json_follows_the_vocabulary(json_vocabulary):
    text = CliRunner().invoke(main, ["discharge-evidence", "--fits"])
    assert text.exit_code == 0, text.output
    fitted = outlet_evidence.fit_rows(outlet_evidence.outlet_sweeps(evidence.summaries_from_points()))
    assert text.stdout.strip() == outlet_evidence.markdown(fitted)
    assert "DEM results of this project's contact model, not measurements" in text.stdout
    data = CliRunner().invoke(main, ["discharge-evidence", "--fits", "--json"])
    assert data.exit_code == 0, data.output
    json_vocabulary(json.loads(data.stdout))
