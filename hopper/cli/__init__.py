"""Command-line interface: `hopper` (see hopper.cli.app). Each module below adds its commands."""
import gc

from hopper.cli import app
from hopper.cli import stress, walls, discharge, tables, charts, dem, kinematic, outlet, design  # noqa: F401  (each registers its commands)
from hopper.cli import calibrate  # noqa: F401  (dem calibrate, bench calibrate; after dem)
from hopper.cli import crosscheck  # noqa: F401

main = app.main


def run() -> None:
    """Console-script entry point.

    When the command ends (returning, or exiting with its status), its objects are frozen out of the cyclic garbage
    collector (gc.freeze), since the process is about to end: the interpreter's collections at exit would otherwise
    traverse them all once more: 0.36 s of `hopper design --report` (90,000 objects, most of them matplotlib's;
    2.25 s → 1.89 s, medians of six alternating runs with and without, 2026-12-21), 0.04–0.08 s of `hopper --help`.
    Everything is still released, and files are closed by the command that writes them."""
    try:
        main()
    finally:
        gc.freeze()
