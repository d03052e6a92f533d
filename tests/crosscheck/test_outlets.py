"""The sweep over outlet sizes: the outlet lists it takes, the scenes keep their heights in outlet diameters, and a
tiny sweep end to end (the fit itself: tests/crosscheck/test_beverloo_fit.py)."""
import json
import pathlib

import pytest

from hopper.crosscheck import outlets, scenes, sweep
from hopper.errors import InvalidInput

HERE = pathlib.Path(__file__).parent
SCENE = str(HERE.parent.parent / "examples" / "crosscheck-wedge.toml")
#: the saved quick calibration of SCENE's material (a regression fixture: see tests/crosscheck/test_sweep.py)
CALIBRATION = str(HERE / "data" / "crosscheck-wedge-quick-calibration.json")


@pytest.mark.parametrize("given, says", [([6, 8], "at least 3"), ([1.0, 6, 8], "more than 1"),
                                         ([6, 8, float("nan")], "not an outlet")])
def test_bad_outlet_lists_are_refused(given, says):
    with pytest.raises(InvalidInput, match=says):
        outlets.check_outlets(given)


def test_a_swept_outlet_keeps_the_heights_in_outlet_diameters():
    base = sweep.base_scene(SCENE, False)
    nu = 0.81
    h_f = scenes.fill_height(base, nu)
    for ratio in (6.0, 16.0):
        sc = scenes.at_outlet(base, ratio, 25.0, nu)
        assert sc.outlet / sc.diameter == pytest.approx(ratio)
        assert sc.height / sc.outlet == pytest.approx(base.height / base.outlet)
        assert scenes.fill_height(sc, nu) / sc.outlet == pytest.approx(h_f / base.outlet, rel=0.02)  # whole discs


def test_a_tiny_sweep_over_outlets_fits_each_half_angle(tmp_path, json_vocabulary):
    summary = outlets.run_outlet_sweep(SCENE, [25.0], [6.0, 8.0, 10.0], str(tmp_path / "o"), jobs=2, quick=True,
                                       calibration_file=CALIBRATION)
    assert [p["outlet_ratio"] for p in summary["points"]] == [6.0, 8.0, 10.0]
    assert summary["points"][0]["particles"] < summary["points"][2]["particles"]
    (fit,) = summary["fits"]
    assert fit["half_angle"] == 25.0 and fit["exponent"] == 1.5
    assert (fit["c_infinity"] is not None and fit["c_infinity"] > 0) or fit["fit_reason"]
    rows = (tmp_path / "o" / "points.csv").read_text().splitlines()
    assert rows[0].startswith("half_angle_deg,outlet_ratio") and len(rows) == 4
    for model, scores in fit["model_errors"].items():  # each model against the points at their own D/d
        assert set(scores) == {"off", "on"} and scores["on"]["points_scored"] in (0, 3)
    from click.testing import CliRunner

    from hopper.cli import main
    r = CliRunner().invoke(main, ["crosscheck", SCENE, "--half-angles", "25", "--outlets", "6,8,10", "--quick",
                                  "--calibration", CALIBRATION, "-o", str(tmp_path / "o"), "--json"])
    assert r.exit_code == 0, r.output  # resumed: nothing run again
    json_vocabulary(__import__("json").loads(r.stdout))
    with pytest.raises(InvalidInput, match="--outlets"):  # the same directory with other outlets
        outlets.run_outlet_sweep(SCENE, [25.0], [6.0, 8.0, 12.0], str(tmp_path / "o"), quick=True,
                                 calibration_file=CALIBRATION)
    with pytest.raises(InvalidInput, match="other options"):  # ... or another --max-overlap
        outlets.run_outlet_sweep(SCENE, [25.0], [6.0, 8.0, 10.0], str(tmp_path / "o"), quick=True,
                                 calibration_file=CALIBRATION, max_overlap=0.001)
    manifest = tmp_path / "o" / "sweep.json"  # a directory written before --max-overlap and --max-particle-steps
    old = json.loads(manifest.read_text())
    for key in ("max_overlap", "max_particle_steps"):
        del old["identity"][key]
    manifest.write_text(json.dumps(old))
    outlets.run_outlet_sweep(SCENE, [25.0], [6.0, 8.0, 10.0], str(tmp_path / "o"), quick=True,
                             calibration_file=CALIBRATION)  # resumed with their defaults
    with pytest.raises(InvalidInput, match="other options"):
        outlets.run_outlet_sweep(SCENE, [25.0], [6.0, 8.0, 10.0], str(tmp_path / "o"), quick=True,
                                 calibration_file=CALIBRATION, max_overlap=0.005)
    for p in summary["points"]:  # none needed here
        assert (p["contact_stiffness"], p["wall_contact_stiffness"]) == (summary["contact_stiffness"],
                                                                         summary["wall_contact_stiffness"])


def test_outlet_sizes_that_would_share_a_file_are_refused():
    with pytest.raises(InvalidInput, match="six significant figures"):
        outlets.check_outlets([8.0, 8.0000001, 12.0])


def test_a_sweep_over_outlets_warns_of_clogging_per_outlet(tmp_path, monkeypatch):
    """Found in review: the warning looked only at the base scene's outlet (8 d), not at a swept 4 d."""
    import json

    cone = str(HERE.parent.parent / "examples" / "crosscheck-cone.toml")
    said = []
    monkeypatch.setattr(sweep, "run_all", lambda *a, **k: (_ for _ in ()).throw(KeyboardInterrupt))
    calibration = tmp_path / "cal.json"
    calibration.write_text(json.dumps({"phi": 23.6, "phi_error": 0.3, "phi_w": 14.8, "phi_w_error": 0.1,
                                       "solid_fraction": 0.58, "bulk_density": 1450.0}))
    with pytest.raises(KeyboardInterrupt):
        outlets.run_outlet_sweep(cone, [20.0], [4.0, 6.0, 8.0], str(tmp_path / "o"), quick=True,
                                 calibration_file=str(calibration), progress=said.append)
    warned = [line for line in said if "warning" in line]
    assert len(warned) == 1 and "4 particle diameters" in warned[0]
