"""Measured (or DEM-simulated) discharge points from CSV, and how well a model scores against them.

CSV columns: half_angle_deg, dimensionless_discharge, source (every row needs a non-empty citable source); an optional
column `error` (the standard error of dimensionless_discharge, drawn as an error bar; empty: none).
Score: relative error e_i = (model_i − measured_i)/measured_i over the points where the model applies;
RMS = √(mean e_i²), max = max |e_i|.
"""
import csv
import math
from collections.abc import Callable, Iterable
from dataclasses import asdict, dataclass
from pathlib import Path

from hopper import validation
from hopper.errors import InvalidInput
from hopper.flow.correlations import NotApplicable

COLUMNS = ("half_angle_deg", "dimensionless_discharge", "source")
MAX_POINTS = 10_000
"""The most rows a points file may have (measured data sets have tens of points; each row is scored by every model)."""
DISCHARGE_RANGE = (1e-6, 1e3)
"""V/√(g D) a point may have: the models give values of order one; beyond this range a point is a unit error."""


@dataclass(frozen=True)
class MeasuredPoint:
    """One point: hopper half-angle (degrees), V/√(g D) (dimensionless), and where it comes from."""

    half_angle_deg: float
    dimensionless_discharge: float
    source: str
    error: float | None = None


@dataclass(frozen=True)
class Score:
    """Relative error of one model against measured points (fractions, not percent)."""

    model: str
    points_scored: int
    points_not_applicable: int
    rms_relative_error: float | None
    max_relative_error: float | None

    def to_dict(self) -> dict:
        """Plain dict; an error that is None has its reason beside it (`<key>_reason`)."""
        why = "" if self.points_scored else (f"no point to score: the model applies to none of the "
                                             f"{self.points_not_applicable} points" if self.points_not_applicable
                                             else "no point to score")
        return {**asdict(self), "rms_relative_error_reason": why, "max_relative_error_reason": why}


def read_points(path: str | Path) -> list[MeasuredPoint]:
    """Read a points CSV; raises InvalidInput naming the file, row and column of any problem."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8-sig")  # a byte-order mark is not part of the header
    except OSError as exc:
        raise InvalidInput(f"points file {str(path)!r}: {exc.strerror}") from None
    except UnicodeDecodeError as exc:
        raise InvalidInput(f"points file {path.name}: not UTF-8 text (byte {exc.start}); save it as UTF-8 CSV") from None
    if "\0" in text:
        raise InvalidInput(f"points file {path.name}: binary data, not a CSV text file")
    lines = text.splitlines()
    if len(lines) > MAX_POINTS + 1:
        raise InvalidInput(f"points file {path.name}: {len(lines) - 1:,} rows, more than {MAX_POINTS:,}")
    reader = csv.DictReader(lines)
    try:
        missing = [c for c in COLUMNS if c not in (reader.fieldnames or [])]
        if missing:
            raise InvalidInput(f"points file {path.name}: missing column(s) {', '.join(missing)}")
        points = []
        for row_number, row in enumerate(reader, start=2):
            where = f"points file {path.name} row {row_number}"
            source = (row["source"] or "").strip()
            if not source:
                raise InvalidInput(f"{where}: source is empty (every point needs a citable source)")
            half_angle = validation.in_open_range(f"{where} half_angle_deg", row["half_angle_deg"], 0.0, 90.0, "°")
            value = validation.finite(f"{where} dimensionless_discharge", row["dimensionless_discharge"])
            if not DISCHARGE_RANGE[0] <= value <= DISCHARGE_RANGE[1]:
                raise InvalidInput(f"{where}: dimensionless_discharge = {value:g} is outside [{DISCHARGE_RANGE[0]:g}, "
                                   f"{DISCHARGE_RANGE[1]:g}] (V/√(g D) is of order one)")
            error = (row.get("error") or "").strip()
            error = None if not error else validation.finite(f"{where} error", error)
            if error is not None and error < 0:
                raise InvalidInput(f"{where}: error = {error:g} must not be negative")
            points.append(MeasuredPoint(half_angle, value, source, error))
    except csv.Error as exc:
        raise InvalidInput(f"points file {path.name}: not a CSV file ({exc})") from None
    if not points:
        raise InvalidInput(f"points file {path.name}: no rows")
    return points


def score(model: str, predict: Callable[[float], float], points: Iterable[MeasuredPoint]) -> Score:
    """Score predict(half_angle_deg) -> V/√(gD) against points; NotApplicable points are counted, not scored."""
    errors, skipped, predictions = [], 0, {}
    for point in points:
        angle = point.half_angle_deg
        if angle not in predictions:  # one model evaluation per distinct half-angle
            try:
                predictions[angle] = predict(angle)
            except NotApplicable:
                predictions[angle] = None
        if predictions[angle] is None:
            skipped += 1
            continue
        errors.append((predictions[angle] - point.dimensionless_discharge) / point.dimensionless_discharge)
    if not errors:
        return Score(model, 0, skipped, None, None)
    rms = math.sqrt(sum(e * e for e in errors) / len(errors))
    return Score(model, len(errors), skipped, rms, max(abs(e) for e in errors))
