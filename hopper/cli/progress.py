"""Progress of the long commands (DEM runs, calibrations, sweeps) on a terminal: one tqdm bar on stderr.

Nothing is shown when stderr is not a terminal (a pipe, a log file, a test) or with --json, so that what a script
reads there stays the one `hopper: error: ...` or `hopper: interrupted` line. The bar is removed when it closes.
"""
from __future__ import annotations

import contextlib
import sys
import time
from collections.abc import Iterator

import click

#: the bar's layout; over a bound on the steps (a DEM run's, a calibration's plan) the time left is at most tqdm's
#: estimate
BAR_FORMAT = "{desc}: {percentage:3.0f}%|{bar:20}| {elapsed}, {at_most}{remaining} left{postfix}"


#: seconds between redraws of a bar at most
REDRAW = 0.5


def shown(as_json: bool) -> bool:
    """Whether progress is shown: stderr is a terminal and the output is not --json."""
    return not as_json and sys.stderr.isatty()


def compiling_notice(kernels, what: str, as_json: bool) -> None:
    """Say, when progress is shown, that the numba kernels of `what` are being compiled if any of `kernels` (numba
    dispatchers) has no compiled copy in the cache (hopper.kernel_cache.is_cold): the first run after an install or
    an update waits for the compiler before its bar appears."""
    from hopper.kernel_cache import is_cold

    if shown(as_json) and any(is_cold(k) for k in kernels):
        click.echo(f"compiling the {what} kernels (the first run after an install or an update; cached for later "
                   "runs) ...", err=True)


class Bar:
    """A bar of `total` steps from `initial` (`bound`: total is an upper bound); update(n, particles, **fields) adds n
    steps (of `particles` particles) and shows the fields (name value, ...) and, with particles, the rate in
    particle-steps/s since the bar started."""

    def __init__(self, total: int, label: str, initial: int = 0, bound: bool = True):
        from tqdm import tqdm

        self.start = time.perf_counter()
        self.particle_steps = 0
        self._bar = tqdm(total=total, desc=label, file=sys.stderr, leave=False, dynamic_ncols=True,
                         mininterval=REDRAW, bar_format=BAR_FORMAT.replace("{at_most}", "at most " if bound else ""),
                         initial=initial)

    def update(self, n: int, particles: int | None = None, **fields: str) -> None:
        elapsed = time.perf_counter() - self.start
        text = [f"{k} {v}" for k, v in fields.items()]
        if particles is not None:
            self.particle_steps += n * particles
            if elapsed > 0:
                text.append(f"{self.particle_steps / elapsed / 1e6:.2f} M particle-steps/s")
        self._bar.set_postfix_str(", ".join(text), refresh=False)
        self._bar.update(n)

    @property
    def position(self) -> int:
        """The units done (from `initial`)."""
        return self._bar.n

    def write(self, message: str) -> None:
        """A line of text above the bar."""
        self._bar.write(message, file=sys.stderr)

    def close(self) -> None:
        self._bar.close()


@contextlib.contextmanager
def bar(total: int, label: str, as_json: bool, initial: int = 0) -> Iterator[Bar | None]:
    """A Bar (from `initial` of `total`) while the block runs when progress is shown (shown), else None."""
    if not shown(as_json):
        yield None
        return
    b = Bar(total, label, initial)
    try:
        yield b
    finally:
        b.close()


class SweepProgress:
    """A sweep's progress (hopper.crosscheck.sweep.run_sweep) when it is shown: its messages (above the bar while
    there is one) and a bar over the half-angles once the points run (the calibration's bar is
    hopper.cli.calibrate.calibrate_with_progress)."""

    def __init__(self, as_json: bool):
        self.as_json = as_json
        self.bar: Bar | None = None

    def say(self, message: str) -> None:
        if self.bar is not None:
            self.bar.write(message)
        elif shown(self.as_json):
            click.echo(message, err=True)

    def point(self, done: int, total: int) -> None:
        if not shown(self.as_json):
            return
        if self.bar is None:
            self.bar = Bar(total, "crosscheck points", initial=done, bound=False)
        else:
            self.bar.update(done - self.bar.position)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()
