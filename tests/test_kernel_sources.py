"""The digest every compiled copy of a kernel is keyed on (hopper/kernel_sources.py) covers every kernel source."""
from hopper import kernel_sources


def test_the_digest_covers_every_kernel_source_and_changes_with_it(package_copy):
    copy = package_copy
    first = kernel_sources.kernel_sources_digest()
    for name in ("dem/contact.py", "stress/equations.py"):
        path = copy / name
        path.write_text(path.read_text() + "\n# an edit\n")
        changed = kernel_sources.kernel_sources_digest()
        assert changed != first
        first = changed
    (copy / "cli" / "app.py").write_text("# not a kernel package\n")
    assert kernel_sources.kernel_sources_digest() == first
