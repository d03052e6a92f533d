"""Which engine runs each sweep point (hopper.crosscheck.engines): the choice by size, its refusals, the engine each
point is handed, and a point run in LAMMPS measured as the in-house engine's are."""
import pathlib

import pytest

from hopper.crosscheck import points, sweep
from hopper.crosscheck.engines import EngineChoice, choose
from hopper.dem.lammps import LammpsMissing
from hopper.dem.measure import read_fields_csv
from hopper.dem.scene import scene_from_dict
from hopper.dem.simulate import DemRunFailed
from hopper.errors import InvalidInput

EXAMPLES = pathlib.Path(__file__).parents[2] / "examples"
CALIBRATION = str(pathlib.Path(__file__).parent / "data" / "crosscheck-wedge-quick-calibration.json")


def test_auto_takes_lammps_only_for_large_points_and_several_ranks():
    assert EngineChoice().for_scene(10**6) == ("hopper", 1)
    assert EngineChoice("lammps", 2).for_scene(10) == ("lammps", 2)
    assert EngineChoice("auto", 1, 100).for_scene(10**6) == ("hopper", 1)  # one rank: the in-house engine is faster
    auto = EngineChoice("auto", 4, 100)
    assert auto.for_scene(100) == ("hopper", 1) and auto.for_scene(101) == ("lammps", 4)
    assert "LAMMPS on 4 MPI ranks above 100 particles" in auto.describe()


@pytest.mark.parametrize("args, says", [
    (("nope",), "choose one of"), (("hopper", 2), "--np 2: the in-house engine"), (("lammps", 0), "--np 0"),
    (("auto", 2, -1), "--lammps-above -1"), (("hopper", True), "--np True"),
])
def test_bad_choices_are_refused(args, says):
    with pytest.raises(InvalidInput, match=says):
        choose(*args)


def test_without_lammps_lammps_is_refused_and_auto_runs_in_house(monkeypatch):
    import hopper.dem.lammps

    monkeypatch.setattr(hopper.dem.lammps, "available", lambda: False)
    with pytest.raises(LammpsMissing, match="pip install 'hopper\\[lammps\\]'"):
        choose("lammps")
    said = []
    assert choose("auto", 2, 10, said.append) == EngineChoice("hopper", 1, 10)
    assert "LAMMPS is not installed" in said[0]


def test_each_point_is_handed_the_engine_its_size_takes(tmp_path, monkeypatch):
    """In a sweep with `auto`, the wider half-angle (more particles) goes to LAMMPS with the ranks, the other to the
    in-house engine; the engine is named in the summary."""
    calls = {}

    def fake(scene_data, checkpoint, engine="hopper", ranks=1):
        calls[scene_data["hopper"]["half_angle"]] = (scene_data["particles"]["count"], engine, ranks)
        raise DemRunFailed("not run in this test")

    monkeypatch.setattr(sweep.points, "run_point", fake)
    counts = {t: sweep.scenes.at_half_angle(sweep.base_scene(str(EXAMPLES / "crosscheck-wedge.toml"), True), t,
                                            0.8).count for t in (15.0, 35.0)}
    choice = EngineChoice("auto", 2, (counts[15.0] + counts[35.0]) // 2)
    summary = sweep.run_sweep(str(EXAMPLES / "crosscheck-wedge.toml"), [15.0, 35.0], str(tmp_path / "out"), jobs=1,
                              quick=True, calibration_file=CALIBRATION, engines=choice)
    assert calls[15.0][1:] == ("hopper", 1) and calls[35.0][1:] == ("lammps", 2)
    assert summary["engine"] == choice.describe()


@pytest.mark.slow
@pytest.mark.lammps
def test_a_point_run_in_lammps_is_measured_and_named(tmp_path):
    """A quick swept point in LAMMPS gives the same record as an in-house run would: a rate, an index, a flow
    pattern, the fields (for the velocity profile), and the engine in its source."""
    data = sweep.base_scene(str(EXAMPLES / "crosscheck-wedge.toml"), True).to_dict()
    for table in ("contact", "wall_contact"):  # LAMMPS's rolling damping is absolute: none with unequal discs
        data.setdefault(table, {})["rolling_damping_ratio"] = 0.0
    scene = sweep.scenes.at_half_angle(scene_from_dict(data), 20.0, 0.8)
    out = points.run_point(scene.to_dict(), str(tmp_path / "20_seed1.checkpoint.npz"), "lammps", 1)
    rec = points.record(scene, out["dem"], 0.3, out["engine"])
    assert "LAMMPS engine on 1 MPI rank" in rec["source"] and (tmp_path / "20_seed1.lmp").exists()
    assert rec["dimensionless_discharge"] > 0 and rec["flow_pattern"] in ("mass", "funnel")
    assert len(points.velocity_profile(scene, read_fields_csv(out["fields_csv"]))["theta"]) >= 2
