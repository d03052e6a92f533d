"""A swept point: V/√(g D) from the DEM rate, points.csv read back by `hopper chart discharge --points`."""
import math
import pathlib

import pytest
from click.testing import CliRunner

from hopper import __version__
from hopper.cli import main
from hopper.crosscheck import points
from hopper.dem.scene import load_scene
from hopper.flow.measured import read_points

EXAMPLES = pathlib.Path(__file__).parent.parent.parent / "examples"


def _dem(rate=0.1, error=0.002, nu=0.6, mfi=0.5, mfi_error=0.02):
    return {"mass_flow_rate": rate, "mass_flow_rate_error": error, "bulk_solid_fraction": nu, "status": "measured",
            "reason": "", "flow_pattern_metric": mfi, "flow_pattern_metric_error": mfi_error,
            "flow_pattern_reason": "", "wall_time": 1.0, "steps": 10, "run_end": "the hopper emptied"}


@pytest.mark.parametrize("name", ["crosscheck-cone.toml", "crosscheck-wedge.toml", "crosscheck-slot.toml"])
def test_dimensionless_discharge_recovers_the_outlet_velocity(name):
    """A rate W = ν ρ_s V A_o for a chosen V gives back V/√(g D), with the rate's relative error."""
    scene = load_scene(EXAMPLES / name)
    velocity, nu = 0.31, 0.6
    area = scene.outlet if scene.plane_flow else math.pi * scene.outlet**2 / 4  # a slot's A_o = B per metre
    rate = nu * scene.density * velocity * area
    rec = points.record(scene, _dem(rate=rate, error=0.02 * rate, nu=nu), 0.3)
    expected = velocity / math.sqrt(scene.gravity * scene.outlet)
    assert rec["dimensionless_discharge"] == pytest.approx(expected, rel=1e-12)
    assert rec["dimensionless_discharge_error"] == pytest.approx(0.02 * expected, rel=1e-12)
    assert rec["flow_pattern"] == "mass" and rec["reason"] == ""


def test_a_point_without_a_rate_or_index_says_why():
    scene = load_scene(EXAMPLES / "crosscheck-cone.toml")
    dem = {**_dem(), "mass_flow_rate": None, "mass_flow_rate_error": None, "status": "stalled",
           "reason": "nothing left", "flow_pattern_metric": None, "flow_pattern_reason": "no samples"}
    rec = points.record(scene, dem, 0.3)
    assert rec["dimensionless_discharge"] is None and rec["flow_pattern"] is None
    assert "stalled" in rec["reason"] and rec["flow_pattern_reason"].startswith("stalled")
    rec = points.record(scene, {**_dem(), "flow_pattern_metric": None, "flow_pattern_reason": "no samples"}, 0.3)
    assert rec["flow_pattern"] == "undetermined" and "no samples" in rec["reason"]


def test_a_point_whose_fill_had_not_settled_is_kept_and_says_so():
    """A DEM result opened before its fill settled (hopper.dem.simulate) keeps its rate, and the point's reason says
    so; one that settled, or of an older run that did not record it, says nothing of it."""
    scene = load_scene(EXAMPLES / "crosscheck-cone.toml")
    early = points.record(scene, {**_dem(), "settled": False, "settle_kinetic_energy": 0.2,
                                  "settle_kinetic_energy_threshold": 1e-4}, 0.3)
    assert early["dimensionless_discharge"] is not None and "had not settled" in early["reason"]
    for dem in ({**_dem(), "settled": True}, _dem()):
        assert "settled" not in points.record(scene, dem, 0.3)["reason"]
    from hopper.crosscheck.ensemble import point  # the sweep's point over its seeds says it too

    members = [{**early, "seed": 1, "velocity_profile": None},
               {**points.record(scene, _dem(), 0.3), "seed": 2, "velocity_profile": None}]
    assert "seed 1 kept, though the fill had not settled" in point(members, 0.3)["reason"]


def test_points_csv_round_trip(tmp_path):
    """points.csv reads back through hopper.flow.measured with the same numbers (6 significant figures), names the
    scene, the engine and the version, and leaves out the points without a rate."""
    scene = load_scene(EXAMPLES / "crosscheck-cone.toml")
    recs = [points.record(scene, _dem(rate=r, mfi=m), 0.3) for r, m in ((0.12, 0.8), (0.09, 0.1))]
    recs[1]["half_angle"] = 40.0
    recs.append({**recs[0], "half_angle": 50.0, "dimensionless_discharge": None})
    path = tmp_path / "points.csv"
    path.write_text(points.points_csv(recs), encoding="utf-8")
    back = read_points(path)
    assert [p.half_angle_deg for p in back] == [20.0, 40.0]
    for p, r in zip(back, recs):
        assert p.dimensionless_discharge == pytest.approx(r["dimensionless_discharge"], rel=1e-5)
        assert p.error == pytest.approx(r["dimensionless_discharge_error"], rel=1e-5)
        assert "DEM" in p.source and "hopper engine" in p.source and __version__ in p.source
    assert path.read_text().splitlines()[0] == ",".join(points.COLUMNS)


def test_points_csv_reads_in_the_discharge_chart(tmp_path):
    scene = load_scene(EXAMPLES / "crosscheck-cone.toml")
    path = tmp_path / "points.csv"
    path.write_text(points.points_csv([points.record(scene, _dem(), 0.3)]), encoding="utf-8")
    r = CliRunner().invoke(main, ["chart", "discharge", "--points", str(path), "--phi", "25", "--phi-w", "15", "-o",
                                  str(tmp_path / "d.png"), "--json"])
    assert r.exit_code == 0, r.output
    assert (tmp_path / "d.png").stat().st_size > 0


ORPHAN = """
import concurrent.futures as cf, multiprocessing, os, sys, time
from hopper.crosscheck import points
if __name__ == "__main__":
    pool = cf.ProcessPoolExecutor(1, mp_context=multiprocessing.get_context("spawn"),
                                  initializer=points.watch_sweep, initargs=(os.getpid(),))
    print(pool.submit(os.getpid).result(), flush=True)
    pool.submit(time.sleep, 60)
    time.sleep(0.5)
    os._exit(0)  # killed without cleaning up: the worker is left computing
"""


def test_a_worker_ends_when_its_sweep_is_killed(tmp_path):
    import os
    import subprocess
    import sys
    import time

    script = tmp_path / "orphan.py"
    script.write_text(ORPHAN)
    out = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, timeout=60)
    worker = int(out.stdout.split()[0])
    deadline = time.monotonic() + 10 * points.PARENT_POLL + 5
    while os.path.exists(f"/proc/{worker}") and time.monotonic() < deadline:
        time.sleep(0.2)
    assert not os.path.exists(f"/proc/{worker}"), "the worker outlived its sweep"


@pytest.mark.parametrize("status, word", [("clogged", "clogged"), ("window not reached", "cut short")])
def test_a_clogged_or_cut_short_point_has_no_flow_pattern_and_is_not_counted(status, word):
    """The index of a run that did not reach the end of its steady window is over a truncated window: the point
    carries no flow pattern (None, with the status as the reason), and the sweep's transition does not use it."""
    from hopper.crosscheck import index

    scene = load_scene(EXAMPLES / "crosscheck-cone.toml")
    cut = points.record(scene, {**_dem(mfi=0.05), "mass_flow_rate": None, "mass_flow_rate_error": None,
                                "status": status, "reason": "short of the window"}, 0.3)
    assert cut["flow_pattern"] is None and cut["flow_pattern_reason"].startswith(word)
    assert cut["mass_flow_index"] is None
    good = points.record(scene, _dem(mfi=0.5), 0.3)
    assert good["flow_pattern"] == "mass" and good["flow_pattern_reason"] is None
    found = index.transition([10.0, 20.0], [good["mass_flow_index"], cut["mass_flow_index"]])
    assert found["transition_angle"] is None and "mass flow up to the largest half-angle, 10°" in found["transition_reason"]


def test_a_clogged_run_read_back_is_not_damaged():
    """Found in review: a clogged run has no flow pattern (None); read back from its point file it must be kept,
    not run again on every resume as 'flow_pattern is not text'."""
    from hopper.crosscheck import points as P

    rec = {key: 0.0 for key in P.RECORD_NUMBERS} | {key: None for key in P.RECORD_OPTIONAL} | {
        key: "x" for key in P.RECORD_TEXTS}
    rec.update(half_angle=20.0, flow_pattern=None, status="clogged")
    assert P.record_problem(rec, 20.0) == ""
    assert P.record_problem({**rec, "status": None}, 20.0) == "status is not text"
