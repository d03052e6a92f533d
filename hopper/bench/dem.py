"""`hopper bench dem`: the LAMMPS yardstick deck shipped as hopper/dem/cone-hopper.lmp, run by hopper and by LAMMPS,
one after the other, with the same particles, contact law, walls, time step and step counts.

Scene (reduced units d = m = g = 1): N spheres of diameter 1 and density 1.9099 (mass 1.0000) poured from random
non-overlapping places in the cylinder r < 11, 21 < z < 74 at v_z = −2; a cone from radius R0 at z = 0 to 12 at
z = 20 with a cylinder of radius 12 up to z = 75; a plug plane at z = 0 removed after NSET steps; particles below
z = −1 leave. Contacts (particles and walls): linear spring kn = 2e5, kt = 2/7 kn, damping on the reduced mass
γn = 50, γt = γn/2, Coulomb μ = 0.5 (LAMMPS gran/hooke/history), dt = 1e-4, neighbour skin 0.2.

Throughput = particle-steps per second of wall time for each phase (LAMMPS: atoms × steps / loop time, the mean of
the first and last atom count in the discharge). Because other work on the machine steals time, the CPU-time
throughput is reported too (LAMMPS: loop time × its "CPU use"; hopper: process time). Discharge rate: particles
leaving per unit time over the second half of the discharge, from counts every 5000 steps (LAMMPS' thermo
interval), with a block standard error.

JSON: the deck's reduced units (d = 1, m = 1, g = 1) read as SI, so lengths are in particle diameters, times in
√(d/g) and rates in particles per unit time (`unit_system` says so).

Other modes (docs/reference.md §10.3-10.4): run_seeds, the yardstick's discharge rate over fill seeds on both sides
and whether the two agree within their combined standard error (each engine pours its own fill); run_scene_seeds,
the same for a scene file (LAMMPS through hopper.dem.lammps_engine, from hopper's fill); run_memory, the peak
resident memory of whole runs at two sizes and the bytes per particle; run_repose, hopper's angle of repose against
rolling resistance (hopper.dem.repose).
"""
from __future__ import annotations

import copy
import math
import os
import statistics
from typing import Callable

import numpy as np

from hopper.bench import machine
from hopper.dem.lammps import DECK_NAME, LammpsMissing, available, run_lammps
from hopper.dem.scene import scene_from_dict
from hopper.dem.simulate import DemRunFailed, Simulation

SAMPLE_STEPS = 5000  # the deck's discharge thermo interval
DT = 1.0e-4


def bench_scene(n: int, r0: float, nset: int, ndis: int, seed: int = 12345, rolling_friction: float = 0.0) -> dict:
    """The yardstick as a hopper scene dict (`seed`: the fill's; `rolling_friction`: μ_r, 0 = none)."""
    return {
        "scene": {"name": "cone-hopper.lmp", "dimension": 3, "seed": seed, "gravity": 1.0},
        "particles": {"count": n, "diameter": 1.0, "density": 1.9099},
        "contact": {"stiffness": 2.0e5, "damping_rate": 50.0, "friction": 0.5, "tangential_stiffness_ratio": 2 / 7,
                    "tangential_damping_ratio": 0.5, "rolling_friction": rolling_friction},
        "hopper": {"half_angle": math.degrees(math.atan((12.0 - r0) / 20.0)), "outlet": 2 * r0, "height": 20.0,
                   "bin_height": 55.0},
        "fill": {"bottom": 21.0, "top": 74.0, "radius": 11.0, "velocity": -2.0, "settle_steps": nset},
        "run": {"dt": DT, "skin": 0.2, "discharge_steps": ndis, "remove_below": -1.0, "chunk_steps": 500},
        "measure": {"fields": False},
    }


def _rate(steps: np.ndarray, left: np.ndarray) -> dict:
    """Particles leaving per unit time over the second half, and the block standard error (None, with the reason,
    if the second half holds fewer than three samples)."""
    half = steps[-1] / 2
    sel = steps >= half - 1e-9
    s, c = steps[sel], left[sel]
    if len(s) < 3:
        return {"particle_discharge_rate": None, "particle_discharge_rate_error": None,
                "reason": f"the second half of the discharge holds {len(s)} samples (every {SAMPLE_STEPS} steps), "
                          "at least 3 are needed: use more discharge steps"}
    t = s * DT
    blocks = np.diff(c) / np.diff(t)
    return {"particle_discharge_rate": float((c[-1] - c[0]) / (t[-1] - t[0])),
            "particle_discharge_rate_error": float(np.std(blocks, ddof=1) / math.sqrt(len(blocks))),
            "reason": f"second half of the discharge, {len(blocks)} blocks of {SAMPLE_STEPS} steps"}


def run_hopper(n: int, nset: int, ndis: int, r0: float, seed: int = 12345, rolling_friction: float = 0.0) -> dict:
    scene = scene_from_dict(bench_scene(n, r0, nset, ndis, seed, rolling_friction))
    # load (or compile) the kernels before timing
    Simulation(scene_from_dict(bench_scene(200, r0, 10, ndis))).run(stop_after_steps=1)
    sim = Simulation(scene)
    sim.run()
    ts, td = sim.timers["settle"], sim.timers["discharge"]
    every = SAMPLE_STEPS // scene.run["chunk_steps"]
    steps = np.arange(len(sim.series_t)) * scene.run["chunk_steps"]
    pick = slice(0, None, every)
    return {"settle_particle_steps_per_second": ts[2] / ts[0], "discharge_particle_steps_per_second": td[2] / td[0],
            "settle_cpu_particle_steps_per_second": ts[2] / ts[1],
            "discharge_cpu_particle_steps_per_second": td[2] / td[1],
            **_rate(steps[pick], np.array(sim.series_removed)[pick]),
            "particles_left": int(sim.series_removed[-1]), "wall_time": ts[0] + td[0]}


def lammps_variables(n: int, r0: float, seed: int, rolling_friction: float) -> dict:
    """The deck's optional variables for the bench scene: SEED, and with rolling resistance MUR, KR and the absolute
    rolling damping of a particle pair (GRP) and of a wall contact (GRW), hopper's C_r = ratio × m* γ_n."""
    out = {"SEED": seed}
    if rolling_friction > 0:
        sc = scene_from_dict(bench_scene(n, r0, 5000, 10000, seed, rolling_friction))
        law, m = sc.particle_law, sc.smallest_mass()
        out.update(MUR=repr(rolling_friction), KR=repr(law.rolling_stiffness_ratio * law.stiffness),
                   GRP=repr(law.rolling_damping_ratio * law.dashpot(0.5 * m)),
                   GRW=repr(law.rolling_damping_ratio * law.dashpot(m)))
    return out


def run_lammps_side(n: int, nset: int, ndis: int, r0: float, seed: int = 12345, rolling_friction: float = 0.0,
                    deck: str | None = None) -> dict:
    log = run_lammps(n, r0, nset, ndis, deck=deck, variables=lammps_variables(n, r0, seed, rolling_friction))
    (t1, s1, a1), (t2, s2, a2) = log["loops"][:2]
    dis = log["thermo"][1]
    atoms0 = dis[0][2]
    cpu = log["cpu_use"] + [1.0, 1.0]
    steps = np.array([row[0] - dis[0][0] for row in dis])
    left = np.array([atoms0 - row[2] for row in dis])
    mean_atoms = 0.5 * (atoms0 + a2)
    return {"settle_particle_steps_per_second": a1 * s1 / t1,
            "discharge_particle_steps_per_second": mean_atoms * s2 / t2,
            "settle_cpu_particle_steps_per_second": a1 * s1 / (t1 * cpu[0]),
            "discharge_cpu_particle_steps_per_second": mean_atoms * s2 / (t2 * cpu[1]),
            **_rate(steps, left), "particles_left": int(atoms0 - a2), "wall_time": t1 + t2,
            "reported_particle_steps_per_second": log["atom_steps_per_second"]}


_MEDIANS = ("settle_particle_steps_per_second", "discharge_particle_steps_per_second",
            "settle_cpu_particle_steps_per_second", "discharge_cpu_particle_steps_per_second")
_RATIOS = {"settle_ratio": "settle_particle_steps_per_second", "discharge_ratio": "discharge_particle_steps_per_second",
           "discharge_cpu_ratio": "discharge_cpu_particle_steps_per_second"}


def run_bench(n: int = 8000, nset: int = 80000, ndis: int = 30000, r0: float = 3.0, repeats: int = 1,
              progress: Callable[[str], None] | None = None, rolling_friction: float = 0.0) -> dict:
    """Run hopper, then LAMMPS, `repeats` times; medians of the throughputs and of their ratios (hopper/LAMMPS);
    the discharge rates of the last repetition. `rolling_friction` > 0: rolling resistance on both sides (the deck
    then runs `pair_style granular ... rolling sds`)."""
    if not available():
        raise LammpsMissing("LAMMPS is not installed: pip install 'hopper[lammps]' (the lammps[mpi] wheel)")
    say = progress or (lambda msg: None)
    runs = []
    for k in range(repeats):
        say(f"[{k + 1}/{repeats}] hopper: {n} spheres, {nset} + {ndis} steps ...")
        h = run_hopper(n, nset, ndis, r0, rolling_friction=rolling_friction)
        say(f"[{k + 1}/{repeats}] LAMMPS: the same ...")
        lm = run_lammps_side(n, nset, ndis, r0, rolling_friction=rolling_friction)
        runs.append({"hopper": h, "lammps": lm, **{r: h[q] / lm[q] for r, q in _RATIOS.items()}})

    def side(name: str) -> dict:
        last = runs[-1][name]
        return {**{q: statistics.median(r[name][q] for r in runs) for q in _MEDIANS},
                **{q: last[q] for q in ("particle_discharge_rate", "particle_discharge_rate_error", "reason")}}

    return {
        "deck": DECK_NAME, "unit_system": "the deck's reduced units (d = 1, m = 1, g = 1) read as SI",
        "particles": n, "settle_steps": nset, "discharge_steps": ndis, "outlet_radius": r0, "repeats": repeats,
        "rolling_friction": rolling_friction, "hopper": side("hopper"), "lammps": side("lammps"),
        **{r: statistics.median(run[r] for run in runs) for r in _RATIOS},
        "runs": runs, **machine(),
    }


#: the rate keys of run_seeds / run_scene_seeds whose unit is that of the rate (1/s for the yardstick, kg/s for a
#: scene, kg/(s·m) for a 2D scene)
RATE_KEYS = ("hopper_mean", "hopper_standard_error", "lammps_mean", "lammps_standard_error", "combined_error",
             "mass_flow_rate", "mass_flow_rate_error")


def _mean_se(values: list[float]) -> tuple[float, float]:
    """Mean and its standard error over independent runs (std/√n, ddof = 1)."""
    return float(np.mean(values)), float(np.std(values, ddof=1) / math.sqrt(len(values)))


def agreement(a: list[float], b: list[float]) -> dict:
    """Two engines' rates over independent fills: the means, their standard errors, the combined error
    √(s_a² + s_b²) and how many combined errors apart the means are (agree if < 2)."""
    (ma, sa), (mb, sb) = _mean_se(a), _mean_se(b)
    combined = math.hypot(sa, sb)
    return {"hopper_mean": ma, "hopper_standard_error": sa, "lammps_mean": mb, "lammps_standard_error": sb,
            "combined_error": combined, "combined_errors_apart": abs(ma - mb) / combined if combined > 0 else 0.0}


def run_seeds(n: int = 8000, nset: int = 80000, ndis: int = 100000, r0: float = 3.0, seeds: int = 5,
              rolling_friction: float = 0.0, progress: Callable[[str], None] | None = None,
              classic_deck: str | None = None) -> dict:
    """The yardstick's discharge rate over fill seeds 1..`seeds` on both sides (each engine pours its own fill:
    hopper's random placement, LAMMPS's create_atoms with the seed), and their agreement (`agreement`).
    `classic_deck`: a deck whose rates are added as a third column (the deck with LAMMPS's classic
    hooke/history walls, for the record of what they did)."""
    if not available():
        raise LammpsMissing("LAMMPS is not installed: pip install 'hopper[lammps]' (the lammps[mpi] wheel)")
    say = progress or (lambda msg: None)
    rows = []
    for seed in range(1, seeds + 1):
        say(f"[seed {seed}/{seeds}] hopper, then LAMMPS: {n} spheres, {nset} + {ndis} steps ...")
        h = run_hopper(n, nset, ndis, r0, seed, rolling_friction)
        lm = run_lammps_side(n, nset, ndis, r0, seed, rolling_friction)
        row = {"seed": seed, "hopper": _rate_only(h), "lammps": _rate_only(lm)}
        if classic_deck:
            row["lammps_classic"] = _rate_only(run_lammps_side(n, nset, ndis, r0, seed, rolling_friction,
                                                               deck=classic_deck))
        rows.append(row)
    rate = "particle_discharge_rate"
    out = {"deck": DECK_NAME, "unit_system": "the deck's reduced units (d = 1, m = 1, g = 1) read as SI",
           "particles": n, "settle_steps": nset, "discharge_steps": ndis, "outlet_radius": r0,
           "rolling_friction": rolling_friction, "seeds": rows,
           **agreement([r["hopper"][rate] for r in rows], [r["lammps"][rate] for r in rows]), **machine()}
    if classic_deck:
        out["lammps_classic_mean"], out["lammps_classic_standard_error"] = _mean_se(
            [r["lammps_classic"][rate] for r in rows])
    return out


def _rate_only(side: dict) -> dict:
    return {k: side[k] for k in ("particle_discharge_rate", "particle_discharge_rate_error")}


def with_lammps_conventions(data: dict) -> dict:
    """A scene dict run by hopper with LAMMPS's conventions: hopper.dem.contact.LAMMPS_CONVENTIONS in [contact]
    ([wall_contact] takes the keys it does not set from there) and run.dashpot_velocity = "half_step"
    (docs/reference.md §10.4). The LAMMPS deck of the scene is the same either way."""
    from hopper.dem.contact import LAMMPS_CONVENTIONS

    out = copy.deepcopy(data)
    out.setdefault("contact", {}).update(LAMMPS_CONVENTIONS)
    out.setdefault("run", {})["dashpot_velocity"] = "half_step"
    return out


def run_scene_seeds(path: str, seeds: int = 5, ranks: int = 1, progress: Callable[[str], None] | None = None,
                    lammps_conventions: bool = False) -> dict:
    """A scene file on both engines (hopper; LAMMPS through `--engine lammps` on `ranks` ranks, from hopper's fill
    written as its data file) over scene seeds 1..`seeds`: each engine's mass flow rate and its error, and their
    agreement over the seeds. `lammps_conventions`: hopper runs with_lammps_conventions(scene)."""
    import tempfile

    from hopper.dem.lammps_engine import run_scene
    from hopper.scene import load_dem_scene

    if not available():
        raise LammpsMissing("LAMMPS is not installed: pip install 'hopper[lammps]' (the lammps[mpi] wheel)")
    say = progress or (lambda msg: None)
    base = load_dem_scene(path)
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for seed in range(1, seeds + 1):
            data = with_lammps_conventions(base.to_dict()) if lammps_conventions else base.to_dict()
            data.setdefault("scene", {})["seed"] = seed
            sc = scene_from_dict(data)
            say(f"[seed {seed}/{seeds}] {path}: hopper ...")
            h = Simulation(sc).run().to_dict()
            say(f"[seed {seed}/{seeds}] {path}: LAMMPS on {ranks} rank(s) ...")
            lm, _ = run_scene(sc, os.path.join(tmp, f"seed{seed}.lmp"), ranks)
            rows.append({"seed": seed, **{side: {k: r[k] for k in ("mass_flow_rate", "mass_flow_rate_error",
                                                                     "status", "wall_time")}
                                          for side, r in (("hopper", h), ("lammps", lm))}})
    measured = [r for r in rows if r["hopper"]["mass_flow_rate"] is not None
                and r["lammps"]["mass_flow_rate"] is not None]
    if len(measured) < 2:
        raise DemRunFailed(f"{path}: fewer than two seeds measured a discharge rate on both engines")
    return {"scene_file": path, "particles": base.count, "dimension": base.dim, "geometry": base.geometry, "ranks": ranks,
            "lammps_conventions": lammps_conventions, "seeds": rows,
            **agreement([r["hopper"]["mass_flow_rate"] for r in measured],
                        [r["lammps"]["mass_flow_rate"] for r in measured]), **machine()}


#: `hopper bench dem --memory`: the yardstick at these sizes (the geometry scaled with the cube root of the count)
MEMORY_SIZES = (8000, 64000)
#: the discharge steps of a memory run (the settle steps scale with the fall height: 80000 √scale)
MEMORY_DISCHARGE_STEPS = 10000


def scaled_scene(n: int, seed: int = 12345) -> dict:
    """The yardstick scaled to n spheres: every length × (n/8000)^(1/3) (the outlet, the cone, the bin, the fill
    region), the settle steps × √ of that (the fall), MEMORY_DISCHARGE_STEPS of discharge."""
    k = (n / 8000) ** (1 / 3)
    d = bench_scene(n, 3.0 * k, int(80000 * math.sqrt(k)), MEMORY_DISCHARGE_STEPS, seed)
    d["hopper"].update(half_angle=math.degrees(math.atan(9.0 / 20.0)), height=20.0 * k, bin_height=55.0 * k)
    d["fill"].update(bottom=21.0 * k, top=74.0 * k, radius=11.0 * k)
    return d


_MEMORY_CHILD = """
import json, sys
from hopper.dem.scene import scene_from_dict
from hopper.dem.simulate import Simulation
Simulation(scene_from_dict(json.loads(sys.argv[1]))).run()
"""


def _peak_rss(cmd: list[str], env: dict | None = None, cwd: str | None = None) -> int:
    """Peak resident set size (bytes) of a child process run to its end (os.wait4's ru_maxrss, KiB on Linux)."""
    import subprocess

    proc = subprocess.Popen(cmd, env=env, cwd=cwd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _, status, usage = os.wait4(proc.pid, 0)
    err = proc.stderr.read().decode(errors="replace").strip().splitlines()
    proc.stderr.close()
    if status != 0:
        raise DemRunFailed(f"memory run failed: {err[-1] if err else f'status {status}'}")
    return int(usage.ru_maxrss) * 1024


def run_memory(sizes: tuple[int, ...] = MEMORY_SIZES, progress: Callable[[str], None] | None = None) -> dict:
    """Peak RSS of a whole yardstick run (scaled_scene: pour, settle, discharge) at each size on both sides, each
    in a fresh process (hopper: the Python process; LAMMPS: the wheel's `lmp` binary on the scene's deck, from
    hopper's fill), and the bytes per particle: the difference of the peaks over the difference of the sizes."""
    import json
    import sys
    import tempfile

    from hopper.dem.lammps import lammps_env
    from hopper.dem.lammps_engine import lmp_binary, prepare

    if not available():
        raise LammpsMissing("LAMMPS is not installed: pip install 'hopper[lammps]' (the lammps[mpi] wheel)")
    say = progress or (lambda msg: None)
    peaks = {"hopper": [], "lammps": []}
    with tempfile.TemporaryDirectory() as tmp:
        for n in sizes:
            d = scaled_scene(n)
            say(f"hopper: {n} spheres ...")
            peaks["hopper"].append(_peak_rss([sys.executable, "-c", _MEMORY_CHILD, json.dumps(d)]))
            say(f"LAMMPS: {n} spheres ...")
            sc = scene_from_dict(d)
            deck = os.path.join(tmp, f"memory{n}.lmp")
            prepare(sc, deck)
            with open(deck, "a", encoding="utf-8") as fh:
                fh.write(f"run {d['fill']['settle_steps']}\nunfix plug\n"
                         f"fix remove all evaporate 500 1000000000 below 4711\nrun {d['run']['discharge_steps']}\n")
            peaks["lammps"].append(_peak_rss([lmp_binary(), "-in", os.path.basename(deck), "-log", "none",
                                              "-screen", "none"], env=lammps_env(), cwd=tmp))
    per = {side: (p[-1] - p[0]) / (sizes[-1] - sizes[0]) for side, p in peaks.items()}
    return {"deck": DECK_NAME, "unit_system": "the deck's reduced units (d = 1, m = 1, g = 1) read as SI",
            "particles": list(sizes), **{side: {"peak_memory": peaks[side], "bytes_per_particle": per[side]}
                                          for side in peaks}, **machine()}


def format_memory(d: dict, markdown: bool) -> str:
    sizes = d["particles"]
    if markdown:
        head = "| peak RSS | " + " | ".join(f"{n:,} spheres" for n in sizes) + " | bytes per particle |"
        lines = [head, "|---" * (len(sizes) + 2) + "|"]
        for side, name in (("hopper", "hopper"), ("lammps", "LAMMPS 2025.7 (`lmp`)")):
            r = d[side]
            lines.append(f"| {name} | " + " | ".join(f"{p / 2**20:.0f} MB" for p in r["peak_memory"])
                         + f" | {r['bytes_per_particle'] / 1e3:.2f} kB |")
        return "\n".join(lines + ["", f"{d['machine']}, {d['date']}"])
    return "\n".join(
        [f"peak RSS of a scaled yardstick run at {', '.join(map(str, sizes))} spheres"]
        + [f"  {side:7s} " + ", ".join(f"{p / 2**20:.0f} MB" for p in d[side]["peak_memory"])
           + f";  {d[side]['bytes_per_particle']:.0f} bytes per particle" for side in ("hopper", "lammps")])


def format_seeds(d: dict, markdown: bool) -> str:
    """The per-seed rates of run_seeds / run_scene_seeds and their agreement."""
    key = "particle_discharge_rate" if "deck" in d else "mass_flow_rate"
    sides = ["hopper", "lammps"] + (["lammps_classic"] if "lammps_classic_mean" in d else [])
    names = {"hopper": "hopper", "lammps": "LAMMPS", "lammps_classic": "LAMMPS, classic walls"}

    def cell(r: dict) -> str:
        if r[key] is None:
            return f"n/a ({r.get('status', '')})"
        return f"{r[key]:.4g} ± {r[key + '_error']:.2g}"

    rows = [[str(r["seed"])] + [cell(r[s]) for s in sides] for r in d["seeds"]]
    means = ["mean ± s.e."] + [f"{d['hopper_mean']:.4g} ± {d['hopper_standard_error']:.2g}",
                               f"{d['lammps_mean']:.4g} ± {d['lammps_standard_error']:.2g}"]
    if "lammps_classic_mean" in d:
        means.append(f"{d['lammps_classic_mean']:.4g} ± {d['lammps_classic_standard_error']:.2g}")
    verdict = (f"difference {d['hopper_mean'] - d['lammps_mean']:+.3g} = {d['combined_errors_apart']:.2f} combined "
               f"standard errors ({d['combined_error']:.2g})")
    header = ["seed"] + [names[s] for s in sides]
    if markdown:
        lines = ["| " + " | ".join(header) + " |", "|---" * len(header) + "|"]
        lines += ["| " + " | ".join(r) + " |" for r in rows + [means]]
        return "\n".join(lines + ["", verdict + f"; {d['machine']}, {d['date']}"])
    width = 24
    lines = ["".join(h.ljust(width) for h in header)]
    lines += ["".join(c.ljust(width) for c in r) for r in rows + [means]]
    return "\n".join(lines + [verdict])


#: `hopper bench dem --repose`: the rolling-resistance coefficients and pile sizes of the table
REPOSE_ROLLING = (0.0, 0.05, 0.1, 0.2, 0.4)
#: (dimension, particles, funnel outlet in diameters): 800 discs, about 20 s a pile on one core (a 5000-sphere pile,
#: (3, 5000, 8.0), takes about 4 minutes: run_repose(piles=...) for spheres)
REPOSE_PILES = ((2, 800, 12.0),)


def run_repose(seeds: int = 3, rolling: tuple[float, ...] = REPOSE_ROLLING, piles=REPOSE_PILES,
               progress: Callable[[str], None] | None = None) -> dict:
    """The angle of repose of poured piles (hopper.dem.repose) against μ_r, μ = 0.5 (discs by default): the
    mean over `seeds` fills with its standard error (seed to seed)."""
    from hopper.dem.repose import angle_of_repose, pile_scene

    say = progress or (lambda msg: None)
    out = []
    for dim, count, outlet in piles:
        for mu_r in rolling:
            angles, times = [], []
            for seed in range(1, seeds + 1):
                say(f"{'spheres' if dim == 3 else 'discs'}: {count}, μ_r = {mu_r:g}, seed {seed}/{seeds} ...")
                r = angle_of_repose(pile_scene(dim, count, rolling_friction=mu_r, seed=seed, outlet=outlet))
                angles.append(r["angle"])
                times.append(r["wall_time"])
            mean, se = _mean_se(angles) if seeds > 1 else (angles[0], None)
            out.append({"dimension": dim, "particles": count, "rolling_friction": mu_r, "friction": 0.5,
                        "angles_of_repose": angles, "angle_of_repose": mean, "angle_of_repose_error": se,
                        "wall_time": float(np.sum(times))})
    return {"piles": out, "seeds": seeds, **machine()}


def format_repose(d: dict, markdown: bool) -> str:
    rolling = sorted({p["rolling_friction"] for p in d["piles"]})
    groups = {}
    for p in d["piles"]:
        groups.setdefault((p["dimension"], p["particles"]), {})[p["rolling_friction"]] = p

    def cell(p: dict) -> str:
        err = "" if p["angle_of_repose_error"] is None else f" ± {p['angle_of_repose_error']:.1f}"
        return f"{p['angle_of_repose']:.1f}°{err}"

    header = ["μ_r"] + [f"{n} {'spheres' if dim == 3 else 'discs'}" for dim, n in groups]
    rows = [[f"{mu:g}"] + [cell(g[mu]) for g in groups.values()] for mu in rolling]
    note = (f"DEM, μ = 0.5, ε = 0.5, poured from a funnel onto a rough floor (hopper.dem.repose); mean ± s.e. over "
            f"{d['seeds']} fills; {d['machine']}, {d['date']}")
    if markdown:
        lines = ["| " + " | ".join(header) + " |", "|---" * len(header) + "|"]
        return "\n".join(lines + ["| " + " | ".join(r) + " |" for r in rows] + ["", note])
    return "\n".join(["".join(h.ljust(18) for h in header)] + ["".join(c.ljust(18) for c in r) for r in rows]
                     + [note])


def format_bench(d: dict, markdown: bool = False) -> str:
    """The throughput table: text, or (markdown) the docs' table with the ratios' range over the repetitions."""
    def m(x: float) -> str:
        return f"{x / 1e6:7.2f} M"

    if markdown:
        return _bench_markdown(d)
    h, lm = d["hopper"], d["lammps"]
    return "\n".join([
        f"{d['deck']}: {d['particles']} spheres, {d['settle_steps']} settle + {d['discharge_steps']} discharge "
        f"steps, median of {d['repeats']}"
        + (f", rolling resistance μ_r = {d['rolling_friction']:g}" if d["rolling_friction"] else "")
        + f"; {d['machine']}, {d['date']}",
        "particle-steps/s        hopper      LAMMPS     ratio",
        f"  settling            {m(h['settle_particle_steps_per_second'])}  "
        f"{m(lm['settle_particle_steps_per_second'])}   {d['settle_ratio']:.2f}",
        f"  discharging         {m(h['discharge_particle_steps_per_second'])}  "
        f"{m(lm['discharge_particle_steps_per_second'])}   {d['discharge_ratio']:.2f}",
        f"  discharging (CPU)   {m(h['discharge_cpu_particle_steps_per_second'])}  "
        f"{m(lm['discharge_cpu_particle_steps_per_second'])}   {d['discharge_cpu_ratio']:.2f}",
        f"discharge rate (second half, per unit time): hopper {_rate_text(h)}, LAMMPS {_rate_text(lm)}",
    ])


def _rate_text(side: dict) -> str:
    """One engine's discharge rate with its error, or why it has none."""
    if side["particle_discharge_rate"] is None:
        return f"n/a ({side['reason']})"
    return f"{side['particle_discharge_rate']:.3g} ± {side['particle_discharge_rate_error']:.2g}"


def _bench_markdown(d: dict) -> str:
    h, lm = d["hopper"], d["lammps"]

    def ratio(key: str) -> str:
        values = [run[key] for run in d["runs"]]
        spread = f" (range {min(values):.2f}–{max(values):.2f})" if len(values) > 1 else ""
        return f"{d[key]:.2f}{spread}"

    rows = [("settling", "settle_particle_steps_per_second", "settle_ratio"),
            ("discharging", "discharge_particle_steps_per_second", "discharge_ratio"),
            ("discharging, CPU time", "discharge_cpu_particle_steps_per_second", "discharge_cpu_ratio")]
    lines = ["| particle-steps/s | hopper | LAMMPS | ratio |", "|---|---|---|---|"]
    lines += [f"| {name} | {h[q] / 1e6:.2f} M | {lm[q] / 1e6:.2f} M | {ratio(r)} |" for name, q, r in rows]

    return "\n".join(lines + [
        "", f"{d['particles']} spheres, {d['settle_steps']} settling + {d['discharge_steps']} discharging steps, "
        f"medians of {d['repeats']} runs, hopper then LAMMPS each time, one core each"
        + (f", rolling resistance μ_r = {d['rolling_friction']:g}" if d["rolling_friction"] else "")
        + f"; discharge rate (particles per unit time, second half, last run): hopper {_rate_text(h)}, LAMMPS {_rate_text(lm)}.",
        f"Measured on {d['machine']}, {d['date']}."])
