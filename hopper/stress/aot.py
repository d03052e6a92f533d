"""The radial-field kernels compiled ahead of time: where the extension module lives, how it is built and loaded.

numba's ahead-of-time compiler (numba.pycc) compiles `integrate`, `integrate_with_velocity` (hopper.stress.dop853) and
`descent` (hopper.stress.descent), with everything they call, through the same numba pipeline as the JIT (no
fastmath) into an ordinary CPython extension module, which loads in about a millisecond without numba.

The module is named after the digest of the kernel sources of hopper.stress and numpy's version
(hopper.kernel_sources), so an edit to any kernel source builds a new one; the first use after an edit builds it, in
a child process (8–20 s; numba.pycc needs a C compiler and the Python headers), one process at a time (a lock
file), and later runs load it; a build that fails is not tried again for the same sources. It lives beside numba's
cache: under NUMBA_CACHE_DIR when set, else in this package's __pycache__ when writable, else in the user's cache
directory. This module never imports numba itself.
"""
from __future__ import annotations

import hashlib
import importlib
import importlib.machinery
import importlib.util
import os
import sys
from pathlib import Path
from types import ModuleType

import numpy as np

from hopper.kernel_sources import PACKAGE, kernel_sources_digest

#: the kernels Python calls: their module in hopper.stress and their numba signature
EXPORTS = {
    "integrate": ("dop853", "Tuple((i8, f8, f8, f8, i8, i8, f8))(f8, f8, f8, f8, f8, i8, f8, f8)"),
    "integrate_with_velocity": ("dop853", "Tuple((i8, f8, f8, f8, f8, i8, i8, f8))(f8, f8, f8, f8, f8, f8, i8, f8, f8)"),
    "descent": ("descent", "Tuple((i8, f8, f8, i8))(f8, f8, f8, f8, f8, i8, f8, f8, f8)"),
}
_PREFIX = "_radial_kernels_"
BUILD_TIMEOUT = 600  #: s


def module_name() -> str:
    """The extension module's name: a prefix and the digest of the kernel sources of hopper.stress and numpy's version
    (a module built for other sources or another numpy is never loaded)."""
    digest = hashlib.sha256(kernel_sources_digest(("stress",)) + np.__version__.encode()).hexdigest()
    return _PREFIX + digest[:20]


def cache_dir() -> Path:
    """Where the module is kept, in numba's order of preference: NUMBA_CACHE_DIR, the package's __pycache__ when it
    is writable, the user's cache directory. The first and last may be shared by installs, so each install has its
    own folder there (named after the package's path)."""
    tree = hashlib.sha256(str(PACKAGE).encode()).hexdigest()[:12]
    if os.environ.get("NUMBA_CACHE_DIR"):
        return Path(os.environ["NUMBA_CACHE_DIR"]) / "hopper" / tree
    in_tree = PACKAGE / "stress" / "__pycache__"
    try:
        in_tree.mkdir(exist_ok=True)
        if os.access(in_tree, os.W_OK):
            return in_tree
    except OSError:
        pass
    return Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "hopper" / tree


def _path(directory: Path, name: str) -> Path:
    return directory / (name + importlib.machinery.EXTENSION_SUFFIXES[0])


def build(directory: Path, name: str) -> None:
    """Compile EXPORTS with numba.pycc into the extension module `name` in `directory` (imports numba: run by
    `load_or_build` in a child process). Written under a temporary name and renamed, so that a load never sees half a
    file; older builds in `directory` are removed."""
    import tempfile

    from numba.pycc import CC

    cc = CC(name)
    for export, (module, signature) in EXPORTS.items():
        cc.export(export, signature)(getattr(importlib.import_module(f"hopper.stress.{module}"), export).py_func)
    with tempfile.TemporaryDirectory(dir=directory) as scratch:
        cc.output_dir = scratch
        cc.compile()
        os.replace(next(Path(scratch).glob(f"{name}*")), _path(directory, name))
    for old in directory.glob(_PREFIX + "*"):
        if not old.name.startswith(name):
            old.unlink(missing_ok=True)


def _build_in_child(directory: Path, name: str) -> tuple[str, bool]:
    """Build the module in a child process, its compiler output kept off this process's streams: ("", False) when
    built, else (the reason it was not, whether that is for good: a compiler that failed, not a build that timed
    out or was killed on a busy machine, which the next start tries again). The child selects the numba dispatchers
    (HOPPER_KERNELS=numba), so that nothing it imports starts another build (subprocess is imported here: a warm start
    does not need it)."""
    import subprocess

    env = {**os.environ, "HOPPER_KERNELS": "numba",
           "PYTHONPATH": os.pathsep.join([str(PACKAGE.parent), os.environ.get("PYTHONPATH", "")])}
    code = f"from pathlib import Path; from hopper.stress.aot import build; build(Path({str(directory)!r}), {name!r})"
    try:
        run = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                             timeout=BUILD_TIMEOUT)
    except (OSError, subprocess.TimeoutExpired) as exc:
        return f"the build did not finish: {exc}", False
    if run.returncode != 0:
        lines = (run.stderr or run.stdout).strip().splitlines()
        return f"the build failed: {lines[-1] if lines else f'exit status {run.returncode}'}", run.returncode > 0
    return "", False


def _load(path: Path, name: str) -> ModuleType:
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def is_built() -> bool:
    """True if the module for the present sources is built here (nothing is built or imported to find out)."""
    try:
        return _path(cache_dir(), module_name()).exists()
    except (OSError, RuntimeError):
        return False


def load_or_build() -> tuple[ModuleType | None, str]:
    """(the compiled module for the present sources, ""), building it first if there is none; or (None, why not).
    A build that failed is not tried again for the same sources: its reason is kept beside it (NAME.failed)."""
    try:
        directory, name = cache_dir(), module_name()
        path, failed = _path(directory, name), directory / (name + ".failed")
        if not path.exists():
            if failed.exists():
                return None, failed.read_text(encoding="utf-8")
            import fcntl  # POSIX only: elsewhere the ImportError selects numba's dispatchers

            directory.mkdir(parents=True, exist_ok=True)
            with open(directory / "radial_kernels.lock", "w") as lock:
                fcntl.flock(lock, fcntl.LOCK_EX)  # one build at a time; who waited finds it built, or failed
                if failed.exists():
                    return None, failed.read_text(encoding="utf-8")
                reason, for_good = ("", False) if path.exists() else _build_in_child(directory, name)
                if reason:
                    if for_good:
                        failed.write_text(reason, encoding="utf-8")
                    return None, reason
        return _load(path, name), ""
    except (OSError, ImportError, RuntimeError) as exc:  # RuntimeError: Path.home() without a home directory
        return None, f"the compiled module did not load: {exc}"
