"""`hopper kinematic`, `hopper chart kinematic` and `hopper bench kinematic`: output, JSON, exit 2 on bad input."""
import json

import numpy as np
import pytest
from click.testing import CliRunner

import hopper
from hopper import defaults
from hopper.cli import main
from hopper.flow.kinematic import solve_kinematic

B_OPT = ["--b-coefficient", "0.005"]


def _run(*args):
    return CliRunner().invoke(main, list(args))


def test_default_table_reports_the_field_and_its_accuracy():
    result = _run("kinematic", *B_OPT, "--cells", "60", "--steps", "60")
    assert result.exit_code == 0, result.output
    out = result.stdout
    assert "Nedderman" in out and "v/Q" in out and "plug velocity" in out and "reaches the wall" in out
    assert "flux drift" in out and "exact series" in out
    rows = [line.split() for line in out.splitlines()]
    rows = [r for r in rows if len(r) == 6 and r[0].replace(".", "").isdigit()]
    assert len(rows) == 11 and float(rows[0][0]) == 0.0 and float(rows[-1][0]) == pytest.approx(0.6)
    centre = [float(r[1]) for r in rows]
    assert all(a > b for a, b in zip(centre, centre[1:]))  # the centre-line velocity falls with height


def test_json_matches_the_api_and_carries_the_version_and_units():
    args = ["--geometry", "wedge", "--bin-width", "0.2", "--outlet", "0.02", "--height", "0.4",
            "--flow-rate", "2e-3", "--cells", "50", "--steps", "80", "--rows", "5"]
    result = _run("kinematic", *B_OPT, *args, "--json")
    assert result.exit_code == 0, result.output
    d = json.loads(result.stdout)
    api = solve_kinematic("wedge", 0.2, 0.02, 0.4, 0.005, 2e-3, cells=50, steps=80)
    assert d["version"] == hopper.__version__ and d["model"] == api.model
    assert d["units"]["flow_rate"] == "m²/s" and d["units"]["velocity"] == "m/s"
    assert api.wall_contact_height_m is not None  # resolved: 80 steps put it 17 steps above the outlet
    assert d["wall_contact_height"] == pytest.approx(api.wall_contact_height_m, rel=1e-12)
    assert len(d["z"]) == 5 and np.asarray(d["velocity"]).shape == (5, 50)
    assert np.allclose(d["velocity"][-1], api.velocity_m_s[-1], rtol=1e-12)
    assert d["diagnostics"]["flux_drift"] < 1e-12


def test_options_reach_the_model():
    d = json.loads(_run("kinematic", *B_OPT, "--json", "--outlet-condition", "point", "--scheme", "implicit",
                        "--stagnant-fraction", "0.05", "--cells", "30", "--steps", "10", "--geometry",
                        "cone").stdout)
    assert d["outlet_condition"] == "point" and d["scheme"] == "implicit" and d["stagnant_fraction"] == 0.05
    assert d["geometry"] == "cone" and d["virtual_origin"] == pytest.approx(defaults.OUTLET**2 / (32 * 0.005))
    assert d["units"]["velocity"] == "1/m²" and d["flow_rate"] == 1.0  # per unit flow rate


@pytest.mark.parametrize("args, word", [
    ([], "b-coefficient"),
    (B_OPT + ["--outlet", "0.5"], "outlet"),
    (B_OPT + ["--height", "-1"], "height"),
    (["--b-coefficient", "0"], "b_coefficient"),
    (["--b-coefficient", "nan"], "b_coefficient"),
    (B_OPT + ["--flow-rate", "-2"], "flow_rate"),
    (B_OPT + ["--cells", "2"], "cells"),
    (B_OPT + ["--steps", "0"], "steps"),
    (B_OPT + ["--stagnant-fraction", "2"], "stagnant_fraction"),
    (B_OPT + ["--geometry", "pyramid"], "geometry"),
    (B_OPT + ["--bin-width", "abc"], "bin-width"),
    (["--b-coefficient", "1e308"], "b_coefficient"),
    (B_OPT + ["--bin-diameter", "1e308", "--outlet", "1e307"], "physical range"),
    (B_OPT + ["--flow-rate", "1e308"], "flow_rate"),
    (B_OPT + ["--cells", "100000000"], "cells"),
    (B_OPT + ["--cells", "100000", "--steps", "1000"], "grid points"),
    (B_OPT + ["--geometry", "axisymmetric"], "geometry"),
])
def test_bad_input_exits_2_with_one_stderr_line(args, word, user_error):
    user_error(_run("kinematic", *args), word)


def test_chart_writes_a_png(tmp_path):
    out = tmp_path / "k.png"
    result = _run("chart", "kinematic", *B_OPT, "--output", str(out), "--cells", "40", "--steps", "40")
    assert result.exit_code == 0, result.output
    assert out.read_bytes()[:4] == b"\x89PNG" and out.stat().st_size > 20_000
    assert "meets the wall" in result.stdout


def test_chart_bad_input_exits_2_and_writes_nothing(tmp_path, user_error):
    out = tmp_path / "k.png"
    user_error(_run("chart", "kinematic", *B_OPT, "--output", str(out), "--bin-width", "0"))
    assert not out.exists()


def test_bench_prints_a_work_precision_table_with_orders():
    result = _run("bench", "kinematic", "--geometry", "wedge", "--cells", "50", "--cells", "100", "--steps", "10",
                  "--steps", "20", "--fipy-max-steps", "10", "--repeats", "1", "--json")
    assert result.exit_code == 0, result.output
    rows = json.loads(result.stdout)["results"]
    assert {(r["scheme"], r["solver"]) for r in rows} == {
        ("implicit", "factorised"), ("implicit", "fipy"), ("crank-nicolson", "factorised"), ("crank-nicolson", "fipy")}
    cn = {(r["cells"], r["steps"]): r for r in rows if r["scheme"] == "crank-nicolson" and r["solver"] == "factorised"}
    assert cn[100, 20]["order"] == pytest.approx(2.0, abs=0.15) and cn[50, 10]["order"] is None
    fipy = [r for r in rows if r["solver"] == "fipy"]
    assert all(r["steps"] == 10 for r in fipy) and all(r["median_time"] > 0 for r in rows)
    text = _run("bench", "kinematic", "--cells", "20", "--steps", "5", "--fipy-max-steps", "0", "--repeats", "1")
    assert text.exit_code == 0 and "median_ms" in text.stdout and "point sink" in text.stdout
