"""One swept DEM point: run it (in a worker process), reduce it to what the sweep compares, and points.csv.

Dimensionless discharge of a DEM run (as the models define it, hopper.flow.discharge):

    V / √(g D),   V = W / (ρ_b A_o),   ρ_b = ν ρ_s,

W the measured mass flow rate (kg/s; per metre of depth in 2D), A_o = π D²/4 for a cone (D the outlet diameter) and
A_o = B per metre of depth for a wedge (B the slot width), ν the solid fraction of the settled fill in the core of
the converging section (hopper.dem.measure.bulk_solid_fraction), ρ_s the particle density. Its error is the rate's
(blocks of the steady window); ν is taken as exact.
"""
from __future__ import annotations

import contextlib
import csv
import io
import math
import os
import signal
import threading
import time
from collections.abc import Iterator
from typing import TYPE_CHECKING

from hopper import __version__
from hopper.crosscheck import index
from hopper.dem.scene import Scene, scene_from_dict
from hopper.dem.simulate import unsettled_caveat
from hopper.errors import InvalidInput

if TYPE_CHECKING:
    from multiprocessing.synchronize import Event

#: points.csv: readable by `hopper chart discharge --points` (hopper.flow.measured)
COLUMNS = ("half_angle_deg", "dimensionless_discharge", "error", "flow_pattern", "mass_flow_index", "index_error",
           "source")
#: seconds of wall time between a point's checkpoints (a killed sweep resumes from them)
CHECKPOINT_EVERY = 60.0


#: seconds between a worker's checks that the sweep that started it is still there
PARENT_POLL = 1.0
#: set in a sweep's worker processes (watch_sweep): that this process is one, and its sweep's stop event
_worker = {"in_sweep": False, "stop": None}


def watch_sweep(parent: int, stop: Event | None = None) -> None:
    """Worker initializer. End this worker when the sweep process `parent` is gone (killed without cleaning up), so
    that no orphan goes on computing, or writes a checkpoint that a resumed sweep is writing too. When the sweep
    sets `stop` (a multiprocessing Event: Ctrl-C or an error in the sweep), interrupt the point this worker runs,
    as Ctrl-C would (it saves its checkpoint), and start no other (run_point): a point the pool had already handed
    to a worker cannot be cancelled, and would otherwise run to its end while the sweep waits."""
    def watch() -> None:
        interrupted = False
        while os.getppid() == parent:
            if stop is None or interrupted:
                time.sleep(PARENT_POLL)
            elif stop.wait(PARENT_POLL):
                os.kill(os.getpid(), signal.SIGINT)  # taken by a running point, ignored by an idle worker
                interrupted = True
        os._exit(1)

    signal.signal(signal.SIGINT, signal.SIG_IGN)  # an idle worker ignores Ctrl-C; run_point takes it while it runs
    _worker.update(in_sweep=True, stop=stop)
    threading.Thread(target=watch, daemon=True).start()  # after: its SIGINT must not end the worker's start-up


@contextlib.contextmanager
def _ctrl_c_while_running() -> Iterator[None]:
    """In a sweep's worker, Ctrl-C is taken (Simulation.run then saves the checkpoint) only while a point runs, and
    ignored again after; a point of a sweep that has stopped is not started. Elsewhere nothing is changed."""
    if not _worker["in_sweep"]:
        yield
        return
    signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        if _worker["stop"] is not None and _worker["stop"].is_set():  # checked after the handler is in place: a
            raise KeyboardInterrupt  # stop set since is answered by the SIGINT that watch_sweep sends
        yield
    finally:
        signal.signal(signal.SIGINT, signal.SIG_IGN)


def run_point(scene_data: dict, checkpoint: str, engine: str = "hopper", ranks: int = 1) -> dict:
    """Run one swept scene to the end, resuming from `checkpoint` if it exists and saving it as it goes; returns
    the DEM result (DemResult.to_dict), its velocity fields as CSV (None without fields), a note (why a checkpoint
    that does not belong to this scene was not used) and the engine. With engine "lammps" the scene runs in LAMMPS
    on `ranks` MPI ranks from its fill (no checkpoint; the deck is written beside the checkpoint, NAME.lmp;
    hopper.crosscheck.engines). Runs in a worker."""
    from hopper.dem.measure import fields_csv
    from hopper.dem.simulate import Simulation

    scene = scene_from_dict(scene_data)
    if engine == "lammps":
        from hopper.crosscheck.engines import mpi_ranks
        from hopper.dem.lammps_engine import run_scene

        with _ctrl_c_while_running():
            dem, fields = run_scene(scene, checkpoint.removesuffix(".checkpoint.npz") + ".lmp", ranks)
        return {"dem": dem, "fields_csv": None if fields is None else fields_csv(fields), "note": "",
                "engine": f"LAMMPS engine on {mpi_ranks(ranks)}"}
    note = ""
    sim = None
    with _ctrl_c_while_running():
        if os.path.exists(checkpoint):
            try:
                sim = Simulation.resume(scene, checkpoint)
            except InvalidInput as exc:  # another scene's or another version's: this point starts again
                note = (f"checkpoint {os.path.basename(checkpoint)} not used ({exc}); the point was run from the "
                        "start and the checkpoint overwritten")
        sim = sim or Simulation(scene)
        result = sim.run(checkpoint=checkpoint, checkpoint_every_s=CHECKPOINT_EVERY)
    return {"dem": result.to_dict(), "fields_csv": None if result.fields is None else fields_csv(result.fields),
            "note": note, "engine": HOPPER_ENGINE}


def velocity_profile(scene: Scene, fields: dict | None) -> dict | None:
    """The DEM run's radial velocity profile F(θ)/F(θ_ref) in its converging section, with the height slabs' standard
    error (hopper.crosscheck.profiles.dem_profile); None without fields, for a flat bottom (no apex), or where fewer
    than two slabs have particles on the axis."""
    from hopper.crosscheck.profiles import dem_profile

    if fields is None or scene.flat:
        return None
    profile = dem_profile(fields, 0 if scene.plane_flow else 1, scene.theta, scene.outlet, scene.height)
    return None if profile is None else profile.to_dict()


#: the in-house engine, as a point's source names it
HOPPER_ENGINE = "hopper engine"


def source(scene_name: str, engine: str = HOPPER_ENGINE) -> str:
    """What a point is: DEM, of which scene, by which engine and version (the `source` column)."""
    return f"DEM (not measured): {scene_name}, {engine}, hopper {__version__}"


#: why a DEM point whose discharge did not run through the steady window has no flow pattern (its status)
_CUT = {"clogged": "clogged", "stalled": "stalled", "window not reached": "cut short",
        "too few samples": "too few samples"}


def _pattern(dem: dict, threshold: float) -> tuple[str | None, float | None, float | None, str | None]:
    """(flow_pattern, mass-flow index, its error, flow_pattern_reason) of a DEM result: a run that clogged, stalled
    or was cut short before the end of its steady window has an index over a truncated window, which tells no flow
    pattern: the pattern and the index are None and the reason is the status ("clogged", "cut short", ...)."""
    if dem["status"] != "measured":
        return None, None, None, f"{_CUT.get(dem['status'], dem['status'])}: {dem['reason']}"
    mfi = dem["flow_pattern_metric"]
    return (index.flow_pattern(mfi, threshold), mfi, dem["flow_pattern_metric_error"],
            None if mfi is not None else dem["flow_pattern_reason"])


def record(scene: Scene, dem: dict, threshold: float, engine: str = HOPPER_ENGINE) -> dict:
    """The sweep's view of one DEM result (module docstring): half-angle, particles, the dimensionless discharge
    with its error, the mass-flow index with its error and the flow pattern, and why a quantity is missing (the
    sweep adds the velocity profile from the fields it wrote, `velocity_profile`)."""
    rate, rate_error, nu = dem["mass_flow_rate"], dem["mass_flow_rate_error"], dem["bulk_solid_fraction"]
    value = error = None
    reason = ""
    if rate is None:
        reason = f"no discharge rate ({dem['status']}): {dem['reason']}"
    elif not nu:
        reason = "no bulk solid fraction (the fill has no core in the converging section)"
    else:
        area = scene.outlet if scene.plane_flow else math.pi * scene.outlet**2 / 4.0  # a slot's A_o per metre
        velocity = rate / (nu * scene.density * area)
        value = velocity / math.sqrt(scene.gravity * scene.outlet)
        error = value * rate_error / rate if rate_error is not None else None
    pattern, mfi, mfi_error, pattern_reason = _pattern(dem, threshold)
    if mfi is None:
        reason = (reason + "; " if reason else "") + f"no mass-flow index: {pattern_reason}"
    if dem.get("settled") is False:  # kept, and said: its rate is of a bed still moving (hopper.dem.simulate)
        reason = (reason + "; " if reason else "") + unsettled_caveat(dem["settle_kinetic_energy"],
                                                                      dem["settle_kinetic_energy_threshold"])
    return {"half_angle": scene.half_angle_deg, "particles": scene.count,
            "dimensionless_discharge": value, "dimensionless_discharge_error": error,
            "mass_flow_index": mfi, "index_error": mfi_error, "flow_pattern": pattern,
            "flow_pattern_reason": pattern_reason,
            "mass_flow_rate": rate, "mass_flow_rate_error": rate_error, "bulk_solid_fraction": nu,
            "status": dem["status"], "reason": reason, "wall_time": dem["wall_time"], "steps": dem["steps"],
            "run_end": dem["run_end"], "source": source(scene.name, engine), "settled": dem.get("settled")}


#: a record's numbers that may be missing (None), those that may not, and its texts (record, failed_record)
RECORD_OPTIONAL = ("dimensionless_discharge", "dimensionless_discharge_error", "mass_flow_index", "index_error",
                   "mass_flow_rate", "mass_flow_rate_error", "bulk_solid_fraction")
RECORD_NUMBERS = ("half_angle", "particles", "wall_time", "steps")
RECORD_TEXTS = ("flow_pattern", "status", "reason", "run_end", "source")
#: texts that may be missing (None): a clogged, stalled or cut-short run has no flow pattern
RECORD_OPTIONAL_TEXTS = ("flow_pattern",)


def record_problem(rec, half_angle: float) -> str:
    """What makes `rec` (read back from a point file) unusable, '' if nothing: not a record, a key missing, a number
    that is not a finite number (None allowed in RECORD_OPTIONAL), a text that is not text, another half-angle."""
    if not isinstance(rec, dict):
        return "no record"
    for key in RECORD_OPTIONAL + RECORD_NUMBERS + RECORD_TEXTS:
        if key not in rec:
            return f"{key} is missing"
        value = rec[key]
        if key in RECORD_TEXTS:
            if not isinstance(value, str) and not (value is None and key in RECORD_OPTIONAL_TEXTS):
                return f"{key} is not text"
        elif not (value is None and key in RECORD_OPTIONAL) and (
                isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value)):
            return f"{key} = {value!r} is not a finite number"
    if rec["half_angle"] != half_angle:
        return f"its half-angle is {rec['half_angle']:g}°"
    return ""


def failed_record(scene: Scene, message: str) -> dict:
    """A point whose DEM run failed (DemRunFailed and the like): no numbers, the reason."""
    return {"half_angle": scene.half_angle_deg, "particles": scene.count, "dimensionless_discharge": None,
            "dimensionless_discharge_error": None, "mass_flow_index": None, "index_error": None,
            "flow_pattern": index.UNDETERMINED, "mass_flow_rate": None, "mass_flow_rate_error": None,
            "bulk_solid_fraction": None, "status": "failed", "reason": f"the DEM run failed: {message}",
            "wall_time": 0.0, "steps": 0, "run_end": "failed",
            "source": source(scene.name)}


def cell(x: float | None) -> str:
    """A CSV cell: '' for None, else six significant figures."""
    return "" if x is None else f"{x:.6g}"


def points_csv(records: list[dict]) -> str:
    """points.csv (COLUMNS) for the points with a dimensionless discharge, in order of half-angle; the others are in
    the summary with their reason."""
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(COLUMNS)
    for r in sorted(records, key=lambda r: r["half_angle"]):
        if r["dimensionless_discharge"] is None:
            continue
        writer.writerow([f"{r['half_angle']:g}", cell(r["dimensionless_discharge"]),
                         cell(r["dimensionless_discharge_error"]), r["flow_pattern"], cell(r["mass_flow_index"]),
                         cell(r["index_error"]), r["source"]])
    return buffer.getvalue()
