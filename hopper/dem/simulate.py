"""A hopper discharge run: fill (pour and settle), open the outlet, discharge, measure; checkpoint and resume.

Phases: "settle" (particles poured at random into the fill region fall and come to rest), "discharge" (the plug is
removed; particles that fall below run.remove_below leave, or are put back at the top with run.reinsert), "done".
The run advances in chunks of run.chunk_steps steps; every decision (phase change, sampling, stopping) is taken at a
chunk boundary from the state alone, and the checkpoint holds the whole state, so a resumed run is bit-for-bit the
uninterrupted one.

A run that cannot be trusted stops with DemRunFailed (particles that passed through the plug or the walls, a fill
compressed beyond MAX_OVERLAP). Ctrl-C (SIGINT) during `Simulation.run` is deferred to the next chunk boundary:
the checkpoint is written if one was asked for and `Interrupted` (a KeyboardInterrupt) is raised. Output files are
checked before the first step (hopper.files) and written atomically.
"""
from __future__ import annotations

import contextlib
import math
import os
import signal
import threading
import time
from dataclasses import dataclass, field
from typing import Callable, Iterator

import numpy as np

from hopper import files
from hopper.dem import integrate as K
from hopper.dem import measure
from hopper.dem.history import pool_is_consistent
from hopper.dem.measure import CLOGGED, STALLED, WINDOW_NOT_REACHED
from hopper.dem.budget import step_limits
from hopper.dem.scene import Scene
from hopper.dem.snapshot import write_extxyz
from hopper.dem.system import System, save_npz
from hopper.errors import HopperError, InvalidInput

#: a discharge is stopped early when nothing has left for this many outlet transit times √(B/g) (and ≥ 50 chunks)
STALL_TRANSIT_TIMES = 20.0
#: the settled fill may press no contact together by more than this fraction of the smaller diameter (a convention:
#: far beyond it the soft-contact law describes no real material)
MAX_OVERLAP = 0.1
PHASES = ("settle", "discharge", "done")
#: how a discharge ended (Simulation.stop): besides CLOGGED and STALLED (hopper.dem.measure)
EMPTIED, TIME_UP, WINDOW_PASSED = "emptied", "time", "window"


class DemRunFailed(HopperError):
    """The run went somewhere its results cannot be trusted (particles through the walls, overlaps beyond
    MAX_OVERLAP); the message says what and which keys to change."""


class Interrupted(KeyboardInterrupt):
    """Ctrl-C stopped `Simulation.run` at a chunk boundary; `checkpoint` is the file the state was saved to (or
    None)."""

    def __init__(self, checkpoint: str | None):
        super().__init__(checkpoint)
        self.checkpoint = checkpoint


class _Stop:
    requested = False


@contextlib.contextmanager
def sigint_deferred() -> Iterator[_Stop]:
    """Within the block Ctrl-C (SIGINT) only sets `.requested` on the object yielded, for the caller to act on
    between compiled calls (a KeyboardInterrupt raised while numba code runs surfaces as a SystemError instead).
    The previous handler is restored afterwards. Outside the main thread, where Python runs no signal handlers,
    and where SIGINT is ignored, nothing is changed."""
    stop = _Stop()
    ignored = signal.getsignal(signal.SIGINT) is signal.SIG_IGN  # e.g. a background job: leave it so
    if threading.current_thread() is not threading.main_thread() or ignored:
        yield stop
        return

    def handler(signum, frame):
        stop.requested = True

    old = signal.signal(signal.SIGINT, handler)
    try:
        yield stop
    finally:
        signal.signal(signal.SIGINT, old if old is not None else signal.SIG_DFL)


@dataclass(frozen=True)
class DemResult:
    """What a DEM hopper run measured. Rates in kg/s (a cone) or kg/s per metre of depth (a wedge: 2D, or a 3D slot
    hopper, whose discharged mass is divided by hopper.depth); times in s; discharged_mass likewise in kg or kg per
    metre of depth.

    mass_flow_rate and its error are None unless `status` is "measured"; `reason` says why (clogged, stalled,
    window not reached, too few samples), `run_end` how the run stopped. `beverloo` holds the Beverloo rates
    (hopper.dem.measure.beverloo: k = 1.5 and 1.0 flat-bottomed, k = 1.5 with the Rose–Tanaka factor)."""

    mass_flow_rate: float | None
    mass_flow_rate_error: float | None
    window: tuple | None
    status: str
    reason: str
    run_end: str
    flow_pattern: str
    flow_pattern_metric: float | None
    flow_pattern_metric_error: float | None
    flow_pattern_reason: str
    mass_flow_threshold: float
    slab_ratios: tuple
    beverloo: tuple
    bulk_solid_fraction: float | None
    particle_steps_per_second: float | None
    settle_particle_steps_per_second: float | None
    discharge_particle_steps_per_second: float | None
    wall_time: float
    steps: int
    dt: float
    collision_time: float
    particles: int
    discharged_mass: float
    discharged_fraction: float
    scene: dict
    settle_kinetic_energy: float | None = None
    settle_kinetic_energy_threshold: float | None = None
    fields: dict | None = field(default=None, compare=False, repr=False)

    @property
    def settled(self) -> bool | None:
        """Whether the fill met the settling criterion (kinetic energy per particle below fill.ke_threshold, in
        units of m g d) when the outlet opened; None where that is not known (a checkpoint written before it was
        recorded, or the outlet never opened)."""
        if self.settle_kinetic_energy is None or self.settle_kinetic_energy_threshold is None:
            return None
        return self.settle_kinetic_energy < self.settle_kinetic_energy_threshold

    @property
    def measured(self) -> bool:
        return self.mass_flow_rate is not None

    def to_dict(self) -> dict:
        d = {k: getattr(self, k) for k in self.__dataclass_fields__ if k not in ("fields", "scene")}
        d["window"] = list(self.window) if self.window is not None else None
        d["slab_ratios"] = list(self.slab_ratios)
        d["beverloo"] = [dict(b) for b in self.beverloo]
        d["settled"] = self.settled
        d["flow_pattern_metric_definition"] = ("mass-flow index: mean over height slabs of the wall-band / "
                                               "centre-band mean speed; mass flow if >= mass_flow_threshold")
        d["model"] = "dem"
        return d


def _g(x: float | None, fmt: str = ".4g") -> str:
    return "n/a" if x is None else format(x, fmt)


def format_run(r: dict, plane: bool) -> str:
    """A run for people, from its JSON (DemResult.to_dict with the engine's keys: engine, and for LAMMPS ranks and
    deck): what `hopper dem run` prints; `plane`: rates per metre of depth."""
    unit = "kg/s per m of depth" if plane else "kg/s"
    if r["mass_flow_rate"] is not None:
        t0, t1 = r["window"]
        rate = (f"{r['mass_flow_rate']:.4g} ± {r['mass_flow_rate_error']:.3g} {unit}  "
                f"(window {t0:.3g}-{t1:.3g} s after opening)")
    else:
        rate = f"not measured ({r['status']}): {r['reason']}"
    bev = {(b["k"], b["rose_tanaka"]): b for b in r["beverloo"]}
    lo, hi, rt = bev[(1.5, False)], bev[(1.0, False)], bev.get((1.5, True))  # a flat bottom has no hopper factor
    if lo["applies"] or hi["applies"]:
        hopper = ("" if rt is None else f"; k = 1.5 with the Rose-Tanaka hopper factor, φ_d = "
                  f"{rt['stagnant_angle']:g}°: {_g(rt['mass_flow_rate'])} {unit}")
        beverloo = (f"{_g(lo['mass_flow_rate'])} - {_g(hi['mass_flow_rate'])} {unit}  (flat bottom, C = "
                    f"{lo['coefficient']:g}{hopper}; bulk solid fraction {_g(r['bulk_solid_fraction'], '.3f')})")
    else:
        beverloo = f"does not apply: {hi['reason']}"
    metric = r["flow_pattern_metric"]
    err = r["flow_pattern_metric_error"]
    pattern = (f"{r['flow_pattern']}  (mass-flow index, wall/centre speed {metric:.3f}"
               f"{'' if err is None else f' ± {err:.2g}'}, mass flow if >= "
               f"{r['mass_flow_threshold']:g})" if metric is not None
               else f"{r['flow_pattern']}: {r['flow_pattern_reason']}")
    mps = lambda x: "n/a" if x is None else f"{x / 1e6:.2f}"  # noqa: E731
    lines = [
        f"mass flow rate        {rate}",
        f"Beverloo (k 1.5-1.0)  {beverloo}",
        f"flow pattern          {pattern}",
        f"throughput            {mps(r['particle_steps_per_second'])} M particle-steps/s "
        f"(settle {mps(r['settle_particle_steps_per_second'])}, "
        f"discharge {mps(r['discharge_particle_steps_per_second'])})",
        f"run                   {r['particles']} particles, {r['steps']} steps of {r['dt']:.3g} s "
        f"(t_c = {r['collision_time']:.3g} s), {r['wall_time']:.1f} s wall; {r['run_end']}; "
        f"{r['discharged_fraction']:.1%} discharged",
        f"status                {r['status']}",
        f"engine                {r['engine']}"
        + (f" on {r['ranks']} MPI ranks; deck {r['deck']}" if r["engine"] == "lammps" else ""),
    ]
    if r.get("settled") is False:
        lines.append(f"caveat: {unsettled_caveat(r['settle_kinetic_energy'], r['settle_kinetic_energy_threshold'])}")
    return "\n".join(lines)


def unsettled_caveat(energy: float, threshold: float) -> str:
    """Why a run whose outlet opened on a fill still moving is not the discharge of a settled bed."""
    return (f"the fill had not settled when the outlet opened: its kinetic energy per particle was {energy:.3g} m g d, "
            f"above fill.ke_threshold = {threshold:.3g} (fill.settle_steps or fill.settle_time_max ended the settling "
            "first); the rate and the flow pattern are those of a bed still moving: settle longer")


def _rate(work: float, seconds: float) -> float | None:
    return work / seconds if seconds > 0 else None


class Simulation:
    """One run of a scene. `Simulation(scene)` pours a fresh fill; `Simulation.resume(scene, path)` continues."""

    def __init__(self, scene: Scene, system: System | None = None):
        self.scene = scene
        self.system = system if system is not None else scene.build()
        self.phase = "settle"
        self.open_step = -1
        self.m0 = 0.0
        self.crossed0 = 0.0
        self.removed0 = 0.0
        self.bulk_fraction: float | None = None
        self.settle_energy: float | None = None  # kinetic energy per particle / (m g d) when the outlet opened
        self.series_t: list[float] = []
        self.series_m: list[float] = []
        self.series_removed: list[float] = []
        self.epochs: dict[int, np.ndarray] = {}
        self.stop = ""  # how the discharge ended: EMPTIED, TIME_UP, CLOGGED or STALLED
        self.timers = {"settle": [0.0, 0.0, 0], "discharge": [0.0, 0.0, 0]}  # wall s, cpu s, particle steps
        self.next_dump = 0
        self.layout = measure.field_layout(scene.dim, scene.measure["cell"], scene.top_radius, scene.wall_top)
        self.tc = scene.collision_time()["t_c"]
        self.limits = tuple(int(n) for n in step_limits(scene))  # the scene was checked: finite and bounded
        self.free_fall = scene.free_fall_time()

    # ------------------------------------------------------------------ schedule
    @property
    def chunk(self) -> int:
        return self.scene.run["chunk_steps"]

    def settle_limit(self) -> int:
        return self.limits[0]

    def discharge_limit(self) -> int:
        return self.limits[1]

    def total_steps(self) -> int:
        """Upper bound on the steps of the whole run (for progress bars)."""
        return self.settle_limit() + self.discharge_limit()

    def stall_time(self) -> float:
        sc = self.scene
        return max(50 * self.chunk * self.system.dt, STALL_TRANSIT_TIMES * math.sqrt(sc.outlet / sc.gravity))

    # ------------------------------------------------------------------ phases
    def _settled(self) -> bool:
        s, sc = self.system, self.scene
        if s.step >= self.settle_limit():
            return True
        if sc.fill["settle_steps"] is not None or s.step * s.dt < self.free_fall:
            return False
        energy = self._kinetic_energy()
        return energy is None or energy < sc.fill["ke_threshold"]  # all lost (through the plug): let _check_fill say so

    def _kinetic_energy(self) -> float | None:
        """The fill's kinetic energy per particle in play over m g d (m the mean mass, d the mean diameter), the
        settling criterion's measure (fill.ke_threshold); None with no particle in play."""
        s, sc = self.system, self.scene
        m = s.arrays["mass"][s.in_play()]
        if len(m) == 0:
            return None
        return s.kinetic_energy() / (len(m) * float(np.mean(m)) * sc.gravity * sc.diameter)

    def _check_fill(self) -> None:
        """The settled fill, before the plug is removed: every particle still inside the walls and no contact
        pressed together beyond MAX_OVERLAP (else DemRunFailed)."""
        s, sc = self.system, self.scene
        a = s.arrays
        lost = int(a["tally"][K.REMOVED_COUNT])
        live = s.in_play()
        x, rad = a["x"][live], a["rad"][live]
        radial, h = sc.flow_coordinates(x)
        out = (h < 0) | (radial - rad > sc.wall_radius(np.clip(h, 0.0, sc.wall_top)))
        if sc.depth_boundary == "walls":
            out |= np.abs(x[:, 1]) - rad > 0.5 * sc.depth
        outside = int(np.count_nonzero(out))
        if lost or outside:
            raise DemRunFailed(
                f"{lost + outside} of {sc.count} particles passed through the plug or the walls while the fill "
                "settled: they moved too far in one step for the contacts to stop them (contact.stiffness, "
                "wall_contact.stiffness, fill.velocity, run.dt)")
        pair, wall = measure.max_overlap(a["x"], a["rad"], a["active"], a["nb_start"], a["nb_j"], a["wmask"],
                                         a["walls"], a["g"])
        worst = max(pair, wall)
        if worst > MAX_OVERLAP:
            table = "contact" if pair >= wall else "wall_contact"
            raise DemRunFailed(
                f"the settled fill is compressed beyond what the contact law describes: the largest "
                f"{'particle' if table == 'contact' else 'wall'} overlap is {worst:.3g} of a particle diameter "
                f"(limit {MAX_OVERLAP:g}); stiffen {table}.stiffness")

    def _open(self) -> None:
        s, sc = self.system, self.scene
        a = s.arrays
        self._check_fill()
        self.settle_energy = self._kinetic_energy()
        s.set_wall_enabled(sc.plug_index, False)
        self.phase = "discharge"
        self.open_step = s.step
        self.m0 = float(np.sum(a["mass"][s.in_play()]))
        self.crossed0 = float(a["tally"][K.CROSSED_MASS])
        self.removed0 = float(a["tally"][K.REMOVED_COUNT])
        self.bulk_fraction = measure.bulk_solid_fraction(a["x"], a["rad"], a["active"], sc.dim, *sc.section(),
                                                         sc.diameter, depth=sc.plane_depth)
        if self.bulk_fraction is not None and self.bulk_fraction > 1.0:
            raise DemRunFailed(f"the settled fill has a solid fraction of {self.bulk_fraction:.3g} > 1: the "
                               "contacts are far too soft; stiffen contact.stiffness")
        self._record()

    def _record(self) -> None:
        s = self.system
        a = s.arrays
        self.series_t.append((s.step - self.open_step) * s.dt)
        self.series_m.append(float(a["tally"][K.CROSSED_MASS]) - self.crossed0)
        self.series_removed.append(float(a["tally"][K.REMOVED_COUNT]) - self.removed0)

    def _in_window(self, epoch: int) -> bool:
        w0, w1 = self.scene.measure["window"]
        return epoch * measure.EPOCH >= w0 - 1e-9 and (epoch + 1) * measure.EPOCH <= w1 + 1e-9

    def _sample(self) -> None:
        sc, s = self.scene, self.system
        if not sc.measure["fields"]:
            return
        epoch = int(self.series_m[-1] / self.m0 / measure.EPOCH)
        if not self._in_window(epoch):  # only the epochs inside the window are ever used
            return
        a = s.arrays
        acc = self.epochs.get(epoch)
        if acc is None:
            acc = self.epochs[epoch] = np.zeros(self.layout["size"])
        measure.sample(a["x"], a["v"], a["rad"], a["mass"], a["active"], sc.dim, sc.plane_flow, self.layout["cell"],
                       self.layout["nr"], self.layout["nh"], *sc.section(), sc.measure["band"], acc)

    def _stalled(self) -> bool:
        n = len(self.series_m)
        stall = self.stall_time()
        t = self.series_t
        if n < 2 or t[-1] < stall:
            return False
        k = int(np.searchsorted(t, t[-1] - stall))
        return self.series_m[-1] == self.series_m[k]

    def _clogged(self) -> bool:
        """Particles at rest with their centres over the opening (radial < outlet/2, 0 ≤ h < outlet): nothing can
        rest there with the outlet open unless an arch holds it. (What a stalled flow leaves, a heap in a
        flat-bottomed bin or on shallow walls, lies beside the opening.)"""
        sc, a = self.scene, self.system.arrays
        x = a["x"][self.system.in_play()]
        radial, h = sc.flow_coordinates(x)
        return bool(np.any((radial < 0.5 * sc.outlet) & (h >= 0) & (h < sc.outlet)))

    def _discharge_over(self) -> bool:
        s = self.system
        if s.n_active == 0:
            self.stop = EMPTIED
        elif self.scene.run["stop_after_window"] and self.series_m[-1] > self.scene.measure["window"][1] * self.m0:
            self.stop = WINDOW_PASSED
        elif s.step - self.open_step >= self.discharge_limit():
            self.stop = TIME_UP
        elif self._stalled():
            self.stop = CLOGGED if self._clogged() else STALLED
        return bool(self.stop)

    def discharged_fraction(self) -> float:
        """The mass that has left through the outlet since it opened over the fill's mass then (0 before)."""
        return self.series_m[-1] / self.m0 if self.series_m and self.m0 > 0 else 0.0

    def run_end(self) -> str:
        """How the run stopped, in words."""
        if self.phase != "done":
            return f"still running ({self.phase})"
        return {
            EMPTIED: "the hopper emptied",
            WINDOW_PASSED: "stopped once the steady window had passed (run.stop_after_window)",
            TIME_UP: f"the discharge time ran out ({self.series_t[-1]:.4g} s after opening)",
            CLOGGED: f"stopped early: nothing left the outlet for {self.stall_time():.3g} s, with particles at rest "
                     "over it (clogged)",
            STALLED: f"stopped early: nothing left the outlet for {self.stall_time():.3g} s; what remains rests "
                     "away from it",
        }[self.stop]

    # ------------------------------------------------------------------ driver
    def run(self, progress: Callable[[int], None] | None = None, checkpoint: str | None = None,
            checkpoint_every_s: float = 60.0, dump_dir: str | None = None, dump_every: int | None = None,
            stop_after_steps: int | None = None) -> DemResult | None:
        """Run to the end (or, with `stop_after_steps`, to the first chunk boundary after that many more steps; then
        write the checkpoint and return None, as a run killed there would have left it).

        progress(steps) is called after each chunk with the steps done in it. The checkpoint file and the dump
        directory are checked for writing before the first step. Ctrl-C is acted on at the next chunk boundary:
        the checkpoint is written (if asked for) and Interrupted is raised."""
        if checkpoint is not None:
            files.check_output(checkpoint, None, "checkpoint")
        if not (checkpoint_every_s > 0 and math.isfinite(checkpoint_every_s)):
            raise InvalidInput(f"checkpoint_every_s must be a positive number of seconds, got {checkpoint_every_s}")
        if dump_dir is not None:
            files.check_directory(dump_dir, "dump")
            try:
                os.makedirs(dump_dir, exist_ok=True)
            except OSError as exc:
                raise InvalidInput(f"dump {dump_dir!r}: {exc.strerror or exc}") from None
        with sigint_deferred() as interrupt:
            return self._run(interrupt, progress, checkpoint, checkpoint_every_s, dump_dir, dump_every,
                             stop_after_steps)

    def _dump(self, dump_dir: str | None, dump_every: int | None) -> None:
        s = self.system
        write_extxyz(os.path.join(dump_dir, f"dem_{s.step:09d}.xyz"), s, s.step * s.dt)
        self.next_dump = s.step + dump_every

    def _run(self, interrupt: _Stop, progress, checkpoint, checkpoint_every_s, dump_dir, dump_every,
             stop_after_steps) -> DemResult | None:
        s = self.system
        start_step = s.step
        last_ckpt = time.monotonic()
        dumping = dump_dir is not None and bool(dump_every)
        while self.phase != "done":
            if interrupt.requested:
                if checkpoint:
                    self.save(checkpoint)
                raise Interrupted(checkpoint)
            if stop_after_steps is not None and s.step - start_step >= stop_after_steps:
                if checkpoint:
                    self.save(checkpoint)
                return None
            if dumping and s.step >= self.next_dump:
                self._dump(dump_dir, dump_every)
            n = self.chunk
            if self.phase == "settle":
                n = min(n, self.settle_limit() - s.step) or self.chunk
            else:
                n = min(n, self.open_step + self.discharge_limit() - s.step) or self.chunk
            timer = self.timers[self.phase]
            w0, c0, p0 = time.perf_counter(), time.process_time(), s.particle_steps
            s.advance(n)
            if self.phase == "settle":
                if self._settled():
                    self._open()
            else:
                self._record()
                self._sample()
                if self._discharge_over():
                    self.phase = "done"
            timer[0] += time.perf_counter() - w0
            timer[1] += time.process_time() - c0
            timer[2] += s.particle_steps - p0
            if progress is not None:
                progress(n)
            if checkpoint and time.monotonic() - last_ckpt > checkpoint_every_s:
                self.save(checkpoint)
                last_ckpt = time.monotonic()
        if dumping:
            self._dump(dump_dir, dump_every)
        if checkpoint:
            self.save(checkpoint)
        if interrupt.requested:  # Ctrl-C during the last chunk: still an interrupted run, not a finished one
            raise Interrupted(checkpoint)
        return self.result()

    # ------------------------------------------------------------------ results
    def window_fields(self) -> np.ndarray:
        acc = np.zeros(self.layout["size"])
        for e, a in self.epochs.items():
            if self._in_window(e):
                acc += a
        return acc

    def result(self) -> DemResult:
        """The measurements. Every number in it is finite (DemRunFailed otherwise, naming the quantity)."""
        with np.errstate(all="ignore"):
            r = self._result()
        for key, value in r.to_dict().items():
            values = [b.get("mass_flow_rate") for b in value] if key == "beverloo" else (
                value if isinstance(value, list) else [value])
            if any(isinstance(v, float) and not math.isfinite(v) for v in values):
                raise DemRunFailed(f"the run's {key} is not a finite number (a damaged checkpoint?)")
        if r.fields is not None and not all(np.all(np.isfinite(v)) for v in r.fields.values()):
            raise DemRunFailed("the run's fields are not finite numbers (a damaged checkpoint?)")
        return r

    def _result(self) -> DemResult:
        sc, s = self.scene, self.system
        meas = sc.measure
        ended = self.stop if self.stop in (CLOGGED, STALLED) else WINDOW_NOT_REACHED
        rate = measure.discharge_rate(np.array(self.series_t), np.array(self.series_m), self.m0, meas["window"],
                                      meas["blocks"], ended)
        per_depth = sc.depth if sc.depth is not None else 1.0  # a 3D wedge's rate per metre of depth
        if rate["rate"] is not None:
            rate["rate"] /= per_depth
            rate["error"] /= per_depth
        acc = self.window_fields()
        if meas["fields"]:
            pattern = measure.flow_pattern(acc, self.layout, meas["mass_flow_threshold"])
            window = [self.epochs[e] for e in sorted(self.epochs) if self._in_window(e)]
            pattern["error"] = (measure.metric_error(window, self.layout, meas["blocks"])
                                if pattern["flow_pattern_metric"] is not None else None)
        else:
            pattern = {"flow_pattern": "undetermined", "flow_pattern_metric": None, "error": None, "slab_ratios": [],
                       "flow_pattern_reason": "measure.fields = false: the velocity fields were not sampled"}
        bev = []
        for k, half in ((measure.BEVERLOO_K_RANGE[1], math.pi / 2), (measure.BEVERLOO_K_RANGE[0], math.pi / 2),
                        (measure.BEVERLOO_K_RANGE[1], sc.theta)):
            if self.bulk_fraction is None:
                b = measure.beverloo(sc.plane_flow, 0.0, sc.gravity, sc.outlet, sc.diameter, k, half)
                b.update(mass_flow_rate=None, applies=False,
                         reason="the bulk solid fraction of the fill could not be measured (the section has no "
                                "core one particle diameter from the walls)")
            else:
                b = measure.beverloo(sc.plane_flow, self.bulk_fraction * sc.density, sc.gravity, sc.outlet, sc.diameter, k,
                                     half)
            bev.append(b)
        ts, td = self.timers["settle"], self.timers["discharge"]
        wall = ts[0] + td[0]
        return DemResult(
            mass_flow_rate=rate["rate"], mass_flow_rate_error=rate["error"],
            window=(rate["t_start"], rate["t_end"]) if rate["rate"] is not None else None,
            status=rate["status"], reason=rate["reason"], run_end=self.run_end(),
            flow_pattern=pattern["flow_pattern"], flow_pattern_metric=pattern["flow_pattern_metric"],
            flow_pattern_metric_error=pattern["error"], flow_pattern_reason=pattern["flow_pattern_reason"],
            mass_flow_threshold=meas["mass_flow_threshold"],
            slab_ratios=tuple(pattern["slab_ratios"]), beverloo=tuple(bev),
            bulk_solid_fraction=self.bulk_fraction,
            particle_steps_per_second=_rate(ts[2] + td[2], wall),
            settle_particle_steps_per_second=_rate(ts[2], ts[0]),
            discharge_particle_steps_per_second=_rate(td[2], td[0]),
            wall_time=wall, steps=s.step, dt=s.dt, collision_time=self.tc, particles=sc.count,
            discharged_mass=self.series_m[-1] / per_depth if self.series_m else 0.0,
            discharged_fraction=self.discharged_fraction(),
            scene=sc.to_dict(), settle_kinetic_energy=self.settle_energy,
            settle_kinetic_energy_threshold=sc.fill["ke_threshold"],
            fields=measure.fields(acc, self.layout, depth=sc.plane_depth) if meas["fields"] else None)

    # ------------------------------------------------------------------ checkpoint
    def state_dict(self) -> dict[str, np.ndarray]:
        """The whole state as named arrays (what a checkpoint file holds)."""
        data = self.system.state_dict()
        data.update(
            meta_scene=np.array(self.scene.fingerprint()), meta_phase=np.array(self.phase),
            meta_status=np.array(self.stop),
            meta_scalars=np.array([self.open_step, self.m0, self.crossed0, self.removed0,
                                   -1.0 if self.bulk_fraction is None else self.bulk_fraction, self.next_dump,
                                   -1.0 if self.settle_energy is None else self.settle_energy], float),
            meta_series=np.array([self.series_t, self.series_m, self.series_removed], float).reshape(3, -1),
            meta_timers=np.array([self.timers["settle"], self.timers["discharge"]], float),
            meta_epoch_keys=np.array(sorted(self.epochs), np.int64),
            meta_epochs=np.array([self.epochs[k] for k in sorted(self.epochs)]).reshape(len(self.epochs),
                                                                                      self.layout["size"]))
        return data

    def save(self, path: str) -> None:
        """Write the whole state to `path` (numpy .npz, written atomically)."""
        save_npz(path, self.state_dict())

    @classmethod
    def resume(cls, scene: Scene, path: str) -> "Simulation":
        """Continue the run saved in `path`. The file is checked completely first (its arrays, their shapes,
        dtypes and values, the phase, and that it was written for this scene); anything else is refused with
        InvalidInput."""
        data = read_checkpoint(path)
        where = f"checkpoint {path!r}"
        fingerprint = data.get("meta_scene")
        if (fingerprint is not None and fingerprint.dtype.kind == "U" and fingerprint.shape == ()
                and str(fingerprint) != scene.fingerprint()):
            raise InvalidInput(f"{where} was written for a different scene")
        template = System.create(positions=np.zeros((scene.count, 3)), refresh=False, **scene.system_args())
        sim = cls(scene, template)
        _check_arrays(data, sim.state_dict(), where)
        system = System.from_state_dict(data)
        sim.system = system
        _check_system(system, template, scene, where)
        sim.phase = str(data["meta_phase"])
        sim.stop = str(data["meta_status"])
        sc = data["meta_scalars"]
        if len(sc) not in (6, 7):
            raise InvalidInput(f"{where}: meta_scalars holds {len(sc)} values, expected 6 or 7")
        sim.open_step, sim.m0, sim.crossed0, sim.removed0 = int(sc[0]), *map(float, sc[1:4])
        sim.bulk_fraction = None if sc[4] < 0 else float(sc[4])
        sim.next_dump = int(sc[5])
        sim.settle_energy = float(sc[6]) if len(sc) > 6 and sc[6] >= 0 else None  # not in older checkpoints
        ser = data["meta_series"]
        sim.series_t, sim.series_m, sim.series_removed = (list(map(float, r)) for r in ser)
        tm = data["meta_timers"]
        sim.timers = {"settle": [float(tm[0, 0]), float(tm[0, 1]), int(tm[0, 2])],
                      "discharge": [float(tm[1, 0]), float(tm[1, 1]), int(tm[1, 2])]}
        sim.epochs = {int(k): np.array(v) for k, v in zip(data["meta_epoch_keys"], data["meta_epochs"])}
        _check_meta(sim, system, where)
        return sim


# ---------------------------------------------------------------------- checkpoint validation
_VARIABLE = {"sys_nb_j": 0, "sys_nb_slot": 0, "sys_ph": 0, "sys_pfree": 0, "sys_wph": 0, "sys_wfree": 0,
             "meta_series": 1, "meta_epoch_keys": 0, "meta_epochs": 0,
             "meta_scalars": 0}  # 6 scalars in checkpoints written before the settle energy was recorded, 7 since
"""Arrays whose length along this axis depends on the state (the others have the shapes of a fresh run)."""
_CONSTANT = ("pp", "pw", "sim", "g", "ins")
"""System arrays fixed by the scene: a checkpoint must hold exactly the values a fresh build computes."""
_PER_PARTICLE_CONSTANT = ("rad", "mass", "inv_mass", "inv_inertia")
"""Per-particle arrays fixed by the scene: a fresh build's values in the order of the checkpoint's ids (tag)."""


def read_checkpoint(path: str) -> dict[str, np.ndarray]:
    """Every array of a checkpoint file (.npz, no pickled objects), read into memory; InvalidInput if the file
    cannot be read as one. The file may be anything, so every failure of the reader (numpy, zipfile, zlib raise
    many kinds) means the same: not a readable checkpoint."""
    where = f"checkpoint {path!r}"
    try:
        loaded = np.load(path, allow_pickle=False)
    except Exception as exc:  # noqa: BLE001 (see the docstring)
        raise _unreadable(where, exc) from None
    if not isinstance(loaded, np.lib.npyio.NpzFile):
        raise InvalidInput(f"{where} is not a checkpoint (.npz archive): it holds a single array")
    try:
        with loaded as npz:
            return {k: npz[k] for k in npz.files}
    except Exception as exc:  # noqa: BLE001
        raise _unreadable(where, exc) from None


def _unreadable(where: str, exc: Exception) -> InvalidInput:
    """numpy reads other files as pickles and names allow_pickle, the switch that would load them unsafely: that is
    not advice to pass on."""
    why = "not an .npz archive of plain arrays" if "pickle" in str(exc) else (str(exc) or type(exc).__name__)
    return InvalidInput(f"{where} is not a readable checkpoint: {why}")


def _check_arrays(data: dict, expected: dict, where: str) -> None:
    """The same names, dtypes and shapes as `expected` (up to the state-dependent lengths), finite numbers."""
    missing = sorted(set(expected) - set(data))
    extra = sorted(set(data) - set(expected))
    if missing or extra:
        what = f"lacks {missing[0]!r}" if missing else f"holds an unknown array {extra[0]!r}"
        raise InvalidInput(f"{where} is not a checkpoint of this version: it {what}")
    for key, want in expected.items():
        got = data[key]
        if want.dtype.kind == "U":  # text: any length
            if got.dtype.kind != "U" or got.shape != ():
                raise InvalidInput(f"{where}: {key} is not a text entry")
            continue
        if got.dtype != want.dtype:
            raise InvalidInput(f"{where}: {key} has dtype {got.dtype}, expected {want.dtype}")
        axis = _VARIABLE.get(key)
        shape_ok = got.ndim == want.ndim and all(
            g == w for k, (g, w) in enumerate(zip(got.shape, want.shape)) if k != axis)
        if not shape_ok:
            raise InvalidInput(f"{where}: {key} has shape {got.shape}, expected {want.shape}"
                               + (" (any length along axis %d)" % axis if axis is not None else ""))
        if got.dtype.kind == "f" and not np.all(np.isfinite(got)):
            raise InvalidInput(f"{where}: {key} holds non-finite values")


def _check_system(s: System, template: System, scene: Scene, where: str) -> None:
    """Values of the system arrays: the scene's constants, valid flags, counters and neighbour lists (the kernels
    index with these without bounds checks; positions need only be finite, the cell lists clamp them)."""
    a, t = s.arrays, template.arrays
    if s.dim != scene.dim:
        raise InvalidInput(f"{where}: dimension {s.dim}, the scene's is {scene.dim}")
    for key in _CONSTANT:
        if not np.array_equal(a[key], t[key]):
            raise InvalidInput(f"{where}: {key} differs from the scene's")
    tag = a["tag"]
    if not np.array_equal(np.sort(tag), np.arange(len(t["tag"]))):
        raise InvalidInput(f"{where}: the particle ids are not a numbering of the scene's particles")
    for key in _PER_PARTICLE_CONSTANT:
        if not np.array_equal(a[key], t[key][tag]):
            raise InvalidInput(f"{where}: {key} differs from the scene's")
    walls = a["walls"].copy()
    walls[scene.plug_index, 1] = 1.0
    if not np.array_equal(walls, t["walls"]) or a["walls"][scene.plug_index, 1] not in (0.0, 1.0):
        raise InvalidInput(f"{where}: the walls differ from the scene's")
    n = scene.count
    for key in ("active", "fresh"):
        if not np.all((a[key] == 0) | (a[key] == 1)):
            raise InvalidInput(f"{where}: {key} holds values other than 0 and 1")
    cnt = a["cnt"]
    live = int(np.count_nonzero(a["active"] == 1))
    if (np.any(cnt < 0) or cnt[K.NACTIVE] != live or cnt[K.PENDING] > n - live or cnt[K.LAST_INSERT] > cnt[K.STEP]
            or cnt[K.FORCE_BUILD] > 1):
        raise InvalidInput(f"{where}: the counters are inconsistent")
    start, nbj = a["nb_start"], a["nb_j"]
    rows = np.repeat(np.arange(n), np.diff(start)) if start[0] == 0 and np.all(np.diff(start) >= 0) else None
    if (rows is None or start[-1] != len(nbj) or len(a["nb_slot"]) != len(nbj)
            or np.any(nbj <= rows) or np.any(nbj >= n)):
        raise InvalidInput(f"{where}: the neighbour lists are damaged")
    if not (pool_is_consistent(a["nb_slot"], a["ph"], a["pfree"], int(cnt[K.PAIR_FREE]))
            and pool_is_consistent(a["wslot"], a["wph"], a["wfree"], int(cnt[K.WALL_FREE]))):
        raise InvalidInput(f"{where}: the contact histories are damaged")
    if np.any(a["wmask"] < 0) or np.any(np.right_shift(a["wmask"], len(a["walls"])) != 0):
        raise InvalidInput(f"{where}: the wall masks are damaged")


def _check_meta(sim: Simulation, s: System, where: str) -> None:
    """The run's own state: a known phase and stop, the plug in place exactly while settling, the opening and the
    discharge series as the run records them (a sample per chunk at t = steps since opening × dt, the last one
    the tallies now), the field epochs inside the window with sample counts the series allows."""
    a = s.arrays
    plug = a["walls"][sim.scene.plug_index, 1] == 1.0
    if sim.phase not in PHASES:
        raise InvalidInput(f"{where}: unknown phase {sim.phase!r} (expected one of {', '.join(PHASES)})")
    if sim.stop not in ("", EMPTIED, TIME_UP, WINDOW_PASSED, CLOGGED, STALLED) or (sim.stop == "") != (sim.phase != "done"):
        raise InvalidInput(f"{where}: unknown or misplaced end of run {sim.stop!r}")
    bad = f"{where}: the state of the {sim.phase} phase is inconsistent"
    if sim.next_dump < 0 or any(v < 0 for ph in sim.timers.values() for v in ph):
        raise InvalidInput(bad)
    if sim.phase == "settle":
        if not (plug and sim.open_step == -1 and not sim.series_t and not sim.epochs and sim.m0 == 0
                and sim.crossed0 == sim.removed0 == 0 and sim.bulk_fraction is None):
            raise InvalidInput(bad)
        return
    total = float(np.sum(a["mass"]))
    t, m, removed = (np.array(x) for x in (sim.series_t, sim.series_m, sim.series_removed))
    k = len(t)
    if (plug or not 0 <= sim.open_step <= s.step or k < 1 or not 0 < sim.m0 <= total * (1 + 1e-12)
            or sim.crossed0 != 0 or sim.removed0 != 0
            or not (sim.bulk_fraction is None or 0 < sim.bulk_fraction <= 1)):
        raise InvalidInput(bad)
    steps = np.minimum(np.arange(k) * sim.chunk, s.step - sim.open_step)
    steps[-1] = s.step - sim.open_step
    if (not np.array_equal(t, steps * s.dt) or m[-1] != a["tally"][K.CROSSED_MASS]
            or removed[-1] != a["tally"][K.REMOVED_COUNT] or np.any(np.abs(np.diff(m)) > total * (1 + 1e-12))
            or np.any(np.diff(removed) < 0) or np.any(removed != np.round(removed)) or abs(m[0]) > 0):
        raise InvalidInput(f"{where}: the discharge series is damaged")
    for e, acc in sim.epochs.items():
        samples = acc[-1]
        if not (sim._in_window(e) and samples == round(samples) and 0 <= samples <= k
                and np.all(acc[: sim.layout["nr"] * sim.layout["nh"] * 4].reshape(-1, 4)[:, :2] >= 0)):
            raise InvalidInput(f"{where}: the field accumulators are damaged")
