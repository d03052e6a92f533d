"""One vocabulary across the commands (README, "Conventions"): every command's --help and JSON walked and checked.

Options: --json on every command, -o/--output for every file a command writes, --repeats (not --repeat), --rows for
row counts and --points only for a measured-points file, and every number with a unit in square brackets from the
one list of units. JSON: every key registered in hopper.units with one unit everywhere, a `units` map that agrees,
and exactly one `version`, at the top.
"""
import json
import re

import click
import pytest
from click.testing import CliRunner

from hopper.cli import main
from hopper.cli.options import HELP_UNITS


def _commands(group=main, path=()):
    for name, command in sorted(group.commands.items()):
        if isinstance(command, click.Group):
            yield from _commands(command, (*path, name))
        else:
            yield (*path, name), command


COMMANDS = list(_commands())
OLD_SPELLINGS = re.compile(r"\((m|s|deg|degrees|kPa|kg/m³|m/s)\)|\bMETRES\b|\bKG_M3\b|\bdeg,|, deg\b|\(deg\)")


def _options(command):
    return [p for p in command.params if isinstance(p, click.Option)]


def _numeric(option) -> bool:
    return isinstance(option.type, (click.types.FloatParamType, click.FloatRange)) or option.metavar == "START:STOP:STEP"


@pytest.mark.parametrize("path, command", COMMANDS, ids=[" ".join(p) for p, _ in COMMANDS])
def test_options_follow_the_vocabulary(path, command):
    names = {o for option in _options(command) for o in option.opts}
    assert "--json" in names, "every command that prints a result takes --json"
    assert "--repeat" not in names
    for option in _options(command):
        text = option.help or ""
        assert text, f"{option.opts} has no help"
        assert not OLD_SPELLINGS.search(text), f"{option.opts}: write units as [unit] at the end: {text!r}"
        if _numeric(option):
            assert any(unit in text for unit in HELP_UNITS), f"{option.opts} gives no unit in brackets: {text!r}"
        if any("output" in o for o in option.opts):
            assert set(option.opts) == {"--output", "-o"}, option.opts
        if "--points" in option.opts:
            assert isinstance(option.type, click.Path), "--points is a measured-points file; counts are --rows"
        if "--rows" in option.opts or "--repeats" in option.opts:
            assert isinstance(option.type, click.IntRange), option.opts


#: one quick invocation of each command that is fast enough for a unit test (the bench commands run minutes and the
#: DEM runs particles: their JSON is checked in their own test files)
QUICK = {
    ("stress",): ["--rows", "3"],
    ("critical-angle",): ["--phi", "40", "--phi-w", "20"],
    ("discharge",): [],
    ("discharge-evidence",): [],
    ("walls",): ["--rows", "3", "--geometry", "wedge"],
    ("kinematic",): ["--b-coefficient", "0.005", "--cells", "20", "--steps", "10", "--rows", "3"],
    ("table",): ["discharge", "--half-angle", "10:20:10", "--phi-w", "5:10:5"],
    ("chart", "stress"): [],
    ("chart", "velocity"): [],
    ("chart", "boundary"): ["--phi", "40", "--phi-w", "0:20:10"],
    ("chart", "discharge"): ["--half-angle", "10:30:10"],
    ("chart", "wall-stress"): ["--rows", "5"],
    ("chart", "kinematic"): ["--b-coefficient", "0.005", "--cells", "20", "--steps", "10"],
    ("outlet",): ["--phi", "40", "--phi-w", "20", "--flow-function", "1:0.8,2:1.1,4:1.6,8:2.5"],
    ("chart", "design"): ["--phi", "40", "--half-angle", "5:30:5", "--phi-w", "0:20:10"],
    ("chart", "flow-function"): ["--phi", "40", "--phi-w", "20", "--flowability", "3"],
    ("design",): [],
}


@pytest.mark.parametrize("path", sorted(QUICK), ids=[" ".join(p) for p in sorted(QUICK)])
def test_json_follows_the_vocabulary(path, tmp_path, json_vocabulary):
    args = [*path, *QUICK[path], "--json"]
    if path[0] == "chart":
        args += ["-o", str(tmp_path / "chart.png")]
    result = CliRunner().invoke(main, args)
    assert result.exit_code == 0, (result.output, result.exception)
    json_vocabulary(json.loads(result.stdout))


def test_every_quick_command_is_checked():
    """The list above covers every command that is not a benchmark or a DEM run (crosscheck: a DEM sweep, its JSON
    checked in tests/crosscheck/test_sweep.py)."""
    slow = {p for p, _ in COMMANDS if p[0] in ("bench", "dem", "crosscheck")}
    assert {p for p, _ in COMMANDS} - slow == set(QUICK)


def test_the_crosscheck_help_quotes_the_overlap_limit_it_defaults_to():
    """--max-overlap's help names its default, hopper.dem.scene.MAX_STATIC_OVERLAP, as a number (the CLI module does
    not import the DEM to print its help)."""
    from hopper.dem.scene import MAX_STATIC_OVERLAP

    text = CliRunner().invoke(main, ["crosscheck", "--help"]).output
    assert f"accepts, {MAX_STATIC_OVERLAP:g}:" in " ".join(text.split())


def test_markdown_and_json_together_are_refused():
    """Each prints the whole result its own way; given both, one would be dropped without a word. Every command with
    both options is a HopperCommand, which refuses the pair before any work (here the 1,000-limit bench)."""
    from hopper.cli.app import HopperCommand

    both = [path for path, command in _commands()
            if {"markdown", "as_json"} <= {p.name for p in command.params}]
    assert len(both) >= 8
    assert all(isinstance(command, HopperCommand) for path, command in _commands() if path in both)
    result = CliRunner().invoke(main, ["bench", "limits", "--markdown", "--json"])
    assert result.exit_code == 2 and "--markdown and --json: one of them at a time" in result.output
