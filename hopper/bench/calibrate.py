"""`hopper bench calibrate`: the docs' calibration table (docs/reference.md §13.5). φ of discs and spheres against
the particle friction μ* (no rolling resistance) and the rolling friction μ_r (at μ* = 0.4), and φ_w against the
wall's friction μ_w (bulk μ* = 0.4), each measured by hopper.dem.calibrate with its default protocol, plus φ at a
four times stiffer contact (κ = 4000) as a check of the rigid limit.

The material (reduced units, DEM): mean diameter 1, dispersity 0.2 (diameters uniform in 0.8-1.2), density 1,
linear contacts K = 1e4 with restitution 0.5, K_t/K = 2/7, C_t/C = 0.5 (the scene defaults), rolling stiffness and
damping ratios at the scene defaults; pressure at stiffness number κ = K/(P d^(D−2)) = 1000; I = 1e-3 and 5e-4.
"""
from __future__ import annotations

import copy
import math
import time
from dataclasses import replace
from typing import Callable

from hopper.bench import machine

FRICTIONS = (0.0, 0.1, 0.2, 0.4, 0.8)
ROLLING_FRICTIONS = (0.05, 0.1, 0.2)
WALL_FRICTIONS = (0.1, 0.2, 0.4, 0.8)
BULK_FRICTION = 0.4
STIFFNESS_NUMBERS = (1000.0, 4000.0)

#: a valid scene around the material (the hopper part is never run)
BASE = {
    "scene": {"dimension": 2, "seed": 1, "gravity": 1.0, "name": "calibration reference material"},
    "particles": {"count": 1000, "diameter": 1.0, "dispersity": 0.2, "density": 1.0},
    "contact": {"stiffness": 1.0e4, "restitution": 0.5, "friction": BULK_FRICTION},
    "wall_contact": {"friction": 0.2, "rolling_friction": 0.0},
    "hopper": {"half_angle": 20.0, "outlet": 8.0, "height": 60.0, "bin_height": 100.0},
    "run": {"discharge_time": 10.0},
}


def reference_scene(dim: int, friction: float = BULK_FRICTION, rolling: float = 0.0, wall_friction: float = 0.2):
    """The reference material as a scene (module docstring) with the frictions given."""
    from hopper.dem.scene import scene_from_dict

    data = copy.deepcopy(BASE)
    data["scene"]["dimension"] = dim
    data["contact"].update(friction=friction, rolling_friction=rolling)
    data["wall_contact"]["friction"] = wall_friction
    return scene_from_dict(data)


def cases(quick: bool = False) -> list[dict]:
    """The table's runs: kind "bulk" (φ) or "wall" (φ_w), for dimension 2 and 3."""
    out = []
    for dim in (2, 3):
        for mu in FRICTIONS:
            out.append({"kind": "bulk", "dimension": dim, "friction": mu, "rolling_friction": 0.0,
                        "stiffness_number": STIFFNESS_NUMBERS[0]})
        for mur in ROLLING_FRICTIONS:
            out.append({"kind": "bulk", "dimension": dim, "friction": BULK_FRICTION, "rolling_friction": mur,
                        "stiffness_number": STIFFNESS_NUMBERS[0]})
        out.append({"kind": "bulk", "dimension": dim, "friction": BULK_FRICTION, "rolling_friction": 0.0,
                    "stiffness_number": STIFFNESS_NUMBERS[1]})
        for muw in WALL_FRICTIONS:
            out.append({"kind": "wall", "dimension": dim, "friction": BULK_FRICTION, "rolling_friction": 0.0,
                        "wall_friction": muw, "stiffness_number": STIFFNESS_NUMBERS[0]})
    if quick:
        out = [c for c in out if c["kind"] == "wall" or c["rolling_friction"] in (0.0, 0.1)
               and c["stiffness_number"] == STIFFNESS_NUMBERS[0] and c["friction"] in (0.0, 0.4, 0.8)]
    return out


def run_case(case: dict, quick: bool = False) -> dict:
    """One row: φ (with both rates, stress ratio, solid fraction) or φ_w (with the fit), and its wall time."""
    from hopper.dem.calibration_cells import measure_phi, measure_phi_w
    from hopper.dem.calibration_maps import pressure_for_stiffness, time_step, weighted_mean
    from hopper.dem.calibration_protocol import Protocol, quick_protocol

    scene = reference_scene(case["dimension"], case["friction"], case["rolling_friction"],
                            case.get("wall_friction", 0.2))
    protocol = quick_protocol(scene.dim) if quick else Protocol()
    pressure = pressure_for_stiffness(scene.particle_law, scene.dim, scene.diameter, case["stiffness_number"])
    dt = time_step(scene, pressure)
    start = time.perf_counter()
    row = dict(case)
    if case["kind"] == "bulk":
        (fast, slow), n, steps = measure_phi(scene, protocol, pressure, dt)
        phi, phi_e = weighted_mean([fast.phi, slow.phi], [fast.phi_error, slow.phi_error])
        nu, nu_e = weighted_mean([fast.solid_fraction, slow.solid_fraction],
                                 [fast.solid_fraction_error, slow.solid_fraction_error])
        mu, mu_e = weighted_mean([fast.stress_ratio, slow.stress_ratio],
                                 [fast.stress_ratio_error, slow.stress_ratio_error])
        row.update(phi=phi, phi_error=phi_e, phi_fast=fast.phi, phi_fast_error=fast.phi_error, phi_slow=slow.phi,
                   phi_slow_error=slow.phi_error, stress_ratio=mu, stress_ratio_error=mu_e, solid_fraction=nu,
                   solid_fraction_error=nu_e, principal_angle=0.5 * (fast.principal_angle + slow.principal_angle),
                   intermediate=fast.intermediate, intermediate_reason=fast.intermediate_reason, particles=n,
                   steps=steps,
                   rates_agree=abs(fast.phi - slow.phi) <= 2 * (fast.phi_error**2 + slow.phi_error**2) ** 0.5)
    else:
        wall, steps = measure_phi_w(scene, replace(protocol, wall=True), pressure, dt)
        row.update(phi_w=wall.phi_w, phi_w_error=wall.phi_w_error, fit_intercept=wall.intercept / 1e3,
                   fit_intercept_error=wall.intercept_error / 1e3, through_origin=wall.through_origin,
                   slip=min(w.slip for w in wall.loads), particles=wall.particles, steps=steps)
    row["wall_time"] = time.perf_counter() - start
    return row


def run_calibration_bench(quick: bool = False, progress: Callable[[str], None] | None = None) -> dict:
    """Every case of `cases` in turn (progress(message) before each), with the machine and the date."""
    rows = []
    start = time.perf_counter()
    todo = cases(quick)
    for k, case in enumerate(todo):
        if progress is not None:
            progress(f"[{k + 1}/{len(todo)}] {case}")
        rows.append(run_case(case, quick))
    return {"results": rows, "wall_time": time.perf_counter() - start, "quick": quick, **machine()}


def _pm(x: float, e: float, fmt: str = ".1f") -> str:
    return f"{x:{fmt}} ± {e:{fmt}}"


def format_markdown(result: dict) -> str:
    """Three tables: φ against μ* and μ_r (discs, spheres), φ_w against μ_w; wall times and the machine."""
    rows = result["results"]

    def bulk(dim, mu, mur, kappa=STIFFNESS_NUMBERS[0]):
        for r in rows:
            if (r["kind"], r["dimension"], r["friction"], r["rolling_friction"], r["stiffness_number"]) == (
                    "bulk", dim, mu, mur, kappa):
                return r
        return None

    def cell(r) -> str:
        if r is None:
            return "—"
        flag = "" if r["rates_agree"] else " (rates differ)"
        return (f"{_pm(r['phi'], r['phi_error'])}° ({_pm(r['stress_ratio'], r['stress_ratio_error'], '.3f')}; "
                f"ν {r['solid_fraction']:.3f}){flag}")

    lines = ["φ (DEM) against the particle friction μ* and the rolling friction μ_r; in brackets σ_xy/σ_yy and the "
             "solid fraction ν:", "", "| μ* | μ_r | discs (2D) | spheres (3D) |", "|---|---|---|---|"]
    for mu in FRICTIONS:
        lines.append(f"| {mu:g} | 0 | {cell(bulk(2, mu, 0.0))} | {cell(bulk(3, mu, 0.0))} |")
    for mur in ROLLING_FRICTIONS:
        lines.append(f"| {BULK_FRICTION:g} | {mur:g} | {cell(bulk(2, BULK_FRICTION, mur))} | "
                     f"{cell(bulk(3, BULK_FRICTION, mur))} |")
    k1 = STIFFNESS_NUMBERS[1]
    lines.append(f"| {BULK_FRICTION:g} (κ = {k1:g}) | 0 | {cell(bulk(2, BULK_FRICTION, 0.0, k1))} | "
                 f"{cell(bulk(3, BULK_FRICTION, 0.0, k1))} |")
    lines += ["", f"φ_w (DEM) against the wall friction μ_w (bulk μ* = {BULK_FRICTION:g}); arctan μ_w is the "
              "bound for a flat wall; in brackets the smallest slip over the loads (1: the layer slides on the "
              "wall, well below 1: it shears inside) and whether the wall yield locus misses the origin:", "",
              "| μ_w | arctan μ_w | discs (2D) | spheres (3D) |", "|---|---|---|---|"]
    for muw in WALL_FRICTIONS:
        cells = []
        for dim in (2, 3):
            r = next((r for r in rows if r["kind"] == "wall" and r["dimension"] == dim
                      and r["wall_friction"] == muw), None)
            cells.append("—" if r is None else f"{_pm(r['phi_w'], r['phi_w_error'])}° (slip {r['slip']:.2f}"
                         f"{'' if r['through_origin'] else '; locus misses the origin'})")
        lines.append(f"| {muw:g} | {math.degrees(math.atan(muw)):.1f}° | {cells[0]} | {cells[1]} |")
    per = {dim: sum(r["wall_time"] for r in rows if r["dimension"] == dim) for dim in (2, 3)}
    lines += ["", f"Wall time {result['wall_time'] / 60:.0f} min in all (discs {per[2] / 60:.0f} min, spheres "
              f"{per[3] / 60:.0f} min) on {result['machine']}, {result['date']}."]
    return "\n".join(lines)
