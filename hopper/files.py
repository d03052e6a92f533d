"""Files a command writes: checked before any work starts, written atomically (a temporary file renamed into place),
so that a bad path fails at once and an interrupted or concurrent write never leaves a half-written file."""
from __future__ import annotations

import os
import shutil
import tempfile
from collections.abc import Callable, Iterable
from pathlib import Path

from hopper.errors import InvalidInput

FIGURE_FORMATS = {".png": "png", ".svg": "svg", ".pdf": "pdf"}


def check_output(path: str | os.PathLike, formats: dict[str, str] | None = None, what: str = "output") -> str:
    """Refuse an output path that cannot be written (before the work that fills it); returns its format.

    formats maps extensions to format names (None: any extension, format ""); the directory must exist and be
    writable, and the path must not be a directory."""
    text = os.fspath(path)
    if not text.strip():
        raise InvalidInput(f"{what}: the file name is empty")
    p = Path(text)
    fmt = ""
    if formats is not None:
        fmt = formats.get(p.suffix.lower())
        if fmt is None:
            raise InvalidInput(f"{what} {text!r}: the extension must be one of {', '.join(formats)}")
    folder = p.parent if str(p.parent) else Path(".")
    if not folder.is_dir():
        raise InvalidInput(f"{what} {text!r}: the directory {str(folder)!r} does not exist")
    if p.is_dir():
        raise InvalidInput(f"{what} {text!r} is a directory")
    _probe(folder, f"{what} {text!r}")
    if p.exists() and not os.access(p, os.W_OK):
        raise InvalidInput(f"{what} {text!r}: permission denied")
    return fmt


def check_not_inputs(outputs: Iterable[str | os.PathLike], inputs: Iterable[str | os.PathLike | None],
                     what: str = "output") -> None:
    """Refuse to write any of `outputs` where it would replace one of `inputs` (None entries skipped): the same path
    once resolved (symbolic links, `..`) or the same file (os.path.samefile: a hard link). Before the work."""
    given = [os.fspath(i) for i in inputs if i is not None]
    for out in map(os.fspath, outputs):
        for source in given:
            if _same_file(out, source):
                raise InvalidInput(f"{what} {out!r} is the input {source!r}: writing it would destroy the input; "
                                   "choose another name")


def _same_file(a: str, b: str) -> bool:
    if Path(a).resolve() == Path(b).resolve():
        return True
    try:
        return os.path.samefile(a, b)
    except OSError:  # one of them does not exist (yet): not the same file
        return False


def _probe(folder: Path, what: str) -> None:
    """Create and remove a file in `folder`: the one test of writability that holds for every user and file system."""
    try:
        fd, probe = tempfile.mkstemp(prefix=".hopper-probe-", dir=folder)
    except OSError as exc:
        raise InvalidInput(f"{what}: cannot write in {str(folder)!r}: {exc.strerror or exc}") from None
    os.close(fd)
    os.unlink(probe)


def check_directory(path: str | os.PathLike, what: str = "directory") -> str:
    """Refuse a directory that cannot be created or written (it is created if its parent exists)."""
    text = os.fspath(path)
    if not text.strip():
        raise InvalidInput(f"{what}: the directory name is empty")
    p = Path(text)
    if p.exists() and not p.is_dir():
        raise InvalidInput(f"{what} {text!r} exists and is not a directory")
    parent = p if p.exists() else (p.parent if str(p.parent) else Path("."))
    if not parent.is_dir():
        raise InvalidInput(f"{what} {text!r}: the directory {str(parent)!r} does not exist")
    _probe(parent, f"{what} {text!r}")
    return text


def write_atomically(path: str | os.PathLike, write: Callable[[str], None], what: str = "output") -> None:
    """Call write(temporary_path), then rename the temporary file onto `path`; OSError becomes InvalidInput."""
    target = Path(os.fspath(path))
    folder = target.parent if str(target.parent) else Path(".")
    try:  # a missing or unwritable folder is the user's error too
        fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=folder)
    except OSError as exc:
        raise InvalidInput(f"{what} {str(target)!r}: {exc.strerror or exc}") from None
    os.close(fd)
    try:
        write(tmp)
        os.chmod(tmp, 0o666 & ~_umask())  # mkstemp makes the file private; give it the mode open() would
        os.replace(tmp, target)
    except OSError as exc:
        raise InvalidInput(f"{what} {str(target)!r}: {exc.strerror or exc}") from None
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def write_text(path: str | os.PathLike, text: str, what: str = "output") -> None:
    """Write text (UTF-8) atomically."""
    def write(tmp: str) -> None:
        with open(tmp, "w", encoding="utf-8") as fh:
            fh.write(text)

    write_atomically(path, write, what)


def write_together(contents: dict[str, bytes], what: str = "output") -> None:
    """Write several files as one unit: each into a staging directory beside the first, then all renamed into place
    (folders must exist). A failure while writing (a full disk) leaves none of them and the old ones as they were;
    OSError becomes InvalidInput."""
    paths = list(contents)
    first = Path(paths[0])
    staging = tempfile.mkdtemp(prefix=f".{first.name}.", suffix=".tmp", dir=first.parent if str(first.parent)
                               else Path("."))
    try:
        staged = []
        for i, path in enumerate(paths):
            tmp = os.path.join(staging, str(i))
            with open(tmp, "wb") as fh:
                fh.write(contents[path])
            os.chmod(tmp, 0o666 & ~_umask())
            staged.append((tmp, path))
        for tmp, path in staged:
            os.replace(tmp, path)
    except OSError as exc:
        raise InvalidInput(f"{what} {str(first)!r}: {exc.strerror or exc}") from None
    finally:
        shutil.rmtree(staging, ignore_errors=True)
