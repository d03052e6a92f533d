"""How many MPI ranks `hopper.dem.lammps_engine.run_scene` may start (check_ranks): at most the cores this process
may use unless oversubscribed, and never more than the machine's memory holds. None of it needs LAMMPS: the
ranks are refused before anything is written or started."""
import copy
import math
import os

import pytest

from hopper.dem import lammps_engine as E
from hopper.dem.budget import RAM_FRACTION, memory_estimate, physical_memory
from hopper.dem.scene import scene_from_dict
from hopper.errors import InvalidInput

CONE = {
    "scene": {"dimension": 3, "seed": 5, "gravity": 1.0},
    "particles": {"count": 400, "diameter": 1.0, "density": 6 / math.pi},
    "contact": {"stiffness": 2.0e4, "restitution": 0.5, "friction": 0.5},
    "hopper": {"half_angle": 25.0, "outlet": 5.0, "height": 8.0, "bin_height": 20.0},
    "fill": {"ke_threshold": 1e-3},
    "run": {"discharge_time": 20.0},
}


@pytest.fixture
def nothing_started(monkeypatch):
    """Fail the test if run_scene gets as far as writing the deck or starting MPI."""
    def started(*args, **kwargs):
        raise AssertionError("the run was prepared or started")

    monkeypatch.setattr(E, "prepare", started)
    monkeypatch.setattr(E.subprocess, "run", started)


def test_usable_cores_are_those_of_the_affinity_mask():
    assert E.usable_cores() == len(os.sched_getaffinity(0))


def test_ranks_beyond_the_usable_cores_are_refused_unless_oversubscribed(tmp_path, nothing_started):
    scene = scene_from_dict(copy.deepcopy(CONE))
    cores = E.usable_cores()
    with pytest.raises(InvalidInput, match="--oversubscribe"):
        E.run_scene(scene, str(tmp_path / "d.lmp"), ranks=cores + 1)
    assert not (tmp_path / "d.lmp").exists()
    E.check_ranks(scene, cores)
    E.check_ranks(scene, cores + 1, oversubscribe=True)


def test_ranks_are_refused_where_their_memory_exceeds_the_machines_share(tmp_path, nothing_started):
    """Every rank holds RANK_MEMORY and the whole scene's arrays: the most ranks is RAM_FRACTION of the memory over
    that, one more is refused, even oversubscribed."""
    scene = scene_from_dict(copy.deepcopy(CONE))
    per_rank = E.RANK_MEMORY + sum(memory_estimate(scene).values())
    most = int(RAM_FRACTION * physical_memory() // per_rank)
    E.check_ranks(scene, most, oversubscribe=True)
    with pytest.raises(InvalidInput, match="GiB of memory"):
        E.check_ranks(scene, most + 1, oversubscribe=True)
    with pytest.raises(InvalidInput, match="GiB of memory"):
        E.run_scene(scene, str(tmp_path / "d.lmp"), ranks=1000, oversubscribe=True)
