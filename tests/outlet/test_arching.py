"""Jenike's flow factor from the radial field and the arching function H(θ) (hopper/outlet/arching.py), against values
read off Jenike's charts as redrawn in Schulze, *Powders and Bulk Solids* (Springer), ch. 10, with the reading
uncertainty of each point, and against the mechanics of the formula."""
import math
from pathlib import Path

import pytest

from hopper import solve_radial_field
from hopper.errors import NoRadialField
from hopper.outlet.arching import arching_function, flow_factor, flow_factor_from_field

# Jenike & Leser's H(θ), Schulze Fig. 10.13, read to ±0.01 (circular outlets to 40°, slots to 60°).
H_CHART = {"cone": [(0, 2.00), (3, 2.05), (6, 2.10), (9, 2.16), (14, 2.23), (19, 2.30), (24, 2.36), (29, 2.43),
                    (34, 2.51), (38, 2.58)],
           "wedge": [(0, 1.00), (3, 1.02), (6, 1.025), (9, 1.036), (14, 1.058), (19, 1.083), (24, 1.110), (29, 1.132),
                     (34, 1.155), (39, 1.177), (46, 1.222), (51, 1.245), (56, 1.281), (59, 1.305)]}


@pytest.mark.parametrize("geometry", ["cone", "wedge"])
def test_arching_function_follows_jenike_and_lesers_chart(geometry):
    for theta, h in H_CHART[geometry]:
        assert arching_function(theta, geometry) == pytest.approx(h, abs=0.02 + 0.01)  # fit ± reading


# Crossings of Jenike's ff contours with the φ_w = 0 axis of his charts (Schulze Figs. 10.30–10.37 cones,
# 10.38–10.45 wedges), read by pixel analysis to ±0.5° in θ: (φ, θ at the crossing, chart ff, Δff per 0.5° of θ).
# Two readings that disagree with every nearby line (cone φ = 30° below 21°, wedge φ = 45° above 38°) are left out.
CHART_AXIS = {
    "cone": [(25, 12.8, 6.0, 0.217), (25, 20.9, 4.0, 0.082), (25, 30.6, 3.0, 0.036), (25, 41.6, 2.5, 0.016),
             (30, 29.7, 2.5, 0.029), (30, 44.4, 2.0, 0.007), (35, 8.2, 6.0, 0.338), (35, 13.0, 4.0, 0.143),
             (35, 18.3, 3.0, 0.070), (35, 23.3, 2.5, 0.041), (35, 32.4, 2.0, 0.016), (35, 40.4, 1.8, 0.008),
             (40, 12.1, 4.0, 0.133), (40, 17.2, 3.0, 0.069), (40, 21.3, 2.5, 0.044), (40, 28.4, 2.0, 0.025),
             (40, 32.9, 1.8, 0.013), (40, 40.3, 1.6, 0.006), (45, 10.0, 4.0, 0.187), (45, 14.0, 3.0, 0.095),
             (45, 17.5, 2.5, 0.060), (45, 23.6, 2.0, 0.031), (45, 27.6, 1.8, 0.020), (45, 34.2, 1.6, 0.010),
             (50, 9.6, 4.0, 0.188), (50, 13.5, 3.0, 0.097), (50, 17.3, 2.5, 0.057), (50, 22.2, 2.0, 0.034),
             (50, 25.1, 1.8, 0.026), (50, 30.7, 1.6, 0.014), (55, 8.8, 4.0, 0.208), (55, 12.1, 3.0, 0.105),
             (55, 15.1, 2.5, 0.070), (55, 20.1, 2.0, 0.039), (55, 23.1, 1.8, 0.028), (55, 27.6, 1.6, 0.017),
             (55, 31.1, 1.5, 0.012), (55, 36.8, 1.4, 0.005), (60, 9.2, 4.0, 0.183), (60, 12.2, 3.0, 0.098),
             (60, 15.4, 2.5, 0.064), (60, 19.8, 2.0, 0.039), (60, 22.4, 1.8, 0.030), (60, 26.7, 1.6, 0.017),
             (60, 32.2, 1.4, 0.008)],
    "wedge": [(25, 15.5, 10, 0.297), (25, 28.0, 6, 0.094), (25, 49.0, 4, 0.025), (30, 23.8, 4.0, 0.072),
              (30, 34.1, 3.0, 0.034), (30, 44.3, 2.5, 0.015), (35, 5.9, 10, 0.831), (35, 10.6, 6, 0.263),
              (35, 16.6, 4, 0.108), (35, 23.4, 3, 0.053), (35, 29.5, 2.5, 0.033), (35, 40.8, 2.0, 0.014),
              (35, 50.3, 1.8, 0.007), (40, 14.1, 4.0, 0.118), (40, 19.2, 3.0, 0.064), (40, 23.6, 2.5, 0.042),
              (40, 29.55, 2.0, 0.026), (40, 35.4, 1.8, 0.017), (40, 43.5, 1.6, 0.007), (45, 4.1, 10, 1.167),
              (45, 7.2, 6, 0.393), (45, 11.3, 4, 0.161), (45, 15.6, 3, 0.083), (45, 19.3, 2.5, 0.054),
              (45, 25.5, 2.0, 0.031), (45, 29.2, 1.8, 0.023), (45, 34.6, 1.6, 0.015), (50, 10.7, 4.0, 0.160),
              (50, 14.6, 3.0, 0.084), (50, 17.8, 2.5, 0.058), (50, 22.1, 2.0, 0.036), (50, 24.6, 1.8, 0.029),
              (50, 28.6, 1.6, 0.021), (50, 36.8, 1.4, 0.011), (50, 42.5, 1.3, 0.005), (55, 3.3, 10, 1.440),
              (55, 5.7, 6, 0.508), (55, 9.1, 4, 0.202), (55, 12.5, 3, 0.108), (55, 15.4, 2.5, 0.069),
              (55, 20.0, 2.0, 0.041), (55, 22.8, 1.8, 0.031), (55, 26.6, 1.6, 0.023), (55, 32.4, 1.4, 0.014),
              (55, 36.7, 1.3, 0.010), (55, 43.5, 1.2, 0.004), (60, 9.0, 4, 0.193), (60, 11.9, 3, 0.111),
              (60, 14.65, 2.5, 0.072), (60, 18.9, 2.0, 0.043), (60, 21.4, 1.8, 0.033), (60, 24.5, 1.6, 0.025),
              (60, 29.6, 1.4, 0.016), (60, 33.5, 1.3, 0.012), (60, 39.1, 1.2, 0.008)],
}
# Crossings with rows φ_w > 0 (cone and wedge, φ = 40° and 50°, Schulze Figs. 10.33, 10.35, 10.41, 10.43):
# (geometry, φ, φ_w, θ, chart ff), read to ±0.5° in θ.
CHART_ROWS = [("cone", 40, 7.5, 8.7, 2.5), ("cone", 40, 7.5, 15.5, 2.0), ("cone", 40, 7.5, 20.4, 1.8),
              ("cone", 40, 7.5, 27.4, 1.6), ("cone", 40, 12.5, 10.6, 1.8), ("cone", 40, 12.5, 17.9, 1.6),
              ("cone", 40, 17.5, 13.5, 1.5), ("cone", 40, 17.5, 28.5, 1.5), ("cone", 50, 7.5, 11.65, 2.0),
              ("cone", 50, 7.5, 19.7, 1.6), ("cone", 50, 12.5, 12.1, 1.6), ("cone", 50, 12.5, 21.0, 1.4),
              ("cone", 50, 17.5, 11.5, 1.4), ("wedge", 40, 7.5, 16.3, 2.0), ("wedge", 40, 7.5, 28.7, 1.6),
              ("wedge", 40, 12.5, 17.9, 1.6), ("wedge", 50, 7.5, 18.3, 1.6), ("wedge", 50, 7.5, 26.1, 1.4),
              ("wedge", 50, 12.5, 18.3, 1.4), ("wedge", 50, 17.5, 15.8, 1.3), ("wedge", 50, 17.5, 29.1, 1.2)]


@pytest.mark.parametrize("geometry", ["cone", "wedge"])
def test_flow_factor_reproduces_jenikes_charts_on_the_smooth_wall_axis(geometry):
    """Each point within 5 % of the chart or twice its reading uncertainty, plus the ±0.02 of the closed form of H,
    and the rms within 4 %."""
    ratios = []
    for phi, theta, chart, dff in CHART_AXIS[geometry]:
        result = flow_factor(phi, 0.0, theta, geometry)
        ff = result.flow_factor
        assert abs(ff - chart) <= max(0.05 * chart, 2 * dff) + 0.02 * ff / result.arching_function, (phi, theta, ff)
        ratios.append(ff / chart)
    assert math.sqrt(sum((r - 1) ** 2 for r in ratios) / len(ratios)) < 0.04


def test_flow_factor_reproduces_jenikes_charts_with_wall_friction():
    errors = []
    for geometry, phi, phi_w, theta, chart in CHART_ROWS:
        ff = flow_factor(phi, phi_w, theta, geometry).flow_factor
        errors.append(ff / chart - 1)
        assert abs(ff / chart - 1) < 0.05, (geometry, phi, phi_w, theta, ff, chart)
    assert math.sqrt(sum(e * e for e in errors) / len(errors)) < 0.025


def test_the_docs_count_the_chart_readings_this_file_holds():
    """docs/reference.md §12.1 and docs/models.md say how many chart readings check the flow factor: those above."""
    root = Path(__file__).resolve().parents[2]
    axis = sum(len(v) for v in CHART_AXIS.values())
    reference = " ".join((root / "docs" / "reference.md").read_text(encoding="utf-8").split())
    assert f"{axis} crossings of the ff contours with the φ_w = 0 axis" in reference
    assert f"{len(CHART_ROWS)} crossings at φ_w = 7.5°–17.5°" in reference
    models = " ".join((root / "docs" / "models.md").read_text(encoding="utf-8").split())
    assert f"Checked against {axis + len(CHART_ROWS)} readings of Jenike's flow-factor charts" in models


def test_the_formula_is_the_wall_major_stress_over_the_arch_abutment_stress():
    """ff = σ1/σ̄1 with σ1 = ρ g r_o (1 + sin φ) s_w, r_o = B/(2 sin θ), σ̄1 = ρ g B/H: the same number built by hand."""
    field = solve_radial_field(40.0, 20.0, 20.0, "cone")
    rho_g, B = 1520 * 9.80665, 0.2
    sigma1 = rho_g * B / (2 * math.sin(field.theta_w)) * (1 + math.sin(math.radians(40.0))) * field.s_wall
    abutment = rho_g * B / ((130 + 20) / 65)
    assert flow_factor_from_field(field).flow_factor == pytest.approx(sigma1 / abutment, rel=1e-14)


@pytest.mark.parametrize("geometry", ["cone", "wedge"])
def test_ff_falls_towards_the_mass_flow_limit_and_with_wall_friction(geometry):
    """Away from the limit, ff falls as the hopper gets shallower (θ_w up) and as the wall gets rougher, as Jenike's
    charts show (ff = 4 at θ = 12° to 1.6 at 40° for φ = 40°, φ_w = 0): the wall carries more of the weight."""
    thetas = [2.0, 5.0, 10.0, 15.0, 20.0]
    for phi_w in (0.0, 7.5, 15.0):
        values = [flow_factor(40.0, phi_w, t, geometry).flow_factor for t in thetas]
        assert all(a > b for a, b in zip(values, values[1:])), (phi_w, values)
    for theta in (5.0, 10.0, 15.0):
        values = [flow_factor(40.0, w, theta, geometry).flow_factor for w in (0.0, 5.0, 10.0, 15.0)]
        assert all(a > b for a, b in zip(values, values[1:])), (theta, values)


@pytest.mark.parametrize("geometry", ["cone", "wedge"])
def test_vertical_channel_limit(geometry):
    """θ_w → 0: with wall friction s(θ_w) ∝ θ_w, so ff tends to a finite limit, approached linearly in θ_w (H and
    the field both have O(θ_w) corrections): halving θ_w halves the change; on a smooth wall nothing carries the
    weight and ff grows as 1/θ_w."""
    values = [flow_factor(40.0, 15.0, t, geometry).flow_factor for t in (0.4, 0.2, 0.1, 0.05)]
    changes = [a - b for a, b in zip(values, values[1:])]
    assert all(c / p == pytest.approx(0.5, abs=0.02) for p, c in zip(changes, changes[1:]))
    limit = 2 * values[-1] - values[-2]  # Richardson, first order
    assert abs(values[-1] - limit) < 0.002 * limit
    smooth = [flow_factor(40.0, 0.0, t, geometry).flow_factor * math.radians(t) for t in (0.2, 0.1)]
    assert smooth[0] == pytest.approx(smooth[1], rel=1e-3)


def test_no_flow_factor_beyond_the_mass_flow_limit():
    with pytest.raises(NoRadialField, match="mass-flow limit"):
        flow_factor(40.0, 20.0, 31.0, "cone")


def test_a_wedge_flow_factor_beyond_the_plane_flow_line_carries_its_caveat():
    """The wedge's field, hence its ff, exists beyond Jenike's plane-flow line (43.0° at φ = 25°, φ_w = 15°), where the
    hopper discharges in funnel flow and the flow factor of mass flow does not apply (hopper outlet refuses there)."""
    assert not any("plane-flow" in c for c in flow_factor(25.0, 15.0, 30.0, "wedge").caveats)
    assert any("beyond Jenike's plane-flow" in c for c in flow_factor(25.0, 15.0, 70.0, "wedge").caveats)
    assert not any("plane-flow" in c for c in flow_factor(25.0, 15.0, 30.0, "cone").caveats)
