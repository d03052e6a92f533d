"""What a DEM run may cost (hopper/dem/budget.py): its step bounds from the time step and the free fall, and the
memory estimate against the arrays a built system holds."""
import math

from hopper.dem.budget import SETTLE_FREE_FALL_TIMES, memory_estimate, step_limits
from hopper.dem.fill import FILL_BATCH
from hopper.dem.scene import scene_from_dict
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
