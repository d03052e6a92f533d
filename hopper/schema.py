"""The fields of the package's TOML files, read and checked one at a time for every reader (the design scenes of
hopper.scene, the DEM scenes of hopper.dem.scene_schema): the file itself, a table with its allowed and required
keys, and the values in it — a number inside its range (hopper.validation.Range, the API's own bounds), an
integer, a choice, a boolean, a line of text, a list of pairs, a point. Every refusal is InvalidInput naming the
key as `table.key` and what it allows.
"""
from __future__ import annotations

import math
import tomllib
from collections.abc import Collection

from hopper import validation
from hopper.errors import InvalidInput
from hopper.validation import Range

MAX_INT = 2**63 - 1
"""The largest integer a TOML file may hold (TOML's own limit, a signed 64-bit integer)."""


def read_toml(path: str, what: str = "scene file") -> dict:
    """The TOML file at `path` (UTF-8 text) as a dict; InvalidInput naming `what` and the path if it is missing,
    unreadable, not UTF-8 or not valid TOML."""
    try:
        with open(path, "rb") as fh:
            return tomllib.load(fh)
    except FileNotFoundError:
        raise InvalidInput(f"{what} {path!r} not found") from None
    except UnicodeDecodeError as exc:
        raise InvalidInput(f"{what} {path!r} is not UTF-8 text (byte {exc.start}): save it as UTF-8 TOML") from None
    except OSError as exc:
        raise InvalidInput(f"{what} {path!r} cannot be read: {exc.strerror or exc}") from None
    except tomllib.TOMLDecodeError as exc:
        raise InvalidInput(f"{what} {path!r} is not valid TOML: {exc}") from None


def tables(data: dict, allowed: Collection[str]) -> None:
    """Refuse a document that is not a table or has a table not in `allowed`, naming the first unknown one."""
    if not isinstance(data, dict):
        raise InvalidInput("a scene must be a table")
    unknown = set(data) - set(allowed)
    if unknown:
        raise InvalidInput(f"unknown table [{sorted(unknown)[0]}] (allowed: {', '.join(sorted(allowed))})")


def table(data: dict, name: str, keys: Collection[str], required: Collection[str] = (), *,
          needed: bool = False) -> dict:
    """The table [name] of `data` (an absent one is empty, unless `needed`), refused if it is not a table, has a key
    not in `keys` or lacks one of `required`."""
    if needed and name not in data:
        raise InvalidInput(f"missing table [{name}]")
    t = data.get(name, {})
    if not isinstance(t, dict):
        raise InvalidInput(f"[{name}] must be a table")
    unknown = set(t) - set(keys)
    if unknown:
        raise InvalidInput(f"unknown key {name}.{sorted(unknown)[0]} (allowed: {', '.join(sorted(keys))})")
    missing = set(required) - set(t)
    if missing:
        raise InvalidInput(f"missing key {name}.{sorted(missing)[0]}")
    return t


def finite(name: str, value) -> float:
    """A finite TOML number (int or float; not a string or a boolean) as float, or InvalidInput naming it."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise InvalidInput(f"{name} must be a number, got {value!r}")
    try:
        x = float(value)
    except OverflowError:
        raise InvalidInput(f"{name} = {value} is too large") from None
    if not math.isfinite(x):
        raise InvalidInput(f"{name} must be a finite number, got {value!r}")
    return x


def number(t: dict, name: str, key: str, default=None, *, bounds: Range | None = None, positive: bool = False,
           nonneg: bool = False, required: bool = False):
    """t[key] as a finite float — inside `bounds` (a physical range of hopper.validation), > 0 if `positive`,
    ≥ 0 if `nonneg` — or `default` if the key is absent (InvalidInput if it is `required`)."""
    where = f"{name}.{key}"
    if key not in t:
        if required:
            raise InvalidInput(f"missing key {where}" + ("" if bounds is None else f" (a number in {bounds})"))
        return default
    x = finite(where, t[key])
    if bounds is not None:
        bounds.check(where, x)
    if positive and not x > 0:
        raise InvalidInput(f"{where} must be positive, got {x:g}")
    if nonneg and x < 0:
        raise InvalidInput(f"{where} must not be negative, got {x:g}")
    return x


def half_angle(t: dict, name: str) -> float:
    """The required half-angle t["half_angle"] (deg): inside hopper.validation.HALF_ANGLE_RANGE, or exactly 90 for a
    flat-bottomed bin."""
    x = number(t, name, "half_angle", required=True)
    if x != 90.0 and x not in validation.HALF_ANGLE_RANGE:
        raise InvalidInput(f"{name}.half_angle = {x:g}° is outside its physical range {validation.HALF_ANGLE_RANGE}"
                           ", or 90 for a flat-bottomed bin")
    return x


def integer(t: dict, name: str, key: str, default=None, minimum: int = 1):
    """t[key], an integer from `minimum` to MAX_INT (not a bool), or `default` if absent."""
    if key not in t:
        return default
    v = t[key]
    if isinstance(v, bool) or not isinstance(v, int) or not minimum <= v <= MAX_INT:
        raise InvalidInput(f"{name}.{key} must be an integer ≥ {minimum}, got {v!r}")
    return v


def choice(t: dict, name: str, key: str, allowed: tuple[str, ...], default: str | None = None) -> str:
    """t[key] (or `default`), one of `allowed`."""
    v = t.get(key, default)
    if v not in allowed:
        raise InvalidInput(f"{name}.{key} must be one of {', '.join(repr(a) for a in allowed)}, got {v!r}")
    return v


def boolean(t: dict, name: str, key: str, default: bool | None = None) -> bool | None:
    """t[key] (or `default`), true or false."""
    if key not in t:
        return default
    if not isinstance(t[key], bool):
        raise InvalidInput(f"{name}.{key} must be true or false, got {t[key]!r}")
    return t[key]


def text(t: dict, name: str, key: str, default: str = "") -> str:
    """t[key] (or `default`), one line of text without control characters (hopper.validation.text)."""
    return validation.text(f"{name}.{key}", t[key]) if key in t else default


def pairs(t: dict, name: str, key: str) -> tuple[tuple[float, float], ...]:
    """t[key], a list of at least two pairs [x, y] of finite numbers (measured points), as a tuple of float pairs;
    () if absent."""
    if key not in t:
        return ()
    value = t[key]
    if (not isinstance(value, list) or len(value) < 2
            or not all(isinstance(p, list) and len(p) == 2 for p in value)):
        raise InvalidInput(f"{name}.{key} must be a list of at least two pairs [x, y], got {value!r}")
    out = []
    for k, (x, y) in enumerate(value, start=1):
        for c in (x, y):
            if isinstance(c, bool) or not isinstance(c, (int, float)) or not math.isfinite(c):
                raise InvalidInput(f"{name}.{key} point {k} must hold two numbers, got {[x, y]!r}")
        out.append((float(x), float(y)))
    return tuple(out)


def coords(name: str, value, n: int) -> tuple[float, ...]:
    """A list of n numbers (a point or a vector), or InvalidInput naming it."""
    if not isinstance(value, (list, tuple)) or len(value) != n:
        raise InvalidInput(f"{name} must be a list of {n} numbers, got {value!r}")
    return tuple(finite(f"{name}[{k}]", c) for k, c in enumerate(value))
