"""What a DEM run may cost, checked before anything of its size is allocated (hopper.dem.scene.scene_from_dict):
the steps of its settle and discharge phases, the particle-steps they add up to (MAX_PARTICLE_STEPS at most, the
discharge sampled MIN_DISCHARGE_CHUNKS times at least) and the memory its arrays need (RAM_FRACTION of the
machine's at most). The limits are conventions of this package, not literature values; the messages name the keys
behind the numbers.
"""
from __future__ import annotations

import math
import os
from typing import TYPE_CHECKING

from hopper.dem import measure
from hopper.dem.fill import FILL_BATCH
from hopper.dem.history import POOL_GROWTH, row_width
from hopper.errors import InvalidInput

if TYPE_CHECKING:
    from hopper.dem.scene import Scene

#: most particle-steps a run may take (count × the upper bound on its steps): about 3 h at the 8-10 M
#: particle-steps/s measured on the 2-core development machine (docs/benchmarks.md, DEM speed)
MAX_PARTICLE_STEPS = 1.0e11
#: largest share of the machine's physical memory a run may need
RAM_FRACTION = 0.8
#: the discharge is sampled (once per run.chunk_steps) at least this many times
MIN_DISCHARGE_CHUNKS = 10
#: the settle phase ends at the latest after this many free-fall times (fill.settle_time_max overrides)
SETTLE_FREE_FALL_TIMES = 10.0


def settle_time_limit(scene: Scene) -> float:
    """Longest settle phase (s): fill.settle_time_max, or SETTLE_FREE_FALL_TIMES free-fall times."""
    f = scene.fill
    return f["settle_time_max"] if f["settle_time_max"] is not None else (
        SETTLE_FREE_FALL_TIMES * scene.free_fall_time())


def step_limits(scene: Scene) -> tuple[float, float]:
    """Upper bounds on the steps of the settle and the discharge phase, as floats (a scene that is refused may
    ask for more steps than any integer type holds)."""
    dt = scene.time_step()
    f, r = scene.fill, scene.run
    settle = float(f["settle_steps"]) if f["settle_steps"] is not None else _ceil(settle_time_limit(scene) / dt)
    discharge = (float(r["discharge_steps"]) if r["discharge_steps"] is not None
                 else _ceil(r["discharge_time"] / dt))
    return settle, discharge


def work_limit(scene: Scene) -> float:
    """The most particle-steps the scene's run may take: run.max_particle_steps, or MAX_PARTICLE_STEPS."""
    given = scene.run["max_particle_steps"]
    return MAX_PARTICLE_STEPS if given is None else given


def worst_work(scene: Scene) -> float:
    """The particle-steps of the run at its step limits (count × (settle + discharge steps), step_limits)."""
    settle, discharge = step_limits(scene)
    return scene.count * (settle + discharge)


def check_work(scene: Scene) -> None:
    """Refuse a run that may take more than work_limit particle-steps, or whose discharge would be sampled fewer
    than MIN_DISCHARGE_CHUNKS times; the message names the keys behind the numbers."""
    settle, discharge = step_limits(scene)
    dt = scene.time_step()
    work = worst_work(scene)
    limit = work_limit(scene)
    if not work <= limit:
        if scene.fill["settle_steps"] is not None:
            settle_src = "fill.settle_steps"
        elif scene.fill["settle_time_max"] is not None:
            settle_src = "fill.settle_time_max"
        else:
            settle_src = (f"fill.settle_time_max, by default {SETTLE_FREE_FALL_TIMES:g} free-fall times from "
                          "fill.top under scene.gravity")
        dis_src = "run.discharge_steps" if scene.run["discharge_steps"] is not None else "run.discharge_time"
        raise InvalidInput(
            f"the run may take up to {work:.3g} particle-steps (particles.count = {scene.count} × "
            f"({settle:.3g} settle steps, from {settle_src}, + {discharge:.3g} discharge steps, from {dis_src}) "
            f"at dt = {dt:.3g} s, from {scene.dt_source()}), more than the limit {limit:.3g} "
            f"({'run.max_particle_steps' if scene.run['max_particle_steps'] is not None else 'the default'}: hours "
            "of computing); use fewer particles, a shorter run or a larger time step, or raise "
            "run.max_particle_steps")
    chunks = discharge / scene.run["chunk_steps"]
    if chunks < MIN_DISCHARGE_CHUNKS:
        raise InvalidInput(
            f"run.chunk_steps = {scene.run['chunk_steps']}: the discharge ({discharge:.0f} steps) would be sampled "
            f"only {chunks:.3g} times; the rate needs at least {MIN_DISCHARGE_CHUNKS}, so use run.chunk_steps ≤ "
            f"{int(discharge // MIN_DISCHARGE_CHUNKS)}")


def memory_estimate(scene: Scene) -> dict[str, float]:
    """Peak memory of a run (bytes, an upper estimate), by what sets it: "particles" (particle_bytes: the
    particle arrays, wall-contact history, neighbour lists and snapshots, ∝ particles.count), "grid" (the cell
    lists, ∝ the volume of the hopper in particle sizes) and "fields" (the field accumulators, ∝
    1/measure.cell^2)."""
    n = float(scene.count)
    r_max = 0.5 * scene.d_max
    per_particle = particle_bytes(n, scene.dim, scene.d_max + scene.run["skin"], scene.d_min, len(scene.walls()),
                                  row_width(scene.particle_law.rolling_friction > 0),
                                  row_width(scene.wall_law.rolling_friction > 0))
    fill_batch = FILL_BATCH * 6 * 8
    width = 2.0 * (scene.top_radius + 2 * scene.d_max)
    height = scene.wall_top + 3 * scene.d_max - scene.run["remove_below"]
    cell = 2 * r_max + scene.run["skin"]
    depth = scene.depth if scene.depth is not None else width  # the extent along y in 3D
    cells = (max(1.0, width / cell) * (max(1.0, depth / cell) if scene.dim == 3 else 1.0)
             * max(1.0, height / cell))
    fill_cells = (max(1.0, width / (2 * r_max)) * (max(1.0, depth / (2 * r_max)) if scene.dim == 3 else 1.0)
                  * max(1.0, scene.wall_top / (2 * r_max)))
    c = scene.measure["cell"]
    field_size = measure.layout_size(max(1.0, _ceil(scene.top_radius / c)), max(1.0, _ceil(scene.wall_top / c)))
    w0, w1 = scene.measure["window"]
    epochs = math.ceil((w1 - w0) / measure.EPOCH) + 1
    return {"particles": n * per_particle + fill_batch,
            "grid": 16.0 * cells + 8.0 * fill_cells,
            "fields": 8.0 * field_size * (epochs + 4) if scene.measure["fields"] else 0.0}


def check_memory(scene: Scene) -> None:
    """Refuse a run that needs more than RAM_FRACTION of the machine's physical memory (check_fits_memory)."""
    need = memory_estimate(scene)
    part = max(need, key=need.get)
    why = {"particles": f"particles.count = {scene.count}",
           "grid": (f"cell lists for a hopper {max(scene.wall_top, 2 * scene.top_radius) / scene.d_max:.3g} particle "
                    "diameters across (hopper.height, hopper.bin_height, hopper.width, hopper.depth, "
                    "particles.diameter, run.remove_below, run.skin)"),
           "fields": f"measure.cell = {scene.measure['cell']:g} m"}[part]
    check_fits_memory(sum(need.values()), why)


def _ceil(x: float) -> float:
    return float(math.ceil(x)) if math.isfinite(x) else x


def physical_memory() -> int | None:
    """The machine's physical memory in bytes (os.sysconf), or None where the system does not say."""
    try:
        return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (AttributeError, ValueError, OSError):
        return None


def check_fits_memory(need: float, why: str) -> None:
    """Refuse work that needs `need` bytes, more than RAM_FRACTION of the machine's physical memory (os.sysconf):
    InvalidInput, `why` naming the input that sets the size. Nothing is refused where the system does not say."""
    ram = physical_memory()
    if ram is None or need <= RAM_FRACTION * ram:
        return
    raise InvalidInput(f"{why}: the run would need about {need / 2**30:.3g} GiB of memory, more than "
                       f"{RAM_FRACTION:.0%} of this machine's {ram / 2**30:.3g} GiB")


def particle_bytes(n: float, dim: int, reach: float, d_min: float, walls: int, pair_width: int, wall_width: int,
                   index_bytes: int = 4) -> float:
    """Peak bytes per particle of a DEM cell of n particles (an upper estimate): 8 (n, 3) and 4 (n,) float arrays,
    2 int8 and 2 int64 arrays, the rows of `walls` wall contacts, ~300 B of temporaries and snapshot text; and the
    neighbour list, at most (reach/r_min)^dim partners within reach = d_max + skin (solid fraction 1), each
    half-list pair an index (index_bytes) and a row number, twice during a rebuild, and at most every pair and wall
    contact a history row of pair_width or wall_width floats (POOL_GROWTH more while a pool grows)."""
    partners = min(n, (reach / (0.5 * d_min)) ** dim)
    return (8 * 24 + 4 * 8 + 2 + 2 * 8 + walls * (4 + (1 + POOL_GROWTH) * (4 + wall_width * 8)) + 300
            + (2 * (index_bytes + 4) + (1 + POOL_GROWTH) * (4 + pair_width * 8)) * 0.5 * partners)
