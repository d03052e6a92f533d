"""The console-script entry point (hopper.cli.run), in a subprocess as the `hopper` script runs it."""
import subprocess
import sys

import pytest

SPY = "import atexit, gc; atexit.register(lambda: print('frozen', gc.get_freeze_count() > 0)); "


@pytest.mark.parametrize("args, status", [(["--help"], 0), (["stress", "--phi", "400"], 2)])
def test_the_entry_point_freezes_its_objects_before_the_interpreter_exits(args, status):
    """The process ends with the command: its objects are frozen out of the garbage collector's last passes (about
    0.2 s of `hopper design --report`), whether the command returns or exits with an error, and its output is all
    there."""
    p = subprocess.run([sys.executable, "-c", SPY + "from hopper.cli import run; run()", *args], capture_output=True,
                       text=True)
    assert p.returncode == status
    assert p.stdout.endswith("frozen True\n")
    if status == 0:
        assert "Usage: " in p.stdout
    else:
        assert p.stderr.startswith("hopper: error: ") and p.stderr.count("\n") == 1
