"""The digest of hopper's kernel sources: what every compiled copy of a kernel is keyed on.

Two caches hold compiled kernels: numba's on-disk cache (hopper.kernel_cache) and the radial-field kernels compiled
ahead of time (hopper.stress.kernels). A kernel calls and inlines kernels of other modules, so a copy is valid only
for the sources of all of them: both key their copies on one SHA-256 over the names and contents of the .py files of
the packages that hold kernels. This module needs neither numba nor numpy, so that a warm start can check a compiled
copy without importing them.
"""
from __future__ import annotations

import functools
import hashlib
from pathlib import Path

PACKAGE = Path(__file__).resolve().parent
KERNEL_PACKAGES = ("stress", "dem")
"""The subpackages of hopper whose modules define numba kernels."""


@functools.lru_cache(maxsize=None)
def _digest(stamps: tuple) -> bytes:
    h = hashlib.sha256()
    for path, _mtime, _size in stamps:
        h.update(str(Path(path).relative_to(PACKAGE)).encode())
        h.update(Path(path).read_bytes())
    return h.digest()


def kernel_sources_digest(packages: tuple[str, ...] = KERNEL_PACKAGES) -> bytes:
    """SHA-256 over the names and contents of every .py file of `packages` (subpackages of hopper; re-read when any
    file changes)."""
    files = sorted(p for name in packages for p in (PACKAGE / name).glob("*.py"))
    return _digest(tuple((str(p), (st := p.stat()).st_mtime_ns, st.st_size) for p in files))
