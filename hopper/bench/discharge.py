"""Speed against error for the discharge models: time per evaluation, difference from mcjs, error against points.

Timings are medians over `repeats` cold evaluations (the radial-field cache is cleared before each one, so mcjs
and johanson pay for their field solve); the design-table timing is one 1,000-cell mcjs table from cold caches.
"""
import statistics
import time
from dataclasses import asdict, dataclass

from hopper import tables
from hopper.bench import machine, measured_on
from hopper.flow import discharge as flow
from hopper.flow import measured
from hopper.flow import size
from hopper.flow.correlations import BEVERLOO_K_SPHERES, NotApplicable


@dataclass(frozen=True)
class ModelBench:
    """One model: median time per evaluation (s) and V/√(gD) at each of the bench's half-angles (None: does not
    apply), with the relative difference from mcjs and the score against measured points (None without points)."""

    model: str
    time_per_evaluation: float
    values: tuple
    difference_from_mcjs: tuple
    score: dict | None


@dataclass(frozen=True)
class DischargeBench:
    """The whole benchmark, with its inputs."""

    geometry: str
    phi_deg: float
    phi_w_deg: float
    half_angles_deg: tuple
    outlet_m: float | None
    particle_diameter_m: float | None
    models: tuple
    table_cells: int
    table_cells_with_values: int
    table_time: float
    machine: dict

    @property
    def size_term(self) -> str:
        """Whether the models took the size term D − k d, with which k (hopper.flow.size)."""
        return size.describe(self.particle_diameter_m, BEVERLOO_K_SPHERES, self.geometry)

    def to_dict(self) -> dict:
        """JSON-ready dict under the JSON vocabulary (hopper.units)."""
        return {"geometry": self.geometry, "phi": self.phi_deg, "phi_w": self.phi_w_deg,
                "half_angles": list(self.half_angles_deg), "outlet": self.outlet_m,
                "particle_diameter": self.particle_diameter_m,
                "annulus_k": BEVERLOO_K_SPHERES if self.particle_diameter_m is not None else None,
                "size_term": self.size_term, "models": [asdict(m) for m in self.models],
                "table_cells": self.table_cells, "table_cells_with_values": self.table_cells_with_values,
                "table_time": self.table_time, **self.machine}


def _evaluate(model, geometry, phi, phi_w, half_angle, outlet, particle_diameter):
    try:
        return flow.dimensionless(model, geometry, phi, phi_w, half_angle, outlet, particle_diameter)
    except NotApplicable:
        return None


def _median_seconds(call, repeats: int) -> float:
    samples = []
    for _ in range(repeats):
        flow.radial_field.cache_clear()
        tables.clear_caches()
        start = time.perf_counter()
        call()
        samples.append(time.perf_counter() - start)
    return statistics.median(samples)


def run(geometry: str = "cone", phi: float = 25.0, phi_w: float = 15.0, half_angles=(10.0, 20.0, 30.0),
        outlet: float | None = None, particle_diameter: float | None = None, points=None, repeats: int = 20,
        table_half_angles: str = "1:40:1", table_phi_ws: str = "0.5:12.5:0.5") -> DischargeBench:
    """Benchmark every model at the given conditions (degrees; metres) and time a 1,000-cell mcjs design table."""
    flow.check_inputs(geometry, phi, phi_w, half_angles[0])
    values = {m: tuple(_evaluate(m, geometry, phi, phi_w, t, outlet, particle_diameter) for t in half_angles)
              for m in flow.MODELS}
    benches = []
    for model in flow.MODELS:
        seconds = _median_seconds(
            lambda: _evaluate(model, geometry, phi, phi_w, half_angles[len(half_angles) // 2], outlet,
                              particle_diameter), repeats)
        difference = tuple(None if v is None or ref is None else (v - ref) / ref
                           for v, ref in zip(values[model], values["mcjs"]))
        score = None
        if points:
            score = measured.score(model, lambda t, m=model: flow.dimensionless(m, geometry, phi, phi_w, t, outlet,
                                                                              particle_diameter), points).to_dict()
        benches.append(ModelBench(model, seconds, values[model], difference, score))
    flow.radial_field.cache_clear()
    tables.clear_caches()
    start = time.perf_counter()
    table = tables.discharge_table(tables.parse_range("half_angle", table_half_angles),
                                   tables.parse_range("phi_w", table_phi_ws), phi, "mcjs", geometry)
    table_seconds = time.perf_counter() - start
    cells = len(table.rows) * len(table.columns)
    filled = sum(v is not None for row in table.values for v in row)
    return DischargeBench(geometry, phi, phi_w, tuple(half_angles), outlet, particle_diameter,
                          tuple(benches), cells, filled, table_seconds, machine())


def format_markdown(result: DischargeBench) -> str:
    """The docs' table: V/√(g d_o) of every model at the bench's half-angles (— where a model does not apply)."""
    names = {"mcjs": "mcjs", "hourglass": "hour-glass", "johanson": "Johanson", "beverloo": "Beverloo"}
    lines = ["| θ_w | " + " | ".join(names[b.model] for b in result.models) + " |",
             "|---|" + "---|" * len(result.models)]
    for i, t in enumerate(result.half_angles_deg):
        cells = []
        for b in result.models:
            v, d = b.values[i], b.difference_from_mcjs[i]
            cells.append("—" if v is None else f"{v:.3f}" if b.model == "mcjs" or d is None else
                         f"{v:.3f} ({100 * d:+.0f}%)")
        lines.append(f"| {t:g}° | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def format_bench(result: DischargeBench) -> str:
    """Text table of a DischargeBench (`hopper bench discharge`)."""
    angles = result.half_angles_deg
    head = " ".join(f"{'θ_w=' + format(t, 'g') + '°':>16}" for t in angles)
    lines = [
        f"{result.geometry}, φ = {result.phi_deg:g}°, φ_w = {result.phi_w_deg:g}°, outlet "
        + ("not given" if result.outlet_m is None else f"{result.outlet_m:g} m")
        + f"; {'V/√(g D)' if result.geometry == 'cone' else 'V/√(g B)'} and (difference from mcjs)",
        f"size term: {result.size_term}",
        f"{'model':<10} {'time/eval':>11} {head}",
    ]
    for b in result.models:
        cells = []
        for v, d in zip(b.values, b.difference_from_mcjs):
            change = "  (no mcjs)" if d is None else f"({100 * d:+5.0f}%)"
            cells.append(f"{'—':>16}" if v is None else f"{v:>7.4f} {change}".rjust(16))
        line = f"{b.model:<10} {1e3 * b.time_per_evaluation:>8.3f} ms {' '.join(cells)}"
        if b.score and b.score["rms_relative_error"] is not None:
            line += (f"   vs points: RMS {100 * b.score['rms_relative_error']:.1f}%, "
                     f"max {100 * b.score['max_relative_error']:.1f}%")
        lines.append(line)
    lines.append(f"mcjs design table: {result.table_cells} cells ({result.table_cells_with_values} with values) "
                 f"in {result.table_time:.2f} s")
    lines.append(measured_on(result.to_dict()))
    return "\n".join(lines)
