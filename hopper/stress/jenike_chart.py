"""Jenike's mass-flow boundary as drawn on his design charts, answered from digitised readings of the lines.

Data: hopper/data/jenike_boundary.csv, the dashed mass-flow boundary of Jenike's charts as redrawn in Schulze,
*Powders and Bulk Solids* (Springer), Figs. 10.30–10.37 (conical hoppers, φ = 25°, 30°, …, 60°) and
Figs. 10.38–10.45 (plane flow, the same φ), read by pixel analysis (docs/reference.md §3.5): the half-angle θ of the
line at every whole degree of φ_w it spans, with its reading uncertainty, and for plane flow the corner where the
line turns horizontal (above that φ_w no half-angle gives mass flow on the chart).

θ_crit(φ, φ_w) is interpolated linearly, first along each chart's line in φ_w, then between the two charts that
bracket φ. The error of a linear interpolation between nodes x_i < x < x_i+1 is estimated from the neighbouring
node (docs/reference.md §3.5 [D]):

    |θ(x) − θ_lin(x)| ≈ (x − x_i)(x_i+1 − x) · |θ[x_i−1, x_i, x_i+1]|     (second divided difference)

taking the larger of the two triples around the interval; it vanishes at the nodes. The stated error is the
reading uncertainty plus the interpolation errors (added, not in quadrature). All angles in degrees.
"""
from __future__ import annotations

import csv
import functools
import importlib.resources
from collections.abc import Sequence
from dataclasses import dataclass

from hopper.errors import AboveChartLine, NoRadialField, OutsideChart
from hopper.validation import friction_pair, geometry as check_geometry

#: the readings, a data file of the package (one row per chart and φ_w, each with its figure as source)
DATA_FILE = "data/jenike_boundary.csv"
#: the plane-flow corner: the top of the line, above which the chart's boundary is horizontal
CORNER = "corner"

_NAMES = {"cone": "conical", "wedge": "plane-flow"}


@dataclass(frozen=True)
class ChartLine:
    """One chart's boundary line: θ (deg) at the nodes φ_w (deg, ascending), with the reading uncertainty (deg)."""

    geometry: str
    phi: float
    phi_w: tuple[float, ...]
    theta: tuple[float, ...]
    uncertainty: tuple[float, ...]
    horizontal_top: bool
    source: str

    def covers(self, phi_w: float) -> bool:
        """True if φ_w lies within the line's read range."""
        return self.phi_w[0] <= phi_w <= self.phi_w[-1]

    def range_text(self) -> str:
        """The read range, for messages."""
        return f"φ_w = {self.phi_w[0]:g}°–{self.phi_w[-1]:g}° ({self.source})"

    def at(self, phi_w: float) -> tuple[float, float, float]:
        """(θ, reading uncertainty, interpolation error) at φ_w, in degrees; φ_w must be covered."""
        return _interpolate(self.phi_w, self.theta, self.uncertainty, phi_w)


@dataclass(frozen=True)
class ChartLimit:
    """Jenike's mass-flow limit read off his charts: the largest half-angle with mass flow (deg), its error (deg),
    the two parts of that error, and the charts it was read from."""

    geometry: str
    phi: float
    phi_w: float
    critical_half_angle: float
    reading_error: float
    interpolation_error: float
    sources: tuple[str, ...]

    @property
    def error(self) -> float:
        """Reading uncertainty plus interpolation error (deg)."""
        return self.reading_error + self.interpolation_error

    def pattern_at(self, half_angle: float) -> tuple[str, bool]:
        """The flow pattern the line gives a hopper of this half-angle (deg): mass flow up to the limit, funnel flow
        beyond it; and whether it is uncertain, within the chart's error of the line."""
        limit = self.critical_half_angle
        return ("mass" if half_angle <= limit else "funnel"), abs(limit - half_angle) <= self.error

    @property
    def method(self) -> str:
        return (f"read from Jenike's {_NAMES[self.geometry]} mass-flow boundary chart, interpolated linearly in φ_w "
                "and φ between the digitised lines (hopper/data/jenike_boundary.csv)")

    def to_dict(self) -> dict:
        return {"model": "jenike_chart", "method": self.method, "geometry": self.geometry, "phi": self.phi,
                "phi_w": self.phi_w, "critical_half_angle": self.critical_half_angle,
                "critical_half_angle_error": self.error, "reading_error": self.reading_error,
                "interpolation_error": self.interpolation_error, "sources": list(self.sources)}


def _divided_difference(xs: Sequence[float], ys: Sequence[float], i: int) -> float:
    """The second divided difference θ[x_i−1, x_i, x_i+1] (1/deg)."""
    left = (ys[i] - ys[i - 1]) / (xs[i] - xs[i - 1])
    right = (ys[i + 1] - ys[i]) / (xs[i + 1] - xs[i])
    return (right - left) / (xs[i + 1] - xs[i - 1])


def _interpolate(xs: Sequence[float], ys: Sequence[float], us: Sequence[float],
                 x: float) -> tuple[float, float, float]:
    """Linear interpolation of ys (with uncertainties us) at x in [xs[0], xs[-1]] (xs ascending, ≥ 3 nodes):
    (value, interpolated uncertainty, interpolation error from the neighbouring nodes; 0 at a node)."""
    if x in xs:
        k = xs.index(x)
        return ys[k], us[k], 0.0
    i = max(k for k in range(len(xs) - 1) if xs[k] <= x)
    t = (x - xs[i]) / (xs[i + 1] - xs[i])
    curvature = max(abs(_divided_difference(xs, ys, k)) for k in (i, i + 1) if 0 < k < len(xs) - 1)
    return ((1 - t) * ys[i] + t * ys[i + 1], (1 - t) * us[i] + t * us[i + 1],
            (x - xs[i]) * (xs[i + 1] - x) * curvature)


@functools.cache
def chart_lines(geometry: str) -> tuple[ChartLine, ...]:
    """The digitised boundary lines of one geometry, one per chart, in ascending φ."""
    text = importlib.resources.files("hopper").joinpath(DATA_FILE).read_text(encoding="utf-8")
    rows = [r for r in csv.DictReader(line for line in text.splitlines() if not line.startswith("#"))
            if r["geometry"] == geometry]
    lines = []
    for phi in sorted({float(r["phi"]) for r in rows}):
        mine = sorted((r for r in rows if float(r["phi"]) == phi), key=lambda r: float(r["phi_w"]))
        lines.append(ChartLine(geometry, phi, tuple(float(r["phi_w"]) for r in mine),
                               tuple(float(r["theta"]) for r in mine),
                               tuple(float(r["theta_uncertainty"]) for r in mine),
                               mine[-1]["point"] == CORNER, mine[0]["source"]))
    return tuple(lines)


def _above(line: ChartLine, phi_w: float) -> bool:
    """True beyond the corner of a line that turns horizontal there: no half-angle gives mass flow."""
    return line.horizontal_top and phi_w > line.phi_w[-1]


def _not_covered(line: ChartLine, phi_w: float, above: bool) -> OutsideChart:
    """The error for a φ_w outside one chart's line: AboveChartLine where the reading as a whole is beyond the
    corner (`above`), OutsideChart otherwise."""
    text = f"the chart's boundary at φ = {line.phi:g}° is read for {line.range_text()}, not φ_w = {phi_w:g}°"
    if _above(line, phi_w):
        text += f"; above φ_w = {line.phi_w[-1]:g}° the line is horizontal: no half-angle on the chart gives mass flow"
    return AboveChartLine(text) if above else OutsideChart(text)


def chart_limit(phi: float, phi_w: float, geometry: str = "cone") -> ChartLimit:
    """θ_crit(φ, φ_w) (deg) read off Jenike's charts (Schulze Figs. 10.30–10.45), with its error.

    Raises OutsideChart outside the charts (φ = 25°–60°, and at each φ the φ_w its bracketing lines span: the range
    is in the message), AboveChartLine (an OutsideChart) beyond the corner where the line (both bracketing lines)
    turns horizontal, where the chart gives mass flow at no half-angle, and InvalidInput for inputs that are invalid
    anywhere (φ_w ≥ φ, NaN, ...)."""
    phi, phi_w = friction_pair(phi, phi_w)
    geometry = check_geometry(geometry)
    lines = chart_lines(geometry)
    phis = [line.phi for line in lines]
    if not phis[0] <= phi <= phis[-1]:
        raise OutsideChart(f"Jenike's {_NAMES[geometry]} charts ({lines[0].source} to {lines[-1].source}) cover "
                           f"φ = {phis[0]:g}°–{phis[-1]:g}°, not φ = {phi:g}°")
    if phi in phis:
        line = lines[phis.index(phi)]
        if not line.covers(phi_w):
            raise _not_covered(line, phi_w, _above(line, phi_w))
        theta, reading, interpolation = line.at(phi_w)
        return ChartLimit(geometry, phi, phi_w, theta, reading, interpolation, (line.source,))
    i = max(k for k in range(len(lines) - 1) if phis[k] <= phi)
    above = all(_above(line, phi_w) for line in lines[i:i + 2])  # both bracketing lines beyond their corners
    for line in lines[i:i + 2]:
        if not line.covers(phi_w):
            raise _not_covered(line, phi_w, above)
    near = [k for k in range(i - 1, i + 3) if 0 <= k < len(lines) and lines[k].covers(phi_w)]
    if near[0] == i and near[-1] == i + 1:
        raise OutsideChart(f"at φ_w = {phi_w:g}° only the charts for φ = {phis[i]:g}° and {phis[i + 1]:g}° reach "
                           "this wall friction, so the error of interpolating between them cannot be estimated "
                           f"(ranges: {'; '.join(line.range_text() for line in lines if line.covers(phi_w))})")
    values = [lines[k].at(phi_w) for k in near]
    xs, thetas = [phis[k] for k in near], [v[0] for v in values]
    theta, reading, between = _interpolate(xs, thetas, [v[1] for v in values], phi)
    along = _interpolate(xs, thetas, [v[2] for v in values], phi)[1]  # the lines' own interpolation errors
    return ChartLimit(geometry, phi, phi_w, theta, reading, along + between, (lines[i].source, lines[i + 1].source))


def plane_flow_check(phi: float, phi_w: float, half_angle: float) -> tuple[str, ...]:
    """A wedge's mass-flow check, which its radial field does not give (docs/reference.md §3.3): NoRadialField beyond
    Jenike's plane-flow boundary line (hopper.stress.jenike_chart) by more than its error (the hopper discharges in
    funnel flow), a caveat within that error or where the chart does not cover the material, none inside."""
    try:
        chart = chart_limit(phi, phi_w, "wedge")
    except AboveChartLine as exc:
        raise NoRadialField(f"Jenike's plane-flow chart gives mass flow at no half-angle here ({exc}): the hopper "
                            "discharges in funnel flow") from None
    except OutsideChart as exc:
        return (f"whether this wedge discharges in mass flow is not known here: {exc}",)
    limit, error = chart.critical_half_angle, chart.error
    pattern, uncertain = chart.pattern_at(half_angle)
    if uncertain:
        return (f"the half-angle {half_angle:g}° lies within the error of Jenike's plane-flow mass-flow limit "
                f"{limit:.1f}° ± {error:.1f}°: the flow pattern is uncertain",)
    if pattern == "funnel":
        raise NoRadialField(f"the half-angle {half_angle:g}° is beyond Jenike's plane-flow mass-flow limit "
                            f"{limit:.1f}° ± {error:.1f}° ({'; '.join(chart.sources)}): the hopper discharges in "
                            "funnel flow")
    return ()
