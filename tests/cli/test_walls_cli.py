"""`hopper walls` and `hopper chart wall-stress`: output, JSON keys, and exit 2 with one stderr line on bad input."""
import json
import math

import pytest
from click.testing import CliRunner

from hopper.cli import main
from hopper.stress.walls import wall_loads


def _run(*args):
    return CliRunner().invoke(main, list(args))


def test_default_table_shows_heights_stresses_and_the_switch_stress():
    result = _run("walls")
    assert result.exit_code == 0, result.output
    out = result.stdout
    assert "height_m" in out and "sigma_n" in out and "tau_w" in out and "kPa" in out
    assert "switch stress" in out and "N_w" in out and "Jaky" in out
    rows = [line.split() for line in out.splitlines()]
    rows = [r for r in rows if len(r) == 8 and r[1] in ("hopper", "bin")]
    assert [r[1] for r in rows] == ["hopper"] * 11 + ["bin"] * 11
    assert float(rows[-1][2]) == 0.0  # Janssen: no pressure at the free surface
    assert all(r[2] == r[7] for r in rows[11:])  # the bin is Janssen's in every column, the filling one too
    assert "F_f" in out and "steep hopper" in out and "caveat: " not in out  # the default 20° cone is steep


def test_a_wedge_beyond_the_plane_flow_line_is_answered_with_its_caveat():
    """The wedge's radial field exists far beyond Jenike's plane-flow line, so the discharge profiles would pass for a
    mass-flow hopper's: the table says the hopper discharges in funnel flow there and that the filling load holds."""
    result = _run("walls", "--geometry", "wedge", "--half-angle", "60", "--phi", "30", "--phi-w", "20")
    assert result.exit_code == 0, result.output
    caveats = [line for line in result.stdout.splitlines() if line.startswith("caveat: ")]
    assert any("plane-flow" in c and "funnel flow" in c for c in caveats)
    assert any("shallow hopper" in c for c in caveats)


def test_a_frictionless_wall_has_no_janssen_asymptote_and_says_so():
    """φ_w = 0: z0 = A/(K μ U) and p_h(∞) = ρ_b g A/(μ U) are infinite (Janssen), so they are null with the reason;
    the rest of the answer stands: the bin's vertical stress is hydrostatic, ρ_b g h, under the hopper."""
    result = _run("walls", "--phi-w", "0", "--json")
    assert result.exit_code == 0, result.output
    d = json.loads(result.stdout)
    assert d["characteristic_depth"] is None and d["janssen_asymptote"] is None
    assert "frictionless" in d["janssen_asymptote_reason"]
    assert d["transition_vertical_stress"] == pytest.approx(1520.0 * 9.80665 * 0.6 / 1e3, rel=1e-12)
    text = _run("walls", "--phi-w", "0")
    assert text.exit_code == 0 and "no Janssen depth" in text.stdout


def test_json_has_the_required_keys_and_matches_the_api():
    result = _run("walls", "--json", "--rows", "4", "--geometry", "wedge", "--hopper-height", "0.25")
    assert result.exit_code == 0, result.output
    d = json.loads(result.stdout)
    for key in ("heights", "wall_normal_stress", "wall_shear_stress", "method", "switch_stress", "version"):
        assert key in d
    assert d["units"]["switch_stress"] == "kPa" and d["units"]["heights"] == "m"
    assert len(d["heights"]) == len(d["wall_normal_stress"]) == len(d["wall_shear_stress"]) == 8
    assert d["hopper_height"] == pytest.approx(0.25, rel=1e-12)
    outlet = 0.3 - 2 * 0.25 * math.tan(math.radians(20.0))
    api = wall_loads(25.0, 15.0, 20.0, "wedge", outlet, 0.3, 0.6, 1520.0, rows=4)
    assert d["switch_stress"] == pytest.approx(api.switch_stress_kpa, rel=1e-12)
    assert d["density"] == 1520.0 and d["geometry"] == "wedge" and d["bin_width"] == 0.3


def test_options_reach_the_model():
    d = json.loads(_run("walls", "--json", "--density", "800", "--lateral-ratio", "0.4", "--bin-diameter", "0.5",
                        "--outlet", "0.05", "--bin-height", "1").stdout)
    assert d["density"] == 800.0 and d["lateral_ratio"] == 0.4
    assert d["lateral_ratio_source"] == "given by the user"
    assert d["bin_diameter"] == 0.5 and d["outlet"] == 0.05 and d["bin_height"] == 1.0


@pytest.mark.parametrize("args, word", [
    (["--phi-w", "30"], "phi_w"),
    (["--phi", "nan"], "phi"),
    (["--half-angle", "-5"], "half_angle"),
    (["--density", "abc"], "density"),
    (["--outlet", "0.4"], "outlet"),
    (["--outlet", "0.02", "--hopper-height", "0.1"], "hopper-height"),
    (["--hopper-height", "2"], "hopper_height"),
    (["--rows", "1"], "rows"),
    (["--rows", "100000000"], "rows"),
    (["--bin-diameter", "1e308", "--outlet", "1e307"], "physical range"),
    (["--density", "1e308"], "density"),
    (["--geometry", "pyramid"], "geometry"),
    (["--phi", "40", "--phi-w", "20", "--half-angle", "31"], "mass-flow limit"),
])
def test_bad_input_exits_2_with_one_stderr_line(args, word, user_error):
    user_error(_run("walls", *args), word)


def test_chart_command_writes_a_png(tmp_path):
    out = tmp_path / "ws.png"
    result = _run("chart", "wall-stress", "--output", str(out), "--geometry", "wedge")
    assert result.exit_code == 0, result.output
    assert out.read_bytes()[:4] == b"\x89PNG" and out.stat().st_size > 10_000
    assert "switch stress" in result.stdout


def test_chart_command_bad_input_exits_2(tmp_path, user_error):
    user_error(_run("chart", "wall-stress", "--output", str(tmp_path / "x.png"), "--bin-height", "0"))
    assert not (tmp_path / "x.png").exists()
