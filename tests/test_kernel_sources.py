"""The digest every compiled copy of a kernel is keyed on (hopper/kernel_sources.py) covers every kernel source."""
import shutil
from pathlib import Path

import hopper
from hopper import kernel_sources

PACKAGE = Path(hopper.__file__).resolve().parent


def test_the_digest_covers_every_kernel_source_and_changes_with_it(tmp_path, monkeypatch):
    copy = tmp_path / "hopper"
    shutil.copytree(PACKAGE, copy, ignore=shutil.ignore_patterns("__pycache__"))
    monkeypatch.setattr(kernel_sources, "PACKAGE", copy)
    first = kernel_sources.kernel_sources_digest()
    for name in ("dem/contact.py", "stress/equations.py"):
        path = copy / name
        path.write_text(path.read_text() + "\n# an edit\n")
        changed = kernel_sources.kernel_sources_digest()
        assert changed != first
        first = changed
    (copy / "cli" / "app.py").write_text("# not a kernel package\n")
    assert kernel_sources.kernel_sources_digest() == first
