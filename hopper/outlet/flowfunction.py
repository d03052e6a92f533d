"""A bulk solid's flow function σc(σ1) and its wall friction against consolidation stress, as the outlet design
takes them (stresses in kPa).

Flow function: the unconfined yield strength σc against the major consolidation stress σ1, measured in a shear tester
(Jenike 1964; Schulze, *Powders and Bulk Solids*, ch. 3). Given either as measured points (σ1 strictly increasing,
0 ≤ σc ≤ σ1), interpolated linearly between them, or as a constant flowability ff_c = σ1/σc > 1 (a line through the
origin). Above the last measured point the flow function is not extrapolated: a design that needs it there says so.
Below the first point it is extended towards σ1 = 0 along the line through the first two points (clamped at σc ≥ 0),
and a result that uses that extension says so.

Wall friction: a constant φ_w, or measured points (σ1, φ_w) interpolated linearly and held constant beyond the ends
(the wall yield locus of most solids flattens at high stress; a result that holds it says so).
"""
from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from hopper.errors import InvalidInput
from hopper.validation import FLOWABILITY_RANGE, finite, wall_friction

MAX_POINTS = 1000
"""The most measured points a flow function or wall-friction table may have (shear tests give a handful), on the
command line and in a design scene alike."""


def parse_points(name: str, text: str) -> tuple[tuple[float, float], ...]:
    """Points "x:y,x:y,..." (e.g. "1.2:0.8,2.5:1.3") as pairs of finite numbers; InvalidInput naming `name`."""
    pairs = []
    items = [item for item in str(text).replace(" ", "").split(",") if item]
    if not items:
        raise InvalidInput(f"{name}: give at least two points x:y separated by commas, got {text!r}")
    if len(items) > MAX_POINTS:
        raise InvalidInput(f"{name}: {len(items)} points, more than {MAX_POINTS}")
    for k, item in enumerate(items, start=1):
        parts = item.split(":")
        if len(parts) != 2:
            raise InvalidInput(f"{name}: point {k} ({item!r}) is not x:y")
        pairs.append((finite(f"{name} point {k}", parts[0]), finite(f"{name} point {k}", parts[1])))
    return tuple(pairs)


def _check_count(name: str, points: tuple) -> None:
    """Refuse more than MAX_POINTS points (the outlet design's search evaluates the flow factor at 9 points per
    measured interval, so this bounds its work)."""
    if len(points) > MAX_POINTS:
        raise InvalidInput(f"{name}: {len(points)} points, more than {MAX_POINTS}")


def _columns(points: tuple[tuple[float, float], ...]) -> tuple[np.ndarray, np.ndarray]:
    """Points (x, y) as two float arrays, for np.interp."""
    table = np.asarray(points, float).reshape(-1, 2)
    return table[:, 0].copy(), table[:, 1].copy()


@dataclass(frozen=True)
class FlowFunction:
    """σc(σ1) from points (kPa) or a constant flowability; see the module docstring."""

    points: tuple[tuple[float, float], ...] = ()
    flowability: float | None = None
    source: str = ""

    def __post_init__(self) -> None:
        if (self.flowability is None) == (not self.points):
            raise InvalidInput("give the flow function as measured points or as a constant flowability ff_c, not both")
        if self.flowability is not None:
            ffc = finite("flowability", self.flowability)
            if ffc not in FLOWABILITY_RANGE:
                raise InvalidInput(f"flowability ff_c = {ffc:g} must exceed 1 (σc < σ1 for any bulk solid)")
            return
        if isinstance(self.points, str) or any(isinstance(p, str) or np.size(p) != 2 for p in self.points):
            raise InvalidInput(f"flow_function points must be (σ1, σc) pairs in kPa, got {self.points!r} (a text "
                               "'σ1:σc,...' is read by hopper.outlet.flowfunction.parse_points)")
        if len(self.points) < 2:
            raise InvalidInput("flow_function needs at least two points σ1:σc")
        _check_count("flow_function", self.points)
        for k, (s1, sc) in enumerate(self.points, start=1):
            s1, sc = finite(f"flow_function point {k}: σ1", s1), finite(f"flow_function point {k}: σc", sc)
            if not s1 > 0.0:
                raise InvalidInput(f"flow_function point {k}: σ1 = {s1:g} kPa must be positive")
            if sc < 0.0:
                raise InvalidInput(f"flow_function point {k}: σc = {sc:g} kPa must not be negative")
            if sc > s1:
                raise InvalidInput(f"flow_function point {k}: σc = {sc:g} kPa exceeds σ1 = {s1:g} kPa, which no "
                                   "bulk solid does (the unconfined yield strength is below the consolidation stress)")
            if s1 > 1e6:
                raise InvalidInput(f"flow_function point {k}: σ1 = {s1:g} kPa is beyond any silo (1 GPa)")
        s1 = [p[0] for p in self.points]
        if any(b <= a for a, b in zip(s1, s1[1:])):
            raise InvalidInput("flow_function: σ1 must increase strictly from point to point")

    @property
    def measured_range(self) -> tuple[float, float]:
        """(0, σ1 of the last point) in kPa; a constant flowability holds at every stress."""
        return (0.0, self.points[-1][0]) if self.points else (0.0, float("inf"))

    @cached_property
    def _table(self) -> tuple[np.ndarray, np.ndarray]:
        """The points as arrays (σ1, σc), built once: a lookup is then a bisection, O(log n) in the points."""
        return _columns(self.points)

    def strength(self, sigma1: float) -> float:
        """σc (kPa) at σ1 (kPa), 0 ≤ σ1 ≤ the last measured σ1 (see the module docstring)."""
        if self.flowability is not None:
            return sigma1 / self.flowability
        (x0, y0), (x1, y1) = self.points[0], self.points[1]
        if sigma1 < x0:
            return max(y0 + (y1 - y0) / (x1 - x0) * (sigma1 - x0), 0.0)
        return float(np.interp(sigma1, *self._table))

    def extrapolated(self, sigma1: float) -> bool:
        """True if σ1 lies below the first measured point (the strength there is the line through the first two)."""
        return self.flowability is None and sigma1 < self.points[0][0]

    def to_dict(self) -> dict:
        d = {"flowability": self.flowability, "flow_function_points": [list(p) for p in self.points]}
        if self.source:
            d["flow_function_source"] = self.source
        return d


@dataclass(frozen=True)
class WallFriction:
    """φ_w (deg), constant or against σ1 (kPa); see the module docstring."""

    angle: float | None = None
    points: tuple[tuple[float, float], ...] = ()

    def __post_init__(self) -> None:
        if (self.angle is None) == (not self.points):
            raise InvalidInput("give the wall friction angle as one value or as points σ1:φ_w, not both")
        if self.angle is not None:
            wall_friction(self.angle)
            return
        if len(self.points) < 2:
            raise InvalidInput("wall_friction needs at least two points σ1:φ_w")
        _check_count("wall_friction", self.points)
        for k, (s1, pw) in enumerate(self.points, start=1):
            if not s1 > 0.0:
                raise InvalidInput(f"wall_friction point {k}: σ1 = {s1:g} kPa must be positive")
            wall_friction(pw)
        s1 = [p[0] for p in self.points]
        if any(b <= a for a, b in zip(s1, s1[1:])):
            raise InvalidInput("wall_friction: σ1 must increase strictly from point to point")

    @cached_property
    def _table(self) -> tuple[np.ndarray, np.ndarray]:
        """The points as arrays (σ1, φ_w), built once: a lookup is then a bisection, O(log n) in the points."""
        return _columns(self.points)

    def at(self, sigma1: float) -> float:
        """φ_w (deg) at σ1 (kPa)."""
        if self.angle is not None:
            return self.angle
        return float(np.interp(sigma1, *self._table))

    def at_load(self, stress_of: Callable[[float], float]) -> tuple[float, float | None]:
        """φ_w (deg) at the stress it acts at, and that stress (kPa): the φ_w with φ_w = at(stress_of(φ_w)), where
        stress_of(φ_w) is the stress (kPa) of the load computed with φ_w (a wall stress, a bin's vertical stress).
        at(stress_of(w)) − w is ≥ 0 at the table's smallest φ_w and ≤ 0 at its largest, so a root lies between
        them (Brent, to 1e-6°; the first found if a φ_w falling with stress gives several). A constant φ_w is
        returned as it is, with None for the stress."""
        from hopper.stress import brent

        if self.angle is not None:
            return self.angle, None
        angles = [p[1] for p in self.points]
        angle = brent.root(lambda w: self.at(stress_of(w)) - w, min(angles), max(angles), xtol=1e-6)
        return angle, stress_of(angle)

    def held(self, sigma1: float) -> bool:
        """True if σ1 lies outside the measured points (φ_w held at the nearest end)."""
        return bool(self.points) and not self.points[0][0] <= sigma1 <= self.points[-1][0]

    def to_dict(self) -> dict:
        return {"phi_w": self.angle, "wall_friction_points": [{"consolidation_stress": s1, "phi_w": pw}
                                                              for s1, pw in self.points]}
