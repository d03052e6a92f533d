"""Work-precision benchmark of the radial-field solvers (`hopper bench stress`).

Error: the larger relative error of s_axis and wall_normal against a reference from SciPy's DOP853
shooting at rtol = 1e-13 (an integrator independent of the compiled one), itself checked against
`solve_bvp` collocation (a different method altogether): `reference_check` reports that agreement.
Time: the median of `repeats` solves. Also times the mass-flow limit and a chart of 1,000 limits.
"""
from __future__ import annotations

import math
import statistics
import time

import numpy as np

from hopper.bench import machine, measured_on, median_time
from hopper.errors import HopperError, SolverFailure
from hopper.stress.limits import critical_half_angle, existence_limit
from hopper.stress.radial import solve_radial_field
from hopper.stress.shooting import make_problem
from hopper.stress.reference import scipy_integrate, solve_bvp_field

#: (phi, phi_w, half_angle, geometry): glass beads default, a typical cone, near the limit, a narrow cone, wedges
CASES = [(25.0, 15.0, 20.0, "cone"), (40.0, 20.0, 20.0, "cone"), (40.0, 20.0, 27.1, "cone"),
         (40.0, 20.0, 0.5, "cone"), (40.0, 20.0, 40.0, "wedge"), (60.0, 30.0, 10.0, "wedge")]
TOLERANCES = [1e-4, 1e-6, 1e-8, 1e-10, 1e-12]
REFERENCE_RESIDUAL = 1e-12  #: |ψ(θ_w) − ψ_w| (rad) the reference field must reach to serve as the truth


def _error(values: tuple[float, float], ref: tuple[float, float]) -> float:
    return max(abs(v / r - 1.0) for v, r in zip(values, ref))


def run_stress_bench(repeats: int = 7, cases=CASES, tolerances=TOLERANCES, scipy_methods=("DOP853", "LSODA"),
                     bvp_tolerances=(1e-3, 1e-4, 1e-5, 1e-6), limits: bool = True) -> dict:
    """Run the benchmark; returns rows of (method, tolerance, error, seconds) and the timings."""
    solve_radial_field(*cases[0])  # load the compiled code before timing
    refs, checks = [], []
    reference = scipy_integrate("DOP853")
    for case in cases:
        f = solve_radial_field(*case, rtol=1e-13, integrator=reference)
        if f.info.wall_residual > REFERENCE_RESIDUAL:
            raise SolverFailure(f"the reference field for {case} meets the wall condition only to "
                                f"{f.info.wall_residual:.1e} rad (needed: {REFERENCE_RESIDUAL:g}); it cannot serve as "
                                "the truth")
        refs.append((f.s_axis, f.wall_normal))
        try:
            sa, sw, pw = solve_bvp_field(make_problem(*case, 1e-10), 1.3 * f.s_axis, 0.7 * f.axis_slope, tol=1e-6)
            S = math.sin(math.radians(case[0]))
            checks.append(_error((sa, sw * (1 - S * math.cos(2 * pw))), refs[-1]))
        except HopperError:
            checks.append(None)
    rows = []
    methods = [("numba DOP853 shooting", None)] + [(f"scipy {m} shooting", scipy_integrate(m)) for m in scipy_methods]
    for name, integrator in methods:
        for tol in tolerances:
            errs, secs = [], []
            for case, ref in zip(cases, refs):
                reps = repeats if integrator is None else max(1, repeats // 3)
                try:
                    dt, f = median_time(lambda: solve_radial_field(*case, rtol=tol, integrator=integrator), reps)
                except HopperError:  # counted below: the row says on how many cases the method converged
                    continue
                errs.append(_error((f.s_axis, f.wall_normal), ref))
                secs.append(dt)
            if errs:
                rows.append(_row(name, tol, errs, secs, len(cases)))
    for tol in bvp_tolerances:
        errs, secs = [], []
        for case, ref in zip(cases, refs):
            p = make_problem(*case, 1e-10)
            try:
                dt, out = median_time(lambda: solve_bvp_field(p, 1.3 * ref[0], 0.0, tol=tol), 1)
            except HopperError:
                continue
            S = math.sin(p.phi)
            errs.append(_error((out[0], out[1] * (1 - S * math.cos(2 * out[2]))), ref))
            secs.append(dt)
        if errs:
            rows.append(_row("scipy solve_bvp", tol, errs, secs, len(cases)))
    result = {"cases": [list(c) for c in cases], "reference": "scipy DOP853 shooting, rtol 1e-13",
              "reference_check": checks, "results": rows, **machine()}
    if limits:
        result.update(_time_limits(repeats))
    return result


def _row(method: str, tol: float, errs: list, secs: list, cases: int) -> dict:
    """One work-precision row; the method's name says on how many of the cases it converged when not all."""
    if len(errs) < cases:
        method += f" ({len(errs)}/{cases} cases converged)"
    return {"method": method, "tolerance": tol, "max_error": max(errs), "median_error": statistics.median(errs),
            "median_time": statistics.median(secs), "max_time": max(secs), "cases_converged": len(errs)}


def _time_limits(repeats: int) -> dict:
    """Median time of one critical half-angle, and the time of a 1,000-point chart of them."""
    def cold_limit():
        existence_limit.cache_clear()  # time the search, not the cache
        return critical_half_angle(40.0, 20.0)

    limit_time, _ = median_time(cold_limit, repeats)
    grid = [(phi, phi_w) for phi in np.linspace(30, 60, 25) for phi_w in np.linspace(0, 0.8, 40) * phi]
    t = time.perf_counter()
    for phi, phi_w in grid:
        try:
            critical_half_angle(phi, phi_w)
        except HopperError:
            pass
    return {"limit_time": limit_time, "chart_time": time.perf_counter() - t, "chart_points": len(grid)}


def format_table(result: dict) -> str:
    """The work-precision table as text."""
    lines = [f"Radial stress field, {len(result['cases'])} cases; error = max relative error of s_axis and "
             f"wall_normal against {result['reference']}",
             "reference vs solve_bvp (tol 1e-6): " + ", ".join("n/a" if c is None else f"{c:.1e}"
                                                              for c in result["reference_check"]),
             "", f"{'method':<44} {'tol':>7} {'max error':>10} {'median err':>10} {'median time':>12} {'max time':>10}"]
    for r in result["results"]:
        lines.append(f"{r['method']:<44} {r['tolerance']:7.0e} {r['max_error']:10.1e} {r['median_error']:10.1e} "
                     f"{r['median_time'] * 1e3:9.3f} ms {r['max_time'] * 1e3:7.2f} ms")
    if "chart_points" in result:
        lines += ["", f"critical half-angle (φ = 40°, φ_w = 20°, cone), median: {result['limit_time'] * 1e3:.1f} ms",
                  f"chart of {result['chart_points']} critical half-angles: {result['chart_time']:.2f} s"]
    lines.append(measured_on(result))
    return "\n".join(lines)


def format_markdown(result: dict) -> str:
    """The docs' work-precision table: one row per method and tolerance (max error, median time)."""
    lines = ["| method | tol | max error | median time per solve |", "|---|---|---|---|"]
    for r in result["results"]:
        lines.append(f"| {r['method']} | {r['tolerance']:.0e} | {r['max_error']:.1e} | {_ms(r['median_time'])} |")
    if "chart_points" in result:
        lines += ["", f"Critical half-angle (φ = 40°, φ_w = 20°, cone): {result['limit_time'] * 1e3:.1f} ms; "
                      f"{result['chart_points']:,} critical half-angles: {result['chart_time']:.1f} s."]
    lines += ["", measured_on(result)]
    return "\n".join(lines)


def _ms(seconds: float) -> str:
    ms = seconds * 1e3
    return f"{ms:.2f} ms" if ms < 10 else f"{ms:.1f} ms" if ms < 100 else f"{ms:.0f} ms"
