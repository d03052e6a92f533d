"""`hopper dem run` and `hopper bench dem` from the command line: results, exit statuses, the error contract for
hostile scenes, options and checkpoints (a table and a fuzz test), Ctrl-C."""
import json
import math
import os
import signal
import subprocess
import sys
import time
from unittest import mock

import numpy as np
import pytest
from click.testing import CliRunner
from hypothesis import HealthCheck, given, settings, strategies as st

from hopper import units
from hopper.cli import main
from hopper.dem import budget, scene_schema
from hopper.dem import scene as scene_module
from hopper.dem.scene import load_scene
from hopper.dem.simulate import Simulation

EXAMPLES = os.path.join(os.path.dirname(__file__), "..", "..", "examples")

TINY = """
[scene]
dimension = 2
seed = 3
gravity = 1.0
[particles]
count = 150
diameter = 1.0
dispersity = 0.2
density = 1.2732395447351628
[contact]
stiffness = 2.0e4
restitution = 0.5
friction = 0.5
[hopper]
half_angle = 25.0
outlet = 6.0
height = 12.0
bin_height = 25.0
[fill]
solid_fraction = 0.4
ke_threshold = 1e-3
[run]
discharge_time = 20.0
"""
#: a slot hopper (3D wedge) with a periodic depth of 4 d (tests/dem/test_simulate.py's SLOT)
TINY_SLOT = """
[scene]
dimension = 3
seed = 7
gravity = 1.0
[particles]
count = 500
diameter = 1.0
dispersity = 0.1
density = 1.909859317102744
[contact]
stiffness = 2.0e4
restitution = 0.5
friction = 0.5
[hopper]
geometry = "wedge"
half_angle = 25.0
outlet = 6.0
height = 10.0
bin_height = 30.0
depth = 4.0
[fill]
ke_threshold = 1e-3
[run]
discharge_time = 40.0
"""
#: TINY may take up to 2.4e7 particle-steps (settle bound 10 free-fall times); the fuzz tests refuse anything more
FUZZ_WORK_LIMIT = 3e7


def write(path, text: str) -> str:
    path.write_text(text)
    return str(path)


def run(*args):
    return CliRunner().invoke(main, [str(a) for a in args])


@pytest.fixture
def scene_file(tmp_path):
    return write(tmp_path / "tiny.toml", TINY)


def check_keys(data, plane: bool) -> None:
    """Every key is registered in hopper.units.UNITS, and the units map gives each dimensional key its unit."""
    for key in units._keys(data):
        assert key in units.UNITS, key
    for key, unit in data["units"].items():
        assert unit in units.allowed(key) and (not plane or unit == units.PER_DEPTH.get(units.UNITS[key], unit))
    assert "version" in data and "hopper_version" not in data and "rate_units" not in data


def test_dem_run_json_dump_and_checkpoint(scene_file, tmp_path):
    dump = str(tmp_path / "out")
    ck = str(tmp_path / "ck.npz")
    r = run("dem", "run", scene_file, "--json", "--dump", dump, "--checkpoint", ck)
    assert r.exit_code == 0, r.output
    data = json.loads(r.stdout)
    check_keys(data, plane=True)
    assert data["units"]["mass_flow_rate"] == "kg/(s·m)" and data["units"]["window"] == "s"
    assert data["status"] == "measured" and data["mass_flow_rate"] > 0 and data["flow_pattern"] == "mass"
    assert data["mass_flow_rate_error"] < 0.3 * data["mass_flow_rate"] and data["window"][0] < data["window"][1]
    assert [b["k"] for b in data["beverloo"]] == [1.5, 1.0, 1.5] and all(b["applies"] for b in data["beverloo"])
    frames = sorted(f for f in os.listdir(dump) if f.endswith(".xyz"))
    assert len(frames) >= 10 and os.path.exists(os.path.join(dump, "fields.csv"))
    assert os.path.exists(ck)
    # running again from the finished checkpoint reproduces the result
    again = json.loads(run("dem", "run", scene_file, "--json", "--checkpoint", ck).stdout)
    assert again["mass_flow_rate"] == data["mass_flow_rate"]


def test_dem_run_text(scene_file):
    r = run("dem", "run", scene_file)
    assert r.exit_code == 0 and "flow pattern" in r.output and "Beverloo" in r.output and "measured" in r.output


def test_a_slot_run_gives_its_rate_per_metre_of_depth_and_resumes(tmp_path):
    """A 3D wedge: the rate (and the discharged mass) per metre of depth, in the JSON units and the text; the
    snapshots say the box is periodic along y; the finished checkpoint gives the result again."""
    path = write(tmp_path / "slot.toml", TINY_SLOT)
    dump, ck = str(tmp_path / "out"), str(tmp_path / "ck.npz")
    r = run("dem", "run", path, "--json", "--dump", dump, "--checkpoint", ck)
    assert r.exit_code == 0, r.output
    data = json.loads(r.stdout)
    check_keys(data, plane=True)
    assert data["units"]["mass_flow_rate"] == "kg/(s·m)" and data["status"] == "measured"
    sc = load_scene(path)
    total = float(np.sum(scene_module.particle_mass(3, sc.radii(), sc.density)))
    assert data["discharged_mass"] == pytest.approx(total / sc.depth, rel=0.05)  # the hopper emptied
    frame = sorted(f for f in os.listdir(dump) if f.endswith(".xyz"))[0]
    with open(os.path.join(dump, frame)) as fh:
        fh.readline()
        assert 'pbc="F T F"' in fh.readline()
    again = run("dem", "run", path, "--checkpoint", ck)
    assert again.exit_code == 0 and f"{data['mass_flow_rate']:.4g}" in again.output
    assert "kg/s per m of depth" in again.output


def test_no_rate_is_null_with_its_reason_and_exit_status_3(tmp_path):
    """A discharge cut off at 35 % of the contents, short of the window's end (60 %): no rate (not the rate of
    the part it did), the status and reason in the JSON and the text, exit status 3."""
    p = write(tmp_path / "short.toml", TINY.replace("discharge_time = 20.0", "discharge_time = 6.0"))
    r = run("dem", "run", p, "--json")
    assert r.exit_code == 3 and r.stderr == ""
    data = json.loads(r.stdout)
    check_keys(data, plane=True)
    assert data["mass_flow_rate"] is None and data["mass_flow_rate_error"] is None and data["window"] is None
    assert data["status"] == "window not reached" and "short of the steady window's end (60%)" in data["reason"]
    assert 0.2 < data["discharged_fraction"] < 0.6
    r = run("dem", "run", p)
    assert r.exit_code == 3 and "not measured (window not reached)" in r.stdout


def test_help_documents_the_exit_statuses():
    r = run("dem", "run", "--help")
    text = " ".join(r.output.split())
    assert r.exit_code == 0
    for status in ("0 the discharge rate was measured", "3 the run finished but measured no discharge rate",
                   "2 bad input", "130 interrupted"):
        assert status in text
    assert "[s]" in text  # --checkpoint-every


def test_bad_scene_is_one_line_exit_2(tmp_path, user_error):
    p = write(tmp_path / "bad.toml", TINY.replace("diameter = 1.0", "diameter = -1.0"))
    user_error(run("dem", "run", p), "particles.diameter")


# ---------------------------------------------------------------------- hostile input: a table
def _set(text: str, table: str, key: str, value: str) -> str:
    """TINY with `key = value` in [table] (replaced, or added at the top of the table)."""
    lines = text.splitlines()
    bare = [line.split("#")[0].strip() for line in lines]
    start = bare.index(f"[{table}]") if f"[{table}]" in bare else None
    if start is None:
        return text + f"\n[{table}]\n{key} = {value}\n"
    end = next((i for i in range(start + 1, len(lines)) if bare[i].startswith("[")), len(lines))
    for i in range(start + 1, end):
        if lines[i].split("=")[0].strip() == key:
            lines[i] = f"{key} = {value}"
            return "\n".join(lines) + "\n"
    lines.insert(start + 1, f"{key} = {value}")
    return "\n".join(lines) + "\n"


WEDGE = open(os.path.join(EXAMPLES, "dem-wedge.toml")).read()
WALL = '\n[[walls]]\ntype = "segment"\n'

HOSTILE_SCENES = [
    # types
    ("float dimension", _set(TINY, "scene", "dimension", "2.0"), "scene.dimension"),
    ("string half-angle", _set(TINY, "hopper", "half_angle", '"20"'), "hopper.half_angle must be a number"),
    ("boolean half-angle", _set(TINY, "hopper", "half_angle", "true"), "hopper.half_angle must be a number"),
    ("string density", _set(TINY, "particles", "density", '"1.27"'), "particles.density must be a number"),
    ("boolean stiffness", _set(TINY, "contact", "stiffness", "false"), "contact.stiffness must be a number"),
    ("nan gravity", _set(TINY, "scene", "gravity", "nan"), "scene.gravity"),
    ("inf outlet", _set(TINY, "hopper", "outlet", "inf"), "hopper.outlet"),
    ("wall point as a string", TINY + WALL + 'a = "0, 0"\nb = [1.0, 0.0]\n', "walls[0].a must be a list of 2"),
    ("wall point nested", TINY + WALL + "a = [[0.0], [0.0]]\nb = [1.0, 0.0]\n", "walls[0].a[0] must be a number"),
    ("wall point too long", TINY + WALL + "a = [0.0, 0.0, 0.0]\nb = [1.0, 0.0]\n", "walls[0].a must be a list of 2"),
    ("wall point a number", TINY + WALL + "a = 3\nb = [1.0, 0.0]\n", "walls[0].a must be a list"),
    ("wall end missing", TINY + WALL + "a = [0.0, 0.0]\n", "missing key walls[0].b"),
    ("plane normal of 2", TINY + '\n[[walls]]\ntype = "plane"\npoint = [0, 0, 0]\nnormal = [0, 1]\n',
     "walls[0].normal"),
    ("wall name a number", TINY + WALL + 'a = [-9.0, 30.0]\nb = [-8.0, 30.0]\nname = 5\n', "walls[0].name"),
    ("window beyond the contents", _set(TINY, "measure", "window", "[0.1, 5.0]"), "measure.window"),
    ("window of text", _set(TINY, "measure", "window", '["a", 0.5]'), "measure.window[0]"),
    # sizes
    ("count 1e12 (a float)", _set(TINY, "particles", "count", "1e12"), "particles.count"),
    ("count the largest integer", _set(TINY, "particles", "count", "9223372036854775807"), "particles.count"),
    ("count 1e7 in a tall bin", _set(_set(TINY, "particles", "count", "10000000"), "hopper", "bin_height", "1e7"),
     "GiB of memory"),  # the particles and the field accumulators of a bin 1e7 diameters tall
    ("field cells of 1e-9", _set(TINY, "measure", "cell", "1e-9"), "measure.cell"),
    ("huge hopper", _set(TINY, "hopper", "bin_height", "1e300"), "memory"),
    ("chunk of 1e12 steps", _set(TINY, "run", "chunk_steps", "1000000000000"), "run.chunk_steps"),
    # work
    ("stiffness 1e300", _set(TINY, "contact", "stiffness", "1e300"), "contact.stiffness"),
    ("steps per collision 1e150", _set(TINY, "run", "steps_per_collision", "1e150"), "run.steps_per_collision"),
    ("dt 1e-300", _set(TINY, "run", "dt", "1e-300"), "run.dt"),
    ("gravity 1e-300", _set(TINY, "scene", "gravity", "1e-300"), "scene.gravity"),
    ("discharge time 1e300", _set(TINY, "run", "discharge_time", "1e300"), "run.discharge_time"),
    # physics
    ("fill velocity -1e6", _set(TINY, "fill", "velocity", "-1e6"), "fill.velocity"),
    ("gravity 1e6", _set(TINY, "scene", "gravity", "1e6"), "scene.gravity"),
    ("Hertz with a linear-law stiffness", _set(_set(WEDGE, "contact", "hertz", "true"), "contact",
                                                "hertz_reference_speed", "1.0"), "contact.stiffness"),
    ("soft contacts", _set(TINY, "contact", "stiffness", "500.0"), "too soft"),
    ("negative rolling friction", _set(TINY, "contact", "rolling_friction", "-0.1"),
     "contact.rolling_friction must not be negative"),
]


@pytest.mark.parametrize("text, needle", [(t, n) for _, t, n in HOSTILE_SCENES], ids=[c for c, _, _ in HOSTILE_SCENES])
def test_hostile_scenes_are_one_line_exit_2(tmp_path, user_error, text, needle):
    user_error(run("dem", "run", write(tmp_path / "s.toml", text)), needle)


@pytest.mark.parametrize("content, needle", [
    (TINY.encode("utf-16"), "not UTF-8"),
    (bytes(range(256)) * 4, "not UTF-8"),
    (b"\x00\x01[scene]\xff", "not UTF-8"),
    (b"dimension = ", "not valid TOML"),
])
def test_scene_files_that_are_not_toml_text(tmp_path, user_error, content, needle):
    p = tmp_path / "s.toml"
    p.write_bytes(content)
    user_error(run("dem", "run", str(p)), needle)


def test_a_directory_or_unreadable_scene(tmp_path, user_error):
    user_error(run("dem", "run", str(tmp_path)), "directory")
    user_error(run("dem", "run", str(tmp_path / "missing.toml")), "not found")


@pytest.mark.parametrize("option, value, needle", [
    ("--checkpoint-every", "nan", "--checkpoint-every"),
    ("--checkpoint-every", "inf", "--checkpoint-every"),
    ("--checkpoint", "", "--checkpoint"),
    ("--checkpoint", " ", "--checkpoint"),
    ("--dump", "", "--dump"),
    ("--checkpoint", "{tmp}/missing/ck.npz", "does not exist"),
    ("--checkpoint", "{tmp}/file/ck.npz", "does not exist"),  # the "directory" is a file
    ("--dump", "{tmp}/file/out", "does not exist"),
    ("--dump", "{tmp}/file", "is a file"),
])
def test_unusable_output_is_refused_before_the_run(tmp_path, user_error, scene_file, option, value, needle):
    (tmp_path / "file").write_text("a file, not a directory")
    start = time.monotonic()
    user_error(run("dem", "run", scene_file, option, value.format(tmp=tmp_path)), needle)
    assert time.monotonic() - start < 2.0  # refused up front, not after the run


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes into read-only directories")
def test_read_only_output_directory_is_refused_before_the_run(tmp_path, user_error, scene_file):
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o555)
    try:
        user_error(run("dem", "run", scene_file, "--checkpoint", ro / "ck.npz"), "permission denied")
        user_error(run("dem", "run", scene_file, "--dump", ro), "permission denied")
    finally:
        ro.chmod(0o755)


# ---------------------------------------------------------------------- damaged checkpoints
class Checkpoint(tuple):
    def __repr__(self) -> str:
        return f"Checkpoint({self[0]!r}, {len(self[1])} arrays)"


@pytest.fixture(scope="module")
def checkpoint(tmp_path_factory):
    """(scene file, the arrays of a checkpoint taken in the middle of the discharge of TINY)."""
    d = tmp_path_factory.mktemp("ck")
    scene_path = write(d / "tiny.toml", TINY)
    sim = Simulation(load_scene(scene_path))
    ck = str(d / "ck.npz")
    sim.run(checkpoint=ck, stop_after_steps=26000)
    assert sim.phase == "discharge"
    with np.load(ck) as z:
        return Checkpoint((scene_path, {k: z[k] for k in z.files}))


def _save(path, arrays: dict) -> str:
    with open(path, "wb") as fh:
        np.savez(fh, **arrays)
    return str(path)


def _damaged(name: str, arrays: dict, tmp_path) -> str:
    """A checkpoint file damaged as `name` says."""
    a = dict(arrays)
    p = tmp_path / "ck.npz"
    good = _save(tmp_path / "good.npz", arrays)
    raw = open(good, "rb").read()
    if name == "empty file":
        p.write_bytes(b"")
    elif name == "truncated":
        p.write_bytes(raw[: len(raw) // 2])
    elif name == "corrupt bytes":
        b = bytearray(raw)
        for k in range(200, len(b), 997):
            b[k] ^= 0xFF
        p.write_bytes(bytes(b))
    elif name == "random bytes":
        p.write_bytes(np.random.default_rng(0).bytes(5000))
    elif name == "bare .npy":
        np.save(p.open("wb"), arrays["sys_x"])
    elif name == "object array":
        a["sys_x"] = np.array([{"x": 1}], dtype=object)
        return _save(p, a)
    else:
        edit = {
            "other keys": lambda: a.update(surprise=np.zeros(3)),
            "missing array": lambda: a.pop("sys_v"),
            "misshapen array": lambda: a.update(sys_x=a["sys_x"][:-1]),
            "float32 positions": lambda: a.update(sys_x=a["sys_x"].astype(np.float32)),
            "int32 counters": lambda: a.update(sys_cnt=a["sys_cnt"].astype(np.int32)),
            "NaN velocity": lambda: a.update(sys_v=np.where(np.arange(a["sys_v"].size).reshape(a["sys_v"].shape)
                                                           == 7, np.nan, a["sys_v"])),
            "another phase": lambda: a.update(meta_phase=np.array("pouring")),
            "another scene": lambda: a.update(meta_scene=np.array(str(a["meta_scene"]).replace("150", "151"))),
            "neighbour index out of range": lambda: a.update(sys_nb_j=a["sys_nb_j"] + 10**6),
            "other radii": lambda: a.update(sys_rad=a["sys_rad"] * 1.001),
            "ids repeated": lambda: a.update(sys_tag=np.where(a["sys_tag"] == 1, 0, a["sys_tag"])),
            "ids moved off their particles": lambda: a.update(sys_tag=np.roll(a["sys_tag"], 1)),
            "plug back in mid-discharge": lambda: a.update(sys_walls=np.where(
                np.arange(a["sys_walls"].size).reshape(a["sys_walls"].shape) % 8 == 1, 1.0, a["sys_walls"])),
            "active flag 7": lambda: a.update(sys_active=np.full_like(a["sys_active"], 7)),
            "history row out of range": lambda: a.update(sys_nb_slot=np.where(
                a["sys_nb_slot"] >= 0, a["sys_nb_slot"] + len(a["sys_ph"]), a["sys_nb_slot"])),
            "history row shared": lambda: a.update(sys_wslot=np.where(
                a["sys_wslot"] >= 0, a["sys_wslot"].max(), a["sys_wslot"])),
            "free history row not zero": lambda: a.update(sys_ph=a["sys_ph"] + 1e-3),
        }[name]
        edit()
        return _save(p, a)
    return str(p)


DAMAGE = ["empty file", "truncated", "corrupt bytes", "random bytes", "bare .npy", "object array", "other keys",
          "missing array", "misshapen array", "float32 positions", "int32 counters", "NaN velocity", "another phase",
          "another scene", "neighbour index out of range", "other radii", "ids repeated",
          "ids moved off their particles", "plug back in mid-discharge",
          "active flag 7", "history row out of range", "history row shared", "free history row not zero"]


@pytest.mark.parametrize("damage", DAMAGE)
def test_damaged_checkpoints_are_refused_in_one_line(tmp_path, user_error, checkpoint, damage):
    scene_path, arrays = checkpoint
    path = _damaged(damage, arrays, tmp_path)
    line = user_error(run("dem", "run", scene_path, "--checkpoint", path))
    assert "checkpoint" in line and "allow_pickle" not in line  # numpy's advice to load it unsafely is not passed on


@pytest.mark.parametrize("damage", ["history row out of range", "history row shared", "free history row not zero"])
def test_damaged_contact_histories_are_named(tmp_path, user_error, checkpoint, damage):
    """The kernels index the history pools without bounds checks: a checkpoint's pools are checked row by row."""
    scene_path, arrays = checkpoint
    assert np.count_nonzero(arrays["sys_wslot"] >= 0) >= 2  # the checkpoint holds wall contacts to damage
    line = user_error(run("dem", "run", scene_path, "--checkpoint", _damaged(damage, arrays, tmp_path)))
    assert "the contact histories are damaged" in line


def test_the_undamaged_checkpoint_resumes(tmp_path, checkpoint):
    scene_path, arrays = checkpoint
    r = run("dem", "run", scene_path, "--json", "--checkpoint", _save(tmp_path / "ck.npz", arrays))
    assert r.exit_code == 0, r.output
    assert json.loads(r.stdout)["status"] == "measured"


# ---------------------------------------------------------------------- fuzz: the error contract
def check_contract(result) -> None:
    """Either a clean run (exit 0 with a rate or 3 without, JSON on stdout, nothing on stderr) or one error line
    and exit 2; never a traceback."""
    assert "Traceback" not in result.output and not isinstance(result.exception, (SystemError, AssertionError))
    if result.exit_code in (0, 3):
        assert result.stderr == ""
        data = json.loads(result.stdout)
        assert (data["mass_flow_rate"] is None) == (result.exit_code == 3)
    else:
        assert result.exit_code == 2, (result.exit_code, result.output, result.exception)
        lines = result.stderr.strip().splitlines()
        assert len(lines) == 1 and lines[0].startswith("hopper: error:"), result.stderr


VALUES = ["0", "-1", "1", "2.0", "1e308", "-1e308", "1e-308", "nan", "inf", "-inf", "9223372036854775807",
          "-9223372036854775808", '"20"', '""', "true", "false", "[1, 2]", "[]", "[[1.0]]", "{ a = 1 }", "0.5",
          "1e12", "3"]
LINES = [k for k, line in enumerate(TINY.splitlines()) if "=" in line]


@st.composite
def scene_mutations(draw) -> bytes:
    lines = TINY.splitlines()
    kind = draw(st.sampled_from(["value", "value", "value", "delete", "add", "truncate", "bytes"]))
    if kind == "bytes":
        return draw(st.binary(max_size=300))
    if kind == "truncate":
        return TINY.encode()[: draw(st.integers(0, len(TINY)))]
    if kind == "add":
        table = draw(st.sampled_from(sorted(scene_schema._KEYS)))
        key = draw(st.sampled_from(sorted(scene_schema._KEYS[table]) + ["colour"]))
        return _set(TINY, table, key, draw(st.sampled_from(VALUES))).encode()
    k = draw(st.sampled_from(LINES))
    if kind == "delete":
        del lines[k]
    else:
        lines[k] = lines[k].split("=")[0] + "= " + draw(st.sampled_from(VALUES))
    return "\n".join(lines).encode()


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(content=scene_mutations())
def test_fuzz_scene_files_keep_the_error_contract(tmp_path, content):
    p = tmp_path / "fuzz.toml"
    p.write_bytes(content)
    with mock.patch.object(budget, "MAX_PARTICLE_STEPS", FUZZ_WORK_LIMIT):
        check_contract(run("dem", "run", str(p), "--json"))


@st.composite
def checkpoint_mutations(draw, keys):
    """(key, how) pairs: an array of the checkpoint changed in its dtype, shape or values, or left out."""
    return draw(st.sampled_from(keys)), draw(st.sampled_from(
        ["drop", "float32", "int64", "shorter", "longer", "nan", "scale", "negate", "zero", "huge", "text"]))


def _mutate(a: np.ndarray, how: str) -> np.ndarray:
    if how == "text":
        return np.array("done")
    if a.dtype.kind == "U":
        return np.zeros(3) if how in ("float32", "int64") else a
    if how == "float32":
        return a.astype(np.float32)
    if how == "int64":
        return a.astype(np.int64)
    if how == "shorter":
        return a.reshape(-1)[:-1] if a.size else np.zeros(1)
    if how == "longer":
        return np.concatenate([a.reshape(-1), a.reshape(-1)[:1]]) if a.size else np.zeros(1)
    out = a.copy()
    flat = out.reshape(-1)
    if flat.size == 0:
        return out
    if how == "nan":
        return np.where(np.arange(out.size).reshape(out.shape) == out.size // 2, np.nan, out)
    flat[flat.size // 2] = {"scale": flat[flat.size // 2] * 1.5 + 1, "negate": -flat[flat.size // 2] - 1, "zero": 0,
                            "huge": np.iinfo(out.dtype).max if out.dtype.kind in "iu" else 1e300}[how]
    return out


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(data=st.data())
def test_fuzz_checkpoints_keep_the_error_contract(tmp_path, checkpoint, data):
    """A checkpoint with one array changed is refused in one line, or (a change the checks cannot tell from a real
    state, e.g. a position moved) resumes to a clean end."""
    scene_path, arrays = checkpoint
    key, how = data.draw(checkpoint_mutations(sorted(arrays)))
    a = dict(arrays)
    if how == "drop":
        del a[key]
    else:
        a[key] = _mutate(a[key], how)
    path = _save(tmp_path / "fuzz.npz", a)
    with mock.patch.object(budget, "MAX_PARTICLE_STEPS", FUZZ_WORK_LIMIT):
        check_contract(run("dem", "run", scene_path, "--json", "--checkpoint", path))


# ---------------------------------------------------------------------- Ctrl-C
def test_ctrl_c_saves_the_checkpoint_and_ends_in_one_line(tmp_path):
    """SIGINT (twice) during a run of a re-inserting scene (it would run for minutes): exit 130, one stderr line
    saying where the checkpoint is, no traceback; the checkpoint resumes."""
    text = TINY.replace("discharge_time = 20.0", "discharge_time = 2000.0\nreinsert = true")
    scene_path = write(tmp_path / "long.toml", text)
    ck = tmp_path / "ck.npz"
    proc = subprocess.Popen([sys.executable, "-c", "from hopper.cli import run; run()", "dem", "run", scene_path,
                             "--checkpoint", str(ck), "--checkpoint-every", "1"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 60
        while not ck.exists() and proc.poll() is None and time.monotonic() < deadline:
            time.sleep(0.05)  # the first periodic checkpoint: the run is under way
        assert proc.poll() is None, proc.communicate()
        proc.send_signal(signal.SIGINT)
        time.sleep(0.05)
        proc.send_signal(signal.SIGINT)
        out, err = proc.communicate(timeout=60)
    finally:
        proc.kill()
    assert proc.returncode == 130, err
    assert err.strip().splitlines() == [f"hopper: interrupted; checkpoint saved to {ck} (run the same command to "
                                        "resume)"]
    assert "Traceback" not in err and out == ""
    sim = Simulation.resume(load_scene(scene_path), str(ck))
    assert sim.phase in ("settle", "discharge") and sim.system.step > 0


def _interrupted_after(seconds: float, *args) -> tuple[int, str, str]:
    """Run `hopper ARGS` in a subprocess, send it one SIGINT after `seconds`: (exit status, stdout, stderr)."""
    proc = subprocess.Popen([sys.executable, "-c", "from hopper.cli import run; run()", *map(str, args)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        time.sleep(seconds)
        assert proc.poll() is None, proc.communicate()
        proc.send_signal(signal.SIGINT)
        out, err = proc.communicate(timeout=120)
    finally:
        proc.kill()
    return proc.returncode, out, err


def test_numbas_system_error_over_a_keyboard_interrupt_is_an_interrupt_and_no_other_is():
    from hopper.cli.app import is_interrupt

    def chained(inner: BaseException) -> SystemError:
        try:
            try:
                raise inner
            except BaseException as exc:
                raise SystemError("CPUDispatcher(advance) returned a result with an exception set") from exc
        except SystemError as exc:
            return exc
    assert is_interrupt(KeyboardInterrupt()) and is_interrupt(chained(chained(KeyboardInterrupt())))
    assert not is_interrupt(chained(ValueError("a bug"))) and not is_interrupt(SystemError("a bug"))


@pytest.mark.parametrize("seconds", [1.5, 4.0, 9.0])
def test_ctrl_c_in_a_calibration_is_one_line_and_exit_130(tmp_path, seconds):
    """SIGINT while the shear cell runs in compiled code (it surfaced as numba's SystemError, an internal error) or
    while the command imports its modules (click printed a blank line first): exactly `hopper: interrupted`, 130."""
    scene_path = write(tmp_path / "tiny.toml", TINY)
    status, out, err = _interrupted_after(seconds, "dem", "calibrate", scene_path, "--particles", 60)
    assert (status, err.splitlines(), out) == (130, ["hopper: interrupted"], "")


@pytest.mark.parametrize("seconds", [1.5, 5.0])
def test_ctrl_c_in_a_run_without_checkpoint_is_one_line_and_exit_130(tmp_path, seconds):
    text = TINY.replace("discharge_time = 20.0", "discharge_time = 2000.0\nreinsert = true")
    scene_path = write(tmp_path / "long.toml", text)
    status, out, err = _interrupted_after(seconds, "dem", "run", scene_path, "--json")
    assert (status, err.splitlines(), out) == (130, ["hopper: interrupted"], "")


@pytest.mark.parametrize("name, args, by_link", [
    ("victim.toml", ["--engine", "lammps", "--deck", "victim.toml"], True),  # the deck onto the scene
    ("scene.lmp", ["--engine", "lammps"], False),  # the default deck, SCENE.lmp in the current directory
    ("d.lmp.log", ["--engine", "lammps", "--deck", "d.lmp"], True),  # the deck's LAMMPS log
    ("victim.toml", ["--checkpoint", "victim.toml"], True),
    ("fields.csv", ["--dump", "."], True),  # the dump's fields.csv
])
def test_no_output_replaces_the_scene(tmp_path, monkeypatch, user_error, name, args, by_link):
    """Refused before anything is written, by its name or through a hard link to it (the same file)."""
    monkeypatch.chdir(tmp_path)
    write(tmp_path / name, TINY3D)
    os.link(tmp_path / name, tmp_path / "link.toml")
    for scene in [name] + (["link.toml"] if by_link else []):
        user_error(run("dem", "run", scene, *args), "is the input")
    assert (tmp_path / name).read_text() == TINY3D and sorted(os.listdir(tmp_path)) == sorted([name, "link.toml"])


# ---------------------------------------------------------------------- hopper bench dem
def test_bench_without_lammps_is_one_clear_line(monkeypatch, user_error):
    import hopper.bench.dem as bench
    monkeypatch.setattr(bench, "available", lambda: False)
    user_error(run("bench", "dem", "--json"), "LAMMPS is not installed")


def test_bench_options_and_json_vocabulary(monkeypatch, user_error):
    """`--repeats` (not `--repeat`); the JSON keys are registered quantities, and the deck is named only by its
    place in the package. Both sides are replaced by fixed numbers (the benchmark itself is not a test)."""
    import hopper.bench.dem as bench
    side = {"settle_particle_steps_per_second": 2e7, "discharge_particle_steps_per_second": 8e6,
            "settle_cpu_particle_steps_per_second": 2.1e7, "discharge_cpu_particle_steps_per_second": 8.2e6,
            "particle_discharge_rate": 40.0, "particle_discharge_rate_error": 1.0, "reason": "second half",
            "particles_left": 1200, "wall_time": 60.0}
    monkeypatch.setattr(bench, "available", lambda: True)
    monkeypatch.setattr(bench, "run_hopper", lambda *a, **k: dict(side))
    monkeypatch.setattr(bench, "run_lammps_side", lambda *a, **k: {**side, "discharge_particle_steps_per_second": 4e6,
                                                                   "reported_particle_steps_per_second": [1e7, 4e6]})
    user_error(run("bench", "dem", "--repeat", "2"), "--repeat")
    r = run("bench", "dem", "--json", "--repeats", "2")
    assert r.exit_code == 0, r.output
    data = json.loads(r.stdout)
    check_keys(data, plane=False)
    assert data["repeats"] == 2 and len(data["runs"]) == 2 and data["discharge_ratio"] == 2.0
    assert data["deck"] == "hopper/dem/cone-hopper.lmp"
    text = r.stdout + run("bench", "dem", "--repeats", "1").stdout
    assert text.count("cone-hopper.lmp") == text.count("hopper/dem/cone-hopper.lmp") == 2
    assert "the yardstick deck shipped as hopper/dem/" in " ".join(run("bench", "dem", "--help").stdout.split())


# ---------------------------------------------------------------------- --engine lammps
TINY3D = """
[scene]
dimension = 3
seed = 3
gravity = 1.0
[particles]
count = 200
diameter = 1.0
density = 1.909859317102744
[contact]
stiffness = 2.0e4
restitution = 0.5
friction = 0.5
rolling_friction = 0.1
[hopper]
half_angle = 25.0
outlet = 5.0
height = 6.0
bin_height = 16.0
[fill]
ke_threshold = 1e-3
[run]
discharge_time = 15.0
"""


@pytest.mark.lammps
def test_engine_lammps_gives_the_same_json_and_a_deck_that_reruns(tmp_path):
    """`--engine lammps --np 2`: the same JSON keys as the in-house engine (plus the deck), a measured rate near
    hopper's (one fill, so within 25 %: the run-to-run scatter of this small scene is about 7 %), fields.csv and
    snapshots in --dump, and the deck beside them: rerun by the wheel's `lmp` on 2 ranks it repeats the run (the
    same discharge series)."""
    import shutil

    from hopper.dem.lammps import lammps_env
    from hopper.dem.lammps_engine import mpiexec
    scene_path = write(tmp_path / "tiny3d.toml", TINY3D)
    dump = tmp_path / "out"
    r = run("dem", "run", scene_path, "--engine", "lammps", "--np", "2", "--oversubscribe", "--json", "--dump", dump)
    assert r.exit_code == 0, r.output
    data = json.loads(r.stdout)
    check_keys(data, plane=False)
    mine = json.loads(run("dem", "run", scene_path, "--json").stdout)
    assert set(data) == set(mine) | {"deck"} and (data["engine"], data["ranks"]) == ("lammps", 2)
    assert (mine["engine"], mine["ranks"]) == ("hopper", 1)
    assert data["status"] == "measured" and data["mass_flow_rate"] == pytest.approx(mine["mass_flow_rate"], rel=0.25)
    deck = dump / "tiny3d.lmp"
    assert data["deck"] == str(deck) and deck.exists() and (dump / "tiny3d.lmp.data").exists()
    assert (dump / "fields.csv").exists() and len(list(dump.glob("*.xyz"))) >= 10
    series = (dump / "tiny3d.lmp.series").read_text()
    rerun = tmp_path / "rerun"
    rerun.mkdir()
    for name in ("tiny3d.lmp", "tiny3d.lmp.data"):
        shutil.copy(dump / name, rerun / name)
    lmp = os.path.join(os.path.dirname(mpiexec()), "lmp")
    proc = subprocess.run([mpiexec(), "-n", "2", lmp, "-in", "tiny3d.lmp", "-log", "none", "-screen", "none"],
                          cwd=rerun, env=lammps_env(), capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    assert (rerun / "tiny3d.lmp.series").read_text() == series


@pytest.mark.parametrize("args, needle", [
    (["--engine", "fortran"], "--engine"),
    (["--engine", "lammps", "--np", "0"], "--np"),
    (["--engine", "lammps", "--np", "1.5"], "--np"),
    (["--engine", "lammps", "--np", "two"], "--np"),
    (["--np", "2"], "--np 2: the in-house engine runs on one core"),
    (["--deck", "x.lmp"], "--deck is for --engine lammps"),
    (["--oversubscribe"], "--oversubscribe is for --engine lammps"),
    (["--engine", "lammps", "--checkpoint", "ck.npz"], "--checkpoint is for the in-house engine"),
    (["--dump-every", "10"], "--dump-every goes with --dump"),  # an option that would do nothing is refused
    (["--checkpoint-every", "5"], "--checkpoint-every goes with --checkpoint"),
])
def test_engine_options_are_checked(tmp_path, user_error, args, needle):
    user_error(run("dem", "run", write(tmp_path / "tiny3d.toml", TINY3D), *args), needle)


def test_more_ranks_than_cores_or_memory_are_refused_before_anything_is_written(tmp_path, monkeypatch, user_error):
    """--np above the usable cores needs --oversubscribe; ranks beyond the memory are refused even so; neither run
    writes its deck or starts MPI."""
    from hopper.dem import lammps_engine

    def started(*args, **kwargs):
        raise AssertionError("the run was prepared or started")

    monkeypatch.setattr(lammps_engine, "prepare", started)
    monkeypatch.setattr(lammps_engine.subprocess, "run", started)
    scene_path, deck = write(tmp_path / "tiny3d.toml", TINY3D), tmp_path / "d.lmp"
    cores = lammps_engine.usable_cores()
    user_error(run("dem", "run", scene_path, "--engine", "lammps", "--np", cores + 1, "--deck", deck),
               f"--np {cores + 1}: more MPI ranks than the {cores} cores")
    user_error(run("dem", "run", scene_path, "--engine", "lammps", "--np", 1000, "--oversubscribe", "--deck", deck),
               "GiB of memory")
    assert not deck.exists()


@pytest.mark.parametrize("table, key, value, needle", [
    ("contact", "hertz", "true\nhertz_reference_speed = 1.0", "contact.hertz = true: --engine lammps"),
    ("run", "reinsert", "true", "run.reinsert = true: --engine lammps"),
    ("particles", "dispersity", "0.1", "contact.rolling_damping_ratio = 0.5 with particles.dispersity = 0.1"),
])
def test_scenes_lammps_cannot_hold_are_refused_by_name(tmp_path, user_error, table, key, value, needle):
    user_error(run("dem", "run", write(tmp_path / "s.toml", _set(TINY3D, table, key, value)), "--engine", "lammps"),
               needle)


@pytest.mark.lammps
def test_a_failing_lammps_run_is_one_line_and_keeps_the_deck(tmp_path, monkeypatch, user_error):
    """A deck LAMMPS refuses (here one with an unknown fix style): LAMMPS's own error message in one line, exit 2,
    the deck kept where it was written."""
    from hopper.dem import lammps_deck
    deck_text = lammps_deck.deck_text
    monkeypatch.setattr(lammps_deck, "deck_text", lambda *a: deck_text(*a) + "fix broken all no_such_style\n")
    deck = tmp_path / "kept.lmp"
    line = user_error(run("dem", "run", write(tmp_path / "s.toml", TINY3D), "--engine", "lammps", "--deck", deck),
                      "LAMMPS failed: ERROR")
    assert "no_such_style" in line and f"deck kept: {deck}" in line and deck.exists()


def test_engine_lammps_without_the_extra_names_it(tmp_path, monkeypatch, user_error):
    import hopper.dem.lammps_engine as engine
    monkeypatch.setattr(engine, "available", lambda: False)
    user_error(run("dem", "run", write(tmp_path / "s.toml", TINY3D), "--engine", "lammps"),
               "pip install 'hopper[lammps]'")


def test_bench_seeds_agreement_and_markdown(monkeypatch, user_error):
    """`--seeds N`: the rates per fill seed on both sides, their means and standard errors and how many combined
    standard errors apart they are; `--markdown` the README's table; the modes one at a time. The sides are replaced
    by fixed numbers (the benchmark itself is not a test)."""
    import hopper.bench.dem as bench
    import itertools
    hop = itertools.cycle([40.0, 42.0, 41.0])
    lmp = itertools.cycle([41.0, 43.0, 42.0])
    monkeypatch.setattr(bench, "available", lambda: True)
    monkeypatch.setattr(bench, "run_hopper", lambda *a, **k: {"particle_discharge_rate": next(hop),
                                                              "particle_discharge_rate_error": 1.0})
    monkeypatch.setattr(bench, "run_lammps_side", lambda *a, **k: {"particle_discharge_rate": next(lmp),
                                                                   "particle_discharge_rate_error": 1.0})
    r = run("bench", "dem", "--seeds", "3", "--json")
    assert r.exit_code == 0, r.output
    data = json.loads(r.stdout)
    check_keys(data, plane=False)
    assert [row["seed"] for row in data["seeds"]] == [1, 2, 3]
    assert data["hopper_mean"] == 41.0 and data["hopper_standard_error"] == pytest.approx(1 / math.sqrt(3))
    assert data["lammps_mean"] == 42.0
    assert data["combined_errors_apart"] == pytest.approx(1.0 / math.hypot(1 / math.sqrt(3), 1 / math.sqrt(3)))
    table = run("bench", "dem", "--seeds", "2", "--markdown").stdout
    assert table.startswith("| seed | hopper | LAMMPS |") and "combined standard errors" in table
    user_error(run("bench", "dem", "--seeds", "3", "--memory"), "--seeds and --memory: one of them at a time")
    user_error(run("bench", "dem", "--scene", "x.toml"), "--scene goes with --seeds")
    user_error(run("bench", "dem", "--seeds", "1"), "--seeds")
    user_error(run("bench", "dem", "--seeds", "3", "--lammps-conventions"), "--lammps-conventions goes with --scene")


def test_bench_throughput_markdown_gives_medians_and_the_ratios_range(monkeypatch):
    """`hopper bench dem --repeats 3 --markdown`: the docs' table of the median throughputs, the median ratio and
    its range over the repetitions, with machine and date. The sides are replaced by fixed numbers (the benchmark
    itself is not a test): hopper 10, 20, 30 M against LAMMPS 10 M, ratios 1, 2, 3."""
    import itertools

    import hopper.bench.dem as bench
    keys = ("settle_particle_steps_per_second", "discharge_particle_steps_per_second",
            "settle_cpu_particle_steps_per_second", "discharge_cpu_particle_steps_per_second")
    rate = {"particle_discharge_rate": 40.0, "particle_discharge_rate_error": 1.0, "reason": "fixed"}
    hop = itertools.cycle([10e6, 20e6, 30e6])
    monkeypatch.setattr(bench, "available", lambda: True)
    monkeypatch.setattr(bench, "run_hopper", lambda *a, **k: {**dict.fromkeys(keys, next(hop)), **rate})
    monkeypatch.setattr(bench, "run_lammps_side", lambda *a, **k: {**dict.fromkeys(keys, 10e6), **rate})
    table = run("bench", "dem", "--repeats", "3", "--markdown").stdout
    assert "| discharging | 20.00 M | 10.00 M | 2.00 (range 1.00–3.00) |" in table
    assert "medians of 3 runs" in table and "Measured on " in table


def test_lammps_conventions_reach_pairs_walls_and_the_integrator():
    """`--lammps-conventions`: every key of LAMMPS_CONVENTIONS on the pair law and on the wall law (which takes
    what [wall_contact] does not set from [contact]), the half-step dashpot velocity, the scene otherwise unchanged."""
    from hopper.bench.dem import with_lammps_conventions
    from hopper.dem.contact import LAMMPS_CONVENTIONS
    from hopper.dem.scene import scene_from_dict
    from hopper.scene import load_dem_scene
    base = load_dem_scene(os.path.join(EXAMPLES, "dem-cone.toml"))
    sc = scene_from_dict(with_lammps_conventions(base.to_dict()))
    for law in (sc.particle_law, sc.wall_law):
        assert all(getattr(law, k) == v for k, v in LAMMPS_CONVENTIONS.items())
    assert sc.run["dashpot_velocity"] == "half_step" and base.run["dashpot_velocity"] != "half_step"
    assert (sc.wall_law.friction, sc.particle_law.stiffness, sc.count) == (
        base.wall_law.friction, base.particle_law.stiffness, base.count)


def test_bench_repose_table(monkeypatch):
    """`--repose --markdown`: one row per μ_r, the mean angle over three fills with its standard error (seed to
    seed), labelled DEM. The piles are replaced by fixed angles (the benchmark itself is not a test)."""
    import hopper.dem.repose as repose
    angles = {1: 20.0, 2: 22.0, 3: 24.0}
    monkeypatch.setattr(repose, "angle_of_repose", lambda d: {"angle": angles[d["scene"]["seed"]]
                                                              + 10 * d["contact"]["rolling_friction"],
                                                              "wall_time": 1.0})
    r = run("bench", "dem", "--repose", "--markdown")
    assert r.exit_code == 0, r.output
    lines = r.stdout.splitlines()
    assert lines[0] == "| μ_r | 800 discs |" and "| 0 | 22.0° ± 1.2 |" in lines and "| 0.4 | 26.0° ± 1.2 |" in lines
    assert "DEM" in r.stdout
