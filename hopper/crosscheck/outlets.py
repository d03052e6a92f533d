"""`hopper crosscheck --outlets`: the DEM over outlet sizes at fixed half-angles, and Beverloo's law fitted to it.

Each half-angle is run at several outlet sizes R = D/d (B/d for a slot), keeping the converging height and the
fill height in outlet diameters (hopper.crosscheck.scenes.at_outlet), each from the sweep's fill seeds
(hopper.crosscheck.ensemble). Per half-angle the dimensionless discharges V/√(g D) of the points are fitted, by
weighted least squares with the points' errors, to Beverloo's form (Beverloo, Leniger & van de Velde 1961, Chem.
Eng. Sci. 15, 260–269; docs/reference.md §4.1):

    cone:  W = C ρ_b √g (D − k d)^(5/2)   ⇔   V/√(g D) = C_∞ (1 − k/R)^(5/2),   C_∞ = 4 C/π,
    slot:  W = C ρ_b √g (B − k d)^(3/2) per metre of slot   ⇔   V/√(g B) = C_∞ (1 − k/R)^(3/2),   C_∞ = C,

with V = W/(ρ_b A_o) as the DEM points define it (hopper.crosscheck.points), C_∞ the DEM's dimensionless discharge
extrapolated to D/d → ∞ and k the empty-annulus size correction of this material; the fit and the continuum models
beside it are hopper.crosscheck.beverloo_fit's. All points are DEM results of this contact model, not measurements.
"""
from __future__ import annotations

import csv
import io
import math
import os
import time
from collections.abc import Callable, Sequence

from hopper import files
from hopper.provenance import machine
from hopper.crosscheck import ensemble, index, points, scenes, sweep
from hopper.crosscheck.beverloo_fit import fits
from hopper.crosscheck.engines import EngineChoice
from hopper.dem.scene import MAX_STATIC_OVERLAP, Scene
from hopper.errors import InvalidInput


def check_outlets(ratios: Sequence[float]) -> list[float]:
    """Distinct outlet sizes in particle diameters (> 1), sorted; InvalidInput for fewer than three (two constants
    are fitted) or one out of range."""
    for r in ratios:
        if not (math.isfinite(r) and r > 1.0):
            raise InvalidInput(f"--outlets: {r:g} is not an outlet size in particle diameters (need more than 1)")
    out = sorted(set(ratios))
    if len({f"{r:g}" for r in out}) < len(out):
        raise InvalidInput("--outlets: two sizes agree to six significant figures (their runs would share a file)")
    if len(out) < 3:
        raise InvalidInput(f"--outlets: {len(out)} distinct sizes; the fit of C and k needs at least 3")
    return out


def run_outlet_sweep(scene_file: str, half_angles: Sequence[float], outlets: Sequence[float], output: str,
                     jobs: int = 1, quick: bool = False, calibration_file: str | None = None,
                     progress: Callable[[str], None] | None = None, calibrator: Callable | None = None,
                     on_point: Callable[[int, int], None] | None = None, seeds: int | None = None,
                     scheduler=None, engines: EngineChoice | None = None,
                     charts: Callable[[dict, str], None] | None = None,
                     max_overlap: float | None = None, max_particle_steps: float | None = None) -> dict:
    """The sweep over outlet sizes (module docstring) with hopper.crosscheck.sweep's directory, resume, seeds,
    executors and engines (hopper.crosscheck.engines: the large outlets may run in LAMMPS); returns the summary
    (also summary.json, and points.csv with a row per half-angle and outlet); charts(summary, output) writes its
    chart (hopper.charts.crosscheck.save_outlet_charts; None: no chart). Where an outlet's deeper fill would press the
    contacts together by `max_overlap` of the smallest diameter or more (None: the most a scene accepts,
    MAX_STATIC_OVERLAP), its contacts are stiffened just enough
    (hopper.crosscheck.scenes.stiffen); each point records the stiffness it ran with. An outlet whose run may take
    more than the package's work limit at its step limits gets `max_particle_steps` as its own (None: it is refused;
    hopper.crosscheck.scenes.allow_work)."""
    say = progress or (lambda msg: None)
    half_angles = sweep.check_half_angles(half_angles)
    outlets = check_outlets(outlets)
    max_overlap = scenes.check_max_overlap(max_overlap)
    max_particle_steps = scenes.check_max_particle_steps(max_particle_steps)
    setup = sweep.prepare(scene_file, output, quick, calibration_file, seeds, jobs, say, calibrator,
                          identity_extra={"outlets": outlets, "max_overlap": max_overlap,
                                          "max_particle_steps": max_particle_steps}, warn_clogging=False,
                          identity_defaults={"max_overlap": MAX_STATIC_OVERLAP, "max_particle_steps": None})
    base, cal = setup.base, setup.calibration
    at = {(t, r): scenes.at_outlet(base, r, t, cal["solid_fraction"], max_overlap, setup.seeds, max_particle_steps)
          for t in half_angles for r in outlets}
    for r in outlets:  # clogging depends on the outlet: warn for each size that the literature says may clog
        for warning in scenes.clogging_warnings(at[(half_angles[0], r)]):
            say(f"crosscheck: warning: {warning}")
    swept = {sweep.Run(t, s, r): scenes.with_seed(at[(t, r)], s)
             for t in half_angles for r in outlets for s in setup.seeds}
    start = time.perf_counter()
    engines = engines or EngineChoice()
    records, _ = sweep.run_all(output, swept, setup.threshold, jobs, scheduler, say, on_point, engines)
    pts = [{**ensemble.point([records[sweep.Run(t, s, r)] for s in setup.seeds], setup.threshold), "outlet_ratio": r,
            **stiffness_of(at[(t, r)]), "max_particle_steps": at[(t, r)].run["max_particle_steps"]}
           for t in half_angles for r in outlets]
    geometry = base.geometry
    summary = {"model": "crosscheck outlets", "scene": base.name, "geometry": geometry, "engine": engines.describe(),
               "quick": quick, "seeds": setup.seeds, "outlets": outlets,
               "material": {k: cal[k] for k in ("phi", "phi_error", "phi_w", "phi_w_error", "bulk_density",
                                                "solid_fraction")},
               "particle_diameter": base.diameter, "density": base.density,
               "mass_flow_threshold": setup.threshold, "max_overlap": max_overlap, **stiffness_of(base),
               "max_particle_steps": max_particle_steps,
               "fit_form": ("V/√(g D) = C_∞ (1 − k d/D)^n, n = 5/2 (cone) or 3/2 (slot per metre): Beverloo's "
                            "W = C ρ_b √g (D − k d)^n"),
               "fits": fits(pts, geometry, cal["phi"], cal["phi_w"], base.diameter), "points": pts,
               "source": points.source(base.name), "wall_time": time.perf_counter() - start, **machine()}
    sweep.check_finite(summary)
    files.write_text(os.path.join(output, "points.csv"), outlet_points_csv(pts), "points.csv")
    sweep.write_json(os.path.join(output, "summary.json"), summary, "summary.json")
    if charts is not None:
        charts(summary, output)
    return summary


def stiffness_of(scene: Scene) -> dict[str, float]:
    """The normal stiffness of a scene's [contact] and [wall_contact] laws (N/m, per metre of depth for discs, or
    N/m² for Hertz), as {table}_stiffness."""
    return {"contact_stiffness": scene.particle_law.stiffness, "wall_contact_stiffness": scene.wall_law.stiffness}


#: points.csv of a sweep over outlets
OUTLET_COLUMNS = ("half_angle_deg", "outlet_ratio", "dimensionless_discharge", "error", "seed_scatter",
                  "flow_pattern", "mass_flow_index", "index_error", "source")


def outlet_points_csv(pts: list[dict]) -> str:
    """One row per half-angle and outlet with a discharge rate (OUTLET_COLUMNS)."""
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(OUTLET_COLUMNS)
    for p in pts:
        if p["dimensionless_discharge"] is None:
            continue
        writer.writerow([f"{p['half_angle']:g}", f"{p['outlet_ratio']:g}", points.cell(p["dimensionless_discharge"]),
                         points.cell(p["dimensionless_discharge_error"]),
                         points.cell(p["dimensionless_discharge_seed_scatter"]), p["flow_pattern"] or index.UNDETERMINED,
                         points.cell(p["mass_flow_index"]), points.cell(p["index_error"]), p["source"]])
    return buffer.getvalue()
