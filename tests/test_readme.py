"""The claims of the README and the docs pages are reproduced: every table of measured numbers is printed by the
command named beside it,
and the quick ones are regenerated here and compared (timings and the machine line excepted, which vary); the
Python example runs; the outputs quoted from commands are what the commands print. DEM measurements
(`<!-- measured: ... -->`) take minutes to an hour: their commands are checked to exist with the options named, and
their tables to carry the machine and the date."""
import doctest
import re
import shlex
from pathlib import Path

import pytest
from click.testing import CliRunner

from hopper.cli import main

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"
#: the README and the docs pages that quote measured tables and command outputs
PAGES = [README, *sorted((ROOT / "docs").glob("*.md"))]
TEXTS = {page.name: page.read_text(encoding="utf-8") for page in PAGES}
BLOCK = re.compile(r"<!-- (table|output|timings|measured): (hopper [^>]*?) -->\n(.*?)<!-- /\1 -->", re.S)
BLOCKS = [block for text in TEXTS.values() for block in BLOCK.findall(text)]
TIMING = re.compile(r"\b\d+(\.\d+)?(–\d+(\.\d+)?)? (ms|µs|s)\b")
#: extra arguments that change only the number of timed repetitions (the errors and values are deterministic)
FASTER = {"hopper bench stress --markdown": ["--repeats", "1", "-o", "{tmp}/bench-stress.png"],
          "hopper bench outlet --markdown": ["--repeats", "1"],
          "hopper bench discharge --markdown": ["--repeats", "1"],
          "hopper bench kinematic --markdown": ["--repeats", "1"]}


def _run(command: str, tmp_path) -> str:
    args = shlex.split(command)[1:] + [a.replace("{tmp}", str(tmp_path)) for a in FASTER.get(command, [])]
    result = CliRunner().invoke(main, args)
    assert result.exit_code == 0, (command, result.output)
    return result.stdout


def _comparable(text: str) -> list[str]:
    """The lines of a table without its timings and its 'Measured on' line (machine and date)."""
    return [TIMING.sub("<time>", line) for line in text.strip().splitlines()
            if line.strip() and not line.startswith("Measured on")]


def test_every_page_names_a_command_beside_every_measured_table():
    assert len(BLOCKS) >= 7
    for name, text in TEXTS.items():
        blocks = BLOCK.findall(text)
        for kind, command, body in blocks:
            assert command.startswith("hopper "), (name, command)
            assert "|---" in body or "```" in body, (name, command)  # a table, or the command's own printout


#: tables whose command takes over a minute even with FASTER (stress: SciPy's references and solve_bvp, 1,000 limits)
#: or a quarter of one (kinematic: FiPy's per-step solves at every refinement): the slow set (`pytest -m slow`, which .ci/run also runs)
SLOW = {"hopper bench stress --markdown", "hopper bench kinematic --markdown"}


@pytest.mark.parametrize("kind, command, body",
                         [pytest.param(*b, marks=[pytest.mark.slow] if b[1] in SLOW else [], id=b[1])
                          for b in BLOCKS if b[0] == "table"])
def test_tables_are_what_their_commands_print(kind, command, body, tmp_path):
    assert _comparable(_run(command, tmp_path)) == _comparable(body)


@pytest.mark.parametrize("kind, command, body", [b for b in BLOCKS if b[0] == "output"],
                         ids=[b[1] for b in BLOCKS if b[0] == "output"])
def test_quoted_outputs_are_what_the_commands_print(kind, command, body, tmp_path):
    printed = set(_run(command, tmp_path).splitlines())
    for line in body.strip().splitlines():
        if not line.startswith("```"):
            assert line in printed, line


@pytest.mark.parametrize("kind, command, body", [b for b in BLOCKS if b[0] == "measured"],
                         ids=[b[1] for b in BLOCKS if b[0] == "measured"])
def test_measured_tables_name_a_command_that_exists(kind, command, body):
    """The command's subcommands resolve and every option it names is in its --help; the table says where and
    when it was measured (the machine line the commands print, ending in Python's version and the date)."""
    words = shlex.split(command)[1:]
    path = [w for w in words if not w.startswith("-")][:2]
    result = CliRunner().invoke(main, path + ["--help"])
    assert result.exit_code == 0, (command, result.output)
    for option in (w for w in words if w.startswith("--")):
        assert option in result.output, (command, option)
    assert re.search(r"Python [\d.]+, \d{4}-\d{2}-\d{2}", body), command


def test_timing_tables_carry_their_machine_and_date():
    for kind, command, body in BLOCKS:
        if TIMING.search(body):
            assert re.search(r"Measured on .+, \d{4}-\d{2}-\d{2}\.", body), command


def test_the_python_example_runs():
    failures, tried = doctest.testfile(str(README), module_relative=False)
    assert tried >= 5 and failures == 0
