"""What a result carries to say where it was made: the machine and the date (timings belong to a machine)."""
from __future__ import annotations

import datetime
import os
import platform


def machine() -> dict:
    """The machine and date a timing belongs to: {"machine": "...", "date": "YYYY-MM-DD"}."""
    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo", encoding="utf-8", errors="replace") as fh:
            names = [line.split(":", 1)[1].strip() for line in fh if line.startswith("model name")]
        cpu = names[0] if names else cpu
    except OSError:
        pass
    cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()
    return {"machine": f"{cpu}, {cores} cores, {platform.system()} {platform.release()}, Python "
                       f"{platform.python_version()}",
            "date": datetime.date.today().isoformat()}
