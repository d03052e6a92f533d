"""The module compiled ahead of time (hopper/stress/aot.py) is keyed on the sources it is compiled from: an edit to
any of them names a new module, so stale compiled physics is never loaded; it lives where numba's cache would."""
from pathlib import Path

import hopper
from hopper.stress import aot

PACKAGE = Path(hopper.__file__).resolve().parent


def test_an_edit_to_a_stress_source_names_a_new_module_and_a_dem_edit_does_not(package_copy):
    copy = package_copy
    first = aot.module_name()
    assert first.startswith("_radial_kernels_") and first.isidentifier()
    for name in ("stress/equations.py", "stress/dop853.py", "stress/descent.py"):
        path = copy / name
        path.write_text(path.read_text() + "\n# an edit\n")
        assert aot.module_name() != first, name
        first = aot.module_name()
    (copy / "dem" / "contact.py").write_text("# not compiled into this module\n")
    assert aot.module_name() == first


def test_the_module_lives_under_numba_cache_dir_when_it_is_set_else_in_the_tree(tmp_path, monkeypatch):
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path))
    assert aot.cache_dir().parent == tmp_path / "hopper"
    monkeypatch.delenv("NUMBA_CACHE_DIR")
    assert aot.cache_dir() == PACKAGE / "stress" / "__pycache__"  # a source tree is writable


def _builds(tmp_path, monkeypatch, reason: str, for_good: bool) -> list:
    """Builds in `tmp_path` that always end with `reason` (for good or not); returns the calls made."""
    calls = []

    def build(directory, name):
        calls.append(name)
        return reason, for_good

    monkeypatch.setattr(aot, "cache_dir", lambda: tmp_path)
    monkeypatch.setattr(aot, "_build_in_child", build)
    return calls


def test_a_failed_build_is_reported_and_not_tried_again_for_the_same_sources(tmp_path, monkeypatch):
    calls = _builds(tmp_path, monkeypatch, "the build failed: no C compiler", True)
    assert aot.load_or_build() == (None, "the build failed: no C compiler")
    assert aot.load_or_build() == (None, "the build failed: no C compiler")
    assert calls == [aot.module_name()]


def test_a_build_cut_short_is_tried_again(tmp_path, monkeypatch):
    """Found in review: a build that timed out or was killed (a busy machine) is not a failure for good."""
    calls = _builds(tmp_path, monkeypatch, "the build did not finish: timed out", False)
    aot.load_or_build()
    aot.load_or_build()
    assert len(calls) == 2 and not list(tmp_path.glob("*.failed"))


def test_no_home_directory_falls_back_to_numba(monkeypatch):
    """Found in review: a read-only package without a home directory (Path.home() raises) must not crash imports."""
    def no_home():
        raise RuntimeError("Could not determine home directory.")

    monkeypatch.setattr(aot, "cache_dir", no_home)
    module, reason = aot.load_or_build()
    assert module is None and "home directory" in reason
