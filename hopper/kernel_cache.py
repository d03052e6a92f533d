"""numba's on-disk cache of hopper's compiled kernels, keyed on the sources of every kernel, not only the file of the
cached function.

numba checks a cached function against the modification time and contents of the one file that defines it. hopper's
kernels call and inline kernels from other modules (the DEM step inlines the contact law of hopper/dem/contact.py,
the radial-field integrator the equations of hopper/stress/equations.py), so an edit to one of those would leave a
stale compiled copy in use. Here every cached hopper kernel carries, as its source stamp, one digest of all the
Python sources of the packages that hold kernels (hopper.kernel_sources): any edit to any of them recompiles them
all.

Importing this module installs cache locators ahead of numba's own (NUMBA_CACHE_DIR when set, the in-tree __pycache__,
the user-wide cache for read-only installs), for functions defined inside hopper only. The packages that define
kernels import it first. (A NUMBA_CACHE_LOCATOR_CLASSES setting replaces numba's list and so bypasses these.)
"""
from __future__ import annotations

from pathlib import Path

from numba.core import caching

from hopper.kernel_sources import PACKAGE, kernel_sources_digest


def _inside_hopper(py_file: str) -> bool:
    try:
        Path(py_file).resolve().relative_to(PACKAGE)
    except (ValueError, OSError):
        return False
    return True


class _KernelSourcesStamp:
    """Mixin: a locator for hopper's own functions whose source stamp is the digest of all kernel sources."""

    @classmethod
    def from_function(cls, py_func, py_file):
        if not _inside_hopper(py_file):
            return None
        return super().from_function(py_func, py_file)

    def get_source_stamp(self):
        return kernel_sources_digest()


class UserProvidedKernelLocator(_KernelSourcesStamp, caching.UserProvidedCacheLocator):
    """hopper's kernels cached in NUMBA_CACHE_DIR when the user has set it."""


class InTreeKernelLocator(_KernelSourcesStamp, caching.InTreeCacheLocator):
    """hopper's kernels cached in the package's __pycache__ (a writable install)."""


class UserWideKernelLocator(_KernelSourcesStamp, caching.UserWideCacheLocator):
    """hopper's kernels cached in the user's cache directory (a read-only install)."""


def is_cold(dispatcher) -> bool:
    """Whether the first call of the numba `dispatcher` compiles it (seconds, not milliseconds): no compiled copy in
    this process and none in its on-disk cache for the present kernel sources. False where that cannot be told (a
    function without cache=True)."""
    if dispatcher.overloads:
        return False
    try:
        index = dispatcher._cache._cache_file._load_index()  # {} when absent or stamped with other sources
    except (AttributeError, OSError):
        return False
    return not index


def install() -> None:
    """Put the locators first in numba's list (once), in numba's own order of preference."""
    classes = caching.CacheImpl._locator_classes
    for locator in (UserWideKernelLocator, InTreeKernelLocator, UserProvidedKernelLocator):
        if locator not in classes:
            classes.insert(0, locator)


install()
