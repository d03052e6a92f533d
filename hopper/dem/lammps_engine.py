"""LAMMPS as the engine of a hopper scene: `hopper dem run SCENE.toml --engine lammps [--np N]`.

The scene is translated into a LAMMPS deck (hopper.dem.lammps_deck) with hopper's own fill as its data file, and
run by the PyPI LAMMPS wheel (the `lammps` extra) on N MPI ranks with the wheel's mpiexec. The run is driven by the
same code as hopper's own runs: every rank executes `hopper.dem.simulate.Simulation` on a `LammpsSystem`, which
advances LAMMPS chunk by chunk and gathers what the measurements read (positions, velocities, the mass still above
the outlet), so the phases (settle until the kinetic-energy threshold, open, discharge, stop), the discharge rate,
the fields and the flow pattern are measured exactly as for the in-house engine, with the same JSON keys. Every
rank gathers the whole state (gathers are collective: every rank must ask for the same data at the same step, so
every rank also takes the snapshots, the others into a scratch directory) and so takes the same decisions; rank 0
writes the result.

The deck is written before the run (so that it is kept when LAMMPS fails) and completed after it with the runs the
driver issued, so that `lmp -in DECK` (or `mpiexec -n N lmp -in DECK`) repeats the run and writes its discharge
series (DECK.series: step, mass above the outlet, atoms).

Without the extra, LammpsMissing (one line naming `pip install 'hopper[lammps]'`); a LAMMPS error is relayed in
one line as LammpsRunFailed, the deck kept.
"""
from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import tempfile

import numpy as np

from hopper import files
from hopper.dem import integrate as K
from hopper.dem import lammps_deck
from hopper.dem.cells import build_neighbours
from hopper.dem.lammps import LammpsMissing, available, lammps_env
from hopper.dem.budget import check_fits_memory, memory_estimate
from hopper.dem.scene import Scene, scene_from_dict
from hopper.dem.system import KernelState, System
from hopper.errors import HopperError, InvalidInput

#: the removed particles are deleted every chunk (fix evaporate); this is its random seed (deletion order only)
EVAPORATE_SEED = 4711
#: peak resident memory of one rank before the scene's arrays, bytes: the interpreter with numpy, numba, the driver's
#: modules and a LAMMPS instance; 124,564 kB measured on the development machine (`mpiexec -n 1`, ru_maxrss,
#: Python 3.11, 2026-12-20)
RANK_MEMORY = 124_564 * 1024


class LammpsRunFailed(HopperError):
    """LAMMPS stopped with an error; the message is LAMMPS's, the deck is kept."""


def mpiexec() -> str:
    """The MPI launcher that belongs to the wheel's MPI library (mpich's, installed beside the interpreter)."""
    here = os.path.join(sys.prefix, "bin", "mpiexec")
    found = here if os.path.exists(here) else shutil.which("mpiexec")
    if not found:
        raise LammpsMissing("LAMMPS's MPI launcher mpiexec was not found: pip install 'hopper[lammps]'")
    return found


def lmp_binary() -> str:
    """The wheel's LAMMPS executable (beside its Python module)."""
    import importlib.util

    spec = importlib.util.find_spec("lammps")
    if spec is None or not spec.origin:
        raise LammpsMissing("LAMMPS is not installed: pip install 'hopper[lammps]' (the lammps[mpi] wheel)")
    return os.path.join(os.path.dirname(spec.origin), "lmp")


class _Arrays(dict):
    """The System arrays a Simulation reads, gathered from LAMMPS when first asked for after each advance."""

    LIVE = ("x", "v", "w", "active")
    LISTS = ("nb_start", "nb_j", "wmask")

    def __init__(self, owner: "LammpsSystem", fixed: dict):
        super().__init__(fixed)
        self.owner = owner

    def __getitem__(self, key):
        if key in self.LIVE and key not in self:
            self.owner.gather()
        elif key in self.LISTS and key not in self:
            self.owner.lists()
        elif key == "tally":
            self.owner.tallies()
        return super().__getitem__(key)

    def invalidate(self) -> None:
        for key in self.LIVE + self.LISTS:
            self.pop(key, None)


class LammpsSystem(KernelState):
    """The interface of hopper.dem.system.System that Simulation uses, on a LAMMPS instance running the scene's
    deck. `template` is the hopper System of the same scene (its constant arrays: radii, masses, walls, grid)."""

    def __init__(self, lmp, scene: Scene, template: System):
        self.L = lmp
        self.scene = scene
        self.dim = template.dim
        t = template.arrays
        self.n = len(t["rad"])
        fixed = {k: t[k] for k in ("rad", "mass", "inv_mass", "inv_inertia", "walls", "pp", "pw", "sim", "g", "ins")}
        fixed["walls"] = fixed["walls"].copy()
        fixed["tag"] = np.arange(self.n, dtype=np.int64)  # the arrays are gathered in id order
        fixed["cnt"] = np.zeros(K.CNT_SIZE, np.int64)
        fixed["tally"] = np.zeros(K.TALLY_SIZE)
        self.arrays = _Arrays(self, fixed)
        self.total_mass = float(np.sum(t["mass"]))
        self.natoms = self.lmp_natoms()
        self.runs: list[tuple[str, int]] = []  # the commands issued, for the deck's record ("run", n) / ("open", 0)

    # ------------------------------------------------------------------ LAMMPS
    def lmp_natoms(self) -> int:
        return int(self.L.get_natoms())

    def advance(self, nsteps: int) -> None:
        first = not any(kind == "run" for kind, _ in self.runs)
        self.L.command(f"run {int(nsteps)}" + ("" if first else " pre no post no"))
        self.runs.append(("run", int(nsteps)))
        before = self.natoms
        self.natoms = self.lmp_natoms()
        cnt = self.arrays["cnt"]
        cnt[K.STEP] += nsteps
        cnt[K.PSTEPS] += int(round(0.5 * (before + self.natoms) * nsteps))
        cnt[K.NACTIVE] = self.natoms
        self.arrays.invalidate()

    def gather(self) -> None:
        L, n = self.L, self.n
        ids = np.frombuffer(L.gather_atoms_concat("id", 0, 1), dtype=np.intc).astype(np.int64) - 1
        a = self.arrays
        active = np.zeros(n, np.int8)
        active[ids] = 1
        out = {}
        for key, name in (("x", "x"), ("v", "v"), ("w", "omega")):
            arr = np.zeros((n, 3))
            if key == "x":
                arr[:] = K.PARK
            arr[ids] = np.frombuffer(L.gather_atoms_concat(name, 1, 3), dtype=np.float64).reshape(-1, 3)
            out[key] = arr
        for key, arr in out.items():
            dict.__setitem__(a, key, arr)
        dict.__setitem__(a, "active", active)

    def lists(self) -> None:
        """hopper's neighbour lists and wall masks of the gathered state (for the overlap check of the fill)."""
        a = self.arrays
        x, active, rad = a["x"], a["active"], a["rad"]
        skin = float(a["sim"][K.SKIN])
        nb_start, nb_j, _, _ = build_neighbours(a["g"], x, rad, active, skin)
        wmask = np.zeros(self.n, np.int64)
        K._wall_masks(x, rad, active, a["walls"], skin, wmask)
        for key, arr in (("nb_start", nb_start), ("nb_j", nb_j), ("wmask", wmask)):
            dict.__setitem__(a, key, arr)

    def tallies(self) -> None:
        """hopper's tallies: the mass that crossed the outlet is all the mass that is no longer above it (nothing
        starts below it, nothing is put back); removed = deleted or lost atoms."""
        tally = dict.__getitem__(self.arrays, "tally")
        inside = float(self.L.extract_variable("inside"))
        tally[K.CROSSED_MASS] = self.total_mass - inside
        tally[K.CROSSED_COUNT] = 0.0  # not measured by this engine (Simulation does not read it)
        tally[K.REMOVED_COUNT] = float(self.n - self.natoms)
        mass = float(self.L.extract_variable("allmass"))
        tally[K.REMOVED_MASS] = self.total_mass - mass

    # ------------------------------------------------------------------ what Simulation calls
    def set_wall_enabled(self, index: int, enabled: bool) -> None:
        if enabled or not self.scene.walls()[index].removable:
            raise HopperError("--engine lammps can only remove the plug")
        self.L.command("unfix plug")
        self.L.command(f"fix remove all evaporate {self.scene.run['chunk_steps']} 1000000000 below {EVAPORATE_SEED}")
        self.arrays["walls"][index, 1] = 0.0
        self.runs.append(("open", 0))

    @property
    def n_active(self) -> int:
        return self.natoms

    def deck_record(self) -> str:
        """The runs issued, as deck commands (equal consecutive runs folded into loops)."""
        lines, k = [], 0
        runs = self.runs
        first = True
        while k < len(runs):
            kind, n = runs[k]
            if kind == "open":
                lines += ["unfix           plug",
                          f"fix             remove all evaporate {self.scene.run['chunk_steps']} 1000000000 below "
                          f"{EVAPORATE_SEED}"]
                k += 1
                continue
            if first:
                lines.append(f"run             {n}")
                first = False
                k += 1
                continue
            j = k
            while j < len(runs) and runs[j] == (kind, n):
                j += 1
            label = f"r{k}"
            lines += [f"variable        {label} loop {j - k}", f"label           {label}",
                      f"run             {n} pre no post no", f"next            {label}", f"jump            SELF {label}"]
            k = j
        return "\n".join(lines) + "\n"


def _series_commands(deck: str, chunk: int) -> str:
    return "\n".join([
        "variable        stp equal step",
        "variable        nat equal atoms",
        "variable        allmass equal mass(all)",
        f'fix             series all print {chunk} "${{stp}} ${{inside}} ${{nat}}" file {deck}.series screen no '
        'title "# step, mass above the outlet, atoms"',
    ]) + "\n"


def prepare(scene: Scene, deck: str) -> None:
    """Write the deck's setup part and its data file (hopper's fill) beside it (both atomically)."""
    lammps_deck.check_translatable(scene)
    system = scene.build(refresh=False)
    lo, hi = lammps_deck.box(scene)
    a = system.arrays
    data = deck + lammps_deck.DATA_SUFFIX
    lammps_deck.write_data(data, scene, a["x"], a["v"], a["w"], a["rad"], a["mass"], lo, hi)
    text = lammps_deck.deck_text(scene, os.path.basename(data)) + _series_commands(os.path.basename(deck),
                                                                                    scene.run["chunk_steps"])
    files.write_text(deck, text, "LAMMPS deck")


def usable_cores() -> int:
    """The cores this process may run on (os.sched_getaffinity; os.cpu_count where the system has no affinity)."""
    try:
        return len(os.sched_getaffinity(0))
    except (AttributeError, OSError):
        return os.cpu_count() or 1


def check_ranks(scene: Scene, ranks: int, oversubscribe: bool = False) -> None:
    """Refuse more MPI ranks than usable_cores() unless `oversubscribe` (ranks that share a core run slower than one
    rank alone: --np 4 on 2 cores was reported 30 times slower than --np 1), and ranks whose memory, each RANK_MEMORY plus
    the whole scene's arrays (every rank gathers the whole state: hopper.dem.budget.memory_estimate), exceeds the machine's
    share (hopper.dem.budget.check_fits_memory)."""
    if not isinstance(ranks, int) or ranks < 1:
        raise InvalidInput(f"--np must be a positive whole number of MPI ranks, got {ranks!r}")
    cores = usable_cores()
    if ranks > cores and not oversubscribe:
        raise InvalidInput(f"--np {ranks}: more MPI ranks than the {cores} cores this process may use; ranks that "
                           "share a core run slower than one rank alone (give --oversubscribe to run them anyway)")
    per_rank = RANK_MEMORY + sum(memory_estimate(scene).values())
    check_fits_memory(ranks * per_rank, f"--np {ranks}: {ranks} MPI ranks of about {per_rank / 2**20:.0f} MiB each")


def run_scene(scene: Scene, deck: str, ranks: int = 1, dump_dir: str | None = None,
              dump_every: int | None = None, timeout: float | None = None,
              oversubscribe: bool = False) -> tuple[dict, dict | None]:
    """Run `scene` in LAMMPS on `ranks` MPI ranks (check_ranks: at most the usable cores unless `oversubscribe`,
    and within the machine's memory). The deck (and DECK.data, DECK.log, DECK.series) is written at `deck`. Returns
    (the DemResult dict, the fields or None). LammpsMissing without the extra, LammpsRunFailed with LAMMPS's
    message if the run fails."""
    check_ranks(scene, ranks, oversubscribe)
    if not available():
        raise LammpsMissing("LAMMPS is not installed: pip install 'hopper[lammps]' (the lammps[mpi] wheel)")
    for path, what in ((deck, "deck"), (deck + lammps_deck.DATA_SUFFIX, "LAMMPS data file"),
                       (deck + ".log", "LAMMPS log")):
        files.check_output(path, None, what)
    launcher = mpiexec()
    prepare(scene, deck)
    with tempfile.TemporaryDirectory() as tmp:
        job = os.path.join(tmp, "job.json")
        result = os.path.join(tmp, "result.json")
        with open(job, "w", encoding="utf-8") as fh:
            json.dump({"scene": scene.to_dict(), "deck": os.path.abspath(deck), "result": result,
                       "dump_dir": dump_dir, "dump_every": dump_every}, fh)
        cmd = [launcher, "-n", str(ranks), sys.executable, "-m", "hopper.dem.lammps_engine", job]
        proc = subprocess.run(cmd, env=lammps_env(), capture_output=True, text=True, timeout=timeout,
                              cwd=os.path.dirname(os.path.abspath(deck)))
        if proc.returncode != 0 or not os.path.exists(result):
            raise LammpsRunFailed(f"LAMMPS failed: {_error_line(deck + '.log', proc)} (deck kept: {deck})")
        with open(result, encoding="utf-8") as fh:
            out = json.load(fh)
        fields = None
        if os.path.exists(result + ".npz"):
            with np.load(result + ".npz") as z:
                fields = {k: (z[k] if z[k].ndim else z[k].item()) for k in z.files}
    return out, fields


def _error_line(log: str, proc: subprocess.CompletedProcess) -> str:
    """LAMMPS's last ERROR line (its log, else the processes' output), or the last line of output."""
    texts = []
    if os.path.exists(log):
        with open(log, errors="replace") as fh:
            texts.append(fh.read())
    texts += [proc.stdout or "", proc.stderr or ""]
    for text in texts:
        errors = [line.strip() for line in text.splitlines() if "ERROR" in line]
        if errors:
            return errors[-1]
    tail = [line.strip() for line in (proc.stderr or proc.stdout or "").splitlines() if line.strip()]
    return tail[-1] if tail else f"exit status {proc.returncode}"


def _drive(job_path: str) -> None:
    """The driver every MPI rank runs (python -m hopper.dem.lammps_engine JOB)."""
    import lammps

    from hopper.dem.simulate import Simulation

    with open(job_path, encoding="utf-8") as fh:
        job = json.load(fh)
    scene = scene_from_dict(job["scene"])
    deck = job["deck"]
    template = System.create(positions=np.zeros((scene.count, 3)), refresh=False, **scene.system_args())
    L = lammps.lammps(cmdargs=["-log", deck + ".log", "-screen", "none"])
    scratch = None
    try:
        rank = int(L.extract_setting("world_rank"))
        L.file(deck)
        system = LammpsSystem(L, scene, template)
        sim = Simulation(scene, system)
        dump_dir = job["dump_dir"]
        if rank != 0 and dump_dir is not None:  # every rank gathers for the snapshots (collectively); one writes
            dump_dir = scratch = tempfile.mkdtemp(prefix="hopper-rank-")
        result = sim.run(dump_dir=dump_dir, dump_every=job["dump_every"])
        if rank == 0:
            data = result.to_dict()
            files.write_text(job["result"], json.dumps(data), "result")
            if result.fields is not None:
                np.savez(job["result"] + ".npz", **result.fields)
            with open(deck, "a", encoding="utf-8") as fh:
                fh.write("# the runs of this result (hopper.dem.lammps_engine)\n" + system.deck_record())
    finally:
        L.close()
        if scratch is not None:
            shutil.rmtree(scratch, ignore_errors=True)


if __name__ == "__main__":
    _drive(sys.argv[1])
