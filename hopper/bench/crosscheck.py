"""`hopper bench crosscheck`: what a crosscheck point costs for a given error (docs/crosscheck.md).

One point of a sweep (the scene at its own half-angle), with its particle count scaled by each of COUNT_FACTORS (the
fill rises; outlet, walls and material stay), run once to the end of the longest window; the rate and the mass-flow
index are then measured over each of WINDOWS (nested windows of the same run, hopper.dem.measure), with their block
standard errors. Wall time of a window: the settle phase plus the discharge up to the window's end, from the run's
own timers (the discharge's wall time shared out over its steps). The cost to reach a target error is extrapolated
from each row with standard errors ∝ 1/√(window length): the settle phase, plus the window's discharge time scaled
by (error / target)² (a longer or shorter window; beyond the contents of one fill, more particles or several fills).
"""
from __future__ import annotations

from collections.abc import Callable

import numpy as np

from hopper.bench import machine, measured_on
from hopper.crosscheck.executor import local_pool
from hopper.crosscheck.sweep import base_scene
from hopper.dem.scene import Scene, scene_from_dict

COUNT_FACTORS = (0.5, 1.0, 2.0)
WINDOWS = ((0.1, 0.3), (0.1, 0.5), (0.1, 0.7))
TARGETS = (0.05, 0.02)


def _scaled(scene: Scene, factor: float) -> Scene:
    from hopper.crosscheck.scenes import resize

    data = scene.to_dict()
    resize(data, scene, scene.half_angle_deg, factor)
    data["measure"] = {**data.get("measure", {}), "window": [WINDOWS[0][0], max(w[1] for w in WINDOWS)]}
    return scene_from_dict(data)


def window_measures(sim, window: tuple[float, float]) -> dict:
    """Rate and mass-flow index of a finished Simulation over a window inside its own, with their errors and the
    wall time the run needed to reach the window's end."""
    from hopper.dem import measure
    from hopper.dem.measure import WINDOW_NOT_REACHED

    sc, blocks = sim.scene, sim.scene.measure["blocks"]
    rate = measure.discharge_rate(np.array(sim.series_t), np.array(sim.series_m), sim.m0, window, blocks,
                                  WINDOW_NOT_REACHED)
    epochs = [sim.epochs[e] for e in sorted(sim.epochs)
              if e * measure.EPOCH >= window[0] - 1e-9 and (e + 1) * measure.EPOCH <= window[1] + 1e-9]
    mfi = error = None
    if epochs:
        mfi = measure.flow_pattern(np.sum(epochs, axis=0), sim.layout, sc.measure["mass_flow_threshold"])[
            "flow_pattern_metric"]
        error = measure.metric_error(epochs, sim.layout, blocks) if mfi is not None else None
    settle, discharge = sim.timers["settle"], sim.timers["discharge"]
    steps = sim.system.step - sim.open_step
    flowing = None
    if rate["rate"] is not None and steps > 0:
        flowing = discharge[0] * min(1.0, rate["t_end"] / sim.system.dt / steps)
    return {"discharged_window": list(window), "mass_flow_rate": rate["rate"], "mass_flow_rate_error": rate["error"],
            "mass_flow_index": mfi, "index_error": error, "settle_wall_time": settle[0], "discharge_wall_time": flowing,
            "wall_time": None if flowing is None else settle[0] + flowing}


def _run(scene_data: dict) -> dict:
    from hopper.dem.simulate import Simulation

    scene = scene_from_dict(scene_data)
    sim = Simulation(scene)
    sim.run()
    return {"particles": scene.count, "windows": [window_measures(sim, w) for w in WINDOWS]}


def _cost(case: dict, value: float | None, error: float | None) -> list:
    """Wall time to each target relative error: settling, plus the discharge scaled by (error/target)²; None
    without a value."""
    if case["wall_time"] is None or not value or error is None:
        return [None for _ in TARGETS]
    return [case["settle_wall_time"] + case["discharge_wall_time"] * (error / abs(value) / t) ** 2 for t in TARGETS]


def run_bench(scene_file: str, jobs: int = 1, progress: Callable[[str], None] | None = None) -> dict:
    """The table (module docstring) for the scene at its own half-angle."""
    say = progress or (lambda msg: None)
    base = base_scene(scene_file, False)
    scenes = [_scaled(base, f) for f in COUNT_FACTORS]
    say(f"bench crosscheck: {', '.join(str(s.count) for s in scenes)} particles at {base.half_angle_deg:g}°, "
        f"windows {', '.join(f'{a:g}-{b:g}' for a, b in WINDOWS)}")
    if jobs > 1:
        with local_pool(jobs, len(scenes)) as pool:
            runs = list(pool.map(_run, [s.to_dict() for s in scenes]))
    else:
        runs = [_run(s.to_dict()) for s in scenes]
    rows = []
    for run in runs:
        for w in run["windows"]:
            rate_rel = (w["mass_flow_rate_error"] / w["mass_flow_rate"] if w["mass_flow_rate"] else None)
            index_rel = (w["index_error"] / w["mass_flow_index"] if w["mass_flow_index"] and w["index_error"]
                         is not None else None)
            rows.append({"particles": run["particles"], **w, "rate_relative_error": rate_rel,
                         "index_relative_error": index_rel,
                         "rate_wall_time_to": _cost(w, w["mass_flow_rate"], w["mass_flow_rate_error"]),
                         "index_wall_time_to": _cost(w, w["mass_flow_index"], w["index_error"])})
    return {"scene": base.name, "dimension": base.dim, "geometry": base.geometry,
            "half_angle": base.half_angle_deg, "cases": rows,
            "targets": list(TARGETS), "model": "dem", **machine()}


def _pct(x: float | None) -> str:
    return "n/a" if x is None else f"{100 * x:.1f} %"


def _s(x: float | None) -> str:
    return "n/a" if x is None else (f"{x:.2g} s" if x < 100 else f"{x:.0f} s")


def format_bench(data: dict, markdown: bool = False) -> str:
    """The table, as text or as the docs' markdown."""
    head = ["particles", "window", "rate s.e.", "index s.e.", "wall time",
            *[f"rate to {100 * t:g} %" for t in data["targets"]], *[f"index to {100 * t:g} %" for t in data["targets"]]]
    lines = [f"One crosscheck point (DEM): {data['scene']} at {data['half_angle']:g}°; relative standard errors "
             "from blocks of the window; the times to a target are extrapolated (settling, plus the discharge "
             "∝ error²)", ""]
    body = [[str(r["particles"]), f"{r['discharged_window'][0]:g}-{r['discharged_window'][1]:g}", _pct(r["rate_relative_error"]),
             _pct(r["index_relative_error"]), _s(r["wall_time"]), *map(_s, r["rate_wall_time_to"]),
             *map(_s, r["index_wall_time_to"])] for r in data["cases"]]
    if markdown:
        lines += ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
        lines += ["| " + " | ".join(row) + " |" for row in body]
    else:
        widths = [max(len(h), *(len(row[i]) for row in body)) for i, h in enumerate(head)]
        lines.append("  ".join(h.rjust(w) for h, w in zip(head, widths)))
        lines += ["  ".join(c.rjust(w) for c, w in zip(row, widths)) for row in body]
    lines += ["", measured_on(data)]
    return "\n".join(lines)
