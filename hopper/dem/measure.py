"""Measurements on a discharging hopper: discharge rate over a steady window with a block error estimate,
time-averaged velocity and solid-fraction fields on a (radial, height) grid, the flow pattern, Beverloo's range.

Radial coordinate: √(x² + y²) in a cone, |x| in a wedge (2D discs, or 3D spheres in a slot hopper: the wedge is
folded about its mid-plane, the fields of a 3D wedge averaged over its depth y). Heights are above the outlet. In
2D "volume" is area per unit depth and mass is per unit depth. `depth` says the geometry: None for a cone, else the
depth the plane-flow areas are taken over (a 3D wedge's hopper.depth; 1 m in 2D, per metre of depth).

Flow pattern metric R, the mass-flow index MFI = mean speed at the wall / mean speed on the axis at the same height
(Johanson's; docs/reference.md §14.1): R = ⟨|v|⟩_wall / ⟨|v|⟩_centre, the mass-weighted mean speed of the
particles whose centres lie within `band` (horizontally) of the wall, over that of the particles within `band` of
the axis, in each of N_SLABS equal height slabs between SLAB_LO·H and SLAB_HI·H of the converging section (height H;
for a flat-bottomed bin H = (width − outlet)/2, see Scene.section) where the axis moves down, averaged over the
slabs, time-averaged over the steady window. Funnel flow has a stagnant layer on the wall (R ≈ 0); in mass flow
everything moves (R of order one; for a uniform radial flow cos²θ_w in a cone, cos θ_w in a wedge). The flow is called "mass" when R ≥
mass_flow_threshold (scene key measure.mass_flow_threshold, default MASS_FLOW_INDEX_THRESHOLD = 0.3) and "funnel"
otherwise. Its standard error (`metric_error`) comes from the steady window cut into measure.blocks consecutive
blocks, as for the discharge rate.
"""
from __future__ import annotations

import math

import numba as nb
import numpy as np

from hopper.dem.cells import image
from hopper.dem.walls import wall_distance
from hopper.flow import correlations

N_SLABS = 6
#: per slab: wall Σ m, wall Σ m|v|, centre Σ m, centre Σ m|v|, centre Σ m v_h (sample)
SLAB_SLOTS = 5
SLAB_LO, SLAB_HI = 0.2, 0.8
EPOCH = 0.05  # field accumulators are kept per 5 % of the initial contents discharged, then summed over the window

#: mass flow when the mass-flow index is at least 0.3: the criterion attributed to Johanson [R]; read only in a
#: secondary summary of Zheng & Yu 2015 (Chem. Eng. Sci. 129, 49-57) [C]. Ketterhagen et al. 2009 (Powder Technol.
#: 195, 1-10) classify DEM runs with such an index [S, abstract], its cut-offs unread. docs/reference.md §14.1
MASS_FLOW_INDEX_THRESHOLD = 0.3

#: Beverloo's k "usually ranges from 1.0–1.5 for spherical particles" (Mathews & Wu 2016, Powder Technol. 293:
#: 3-14; docs/reference.md §4.1); the coefficients C = 0.58 (circle) and C_slot = 1.03 (slot) live in
#: hopper.flow.correlations with their sources.
BEVERLOO_K_RANGE = (1.0, 1.5)

#: how a discharge ended (Simulation) and what became of the rate (discharge_rate): the `status` of a result
MEASURED, CLOGGED, STALLED, WINDOW_NOT_REACHED, TOO_FEW_SAMPLES = (
    "measured", "clogged", "stalled", "window not reached", "too few samples")


def section_area(half_width, depth: float | None):
    """Horizontal cross-section of a hopper of wall radius (or half-width) r (m): π r² in a cone (depth None), 2 r
    depth in plane flow (m², or m²/m = m per metre of depth in 2D, depth = 1)."""
    return np.pi * half_width**2 if depth is None else 2.0 * half_width * depth


def beverloo(plane: bool, bulk_density: float, gravity: float, outlet: float, diameter: float, k: float,
             half_angle: float = math.pi / 2) -> dict:
    """Beverloo's discharge rate (docs/reference.md §4.1-4.2), from hopper.flow.correlations.beverloo.

    Cone (plane False), circular orifice of diameter D: W = C ρ_b √g (D − k d)^{5/2} F (kg/s), C = 0.58.
    Plane flow (a wedge), slot of width B, per unit length: W = C_slot ρ_b √g (B − k d)^{3/2} F (kg/s per m),
    C_slot = 1.03; this is the slot form W = C ρ_b √g (l − k d)(B − k d)^{3/2} divided by its length l with l ≫ k d.
    For discs ρ_b is the disc material density times the areal solid fraction, so that ρ_b × area is the mass per
    unit depth.
    F is the Rose–Tanaka hopper factor for the half-angle (radians; F = 1 for a flat bottom, π/2, the default),
    with the stagnant-zone angle φ_d = 45° of Mathews et al. (2013).

    Returns {"model", "coefficient", "k", "rose_tanaka", "stagnant_angle", "bulk_density", "mass_flow_rate",
    "applies", "reason"} (the C, φ_d in degrees and ρ_b it used): mass_flow_rate None, applies False and the reason
    where the outlet is not wider than k d (Beverloo predicts no flow there).
    """
    m = 0 if plane else 1
    rose_tanaka = half_angle != math.pi / 2
    out = {"model": "beverloo", "coefficient": correlations.BEVERLOO_C_SLOT if plane else
           correlations.BEVERLOO_C_CIRCULAR, "k": k, "rose_tanaka": rose_tanaka,
           "stagnant_angle": correlations.ROSE_TANAKA_STAGNANT_ANGLE_DEG if rose_tanaka else None,
           "bulk_density": bulk_density, "mass_flow_rate": None, "applies": False, "reason": None}
    try:
        v = correlations.beverloo(m, half_angle, outlet, diameter, k)
    except correlations.NotApplicable as exc:
        out["reason"] = str(exc)
        return out
    area = outlet if plane else math.pi * outlet**2 / 4
    out.update(mass_flow_rate=bulk_density * area * v * math.sqrt(gravity * outlet), applies=True)
    return out


def discharge_rate(t: np.ndarray, m: np.ndarray, m0: float, window: tuple[float, float], blocks: int,
                   ended: str = WINDOW_NOT_REACHED) -> dict:
    """Mass flow rate over the steady window of a cumulative discharged-mass series m(t).

    The window runs from the first sample with m ≥ window[0]·m0 to the first with m ≥ window[1]·m0. Rate = Δm/Δt
    over the window. Error = standard error of the mean of the rates of `blocks` equal consecutive sub-windows
    (std/√B, ddof = 1), which includes the flow's own fluctuations.

    A rate is measured only over a whole window of at least 3 samples. Otherwise rate and error are None and
    `status` says why: the discharge did not reach the window's end (`ended` tells how the run stopped: CLOGGED,
    STALLED, or WINDOW_NOT_REACHED when it ran out of time), or TOO_FEW_SAMPLES. Returns {"rate", "error",
    "t_start", "t_end", "blocks", "status", "reason"}.
    """
    t = np.asarray(t, float)
    m = np.asarray(m, float)
    w0, w1 = window
    out = {"rate": None, "error": None, "t_start": None, "t_end": None, "blocks": 0, "status": MEASURED,
           "reason": None}
    reached = float(np.max(m)) / m0 if len(m) else 0.0
    hit = np.nonzero(m >= w1 * m0)[0]
    if not len(hit):
        out["status"] = ended
        out["reason"] = (f"the discharge reached {reached:.1%} of the contents, short of the steady window's end "
                         f"({w1:.0%}): " + {
                             CLOGGED: "the outlet clogged (nothing left it for a long time, with particles at rest "
                                      "over it)",
                             STALLED: "the flow stopped (nothing left the outlet for a long time; what remains rests "
                                      "away from it)",
                         }.get(ended, "the run ended first (run.discharge_time or run.discharge_steps)"))
        return out
    i1 = int(hit[0])
    i0 = int(np.argmax(m >= w0 * m0))
    if i1 - i0 < 2:
        out["status"] = TOO_FEW_SAMPLES
        out["reason"] = (f"the steady window holds {i1 - i0 + 1} samples, at least 3 are needed: lower "
                         "run.chunk_steps (one sample per chunk)")
        return out
    out["t_start"], out["t_end"] = float(t[i0]), float(t[i1])
    out["rate"] = float((m[i1] - m[i0]) / (t[i1] - t[i0]))
    edges = np.unique(np.linspace(i0, i1, min(blocks, i1 - i0) + 1).round().astype(int))
    rates = [(m[b] - m[a]) / (t[b] - t[a]) for a, b in zip(edges[:-1], edges[1:])]
    out["error"] = float(np.std(rates, ddof=1) / math.sqrt(len(rates)))
    out["blocks"] = len(rates)
    out["reason"] = (f"steady window {w0:.0%}-{w1:.0%} of the contents discharged ({i1 - i0 + 1} samples), error "
                     f"from {len(rates)} blocks")
    return out


def layout_size(nr: float, nh: float) -> float:
    """Length of a field accumulator for nr × nh bins (see sample)."""
    return nr * nh * 4 + N_SLABS * SLAB_SLOTS + 1


def field_layout(dim: int, cell: float, r_max: float, h_max: float) -> dict:
    nr = max(1, int(math.ceil(r_max / cell)))
    nh = max(1, int(math.ceil(h_max / cell)))
    return {"nr": nr, "nh": nh, "cell": cell, "size": int(layout_size(nr, nh))}


@nb.njit(cache=True, fastmath=True)
def sample(x, v, rad, mass, active, dim, plane, cell, nr, nh, r0, tan_t, height, band, acc):
    """Add one instant to the accumulator acc (see field_layout): per bin Σ volume, Σ m, Σ m v_r, Σ m v_h; per slab
    wall and centre Σ m and Σ m |v| (speed), and the centre's Σ m v_h; the last slot counts the instants. dim: 2
    discs, 3 spheres; plane: a wedge (radial |x|), else a cone (radial √(x² + y²))."""
    ax = dim - 1
    base = nr * nh * 4
    slab_lo = SLAB_LO * height
    slab_w = (SLAB_HI - SLAB_LO) * height / N_SLABS
    for i in range(x.shape[0]):
        if active[i] != 1:
            continue
        h = x[i, ax]
        if h < 0.0:
            continue
        if plane:
            r = abs(x[i, 0])
            vr = v[i, 0] if x[i, 0] >= 0 else -v[i, 0]
        else:
            r = math.sqrt(x[i, 0] * x[i, 0] + x[i, 1] * x[i, 1])
            vr = (x[i, 0] * v[i, 0] + x[i, 1] * v[i, 1]) / r if r > 0 else 0.0
        vol = 4.0 / 3.0 * math.pi * rad[i] ** 3 if dim == 3 else math.pi * rad[i] ** 2
        vh = v[i, ax]
        m = mass[i]
        ir = int(r / cell)
        ih = int(h / cell)
        if ir < nr and ih < nh:
            q = (ir * nh + ih) * 4
            acc[q] += vol
            acc[q + 1] += m
            acc[q + 2] += m * vr
            acc[q + 3] += m * vh
        if slab_lo <= h < slab_lo + N_SLABS * slab_w:
            s = int((h - slab_lo) / slab_w)
            if s >= N_SLABS:
                s = N_SLABS - 1
            q = base + SLAB_SLOTS * s
            speed = math.sqrt(v[i, 0] * v[i, 0] + v[i, 1] * v[i, 1] + v[i, 2] * v[i, 2])
            if r > r0 + h * tan_t - band:
                acc[q] += m
                acc[q + 1] += m * speed
            if r < band:
                acc[q + 2] += m
                acc[q + 3] += m * speed
                acc[q + 4] += m * vh
    acc[acc.shape[0] - 1] += 1.0


def fields(acc: np.ndarray, layout: dict, *, depth: float | None) -> dict:
    """Time-averaged fields from a summed accumulator: solid fraction and mass-weighted mean velocities per bin
    (bins without particles have velocity 0 and count 0). depth: None in a cone (annular bins), else the plane-flow
    depth (module docstring; the two mirror bins ±x of a wedge, over the depth)."""
    nr, nh, c = layout["nr"], layout["nh"], layout["cell"]
    n = max(acc[-1], 1.0)
    g = acc[: nr * nh * 4].reshape(nr, nh, 4)
    r_lo = np.arange(nr) * c
    bin_vol = (np.pi * ((r_lo + c) ** 2 - r_lo**2) * c if depth is None else np.full(nr, 2.0 * c * c * depth))[:, None]
    with np.errstate(invalid="ignore", divide="ignore"):
        vr = np.where(g[..., 1] > 0, g[..., 2] / g[..., 1], 0.0)
        vh = np.where(g[..., 1] > 0, g[..., 3] / g[..., 1], 0.0)
    return {"r_centres": (r_lo + 0.5 * c), "h_centres": (np.arange(nh) + 0.5) * c,
            "solid_fraction": g[..., 0] / (bin_vol * n), "v_radial": vr, "v_vertical": vh, "samples": int(acc[-1])}


def fields_csv(fields: dict) -> str:
    """The time-averaged fields (`fields`) as CSV, one row per (r, h) cell: r_m, h_m, solid_fraction, v_radial_m_s,
    v_vertical_m_s (a stagnant zone shows as v_vertical ≈ 0 next to the wall)."""
    rows = ["r_m,h_m,solid_fraction,v_radial_m_s,v_vertical_m_s"]
    for i, r in enumerate(fields["r_centres"]):
        for j, h in enumerate(fields["h_centres"]):
            rows.append(f"{r:.6g},{h:.6g},{fields['solid_fraction'][i, j]:.6g},"
                        f"{fields['v_radial'][i, j]:.6g},{fields['v_vertical'][i, j]:.6g}")
    return "\n".join(rows) + "\n"


def read_fields_csv(text: str) -> dict:
    """The fields CSV of `fields_csv` read back on its (r, h) grid, with the keys of `fields`: r_centres, h_centres
    (m) and solid_fraction, v_radial, v_vertical (nr × nh)."""
    rows = np.array([[float(x) for x in line.split(",")] for line in text.strip().splitlines()[1:]])
    r, h = np.unique(rows[:, 0]), np.unique(rows[:, 1])
    shape = (len(r), len(h))
    return {"r_centres": r, "h_centres": h, "solid_fraction": rows[:, 2].reshape(shape),
            "v_radial": rows[:, 3].reshape(shape), "v_vertical": rows[:, 4].reshape(shape)}


def _slab_ratios(acc: np.ndarray, layout: dict) -> list[float]:
    """R of every height slab of an accumulator that has particles at the wall and particles moving down on the
    axis."""
    base = layout["nr"] * layout["nh"] * 4
    s = acc[base: base + SLAB_SLOTS * N_SLABS].reshape(N_SLABS, SLAB_SLOTS)
    return [float((wall_ms / wall_m) / (cen_ms / cen_m)) for wall_m, wall_ms, cen_m, cen_ms, cen_mv in s
            if wall_m > 0 and cen_m > 0 and cen_mv < 0]


def metric_error(epochs: list[np.ndarray], layout: dict, blocks: int) -> float | None:
    """Standard error of the flow-pattern metric R from the steady window cut into `blocks` consecutive blocks of
    field epochs (each epoch: EPOCH of the contents discharged, in order): R of each block, their standard
    deviation over √(number of blocks), the blocks treated as independent. None with fewer than two blocks that
    have an R."""
    groups = np.array_split(np.arange(len(epochs)), min(blocks, len(epochs)))
    values = []
    for g in groups:
        if len(g) == 0:
            continue
        ratios = _slab_ratios(np.sum([epochs[k] for k in g], axis=0), layout)
        if ratios:
            values.append(float(np.mean(ratios)))
    if len(values) < 2:
        return None
    return float(np.std(values, ddof=1) / math.sqrt(len(values)))


def flow_pattern(acc: np.ndarray, layout: dict, threshold: float) -> dict:
    """The flow-pattern metric R (module docstring) and the verdict "mass" / "funnel", or "undetermined" with
    metric None; `flow_pattern_reason` says how the verdict was reached, or why there is none."""
    out = {"flow_pattern": "undetermined", "flow_pattern_metric": None, "slab_ratios": []}
    if acc[-1] == 0:
        return {**out, "flow_pattern_reason": "no samples in the steady window (the discharge did not reach it)"}
    ratios = _slab_ratios(acc, layout)
    if not ratios:
        return {**out, "flow_pattern_reason": "in no height slab were there particles at the wall and particles "
                                              "moving down on the axis during the steady window"}
    metric = float(np.mean(ratios))
    mass = metric >= threshold
    return {"flow_pattern": "mass" if mass else "funnel", "flow_pattern_metric": metric,
            "slab_ratios": ratios,
            "flow_pattern_reason": (f"mass-flow index (wall/centre speed) {metric:.3g} {'≥' if mass else '<'} "
                                    f"mass_flow_threshold {threshold:g} ({len(ratios)} of {N_SLABS} slabs)")}


def bulk_solid_fraction(x: np.ndarray, rad: np.ndarray, active: np.ndarray, dim: int, r0: float, tan_t: float,
                        height: float, d: float, *, depth: float | None) -> float | None:
    """Solid fraction of the static fill in the core of the section: centres with 0.3 H' < h < 0.7 H' and at least
    one diameter from the wall, particle volume over region volume (area fraction in 2D). H' is the section height
    H, or the top of the fill (95th percentile of the heights) if that is lower. None if there is no such core (no
    particles, or a section narrower than two diameters). dim: 2 discs, 3 spheres; depth: the geometry (module
    docstring)."""
    ax = dim - 1
    sel = active == 1
    h = x[sel, ax]
    if len(h) == 0:
        return None
    top = min(height, float(np.percentile(h, 95)))
    r = np.abs(x[sel, 0]) if depth is not None else np.hypot(x[sel, 0], x[sel, 1])
    rw = r0 + h * tan_t - d
    inside = (h > 0.3 * top) & (h < 0.7 * top) & (r < rw)
    vol = (4 / 3 * np.pi * rad[sel] ** 3) if dim == 3 else np.pi * rad[sel] ** 2
    hs = np.linspace(0.3 * top, 0.7 * top, 201)
    width = np.maximum(r0 + hs * tan_t - d, 0.0)
    area = section_area(width, depth)
    region = float(np.sum(0.5 * (area[1:] + area[:-1]) * np.diff(hs)))
    return float(np.sum(vol[inside]) / region) if region > 0 else None


@nb.njit(cache=True)
def max_overlap(x, rad, active, nb_start, nb_j, wmask, walls, g):
    """The largest overlap of a particle with another (over the smaller of their diameters) and with a wall (over
    its diameter), from the neighbour lists and wall masks: (pair, wall). Pairs are taken to the nearest image of
    the grid `g`'s periods (hopper.dem.cells.image)."""
    pair = 0.0
    wall = 0.0
    for i in range(x.shape[0]):
        if active[i] != 1:
            continue
        for k in range(nb_start[i], nb_start[i + 1]):
            j = nb_j[k]
            dx, dy, dz, _ = image(x[i, 0] - x[j, 0], x[i, 1] - x[j, 1], x[i, 2] - x[j, 2], g)
            ov = (rad[i] + rad[j] - math.sqrt(dx * dx + dy * dy + dz * dz)) / (2.0 * min(rad[i], rad[j]))
            pair = max(pair, ov)
        for q in range(walls.shape[0]):
            if (wmask[i] >> q) & 1 and walls[q, 1] != 0.0:
                d, nx, ny, nz = wall_distance(walls[q], x[i, 0], x[i, 1], x[i, 2])
                wall = max(wall, (rad[i] - d) / (2.0 * rad[i]))
    return pair, wall
