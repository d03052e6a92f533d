"""Input checks done once at the edge: finite numbers inside their physical ranges, text on one line.

Each physical range is defined here once (LENGTH_RANGE, DENSITY_RANGE, ...), as a Range, and the API's checks and
the scene readers (hopper.schema, for hopper.scene and hopper.dem.scene_schema) both take it from here: a value is
accepted or refused alike whether it comes from a Python call, the command line or a scene file.
"""
import math
import numbers
import unicodedata
from dataclasses import dataclass

from hopper.errors import InvalidInput, RougherWall

GEOMETRIES = ("cone", "wedge")


def finite(name: str, value: float) -> float:
    """Return value as float, or raise InvalidInput if it is not a finite number."""
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise InvalidInput(f"{name} must be a number, got {value!r}") from None
    if not math.isfinite(x):
        raise InvalidInput(f"{name} must be a finite number, got {value!r}")
    return x


@dataclass(frozen=True)
class Range:
    """The physical range of a quantity: lo to hi in `unit` (written after the number: " m", "°"), each end
    included (closed) or not; str() writes it in interval notation, "[1e-09 m, 10000 m]" or "(0°, 90°)"."""

    lo: float
    hi: float
    unit: str = ""
    closed: tuple[bool, bool] = (True, True)

    def __contains__(self, x: float) -> bool:
        above = self.lo <= x if self.closed[0] else self.lo < x
        below = x <= self.hi if self.closed[1] else x < self.hi
        return above and below

    def __str__(self) -> str:
        left, right = "[" if self.closed[0] else "(", "]" if self.closed[1] else ")"
        return f"{left}{self.lo:g}{self.unit}, {self.hi:g}{self.unit}{right}"

    def check(self, name: str, value: float) -> float:
        """value as a float inside the range, or InvalidInput naming `name` and the range."""
        x = finite(name, value)
        if x not in self:
            raise InvalidInput(f"{name} = {x:g}{self.unit} is outside its physical range {self}")
        return x


def in_open_range(name: str, value: float, lo: float, hi: float, unit: str = "") -> float:
    """Return value if lo < value < hi, else raise InvalidInput naming the input and range."""
    x = finite(name, value)
    if not lo < x < hi:
        raise InvalidInput(f"{name} = {x:g}{unit} is outside its range ({lo:g}{unit}, {hi:g}{unit})")
    return x


def positive(name: str, value: float, unit: str = "") -> float:
    """Return value if it is a finite number > 0, else raise InvalidInput."""
    x = finite(name, value)
    if not x > 0:
        raise InvalidInput(f"{name} must be positive, got {x:g}{unit}")
    return x


HALF_ANGLE_MIN = 0.01
"""The narrowest hopper (deg): a 0.01° half-angle is a vertical tube for every model, and below it the radial-field
equations lose their floating-point resolution."""
HALF_ANGLE_RANGE = Range(HALF_ANGLE_MIN, 90.0, "°", (True, False))
"""A hopper's half-angle θ_w from the vertical (deg); a scene's 90 (a flat-bottomed bin) is read apart
(hopper.schema.half_angle)."""
FRICTION_ANGLE_RANGE = Range(0.0, 90.0, "°", (False, False))
"""The effective angle of internal friction φ (deg)."""
WALL_FRICTION_RANGE = Range(0.0, 90.0, "°", (True, False))
"""The wall friction angle φ_w (deg): 0 for a frictionless wall; below φ as well (friction_pair)."""
FLOWABILITY_RANGE = Range(1.0, math.inf, "", (False, False))
"""A constant flowability ff_c = σ1/σc (dimensionless): above 1, since σc < σ1 for any bulk solid; no upper bound
(ff_c → ∞ is a cohesionless solid)."""


def half_angle(value: float, name: str = "half_angle") -> float:
    """A hopper half-angle θ_w from the vertical in HALF_ANGLE_RANGE, 0.01° ≤ θ_w < 90° (degrees), or InvalidInput
    naming it."""
    return HALF_ANGLE_RANGE.check(name, value)


def geometry(value: str) -> str:
    """Return 'cone' or 'wedge', or raise InvalidInput."""
    if value not in GEOMETRIES:
        raise InvalidInput(f"geometry must be one of {', '.join(GEOMETRIES)}, got {value!r}")
    return value


def wall_friction(value: float) -> float:
    """A wall friction angle φ_w in WALL_FRICTION_RANGE, [0°, 90°) (degrees), or InvalidInput."""
    return WALL_FRICTION_RANGE.check("phi_w", value)


def friction_pair(phi: float, phi_w: float) -> tuple[float, float]:
    """Check the effective angle of internal friction phi and the wall friction angle phi_w (degrees).

    0 < phi < 90 and 0 <= phi_w < phi: a wall at least as rough as the material shears inside the
    material, not on the wall, and the Jenike wall condition (docs/reference.md §2.3) needs sin phi_w < sin phi.
    """
    phi = FRICTION_ANGLE_RANGE.check("phi", phi)
    phi_w = finite("phi_w", phi_w)
    if phi_w < 0.0:
        raise InvalidInput(f"phi_w = {phi_w:g}° must not be negative")
    if phi_w >= phi:
        raise RougherWall(f"phi_w = {phi_w:g}° must be smaller than phi = {phi:g}° (a wall at least as rough as the material shears inside the material)")
    return phi, phi_w


# Physical ranges of the inputs. They are wide bounds on what a hopper can be, not design limits: they keep every
# model inside floating point (1e308 overflows the stresses and rates) and say so in one line.
LENGTH_RANGE = Range(1e-9, 1e4, " m")
"""Lengths (m): a nanometre particle to a 10 km structure; every length, an outlet, a bin, a particle diameter, the
kinematic B. (Design scenes had narrower bounds of their own until 2026-12, 1 µm–1 km for the hopper and at most
1 m for a particle, which the API did not share.)"""
DENSITY_RANGE = Range(1e-3, 3e4, " kg/m³")
"""Bulk and particle densities (kg/m³): from a light foam to above the densest element (osmium, 22,590 kg/m³). The
lower end is not 1 kg/m³ (design scenes' old bound): a scene in the DEM's reduced units (particle densities of
1.27-1.91 in examples/ and tests/dem, a bulk density below 1) is as valid as in SI, and a solid not denser than its
fluid is refused by the discharge models' buoyancy check, not by this range."""
FLUID_DENSITY_RANGE = Range(0.0, 3e4, " kg/m³")
"""The interstitial fluid's density (kg/m³): 0 for a vacuum, up to the densest liquid."""
VISCOSITY_RANGE = Range(1e-7, 1e3, " Pa s")
"""The interstitial fluid's dynamic viscosity (Pa s): wide bounds around air's 1.79e-5 Pa s (hopper.scene.
AIR_VISCOSITY), the design scene's since it took a fluid (only a scene gives one)."""
GRAVITY_RANGE = Range(1e-3, 1e3, " m/s²")
"""Gravitational accelerations (m/s²): from a small asteroid to a centrifuge at 100 g."""
FLOW_RATE_RANGE = Range(1e-15, 1e6)
"""Flow rates (m³/s, or m²/s per metre of depth): a grain a day to a river."""
MAX_ROWS = 1_000_000
"""Most rows (heights, angles, cells) a profile may have: about 8 MB per array."""


def length(name: str, value: float) -> float:
    """A length in LENGTH_RANGE (m), or InvalidInput naming it."""
    return LENGTH_RANGE.check(name, value)


def bulk_density(value: float, name: str = "density") -> float:
    """A density in DENSITY_RANGE (kg/m³), or InvalidInput naming it."""
    return DENSITY_RANGE.check(name, value)


def gravity(value: float, name: str = "gravity") -> float:
    """A gravitational acceleration in GRAVITY_RANGE (m/s²), or InvalidInput naming it."""
    return GRAVITY_RANGE.check(name, value)


def flow_rate(value: float, name: str = "flow_rate") -> float:
    """A flow rate in FLOW_RATE_RANGE (m³/s or m²/s), or InvalidInput naming it."""
    return FLOW_RATE_RANGE.check(name, value)


def count(name: str, value: int, lo: int, hi: int) -> int:
    """An integer lo ≤ value ≤ hi (a Python or numpy integer, not a bool), as int, or InvalidInput naming it and the
    range."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or not lo <= value <= hi:
        raise InvalidInput(f"{name} must be an integer from {lo} to {hi:,}, got {value!r}")
    return int(value)


LINE_BREAKING = ("Cc", "Zl", "Zp")
"""Unicode categories refused in names: control characters (newline, tab, escape, ...) and the line and paragraph
separators, which would split or garble the one-line headers and tables that print them."""


def text(name: str, value) -> str:
    """A string without control characters or line separators (a name printed in headers), or InvalidInput."""
    if not isinstance(value, str):
        raise InvalidInput(f"{name} must be text, got {value!r}")
    bad = next((c for c in value if unicodedata.category(c) in LINE_BREAKING), None)
    if bad is not None:
        raise InvalidInput(f"{name} must be one line of text without control characters, got {value!r} "
                           f"(U+{ord(bad):04X})")
    return value
