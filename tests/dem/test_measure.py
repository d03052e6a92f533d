"""Measurements: the discharge-rate window and its error, Beverloo's forms, the flow-pattern metric, snapshots."""
import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from hopper.dem import measure
from hopper.dem.snapshot import read_extxyz, write_extxyz

from .conftest import make_system


@settings(max_examples=50, deadline=None)
@given(rate=st.floats(0.1, 100), m0=st.floats(10, 1000), seed=st.integers(0, 1000))
def test_rate_of_a_steady_discharge_is_recovered(rate, m0, seed):
    t = np.linspace(0, 1.2 * m0 / rate, 400)
    m = np.minimum(rate * t, m0)
    r = measure.discharge_rate(t, m, m0, (0.1, 0.6), 8)
    assert r["status"] == measure.MEASURED
    assert r["rate"] == pytest.approx(rate, rel=1e-9)
    assert r["error"] == pytest.approx(0.0, abs=1e-9 * rate)  # a steady flow: every block has the same rate
    assert 0.1 * m0 / rate <= r["t_start"] <= 0.1 * m0 / rate + t[1]
    assert 0.6 * m0 / rate <= r["t_end"] <= 0.6 * m0 / rate + t[1]


def test_block_error_is_the_standard_error_of_the_window_rate():
    """Increments r Δt + σ ξ (ξ standard normal) per sample: the rate over a window of N increments has standard
    error σ / (Δt √N). The block estimate s/√B (B = 8 blocks, ddof = 1) has mean c4(B) times that for normal data
    (c4(8) = 0.9650, E s = c4 σ). Over 1000 series its mean must lie within 0.03 of c4 (the standard deviation of
    that mean is 0.27/√1000 = 0.009): a population std (ddof = 0, ×0.935), a missing √B (×2.8) or blocks that
    overlap would fail."""
    rng = np.random.default_rng(0)
    dt, rate, sigma, blocks = 0.01, 10.0, 0.02, 8
    ratios = []
    for _ in range(1000):
        m = np.concatenate([[0.0], np.cumsum(rate * dt + sigma * rng.standard_normal(1000))])
        r = measure.discharge_rate(np.arange(1001) * dt, m, 100.0, (0.1, 0.6), blocks)
        n = round((r["t_end"] - r["t_start"]) / dt)
        ratios.append(r["error"] / (sigma / (dt * math.sqrt(n))))
        assert r["blocks"] == blocks
    c4 = math.sqrt(2 / (blocks - 1)) * math.gamma(blocks / 2) / math.gamma((blocks - 1) / 2)
    assert np.mean(ratios) == pytest.approx(c4, abs=0.03)


@pytest.mark.parametrize("ended, status, says", [
    (measure.CLOGGED, "clogged", "clogged"), (measure.STALLED, "stalled", "flow stopped"),
    (measure.WINDOW_NOT_REACHED, "window not reached", "run ended first")])
def test_no_rate_unless_the_whole_window_is_reached(ended, status, says):
    """A discharge that stops at 30 % (window 10-60 %) has no rate: None, and a status and reason that say why
    (not the rate of the part it did, nor 0)."""
    t = np.linspace(0, 10, 200)
    m = np.minimum(10.0 * t, 30.0)
    r = measure.discharge_rate(t, m, 100.0, (0.1, 0.6), 8, ended)
    assert r["rate"] is None and r["error"] is None and r["t_start"] is None
    assert r["status"] == status and says in r["reason"] and "30.0%" in r["reason"]
    r = measure.discharge_rate(t, np.zeros_like(t), 100.0, (0.1, 0.6), 8, ended)  # never started
    assert r["rate"] is None and r["status"] == status and "0.0%" in r["reason"]


def test_too_few_samples_in_the_window_give_no_rate():
    t = np.array([0.0, 1.0, 2.0, 3.0])
    m = np.array([0.0, 5.0, 70.0, 100.0])  # 10 % and 60 % are passed between neighbouring samples
    r = measure.discharge_rate(t, m, 100.0, (0.1, 0.6), 8)
    assert r["rate"] is None and r["status"] == measure.TOO_FEW_SAMPLES and "run.chunk_steps" in r["reason"]


def test_beverloo_forms():
    # 3D: C ρ √g (D − k d)^{5/2}; 2D: C_slot ρ √g (B − k d)^{3/2}
    b = measure.beverloo(False, 1500, 9.81, 0.05, 0.002, 1.5)
    assert b["mass_flow_rate"] == pytest.approx(0.58 * 1500 * math.sqrt(9.81) * 0.047**2.5)
    assert b["applies"] and b["k"] == 1.5 and not b["rose_tanaka"]
    b = measure.beverloo(True, 2000, 1.0, 8.0, 1.0, 1.0)
    assert b["mass_flow_rate"] == pytest.approx(1.03 * 2000 * 7.0**1.5)
    # Rose–Tanaka: F = (tan θ tan φ_d)^-0.35 with φ_d = 45° (Mathews et al. 2013)
    rt = measure.beverloo(True, 2000, 1.0, 8.0, 1.0, 1.0, math.radians(20))
    assert rt["rose_tanaka"] and rt["mass_flow_rate"] == pytest.approx(
        b["mass_flow_rate"] * math.tan(math.radians(20)) ** -0.35)


def test_beverloo_does_not_apply_below_k_d():
    """An outlet not wider than k d: no rate (None, applies False) and the reason, not 0."""
    b = measure.beverloo(True, 2000, 1.0, 1.0, 1.0, 1.5)
    assert b["mass_flow_rate"] is None and not b["applies"] and "k·d" in b["reason"]


def _acc(dim, x, v, r0=3.0, tan_t=1.0, height=10.0):
    n = len(x)
    layout = measure.field_layout(dim, 1.0, 15.0, 15.0)
    acc = np.zeros(layout["size"])
    measure.sample(np.asarray(x, float), np.asarray(v, float), np.full(n, 0.5), np.ones(n), np.ones(n, np.int8),
                   dim, dim == 2, 1.0, layout["nr"], layout["nh"], r0, tan_t, height, 2.0, acc)
    return acc, layout


@pytest.mark.parametrize("wall_speed, pattern", [(-1.0, "mass"), (-0.5, "mass"), (0.0, "funnel"),
                                                 (-0.05, "funnel")])
def test_flow_pattern_metric_is_wall_over_centre_speed(wall_speed, pattern):
    hs = np.linspace(2.5, 7.5, 6)
    x, v = [], []
    for h in hs:
        x += [[0.5, h, 0], [3.0 + h - 1.0, h, 0]]  # one on the axis, one next to the wall (r_w = 3 + h)
        v += [[0, -1.0, 0], [0, wall_speed, 0]]
    acc, layout = _acc(2, x, v)
    fp = measure.flow_pattern(acc, layout, 0.1)
    assert fp["flow_pattern"] == pattern
    assert fp["flow_pattern_metric"] == pytest.approx(-wall_speed)


def _filled_section(speed_at, r0=3.0, tan_t=1.0, height=10.0, spacing=0.5):
    """Particles on a square lattice filling a 2D converging section (r_w = r0 + h tan_t, 0 < h < height), each
    moving down at speed_at(r, r_w)."""
    x, v = [], []
    for h in np.arange(0.25, height, spacing):
        rw = r0 + h * tan_t
        for r in np.arange(0.25, rw - 0.25, spacing):
            for sgn in (1, -1):
                x.append([sgn * r, h, 0.0])
                v.append([0.0, -speed_at(r, rw), 0.0])
    return x, v


def test_plug_flow_is_mass_flow():
    """Everything moving down at one speed (plug flow): R = 1 exactly in every slab, "mass"."""
    acc, layout = _acc(2, *_filled_section(lambda r, rw: 0.7))
    fp = measure.flow_pattern(acc, layout, 0.1)
    assert fp["flow_pattern"] == "mass" and fp["flow_pattern_metric"] == pytest.approx(1.0, rel=1e-12)
    assert len(fp["slab_ratios"]) == measure.N_SLABS and "≥" in fp["flow_pattern_reason"]


def test_a_stagnant_wall_layer_is_funnel_flow():
    """A core moving down and a stagnant layer three particle diameters thick on the wall (v = 0 there): the wall
    band (2 d) holds only resting particles, R = 0, "funnel"."""
    acc, layout = _acc(2, *_filled_section(lambda r, rw: 1.0 if r < rw - 3.0 else 0.0))
    fp = measure.flow_pattern(acc, layout, 0.1)
    assert fp["flow_pattern"] == "funnel" and fp["flow_pattern_metric"] == 0.0 and "<" in fp["flow_pattern_reason"]


def test_undetermined_flow_pattern_says_why():
    layout = measure.field_layout(2, 1.0, 15.0, 15.0)
    fp = measure.flow_pattern(np.zeros(layout["size"]), layout, 0.1)
    assert fp["flow_pattern"] == "undetermined" and fp["flow_pattern_metric"] is None
    assert "no samples" in fp["flow_pattern_reason"]
    acc, layout = _acc(2, *_filled_section(lambda r, rw: 0.0))  # nothing moves on the axis
    fp = measure.flow_pattern(acc, layout, 0.1)
    assert fp["flow_pattern"] == "undetermined" and "moving down on the axis" in fp["flow_pattern_reason"]


def test_max_overlap_of_particles_and_walls():
    from hopper.dem.walls import Wall
    s = make_system(3, [[0, 0, 0.45], [0.9, 0, 0.45], [3, 0, 0.3]], [0.5, 0.5, 0.4],
                    walls=[Wall("plane", (0, 0, 0), (0, 0, 1), "floor")])
    a = s.arrays
    pair, wall = measure.max_overlap(a["x"], a["rad"], a["active"], a["nb_start"], a["nb_j"], a["wmask"], a["walls"],
                                     a["g"])
    assert pair == pytest.approx(0.1 / 1.0)  # 0.1 overlap over the smaller diameter, 1.0
    assert wall == pytest.approx(0.1 / 0.8)  # the third particle: 0.1 into the floor over its diameter 0.8


def test_max_overlap_across_a_periodic_boundary():
    """Two spheres 0.9 apart through y = ±L/2 (period L = 6): overlap 0.1 of a diameter, as side by side."""
    from .test_integrate import L, periodic_system
    a = periodic_system([[0.0, L / 2 - 0.45, 0.0], [0.0, -L / 2 + 0.45, 0.0]], [0.5, 0.5]).arrays
    pair, _ = measure.max_overlap(a["x"], a["rad"], a["active"], a["nb_start"], a["nb_j"], a["wmask"], a["walls"],
                                  a["g"])
    assert pair == pytest.approx(0.1)


def test_solid_fraction_of_a_uniform_layer():
    # one disc of radius 0.5 at the centre of every 1 × 1 bin: area fraction π/4 in every bin (2D folded: the
    # radial bin [i, i+1) collects both x > 0 and x < 0)
    xs = [[sgn * (i + 0.5), j + 0.5, 0] for i in range(5) for j in range(5) for sgn in (1, -1)]
    acc, layout = _acc(2, xs, np.zeros((len(xs), 3)))
    f = measure.fields(acc, layout, depth=1.0)
    assert np.allclose(f["solid_fraction"][:5, :5], math.pi / 4)


def test_extxyz_round_trip(tmp_path):
    s = make_system(3, [[0, 0, 0], [2, 0, 0]], [0.5, 0.4], velocities=[[1, 2, 3], [0, 0, -1]])
    p = str(tmp_path / "f.xyz")
    write_extxyz(p, s, 1.25)
    d = read_extxyz(p)
    assert np.allclose(d["x"], s.x) and np.allclose(d["v"], s.v) and np.allclose(d["radius"], s.rad)
    assert d["time"] == 1.25 and list(d["id"]) == [0, 1]
    with open(p) as fh:
        fh.readline()
        assert fh.readline().startswith("Properties=species:S:1:pos:R:3")


def test_metric_error_is_the_scatter_of_block_metrics():
    """Blocks of the steady window with wall/centre ratios 0.4, 0.6, 0.4, 0.6 (one epoch each): the standard error
    is their standard deviation over √4, 0.0577; equal blocks give 0; a single block gives none."""
    hs = np.linspace(2.5, 7.5, 6)

    def epoch(wall_speed):
        x, v = [], []
        for h in hs:
            x += [[0.5, h, 0], [3.0 + h - 1.0, h, 0]]
            v += [[0, -1.0, 0], [0, -wall_speed, 0]]
        return _acc(2, x, v)

    epochs, layout = zip(*(epoch(w) for w in (0.4, 0.6, 0.4, 0.6)))
    assert measure.metric_error(list(epochs), layout[0], 4) == pytest.approx(np.std([0.4, 0.6] * 2, ddof=1) / 2)
    assert measure.metric_error(list(epochs), layout[0], 2) == pytest.approx(0.0, abs=1e-15)  # 0.5 and 0.5
    assert measure.metric_error(list(epochs[:1]), layout[0], 4) is None
