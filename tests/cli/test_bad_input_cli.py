"""Bad input on any command: exit status 2 and exactly one line on stderr (found by review; hopper/cli/app.py)."""
import pytest
from click.testing import CliRunner

from hopper.cli import main

BAD = [
    "table critical --phi -1", "table critical --phi-w 90", "table discharge --half-angle 90",
    "table discharge --outlet nan", "table discharge --model beverloo --outlet -0.05 --particle-diameter 0.002",
    "chart boundary -o {tmp}/x.png --phi nan", "chart discharge -o {tmp}/x.png --phi-w nan --outlet -1",
    "bench discharge --outlet nan", "discharge --outlet 0", "discharge --outlet 0.05 --density -3",
    "walls --density nan", "stress --rtol 1", "critical-angle --phi 95", "chart stress --half-angle 0 -o {tmp}/x.png",
    "kinematic --b-coefficient -1", "dem run {tmp}/missing.toml",
]


@pytest.mark.parametrize("command", BAD)
def test_bad_input_one_line_exit_2(command, tmp_path, user_error):
    user_error(CliRunner().invoke(main, command.format(tmp=tmp_path).split()))


def test_a_wedge_table_off_jenikes_chart_gives_each_cell_its_reason():
    """A wedge's critical table reads Jenike's plane-flow chart; a cell off it is null with the chart's range."""
    import json

    data = json.loads(CliRunner().invoke(main, "table critical --geometry wedge --phi 20:40:20 --phi-w 12 --json".split()).stdout)
    assert data["values"][0] == [None] and "not φ = 20°" in data["reasons"][0][0] and data["values"][1][0] > 0


# The hostile inputs of the review (issue "Trust and consistency", item 2), each once ended in a traceback, an inf or
# work that could not finish: every one is now one line on stderr and exit status 2, before any long work.
HOSTILE = [
    # huge finite numbers
    "discharge --outlet 1e308", "discharge --outlet 1e200 --model hourglass", "discharge --density 1e308",
    "kinematic --b-coefficient 1e308", "kinematic --b-coefficient 0.005 --bin-diameter 1e308 --outlet 1e307",
    "kinematic --b-coefficient 0.005 --flow-rate 1e308", "table critical --phi -1e308:1e308:1e300",
    "walls --bin-height 1e308", "walls --density 1e-300",
    # unbounded work
    "walls --rows 100000000", "kinematic --b-coefficient 0.005 --cells 100000000",
    "kinematic --b-coefficient 0.005 --cells 100000 --steps 100000",
    "table discharge --half-angle 1:50:0.005 --phi-w 0:23.99:0.0024", "table critical --phi 1:89:0.01",
    "stress --rows 100000000",
    # figure outputs: bad extension, missing directory, a directory that cannot be written
    "chart stress -o {tmp}/x.xyz", "chart stress -o {tmp}/missing/x.png", "chart stress -o /proc/x.png",
    "chart wall-stress -o {tmp}/x.txt", "chart wall-stress -o {tmp}/missing/x.png", "chart wall-stress -o /proc/x.png",
    "chart kinematic --b-coefficient 0.005 -o {tmp}/x", "chart kinematic --b-coefficient 0.005 -o /proc/k.png",
    "chart velocity -o {tmp}", "chart boundary -o {tmp}/missing/b.svg", "chart discharge -o /proc/d.pdf",
    "bench stress -o {tmp}/out.xyz", "bench stress -o /proc/out.png",
    # measured-points files: Latin-1, binary, too long, values that are unit errors
    "chart discharge -o {tmp}/d.png --points {tmp}/latin1.csv", "chart discharge -o {tmp}/d.png --points {tmp}/binary.csv",
    "chart discharge -o {tmp}/d.png --points {tmp}/long.csv", "chart discharge -o {tmp}/d.png --points {tmp}/tiny.csv",
    "bench discharge --points {tmp}/binary.csv",
]


@pytest.fixture
def hostile_files(tmp_path):
    header = "half_angle_deg,dimensionless_discharge,source\n"
    (tmp_path / "latin1.csv").write_bytes((header + "10,1.5,café\n").encode("latin-1"))
    (tmp_path / "binary.csv").write_bytes(bytes(range(256)) * 4)
    (tmp_path / "long.csv").write_text(header + "10,1.5,synthetic\n" * 10_001)
    (tmp_path / "tiny.csv").write_text(header + "10,1e-320,synthetic\n")
    return tmp_path


@pytest.mark.parametrize("command", HOSTILE)
def test_hostile_input_one_line_exit_2_and_at_once(command, hostile_files, user_error):
    import time

    start = time.perf_counter()
    user_error(CliRunner().invoke(main, command.format(tmp=hostile_files).split()))
    assert time.perf_counter() - start < 5.0, "refused only after the work"


def test_a_byte_order_mark_does_not_hide_the_header(tmp_path):
    points = tmp_path / "bom.csv"
    points.write_bytes("\ufeffhalf_angle_deg,dimensionless_discharge,source\n15,1.3,synthetic (test)\n".encode())
    result = CliRunner().invoke(main, ["chart", "discharge", "-o", str(tmp_path / "d.png"), "--points", str(points)])
    assert result.exit_code == 0 and "RMS" in result.stdout


def test_a_model_without_a_value_at_a_bench_angle_is_shown_as_such():
    """bench discharge --half-angle 60 once crashed where mcjs has no value to compare with."""
    result = CliRunner().invoke(main, ["bench", "discharge", "--half-angle", "60", "--repeats", "1",
                                       "--table-half-angle", "10", "--table-phi-w", "5"])
    assert result.exit_code == 0, result.output
    assert "(no mcjs)" in result.stdout


def test_a_full_standard_output_is_one_line_and_exit_2():
    import subprocess
    import sys

    with open("/dev/full", "w") as full:
        run = subprocess.run([sys.executable, "-c", "from hopper.cli import run; run()", "table", "critical"],
                             stdout=full, stderr=subprocess.PIPE, text=True)
    assert run.returncode == 2 and run.stderr.strip() == ("hopper: error: cannot write to standard output: No space "
                                                          "left on device")


@pytest.mark.parametrize("group", [[], ["chart"], ["dem"], ["bench"]])
def test_a_group_without_its_command_prints_its_help(group):
    """Not an error squashed into one line: the group's help, as with --help, and exit 0."""
    result = CliRunner().invoke(main, group)
    assert result.exit_code == 0, result.output
    assert result.stdout == CliRunner().invoke(main, [*group, "--help"]).stdout and "Commands:" in result.stdout
