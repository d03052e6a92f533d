"""The TOML field helpers (hopper/schema.py) every scene reader uses: each refusal names the key and what it allows."""
import math

import pytest

from hopper import schema
from hopper.errors import InvalidInput
from hopper.validation import LENGTH_RANGE


@pytest.mark.parametrize("call, needle", [
    (lambda: schema.table({"t": {"a": 1, "c": 2}}, "t", {"a", "b"}), "unknown key t.c (allowed: a, b)"),
    (lambda: schema.table({"t": {"a": 1}}, "t", {"a", "b"}, required={"b"}), "missing key t.b"),
    (lambda: schema.table({}, "t", {"a"}, required={"a"}), "missing key t.a"),
    (lambda: schema.table({}, "t", {"a"}, needed=True), "missing table [t]"),
    (lambda: schema.table({"t": 3}, "t", {"a"}), "[t] must be a table"),
    (lambda: schema.tables({"u": {}}, ("t",)), "unknown table [u] (allowed: t)"),
    (lambda: schema.tables([], ("t",)), "a scene must be a table"),
    (lambda: schema.number({"k": "3"}, "t", "k"), "t.k must be a number, got '3'"),
    (lambda: schema.number({"k": True}, "t", "k"), "t.k must be a number, got True"),
    (lambda: schema.number({"k": math.inf}, "t", "k"), "t.k must be a finite number"),
    (lambda: schema.number({"k": 10**400}, "t", "k"), "is too large"),
    (lambda: schema.number({"k": 2e4}, "t", "k", bounds=LENGTH_RANGE),
     "t.k = 20000 m is outside its physical range [1e-09 m, 10000 m]"),
    (lambda: schema.number({}, "t", "k", bounds=LENGTH_RANGE, required=True),
     "missing key t.k (a number in [1e-09 m, 10000 m])"),
    (lambda: schema.number({"k": 0.0}, "t", "k", positive=True), "t.k must be positive, got 0"),
    (lambda: schema.number({"k": -1.0}, "t", "k", nonneg=True), "t.k must not be negative, got -1"),
    (lambda: schema.half_angle({"half_angle": 90.5}, "hopper"), "hopper.half_angle = 90.5° is outside its physical "
                                                               "range [0.01°, 90°), or 90 for a flat-bottomed bin"),
    (lambda: schema.integer({"n": 2.0}, "t", "n"), "t.n must be an integer ≥ 1, got 2.0"),
    (lambda: schema.integer({"n": 2**63}, "t", "n"), "t.n must be an integer ≥ 1"),
    (lambda: schema.integer({"n": True}, "t", "n", minimum=0), "t.n must be an integer ≥ 0, got True"),
    (lambda: schema.choice({"g": "slot"}, "t", "g", ("cone", "wedge")),
     "t.g must be one of 'cone', 'wedge', got 'slot'"),
    (lambda: schema.boolean({"b": 1}, "t", "b", False), "t.b must be true or false, got 1"),
    (lambda: schema.text({"s": "a\nb"}, "t", "s"), "t.s must be one line of text"),
    (lambda: schema.pairs({"p": [[1, 2]]}, "t", "p"), "t.p must be a list of at least two pairs"),
    (lambda: schema.pairs({"p": [[1, 2], [3, "x"]]}, "t", "p"), "t.p point 2 must hold two numbers"),
    (lambda: schema.pairs({"p": [[1, 2], [3, math.nan]]}, "t", "p"), "t.p point 2 must hold two numbers"),
    (lambda: schema.coords("w.a", [0.0], 2), "w.a must be a list of 2 numbers"),
], ids=lambda x: x if isinstance(x, str) else "")
def test_a_bad_field_is_refused_naming_its_key_and_what_it_allows(call, needle):
    with pytest.raises(InvalidInput) as caught:
        call()
    assert needle in str(caught.value)


def test_good_fields_are_read_and_absent_ones_take_their_default():
    t = {"x": 2, "flat": 90, "n": 3, "g": "wedge", "b": False, "s": "beads", "p": [[1, 2], [3, 4.5]]}
    assert schema.number(t, "t", "x", bounds=LENGTH_RANGE) == 2.0 and isinstance(schema.number(t, "t", "x"), float)
    assert schema.number(t, "t", "missing", 7.0) == 7.0 and schema.half_angle({"half_angle": 90}, "h") == 90.0
    assert schema.half_angle({"half_angle": 0.01}, "h") == 0.01
    assert (schema.integer(t, "t", "n"), schema.integer(t, "t", "m", 5)) == (3, 5)
    assert schema.choice(t, "t", "g", ("cone", "wedge")) == "wedge"
    assert schema.choice(t, "t", "h", ("cone", "wedge"), "cone") == "cone"
    assert (schema.boolean(t, "t", "b", True), schema.boolean(t, "t", "c", True), schema.boolean(t, "t", "c")) == (
        False, True, None)
    assert (schema.text(t, "t", "s"), schema.text(t, "t", "u"), schema.text(t, "t", "u", "none")) == (
        "beads", "", "none")
    assert schema.pairs(t, "t", "p") == ((1.0, 2.0), (3.0, 4.5)) and schema.pairs(t, "t", "q") == ()
    assert schema.coords("w.a", [1, 2.5], 2) == (1.0, 2.5)


@pytest.mark.parametrize("content, needle", [(None, "not found"), (b"\xff\xfe\x00x", "is not UTF-8 text"),
                                             (b"[a\nb = ", "is not valid TOML")])
def test_a_file_that_is_not_toml_is_refused_naming_it(tmp_path, content, needle):
    path = tmp_path / "scene.toml"
    if content is not None:
        path.write_bytes(content)
    with pytest.raises(InvalidInput, match=f"scene file '{path}'") as caught:
        schema.read_toml(str(path))
    assert needle in str(caught.value)
    if content is None:
        path.write_text("[t]\nk = 1\n")
        assert schema.read_toml(str(path)) == {"t": {"k": 1}}
