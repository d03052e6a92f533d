"""Benchmarks (`hopper bench ...`): speed against error, with the machine and the date they were measured on."""
from __future__ import annotations

import statistics
import time
from collections.abc import Callable

from hopper.provenance import machine  # noqa: F401  (the benches' label, re-exported for them)


def measured_on(result: dict) -> str:
    """The line that labels a timing table with its machine and date."""
    return f"Measured on {result['machine']}, {result['date']}."


def median_time(call: Callable[[], object], repeats: int) -> tuple[float, object]:
    """(median wall time in s over `repeats` calls, the last call's result)."""
    times, out = [], None
    for _ in range(repeats):
        start = time.perf_counter()
        out = call()
        times.append(time.perf_counter() - start)
    return statistics.median(times), out
