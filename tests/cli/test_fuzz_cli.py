"""Fuzz every quick command with hostile option values (hypothesis): the answer is a result (exit 0) or one line on
stderr with exit status 2 — never a traceback, an internal error (exit 1) or a NaN in the output."""
import contextlib

import click
from click.testing import CliRunner
from hypothesis import HealthCheck, given, settings, strategies as st

from hopper.cli import main

FLOATS = ["0", "-1", "1e308", "-1e308", "1e-320", "nan", "inf", "-inf", "abc", "", "1e5", "25", "0.05", "89.999",
          "0x10", "1,5"]
INTS = ["0", "-1", "2", "3", "1000000000000", "abc", "1.5", ""]
RANGES = ["10", "5:15:5", "-1:1:1", "1e308", "nan", "abc", "5:1:1", "1:2:0", "", "1:2:3:4", "-1e308:1e308:1e300",
          "0:1e-300:1e-310"]
PATHS = ["{tmp}/missing/x.png", "/proc/x.png", "{tmp}/x.xyz", "{tmp}/ok.png", "{tmp}/binary.csv", "", "{tmp}"]


def _commands(group=main, path=()):
    for name, command in sorted(group.commands.items()):
        if isinstance(command, click.Group):
            yield from _commands(command, (*path, name))
        elif path[:1] not in (("bench",), ("dem",)):  # minutes of work, or particles: fuzzed in their own files
            yield (*path, name), command


COMMANDS = list(_commands())
#: arguments every example starts from, so that the fuzzed options are reached
BASE = {("kinematic",): ["--b-coefficient", "0.005", "--cells", "20", "--steps", "5"],
        ("chart", "kinematic"): ["--b-coefficient", "0.005", "--cells", "20", "--steps", "5"],
        ("table",): ["critical", "--phi", "40", "--phi-w", "10"]}


def _values(option) -> list[str]:
    if isinstance(option.type, click.Choice):
        return ["nope", *option.type.choices[:1]]
    if isinstance(option.type, (click.types.IntParamType, click.IntRange)):
        return INTS
    if isinstance(option.type, click.Path) or option.name == "output":
        return PATHS
    if option.metavar == "START:STOP:STEP":
        return RANGES
    return FLOATS


@st.composite
def invocations(draw):
    path, command = draw(st.sampled_from(COMMANDS))
    options = [p for p in command.params if isinstance(p, click.Option) and not p.is_flag]
    chosen = draw(st.lists(st.sampled_from(options), min_size=1, max_size=3, unique_by=lambda o: o.name))
    args = [*path, *BASE.get(path, [])]
    for option in chosen:
        args += [option.opts[0], draw(st.sampled_from(_values(option)))]
    if path[0] == "chart" and not any(o.name == "output" for o in chosen):
        args += ["-o", "{tmp}/ok.png"]
    return args


@settings(max_examples=120, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(args=invocations())
def test_every_answer_is_a_result_or_one_line(args, tmp_path):
    (tmp_path / "binary.csv").write_bytes(bytes(range(256)))
    argv = [a.replace("{tmp}", str(tmp_path)) for a in args]
    with contextlib.chdir(tmp_path):  # an output named like a number lands here, not in the tree
        result = CliRunner().invoke(main, argv)
    assert result.exit_code in (0, 2), (argv, result.exit_code, result.stderr, result.exception)
    assert "Traceback" not in result.output and "internal error" not in result.stderr, argv
    if result.exit_code == 2:
        lines = result.stderr.strip().splitlines()
        assert len(lines) == 1 and lines[0].startswith("hopper: error:"), (argv, result.stderr)
    else:
        assert "nan" not in result.stdout.lower().split() and " inf" not in result.stdout, argv
