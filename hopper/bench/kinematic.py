"""Work-precision benchmark of the kinematic model (`hopper bench kinematic`): error against the analytic point
sink (docs/reference.md §7) against the wall time of `hopper.flow.kinematic.solve_kinematic`."""
import math
import time

import numpy as np

from hopper import validation
from hopper.bench import measured_on
from hopper.flow.kinematic import MODEL, SCHEMES, SOLVERS, point_sink_cell_average, solve_kinematic

BENCH_CASE = {"bin_width": 24.0, "height": 1.0, "b_coefficient": 1.0, "virtual_origin": 0.25}
"""The work-precision case, lengths in units of B (a numerical test case, not data): a point sink a depth
z₀ = 0.25 B below the outlet plane marched to H = B in a bin 24 B wide, so the walls see v/v_centre < e^−28 and the
unbounded point-sink solution of docs/reference.md §7 is the exact answer."""


def work_precision(geometry: str, cells: tuple[int, ...] = (50, 100, 200, 400),
                   steps: tuple[int, ...] = (25, 50, 100, 200, 400), repeats: int = 3,
                   fipy_max_steps: int = 25) -> dict:
    """Error against the analytic point sink (cell averages) and median wall time of `solve_kinematic`, for every
    scheme × cells × steps with the factorised march and, up to `fipy_max_steps` steps, the per-step FiPy solve.

    error_top: max |v − v_exact| / max v_exact at z = H; error_field: its maximum over all heights. The observed
    orders compare each run with the one on half the cells and half the steps (the same scheme and solver).
    """
    geometry = validation.geometry(geometry)
    repeats = validation.count("repeats", repeats, 1, 1000)
    case = BENCH_CASE
    width, b_coeff = case["bin_width"], case["b_coefficient"]
    outlet = math.sqrt((24.0 if geometry == "wedge" else 32.0) * b_coeff * case["virtual_origin"])
    solve_kinematic(geometry, width, outlet, case["height"], b_coeff, cells=cells[0], steps=steps[0])  # warm-up
    rows = []
    for scheme in SCHEMES:
        for solver in SOLVERS:
            for n_cells in cells:
                for n_steps in steps:
                    if solver == "fipy" and n_steps > fipy_max_steps:
                        continue
                    times = []
                    for _ in range(repeats):
                        started = time.perf_counter()
                        flow = solve_kinematic(geometry, width, outlet, case["height"], b_coeff, source="point",
                                               scheme=scheme, solver=solver, cells=n_cells, steps=n_steps,
                                               reference=False)
                        times.append(time.perf_counter() - started)
                    lo = -width / 2.0 if geometry == "wedge" else 0.0
                    grid = np.linspace(lo, width / 2.0, n_cells + 1)
                    errors = [np.max(np.abs(v - exact)) / np.max(exact) for v, exact in (
                        (flow.velocity_m_s[i], point_sink_cell_average(geometry, grid, z + flow.virtual_origin_m,
                                                                       b_coeff))
                        for i, z in enumerate(flow.z_m))]
                    rows.append({"scheme": scheme, "solver": solver, "cells": n_cells, "steps": n_steps,
                                 "median_time": float(np.median(times)), "error_top": float(errors[-1]),
                                 "error_field": float(max(errors)), "order": None})
    by_key = {(r["scheme"], r["solver"], r["cells"], r["steps"]): r for r in rows}
    for r in rows:
        coarse = by_key.get((r["scheme"], r["solver"], r["cells"] // 2, r["steps"] // 2))
        if coarse is not None and r["cells"] % 2 == 0 and r["steps"] % 2 == 0:
            r["order"] = math.log2(coarse["error_top"] / r["error_top"])
    return {"model": MODEL, "geometry": geometry, "case": {**case, "outlet": outlet},
            "reference": "point sink, docs/reference.md §7 (cell averages)", "repeats": repeats, "results": rows}


def format_markdown(result: dict) -> str:
    """The docs' convergence table: error at the top and observed order of the factorised march, per scheme."""

    lines = ["| scheme | cells × steps | error (top) | order | median time |", "|---|---|---|---|---|"]
    for r in result["results"]:
        if r["solver"] != "factorised" or r["cells"] != 2 * r["steps"]:  # refined together in x and z
            continue
        order = "" if r["order"] is None else f"{r['order']:.2f}"
        lines.append(f"| {r['scheme']} | {r['cells']} × {r['steps']} | {r['error_top']:.1e} | {order} | "
                     f"{r['median_time'] * 1e3:.1f} ms |")
    lines += ["", measured_on(result)]
    return "\n".join(lines)


def format_bench(result: dict) -> str:
    """The work-precision table of `work_precision` as text (`hopper bench kinematic`)."""
    case = result["case"]
    lines = [
        f"Kinematic model work-precision ({result['geometry']}): error against the analytic point sink "
        f"(docs/reference.md §7), lengths in m with B = 1 m: bin {case['bin_width']:g}, height {case['height']:g}, "
        f"virtual origin {case['virtual_origin']:g} below the outlet; median of {result['repeats']} runs",
        "error_top: max|v - v_exact|/max v_exact at the top; error_field: max over all heights; order: against half "
        "the cells and half the steps",
        f"{'scheme':>15} {'solver':>10} {'cells':>6} {'steps':>6} {'median_ms':>10} {'error_top':>10} "
        f"{'error_field':>11} {'order':>6}",
    ]
    for r in result["results"]:
        order = "" if r["order"] is None else f"{r['order']:.2f}"
        lines.append(f"{r['scheme']:>15} {r['solver']:>10} {r['cells']:6d} {r['steps']:6d} "
                     f"{r['median_time'] * 1e3:10.2f} {r['error_top']:10.2e} {r['error_field']:11.2e} {order:>6}")
    lines.append(measured_on(result))
    return "\n".join(lines)
