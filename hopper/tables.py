"""Design tables: critical half-angle over φ × φ_w, discharge over θ_w × φ_w, wall-stress coefficients over θ_w × φ_w.

A Table is a grid (row axis × column axis) of floats, None where the quantity does not exist (no radial field, a
model that does not apply, φ_w ≥ φ). It renders as Markdown, CSV or JSON, and CSV and JSON read back
(`Table.from_csv`, `Table.from_json`). Ranges are "start:stop:step" in degrees, both ends included, or one number.
"""
import csv
import functools
import io
import json
import math
from dataclasses import dataclass, field

from hopper import validation
from hopper.defaults import GEOMETRY_M
from hopper.errors import (InvalidInput, NoMassFlowLimit, NoRadialField, NonFiniteResult, NotApplicable, OutsideChart,
                           RougherWall)
from hopper.flow.correlations import BEVERLOO_K_SPHERES

FORMATS = ("markdown", "csv", "json")
KINDS = ("critical", "discharge", "wall-stress", "flow-factor")
#: a cell without a value in the Markdown table, and in the captions that say why (empty in CSV, null in JSON)
MISSING = "—"
AXIS_NAMES = {"phi_deg": "φ [deg]", "phi_w_deg": "φ_w [deg]", "half_angle_deg": "half-angle [deg]"}
"""How the Markdown grid names the axes whose CSV and JSON keys are these."""
MAX_RANGE_POINTS = 10_000
MAX_TABLE_SECONDS = 60.0
"""The most computing a table or a design chart may plan (CPU seconds on the 2-core development machine): its cells
times CELL_SECONDS of its kind, checked before any cell is computed."""
CELL_SECONDS = {"critical": 28.5e-3, "discharge": 2.6e-3, "wall-stress": 2.7e-3, "flow-factor": 4.1e-3}
"""CPU seconds per cell, the most measured for each kind on the development machine (2026-12-20, shared with other
work): tables over half-angles 2:58:4 × φ_w 0:40:4 (critical: φ 20:60:4 × φ_w 0:40:4) at φ = 20, 30, 40, 50, 60°, cone
and wedge, every discharge model. A design chart's cells are flow factors (hopper.outlet.arching.flow_factor_grid)."""
WALL_QUANTITIES = {"normal": "wall_normal", "shear": "wall_shear"}
_CORNER_SEPARATOR = "\\"
_COMMENT = "# "


def parse_range(name: str, text: str) -> list[float]:
    """Values of "start:stop:step" (stop included when the steps land on it) or of a single number."""
    parts = str(text).split(":")
    if len(parts) == 1:
        return [validation.finite(name, parts[0])]
    if len(parts) != 3:
        raise InvalidInput(f"{name} must be a number or start:stop:step, got {text!r}")
    start, stop, step = (validation.finite(name, p) for p in parts)
    if step <= 0 or stop < start:
        raise InvalidInput(f"{name} = {text!r}: need step > 0 and stop >= start")
    span = (stop - start) / step
    if not span < MAX_RANGE_POINTS:  # also catches inf from ranges at the edge of floating point
        raise InvalidInput(f"{name} = {text!r} has more than {MAX_RANGE_POINTS:,} points")
    count = int(math.floor(span + 1e-9)) + 1
    values = [round(start + i * step, 12) for i in range(count)]
    for a, b in zip(values, values[1:]):
        if label(a) == label(b):
            raise InvalidInput(f"{name} = {text!r}: the step {step:g} does not separate the values ({label(a)} twice, "
                               f"at the {LABEL_DIGITS} significant digits a table prints); use a step of at least "
                               f"{_safe_step(max(abs(start), abs(stop))):g} for this range")
    return values


def parse_list(name: str, text: str) -> list[float]:
    """Values of a comma-separated list whose items are numbers or start:stop:step ranges (parse_range), in order."""
    items = [item.strip() for item in str(text).split(",")]
    if not all(items):
        raise InvalidInput(f"{name} = {text!r}: an empty item in the list")
    return [value for item in items for value in parse_range(name, item)]


LABEL_DIGITS = 12
"""Significant digits of a range value as a table prints it (Markdown row and column labels): the values of a range
are rounded to 12 decimals, so two values a step apart must differ within 12 significant digits to be two rows."""


def _safe_step(largest: float) -> float:
    """A step that separates the values of a range up to `largest` (> 0): ten times the resolution of the 12-decimal
    rounding and of LABEL_DIGITS significant digits there."""
    return max(1e-11, 10.0 ** (math.floor(math.log10(largest)) - LABEL_DIGITS + 2))


def label(value: float) -> str:
    """A row or column value as a table prints it (LABEL_DIGITS significant digits, no trailing zeros)."""
    return f"{value:.{LABEL_DIGITS}g}"


def max_cells(kind: str) -> int:
    """The most cells a table (or design chart) of `kind` (a key of CELL_SECONDS) may have: MAX_TABLE_SECONDS of
    its cells' measured cost."""
    return int(MAX_TABLE_SECONDS / CELL_SECONDS[kind])


def check_size(rows, columns, kind: str) -> None:
    """Refuse a table of `kind` whose cells would take more than MAX_TABLE_SECONDS (max_cells), before computing
    any of it."""
    cells = len(rows) * len(columns)
    most = max_cells(kind)
    if cells > most:
        raise InvalidInput(f"the table would have {cells:,} cells ({len(rows):,} × {len(columns):,}), more than "
                           f"{most:,}: a {kind} cell takes up to {CELL_SECONDS[kind] * 1e3:.3g} ms, and a table at "
                           f"most about {MAX_TABLE_SECONDS:g} s; use coarser ranges")


@dataclass(frozen=True)
class Table:
    """values[i][j] belongs to rows[i] (row_label) and columns[j] (column_label); units in the labels."""

    title: str
    row_label: str
    column_label: str
    rows: tuple[float, ...]
    columns: tuple[float, ...]
    values: tuple[tuple[float | None, ...], ...]
    value_label: str = ""
    parameters: dict = field(default_factory=dict)
    reasons: tuple[tuple[str | None, ...], ...] = ()
    """Why each empty cell is empty (None beside a value), laid out as values; () when every cell has a value (JSON
    only: CSV holds the values alone)."""

    def __post_init__(self) -> None:
        # the axes as plain floats, whatever sequence of numbers (numpy's included) they were given as
        for name in ("rows", "columns"):
            object.__setattr__(self, name, tuple(validation.finite(name, x) for x in getattr(self, name)))

    @property
    def value_unit(self) -> str:
        """The unit of the cells: degrees for limits, dimensionless (\"1\") for coefficients."""
        return "deg" if self.title.startswith("Critical") else "1"

    def to_dict(self) -> dict:
        """JSON-ready dict (the vocabulary of hopper.units; the cells' unit is `value_unit`)."""
        return {
            "title": self.title,
            "row_label": self.row_label,
            "column_label": self.column_label,
            "value_label": self.value_label,
            "rows": list(self.rows),
            "columns": list(self.columns),
            "values": [list(r) for r in self.values],
            **({"reasons": [list(r) for r in self.reasons]} if self.reasons else {}),
            "parameters": self.parameters,
        }

    def to_json(self) -> str:
        """JSON text."""
        return json.dumps(self.to_dict(), indent=2)

    @classmethod
    def from_json(cls, text: str) -> "Table":
        """Inverse of to_json; InvalidInput for JSON that is not a table."""
        try:
            d = json.loads(text)
            return cls(d["title"], d["row_label"], d["column_label"], tuple(d["rows"]), tuple(d["columns"]),
                       tuple(tuple(r) for r in d["values"]), d.get("value_label", ""), d.get("parameters", {}),
                       tuple(tuple(r) for r in d.get("reasons", ())))
        except (ValueError, KeyError, TypeError) as exc:
            raise InvalidInput(f"not a hopper table JSON: {exc}") from None

    def to_csv(self) -> str:
        """Grid CSV: comment lines first ('# title: …', '# value_label: …', '# parameters: {JSON}', '# version: …':
        what the table is and which inputs made it), then the grid, whose corner cell is 'row_label\\column_label';
        empty cells are None."""
        from hopper import __version__

        out = io.StringIO()
        for key, text in (("title", self.title), ("value_label", self.value_label),
                          ("parameters", json.dumps(self.parameters, ensure_ascii=False)), ("version", __version__)):
            out.write(f"{_COMMENT}{key}: {' '.join(str(text).split())}\n")
        writer = csv.writer(out, lineterminator="\n")
        writer.writerow([f"{self.row_label}{_CORNER_SEPARATOR}{self.column_label}", *map(repr, self.columns)])
        for row, cells in zip(self.rows, self.values):
            writer.writerow([repr(row), *("" if v is None else repr(v) for v in cells)])
        return out.getvalue()

    @classmethod
    def from_csv(cls, text: str, title: str = "", value_label: str = "") -> "Table":
        """Inverse of to_csv (title, value label and parameters from its comment lines, else the arguments; the
        reasons of empty cells are JSON only). `text` is the CSV itself; `Table.read(path)` reads a file. Raises
        InvalidInput for text that is not a table in this layout."""
        notes = dict(line[len(_COMMENT):].partition(": ")[::2] for line in text.splitlines()
                     if line.startswith(_COMMENT))
        try:
            parameters = json.loads(notes["parameters"]) if "parameters" in notes else {}
        except ValueError as exc:
            raise InvalidInput(f"table CSV: its parameters line is not JSON: {exc}") from None
        title, value_label = notes.get("title", title), notes.get("value_label", value_label)
        text = "\n".join(line for line in text.splitlines() if not line.startswith(_COMMENT))
        lines = [line for line in csv.reader(io.StringIO(text)) if line]
        if len(lines) < 2 or len(lines[0]) < 2 or _CORNER_SEPARATOR not in lines[0][0]:
            raise InvalidInput("not a hopper table CSV: expected a corner cell 'row_label\\column_label', a header "
                               "of columns and at least one row (Table.from_csv takes the text; Table.read a file)")
        row_label, _, column_label = lines[0][0].partition(_CORNER_SEPARATOR)
        width = len(lines[0])
        for number, line in enumerate(lines[1:], start=2):
            if len(line) != width:
                raise InvalidInput(f"table CSV line {number} has {len(line)} cells, the header {width}")
        try:
            columns = tuple(float(c) for c in lines[0][1:])
            rows = tuple(float(line[0]) for line in lines[1:])
            values = tuple(tuple(None if c == "" else float(c) for c in line[1:]) for line in lines[1:])
        except ValueError as exc:
            raise InvalidInput(f"table CSV: {exc}") from None
        return cls(title, row_label, column_label, rows, columns, values, value_label,
                   parameters if isinstance(parameters, dict) else {})

    @classmethod
    def read(cls, path: str) -> "Table":
        """Read a table written by `hopper table --format csv|json` (the format from the extension)."""
        try:
            text = open(path, encoding="utf-8-sig").read()
        except (OSError, UnicodeDecodeError) as exc:
            raise InvalidInput(f"table file {path!r}: {getattr(exc, 'strerror', None) or exc}") from None
        return cls.from_json(text) if str(path).lower().endswith(".json") else cls.from_csv(text)

    def to_markdown(self, digits: int = 4) -> str:
        """Markdown grid with `digits` significant digits; — where there is no value."""
        def cell(v):
            return MISSING if v is None else f"{v:.{digits}g}"

        corner = (f"{AXIS_NAMES.get(self.row_label, self.row_label)} \\ "
                  f"{AXIS_NAMES.get(self.column_label, self.column_label)}")
        head = f"| {corner} | " + " | ".join(map(label, self.columns)) + " |"
        rule = "|" + "---|" * (len(self.columns) + 1)
        body = [f"| {label(r)} | " + " | ".join(cell(v) for v in cells) + " |"
                for r, cells in zip(self.rows, self.values)]
        caption = f"**{self.title}**" + (f" ({self.value_label})" if self.value_label else "")
        return "\n".join([caption, "", head, rule, *body])

    def render(self, fmt: str) -> str:
        """Text in one of FORMATS."""
        if fmt not in FORMATS:
            raise InvalidInput(f"format must be one of {', '.join(FORMATS)}, got {fmt!r}")
        return {"markdown": self.to_markdown, "csv": self.to_csv, "json": self.to_json}[fmt]()


#: the answers that mean "this cell has no value", not "the input is wrong"
NO_VALUE = (NoRadialField, NoMassFlowLimit, NotApplicable, RougherWall, OutsideChart)


def _check_wall_frictions(phi_ws) -> None:
    """Every φ_w of a table must be a valid wall friction angle on its own (φ_w ≥ φ cells are left blank)."""
    for phi_w in phi_ws:
        validation.wall_friction(phi_w)


def _grid(rows, columns, cell) -> tuple[tuple[tuple[float | None, ...], ...], tuple[tuple[str | None, ...], ...]]:
    """cell(row, column) for every pair, each computed on its own, and the reasons of the empty ones: "no value"
    answers (no radial field, no limit, the model does not apply, φ_w ≥ φ, off a chart) become None with their
    message beside it; any other error raises, and so does a non-finite value."""
    def safe(r, c) -> tuple[float | None, str | None]:
        try:
            v = float(cell(r, c))
        except NO_VALUE as exc:
            return None, str(exc)
        if not math.isfinite(v):
            raise NonFiniteResult(f"the cell ({r:g}, {c:g}) of the table is {v!r}")
        return v, None

    cells = [[safe(r, c) for c in columns] for r in rows]
    reasons = tuple(tuple(w for _, w in row) for row in cells)
    return tuple(tuple(v for v, _ in row) for row in cells), reasons if any(w for r in reasons for w in r) else ()


CRITERIA = ("lowest", "existence")
"""What a cone's critical table gives: `lowest`, the half-angle below which every mass-flow criterion gives mass
flow (the lower end of their spread, hopper.stress.criteria; what `hopper design` calls mass flow), or `existence`,
the radial field's existence limit alone (Jenike's criterion, the spread's upper end below φ ≈ 28°)."""


def critical_table(phis, phi_ws, geometry: str = "cone", criterion: str = "lowest") -> Table:
    """Critical (mass-flow) half-angle θ_c in degrees over φ (rows) × φ_w (columns). A cone's by `criterion`
    (CRITERIA): the lowest of the criteria (hopper.stress.criteria: the field's existence and velocity limits,
    Arnold–McLean, Jenike's chart), or the radial field's existence limit (hopper.stress.limits); a wedge's from
    Jenike's plane-flow boundary lines (hopper.stress.jenike_chart; the radial field gives no plane-flow limit,
    docs/reference.md §3.3). Each empty cell has its reason in `reasons`."""
    from hopper.stress.jenike_chart import chart_limit

    geometry = validation.geometry(geometry)
    if criterion not in CRITERIA:
        raise InvalidInput(f"criterion must be one of {', '.join(CRITERIA)}, got {criterion!r}")
    if geometry == "wedge" and criterion != "lowest":
        raise InvalidInput("criterion is for a cone: a wedge's critical half-angle is Jenike's plane-flow line")
    check_size(phis, phi_ws, "critical")
    _check_wall_frictions(phi_ws)
    if geometry == "wedge":
        values, reasons = _grid(phis, phi_ws, lambda p, pw: chart_limit(p, pw, "wedge").critical_half_angle)
        legend = f" (Jenike's plane-flow chart, pixel-read); {MISSING}: off the chart, or φ_w ≥ φ"
        source, title = "hopper.stress.jenike_chart.chart_limit", "Critical half-angle, wedge"
    elif criterion == "lowest":
        values, reasons = _grid(phis, phi_ws, _lowest_limit)
        legend = (f"; every mass-flow criterion gives mass flow below it; 0: mass flow at no half-angle (no radial "
                  f"field, or the velocity vanishes at the wall at every one); {MISSING}: mass flow at every "
                  "half-angle up to 89.9°, or φ_w ≥ φ")
        source, title = "hopper.stress.criteria.lowest_limit", "Critical half-angle, cone, lowest of the criteria"
    else:
        values, reasons = _grid(phis, phi_ws, lambda p, pw: _limit(p, pw))
        legend = (f"; the largest with a radial field, several degrees above Jenike's chart below φ ≈ 28°; {MISSING}: "
                  "no limit (the field exists to 89.9° or at no angle), or φ_w ≥ φ")
        source, title = "hopper.stress.limits.critical_half_angle", "Critical half-angle, cone, radial-field existence"
    return Table(
        title, "phi_deg", "phi_w_deg", tuple(phis), tuple(phi_ws), values,
        f"θ_c in degrees from the vertical{legend} (reasons in the JSON)",
        {"geometry": geometry, "source": source, **({"criterion": criterion} if geometry == "cone" else {})},
        reasons,
    )


@functools.lru_cache(maxsize=4096)
def _lowest_limit(phi: float, phi_w: float) -> float:
    """The lower end of the cone's mass-flow criteria (deg; hopper.stress.criteria.lowest_limit), cached."""
    from hopper.stress.criteria import lowest_limit

    return lowest_limit(*validation.friction_pair(phi, phi_w))


@functools.lru_cache(maxsize=4096)
def _limit(phi: float, phi_w: float) -> float:
    """Conical mass-flow limit (deg), cached; raises HopperError where there is none."""
    from hopper.stress.limits import critical_half_angle

    return critical_half_angle(*validation.friction_pair(phi, phi_w), geometry="cone")


def clear_caches() -> None:
    """Forget cached mass-flow limits (benchmarks time tables from cold)."""
    from hopper.stress.limits import existence_limit

    _limit.cache_clear()
    _lowest_limit.cache_clear()
    existence_limit.cache_clear()


def discharge_table(half_angles, phi_ws, phi: float, model: str = "mcjs", geometry: str = "cone",
                    outlet: float | None = None, particle_diameter: float | None = None,
                    annulus_k: float = BEVERLOO_K_SPHERES) -> Table:
    """Dimensionless discharge V/√(g D) over θ_w (rows) × φ_w (columns) for one φ and model; the size term with k =
    annulus_k where the particle diameter is given (hopper.flow.size)."""
    from hopper.flow import discharge as flow

    def cell(t, pw):
        return flow.dimensionless(model, geometry, phi, pw, t, outlet, particle_diameter, annulus_k)

    check_size(half_angles, phi_ws, "discharge")
    _check_wall_frictions(phi_ws)
    values, reasons = _grid(half_angles, phi_ws, cell)
    size = ("" if particle_diameter is None or outlet is None else
            f", {'D' if geometry == 'cone' else 'B'}/d = {outlet / particle_diameter:.3g} (outlet {outlet:g} m, "
            f"d = {particle_diameter:g} m, size term k = {annulus_k:g})")
    notes = [c for c in (_hourglass_note(model, geometry, phi), _plane_flow_note(model, geometry)) if c]
    return Table(
        f"Dimensionless discharge, {model}, {geometry}, φ = {phi:g}°{size}", "half_angle_deg", "phi_w_deg",
        tuple(half_angles), tuple(phi_ws), values,
        ("V/√(g d_o)" if geometry == "cone" else "V/√(g B)") + f"; {MISSING}: the model does not apply"
        + "".join(f"; {n}" for n in notes),
        {"model": model, "geometry": geometry, "phi": phi, "outlet": outlet, "particle_diameter": particle_diameter,
         "annulus_k": annulus_k if particle_diameter is not None else None},
        reasons,
    )



def _hourglass_note(model: str, geometry: str, phi: float) -> str | None:
    """The hour-glass's caveat near its limit (hopper.flow.correlations.hourglass_limit_caveat; φ alone sets it)."""
    from hopper.flow.correlations import hourglass_limit_caveat

    if model != "hourglass":
        return None
    try:
        return hourglass_limit_caveat(GEOMETRY_M[geometry], math.radians(phi))
    except NotApplicable:
        return None


def _plane_flow_note(model: str, geometry: str) -> str | None:
    """What a wedge's mass-flow models do beyond Jenike's plane-flow line (hopper.flow.discharge answers there)."""
    if geometry != "wedge" or model not in ("mcjs", "johanson"):
        return None
    return (f"{model} assumes mass flow and answers beyond Jenike's plane-flow line (hopper table critical --geometry "
            "wedge), where his chart says funnel flow (one 3D slot material's DEM sweep found mass flow to 65°, "
            "docs/crosscheck.md)")


def wall_stress_table(half_angles, phi_ws, phi: float, geometry: str = "cone", quantity: str = "normal") -> Table:
    """Radial-field wall stress coefficient σ_n/(ρ_b g r) or τ_w/(ρ_b g r) (r = slant distance from the apex,
    docs/reference.md §2.4) over θ_w (rows) × φ_w (columns)."""
    if quantity not in WALL_QUANTITIES:
        raise InvalidInput(f"quantity must be one of {', '.join(WALL_QUANTITIES)}, got {quantity!r}")
    from hopper.flow import discharge as flow

    attribute = WALL_QUANTITIES[quantity]

    def cell(t, pw):
        g, p, w, t = flow.check_inputs(geometry, phi, pw, t)
        return abs(getattr(flow.radial_field_checked(p, w, t, g), attribute))

    check_size(half_angles, phi_ws, "wall-stress")
    _check_wall_frictions(phi_ws)
    values, reasons = _grid(half_angles, phi_ws, cell)
    symbol = "σ_n" if quantity == "normal" else "τ_w"
    return Table(
        f"Wall {quantity} stress coefficient, {geometry}, φ = {phi:g}°", "half_angle_deg", "phi_w_deg",
        tuple(half_angles), tuple(phi_ws), values,
        f"{symbol}/(ρ_b g r), r = slant distance from the apex; {MISSING}: no radial field, or φ_w ≥ φ",
        {"geometry": geometry, "phi": phi, "quantity": quantity, "source": "hopper.stress.radial (docs/reference.md §2.4)"},
        reasons,
    )


def flow_factor_table(half_angles, phi_ws, phi: float, geometry: str = "cone") -> Table:
    """Jenike's flow factor ff (hopper.outlet.arching, docs/reference.md §12.1) over θ_w (rows) × φ_w (columns) for
    one φ; none where there is no radial field (beyond the mass-flow limit: funnel flow)."""
    from hopper.outlet.arching import flow_factor
    from hopper.stress.jenike_chart import plane_flow_check

    def cell(t, pw):
        if geometry == "wedge":  # beyond Jenike's plane-flow line: funnel flow, as `hopper outlet` finds it
            plane_flow_check(phi, pw, t)
        return flow_factor(phi, pw, t, geometry).flow_factor

    check_size(half_angles, phi_ws, "flow-factor")
    _check_wall_frictions(phi_ws)
    values, reasons = _grid(half_angles, phi_ws, cell)
    beyond = "no radial field" if geometry == "cone" else "beyond Jenike's plane-flow line, or no radial field"
    return Table(
        f"Flow factor, {geometry}, φ = {phi:g}°", "half_angle_deg", "phi_w_deg", tuple(half_angles), tuple(phi_ws),
        values,
        f"ff = H(θ)(1 + sin φ) s(θ_w)/(2 sin θ_w); {MISSING}: {beyond} (funnel flow), or φ_w ≥ φ",
        {"geometry": geometry, "phi": phi, "source": "hopper.outlet.arching.flow_factor (docs/reference.md §12.1)"},
        reasons,
    )
