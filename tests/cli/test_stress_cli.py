"""`hopper stress`, `hopper critical-angle` and the one-line error contract (hopper/cli/stress.py, app.py)."""
import json
import math
import subprocess
import sys

import pytest
from click.testing import CliRunner

import hopper
from hopper.cli import main
from hopper import critical_half_angle, solve_radial_field
from hopper.stress.jenike_chart import chart_limit

#: the CLI prints what the API computes (a consistency check, not a pinned number)
LIMIT_40_20 = f"{critical_half_angle(40, 20):.2f}°"


def invoke(*args):
    return CliRunner().invoke(main, list(args))


def test_default_case_is_glass_beads_in_a_20_degree_cone():
    r = invoke("stress", "--json")
    assert r.exit_code == 0, r.output
    data = json.loads(r.output)
    f = solve_radial_field(25, 15, 20, "cone")
    assert data["s_axis"] == pytest.approx(f.s_axis, rel=1e-12)
    assert data["wall_normal"] == pytest.approx(f.wall_normal, rel=1e-12)
    assert data["wall_shear"] == pytest.approx(f.wall_normal * math.tan(math.radians(15)), rel=1e-9)
    assert data["geometry"] == "cone" and data["phi"] == 25 and data["version"] == hopper.__version__


def test_text_output_is_readable():
    r = invoke("stress", "--phi", "40", "--phi-w", "20", "--half-angle", "20")
    assert r.exit_code == 0
    assert "wall normal stress" in r.output and "mass-flow limit" in r.output and LIMIT_40_20 in r.output


def test_wedge_json():
    r = invoke("stress", "--geometry", "wedge", "--phi", "40", "--phi-w", "20", "--half-angle", "40", "--json")
    data = json.loads(r.output)
    assert data["wall_normal"] == pytest.approx(solve_radial_field(40, 20, 40, "wedge").wall_normal, rel=1e-12)


def test_critical_angle_json():
    r = invoke("critical-angle", "--phi", "40", "--phi-w", "20", "--json")
    data = json.loads(r.output)
    assert data["critical_half_angle"] == pytest.approx(critical_half_angle(40, 20), abs=1e-9)
    assert 0 <= data["critical_half_angle"] - data["arnold_mclean"] < 0.35  # tests/stress/test_limits.py AM_GAP
    assert data["units"]["critical_half_angle"] == "deg"


def test_critical_angle_wedge_reads_jenikes_plane_flow_chart(json_vocabulary):
    """The wedge's limit is the chart's (Schulze Fig. 10.41 at φ = 40°), with its error and figure."""
    r = invoke("critical-angle", "--geometry", "wedge", "--phi", "40", "--phi-w", "20", "--json")
    assert r.exit_code == 0
    data = json.loads(r.output)
    chart = chart_limit(40, 20, "wedge")
    assert data["critical_half_angle"] == chart.critical_half_angle and data["model"] == "jenike_chart"
    assert data["critical_half_angle_error"] == pytest.approx(chart.error) and 0 < chart.error < 1
    assert data["sources"] == ["Schulze, Powders and Bulk Solids, Fig. 10.41, pixel-read"]
    assert data["units"]["critical_half_angle_error"] == "deg"
    json_vocabulary(data)


def test_critical_angle_wedge_outside_the_chart_is_null_with_the_charts_range():
    data = json.loads(invoke("critical-angle", "--geometry", "wedge", "--phi", "40", "--phi-w", "38", "--json").output)
    assert data["critical_half_angle"] is None and "37.06" in data["reason"]


def test_critical_angle_cone_gives_the_chart_beside_the_radial_field():
    data = json.loads(invoke("critical-angle", "--phi", "40", "--phi-w", "20", "--json").output)
    assert data["chart"]["critical_half_angle"] == chart_limit(40, 20, "cone").critical_half_angle
    data = json.loads(invoke("critical-angle", "--phi", "20", "--phi-w", "10", "--json").output)
    assert data["chart"] is None and data["chart_reason"]


def test_critical_angle_cone_gives_the_criteria_spread_design_reads():
    """Found in review: at φ = 25°, φ_w = 15° the headline existence limit (46.5°) lies 6° above Jenike's chart and
    Arnold–McLean, and only `hopper design` said so. The spread of the criteria is printed, from their smallest
    value, which the JSON gives as `limit_spread`, equal to the smallest and largest of the printed criteria."""
    r = invoke("critical-angle", "--phi", "25", "--phi-w", "15", "--json")
    data = json.loads(r.output)
    lo, hi = data["limit_spread"]
    assert lo == pytest.approx(data["arnold_mclean"]) and hi == pytest.approx(data["critical_half_angle"])
    assert hi - lo > 6.0
    text = invoke("critical-angle", "--phi", "25", "--phi-w", "15").output
    assert f"every criterion gives mass flow below {lo:.2f}°" in text


def test_stress_gives_a_wedge_jenikes_plane_flow_line_and_a_cone_the_criteria_spread():
    """Found in review: `hopper stress` gave a wedge no mass-flow limit at all (its radial field has none), and a cone
    at φ = 25° 'inside' its existence limit at 46°, 6° above the other criteria."""
    wedge = json.loads(invoke("stress", "--geometry", "wedge", "--phi", "40", "--phi-w", "20", "--half-angle", "60",
                              "--json").output)
    limit = chart_limit(40, 20, "wedge").critical_half_angle
    assert wedge["mass_flow_limit"] == limit and wedge["margin"] == pytest.approx(limit - 60)
    assert "beyond it: funnel flow" in invoke("stress", "--geometry", "wedge", "--phi", "40", "--phi-w", "20",
                                              "--half-angle", "60").output
    edge = json.loads(invoke("stress", "--geometry", "wedge", "--phi", "40", "--phi-w", "30", "--half-angle", "20.5",
                             "--json").output)
    assert abs(edge["margin"]) <= edge["mass_flow_limit_error"]  # 0.17° beyond 20.3° ± 0.34°: uncertain, not funnel
    assert "uncertain" in invoke("stress", "--geometry", "wedge", "--phi", "40", "--phi-w", "30", "--half-angle",
                                 "20.5").output
    assert "uncertain" in invoke("stress", "--half-angle", "46").output
    assert "uncertain" not in invoke("stress", "--half-angle", "30").output


@pytest.mark.parametrize("args, needle", [
    (["stress", "--phi", "30", "--phi-w", "30"], "phi_w"),
    (["stress", "--phi", "30", "--phi-w", "35"], "phi_w"),
    (["stress", "--phi", "nan"], "phi"),
    (["stress", "--phi", "abc"], "phi"),
    (["stress", "--half-angle", "-3"], "half_angle"),
    (["stress", "--half-angle", "95"], "half_angle"),
    (["stress", "--phi", "40", "--phi-w", "20", "--half-angle", "31"], "exceeds the mass-flow limit " + LIMIT_40_20),
    (["stress", "--rows", "100000000"], "rows"),
    (["stress", "--rtol", "0"], "rtol"),
    (["stress", "--geometry", "pyramid"], "geometry"),
    (["critical-angle", "--phi-w", "-2"], "phi_w"),
    (["critical-angle", "--phi", "inf"], "phi"),
])
def test_bad_input_exits_2_with_one_line(args, needle, user_error):
    user_error(CliRunner().invoke(main, args), needle)


def test_console_script_one_line_on_stderr():
    """The real entry point, in a subprocess: stderr has exactly one line and status is 2."""
    p = subprocess.run([sys.executable, "-c", "from hopper.cli import run; run()", "stress", "--phi", "40",
                        "--phi-w", "20", "--half-angle", "31"], capture_output=True, text=True)
    assert p.returncode == 2
    assert p.stderr.strip() == ("hopper: error: no radial stress field: half-angle 31° exceeds the mass-flow limit "
                                f"{LIMIT_40_20} (φ = 40°, φ_w = 20°, cone)")
    assert p.stdout == ""


@pytest.mark.parametrize("args", [(), ("--geometry", "wedge"), ("--half-angle", "45")])
def test_every_null_in_the_json_has_its_reason(args):
    """A null is an answer only with its reason beside it (`key_reason`): the velocity that does not vanish, the
    wedge's missing plane-flow limit; where the velocity does vanish (45°: ψ reaches 135°), the angle is given."""
    d = json.loads(invoke("stress", "--json", *args).stdout)
    nulls = [k for k, v in d.items() if v is None and k != "margin"]  # margin: null with mass_flow_limit, same reason
    assert all(d.get(k + "_reason") for k in nulls)
    assert ("velocity_zero_angle" in nulls) == (args != ("--half-angle", "45"))
    if d["mass_flow_limit"] is None:
        assert d["margin"] is None and d["mass_flow_limit_reason"]


def test_critical_angle_as_the_wall_approaches_the_material_is_one_line_and_exit_2(monkeypatch, user_error):
    """φ_w = 29.99999° at φ = 30° took over 130 s in the bisection: where the descent search declines (forced here)
    the bisection stops at its evaluation budget (a small one here)."""
    from hopper.stress import limits

    monkeypatch.setattr(limits, "MAX_LIMIT_EVALUATIONS", 200_000)
    monkeypatch.setattr(limits, "descent_limit", lambda *a: None)
    limits.existence_limit.cache_clear()
    try:
        user_error(invoke("critical-angle", "--phi", "30", "--phi-w", "29.99999"), "evaluations of the field equations")
    finally:
        limits.existence_limit.cache_clear()
