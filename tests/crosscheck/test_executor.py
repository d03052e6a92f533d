"""Where the sweep's runs go: the local process pool and a Dask cluster give the same points; a scheduler that is
not there is one line. The Dask tests need the optional extra dask.distributed (skipped without it)."""
import json
import pathlib

import pytest

from hopper.crosscheck import executor, sweep
from hopper.errors import InvalidInput

HERE = pathlib.Path(__file__).parent
SCENE = str(HERE.parent.parent / "examples" / "crosscheck-wedge.toml")
#: the saved quick calibration of SCENE's material (a regression fixture: see tests/crosscheck/test_sweep.py)
CALIBRATION = str(HERE / "data" / "crosscheck-wedge-quick-calibration.json")


@pytest.fixture(scope="module")
def pool_sweep(tmp_path_factory):
    """One half-angle from two fill seeds on the local pool of two processes."""
    out = tmp_path_factory.mktemp("pool") / "out"
    summary = sweep.run_sweep(SCENE, [25.0], str(out), jobs=2, quick=True, calibration_file=CALIBRATION, seeds=2)
    return out, summary


def test_two_seeds_are_two_runs_and_one_point(pool_sweep):
    out, summary = pool_sweep
    (point,) = summary["points"]
    assert point["seeds"] == [1, 2] and [m["seed"] for m in point["members"]] == [1, 2]
    assert sorted(p.name for p in (out / "points").glob("*.json")) == ["25_seed1.json", "25_seed2.json"]
    a, b = (m["mass_flow_index"] for m in point["members"])
    assert a != b  # another fill is another run
    assert point["mass_flow_index"] == pytest.approx((a + b) / 2)
    assert point["index_seed_scatter"] == pytest.approx(abs(a - b) / 2**0.5)
    assert json.loads((out / "sweep.json").read_text())["identity"]["seeds"] == [1, 2]


@pytest.mark.slow  # a local cluster of two worker processes: about 25 s on the 2-core machine
def test_a_dask_cluster_gives_the_same_points_as_the_process_pool(pool_sweep, tmp_path):
    distributed = pytest.importorskip("distributed")
    out, summary = pool_sweep
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        again = sweep.run_sweep(SCENE, [25.0], str(tmp_path / "dask"), quick=True, calibration_file=CALIBRATION,
                                seeds=2, scheduler=cluster.scheduler_address)
    assert (tmp_path / "dask" / "points.csv").read_text() == (out / "points.csv").read_text()
    strip = lambda p: {k: v for k, v in p.items() if k not in ("wall_time", "members")}  # noqa: E731
    assert strip(again["points"][0]) == strip(json.loads(json.dumps(summary["points"][0])))


def test_a_scheduler_that_does_not_answer_is_one_line(tmp_path, monkeypatch):
    pytest.importorskip("distributed")
    monkeypatch.setattr(executor, "CONNECT_TIMEOUT", 1.0)
    with pytest.raises(InvalidInput, match="no Dask scheduler answers there"):
        with executor.pool_for(1, 1, "tcp://127.0.0.1:9"):
            pass


def test_without_dask_the_scheduler_option_says_what_to_install(monkeypatch):
    import sys

    monkeypatch.setitem(sys.modules, "distributed", None)
    with pytest.raises(InvalidInput, match=r"hopper\[dask\]"):
        with executor.pool_for(1, 1, "tcp://127.0.0.1:9"):
            pass


def test_a_stopped_pool_interrupts_its_running_points_and_starts_no_waiting_one(tmp_path):
    """An exception in the sweep (here Ctrl-C in the sweep process alone) while two workers run two of three points,
    each minutes long: the pool has already handed the third to a worker (a ProcessPoolExecutor queues one call
    more than it has workers, which cancel_futures cannot take back). The running points are interrupted, the
    third is not started, and the pool is closed in seconds rather than after three points."""
    import time

    from hopper.crosscheck import points
    from hopper.dem.scene import load_scene

    scene = load_scene(HERE.parent.parent / "examples" / "crosscheck-cone.toml").to_dict()
    checkpoints = [tmp_path / f"p{i}.checkpoint.npz" for i in range(3)]
    start = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        with executor.local_pool(2, 3) as pool:
            futures = [pool.submit(points.run_point, scene, str(c)) for c in checkpoints]
            time.sleep(5.0)  # the workers start and take the first two points
            raise KeyboardInterrupt
    assert time.monotonic() - start < 60.0
    # none finished: each was cancelled or ended by the interrupt (a KeyboardInterrupt, or numba's SystemError if
    # it came while compiled code ran)
    assert all(f.cancelled() or isinstance(f.exception(), (KeyboardInterrupt, SystemError)) for f in futures)
    assert not checkpoints[2].exists()  # never begun
