"""CLI: `hopper dem calibrate SCENE.toml` (φ, φ_w and the bulk density of a scene's DEM material) and
`hopper bench calibrate` (the docs' calibration table); docs/reference.md §13."""
from __future__ import annotations

import math

import click

from hopper.cli import options
from hopper.cli.app import bench, emit
from hopper.cli.dem import dem


def _positive_finite(ctx, param, value):
    if value is not None and not (math.isfinite(value) and value > 0):
        raise click.BadParameter(f"must be a positive number, got {value}")
    return value


def calibrate_with_progress(scene, protocol, as_json: bool):
    """hopper.dem.calibrate.calibrate with a progress bar on a terminal (hopper.cli.progress): the phase,
    particle-steps/s and the time left at most (over the planned steps; the compactions come on top)."""
    from hopper.cli import progress
    from hopper.dem import calibrate as C
    from hopper.dem import shearcell
    from hopper.dem.calibration_maps import time_step

    progress.compiling_notice([shearcell.advance], "shear-cell", as_json)
    if not progress.shown(as_json):
        return C.calibrate(scene, protocol)
    p = protocol.pressure if protocol.pressure is not None else C.default_pressure(scene)[0]
    total = C.planned_steps(scene, protocol, p, time_step(scene, p))
    with progress.bar(total, "calibrate", as_json) as bar:
        return C.calibrate(scene, protocol, progress=lambda n, phase, particles: bar.update(n, particles, phase=phase))


@dem.command("calibrate")
@click.argument("scene_file", type=click.Path(dir_okay=False))
@options.JSON
@click.option("--quick", is_flag=True, help="a first look in under a minute: fewer particles, shorter strains, "
                                            "cruder errors; the result states the bias and the seed spread "
                                            "measured for it (docs/reference.md §13.4)")
@click.option("--pressure", type=float, default=None, callback=_positive_finite,
              help="normal stress of the shear cells (default: the scene's stress level, the fill's weight over the "
                   "widest cross-section, raised where needed to stiffness number 1000) [kPa]")
@click.option("--inertial-number", type=click.FloatRange(min=0.0, max=1e-3, min_open=True), default=1e-3,
              show_default=True, help="inertial number of the measurement, quasi-static at most 1e-3; the second "
                                      "rate is half of it [-]")
@click.option("--particles", type=click.IntRange(min=50), default=None,
              help="particles in the shear cell (default 600 discs or 400 spheres; --quick 300 or 250) [-]")
@click.option("--strain", type=click.FloatRange(min=0.0, min_open=True), default=None,
              help="shear strain measured at each rate (default 1.0; --quick 0.3) [-]")
def dem_calibrate(scene_file: str, as_json: bool, quick: bool, pressure: float | None, inertial_number: float,
                  particles: int | None, strain: float | None) -> None:
    """Measure the effective angle of internal friction φ, the wall friction angle φ_w and the bulk density of the
    DEM material of SCENE_FILE (TOML), with the scene's [particles], [contact] and [wall_contact]:

    φ from steady simple shear (Lees–Edwards, constant normal stress) at I = 1e-3 and 5e-4, sin φ = (σ_1 − σ_3)/(σ_1 +
    σ_3); φ_w from a layer sliding along a flat wall of the [wall_contact] law at three normal loads, tan φ_w = τ_w/σ_w
    (the wall yield locus through the origin). Errors: standard errors of block means. docs/reference.md §13.

    A default run takes 2-4 minutes on one core (spheres take longer than discs)."""
    from dataclasses import replace

    from hopper.dem import calibrate as C
    from hopper.dem.calibration_protocol import Protocol, quick_protocol
    from hopper.dem.calibration_results import format_calibration
    from hopper.scene import load_dem_scene  # a DEM scene, or a design scene with its DEM tables (as `dem run`)

    scene = load_dem_scene(scene_file)
    C.check_material(scene)
    protocol = quick_protocol(scene.dim) if quick else Protocol()
    changes = {"inertial_number": inertial_number}
    if pressure is not None:
        changes["pressure"] = pressure * 1e3
    if particles is not None:
        changes["particles"] = particles
    if strain is not None:
        changes["strain"] = strain
    protocol = replace(protocol, **changes)
    C.plan(scene, protocol)  # refused here, before a progress bar is drawn
    result = calibrate_with_progress(scene, protocol, as_json)
    data = result.to_dict()
    units = {"stiffness": "N/m²" if scene.dim == 3 else "N/m³"} if scene.particle_law.hertz else None
    emit(data, as_json, format_calibration(data), plane=scene.dim == 2, units=units)


@bench.command("calibrate")
@options.JSON
@click.option("--markdown", is_flag=True, help="print the docs' tables of φ against μ* and μ_r and of φ_w "
                                               "against μ_w")
@click.option("--quick", is_flag=True, help="fewer rows and the quick protocol (a smoke test, not the docs' "
                                            "numbers)")
def bench_calibrate(as_json: bool, markdown: bool, quick: bool) -> None:
    """The calibration table: φ of discs and spheres against μ* and μ_r, φ_w against μ_w, each by `hopper dem
    calibrate`'s default protocol on a reference material (hopper/bench/calibrate.py). About 45 minutes on one
    core."""
    from hopper.bench.calibrate import format_markdown, run_calibration_bench

    data = run_calibration_bench(quick, progress=lambda msg: click.echo(msg, err=True))
    emit(data, as_json, format_markdown(data))
