"""The conical mass-flow limit against Arnold–McLean's closed form (`hopper bench limits`): the docs' grid.

The limit is the largest half-angle with a radial stress field (hopper.stress.limits, docs/reference.md §3.1);
Arnold & McLean's formula approximates Jenike's boundary and is, as found numerically, the s(0) → 0 limit of the
same field. Each cell: limit, Arnold–McLean and their difference in degrees, or why a cell has no value.
"""
from __future__ import annotations

import statistics
import time

from hopper.bench import machine
from hopper.errors import HopperError

PHIS = (25.0, 30.0, 40.0, 50.0, 60.0)
PHI_WS = (0.0, 10.0, 20.0, 30.0, 40.0)


def run_limits_bench(phis=PHIS, phi_ws=PHI_WS) -> dict:
    """Limit and Arnold–McLean (deg) over φ × φ_w, with the time of each limit (cold: the cache is cleared)."""
    from hopper.stress.limits import arnold_mclean_half_angle, critical_half_angle, existence_limit

    rows, times = [], []
    for phi in phis:
        for phi_w in phi_ws:
            cell = {"phi": phi, "phi_w": phi_w, "critical_half_angle": None, "arnold_mclean": None, "reason": None}
            if phi_w >= phi:
                cell["reason"] = "φ_w ≥ φ"
                rows.append(cell)
                continue
            existence_limit.cache_clear()
            start = time.perf_counter()
            try:
                cell["critical_half_angle"] = critical_half_angle(phi, phi_w)
            except HopperError as exc:
                cell["reason"] = str(exc)
            times.append(time.perf_counter() - start)
            try:
                cell["arnold_mclean"] = arnold_mclean_half_angle(phi, phi_w)
            except HopperError as exc:
                cell["reason"] = cell["reason"] or str(exc)
            rows.append(cell)
    return {"results": rows, "median_time": statistics.median(times), "max_time": max(times), **machine()}


def format_markdown(result: dict) -> str:
    """limit / Arnold–McLean (difference) in degrees; — where there is no limit (no field at any angle, φ_w ≥ φ);
    under it the time per limit and the machine and date."""
    from hopper.bench import measured_on

    cells = {(r["phi"], r["phi_w"]): r for r in result["results"]}
    phis = sorted({r["phi"] for r in result["results"]})
    phi_ws = sorted({r["phi_w"] for r in result["results"]})
    lines = ["Cone: the radial field's existence limit / Arnold–McLean (their difference), degrees from the vertical; "
             "—: no limit (no field at any half-angle, or φ_w ≥ φ).", "",
             "| φ \\ φ_w | " + " | ".join(f"{w:g}°" for w in phi_ws) + " |", "|---|" + "---|" * len(phi_ws)]
    for phi in phis:
        out = []
        for phi_w in phi_ws:
            r = cells[phi, phi_w]
            limit, am = r["critical_half_angle"], r["arnold_mclean"]
            out.append("—" if limit is None or am is None or am <= 0 else
                       f"{limit:.2f} / {am:.2f} ({round(limit - am, 2) + 0.0:+.2f})")  # + 0.0: no "-0.00"
        lines.append(f"| {phi:g}° | " + " | ".join(out) + " |")
    lines += ["", f"Time per limit (cold: its cache cleared): median {result['median_time'] * 1e3:.1f} ms, max "
              f"{result['max_time'] * 1e3:.1f} ms.", "", measured_on(result)]
    return "\n".join(lines)
