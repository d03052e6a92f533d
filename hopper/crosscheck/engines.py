"""Which DEM engine runs each point of a sweep: `hopper crosscheck --engine hopper|lammps|auto --np N`.

* hopper (the default): the in-house engine, one core per point (the sweep runs `--jobs` points at a time);
* lammps: every point in LAMMPS (hopper.dem.lammps_engine) on N MPI ranks, from the same fill and with the same
  measurements, so a point's numbers agree with the in-house engine's within their errors (tests/dem);
* auto: LAMMPS on N ranks for a scene of more than `--lammps-above` particles, the in-house engine below.

The in-house engine is faster than LAMMPS on one core (1.3 times in discharge, docs/benchmarks.md), so LAMMPS
only pays with several ranks on one point: `auto` with N = 1 is the in-house engine everywhere, and `auto` without
the `lammps` extra installed runs the in-house engine and says so. A LAMMPS point starts from the fill again after
an interrupt (it writes no checkpoint); its deck is kept beside the point's file (points/NAME.lmp).
"""
from __future__ import annotations

from dataclasses import dataclass

from hopper.errors import InvalidInput

ENGINES = ("hopper", "lammps", "auto")

LAMMPS_ABOVE = 20000
"""Particles above which `--engine auto` runs a point in LAMMPS (a choice: the sweeps of docs/crosscheck.md hold
600–13,000 particles at 8 d, a cone at D/d = 16 about 20,000 at 15°)."""


def mpi_ranks(ranks: int) -> str:
    """'1 MPI rank', 'N MPI ranks': how a choice and a point's source count LAMMPS's ranks."""
    return f"{ranks} MPI rank{'s' if ranks > 1 else ''}"


@dataclass(frozen=True)
class EngineChoice:
    """The sweep's engine option (ENGINES), the MPI ranks of a LAMMPS point and the particle count above which
    `auto` takes LAMMPS."""

    engine: str = "hopper"
    ranks: int = 1
    lammps_above: int = LAMMPS_ABOVE

    def describe(self) -> str:
        """The choice in words (a summary's `engine`)."""
        if self.engine == "hopper":
            return "hopper"
        ranks = f"LAMMPS on {mpi_ranks(self.ranks)}"
        if self.engine == "lammps":
            return ranks
        return (f"auto: {ranks} above {self.lammps_above} particles, hopper below" if self.ranks > 1
                else "auto with one rank: hopper")

    def for_scene(self, count: int) -> tuple[str, int]:
        """(engine, ranks) for a point of `count` particles."""
        if self.engine == "lammps" or (self.engine == "auto" and self.ranks > 1 and count > self.lammps_above):
            return "lammps", self.ranks
        return "hopper", 1


def choose(engine: str = "hopper", ranks: int = 1, lammps_above: int = LAMMPS_ABOVE,
           say=lambda msg: None) -> EngineChoice:
    """The checked choice: InvalidInput for an unknown engine, ranks < 1, --np with the in-house engine or LAMMPS
    asked for but not installed (LammpsMissing); `auto` without LAMMPS is the in-house engine, said through `say`."""
    from hopper.dem.lammps import LammpsMissing, available

    if engine not in ENGINES:
        raise InvalidInput(f"--engine {engine!r}: choose one of {', '.join(ENGINES)}")
    if isinstance(ranks, bool) or not isinstance(ranks, int) or ranks < 1:
        raise InvalidInput(f"--np {ranks!r}: need a positive whole number of MPI ranks")
    if isinstance(lammps_above, bool) or not isinstance(lammps_above, int) or lammps_above < 0:
        raise InvalidInput(f"--lammps-above {lammps_above!r}: need a whole number of particles, 0 or more")
    if engine == "hopper" and ranks > 1:
        raise InvalidInput(f"--np {ranks}: the in-house engine runs a point on one core; --np is for --engine "
                           "lammps or auto")
    if engine != "hopper" and not available():
        if engine == "lammps":
            raise LammpsMissing("--engine lammps: LAMMPS is not installed: pip install 'hopper[lammps]' (the "
                                "lammps[mpi] wheel)")
        say("crosscheck: --engine auto: LAMMPS is not installed, every point runs in the in-house engine")
        return EngineChoice("hopper", 1, lammps_above)
    return EngineChoice(engine, ranks, lammps_above)
