"""Every option that more than one command takes, defined once: one name per meaning, the default from
hopper.defaults, and the unit in square brackets at the end of the help text (README, "Conventions").

This module imports nothing heavy, so that `hopper --help` answers at once.
"""
from __future__ import annotations

from collections.abc import Callable

import click

from hopper import defaults
from hopper.flow import MODELS as DISCHARGE_MODELS
from hopper.flow.correlations import BEVERLOO_K_SPHERES
from hopper.validation import GEOMETRIES

#: the names the option vocabulary allows for units, as written in help texts
HELP_UNITS = ("[deg]", "[m]", "[s]", "[kg/m³]", "[kPa]", "[m³/s]", "[m²/s]", "[m/s]", "[-]", "[px]")



def options(*opts: Callable) -> Callable:
    """One decorator that applies click options in the order written."""
    def decorate(command):
        for opt in reversed(opts):
            command = opt(command)
        return command
    return decorate


GEOMETRY = click.option("--geometry", type=click.Choice(GEOMETRIES), default=defaults.GEOMETRY, show_default=True,
                        help="cone (axisymmetric) or wedge (plane flow)")
PHI = click.option("--phi", type=float, default=defaults.PHI, show_default=True,
                   help="effective angle of internal friction φ [deg]")
PHI_W = click.option("--phi-w", "phi_w", type=float, default=defaults.PHI_W, show_default=True,
                     help="wall friction angle φ_w, 0 ≤ φ_w < φ [deg]")
HALF_ANGLE = click.option("--half-angle", "half_angle", type=float, default=defaults.HALF_ANGLE, show_default=True,
                          help="hopper half-angle θ_w from the vertical [deg]")
OUTLET = click.option("--outlet", type=float, default=defaults.OUTLET, show_default=True,
                      help="outlet diameter (cone) or slot width (wedge) [m]")
DENSITY = click.option("--density", type=float, default=defaults.BULK_DENSITY, show_default=True,
                       help="bulk density ρ_b (default: glass beads, Mathews et al. 2013) [kg/m³]")
PARTICLE_DIAMETER = click.option("--particle-diameter", type=float, default=defaults.PARTICLE_DIAMETER,
                                 show_default=True,
                                 help="particle diameter, used by beverloo and by every model's size term D − k d "
                                      "(default: glass beads, Mathews et al. 2013) [m]")
ANNULUS_K = click.option("--annulus-k", "annulus_k", type=float, default=BEVERLOO_K_SPHERES, show_default=True,
                         help="empty-annulus coefficient k of the size term D − k d (B − k d for a slot), Beverloo's "
                              "k, used by every model when the particle diameter is known: 1.5 for spheres (Mathews "
                              "et al. 2013); give your own from a DEM fit or an experiment [-]")
BIN_WIDTH = click.option("--bin-width", "--bin-diameter", "bin_width", type=float, default=defaults.BIN_WIDTH,
                         show_default=True, help="bin diameter (cone) or plane bin width (wedge) [m]")
BIN_HEIGHT = click.option("--bin-height", type=float, default=defaults.BIN_HEIGHT, show_default=True,
                          help="height of the vertical bin section [m]")
JSON = click.option("--json", "as_json", is_flag=True, help="print the result as JSON (with its units and version)")
MODEL = click.option("--model", type=click.Choice(DISCHARGE_MODELS), default="mcjs", show_default=True,
                     help="discharge model")

MATERIAL = options(GEOMETRY, PHI, PHI_W)
"""--geometry, --phi, --phi-w: the material and the kind of hopper."""
CASE = options(GEOMETRY, PHI, PHI_W, HALF_ANGLE)
"""--geometry, --phi, --phi-w, --half-angle: one hopper of one material (the built-in glass-bead cone by default)."""


def output(default: str | None = None, what: str = "image file; the format from its extension: .png, .svg or .pdf"):
    """-o/--output FILE: the file a command's result goes to (required when there is no sensible default); side files
    have named options (design --report, dem run --checkpoint)."""
    if default is None:
        return click.option("--output", "-o", required=True, metavar="FILE", help=what)
    return click.option("--output", "-o", default=default, show_default=True, metavar="FILE", help=what)


def repeats(default: int):
    """--repeats N: timed repetitions per point; the median is reported."""
    return click.option("--repeats", type=click.IntRange(1, 1000), default=default, show_default=True,
                        help="timed repetitions per point (the median is reported)")


def rows(default: int, what: str):
    """--rows N: how many rows (heights, angles) a profile or table shows."""
    return click.option("--rows", type=click.IntRange(2, MAX_ROWS), default=default, show_default=True, help=what)


MAX_ROWS = 10_001
"""The most rows a profile may ask for (a limit on output size, far beyond what a table or chart needs)."""


def angle_range(name: str, default: str, what: str):
    """An angle option that takes a number or a range start:stop:step (stop included) [deg]."""
    return click.option(name, default=default, show_default=True, metavar="START:STOP:STEP",
                        help=f"{what}: a number or start:stop:step, stop included [deg]")
