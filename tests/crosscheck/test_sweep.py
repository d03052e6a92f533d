"""`hopper crosscheck` end to end on a tiny sweep (a few hundred discs, two half-angles), resume, bad input."""
import json
import pathlib
import shutil

import pytest
from click.testing import CliRunner

from hopper.charts.crosscheck import save_sweep_charts
from hopper.cli import main
from hopper.crosscheck import ensemble, points, scenes, sweep
from hopper.dem.simulate import Simulation
from hopper.errors import InvalidInput
from hopper.flow.measured import read_points

EXAMPLES = pathlib.Path(__file__).parent.parent.parent / "examples"
SCENE = str(EXAMPLES / "crosscheck-wedge.toml")
ANGLES = [15.0, 35.0]
#: A regression fixture, not a measurement: the quick calibration of SCENE's material exactly as hopper computed it
#: (sweep._calibrate(sweep.base_scene(SCENE, True), True, ...), 2026-12-20), so that the sweep tests need not spend
#: the minutes of a calibration; the calibration itself is tested in tests/dem/test_calibrate.py.
CALIBRATION = str(pathlib.Path(__file__).parent / "data" / "crosscheck-wedge-quick-calibration.json")


@pytest.fixture(scope="module")
def tiny(tmp_path_factory):
    """The whole pipeline once from the saved calibration: two DEM points in two worker processes, the outputs."""
    out = tmp_path_factory.mktemp("sweep") / "out"
    summary = sweep.run_sweep(SCENE, ANGLES, str(out), jobs=2, quick=True, calibration_file=CALIBRATION,
                              charts=save_sweep_charts)
    return out, summary


def test_the_summary_compares_theory_and_dem_like_with_like(tiny):
    """Every mass-flow point: the DEM's index beside the index the radial field at the calibrated φ, φ_w predicts
    over the same bands (recomputed here from hopper.crosscheck.profiles), and the DEM's velocity profile, 1 on the
    axis, with its RMS difference from the field's f(θ)/f(0); nothing else is called DEM minus theory."""
    import math

    from hopper.crosscheck.profiles import field_index
    from hopper.stress.radial import solve_radial_field

    _, summary = tiny
    m, geometry = summary["material"], summary["geometry"]
    mass = [p for p in summary["points"] if p["flow_pattern"] == "mass"]
    rows = summary["field_comparison"]
    assert mass and [r["half_angle"] for r in rows] == [p["half_angle"] for p in mass]
    for row, p in zip(rows, mass):
        field = solve_radial_field(m["phi"], m["phi_w"], p["half_angle"], geometry)
        expected = field_index(field.velocity, 1 if geometry == "cone" else 0, math.radians(p["half_angle"]),
                               summary["outlet"], summary["converging_height"], 2.0 * summary["particle_diameter"])
        assert row["field_index"] == pytest.approx(expected) and 0.0 < expected < 1.0
        assert row["index_difference"] == pytest.approx(p["mass_flow_index"] - expected)
        profile = p["velocity_profile"]
        assert 0.0 < profile["theta_reference"] < p["half_angle"] and len(profile["theta"]) >= 2
        assert row["profile_rms_difference"] >= 0.0 and row["profile_rms_difference_reason"] is None
    ft = summary["field_transition"]  # the DEM's criterion applied to the field, on a 1° grid of the swept range
    values = [field_index(solve_radial_field(m["phi"], m["phi_w"], t, geometry).velocity, 1 if geometry == "cone"
                          else 0, math.radians(t), summary["outlet"], summary["converging_height"],
                          2.0 * summary["particle_diameter"]) for t in (15.0, 35.0)]
    if values[1] >= summary["mass_flow_threshold"]:
        assert ft["transition_angle"] is None and "mass flow up to the largest half-angle, 35°" in ft["transition_reason"]
    else:
        assert 15.0 <= ft["transition_angle"] <= 35.0


def test_tiny_sweep_writes_every_output(tiny):
    out, summary = tiny
    for name in ("sweep.json", "calibration.json", "points.csv", "summary.json", "index.png", "discharge.png",
                 "fields.png", "profiles.png"):
        assert (out / name).stat().st_size > 0, name
    for t in ("15", "35"):
        assert (out / "points" / f"{t}_seed1.json").exists() and (out / "fields" / f"{t}_seed1.csv").exists()
        assert not (out / "points" / f"{t}_seed1.checkpoint.npz").exists()
    assert json.loads((out / "summary.json").read_text()) == json.loads(json.dumps(summary))
    m = summary["material"]
    assert 0 < m["phi_w"] < m["phi"] < 45 and m["phi_error"] > 0
    assert summary["geometry"] == "wedge" and summary["theory"]["mass_flow_limit"] is None
    assert "plane-flow" in summary["theory"]["mass_flow_limit_reason"]
    pts = summary["points"]
    assert [p["half_angle"] for p in pts] == ANGLES
    assert pts[1]["particles"] > pts[0]["particles"]  # the same fill height in a wider wedge
    for p in pts:
        assert p["dimensionless_discharge"] > 0 and p["flow_pattern"] in ("mass", "funnel")
        assert p["source"].startswith("DEM")
    back = read_points(out / "points.csv")
    assert [b.half_angle_deg for b in back] == ANGLES


def _timeless(data):
    """`data` without its wall times (nested dicts and lists)."""
    if isinstance(data, dict):
        return {k: _timeless(v) for k, v in data.items() if k != "wall_time"}
    return [_timeless(v) for v in data] if isinstance(data, list) else data


def _killed_at_35(out, tmp_path, state_of: float) -> tuple[pathlib.Path, pathlib.Path]:
    """A copy of the finished sweep whose 35° point was killed mid-run: its result gone, and in its place a
    checkpoint of the scene swept to `state_of` degrees a few thousand steps in. Returns (copy, checkpoint)."""
    copy = tmp_path / "out"
    shutil.copytree(out, copy)
    (copy / "points" / "35_seed1.json").unlink()
    calibration = json.loads((copy / "calibration.json").read_text())
    scene = scenes.at_half_angle(sweep.base_scene(SCENE, True), state_of, calibration["solid_fraction"])
    checkpoint = copy / "points" / "35_seed1.checkpoint.npz"
    assert Simulation(scene).run(checkpoint=str(checkpoint), stop_after_steps=3000) is None
    assert checkpoint.exists()
    return copy, checkpoint


def test_a_killed_sweep_resumes_to_the_same_points(tiny, tmp_path, monkeypatch):
    """A copy of the finished sweep with one point lost mid-run (its result gone, a checkpoint left where a kill
    would have left it): the rerun recalibrates nothing, runs only that point, from the checkpoint, and gives the
    same points.csv."""
    out, summary = tiny
    copy, checkpoint = _killed_at_35(out, tmp_path, 35.0)
    monkeypatch.setattr(sweep, "_calibrate", lambda *a: pytest.fail("calibrated again"))
    calls = []
    run_point = sweep.points.run_point
    monkeypatch.setattr(sweep.points, "run_point", lambda *a: calls.append(a) or run_point(*a))
    again = sweep.run_sweep(SCENE, ANGLES, str(copy), jobs=1, quick=True, calibration_file=CALIBRATION)
    assert len(calls) == 1 and not checkpoint.exists()
    assert (copy / "points.csv").read_text() == (out / "points.csv").read_text()
    assert _timeless(again["points"]) == _timeless(json.loads(json.dumps(summary["points"])))


def test_without_a_calibration_file_the_sweep_calibrates_once_and_keeps_it(tiny, tmp_path, monkeypatch):
    """A sweep given no calibration calibrates the base scene's material (quick protocol with --quick) once, writes
    it to calibration.json and sweeps with it: here the saved one stands in for the calibration, so the points
    already run are the same scenes and are kept."""
    out, summary = tiny
    copy = tmp_path / "out"
    shutil.copytree(out, copy)
    (copy / "calibration.json").unlink()
    recorded = json.loads((copy / "sweep.json").read_text())  # the same sweep, as run without --calibration
    recorded["identity"]["calibration"] = None
    (copy / "sweep.json").write_text(json.dumps(recorded))
    saved = json.loads(pathlib.Path(CALIBRATION).read_text())
    calls = []
    monkeypatch.setattr(sweep, "_calibrate", lambda *a: calls.append(a) or dict(saved))
    again = sweep.run_sweep(SCENE, ANGLES, str(copy), jobs=1, quick=True)
    assert len(calls) == 1 and calls[0][0] == sweep.base_scene(SCENE, True) and calls[0][1] is True
    assert json.loads((copy / "calibration.json").read_text()) == saved
    assert json.loads((copy / "sweep.json").read_text())["identity"]["calibration"] is None
    assert again["material"] == summary["material"]
    assert (copy / "points.csv").read_text() == (out / "points.csv").read_text()


def test_another_scene_in_the_same_directory_is_refused(tiny, tmp_path):
    out, _ = tiny
    copy = tmp_path / "out"
    shutil.copytree(out, copy)
    with pytest.raises(InvalidInput, match="another scene"):
        sweep.run_sweep(str(EXAMPLES / "crosscheck-cone.toml"), ANGLES, str(copy), quick=True)


def test_cli_with_a_given_calibration(tiny, tmp_path, json_vocabulary, monkeypatch):
    """The command with a calibration from a file: the text, then the same run again as JSON in the one
    vocabulary (resumed: nothing is run twice); its messages as on a terminal."""
    from hopper.cli import progress
    monkeypatch.setattr(progress, "shown", lambda as_json: True)
    out, _ = tiny
    args = ["crosscheck", SCENE, "--half-angles", "25", "--quick", "--jobs", "1", "--calibration",
            str(out / "calibration.json"), "-o", str(tmp_path / "o")]
    r = CliRunner().invoke(main, args)
    assert r.exit_code == 0, r.output
    assert "DEM transition" in r.stdout and "25°" in r.stdout and "1 done before" not in r.stderr
    r = CliRunner().invoke(main, [*args, "--json"])
    assert r.exit_code == 0, r.output
    assert "1 runs, 1 done before, 0 to run" in r.stderr
    document = json.loads(r.stdout)
    json_vocabulary(document)
    assert document["points"][0]["half_angle"] == 25.0


@pytest.mark.parametrize("args, says", [
    (["--half-angles", "40:10:5"], "stop >= start"),
    (["--half-angles", "80:95:5"], "between 0 and 90"),
    (["--half-angles", "nan"], "finite"),
    (["--half-angles", "20", "--jobs", "0"], "--jobs 0"),
    (["--half-angles", "20", "--max-overlap", "0.005"], "--max-overlap: only with --outlets"),
    (["--half-angles", "20", "--max-particle-steps", "4e11"], "--max-particle-steps: only with --outlets"),
    (["--half-angles", "20", "--outlets", "6,8,12", "--max-particle-steps", "1e9"], "must be at least 1e+11"),
    (["--half-angles", "20", "--outlets", "24,32,40", "--max-overlap", "0.02"], "at most 0.01"),
])
def test_bad_input_one_line_exit_2(args, says, tmp_path, user_error):
    user_error(CliRunner().invoke(main, ["crosscheck", SCENE, *args, "-o", str(tmp_path / "o")]), says)


def test_a_scene_without_a_hopper_is_refused(tmp_path, user_error):
    bin_scene = tmp_path / "bin.toml"
    text = (EXAMPLES / "crosscheck-wedge.toml").read_text()
    text = text.replace("half_angle = 20.0", "half_angle = 90.0\nwidth = 0.2").replace("height = 0.1 ", "# ")
    bin_scene.write_text(text)
    user_error(CliRunner().invoke(main, ["crosscheck", str(bin_scene), "--half-angles", "20", "-o",
                                         str(tmp_path / "o")]), "flat-bottomed bin")


def test_a_checkpoint_of_another_scene_is_not_used(tiny, tmp_path):
    """A stale checkpoint where a point's would be (another scene's: here the 15° point's state at 35°) is set
    aside with a note, and the point is run from the start to the same result."""
    out, _ = tiny
    copy, _ = _killed_at_35(out, tmp_path, 15.0)
    said = []
    sweep.run_sweep(SCENE, ANGLES, str(copy), jobs=1, quick=True, calibration_file=CALIBRATION, progress=said.append)
    assert any("not used" in line and "run from the start" in line for line in said), said
    assert (copy / "points.csv").read_text() == (out / "points.csv").read_text()


@pytest.mark.parametrize("change, says", [({"solid_fraction": 0.0}, "solid_fraction = 0"),
                                          ({"phi_w": -1.0}, "phi_w = -1"), ({"phi_w": None}, "phi_w is missing"),
                                          ({"bulk_density": 1e308}, "bulk_density = 1e+308 kg/m³ is outside its "
                                                                    "physical range")])
def test_a_bad_calibration_file_is_refused_before_anything_runs(change, says, tmp_path, user_error):
    good = {"phi": 20.0, "phi_error": 0.5, "phi_w": 10.0, "phi_w_error": 0.1, "solid_fraction": 0.8,
            "bulk_density": 2000.0}
    path = tmp_path / "cal.json"
    path.write_text(json.dumps({k: v for k, v in {**good, **change}.items() if v is not None}))
    out = tmp_path / "o"
    user_error(CliRunner().invoke(main, ["crosscheck", SCENE, "--half-angles", "20", "--calibration", str(path),
                                         "-o", str(out)]), says)
    assert not (out / "sweep.json").exists()  # nothing kept that a corrected rerun would trip over


def test_a_damaged_sweep_directory_is_refused(tmp_path, user_error):
    out = tmp_path / "o"
    out.mkdir()
    (out / "sweep.json").write_text("{}")
    user_error(CliRunner().invoke(main, ["crosscheck", SCENE, "--half-angles", "20", "-o", str(out)]),
               "another scene")


def test_a_failed_point_is_kept_with_its_reason_and_the_others_stay(tiny, tmp_path, monkeypatch):
    from hopper.dem.simulate import DemRunFailed

    out, _ = tiny
    copy = tmp_path / "out"
    shutil.copytree(out, copy)
    (copy / "points" / "35_seed1.json").unlink()

    def fails(*args):
        raise DemRunFailed("particles passed through the walls")

    monkeypatch.setattr(sweep.points, "run_point", fails)
    summary = sweep.run_sweep(SCENE, ANGLES, str(copy), jobs=1, quick=True, calibration_file=CALIBRATION)
    failed = summary["points"][1]
    assert failed["half_angle"] == 35.0 and failed["status"] == "failed" and "through the walls" in failed["reason"]
    assert failed["dimensionless_discharge"] is None and failed["flow_pattern"] == "undetermined"
    assert summary["points"][0]["dimensionless_discharge"] > 0
    assert not (copy / "points" / "35_seed1.json").exists()  # a rerun tries it again
    assert [p.half_angle_deg for p in read_points(copy / "points.csv")] == [15.0]


def test_every_null_of_the_summary_differences_and_model_errors_has_its_reason(nulls_without_reason):
    """No DEM transition (every point failed) and no point to score: each difference and each model error is null
    with its reason; a wedge has no Arnold-McLean form, and that is the reason where the DEM gives a transition."""


    base = sweep.base_scene(SCENE, False)
    calibration = {"phi": 30.0, "phi_error": 0.5, "phi_w": 12.0, "phi_w_error": 0.3, "solid_fraction": 0.8,
                   "bulk_density": 2000.0}
    failed = [{**points.failed_record(scenes.at_half_angle(base, t, 0.8), "stopped"), "seed": 1} for t in ANGLES]
    summary = sweep.summarise(base, calibration, [ensemble.point([r], 0.3) for r in failed], 0.3, False)
    for part in ("transition_differences", "model_errors"):
        assert nulls_without_reason(summary[part]) == [], part
    assert summary["transition_differences"]["mass_flow_limit"] is None
    assert "no DEM transition" in summary["transition_differences"]["mass_flow_limit_reason"]
    assert all(s["rms_relative_error"] is None for s in summary["model_errors"].values())
    crossing = [{**r, "mass_flow_index": i, "flow_pattern": p} for r, i, p in zip(failed, (0.6, 0.1),
                                                                                   ("mass", "funnel"))]
    diffs = sweep.summarise(base, calibration, [ensemble.point([r], 0.3) for r in crossing], 0.3,
                            False)["transition_differences"]
    assert diffs["arnold_mclean"] is None and "cones only" in diffs["arnold_mclean_reason"]
    assert nulls_without_reason(diffs) == []


def _rerun_saved(monkeypatch, copy) -> list:
    """run_point replaced by the saved DEM result of the same point (no DEM run); returns the calls."""
    calls = []

    def run_point(scene_data, checkpoint, engine="hopper", ranks=1):
        key = pathlib.Path(checkpoint).name.replace(".checkpoint.npz", "")
        calls.append(key)
        saved = json.loads((copy / "saved" / f"{key}.json").read_text())
        return {"dem": saved["dem"], "fields_csv": None, "note": "", "engine": sweep.points.HOPPER_ENGINE}
    monkeypatch.setattr(sweep.points, "run_point", run_point)
    return calls


@pytest.mark.parametrize("damage", [
    lambda text: text[: len(text) // 2],  # truncated (a ValueError blocked the whole resume)
    lambda text: text.replace('"mass_flow_index": ', '"mass_flow_index": NaN, "was": ', 1),  # NaN into summary.json
    lambda text: text.replace('"flow_pattern":', '"flow_pattern_was":', 1),  # a key missing (KeyError)
    lambda text: text.replace('"wall_time": ', '"wall_time": "long", "was": ', 1),  # a text for a number (TypeError)
])
def test_a_damaged_point_file_is_run_again_with_a_note(tiny, tmp_path, monkeypatch, damage):
    out, _ = tiny
    copy = tmp_path / "out"
    shutil.copytree(out, copy)
    shutil.copytree(out / "points", copy / "saved")
    point = copy / "points" / "15_seed1.json"
    point.write_text(damage(point.read_text()))
    calls = _rerun_saved(monkeypatch, copy)
    said = []
    summary = sweep.run_sweep(SCENE, ANGLES, str(copy), jobs=1, quick=True, progress=said.append,
                              calibration_file=CALIBRATION)
    assert calls == ["15_seed1"] and any("15_seed1.json" in line and "run again" in line for line in said), said
    assert (copy / "points.csv").read_text() == (out / "points.csv").read_text()
    saved = json.loads(point.read_text())["record"]  # the summary adds the profile from the point's fields
    member = summary["points"][0]["members"][0]
    assert {**saved, "velocity_profile": member["velocity_profile"]} == member


def test_a_nan_in_the_summary_is_refused_before_anything_is_written(tiny, tmp_path, monkeypatch):
    from hopper.errors import NonFiniteResult
    out, _ = tiny
    copy = tmp_path / "out"
    shutil.copytree(out, copy)
    before = {name: (copy / name).read_bytes() for name in ("points.csv", "summary.json")}
    summarise = sweep.summarise
    monkeypatch.setattr(sweep, "summarise", lambda *a: {**summarise(*a), "outlet": float("nan")})
    with pytest.raises(NonFiniteResult):
        sweep.run_sweep(SCENE, ANGLES, str(copy), jobs=1, quick=True, calibration_file=CALIBRATION)
    assert {name: (copy / name).read_bytes() for name in before} == before


@pytest.mark.parametrize("make, says", [
    (lambda o: (o / "index.png").write_bytes(b"the user's own chart"), "no sweep"),
    (lambda o: (o / "sweep.json").write_text('{"ident'), "cannot be read as JSON"),
    (lambda o: ((o / "sweep.json").write_text("{}"), (o / "points").write_text("")), "points/"),
])
def test_a_directory_that_is_not_this_sweep_is_refused_and_left_alone(tmp_path, user_error, make, says):
    out = tmp_path / "o"
    out.mkdir()
    make(out)
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    user_error(CliRunner().invoke(main, ["crosscheck", SCENE, "--half-angles", "20", "-o", str(out)]), says)
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before


def test_points_that_is_a_file_is_one_line_not_a_file_exists_error(tiny, tmp_path, user_error):
    out, _ = tiny
    copy = tmp_path / "out"
    shutil.copytree(out, copy)
    shutil.rmtree(copy / "fields")
    (copy / "fields").write_text("")
    user_error(CliRunner().invoke(main, ["crosscheck", SCENE, "--half-angles", "15", "--quick", "--calibration",
                                         CALIBRATION, "-o", str(copy)]), "fields/")


def test_outputs_never_replace_an_input(tmp_path, user_error):
    """A scene saved as the sweep's summary.json (or a calibration as its calibration.json) in the output."""
    out = tmp_path / "o"
    out.mkdir()
    (out / "sweep.json").write_text("{}")
    scene = out / "summary.json"
    shutil.copy(SCENE, scene)
    text = scene.read_bytes()
    user_error(CliRunner().invoke(main, ["crosscheck", str(scene), "--half-angles", "20", "-o", str(out)]),
               "is the input")
    assert scene.read_bytes() == text


def test_off_a_terminal_a_sweep_says_nothing_on_stderr(tiny, tmp_path):
    out, _ = tiny
    r = CliRunner().invoke(main, ["crosscheck", SCENE, "--half-angles", "15:35:20", "--quick", "--calibration",
                                  CALIBRATION, "-o", str(shutil.copytree(out, tmp_path / "out"))])
    assert r.exit_code == 0 and r.stderr == "" and "DEM transition" in r.stdout


def test_ctrl_c_in_the_sweep_calibration_is_one_line_and_exit_130(tmp_path):
    """SIGINT while the sweep calibrates its material (numba's SystemError before, an internal error)."""
    import signal
    import subprocess
    import sys
    import time
    proc = subprocess.Popen([sys.executable, "-c", "from hopper.cli import run; run()", "crosscheck", SCENE,
                             "--half-angles", "20", "--quick", "--jobs", "1", "-o", str(tmp_path / "o")],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        time.sleep(8.0)
        assert proc.poll() is None, proc.communicate()
        proc.send_signal(signal.SIGINT)
        out, err = proc.communicate(timeout=120)
    finally:
        proc.kill()
    assert (proc.returncode, out) == (130, "")
    assert err.splitlines() == [f"hopper: interrupted; run the same command to resume (finished points are in "
                                f"{tmp_path / 'o'})"]


def test_the_summary_names_the_points_without_a_flow_pattern_and_compares_none_of_them():
    """A clogged point (and a failed one) carry no flow pattern: the summary lists them with their status, the text
    says they are left out of the transition, and no like-with-like row is made for them."""
    from hopper.crosscheck.text import format_summary


    base = sweep.base_scene(SCENE, False)
    calibration = {"phi": 30.0, "phi_error": 0.5, "phi_w": 12.0, "phi_w_error": 0.3, "solid_fraction": 0.8,
                   "bulk_density": 2000.0}
    failed = [{**points.failed_record(scenes.at_half_angle(base, t, 0.8), "stopped"), "seed": 1} for t in ANGLES]
    clogged = {**failed[1], "flow_pattern": None, "status": "clogged", "flow_pattern_reason": "clogged: arch"}
    summary = sweep.summarise(base, calibration, [ensemble.point([r], 0.3) for r in (failed[0], clogged)], 0.3, False)
    assert [(p["half_angle"], p["status"]) for p in summary["without_flow_pattern"]] == [(15.0, "failed"),
                                                                                        (35.0, "clogged")]
    assert summary["points"][1]["flow_pattern"] is None and summary["points"][0]["flow_pattern"] == "undetermined"
    assert summary["field_comparison"] == []
    text = format_summary({**summary, "wall_time": 1.0, "machine": "this machine", "date": "today"}, "out")
    assert "35° seed 1 (clogged)" in text and "left out of the means and the transition" in text


def test_a_damaged_fields_file_leaves_the_point_without_a_profile_and_says_so(tiny, tmp_path):
    out, summary = tiny
    copy = tmp_path / "out"
    shutil.copytree(out, copy)
    (copy / "fields" / "15_seed1.csv").write_text("r_m,h_m,solid_fraction\n0.1,oops\n")
    said = []
    again = sweep.run_sweep(SCENE, ANGLES, str(copy), jobs=1, quick=True,
                            calibration_file=CALIBRATION, progress=said.append)
    assert again["points"][0]["velocity_profile"] is None and again["points"][1]["velocity_profile"] is not None
    assert any("15_seed1.csv" in line and "damaged" in line for line in said), said
    assert again["points"][0]["mass_flow_index"] == summary["points"][0]["mass_flow_index"]


def test_a_wedge_sweep_puts_the_dem_beside_jenike_s_plane_flow_chart():
    """Inside the charts (φ = 40°, φ_w = 20°) the summary reads Jenike's plane-flow boundary with its error and
    figures, and the DEM's transition minus it; outside them (φ = 17°) the chart's reason."""
    from hopper.stress.jenike_chart import chart_limit

    base = sweep.base_scene(SCENE, False)
    calibration = {"phi": 40.0, "phi_error": 0.5, "phi_w": 20.0, "phi_w_error": 0.3, "solid_fraction": 0.8,
                   "bulk_density": 2000.0}
    rows = [{**points.failed_record(scenes.at_half_angle(base, t, 0.8), "stopped"), "seed": 1, "flow_pattern": p,
             "mass_flow_index": i} for t, i, p in ((15.0, 0.6, "mass"), (35.0, 0.1, "funnel"))]
    summary = sweep.summarise(base, calibration, [ensemble.point([r], 0.3) for r in rows], 0.3, False)
    chart = chart_limit(40.0, 20.0, "wedge")
    th = summary["theory"]
    assert th["chart_limit"] == chart.critical_half_angle and th["chart_limit_error"] == chart.error > 0
    assert th["chart_limit_sources"] and all("Fig. 10." in s for s in th["chart_limit_sources"])
    dem = summary["dem_transition"]["transition_angle"]
    assert summary["transition_differences"]["chart_limit"] == pytest.approx(dem - chart.critical_half_angle)
    low = sweep.summarise(base, {**calibration, "phi": 17.0, "phi_w": 15.0},
                          [ensemble.point([r], 0.3) for r in rows], 0.3, False)
    assert low["theory"]["chart_limit"] is None and "φ = 17°" in low["theory"]["chart_limit_reason"]
