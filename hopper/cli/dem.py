"""CLI: `hopper dem run SCENE.toml` (a DEM hopper discharge) and `hopper bench dem` (hopper against LAMMPS)."""
from __future__ import annotations

import math
import os

import click

from hopper.cli import options
from hopper.cli.app import bench, emit, interrupted, main
from hopper.files import write_text

#: `hopper dem run` exit status when the run finished but measured no discharge rate
EXIT_NO_RATE = 3


@main.group()
def dem() -> None:
    """Discrete element simulation of hopper discharge (2D discs in a wedge, 3D spheres in a cone or a slot)."""


def _not_empty(ctx, param, value):
    if value is not None and not value.strip():
        raise click.BadParameter("must not be empty")
    return value


def _finite(ctx, param, value):
    if not math.isfinite(value):
        raise click.BadParameter(f"must be a finite number of seconds, got {value}")
    return value


def _run(sim, as_json: bool, checkpoint: str | None, checkpoint_every: float, dump_dir: str | None,
         dump_every: int | None):
    """Simulation.run with a progress bar on a terminal (hopper.cli.progress): the phase, the fraction discharged,
    particle-steps/s and the time left at most (over the run's step bound)."""
    from hopper.cli import progress

    total = sim.total_steps()
    if dump_dir is not None and dump_every is None:
        dump_every = max(1, total // 100)
    kwargs = dict(checkpoint=checkpoint, checkpoint_every_s=checkpoint_every, dump_dir=dump_dir,
                  dump_every=dump_every)
    with progress.bar(total, "dem", as_json, initial=sim.system.step) as bar:
        if bar is None:
            return sim.run(**kwargs)
        return sim.run(progress=lambda n: bar.update(n, sim.system.n_active, phase=sim.phase,
                                                     discharged=f"{sim.discharged_fraction():.0%}"), **kwargs)


EXIT_STATUS = ("Exit status: 0 the discharge rate was measured; 3 the run finished but measured no discharge rate "
               "(clogged, stalled, the steady window not reached or too few samples in it: mass_flow_rate is null, "
               "and status and reason say why); 2 bad input (one line on stderr); 130 interrupted (Ctrl-C; the "
               "checkpoint, if asked for, is saved first).")


ENGINES = ("hopper", "lammps")


def _deck_path(scene_file: str, deck: str | None, dump_dir: str | None) -> str:
    """Where --engine lammps writes its deck: --deck, else the --dump directory, else the current directory; named
    after the scene file."""
    if deck is not None:
        return deck
    name = os.path.splitext(os.path.basename(scene_file))[0] + ".lmp"
    return os.path.join(dump_dir, name) if dump_dir is not None else name


@dem.command("run", epilog=EXIT_STATUS)
@click.argument("scene_file", type=click.Path(dir_okay=False))
@options.JSON
@click.option("--dump", "dump_dir", type=click.Path(file_okay=False), default=None, callback=_not_empty,
              help="write extended-XYZ snapshots (OVITO, ParaView) and fields.csv to this directory (created if "
                   "its parent exists)")
@click.option("--dump-every", type=click.IntRange(min=1), default=None,
              help="steps between snapshots (default: about 100 frames per run) [-]")
@click.option("--checkpoint", type=click.Path(dir_okay=False), default=None, callback=_not_empty,
              help="checkpoint file: resumed from if it exists, written every --checkpoint-every seconds, at the "
                   "end and on Ctrl-C (in-house engine only)")
@click.option("--checkpoint-every", type=click.FloatRange(min=1.0), default=60.0, show_default=True,
              callback=_finite, help="wall time between checkpoints [s]")
@click.option("--engine", type=click.Choice(ENGINES), default="hopper", show_default=True,
              help="hopper's own numba DEM, or LAMMPS (the [lammps] extra) on --np MPI ranks: the scene translated "
                   "into a LAMMPS deck, the same measurements and JSON")
@click.option("--np", "ranks", type=click.IntRange(min=1), default=1, show_default=True,
              help="MPI ranks for --engine lammps (the in-house engine runs on one core), at most the cores this "
                   "process may use unless --oversubscribe [-]")
@click.option("--oversubscribe", is_flag=True,
              help="allow --np above the usable cores (os.sched_getaffinity): ranks then share cores and can run "
                   "slower than one rank alone; the memory of all ranks is still checked")
@click.option("--deck", type=click.Path(dir_okay=False), default=None, callback=_not_empty,
              help="where --engine lammps writes its LAMMPS deck (with DECK.data, DECK.log, DECK.series beside it; "
                   "default: SCENE.lmp in the --dump directory, else in the current directory)")
@click.pass_context
def dem_run(ctx: click.Context, scene_file: str, as_json: bool, dump_dir: str | None, dump_every: int | None,
            checkpoint: str | None, checkpoint_every: float, engine: str, ranks: int, oversubscribe: bool,
            deck: str | None) -> None:
    """Run the DEM scene SCENE_FILE (TOML): fill, settle, open the outlet, discharge, measure.

    The checkpoint file, the dump directory and the deck are checked for writing before the run starts."""
    from hopper import files
    from hopper.dem.simulate import Interrupted, Simulation, format_run, sigint_deferred
    from hopper.errors import InvalidInput
    from hopper.scene import load_dem_scene as load_scene  # a DEM scene, or a design scene with its DEM tables

    if engine == "hopper" and ranks > 1:
        raise InvalidInput(f"--np {ranks}: the in-house engine runs on one core; --np is for --engine lammps")
    if engine == "hopper" and oversubscribe:
        raise InvalidInput("--oversubscribe is for --engine lammps (its MPI ranks)")
    if engine == "hopper" and deck is not None:
        raise InvalidInput("--deck is for --engine lammps (the LAMMPS deck it writes)")
    if engine == "lammps" and checkpoint is not None:
        raise InvalidInput("--checkpoint is for the in-house engine: --engine lammps runs from the fill to the end")
    given = ctx.get_parameter_source
    if dump_dir is None and dump_every is not None:
        raise InvalidInput("--dump-every goes with --dump DIR (the snapshots it spaces)")
    if checkpoint is None and given("checkpoint_every") is click.core.ParameterSource.COMMANDLINE:
        raise InvalidInput("--checkpoint-every goes with --checkpoint FILE (the file it rewrites)")
    files.check_not_inputs([path for path in (checkpoint,) if path is not None]
                           + ([os.path.join(dump_dir, "fields.csv")] if dump_dir is not None else []), [scene_file])
    if checkpoint is not None and not os.path.exists(checkpoint):
        files.check_output(checkpoint, None, "checkpoint")  # before the kernels compile and the fill is poured
    if dump_dir is not None:
        files.check_directory(dump_dir, "dump")
    scene = load_scene(scene_file)
    if engine == "lammps":
        from hopper.dem.budget import step_limits
        from hopper.dem.lammps_deck import DATA_SUFFIX, check_translatable
        from hopper.dem.lammps_engine import check_ranks, run_scene

        check_translatable(scene)
        check_ranks(scene, ranks, oversubscribe)  # before the deck is written or a directory made
        if dump_dir is not None:
            os.makedirs(dump_dir, exist_ok=True)
        deck = _deck_path(scene_file, deck, dump_dir)
        files.check_not_inputs([deck + suffix for suffix in ("", DATA_SUFFIX, ".log", ".series")], [scene_file],
                               "deck (--deck)")
        if dump_dir is not None and dump_every is None:
            dump_every = max(1, int(sum(step_limits(scene))) // 100)
        data, fields = run_scene(scene, deck, ranks, dump_dir, dump_every, oversubscribe=oversubscribe)
        data.update(engine="lammps", ranks=ranks, deck=deck)
    else:
        from hopper.cli import progress
        from hopper.dem import integrate

        progress.compiling_notice([integrate.advance], "DEM", as_json)
        try:
            with sigint_deferred() as stop:  # Ctrl-C while the kernels load or the fill is poured: after it
                if checkpoint and os.path.exists(checkpoint):
                    sim = Simulation.resume(scene, checkpoint)
                else:
                    sim = Simulation(scene)
                if stop.requested:
                    raise Interrupted(None)
                result = _run(sim, as_json, checkpoint, checkpoint_every, dump_dir, dump_every)
                if stop.requested:  # Ctrl-C as the run ended
                    raise Interrupted(checkpoint)
        except Interrupted as exc:
            interrupted(f"; checkpoint saved to {exc.checkpoint} (run the same command to resume)" if exc.checkpoint
                        else "")
        data, fields = result.to_dict(), result.fields
        data.update(engine="hopper", ranks=1)
    if dump_dir is not None and fields is not None:
        from hopper.dem.measure import fields_csv

        write_text(os.path.join(dump_dir, "fields.csv"), fields_csv(fields), "fields.csv")
    data["dem_scene"] = scene.to_dict()  # the model's parameters with the result, defaults filled in, in its units
    emit(data, as_json, format_run(data, scene.plane_flow), plane=scene.plane_flow)
    if data["mass_flow_rate"] is None:
        ctx.exit(EXIT_NO_RATE)


@bench.command("dem")
@options.JSON
@click.option("--particles", type=click.IntRange(min=100), default=8000, show_default=True,
              help="spheres poured (the deck's N) [-]")
@click.option("--settle-steps", type=click.IntRange(min=5000), default=80000, show_default=True,
              help="steps of pouring and settling on the plug (NSET), the same on both sides [-]")
@click.option("--discharge-steps", type=click.IntRange(min=10000), default=None,
              help="steps after the plug is removed (NDIS), the same on both sides (default 30000; 100000 with "
                   "--seeds) [-]")
@click.option("--outlet-radius", type=click.FloatRange(min=1.0, max=11.0), default=3.0, show_default=True,
              help="outlet radius R0, in particle diameters [-]")
@click.option("--rolling-friction", type=click.FloatRange(min=0.0), default=0.0, show_default=True,
              help="rolling resistance μ_r on both sides (LAMMPS: pair_style granular ... rolling sds) [-]")
@click.option("--seeds", type=click.IntRange(min=2, max=100), default=None,
              help="instead of the throughput: the discharge rates over fill seeds 1..N on both sides and whether "
                   "they agree (with --scene: that scene on both engines) [-]")
@click.option("--classic-walls", is_flag=True,
              help="with --seeds: also run the deck with LAMMPS's classic hooke/history walls (before the fix)")
@click.option("--scene", "scene_file", type=click.Path(dir_okay=False), default=None,
              help="with --seeds: this DEM scene (TOML) instead of the yardstick, LAMMPS through --engine lammps")
@click.option("--np", "ranks", type=click.IntRange(min=1), default=1, show_default=True,
              help="with --scene: MPI ranks for LAMMPS [-]")
@click.option("--lammps-conventions", is_flag=True,
              help="with --scene: hopper runs the scene with LAMMPS's conventions (hopper.dem.contact."
                   "LAMMPS_CONVENTIONS in [contact], run.dashpot_velocity = \"half_step\"), the choices where the "
                   "engines differ (docs/reference.md §10.4)")
@click.option("--memory", is_flag=True,
              help="instead of the throughput: peak memory of whole runs at 8,000 and 64,000 spheres on both sides "
                   "and the bytes per particle")
@click.option("--repose", is_flag=True,
              help="instead of the throughput: the angle of repose of poured piles against μ_r (800 discs, "
                   "three fills each)")
@click.option("--markdown", is_flag=True, help="print the docs' table")
@options.repeats(1)
def bench_dem(as_json: bool, particles: int, settle_steps: int, discharge_steps: int | None, outlet_radius: float,
              rolling_friction: float, seeds: int | None, classic_walls: bool, scene_file: str | None, ranks: int,
              lammps_conventions: bool, memory: bool, repose: bool, markdown: bool, repeats: int) -> None:
    """hopper against LAMMPS on the yardstick deck shipped as hopper/dem/cone-hopper.lmp (same scene, same steps),
    one after the other: throughput; or (--seeds) the discharge rates over fill seeds; or (--memory) the memory
    per particle; or (--repose) hopper's angle of repose against rolling resistance.

    Needs the optional LAMMPS wheel: pip install 'hopper[lammps]' (not for --repose)."""
    from hopper.bench import dem as bench_module
    from hopper.errors import InvalidInput

    say = lambda msg: click.echo(msg, err=True)  # noqa: E731
    modes = [name for name, on in (("--seeds", seeds is not None), ("--memory", memory), ("--repose", repose)) if on]
    if len(modes) > 1:
        raise InvalidInput(f"{' and '.join(modes)}: one of them at a time")
    if scene_file is not None and seeds is None:
        raise InvalidInput("--scene goes with --seeds (a scene's rates on both engines over fill seeds)")
    if classic_walls and (seeds is None or scene_file is not None):
        raise InvalidInput("--classic-walls goes with --seeds on the yardstick (no --scene)")
    if ranks > 1 and scene_file is None:
        raise InvalidInput("--np goes with --scene (a scene's rates on both engines, LAMMPS on N MPI ranks)")
    if lammps_conventions and scene_file is None:
        raise InvalidInput("--lammps-conventions goes with --scene")
    plane, units = False, None
    if memory:
        data = bench_module.run_memory(progress=say)
        text = bench_module.format_memory(data, markdown)
    elif repose:
        data = bench_module.run_repose(progress=say)
        text = bench_module.format_repose(data, markdown)
    elif scene_file is not None:
        data = bench_module.run_scene_seeds(scene_file, seeds, ranks, progress=say,
                                            lammps_conventions=lammps_conventions)
        plane = data["geometry"] == "wedge"
        units = {k: "kg/(s·m)" if plane else "kg/s" for k in bench_module.RATE_KEYS}
        text = bench_module.format_seeds(data, markdown)
    elif seeds is not None:
        from hopper.dem.lammps import classic_deck

        with classic_deck() if classic_walls else _nothing() as deck:
            data = bench_module.run_seeds(particles, settle_steps, discharge_steps or 100000, outlet_radius, seeds,
                                          rolling_friction, progress=say, classic_deck=deck)
        text = bench_module.format_seeds(data, markdown)
    else:
        data = bench_module.run_bench(particles, settle_steps, discharge_steps or 30000, outlet_radius, repeats,
                                      progress=say, rolling_friction=rolling_friction)
        text = bench_module.format_bench(data, markdown)
    emit(data, as_json, text, plane=plane, units=units)


class _nothing:
    def __enter__(self):
        return None

    def __exit__(self, *exc):
        return False
