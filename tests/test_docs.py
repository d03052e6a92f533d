"""The docs site (docs/, Sphinx with MyST; built with warnings as errors by .ci/run): its API reference names every
module of the package, so a new module cannot be left out of it, and every test the docs cite by name exists."""
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_the_api_reference_names_every_module():
    listed = set(re.findall(r"^\.\. automodule:: (\S+)$", "\n".join(
        p.read_text(encoding="utf-8") for p in (ROOT / "docs" / "api").glob("*.md")), re.M))
    modules = {".".join(p.relative_to(ROOT).with_suffix("").parts).removesuffix(".__init__")
               for p in (ROOT / "hopper").rglob("*.py")}
    assert modules - listed == set(), "add these to a page of docs/api/"
    assert listed - modules == set(), "these are no longer modules"


def test_every_test_the_docs_and_docstrings_cite_exists():
    """A `tests/….py::name` in the README, the docs or a docstring names a test function or class of that file."""
    texts = [ROOT / "README.md", *(ROOT / "docs").rglob("*.md"), *(ROOT / "hopper").rglob("*.py")]
    cited = {m for p in texts if "_build" not in p.parts
             for m in re.findall(r"(tests/[\w/]+\.py)::(\w+)", p.read_text(encoding="utf-8"))}
    assert cited, "the pattern no longer finds the citations"
    missing = sorted(f"{f}::{name}" for f, name in cited
                     if not (ROOT / f).is_file()
                     or not re.search(rf"^\s*(?:def|class) {name}\b", (ROOT / f).read_text(encoding="utf-8"), re.M))
    assert missing == []
