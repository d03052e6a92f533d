"""Start-up benchmark (`hopper bench startup`): whole-process times of the commands people run first, warm (the
compiled kernels built, the files in the page cache), each in a fresh Python process, against `python -c "import
numpy"` run alternately with it, so that the ratio holds on a shared machine whose speed drifts.

Each repetition runs the baseline and then every command once; a command's ratio is the median over repetitions of
its time over the baseline's time in the same repetition. Wall time is what a user waits; CPU time (user + system of
the finished child, from the operating system's accounting) is less disturbed by other work on the machine.
"""
from __future__ import annotations

import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time

from hopper.bench import machine

BASELINE = ["-c", "import numpy"]
#: name → (arguments of `hopper`, the whole-process wall time it should stay under in s, or None); {tmp} is a
#: scratch folder (issue 22, targets 2 and 3; `hopper --help`: issue "Trust and consistency", item 7)
COMMANDS = {
    "hopper --help": (["--help"], 0.3),
    "hopper stress": (["stress"], 0.5),
    "hopper discharge": (["discharge"], 0.5),
    "hopper critical-angle": (["critical-angle"], 0.5),
    "hopper table critical --phi 30:59:1 --phi-w 0:29:1": (["table", "critical", "--phi", "30:59:1", "--phi-w",
                                                           "0:29:1"], 1.0),
    "hopper design": (["design"], None),
    "hopper design --report design.html": (["design", "--report", "{tmp}/design.html"], 1.5),
}


def _run(args: list[str]) -> tuple[float, float]:
    """(wall, CPU) seconds of one fresh Python process with `args`."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    subprocess.run([sys.executable, *args], check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def _hopper(args: list[str], tmp: str) -> list[str]:
    return ["-c", "from hopper.cli import run; run()", *(a.replace("{tmp}", tmp) for a in args)]


def run_startup_bench(repeats: int = 7) -> dict:
    """Median wall and CPU time (s) of each command and of the baseline, and each command's median ratio to the
    baseline, over `repeats` alternating repetitions after one warm-up run of each."""
    from hopper.stress import kernels

    with tempfile.TemporaryDirectory() as tmp:
        for args, _ in COMMANDS.values():  # warm: builds the compiled kernels, fills the page cache
            _run(_hopper(args, tmp))
        baseline, times = [], {name: [] for name in COMMANDS}
        for _ in range(repeats):
            baseline.append(_run(BASELINE))
            for name, (args, _) in COMMANDS.items():
                times[name].append(_run(_hopper(args, tmp)))
    results = []
    for name, (_, target) in COMMANDS.items():
        runs = times[name]
        results.append({
            "command": name, "target_time": target,
            "median_time": statistics.median(w for w, _ in runs), "min_time": min(w for w, _ in runs),
            "max_time": max(w for w, _ in runs), "median_cpu_time": statistics.median(c for _, c in runs),
            "ratio": statistics.median(w / b for (w, _), (b, _) in zip(runs, baseline)),
            "cpu_ratio": statistics.median(c / b for (_, c), (_, b) in zip(runs, baseline)),
        })
    return {"results": results, "repeats": repeats, "baseline": "python -c \"import numpy\"",
            "baseline_median_time": statistics.median(w for w, _ in baseline),
            "baseline_median_cpu_time": statistics.median(c for _, c in baseline),
            "kernels": kernels.BACKEND, "load_average": os.getloadavg()[0], **machine()}


def format_markdown(result: dict) -> str:
    """The start-up table of docs/benchmarks.md: each command's median wall time, its ratio to the baseline in the
    same repetitions, its median CPU time and ratio, and its target."""
    from hopper.bench import measured_on

    lines = ["| command | median wall | min–max | × numpy | median CPU | × numpy (CPU) | target |",
             "|---|---|---|---|---|---|---|"]
    for r in result["results"]:
        target = f"< {r['target_time']:g} s" if r["target_time"] is not None else "—"
        lines.append(f"| `{r['command']}` | {r['median_time']:.2f} s | {r['min_time']:.2f}–{r['max_time']:.2f} s | "
                     f"{r['ratio']:.2f} | {r['median_cpu_time']:.2f} s | {r['cpu_ratio']:.2f} | {target} |")
    lines += ["", f"Baseline `{result['baseline']}`: median {result['baseline_median_time']:.2f} s wall, "
              f"{result['baseline_median_cpu_time']:.2f} s CPU, run before every repetition; medians of "
              f"{result['repeats']} warm repetitions; the radial-field kernels {result['kernels']}; load average "
              f"{result['load_average']:.1f} at the end. " + measured_on(result)]
    return "\n".join(lines)
