"""What a DEM run may cost (hopper/dem/budget.py): its step bounds from the time step and the free fall, and the
memory estimate against the arrays a built system holds."""
import math

import pytest

from hopper.dem.budget import MAX_PARTICLE_STEPS, SETTLE_FREE_FALL_TIMES, memory_estimate, step_limits, worst_work
from hopper.dem.fill import FILL_BATCH
from hopper.dem.scene import scene_from_dict, unchecked_scene
from hopper.errors import InvalidInput
from hopper.dem.simulate import Simulation

from .test_simulate import SMALL  # a small 2D wedge in reduced units (d = m = g = 1)


def test_the_step_bounds_are_the_phase_times_over_the_time_step():
    """Poured at rest from fill.top, a particle falls to the plug in t_ff = √(2 top/g) [free fall]: the settle phase
    is bounded by ⌈10 t_ff/dt⌉ steps, the discharge by ⌈run.discharge_time/dt⌉."""
    scene = scene_from_dict(SMALL)
    dt, top = scene.time_step(), scene.fill_region()[2]
    settle, discharge = step_limits(scene)
    assert settle == math.ceil(SETTLE_FREE_FALL_TIMES * math.sqrt(2.0 * top / 1.0) / dt)
    assert discharge == math.ceil(15.0 / dt)
    fixed = scene_from_dict({**SMALL, "fill": {**SMALL["fill"], "settle_steps": 1234}})
    assert step_limits(fixed)[0] == 1234


def test_memory_estimate_bounds_the_arrays():
    """The memory estimate covers what the built system's arrays take, and not by orders of magnitude (besides
    the fill's fixed batch of candidates)."""
    sim = Simulation(scene_from_dict(SMALL))
    held = sum(a.nbytes for a in sim.system.arrays.values())
    need = memory_estimate(sim.scene)
    per_particles = need["particles"] - FILL_BATCH * 6 * 8
    assert held <= per_particles + need["grid"] < 10 * held


def test_the_work_limit_is_the_package_s_unless_the_scene_raises_it():
    """A run whose count × step limits passes MAX_PARTICLE_STEPS is refused, naming the key that raises it; with
    run.max_particle_steps at least that work it is accepted, and a limit below the work refuses it again."""
    long = {**SMALL, "run": {**SMALL["run"], "discharge_time": 1.0e9}}
    work = worst_work(unchecked_scene(long))
    assert work > MAX_PARTICLE_STEPS
    with pytest.raises(InvalidInput, match="raise run.max_particle_steps"):
        scene_from_dict(long)
    assert scene_from_dict({**long, "run": {**long["run"], "max_particle_steps": work}}).count == SMALL["particles"]["count"]
    with pytest.raises(InvalidInput, match=r"more than the limit .* \(run.max_particle_steps"):
        scene_from_dict({**long, "run": {**long["run"], "max_particle_steps": 0.5 * work}})
