"""`hopper crosscheck`: calibrate a scene's material once, run the DEM at each half-angle, compare with the theory.

Output directory (all written atomically, so a killed sweep leaves only whole files):

    sweep.json          what the sweep is (scene, options, seeds, version): a rerun with other ones is refused
    calibration.json    φ, φ_w, the bulk density (hopper.dem.calibrate), or the one given with --calibration
    points/θ_seedS.json each finished run, half-angle θ and fill seed S (DEM result and record);
                        points/θ_seedS.checkpoint.npz while it runs
    fields/θ_seedS.csv  its time-averaged velocity and solid-fraction fields (a stagnant zone: v_vertical ≈ 0)
    points.csv          hopper.crosscheck.points.COLUMNS, for `hopper chart discharge --points`
    summary.json        material, theory, DEM transition, model errors (with the size term), points (the command's --json)
    index.png, discharge.png, fields.png    the charts (hopper.charts.crosscheck)

Each half-angle is a small ensemble of runs from several fill seeds (hopper.crosscheck.ensemble), which go to local
worker processes or a Dask cluster (hopper.crosscheck.executor); a sweep over outlet sizes (hopper.crosscheck.outlets)
shares the directory, the runs and the resume. A rerun of the same command skips the finished runs and resumes the
others from their checkpoints; a point file that is damaged (truncated, a key missing, a number that is not finite)
is run again. A non-empty directory without sweep.json is not written into, nor is any output that would replace an
input (the scene, --calibration).
"""
from __future__ import annotations

import concurrent.futures as cf
import json
import math
import os
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass

from hopper import __version__, files, validation
from hopper.provenance import machine
from hopper.crosscheck import ensemble, executor, index, points, scenes, theory
from hopper.crosscheck.engines import EngineChoice
from hopper.dem.scene import Scene, scene_from_dict
from hopper.errors import HopperError, InvalidInput, NonFiniteResult
from hopper.flow.correlations import BEVERLOO_K_SPHERES
from hopper.flow.size import describe
from hopper.scene import load_dem_scene

#: keys a calibration must have to be used (those of `hopper dem calibrate --json`)
CALIBRATION_KEYS = ("phi", "phi_error", "phi_w", "phi_w_error", "solid_fraction", "bulk_density")


def check_half_angles(half_angles: Sequence[float]) -> list[float]:
    """Distinct half-angles in (0°, 90°), sorted; InvalidInput for an empty list or one out of range."""
    if not half_angles:
        raise InvalidInput("--half-angles: no half-angle in the range")
    for t in half_angles:
        if not (math.isfinite(t) and 0.0 < t < 90.0):
            raise InvalidInput(f"--half-angles: {t:g}° is not between 0 and 90° (from the vertical)")
    angles = sorted(set(half_angles))
    if len({_key(t) for t in angles}) < len(angles):
        raise InvalidInput("--half-angles: two half-angles agree to six significant figures (their points would share "
                           "a file); use a coarser step")
    return angles


def _read_json(path: str, what: str) -> dict:
    try:
        with open(path, encoding="utf-8") as f:
            data = json.load(f)
    except (OSError, ValueError) as exc:
        raise InvalidInput(f"{what} {path!r}: cannot be read as JSON ({exc})") from None
    if not isinstance(data, dict):
        raise InvalidInput(f"{what} {path!r}: not a JSON object")
    return data


def write_json(path: str, data: dict, what: str) -> None:
    """`data` as indented JSON at `path`, atomically (hopper.files.write_text)."""
    files.write_text(path, json.dumps(data, indent=2, ensure_ascii=False) + "\n", what)


#: an angle's error (deg): from 0 to below a right angle
ANGLE_ERROR_RANGE = validation.Range(0.0, 90.0, "°", (True, False))
#: the range each calibration value must lie in: the angles' and the bulk density's are the API's
#: (hopper.validation), the solid fraction lies in (0, 1)
CALIBRATION_RANGES = {"phi": validation.FRICTION_ANGLE_RANGE, "phi_error": ANGLE_ERROR_RANGE,
                      "phi_w": validation.WALL_FRICTION_RANGE, "phi_w_error": ANGLE_ERROR_RANGE,
                      "solid_fraction": validation.Range(0.0, 1.0, "", (False, False)),
                      "bulk_density": validation.DENSITY_RANGE}


def check_calibration(data: dict, where: str) -> dict:
    """`data` if it has every CALIBRATION_KEYS value, a finite number in its CALIBRATION_RANGES; else InvalidInput
    naming `where` and the key."""
    for key in CALIBRATION_KEYS:
        value = data.get(key)
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            raise InvalidInput(f"{where}: {key} is missing or not a number (phi_w needs the wall test)")
        CALIBRATION_RANGES[key].check(f"{where}: {key}", value)
    return data


def load_calibration(path: str) -> dict:
    """A calibration as `hopper dem calibrate --json` writes it; InvalidInput naming a missing or bad key."""
    return check_calibration(_read_json(path, "calibration"), f"calibration {path!r}")


def _calibrate(scene: Scene, quick: bool, say: Callable[[str], None], calibrator: Callable | None = None) -> dict:
    from hopper.dem.calibrate import calibrate
    from hopper.dem.calibration_protocol import Protocol, quick_protocol

    say(f"crosscheck: calibrating the material ({'quick protocol' if quick else 'full protocol'}) ...")
    result = (calibrator or calibrate)(scene, quick_protocol(scene.dim) if quick else Protocol()).to_dict()
    say(f"crosscheck: φ = {result['phi']:.2f} ± {result['phi_error']:.2f}°, φ_w = {result['phi_w']:.2f} ± "
        f"{result['phi_w_error']:.2f}°, solid fraction {result['solid_fraction']:.3f} ({result['wall_time']:.0f} s)"
        + (f"; note: {result['message']}" if result["message"] else ""))
    return result


def base_scene(scene_file: str, quick: bool) -> Scene:
    """The scene a sweep starts from: the file's (a DEM scene, or a design scene with its DEM tables, read as `hopper
    dem run` reads it), checked, with run.stop_after_window (the discharge after the steady
    window is not measured) and, with `quick`, scenes.QUICK_PARTICLES particles."""
    scene = load_dem_scene(scene_file)
    scenes.check_sweepable(scene)
    data = scene.to_dict()
    data.setdefault("run", {})["stop_after_window"] = True
    scene = scene_from_dict(data)
    return scenes.quick(scene) if quick else scene


def _key(half_angle: float) -> str:
    return f"{half_angle:g}"


def _describe(rec: dict, plane: bool) -> str:
    symbol = "B" if plane else "d_o"
    v = rec["dimensionless_discharge"]
    i = rec["mass_flow_index"]
    flow = (f"{rec['flow_pattern']} flow (index {i:.3f}" + (f" ± {rec['index_error']:.2g})" if rec["index_error"]
                                                             is not None else ")") if i is not None else
            f"no flow pattern ({(rec.get('flow_pattern_reason') or 'no mass-flow index').split(':')[0]})")
    rate = (f"V/√(g {symbol}) = {v:.3f}" + (f" ± {rec['dimensionless_discharge_error']:.2g}"
                                           if rec["dimensionless_discharge_error"] is not None else "")
            if v is not None else "no discharge rate")
    return f"{rec['half_angle']:g}°: {rec['particles']} particles, {flow}, {rate} ({rec['wall_time']:.0f} s)"


#: fill seeds per point by default (hopper.crosscheck.ensemble): the full protocol, and --quick (a first look)
DEFAULT_SEEDS = {False: 3, True: 1}


@dataclass(frozen=True)
class Run:
    """One DEM run of a sweep: a half-angle (deg), a fill seed and, in a sweep over outlets, the outlet's size in
    particle diameters (None: the scene's own)."""

    half_angle: float
    seed: int
    outlet_ratio: float | None = None

    @property
    def name(self) -> str:
        """Its files' name: 'θ_seedS', or 'θ_DR_seedS' in a sweep over outlets."""
        ratio = "" if self.outlet_ratio is None else f"_D{self.outlet_ratio:g}"
        return f"{_key(self.half_angle)}{ratio}_seed{self.seed}"

    @property
    def label(self) -> str:
        ratio = "" if self.outlet_ratio is None else f", D/d = {self.outlet_ratio:g}"
        return f"{self.half_angle:g}°{ratio}, seed {self.seed}"


@dataclass(frozen=True)
class Setup:
    """What every sweep starts from: the base scene, the calibration, the fill seeds and the mass-flow threshold."""

    base: Scene
    calibration: dict
    seeds: list[int]

    @property
    def threshold(self) -> float:
        return self.base.measure["mass_flow_threshold"]


def prepare(scene_file: str, output: str, quick: bool, calibration_file: str | None, seeds: int | None, jobs: int,
            say: Callable[[str], None], calibrator: Callable | None, identity_extra: dict | None = None,
            warn_clogging: bool = True, identity_defaults: dict | None = None) -> Setup:
    """Check the options, make (or reopen) the output directory, warn of clogging at the base scene's outlet
    (`warn_clogging`; a sweep over outlets warns per outlet), and calibrate the material once
    (or take the given or saved calibration). A directory of another sweep (scene, options, seeds, calibration) is
    refused; `identity_defaults` are the values of options a directory written before they existed lacks (it is
    resumed when they are given their defaults)."""
    if jobs < 1:
        raise InvalidInput(f"--jobs {jobs}: need at least 1")
    output = os.path.abspath(output)  # the runs' checkpoint paths must mean the same on a Dask worker
    count = DEFAULT_SEEDS[quick] if seeds is None else seeds
    if count < 1:
        raise InvalidInput(f"--seeds {count}: need at least 1")
    base = base_scene(scene_file, quick)
    check_output_directory(output, [scene_file, calibration_file])
    fill_seeds = ensemble.seeds(base.seed, count)
    given = load_calibration(calibration_file) if calibration_file else None
    identity = {"scene": base.to_dict(), "quick": quick, "seeds": fill_seeds,
                "calibration": None if given is None else {k: given[k] for k in CALIBRATION_KEYS},
                **(identity_extra or {})}
    manifest = os.path.join(output, "sweep.json")
    if os.path.exists(manifest):
        saved = _read_json(manifest, "sweep").get("identity")
        if isinstance(saved, dict):
            saved = {**_plain(identity_defaults or {}), **saved}
        if saved != _plain(identity):
            raise InvalidInput(f"--output {output!r} holds a sweep of another scene or other options (or another "
                               "--calibration, --seeds or --outlets); use another directory (or remove it)")
    else:
        os.makedirs(output, exist_ok=True)
        write_json(manifest, {"identity": identity, "version": __version__}, "sweep.json")
    _make_folders(output)
    for warning in (scenes.clogging_warnings(base) if warn_clogging else []):
        say(f"crosscheck: warning: {warning}")
    cal_path = os.path.join(output, "calibration.json")
    if os.path.exists(cal_path):
        calibration = load_calibration(cal_path)
    else:
        calibration = given if given is not None else check_calibration(
            _calibrate(base, quick, say, calibrator),
            "the calibration of the scene's material (the material cannot be swept)")
        write_json(cal_path, calibration, "calibration.json")
    return Setup(base, calibration, fill_seeds)


def run_all(output: str, swept: dict[Run, Scene], threshold: float, jobs: int, scheduler,
            say: Callable[[str], None], on_point: Callable[[int, int], None] | None,
            engines: EngineChoice | None = None) -> tuple[dict, dict]:
    """Run every scene of `swept` not finished before (a damaged or another scene's point file is run again), on
    `jobs` local processes or the Dask cluster at `scheduler`, each in the engine `engines` picks for its size
    (hopper.crosscheck.engines; the in-house engine by default), saving each as it finishes; returns the records
    (each with its seed and velocity profile) and the fields, both by run."""
    engines = engines or EngineChoice()

    def task(run: Run) -> tuple:
        return (swept[run].to_dict(), _checkpoint(output, run), *engines.for_scene(swept[run].count))

    records: dict[Run, dict] = {}
    for run, scene in swept.items():
        saved = _saved_record(_point_file(output, run), scene, say)
        if saved is not None:
            records[run] = {**saved, "seed": run.seed}
    pending = [run for run in swept if run not in records]
    plane = next(iter(swept.values())).plane_flow
    total = len(swept)
    say(f"crosscheck: {total} runs, {len(records)} done before, {len(pending)} to run "
        + (f"on the Dask cluster at {scheduler}" if scheduler is not None else
           f"({min(jobs, max(len(pending), 1))} at a time)"))
    tell = on_point or (lambda done, total: None)
    tell(len(records), total)

    def failed(run: Run, exc: HopperError) -> None:
        records[run] = {**points.failed_record(swept[run], str(exc)), "seed": run.seed}
        say(f"crosscheck: [{len(records)}/{total}] {run.label}: the DEM run failed: {exc} (not kept: a rerun tries "
            "it again)")
        tell(len(records), total)

    def finished(run: Run, out: dict) -> None:
        scene = swept[run]
        rec = {**points.record(scene, out["dem"], threshold, out["engine"]), "seed": run.seed}
        if out["fields_csv"] is not None:
            files.write_text(_fields_file(output, run), out["fields_csv"], "fields")
        write_json(_point_file(output, run), {"scene": scene.to_dict(), "record": rec, "dem": out["dem"]}, "point")
        checkpoint = _checkpoint(output, run)
        if os.path.exists(checkpoint):
            os.remove(checkpoint)
        records[run] = rec
        say(f"crosscheck: [{len(records)}/{total}] {_describe(rec, plane)} ({run.label})"
            + (f"; {out['note']}" if out.get("note") else ""))
        tell(len(records), total)

    if scheduler is None and (jobs == 1 or len(pending) <= 1):
        for run in pending:
            try:
                out = points.run_point(*task(run))
            except HopperError as exc:
                failed(run, exc)
                continue
            finished(run, out)
    elif pending:
        with executor.pool_for(jobs, len(pending), scheduler) as pool:
            futures = {pool.submit(points.run_point, *task(run)): run for run in pending}
            for future in cf.as_completed(futures):
                try:
                    out = future.result()
                except HopperError as exc:
                    failed(futures[future], exc)
                    continue
                finished(futures[future], out)
    fields = {run: _read_fields(output, run, say) for run in swept}
    for run in swept:  # from the fields written, so that a resumed or older run has its profile too
        records[run] = {**records[run], "velocity_profile": points.velocity_profile(swept[run], fields[run])}
    return records, fields


def run_sweep(scene_file: str, half_angles: Sequence[float], output: str, jobs: int = 1, quick: bool = False,
              calibration_file: str | None = None, progress: Callable[[str], None] | None = None,
              charts: Callable[[dict, dict, str], None] | None = None, calibrator: Callable | None = None,
              on_point: Callable[[int, int], None] | None = None, seeds: int | None = None,
              scheduler=None, engines: EngineChoice | None = None) -> dict:
    """The sweep over half-angles (module docstring); returns the summary. Every half-angle is run from `seeds` fill
    seeds (DEFAULT_SEEDS; hopper.crosscheck.ensemble); `scheduler`: the address of a Dask cluster to run the points
    on (hopper.crosscheck.executor), else `jobs` local processes; `engines`: which DEM engine runs each point
    (hopper.crosscheck.engines; the in-house engine by default). progress(message) tells what happens;
    calibrator(scene, protocol) replaces hopper.dem.calibrate.calibrate (a progress bar around it); on_point(done,
    total) is called once the finished runs are known and after each run; charts(summary, fields, output) writes the
    charts (hopper.charts.crosscheck.save_sweep_charts; fields: the first seed's at each half-angle, None where it
    wrote none), none without it."""
    say = progress or (lambda msg: None)
    half_angles = check_half_angles(half_angles)
    setup = prepare(scene_file, output, quick, calibration_file, seeds, jobs, say, calibrator)
    base, calibration = setup.base, setup.calibration
    swept = {Run(t, s): scenes.with_seed(scenes.at_half_angle(base, t, calibration["solid_fraction"]), s)
             for t in half_angles for s in setup.seeds}
    start = time.perf_counter()
    records, fields = run_all(output, swept, setup.threshold, jobs, scheduler, say, on_point, engines)
    ensemble_points = [ensemble.point([records[Run(t, s)] for s in setup.seeds], setup.threshold)
                       for t in half_angles]
    summary = summarise(base, calibration, ensemble_points, setup.threshold, quick)
    summary.update(engine=(engines or EngineChoice()).describe(), wall_time=time.perf_counter() - start, **machine())
    check_finite(summary)  # before points.csv and summary.json are written from it
    files.write_text(os.path.join(output, "points.csv"), points.points_csv(summary["points"]), "points.csv")
    write_json(os.path.join(output, "summary.json"), summary, "summary.json")
    if charts is not None:
        charts(summary, {t: fields[Run(t, setup.seeds[0])] for t in half_angles}, output)
    return summary


#: what a sweep directory holds (module docstring): a non-empty directory without sweep.json is someone else's
OUTPUTS = ("sweep.json", "calibration.json", "points.csv", "summary.json", "index.png", "discharge.png", "fields.png",
           "profiles.png", "outlets.png")


def check_output_directory(output: str, inputs: Sequence[str | None]) -> None:
    """Refuse an --output that cannot be written, a non-empty directory that is not a sweep (its files would be
    overwritten: index.png, summary.json, ...), one whose outputs would replace an input, or one whose points/ or
    fields/ is not a folder. Nothing is created."""
    files.check_directory(output, "--output")
    if os.path.isdir(output) and os.listdir(output) and not os.path.exists(os.path.join(output, "sweep.json")):
        raise InvalidInput(f"--output {output!r} is a directory that holds files but no sweep (no sweep.json): its "
                           "files would be overwritten; use a new or empty directory")
    files.check_not_inputs([os.path.join(output, name) for name in OUTPUTS], inputs, "--output")
    for folder in ("points", "fields"):
        path = os.path.join(output, folder)
        if os.path.exists(path) and not os.path.isdir(path):  # os.makedirs: FileExistsError
            raise InvalidInput(f"--output {output!r}: {folder}/ is a file, not a folder; use a new directory")


def _make_folders(output: str) -> None:
    """points/ and fields/ of the sweep directory (check_output_directory checked them)."""
    for folder in ("points", "fields"):
        try:
            os.makedirs(os.path.join(output, folder), exist_ok=True)
        except OSError as exc:
            raise InvalidInput(f"--output {output!r}: cannot create {folder}/ ({exc.strerror or exc})") from None


def _saved_record(path: str, scene: Scene, say: Callable[[str], None]) -> dict | None:
    """The record of a finished point saved at `path` for `scene`; None (the point is run again) if there is none,
    if it is another scene's, or if the file is damaged (unreadable, truncated, a bad record: said so)."""
    if not os.path.exists(path):
        return None
    try:
        saved = _read_json(path, "point")
    except InvalidInput as exc:
        say(f"crosscheck: {exc}: the point is run again")
        return None
    if saved.get("scene") != _plain(scene.to_dict()):
        return None
    record = saved.get("record")
    problem = points.record_problem(record, scene.half_angle_deg)
    if problem:
        say(f"crosscheck: point {path!r} is damaged ({problem}): the point is run again")
        return None
    return record


def check_finite(data) -> None:
    """NonFiniteResult for the first number in `data` (nested dicts and lists) that is not finite."""
    if isinstance(data, float) and not math.isfinite(data):
        raise NonFiniteResult(f"the sweep's summary holds {data!r}: points.csv and summary.json are not written")
    if isinstance(data, dict):
        for value in data.values():
            check_finite(value)
    elif isinstance(data, (list, tuple)):
        for value in data:
            check_finite(value)


def _checkpoint(output: str, run: Run) -> str:
    return os.path.join(output, "points", f"{run.name}.checkpoint.npz")


def _point_file(output: str, run: Run) -> str:
    return os.path.join(output, "points", f"{run.name}.json")


def _fields_file(output: str, run: Run) -> str:
    return os.path.join(output, "fields", f"{run.name}.csv")


def _read_fields(output: str, run: Run, say: Callable[[str], None]) -> dict | None:
    """The velocity fields a point wrote (fields/θ.csv, hopper.dem.measure.read_fields_csv), or None without them;
    a damaged file is said and left out (the point keeps its numbers, without a velocity profile)."""
    from hopper.dem.measure import read_fields_csv

    path = _fields_file(output, run)
    if not os.path.exists(path):
        return None
    try:
        with open(path, encoding="utf-8") as f:
            return read_fields_csv(f.read())
    except (OSError, ValueError, IndexError) as exc:
        say(f"crosscheck: {path!r} is damaged ({exc}): the point keeps its numbers, without a velocity profile; "
            "remove the point's file in points/ to run it again")
        return None


def _plain(data: dict) -> dict:
    """`data` as it reads back from JSON (tuples as lists), to compare with what a file holds."""
    return json.loads(json.dumps(data))


def summarise(base: Scene, calibration: dict, records: list[dict], threshold: float, quick: bool) -> dict:
    """The sweep's numbers: material, theory, DEM transition (with the seeds' interval) and its differences from the
    theory's limit (and from the velocity limit and Arnold-McLean's closed form), the error of each discharge model
    against the DEM points in mass flow, and the points (`records`: hopper.crosscheck.ensemble.point, one per
    half-angle)."""
    geometry = base.geometry
    phi, phi_e = calibration["phi"], calibration["phi_error"]
    phi_w, phi_w_e = calibration["phi_w"], calibration["phi_w_error"]
    limit = theory.mass_flow_limit(geometry, phi, phi_e, phi_w, phi_w_e)
    dem = ensemble.transition(records, threshold)
    differences = {}
    for key in ("mass_flow_limit", "velocity_limit", "arnold_mclean", "chart_limit"):
        known = dem["transition_angle"] is not None and limit[key] is not None
        differences[key] = dem["transition_angle"] - limit[key] if known else None
        differences[f"{key}_reason"] = "" if known else (
            f"no DEM transition: {dem['transition_reason']}" if dem["transition_angle"] is None
            else f"no {key.replace('_', ' ')}: {limit[f'{key}_reason']}")
    return {
        "model": "crosscheck", "scene": base.name, "geometry": geometry,
        "quick": quick,
        "material": {"phi": phi, "phi_error": phi_e, "phi_w": phi_w, "phi_w_error": phi_w_e,
                     "bulk_density": calibration["bulk_density"], "solid_fraction": calibration["solid_fraction"],
                     "calibration_message": calibration.get("message", "")},
        "outlet": base.outlet, "converging_height": base.height, "particle_diameter": base.diameter,
        "density": base.density,
        "mass_flow_threshold": threshold,
        "mass_flow_index_definition": ("Johanson's mass-flow index: wall over centre mean speed at the same "
                                       "height (bands of 2 d, six heights of the converging section, steady "
                                       "window); mass flow if >= mass_flow_threshold"),
        "theory": limit,
        "dem_transition": dem,
        "transition_differences": differences,
        "model_errors": theory.model_errors(records, geometry, phi, phi_w, base.outlet, base.diameter),
        "model_errors_size_term": describe(base.diameter, BEVERLOO_K_SPHERES, geometry),
        "seeds": records[0]["seeds"],
        "without_flow_pattern": [{"half_angle": m["half_angle"], "seed": m["seed"], "status": m["status"],
                                  "flow_pattern_reason": m.get("flow_pattern_reason") or m["reason"]}
                                 for r in records for m in r["members"]
                                 if m["flow_pattern"] not in (index.MASS, index.FUNNEL)],
        "field_transition": theory.field_transition([r["half_angle"] for r in records], geometry, phi, phi_w,
                                                    base.outlet, base.height, base.measure["band"], threshold),
        "field_comparison": theory.field_comparison(records, geometry, phi, phi_w, base.outlet, base.height,
                                                    base.measure["band"]),
        "points": records,
        "source": points.source(base.name),
    }
