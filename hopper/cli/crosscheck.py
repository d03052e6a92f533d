"""CLI: `hopper crosscheck SCENE.toml --half-angles A:B:STEP` (the DEM swept over the half-angle against the radial
field, on the calibrated material; hopper.crosscheck)."""
from __future__ import annotations

import os

import click

from hopper.cli import options
from hopper.cli.app import bench, emit, interrupted, main
from hopper.crosscheck.engines import ENGINES, LAMMPS_ABOVE, choose
from hopper.errors import InvalidInput


@main.command("crosscheck")
@click.argument("scene_file", type=click.Path(dir_okay=False))
@click.option("--half-angles", "half_angles", required=True, metavar="A1,A2,...",
              help="hopper half-angles to sweep: numbers or start:stop:step ranges (stop included), comma-separated "
                   "[deg]")
@click.option("--outlets", default=None, metavar="R1,R2,...",
              help="also sweep the outlet size, at each half-angle: outlet diameters (slot widths) in particle "
                   "diameters, at least 3, e.g. 6,8,12,16,24; converging and fill heights kept in outlet diameters, "
                   "and Beverloo's C and k fitted per half-angle [-]")
@click.option("--max-overlap", "max_overlap", type=float, default=None, metavar="FRACTION",
              help="with --outlets: where an outlet's deeper fill would press the contacts together by this fraction "
                   "of the smallest diameter or more, stiffen its contacts just enough (default: the most a DEM scene "
                   "accepts, 0.01: hopper.dem.scene.MAX_STATIC_OVERLAP) [-]")
@click.option("--max-particle-steps", "max_particle_steps", type=float, default=None, metavar="N",
              help="with --outlets: an outlet whose run may take more than the DEM's work limit (count × its step "
                   "limits; the runs stop once their window has passed, much sooner) may take up to N [-]")
@click.option("--jobs", type=int, default=None,
              help="DEM runs in parallel processes (default: the number of cores) [-]")
@click.option("--quick", is_flag=True,
              help="a first look: the scene scaled to 1500 spheres or 400 discs at its own half-angle (the others "
                   "keep its fill height), the quick calibration protocol and one fill seed")
@click.option("--seeds", type=click.IntRange(min=1), default=None,
              help="fill seeds per half-angle, from the scene's seed on (default 3, 1 with --quick) [-]")
@click.option("--scheduler", default=None, metavar="ADDRESS",
              help="run the DEM points on the Dask cluster at ADDRESS (e.g. tcp://host:8786; needs hopper[dask] "
                   "and a file system the workers share with DIR) instead of local processes")
@click.option("--engine", type=click.Choice(ENGINES), default="hopper", show_default=True,
              help="the DEM engine of each point: the in-house engine, LAMMPS (the extra hopper[lammps]) on --np "
                   "ranks, or auto: LAMMPS for points of more than --lammps-above particles when --np > 1")
@click.option("--np", "ranks", type=click.IntRange(min=1), default=1, show_default=True,
              help="MPI ranks of a LAMMPS point (each of the --jobs points at a time takes this many cores) [-]")
@click.option("--lammps-above", "lammps_above", type=click.IntRange(min=0), default=LAMMPS_ABOVE, show_default=True,
              help="with --engine auto: points of more particles than this run in LAMMPS [-]")
@click.option("--output", "-o", "output", default="crosscheck", show_default=True, metavar="DIR",
              help="directory for points.csv, summary.json, the charts and each point (a rerun resumes there)")
@click.option("--calibration", "calibration_file", type=click.Path(dir_okay=False), default=None,
              help="use this calibration (the JSON of `hopper dem calibrate --json`) instead of calibrating")
@click.option("--markdown", is_flag=True, help="print the points as the docs' table")
@options.JSON
def crosscheck(scene_file: str, half_angles: str, outlets: str | None, max_overlap: float | None,
               max_particle_steps: float | None, jobs: int | None, quick: bool, seeds: int | None,
               scheduler: str | None, engine: str, ranks: int, lammps_above: int, output: str,
               calibration_file: str | None, markdown: bool, as_json: bool) -> None:
    """Theory meets DEM: calibrate the material of SCENE_FILE (φ, φ_w), run the DEM at each half-angle (the same
    outlet and fill height) and compare the flow pattern and the discharge with the radial stress field.

    DEM points are DEM results, not measurements. Exit status: 0 done (a point that measured no rate is reported and
    left out of the means and fits); 2 bad input; 130 interrupted (rerun the same command to resume: finished points
    are kept, running ones resume from their checkpoints)."""
    from hopper.charts.crosscheck import save_outlet_charts, save_sweep_charts
    from hopper.cli import progress
    from hopper.cli.calibrate import calibrate_with_progress
    from hopper.crosscheck.outlets import run_outlet_sweep
    from hopper.crosscheck.sweep import run_sweep
    from hopper.crosscheck.text import format_outlet_summary, format_summary
    from hopper.tables import parse_list

    angles = parse_list("--half-angles", half_angles)
    ratios = None if outlets is None else parse_list("--outlets", outlets)
    for name, value in (("--max-overlap", max_overlap), ("--max-particle-steps", max_particle_steps)):
        if value is not None and ratios is None:
            raise InvalidInput(f"{name}: only with --outlets (a sweep over the half-angle keeps the fill height)")
    shown = progress.SweepProgress(as_json)
    engines = choose(engine, ranks, lammps_above, shown.say)
    if jobs is None:  # a LAMMPS point takes --np cores
        jobs = max(1, (os.cpu_count() or 1) // engines.ranks)
    common = dict(jobs=jobs, quick=quick, calibration_file=calibration_file, progress=shown.say,
                  calibrator=lambda scene, protocol: calibrate_with_progress(scene, protocol, as_json),
                  on_point=shown.point, seeds=seeds, scheduler=scheduler, engines=engines)
    try:
        summary = (run_sweep(scene_file, angles, output, charts=save_sweep_charts, **common) if ratios is None
                   else run_outlet_sweep(scene_file, angles, ratios, output, charts=save_outlet_charts,
                                         max_overlap=max_overlap, max_particle_steps=max_particle_steps,
                                         **common))
    except KeyboardInterrupt:
        shown.close()
        interrupted(f"; run the same command to resume (finished points are in {output})")
    shown.close()
    text = (format_summary(summary, output, markdown) if ratios is None
            else format_outlet_summary(summary, output, markdown))
    emit(summary, as_json, text, plane=summary["geometry"] == "wedge")


@bench.command("crosscheck")
@click.argument("scene_file", type=click.Path(dir_okay=False))
@click.option("--jobs", type=click.IntRange(min=1), default=None,
              help="DEM runs in parallel processes (default: the number of cores) [-]")
@click.option("--markdown", is_flag=True, help="print the docs' table")
@options.JSON
def bench_crosscheck(scene_file: str, jobs: int | None, markdown: bool, as_json: bool) -> None:
    """Speed against error of one crosscheck point: SCENE_FILE at its own half-angle with 0.5, 1 and 2 times its
    particles, the rate and the mass-flow index over three nested steady windows, their standard errors and wall
    times, and the wall time each would need for 5 % and 2 % (DEM)."""
    from hopper.bench.crosscheck import format_bench, run_bench

    data = run_bench(scene_file, jobs or os.cpu_count() or 1, progress=lambda msg: click.echo(msg, err=True))
    emit(data, as_json, format_bench(data, markdown), plane=data["geometry"] == "wedge")
