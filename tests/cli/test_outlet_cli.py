"""`hopper outlet`, `hopper table flow-factor`, `hopper chart design|flow-function`, `hopper bench outlet`."""
import json

import pytest
from click.testing import CliRunner

from hopper.cli import main
from hopper.outlet.design import outlet_design
from hopper.outlet.flowfunction import FlowFunction

POINTS = "1:0.8,2:1.1,4:1.6,8:2.5"  # synthetic flow function, made for the test


def _run(*args):
    return CliRunner().invoke(main, list(args))


def test_outlet_json_has_the_issue_keys_and_matches_the_api():
    r = _run("outlet", "--phi", "40", "--phi-w", "20", "--flow-function", POINTS, "--json")
    assert r.exit_code == 0, r.output
    d = json.loads(r.stdout)
    for key in ("flow_factor", "critical_stress", "min_outlet", "rathole_diameter", "method", "sources"):
        assert key in d
    api = outlet_design(40.0, 20.0, 20.0, "cone", FlowFunction(points=((1, 0.8), (2, 1.1), (4, 1.6), (8, 2.5))))
    assert d["min_outlet"] == pytest.approx(api.min_outlet, rel=1e-12)
    assert d["rathole_diameter"] is None and d["rathole_diameter_reason"]
    assert d["units"]["critical_stress"] == "kPa" and d["units"]["min_outlet"] == "m"


def test_outlet_text_and_funnel_flow():
    r = _run("outlet", "--phi", "40", "--phi-w", "20", "--flow-function", POINTS)
    assert r.exit_code == 0 and "minimum outlet diameter" in r.stdout
    r = _run("outlet", "--phi", "40", "--phi-w", "20", "--half-angle", "35", "--flow-pattern", "funnel",
             "--flow-function", POINTS, "--bin-width", "2", "--bin-height", "3")
    assert r.exit_code == 0 and "rathole diameter" in r.stdout and "bin 2 m × 3 m (given)" in r.stdout
    assert "at least" in r.stdout  # Janssen's σ1 at the bottom of a 3 m bin lies beyond the last point, 8 kPa
    shallow = _run("outlet", "--phi", "40", "--phi-w", "20", "--half-angle", "35", "--flow-pattern", "funnel",
                   "--flow-function", POINTS, "--bin-width", "2", "--bin-height", "0.5")
    assert shallow.exit_code == 0 and "critical rathole diameter: 0." in shallow.stdout


def test_the_funnel_flow_design_needs_the_bin_and_echoes_it(user_error):
    """No 0.3 m × 0.6 m bin stands in for a missing one (it moved the rathole diameter from 0.47 to 0.63 m): the bin
    is required, echoed in the text and the JSON, and a rathole wider than the bin says what that means."""
    import json

    args = ["outlet", "--phi", "40", "--phi-w", "20", "--half-angle", "40", "--density", "1200", "--flow-pattern",
            "funnel", "--flow-function", "1:0.75,2:1.0,4:1.5,8:2.5,16:4.5"]
    user_error(_run(*args), "needs the bin's diameter and height")
    r = _run(*args, "--bin-width", "0.3", "--bin-height", "0.6", "--json")
    d = json.loads(r.stdout)
    assert d["bin_diameter"] == 0.3 and d["bin_height"] == 0.6 and d["rathole_phi_w"] == 20.0
    assert d["rathole_diameter"] > 0.3 and any("exceeds the bin's 0.3 m" in c for c in d["caveats"])
    wide = json.loads(_run(*args, "--bin-width", "2", "--bin-height", "0.6", "--json").stdout)
    assert not any("exceeds the bin" in c for c in wide["caveats"])


@pytest.mark.parametrize("args, word", [
    (["--flow-function", "2:1,1:0.5"], "increase strictly"),
    (["--flow-function", "1:-0.5,2:1"], "negative"),
    (["--flowability", "1"], "must exceed 1"),
    (["--flowability", "0.7"], "must exceed 1"),
    ([], "give the flow function"),
    (["--flow-function", POINTS, "--flowability", "3"], "give the flow function one way"),
    (["--phi", "40", "--phi-w", "20", "--half-angle", "31", "--flow-function", POINTS], "not defined there"),
    (["--flow-function", "1:0.5;2:1"], "flow_function"),
    (["--wall-friction", "1:20,1:25", "--flow-function", POINTS], "increase strictly"),
    (["--phi-w", "39", "--wall-friction", "1:20,10:35", "--flowability", "4"], "--phi-w 39 and --wall-friction"),
    (["--phi-w", "20", "--wall-friction", "1:20,10:35", "--flowability", "4"], "give the wall friction one way"),
])
def test_bad_input_exits_2_with_one_line(args, word, user_error):
    user_error(_run("outlet", *args), word)


def test_flow_factor_table_matches_the_api():
    r = _run("table", "flow-factor", "--phi", "40", "--half-angle", "10:20:10", "--phi-w", "0:10:10", "--json")
    d = json.loads(r.stdout)
    from hopper.outlet.arching import flow_factor

    assert d["values"][1][1] == pytest.approx(flow_factor(40.0, 10.0, 20.0).flow_factor, rel=1e-12)


def test_charts_write_pngs(tmp_path):
    r = _run("chart", "design", "--phi", "40", "--half-angle", "2:40:2", "--phi-w", "0:30:3", "-o",
             str(tmp_path / "d.png"))
    assert r.exit_code == 0, r.output
    assert (tmp_path / "d.png").read_bytes()[:4] == b"\x89PNG"
    r = _run("chart", "flow-function", "--phi", "40", "--phi-w", "20", "--flow-function", POINTS, "-o",
             str(tmp_path / "f.png"), "--json")
    assert r.exit_code == 0 and json.loads(r.stdout)["critical_stress"] > 0


def test_bench_outlet_error_falls_with_the_tolerance():
    from hopper.bench.outlet import run_outlet_bench

    result = run_outlet_bench(repeats=1, cases=[(40.0, 20.0, 20.0, "cone"), (40.0, 20.0, 30.0, "wedge")],
                              tolerances=(1e-6, 1e-10), chart=False)
    errors = [r["max_error"] for r in result["results"]]
    assert errors[0] > errors[1] and errors[1] < 1e-8 and result["time_after_field"] < 1e-3


def test_a_design_chart_over_its_work_is_one_line_and_exit_2(tmp_path, user_error, monkeypatch):
    """A 98,890-cell wedge chart, under the old cap of 100,000 cells, took over 130 s: refused before any cell."""
    from hopper.outlet import arching

    monkeypatch.setattr(arching, "flow_factor_grid", lambda *a: pytest.fail("a cell was computed"))
    user_error(_run("chart", "design", "--geometry", "wedge", "--phi", "30", "--half-angle", "0.1:89.9:0.1",
                    "--phi-w", "0:10.9:0.1", "-o", str(tmp_path / "d.png")), "98,890 cells")
    assert not (tmp_path / "d.png").exists()
