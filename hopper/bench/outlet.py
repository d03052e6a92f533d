"""Speed against error of Jenike's flow factor (`hopper bench outlet`): ff from the compiled radial-field solve at
several tolerances against a reference from SciPy's DOP853 shooting at rtol 1e-13, the time of ff once the field is
solved, and the time of a 100 × 100 design chart."""
from __future__ import annotations

import statistics
import time

import numpy as np

from hopper.bench import machine, median_time

#: (phi, phi_w, half_angle, geometry): the glass beads, cones and wedges at and away from the wall-friction extremes
CASES = [(25.0, 15.0, 20.0, "cone"), (40.0, 20.0, 20.0, "cone"), (40.0, 0.0, 10.0, "cone"), (50.0, 30.0, 10.0, "cone"),
         (40.0, 20.0, 30.0, "wedge"), (60.0, 10.0, 20.0, "wedge")]
TOLERANCES = (1e-6, 1e-8, 1e-10, 1e-12)



def run_outlet_bench(repeats: int = 20, cases=CASES, tolerances=TOLERANCES, chart: bool = True) -> dict:
    """Max relative error of ff over the cases at each tolerance, median time per ff (field solve included), the
    median time of ff from a solved field, and the time of the 100 × 100 chart grid of φ = 40°."""
    from hopper.outlet.arching import flow_factor_from_field, flow_factor_grid
    from hopper.stress.radial import solve_radial_field
    from hopper.stress.reference import scipy_integrate

    solve_radial_field(*cases[0])  # load the compiled kernels before timing
    reference = [flow_factor_from_field(solve_radial_field(*c, rtol=1e-13, integrator=scipy_integrate("DOP853")))
                 .flow_factor for c in cases]
    rows = []
    for tol in tolerances:
        errors, times = [], []
        for case, ref in zip(cases, reference):
            dt, ff = median_time(lambda: flow_factor_from_field(solve_radial_field(*case, rtol=tol)), repeats)
            errors.append(abs(ff.flow_factor / ref - 1.0))
            times.append(dt)
        rows.append({"tolerance": tol, "max_error": max(errors), "median_time": statistics.median(times)})
    field = solve_radial_field(*cases[0])
    after, _ = median_time(lambda: flow_factor_from_field(field), max(repeats, 100))
    result = {"cases": [list(c) for c in cases], "reference": "scipy DOP853 shooting, rtol 1e-13", "results": rows,
              "time_after_field": after, **machine()}
    if chart:
        start = time.perf_counter()
        grid = flow_factor_grid(40.0, np.linspace(0.6, 60.0, 100), np.linspace(0.0, 39.6, 100), "cone")
        result.update(chart_time=time.perf_counter() - start, chart_points=int(grid.size),
                      chart_points_with_values=int(np.isfinite(grid).sum()))
    return result


def format_markdown(result: dict) -> str:
    """The docs' table: ff error against the tolerance, with the time per flow factor."""
    from hopper.bench import measured_on

    lines = ["| tol | max error of ff | median time per ff (field solved) |", "|---|---|---|"]
    for r in result["results"]:
        lines.append(f"| {r['tolerance']:.0e} | {r['max_error']:.1e} | {r['median_time'] * 1e3:.2f} ms |")
    lines += ["", f"ff from a solved field: {result['time_after_field'] * 1e6:.1f} µs."]
    if "chart_time" in result:
        lines[-1] += (f" A 100 × 100 design chart (φ = 40°, cone; {result['chart_points_with_values']:,} cells in mass "
                      f"flow): {result['chart_time']:.1f} s.")
    lines += ["", measured_on(result)]
    return "\n".join(lines)
