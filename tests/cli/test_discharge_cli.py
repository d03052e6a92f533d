"""`hopper discharge`: JSON shape, --model all, models that do not apply, and bad input (exit 2, one line)."""
import json

import pytest
from click.testing import CliRunner

from hopper.cli import main

KEYS = ("dimensionless_discharge", "mass_flow_rate", "volumetric_flow_rate", "model")


def run(*args):
    return CliRunner().invoke(main, ["discharge", *args])


def test_one_model_json():
    result = run("--outlet", "0.05", "--model", "mcjs", "--json")
    assert result.exit_code == 0
    data = json.loads(result.output)
    assert all(k in data for k in KEYS) and data["model"] == "mcjs" and data["dimensionless_discharge"] > 0
    assert data["phi"] == 25.0 and data["half_angle"] == 20.0 and data["units"]["mass_flow_rate"] == "kg/s"
    assert data["annulus_k"] == 1.5 and "k = 1.5" in data["size_term"]  # the default particle diameter, 2.3 mm


def test_default_is_the_recommended_rate_with_its_band_and_the_models_beside_it():
    """Without --model: the recommended rate leads; the default glass beads (20°, D/d = 21.7) lie inside the DEM
    evidence (the cone swept across D/d = 6–24 at 20°), so the band is the covering evidence's error. An outlet of
    0.1 m (D/d = 43.5) lies outside it by D/d only, which the result says by dimension, with a wider band."""
    result = run("--json")
    assert result.exit_code == 0, result.output
    data = json.loads(result.output)
    rec = data["recommended"]
    assert rec["model"] in {r["model"] for r in data["results"] if r["applies"]}
    lo, hi = rec["mass_flow_rate_band"]
    assert lo < rec["mass_flow_rate"] < hi and rec["relative_error"] > 0
    assert rec["covered"] and rec["relative_error"] == rec["evidence"][0]["rms_relative_error"]
    assert rec["evidence"][0]["kind"] == "DEM" and data["flow_pattern"] == "mass"
    assert data["units"]["mass_flow_rate_band"] == "kg/s"
    text = run().output
    assert text.startswith(f"recommended: {rec['model']}") and "outside the evidence" not in text
    assert "error (RMS vs DEM)" in text and "size term: effective outlet D − k·d with k = 1.5" in text
    wide = json.loads(run("--outlet", "0.1", "--json").output)["recommended"]
    assert not wide["covered"] and [o.split(" (")[0] for o in wide["outside"]] == ["D/d = 43.5"]
    assert wide["relative_error"] > wide["evidence"][0]["rms_relative_error"]
    assert "outside the evidence" in run("--outlet", "0.1").output


def test_inside_the_evidence_and_a_users_k():
    """The φ = 35.5° DEM cone at D/d = 8 is covered (Johanson, 9.1 % RMS, docs/crosscheck.md); a k of 1.2 is not
    the evidence's, and the rate of every continuum model follows the k given."""
    args = ("--phi", "35.45", "--phi-w", "16.7", "--outlet", "0.024", "--particle-diameter", "0.003", "--json")
    covered = json.loads(run(*args).output)["recommended"]
    assert covered["covered"] and covered["model"] == "johanson" and covered["outside"] == []
    own = json.loads(run(*args, "--annulus-k", "1.2").output)
    assert not own["recommended"]["covered"] and own["recommended"]["outside"] == ["k = 1.2 (evidence k = 1.5)"]
    assert all(r["annulus_k"] == 1.2 for r in own["results"])
    assert run(*args, "--annulus-k", "-1").exit_code == 2


def test_the_evidence_table_command(tmp_path):
    out = tmp_path / "evidence.csv"
    result = CliRunner().invoke(main, ["discharge-evidence", "--markdown", "-o", str(out)])
    assert result.exit_code == 0, result.output
    from hopper.crosscheck.evidence import markdown, regenerate

    assert result.output.rstrip("\n") == markdown(regenerate())  # the package's evidence, as the table
    assert "| cone φ = 23.6°, φ_w = 14.8°, 10°–35°, D/d = 8 | mass | mcjs |" in result.output
    labels = [tuple(line.split("|")[1:4]) for line in result.output.splitlines()[2:]]
    assert len(set(labels)) == len(labels)  # each row names its sweep: no two rows read alike
    assert out.read_text().startswith("geometry,flow_pattern,phi")


def test_all_models_are_listed_and_non_applicable_models_say_so():
    result = run("--outlet", "0.05", "--model", "all", "--half-angle", "50", "--json")
    assert result.exit_code == 0
    data = {d["model"]: d for d in json.loads(result.output)["results"]}
    assert set(data) == {"mcjs", "hourglass", "johanson", "beverloo"}
    assert data["mcjs"]["dimensionless_discharge"] is None and "mass-flow limit" in data["mcjs"]["reason"]
    assert data["beverloo"]["dimensionless_discharge"] > 0  # the default particle diameter, 2.3 mm
    assert data["hourglass"]["dimensionless_discharge"] > 0


@pytest.mark.parametrize("model", ["beverloo", "all", "recommended"])
def test_no_rate_is_no_answer(model):
    """Found in review: a hopper no model gives a rate for printed "recommended: none" and exited 0, where
    `hopper --help` promises 2 for no answer: now one line naming the models and why, exit 2."""
    result = run("--outlet", "0.05", "--model", model, "--particle-diameter", "0.05", "--json")
    assert result.exit_code == 2 and result.stdout == ""
    line = result.stderr.strip()
    assert "\n" not in line and line.startswith("hopper: error: no discharge rate: ")
    assert "beverloo" in line and "not wider than k·d" in line


def test_wedge_rates_are_per_metre_and_text_output():
    result = run("--geometry", "wedge", "--outlet", "0.03", "--model", "all", "--particle-diameter", "0.002")
    assert result.exit_code == 0
    assert "per metre of slot" in result.output and "V/√(g B)" in result.output and "kg/(s·m)" in result.output


@pytest.mark.parametrize("args", [
    ["--outlet", "-0.05"],
    ["--outlet", "0.05", "--phi-w", "40"],
    ["--outlet", "0.05", "--half-angle", "0"],
    ["--outlet", "0.05", "--model", "nope"],
    ["--outlet", "1e308"],
    ["--outlet", "1e200", "--model", "hourglass"],
    ["--density", "1e308"],
])
def test_bad_input_exits_2_with_one_line(args, user_error):
    user_error(run(*args))


def test_bench_reports_every_model_with_its_difference_from_mcjs(tmp_path):
    points = tmp_path / "points.csv"
    points.write_text("half_angle_deg,dimensionless_discharge,source\n20,1.0,synthetic (made in this test)\n")
    result = CliRunner().invoke(main, ["bench", "discharge", "--repeats", "1", "--half-angle", "20", "--points",
                                       str(points), "--table-half-angle", "10:20:10", "--table-phi-w", "10:15:5",
                                       "--json"])
    assert result.exit_code == 0, result.output
    data = json.loads(result.output)
    models = {m["model"]: m for m in data["models"]}
    assert models["mcjs"]["difference_from_mcjs"] == [0.0]
    mcjs, hourglass = models["mcjs"]["values"][0], models["hourglass"]["values"][0]
    assert models["hourglass"]["difference_from_mcjs"][0] == pytest.approx((hourglass - mcjs) / mcjs)
    assert models["mcjs"]["score"]["rms_relative_error"] == pytest.approx(abs(mcjs - 1.0))
    assert models["beverloo"]["values"][0] > 0          # the default particle diameter, 2.3 mm
    assert data["table_cells"] == 4 and data["table_time"] > 0 and data["units"]["table_time"] == "s"


def test_discharge_evidence_into_a_missing_folder_is_one_line(tmp_path, user_error):
    """Found by tests/cli/test_fuzz_cli.py: an output in a folder that does not exist was a FileNotFoundError."""
    for option in ("--output", "--points-out"):
        user_error(CliRunner().invoke(main, ["discharge-evidence", option, str(tmp_path / "missing" / "x.csv")]),
                   option)


def test_an_atomic_write_into_a_missing_folder_is_invalid_input(tmp_path):
    from hopper.errors import InvalidInput
    from hopper.files import write_text

    with pytest.raises(InvalidInput, match="No such file"):
        write_text(tmp_path / "missing" / "x.txt", "text", "output")
