"""Kinematic model of funnel flow in a flat-bottomed bin (Nedderman & Tüzün 1979), solved with FiPy.

Model (docs/reference.md §7: the form [S], the equations [R], the solutions [D]). z is the height above the outlet plane,
x the horizontal distance from the centre line (r in the axisymmetric case), v ≥ 0 the *downward* velocity:

    plane (wedge):        ∂v/∂z = B ∂²v/∂x²                       on −W/2 < x < W/2
    axisymmetric (cone):  ∂v/∂z = B (1/r) ∂/∂r (r ∂v/∂r)          on 0 < r < D/2
    walls:                ∂v/∂x = 0 (no flow through the wall), so the flux Q = ∫ v dx (per unit depth) or
                          Q = ∫ 2π r v dr (m³/s) is the same at every height.

The height z plays the role of time: the solver marches upwards from the outlet plane z = 0.

Horizontal velocity [D]. Continuity for the velocity (u, −v) with z upwards reads ∂u/∂x = ∂v/∂z, and the
diffusion equation then gives u = +B ∂v/∂x (axisymmetric: u = +B ∂v/∂r, with u(0) = 0 by symmetry). Off the axis v
falls outwards, so u points towards the centre line and the flow converges on the outlet. The form u = −B ∂v/∂x
often quoted holds for the *upward* velocity component w = −v (u = −B ∂w/∂x): with v the downward speed it would
make the flow diverge and break continuity (docs/reference.md §7; tests/flow/test_kinematic.py checks continuity).

Outlet condition at z = 0, one of two `source`s:
* "orifice": v uniform over the outlet (Q/b over a slot of width b, Q/(π b²/4) over a circle of diameter b) and
  zero on the floor. The grid holds the exact cell averages, so it carries exactly Q.
* "point": the point sink of docs/reference.md §7 placed a depth z₀ below the outlet plane, so that v at z = 0 has the
  outlet's spread [D]: the uniform slot has second moment b²/12 and the Gaussian 2Bz₀, so z₀ = b²/(24B); the uniform
  disc has ⟨r²⟩ = b²/8 and the Gaussian 4Bz₀, so z₀ = b²/(32B). In an unbounded bin diffusion conserves the flux
  and adds 2Bz (plane) or 4Bz (axisymmetric) to these moments, so the two sources keep the same flux, centre and
  spread at every height and differ only in higher moments, whose relative weight falls as the profile widens.

Exact reference [D]: with zero-flux walls the solution is a cosine series (plane, k_n = nπ/W) or a Fourier-Bessel
series (axisymmetric, λ_n = j₁,ₙ/R with J₁(j₁,ₙ) = 0) in which mode n decays as exp(−B k_n² z). The series is summed
in closed form over each cell (cell averages), for either source, and gives the accuracy diagnostics.

Numerics: FiPy (Grid1D on [−W/2, W/2], CylindricalGrid1D on [0, R]) discretises TransientTerm == DiffusionTerm with
its default zero-flux faces. `scheme`: "implicit" (backward Euler, first order in z, keeps v ≥ 0 for any step) or
"crank-nicolson" (second order, started with four backward-Euler half steps over the first two steps — Rannacher
1984, Numer. Math. 43, 309–327 [R] — to damp the grid-scale modes of the discontinuous orifice profile). No linear
scheme of order above one keeps v ≥ 0 for every step size (Bolley & Crouzeix 1978, RAIRO Anal. Numér. 12, 237–245
[R]), so `min_velocity_ratio` reports any undershoot. `solver`: "factorised" takes FiPy's matrices once and reuses
their sparse LU factorisation (B and the step are constant, so the matrix is too); "fipy" calls FiPy's
`eq.solve` at every step (LinearLUSolver). Both give the same numbers to round-off; the first is much faster.
"""
import math
import time
from dataclasses import dataclass

import numpy as np
from scipy.sparse import diags
from scipy.sparse.linalg import splu
from scipy.special import erf, j0, j1, jn_zeros

from hopper import validation
from hopper.flow import KINEMATIC_SCHEMES, KINEMATIC_SOURCES
from hopper.errors import InvalidInput

MODEL = "kinematic model (Nedderman & Tüzün 1979, Powder Technol. 22, 243-253)"
SOURCES, SCHEMES = KINEMATIC_SOURCES, KINEMATIC_SCHEMES
SOLVERS = ("factorised", "fipy")

SERIES_DECAY = 40.0
"""The exact series is cut where the next mode has decayed by at least e^−40 ≈ 4e−18 (a numerical tolerance)."""

REFERENCE_HEIGHTS = 41
"""Of the heights z_m[round(j·steps/40)], j = 0..40, those with z ≥ REFERENCE_FLOOR·H are checked against the
series (from the top down, within SERIES_BUDGET)."""

SERIES_BUDGET = 2**22
"""Cell × mode evaluations the accuracy check may spend (≈ 0.5 s for the Bessel series): heights are checked from
the top down, where the series is shortest, until the next one would exceed it."""

SERIES_CHUNK = 2048
"""Modes summed at a time, which bounds the memory of the series to cells × 2048 numbers."""

REFERENCE_FLOOR = 0.1
"""`reference_error_field` is taken over z ≥ 0.1 H: just above an orifice (a discontinuous start) every marching
scheme has an O(1) local error (it smooths the profile's corners), which is not a measure of the solution above."""

GRID_TOLERANCE = 0.05
"""The largest `reference_error_field` (of max v) a result carries without a caveat that the grid does not resolve
it (a choice): the default 200 × 200 grid gives 5e-4 to 1.2e-3 on the command's defaults, 50 × 50 about 0.017, and
the error grows past 0.05 only on grids that leave the outlet or the flowing zone a few cells."""

MIN_CONTACT_STEPS = 10
"""The wall-contact height is interpolated between grid heights; one found within the first MIN_CONTACT_STEPS
z-steps above the outlet is not resolved by the grid and is not given (a convention: the interpolation across
coarser steps moved a 0.195 m contact to 0.043 m, a factor 4.5, with --height 100)."""


def _choice(name: str, value: str, allowed: tuple[str, ...]) -> str:
    if value not in allowed:
        raise InvalidInput(f"{name} must be one of {', '.join(allowed)}, got {value!r}")
    return value


MAX_GRID_POINTS = 10_000_000
"""The most cells × heights a solve may hold (each field array is then 80 MB): about a minute of marching."""


def _count(name: str, value: int, lo: int, hi: int = 100_000) -> int:
    return validation.count(name, int(value) if isinstance(value, np.integer) else value, lo, hi)


def virtual_origin(geometry: str, outlet: float, b_coefficient: float) -> float:
    """Depth z₀ (m) below the outlet plane of the point sink with the outlet's spread: b²/(24B) for a slot of width
    b, b²/(32B) for a circle of diameter b (second-moment match, see the module docstring [D])."""
    return outlet**2 / ((24.0 if validation.geometry(geometry) == "wedge" else 32.0) * b_coefficient)


def point_sink_velocity(geometry: str, x, z, b_coefficient: float, flow_rate: float = 1.0) -> np.ndarray:
    """Downward velocity of a point sink at the origin in unbounded material (docs/reference.md §7 [D]), m/s:

        plane:        v = Q / sqrt(4πBz) · exp(−x²/(4Bz))      Q in m²/s (per unit depth)
        axisymmetric: v = Q / (4πBz)     · exp(−r²/(4Bz))      Q in m³/s

    x (or r) and z > 0 in metres, B in metres."""
    x, z = np.asarray(x, dtype=float), np.asarray(z, dtype=float)
    spread = 4.0 * b_coefficient * z
    scale = np.sqrt(math.pi * spread) if validation.geometry(geometry) == "wedge" else math.pi * spread
    return flow_rate / scale * np.exp(-x**2 / spread)


def point_sink_cell_average(geometry: str, faces, z: float, b_coefficient: float, flow_rate: float = 1.0):
    """Exact cell averages of point_sink_velocity between consecutive `faces` (plane: length mean; axisymmetric:
    area mean over the annulus), m/s. Plane: Q [erf(x/s)]/(2Δx); axisymmetric: Q [−exp(−r²/s²)]/(π Δ(r²)), s² = 4Bz."""
    faces = np.asarray(faces, dtype=float)
    s2 = 4.0 * b_coefficient * z
    if validation.geometry(geometry) == "wedge":
        return flow_rate * np.diff(erf(faces / math.sqrt(s2))) / (2.0 * np.diff(faces))
    return flow_rate * np.diff(-np.exp(-faces**2 / s2)) / (math.pi * np.diff(faces**2))


def _fipy():
    """FiPy, imported on first use (it takes a few tenths of a second, which no other command should pay)."""
    import fipy

    return fipy


class _Geometry:
    """Everything that differs between the plane and the axisymmetric problem: the FiPy mesh, the weight that
    turns cell values into flux, and the eigenfunctions of the exact series."""

    def __init__(self, geometry: str, bin_width: float, cells: int):
        fipy = _fipy()
        self.plane = geometry == "wedge"
        if self.plane:
            self.extent = bin_width  # W: the grid spans −W/2 .. W/2
            self.mesh = fipy.Grid1D(nx=cells, dx=bin_width / cells) + ((-bin_width / 2.0,),)
        else:
            self.extent = bin_width / 2.0  # R
            self.mesh = fipy.CylindricalGrid1D(nr=cells, dr=self.extent / cells)
        self.faces = np.asarray(self.mesh.faceCenters.value[0], dtype=float)
        self.centres = np.asarray(self.mesh.cellCenters.value[0], dtype=float)
        self.volumes = np.asarray(self.mesh.cellVolumes, dtype=float)  # plane: Δx; FiPy cylindrical: r Δr
        self.flux_weight = self.volumes * (1.0 if self.plane else 2.0 * math.pi)  # flux = Σ weight · v

    def outlet_average(self, outlet: float) -> np.ndarray:
        """Cell averages of the uniform outlet velocity per unit flux (1/m plane, 1/m² axisymmetric)."""
        lo, hi = self.faces[:-1], self.faces[1:]
        if self.plane:
            half = outlet / 2.0
            overlap = np.clip(np.minimum(hi, half) - np.maximum(lo, -half), 0.0, None)
            return overlap / (hi - lo) / outlet
        a2 = (outlet / 2.0) ** 2
        overlap = np.minimum(hi**2, a2) - np.minimum(lo**2, a2)
        return overlap / (hi**2 - lo**2) / (math.pi * a2)

    def wavenumbers(self, terms: int) -> np.ndarray:
        """k_0 = 0, then nπ/W (plane) or j₁,ₙ/R (axisymmetric), 1/m."""
        if self.plane:
            return np.arange(terms + 1) * math.pi / self.extent
        return np.concatenate([[0.0], jn_zeros(1, terms) / self.extent]) if terms else np.zeros(1)

    def coefficients(self, k: np.ndarray, source: str, outlet: float) -> np.ndarray:
        """Series coefficients per unit flux at the source (z = 0 for the orifice, z = −z₀ for the point)."""
        c = np.empty_like(k)
        if self.plane:
            w = self.extent
            c[0] = 1.0 / w
            kn = k[1:]
            if source == "point":
                c[1:] = 2.0 / w * np.cos(kn * w / 2.0)
            else:
                c[1:] = 4.0 / (w * outlet * kn) * np.cos(kn * w / 2.0) * np.sin(kn * outlet / 2.0)
            return c
        r = self.extent
        c[0] = 1.0 / (math.pi * r**2)
        kn = k[1:]
        norm = r**2 / 2.0 * j0(kn * r) ** 2  # ∫₀^R J₀(λr)² r dr when J₁(λR) = 0
        if source == "point":
            c[1:] = 1.0 / (2.0 * math.pi) / norm
        else:
            a = outlet / 2.0
            c[1:] = a * j1(kn * a) / kn / (math.pi * a**2) / norm
        return c

    def mode_cell_averages(self, k: np.ndarray) -> np.ndarray:
        """(cells, modes) cell averages of the eigenfunctions cos(k(x + W/2)) or J₀(λr) (1 for k = 0)."""
        lo, hi = self.faces[:-1, None], self.faces[1:, None]
        kn = np.where(k == 0.0, 1.0, k)[None, :]  # k = 0 (the plug mode) is filled in below
        if self.plane:
            w = self.extent
            body = (np.sin(kn * (hi + w / 2.0)) - np.sin(kn * (lo + w / 2.0))) / (kn * (hi - lo))
        else:
            body = (hi * j1(kn * hi) - lo * j1(kn * lo)) / kn / ((hi**2 - lo**2) / 2.0)
        return np.where(k[None, :] == 0.0, 1.0, body)


def _series_terms(geo: _Geometry, b_coefficient: float, z_eff: float) -> int:
    """Modes needed so that the first one left out has decayed by e^−SERIES_DECAY at z_eff > 0."""
    k_needed = math.sqrt(SERIES_DECAY / (b_coefficient * z_eff))
    spacing = math.pi / geo.extent  # plane k_n = nπ/W; Bessel zeros j₁,ₙ ≈ (n + 1/4)π, so λ_n spacing ≈ π/R
    return int(math.ceil(k_needed / spacing)) + 2


def _exact_cell_averages(geo: _Geometry, source: str, outlet: float, b_coefficient: float, z: float,
                        z0: float) -> tuple[np.ndarray, int]:
    """Exact cell averages of v/Q at height z (series, module docstring), and the number of modes used."""
    z_eff = z + (z0 if source == "point" else 0.0)
    if z_eff == 0.0:
        return geo.outlet_average(outlet), 0
    terms = _series_terms(geo, b_coefficient, z_eff)
    k = geo.wavenumbers(terms)
    weights = geo.coefficients(k, source, outlet) * np.exp(-b_coefficient * k**2 * z_eff)
    total = np.zeros(geo.centres.size)
    for lo in range(0, k.size, SERIES_CHUNK):
        total += geo.mode_cell_averages(k[lo:lo + SERIES_CHUNK]) @ weights[lo:lo + SERIES_CHUNK]
    return total, terms


def _step_plan(scheme: str, steps: int, dz: float) -> list[tuple[float, float, bool]]:
    """Sub-steps (h, θ, store-after) of the θ-scheme: θ = 1 backward Euler, θ = 1/2 Crank–Nicolson after a
    Rannacher start (the first min(2, steps) steps as twice as many backward-Euler half steps)."""
    if scheme == "implicit":
        return [(dz, 1.0, True)] * steps
    start = min(2, steps)
    return [(dz / 2.0, 1.0, i % 2 == 1) for i in range(2 * start)] + [(dz, 0.5, True)] * (steps - start)


def _march(geo: _Geometry, v0: np.ndarray, b_coefficient: float, plan, solver: str) -> np.ndarray:
    """Solve with FiPy along `plan`; returns the stored rows (z = 0 first). Zero-flux walls are FiPy's default."""
    fipy = _fipy()
    rows = [v0]
    if solver == "fipy":
        var = fipy.CellVariable(mesh=geo.mesh, value=v0, hasOld=True)
        lu = fipy.LinearLUSolver()
        for h, theta, store in plan:
            diffusion = fipy.DiffusionTerm(coeff=theta * b_coefficient)
            if theta < 1.0:
                diffusion = diffusion + fipy.ExplicitDiffusionTerm(coeff=(1.0 - theta) * b_coefficient)
            eq = fipy.TransientTerm() == diffusion
            var.updateOld()
            eq.solve(var=var, dt=h, solver=lu)
            if store:
                rows.append(np.array(var.value, dtype=float))
        return np.array(rows)
    systems = {}
    for h, theta in sorted({(h, t) for h, t, _ in plan}):
        # FiPy assembles M = V/h − θL (L: its zero-flux diffusion operator, V: cell volumes), once per (h, θ).
        eq = fipy.TransientTerm() == fipy.DiffusionTerm(coeff=theta * b_coefficient)
        eq.cacheMatrix()
        eq.sweep(var=fipy.CellVariable(mesh=geo.mesh, value=v0), dt=h)
        matrix = eq.matrix.matrix.tocsc()
        # the explicit half of Crank–Nicolson: (1−θ)L = ((1−θ)/θ)(V/h − M)
        explicit = None if theta == 1.0 else ((1.0 - theta) / theta) * (diags(geo.volumes / h) - matrix)
        systems[h, theta] = (splu(matrix), geo.volumes / h, explicit)
    v = v0.copy()
    for h, theta, store in plan:
        lu, mass, explicit = systems[h, theta]
        rhs = mass * v if explicit is None else mass * v + explicit @ v
        v = lu.solve(rhs)
        if store:
            rows.append(v)
    return np.array(rows)


@dataclass(frozen=True)
class KinematicDiagnostics:
    """How well and how fast the march went.

    flux_drift: max over z of |Q(z) − Q|/Q (conservation; zero-flux walls make it round-off).
    min_velocity_ratio: min v / max v over the field (below zero only by round-off, or by a Crank–Nicolson undershoot).
    symmetry_error: plane only, max |v(x) − v(−x)| / max v (0 for the axisymmetric grid, symmetric by construction).
    reference_error_top: max |v − v_exact| / max v_exact at z = H (cell averages; exact series, module docstring).
    reference_error_field: the same, maximised over the checked heights (z ≥ REFERENCE_FLOOR·H, within
    SERIES_BUDGET). Both are None when the series at the top alone would exceed the budget, or `reference` is off.
    reference_terms: most series modes used; reference_heights: how many heights were checked.
    outlet_cells: the outlet width over the cell width (below about 2 the outlet is barely resolved).
    solve_seconds: FiPy assembly and the march; reference_seconds: the series.
    """

    flux_drift: float
    min_velocity_ratio: float
    symmetry_error: float
    reference_error_top: float | None
    reference_error_field: float | None
    reference_terms: int
    reference_heights: int
    outlet_cells: float
    solve_seconds: float
    reference_seconds: float


@dataclass(frozen=True)
class KinematicFlow:
    """Velocity field of the kinematic model in a flat-bottomed bin (SI units; see the module docstring).

    Arrays are indexed [height, cell]: `z_m` (steps + 1 heights above the outlet plane, z_m[0] = 0) by `x_m` (cell
    centres: −W/2..W/2 for the wedge, r in 0..R for the cone). `velocity_m_s` is the downward velocity v,
    `horizontal_velocity_m_s` is u = +B ∂v/∂x (positive along +x; negative on the x > 0 side: converging flow).
    With the default flow rate Q = 1 the velocities are v/Q (1/m plane, 1/m² axisymmetric).

    `streamlines_m[k, i]` is the distance from the centre line, at z_m[i], of the streamline that has the fraction
    `streamline_fractions[k]` of the flux between it and the centre line (plane: of the flux on its side).
    `stagnant_boundary_m[i]` is where v first falls below `stagnant_fraction` × the centre-line velocity, going out
    from the centre line (the wall position where it does not: `flowing_at_wall`); `wall_contact_height_m` is the
    lowest height at which the flowing zone reaches the wall, or None with `wall_contact_reason` (not below H, or
    within MIN_CONTACT_STEPS z-steps of the outlet, where the grid cannot place it).
    """

    geometry: str
    bin_width_m: float
    outlet_m: float
    height_m: float
    b_coefficient_m: float
    flow_rate: float
    source: str
    scheme: str
    solver: str
    cells: int
    steps: int
    stagnant_fraction: float
    virtual_origin_m: float
    x_m: np.ndarray
    z_m: np.ndarray
    velocity_m_s: np.ndarray
    horizontal_velocity_m_s: np.ndarray
    flux: np.ndarray
    centre_velocity_m_s: np.ndarray
    wall_velocity_m_s: np.ndarray
    stagnant_boundary_m: np.ndarray
    flowing_at_wall: np.ndarray
    wall_contact_height_m: float | None
    streamline_fractions: np.ndarray
    streamlines_m: np.ndarray
    diagnostics: KinematicDiagnostics
    model: str = MODEL
    wall_contact_reason: str | None = None

    @property
    def caveats(self) -> tuple[str, ...]:
        """Why the field may not be the model's solution: a grid whose field differs from the exact series by more
        than GRID_TOLERANCE of max v (the march did not converge on this grid), or the series not computed."""
        d = self.diagnostics
        if d.reference_error_field is None:
            return ("the field was not checked against the exact series (not asked for, or too long here): its "
                    "grid error is not known",)
        if d.reference_error_field > GRID_TOLERANCE:
            return (f"the grid does not resolve this case: the field differs from the exact series by "
                    f"{100 * d.reference_error_field:.3g} % of max v (more than {100 * GRID_TOLERANCE:g} %), "
                    f"with {d.outlet_cells:.3g} cells across the outlet; the velocities and the wall-contact height "
                    "are off by as much: use more --cells and --steps",)
        return ()

    @property
    def flow_rate_unit(self) -> str:
        """m²/s (per unit depth) for the wedge, m³/s for the cone."""
        return "m²/s" if self.geometry == "wedge" else "m³/s"

    @property
    def plug_velocity_m_s(self) -> float:
        """Uniform velocity far above the outlet, Q/W (wedge) or Q/(πD²/4) (cone)."""
        area = self.bin_width_m if self.geometry == "wedge" else math.pi * self.bin_width_m**2 / 4.0
        return self.flow_rate / area

    def to_dict(self, levels: int | None = None) -> dict:
        """Parameters, diagnostics and fields under the JSON vocabulary (hopper.units); `levels` (≥ 2) keeps that
        many evenly spaced heights (None: all). Velocities are in m/s, or per unit flow rate when Q = 1 was used
        (see `units`)."""
        rows = np.arange(self.z_m.size)
        if levels is not None:
            rows = np.unique(np.linspace(0, self.z_m.size - 1, _count("levels", levels, 2, self.z_m.size + 10**6))
                             .round().astype(int))
        d = self.diagnostics
        return {
            "model": self.model, "geometry": self.geometry,
            ("bin_diameter" if self.geometry == "cone" else "bin_width"): self.bin_width_m,
            "outlet": self.outlet_m, "height": self.height_m, "b_coefficient": self.b_coefficient_m,
            "flow_rate": self.flow_rate, "outlet_condition": self.source, "scheme": self.scheme,
            "solver": self.solver, "cells": self.cells, "steps": self.steps,
            "stagnant_fraction": self.stagnant_fraction, "virtual_origin": self.virtual_origin_m,
            "plug_velocity": self.plug_velocity_m_s, "wall_contact_height": self.wall_contact_height_m,
            "wall_contact_reason": self.wall_contact_reason, "caveats": list(self.caveats),
            "diagnostics": {"flux_drift": d.flux_drift, "min_velocity_ratio": d.min_velocity_ratio,
                            "symmetry_error": d.symmetry_error, "reference_error_top": d.reference_error_top,
                            "reference_error_field": d.reference_error_field, "reference_terms": d.reference_terms,
                            "reference_heights": d.reference_heights, "outlet_cells": d.outlet_cells,
                            "solve_time": d.solve_seconds, "reference_time": d.reference_seconds},
            "x": self.x_m, "z": self.z_m[rows],
            "velocity": self.velocity_m_s[rows], "horizontal_velocity": self.horizontal_velocity_m_s[rows],
            "flux": self.flux[rows], "centre_velocity": self.centre_velocity_m_s[rows],
            "wall_velocity": self.wall_velocity_m_s[rows], "stagnant_boundary": self.stagnant_boundary_m[rows],
            "flowing_at_wall": self.flowing_at_wall[rows], "streamline_fractions": self.streamline_fractions,
            "streamlines": self.streamlines_m[:, rows],
        }

    def units(self, per_unit_flow_rate: bool) -> dict:
        """The `units` of the velocity-like keys when the field is reported per unit flow rate (Q = 1)."""
        if not per_unit_flow_rate:
            return {"flow_rate": self.flow_rate_unit}
        per = "1/m" if self.geometry == "wedge" else "1/m²"
        return {key: per for key in ("plug_velocity", "velocity", "horizontal_velocity", "centre_velocity",
                                     "wall_velocity")} | {"flow_rate": "1", "flux": "1"}


def _axis_side(geo: _Geometry) -> np.ndarray:
    """Indices of the cells on the axis side x ≥ 0 (with an odd count, from the middle cell), outwards."""
    n = geo.centres.size
    return np.arange(n // 2 if geo.plane else 0, n)


def _centre_values(geo: _Geometry, v: np.ndarray) -> np.ndarray:
    """v on the centre line: v = a + b x² (v is even in x) through the two cells nearest it."""
    i, j = _axis_side(geo)[:2]
    s1, s2 = geo.centres[i] ** 2, geo.centres[j] ** 2
    return (v[:, i] * s2 - v[:, j] * s1) / (s2 - s1)


def _horizontal_velocity(geo: _Geometry, v: np.ndarray, b_coefficient: float) -> np.ndarray:
    """u = +B ∂v/∂x at the cell centres: the mean of the two face gradients, zero on the walls and the axis."""
    grad = np.zeros((v.shape[0], v.shape[1] + 1))
    grad[:, 1:-1] = np.diff(v, axis=1) / np.diff(geo.centres)
    return b_coefficient * 0.5 * (grad[:, 1:] + grad[:, :-1])


def _stagnant_boundary(geo: _Geometry, v: np.ndarray, centre: np.ndarray, fraction: float):
    """Distance from the centre line where v first drops below fraction × centre (linear between cells)."""
    side = _axis_side(geo)
    wall = geo.faces[-1]
    xs = np.concatenate([[0.0], geo.centres[side]])
    boundary, at_wall = np.full(v.shape[0], wall), np.ones(v.shape[0], dtype=bool)
    for row in range(v.shape[0]):
        vs = np.concatenate([[centre[row]], v[row, side]])
        below = np.nonzero(vs < fraction * centre[row])[0]
        if below.size:
            k = below[0]
            t = (fraction * centre[row] - vs[k - 1]) / (vs[k] - vs[k - 1])
            boundary[row], at_wall[row] = xs[k - 1] + t * (xs[k] - xs[k - 1]), False
    return boundary, at_wall


def _streamlines(geo: _Geometry, v: np.ndarray, flux: np.ndarray, fractions: np.ndarray) -> np.ndarray:
    """Positions (fraction, height) of the streamlines: contours of the stream function Ψ, the flux between the
    centre line and x (plane: Ψ = ∫₀ˣ v dx, axisymmetric Ψ = ∫₀ʳ 2πr v dr) [D]. Along u = B ∂v/∂x, w = −v,
    ∂Ψ/∂x = v and ∂Ψ/∂z = ∫ ∂v/∂z = u, so dΨ/dt = u v − v u = 0. Ψ is exactly linear in x (plane) or r² (axisymmetric)
    inside a cell, which is how it is interpolated."""
    cumulative = np.concatenate([np.zeros((v.shape[0], 1)), np.cumsum(v * geo.flux_weight, axis=1)], axis=1)
    if geo.plane:
        start = geo.faces.size // 2  # the face on the axis (even cell count) or the first one right of it (odd)
        share = (2.0 * cumulative[:, start:] - flux[:, None]) / flux[:, None]  # Ψ(−W/2 .. 0) = Q/2 by symmetry
        coord = geo.faces[start:].copy()
        if coord.size == geo.centres.size // 2 + 1:  # even: this face is the axis
            coord[0] = 0.0
        else:  # odd: the axis is the middle of a cell, where the share is 0
            coord = np.concatenate([[0.0], coord])
            share = np.concatenate([np.zeros((share.shape[0], 1)), share], axis=1)
    else:
        share, coord = cumulative / flux[:, None], geo.faces**2
    share = np.maximum.accumulate(np.clip(share, 0.0, 1.0), axis=1)  # monotone (v ≥ 0; guards round-off only)
    lines = np.array([[np.interp(f, row, coord) for row in share] for f in fractions])
    return lines if geo.plane else np.sqrt(lines)


def _wall_contact(z: np.ndarray, ratio: np.ndarray, fraction: float) -> float | None:
    """Lowest height where ratio = v_wall/v_centre reaches `fraction` (linear between heights), else None."""
    hit = np.nonzero(ratio >= fraction)[0]
    if not hit.size:
        return None
    k = hit[0]
    if k == 0:
        return float(z[0])
    t = (fraction - ratio[k - 1]) / (ratio[k] - ratio[k - 1])
    return float(z[k - 1] + t * (z[k] - z[k - 1]))


def _resolved_contact(z: np.ndarray, ratio: np.ndarray, fraction: float) -> tuple[float | None, str | None]:
    """The wall-contact height (m) if the grid resolves it, else None and why (see MIN_CONTACT_STEPS)."""
    contact = _wall_contact(z, ratio, fraction)
    dz = float(z[1] - z[0])
    if contact is None:
        return None, f"the flowing zone does not reach the wall below z = {z[-1]:g} m"
    if contact < MIN_CONTACT_STEPS * dz:
        return None, (f"the flowing zone meets the wall within {MIN_CONTACT_STEPS} z-steps of the outlet (about "
                      f"{contact:.2g} m, dz = {dz:.3g} m), where the grid cannot place it: use more steps or a "
                      "lower height")
    return contact, None


def check_inputs(geometry: str, bin_width: float, outlet: float, height: float, b_coefficient: float,
                 flow_rate: float) -> tuple[str, float, float, float, float, float]:
    """Validate the physical inputs (metres; Q in m²/s for the wedge, m³/s for the cone); returns them."""
    geometry = validation.geometry(geometry)
    bin_width = validation.length("bin_width", bin_width)
    outlet = validation.length("outlet", outlet)
    if outlet >= bin_width:
        raise InvalidInput(f"outlet = {outlet:g} m must be narrower than the bin (bin_width = {bin_width:g} m)")
    height = validation.length("height", height)
    b_coefficient = validation.length("b_coefficient", b_coefficient)
    flow_rate = validation.flow_rate(flow_rate)
    return geometry, bin_width, outlet, height, b_coefficient, flow_rate


def solve_kinematic(geometry: str, bin_width: float, outlet: float, height: float, b_coefficient: float,
                    flow_rate: float = 1.0, *, source: str = "orifice", scheme: str = "crank-nicolson",
                    solver: str = "factorised", cells: int = 200, steps: int = 200,
                    stagnant_fraction: float = 0.01, streamlines: int = 9, reference: bool = True) -> KinematicFlow:
    """March the kinematic model up a flat-bottomed bin from its centred outlet (module docstring).

    geometry: "wedge" (plane flow, slot of width `outlet` across a plane bin of width `bin_width`) or "cone"
    (axisymmetric: circular outlet of diameter `outlet` in a circular bin of diameter `bin_width`). height: how far above the outlet to march (m). b_coefficient: the kinematic
    constant B (m); docs/reference.md §7 recalls B ≈ 2–3 particle diameters [R], Choi et al. (2005) find it varies with
    height [S], so there is no default. flow_rate: Q (m²/s per unit depth, or m³/s); the field is linear in Q.
    cells: cells across the bin (wedge) or the radius (cone); steps: uniform z-steps. stagnant_fraction: the
    stagnant-zone boundary is where v < stagnant_fraction × centre-line v (a definition, not a literature value).
    streamlines: how many streamlines, at flux fractions k/(streamlines + 1). reference: compare with the exact
    series (costs a little time; `hopper bench kinematic` turns it off for timing).
    """
    geometry, bin_width, outlet, height, b_coefficient, flow_rate = check_inputs(
        geometry, bin_width, outlet, height, b_coefficient, flow_rate)
    source = _choice("source", source, SOURCES)
    scheme = _choice("scheme", scheme, SCHEMES)
    solver = _choice("solver", solver, SOLVERS)
    cells = _count("cells", cells, 4)
    steps = _count("steps", steps, 1)
    if cells * (steps + 1) > MAX_GRID_POINTS:
        raise InvalidInput(f"cells × (steps + 1) = {cells * (steps + 1):,} is more than {MAX_GRID_POINTS:,} grid "
                           "points: use fewer cells or steps")
    stagnant_fraction = validation.in_open_range("stagnant_fraction", stagnant_fraction, 0.0, 1.0)
    streamlines = _count("streamlines", streamlines, 0)

    _fipy()  # import before the clock starts: solve_seconds measures the solve
    started = time.perf_counter()
    geo = _Geometry(geometry, bin_width, cells)
    z0 = virtual_origin(geometry, outlet, b_coefficient) if source == "point" else 0.0
    v0, _ = _exact_cell_averages(geo, source, outlet, b_coefficient, 0.0, z0)
    dz = height / steps
    v = flow_rate * _march(geo, v0, b_coefficient, _step_plan(scheme, steps, dz), solver)
    solve_seconds = time.perf_counter() - started
    z = dz * np.arange(steps + 1)

    flux = v @ geo.flux_weight
    centre = _centre_values(geo, v)
    wall_v = v[:, -1]
    boundary, at_wall = _stagnant_boundary(geo, v, centre, stagnant_fraction)
    contact, contact_reason = _resolved_contact(z, wall_v / centre, stagnant_fraction)
    fractions = np.arange(1, streamlines + 1) / (streamlines + 1)

    started = time.perf_counter()
    error_top = error_field = None
    terms = checked = 0
    if reference:
        rows = np.unique(np.linspace(0, steps, min(steps + 1, REFERENCE_HEIGHTS)).round().astype(int))
        errors, spent = [], 0
        for row in rows[z[rows] >= REFERENCE_FLOOR * height][::-1]:
            spent += cells * _series_terms(geo, b_coefficient, z[row] + z0)  # z0 = 0 for the orifice
            if spent > SERIES_BUDGET:
                break
            exact, n = _exact_cell_averages(geo, source, outlet, b_coefficient, z[row], z0)
            terms = max(terms, n)
            errors.append(np.max(np.abs(v[row] - flow_rate * exact)) / (flow_rate * np.max(exact)))
        if errors:
            error_top, error_field, checked = float(errors[0]), float(np.max(errors)), len(errors)
    reference_seconds = time.perf_counter() - started

    diagnostics = KinematicDiagnostics(
        flux_drift=float(np.max(np.abs(flux - flow_rate)) / flow_rate),
        min_velocity_ratio=float(np.min(v) / np.max(v)),
        symmetry_error=float(np.max(np.abs(v - v[:, ::-1])) / np.max(v)) if geo.plane else 0.0,
        reference_error_top=error_top, reference_error_field=error_field, reference_terms=terms,
        reference_heights=checked, outlet_cells=outlet / (geo.faces[1] - geo.faces[0]),
        solve_seconds=solve_seconds, reference_seconds=reference_seconds,
    )
    return KinematicFlow(
        geometry=geometry, bin_width_m=bin_width, outlet_m=outlet, height_m=height, b_coefficient_m=b_coefficient,
        flow_rate=flow_rate, source=source, scheme=scheme, solver=solver, cells=cells, steps=steps,
        stagnant_fraction=stagnant_fraction, virtual_origin_m=z0, x_m=geo.centres, z_m=z, velocity_m_s=v,
        horizontal_velocity_m_s=_horizontal_velocity(geo, v, b_coefficient), flux=flux,
        centre_velocity_m_s=centre, wall_velocity_m_s=wall_v, stagnant_boundary_m=boundary, flowing_at_wall=at_wall,
        wall_contact_height_m=contact, wall_contact_reason=contact_reason,
        streamline_fractions=fractions, streamlines_m=_streamlines(geo, v, flux, fractions),
        diagnostics=diagnostics,
    )


def _velocity_unit(flow: KinematicFlow, normalised: bool) -> str:
    """The unit of the velocities printed: m/s, or v/Q per m (wedge) or m² (cone) when Q = 1."""
    if not normalised:
        return "m/s"
    return "1/m, v/Q" if flow.geometry == "wedge" else "1/m², v/Q"


def format_kinematic(flow: KinematicFlow, rows: int, normalised: bool) -> str:
    """The solution for people (`hopper kinematic`): the case, the plug velocity, where the flowing zone meets the
    wall, a table of `rows` heights (centre and wall velocity, stagnant boundary, inward velocity) and the accuracy
    and time; `normalised`: velocities as v/Q (Q = 1). --json gives the fields."""
    d = flow.diagnostics
    unit = _velocity_unit(flow, normalised)
    across = "x" if flow.geometry == "wedge" else "r"
    inward = np.max(-flow.horizontal_velocity_m_s * np.sign(flow.x_m), axis=1)
    q = "Q = 1 (velocities are v/Q)" if normalised else f"Q = {flow.flow_rate:g} {flow.flow_rate_unit}"
    contact = (f"z = {flow.wall_contact_height_m:.4g} m" if flow.wall_contact_height_m is not None
               else f"— ({flow.wall_contact_reason})")
    error = ("not computed (the series would be too long)" if d.reference_error_top is None else
             f"{d.reference_error_top:.2e} at the top, {d.reference_error_field:.2e} max over z ≥ 0.1 H")
    lines = [
        f"{flow.model}: {flow.geometry}, bin {flow.bin_width_m:g} m, outlet {flow.outlet_m:g} m, "
        f"B = {flow.b_coefficient_m:g} m, {q}",
        f"outlet condition {flow.source}" + (f" (virtual origin {flow.virtual_origin_m:.4g} m below the outlet)"
                                             if flow.source == "point" else "")
        + f"; {flow.scheme}, {flow.cells} cells x {flow.steps} steps ({d.outlet_cells:.3g} cells across the outlet)",
        f"plug velocity far above the outlet: {flow.plug_velocity_m_s:.6g} {unit}",
        f"flowing zone (v ≥ {flow.stagnant_fraction:g} v_centre) reaches the wall at {contact}",
        "",
        f"{'z_m':>8} {'v_centre':>12} {'v_wall':>12} {'v_wall/v_c':>10} {'stagnant_' + across + '_m':>14} "
        f"{'max_inward_u':>12}",
    ]
    for i in np.unique(np.linspace(0, flow.steps, rows).round().astype(int)):
        boundary = "wall" if flow.flowing_at_wall[i] else f"{flow.stagnant_boundary_m[i]:.4f}"
        u = "-" if i == 0 and flow.source == "orifice" else f"{inward[i]:.4g}"  # the outlet's edge is a jump in v
        lines.append(f"{flow.z_m[i]:8.4f} {flow.centre_velocity_m_s[i]:12.6g} {flow.wall_velocity_m_s[i]:12.6g} "
                     f"{flow.wall_velocity_m_s[i] / flow.centre_velocity_m_s[i]:10.4f} {boundary:>14} {u:>12}")
    lines += [
        "",
        f"velocities in {unit}; u = +B dv/d{across} points to the centre line (converging flow)",
        f"accuracy: flux drift {d.flux_drift:.1e}, min v/max v {d.min_velocity_ratio:.1e}, error vs the exact "
        f"series {error}",
        f"time: solve {d.solve_seconds * 1e3:.1f} ms, reference {d.reference_seconds * 1e3:.1f} ms; "
        "--json gives the fields",
        *(f"caveat: {c}" for c in flow.caveats),
    ]
    return "\n".join(lines)
