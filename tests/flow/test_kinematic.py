"""Physics and numerics of the kinematic funnel-flow model (hopper/flow/kinematic.py)."""
import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st
from scipy.special import erfinv, jn_zeros

from hopper import InvalidInput, __version__
from hopper.units import annotate
from hopper.flow.kinematic import (_Geometry, _series_terms, point_sink_cell_average, point_sink_velocity,
                                   solve_kinematic, virtual_origin)

# A wide bin in units of B: the point sink starts at z0 = 0.25 B below the outlet and spreads to sqrt(2 B z) ≈ 1.6 at
# the top, so the walls at ±12 see v/v_centre ≈ e^−29 and the unbounded point-sink solution applies.
B, HEIGHT, WIDE = 1.0, 1.0, 24.0
OUTLET = {"wedge": math.sqrt(24 * 0.25), "cone": math.sqrt(32 * 0.25)}  # both give z0 = 0.25


def wide(geometry, cells, steps, scheme="crank-nicolson", **kw):
    return solve_kinematic(geometry, WIDE, OUTLET[geometry], HEIGHT, B, source="point", scheme=scheme, cells=cells,
                           steps=steps, **kw)


def faces(flow):
    lo = -flow.bin_width_m / 2 if flow.geometry == "wedge" else 0.0
    return np.linspace(lo, flow.bin_width_m / 2, flow.cells + 1)


def analytic_error(flow):
    """max |v − v_point-sink| / max v_point-sink at the top, both as cell averages (docs/reference.md §7)."""
    exact = point_sink_cell_average(flow.geometry, faces(flow), flow.height_m + flow.virtual_origin_m, B)
    return np.max(np.abs(flow.velocity_m_s[-1] - exact)) / np.max(exact)


def roundoff_per_step(flow):
    """Round-off floor of one step's flux, ε (1 + 4μ), μ = B Δz/Δx²: the residual of the solve is about ε |M| |v|,
    and the row sums of |M| = |V/Δz − θL| exceed V/Δz by the factor 1 + 4θμ."""
    dx = flow.bin_width_m / flow.cells / (1 if flow.geometry == "wedge" else 2)
    return np.finfo(float).eps * (1 + 4 * flow.b_coefficient_m * flow.height_m / flow.steps / dx**2)


def observed_orders(errors):
    return np.log2(np.asarray(errors[:-1]) / np.asarray(errors[1:]))


def test_virtual_origin_matches_the_outlet_spread():
    assert virtual_origin("wedge", OUTLET["wedge"], B) == pytest.approx(0.25)
    assert virtual_origin("cone", OUTLET["cone"], B) == pytest.approx(0.25)


@pytest.mark.parametrize("geometry", ["wedge", "cone"])
def test_point_sink_closed_form_carries_the_flux_and_solves_the_equation(geometry):
    z, h = 0.7, 1e-4
    x = np.linspace(0.0, 12.0, 200001)
    v = point_sink_velocity(geometry, x, z, B, 2.0)
    flux = 2 * np.trapezoid(v, x) if geometry == "wedge" else np.trapezoid(2 * math.pi * x * v, x)
    assert flux == pytest.approx(2.0, rel=1e-8)
    xs = np.array([0.3, 1.0, 2.0])
    dz = (point_sink_velocity(geometry, xs, z + h, B) - point_sink_velocity(geometry, xs, z - h, B)) / (2 * h)
    vp, v0, vm = (point_sink_velocity(geometry, xs + d, z, B) for d in (h, 0.0, -h))
    lap = (vp - 2 * v0 + vm) / h**2 + (0.0 if geometry == "wedge" else (vp - vm) / (2 * h) / xs)
    assert np.allclose(dz, B * lap, rtol=1e-5)


@pytest.mark.parametrize("geometry", ["wedge", "cone"])
def test_converges_to_the_point_sink_at_second_order_with_crank_nicolson(geometry):
    errors = [analytic_error(wide(geometry, cells, cells // 5)) for cells in (50, 100, 200, 400)]
    assert errors[-1] < 3e-4
    assert np.all(np.abs(observed_orders(errors) - 2.0) < 0.1), errors


@pytest.mark.parametrize("geometry", ["wedge", "cone"])
def test_grid_order_two_and_backward_euler_step_order_one(geometry):
    space = [analytic_error(wide(geometry, cells, 400)) for cells in (50, 100, 200)]
    assert np.all(np.abs(observed_orders(space) - 2.0) < 0.1), space
    steps = [analytic_error(wide(geometry, 800, n, scheme="implicit")) for n in (10, 20, 40)]
    assert np.all(np.abs(observed_orders(steps) - 1.0) < 0.1), steps


@pytest.mark.parametrize("geometry", ["wedge", "cone"])
def test_uniform_orifice_between_walls_converges_at_second_order_to_the_exact_series(geometry):
    """The discontinuous outlet profile with the Rannacher start: Crank–Nicolson keeps its order at the top of a
    laboratory bin whose walls matter (v_wall/v_centre ≈ 0.3 there)."""
    errors = [solve_kinematic(geometry, 0.3, 0.03, 0.6, 0.0046, cells=c, steps=c // 2).diagnostics.reference_error_top
              for c in (100, 200, 400)]
    assert errors[-1] < 5e-5
    assert np.all(np.abs(observed_orders(errors) - 2.0) < 0.1), errors


@pytest.mark.parametrize("geometry", ["wedge", "cone"])
def test_series_reference_agrees_with_the_point_sink_in_a_wide_bin(geometry):
    """The diagnostics' exact series (zero-flux walls) is the point-sink solution when the walls are far away."""
    flow = wide(geometry, 400, 80)
    assert flow.diagnostics.reference_error_top == pytest.approx(analytic_error(flow), rel=1e-6)


@pytest.mark.parametrize("geometry", ["wedge", "cone"])
@pytest.mark.parametrize("source", ["orifice", "point"])
def test_flux_is_conserved_to_round_off(geometry, source):
    flow = solve_kinematic(geometry, 0.3, 0.04, 0.8, 0.005, 2.5e-3, source=source, cells=120, steps=150)
    assert flow.flux == pytest.approx(np.full(151, 2.5e-3), rel=1e-12)
    assert flow.diagnostics.flux_drift < 1e-12


def test_plane_solution_is_symmetric_about_the_centre_line():
    flow = solve_kinematic("wedge", 0.3, 0.05, 0.5, 0.004, cells=121, steps=60)
    assert flow.diagnostics.symmetry_error < 1e-13
    assert np.allclose(flow.horizontal_velocity_m_s, -flow.horizontal_velocity_m_s[:, ::-1], atol=1e-13)


@pytest.mark.parametrize("geometry, k1", [("wedge", 2 * math.pi / 0.2), ("cone", jn_zeros(1, 1)[0] / 0.1)])
def test_tends_to_plug_flow_at_the_rate_of_the_first_symmetric_mode(geometry, k1):
    """Far above the outlet v → Q/W (Q/(πD²/4)); the excess decays as exp(−B k₁² z) with k₁ = 2π/W (the first
    even cosine mode) or j₁,₁/R (the first Fourier–Bessel mode)."""
    b_coeff = 0.005
    height = 15.0 / (b_coeff * k1**2)
    flow = solve_kinematic(geometry, 0.2, 0.02, height, b_coeff, cells=100, steps=400)
    excess = np.max(np.abs(flow.velocity_m_s - flow.plug_velocity_m_s), axis=1) / flow.plug_velocity_m_s
    assert excess[-1] < 1e-5
    upper = flow.z_m > height / 2
    rate = -np.polyfit(flow.z_m[upper], np.log(excess[upper]), 1)[0]
    assert rate == pytest.approx(b_coeff * k1**2, rel=2e-3)
    assert flow.flowing_at_wall[-1] and flow.wall_contact_height_m is not None


@pytest.mark.parametrize("geometry", ["wedge", "cone"])
def test_flow_converges_on_the_outlet_and_obeys_continuity(geometry):
    """u = +B ∂v/∂x points to the centre line, equals −x v/(2(z+z0)) for the point sink, and satisfies continuity
    ∂u/∂x = ∂v/∂z (plane) or (1/r)∂(ru)/∂r = ∂v/∂z, as the velocity (u, −v) must."""
    flow = wide(geometry, 400, 200)
    x, z, v, u = flow.x_m, flow.z_m, flow.velocity_m_s, flow.horizontal_velocity_m_s
    inner = (np.abs(x) > 0.05) & (np.abs(x) < 4.0)
    assert np.all(u[1:, inner] * np.sign(x[inner]) < 0)
    zeta = z[-1] + flow.virtual_origin_m
    assert np.allclose(u[-1, inner], -x[inner] * v[-1, inner] / (2 * zeta), rtol=2e-2)
    flux_u = u if geometry == "wedge" else x * u
    div = np.gradient(flux_u, x, axis=1) / (1.0 if geometry == "wedge" else x)
    dvdz = np.gradient(v, z, axis=0)
    rows = slice(100, 200)
    assert np.max(np.abs(div[rows][:, inner] - dvdz[rows][:, inner])) < 1e-2 * np.max(np.abs(dvdz[rows]))


@pytest.mark.parametrize("geometry, cells", [("wedge", 400), ("wedge", 401), ("cone", 400)])
def test_stagnant_boundary_and_streamlines_match_the_point_sink(geometry, cells):
    """v/v_c = exp(−x²/(4B(z+z0))): the boundary is x² = 4B(z+z0) ln(1/f). The flux fraction inside x is
    erf(x/sqrt(4B(z+z0))) (plane) or 1 − exp(−r²/(4B(z+z0))) (axisymmetric)."""
    flow = wide(geometry, cells, 80, stagnant_fraction=0.05, streamlines=3)
    zeta = flow.z_m + flow.virtual_origin_m
    assert np.allclose(flow.stagnant_boundary_m, np.sqrt(4 * B * zeta * math.log(20.0)), rtol=5e-3)
    assert not flow.flowing_at_wall.any() and flow.wall_contact_height_m is None
    assert np.allclose(flow.centre_velocity_m_s[1:], point_sink_velocity(geometry, 0.0, zeta[1:], B), rtol=5e-3)
    f = flow.streamline_fractions[:, None]
    expected = (np.sqrt(4 * B * zeta) * erfinv(f) if geometry == "wedge"
                else np.sqrt(-4 * B * zeta * np.log(1 - f)))
    assert np.allclose(flow.streamlines_m, expected, rtol=5e-3)


def test_narrow_bin_flowing_zone_reaches_the_wall_and_orifice_far_field_is_the_point_sink():
    orifice = solve_kinematic("cone", 0.3, 0.03, 1.0, 0.005, cells=150, steps=200)
    point = solve_kinematic("cone", 0.3, 0.03, 1.0, 0.005, source="point", cells=150, steps=200)
    assert orifice.wall_contact_height_m == pytest.approx(point.wall_contact_height_m, rel=0.02)
    assert 0 < orifice.wall_contact_height_m < 1.0
    assert np.all(np.diff(orifice.stagnant_boundary_m[1:]) >= -1e-12)  # the flowing zone widens upwards
    assert np.allclose(orifice.velocity_m_s[-1], point.velocity_m_s[-1], rtol=1e-3)


@pytest.mark.parametrize("geometry", ["wedge", "cone"])
def test_per_step_fipy_solve_matches_the_factorised_march(geometry):
    args = (geometry, 0.3, 0.05, 0.4, 0.005)
    fast = solve_kinematic(*args, cells=40, steps=12)
    slow = solve_kinematic(*args, cells=40, steps=12, solver="fipy")
    assert np.max(np.abs(fast.velocity_m_s - slow.velocity_m_s)) < 1e-12 * np.max(fast.velocity_m_s)


def test_result_records_model_parameters_and_version():
    flow = solve_kinematic("wedge", 0.3, 0.03, 0.5, 0.005, 1e-3, cells=40, steps=20)
    d = annotate(flow.to_dict(levels=5), plane=True, overrides=flow.units(False))
    assert flow.geometry == "wedge" and "Nedderman" in d["model"] and d["version"] == __version__
    assert d["b_coefficient"] == 0.005 and d["units"]["flow_rate"] == "m²/s" and len(d["z"]) == 5
    assert np.asarray(d["velocity"]).shape == (5, 40) and np.asarray(d["streamlines"]).shape == (9, 5)
    assert d["diagnostics"]["reference_error_top"] < 1e-2
    with pytest.raises(AttributeError):
        flow.cells = 3  # frozen


@pytest.mark.parametrize("kwargs, word", [
    ({"geometry": "pyramid"}, "geometry"),
    ({"bin_width": -1.0}, "bin_width"),
    ({"outlet": 0.5}, "outlet"),
    ({"outlet": float("nan")}, "outlet"),
    ({"height": 0.0}, "height"),
    ({"b_coefficient": 0.0}, "b_coefficient"),
    ({"flow_rate": "x"}, "flow_rate"),
    ({"source": "line"}, "source"),
    ({"scheme": "rk4"}, "scheme"),
    ({"solver": "petsc"}, "solver"),
    ({"cells": 3}, "cells"),
    ({"steps": 2.5}, "steps"),
    ({"stagnant_fraction": 1.0}, "stagnant_fraction"),
    ({"streamlines": -1}, "streamlines"),
])
def test_bad_input_raises_invalid_input_naming_it(kwargs, word):
    args = {"geometry": "cone", "bin_width": 0.3, "outlet": 0.03, "height": 0.5, "b_coefficient": 0.005, **kwargs}
    with pytest.raises(InvalidInput, match=word):
        solve_kinematic(**args)


@settings(max_examples=25, deadline=None)
@given(geometry=st.sampled_from(["wedge", "cone"]), width=st.floats(0.05, 2.0), share=st.floats(0.02, 0.9),
       b_coeff=st.floats(1e-4, 2e-2), height=st.floats(0.01, 2.0), flow_rate=st.floats(1e-6, 1.0),
       source=st.sampled_from(["orifice", "point"]), scheme=st.sampled_from(["implicit", "crank-nicolson"]),
       cells=st.integers(4, 80), steps=st.integers(1, 40))
def test_any_valid_input_gives_a_finite_non_negative_conserving_field(geometry, width, share, b_coeff, height,
                                                                      flow_rate, source, scheme, cells, steps):
    flow = solve_kinematic(geometry, width, share * width, height, b_coeff, flow_rate, source=source, scheme=scheme,
                           cells=cells, steps=steps)
    for name in ("velocity_m_s", "horizontal_velocity_m_s", "stagnant_boundary_m", "streamlines_m",
                 "centre_velocity_m_s"):
        assert np.all(np.isfinite(getattr(flow, name))), name
    assert flow.diagnostics.min_velocity_ratio > -1e-12
    eps = np.finfo(float).eps
    flux = flow.velocity_m_s @ _Geometry(geometry, width, cells).flux_weight / flow_rate
    # the march conserves the flux it starts with: its round-off per step, plus that of summing the flux over the
    # cells (found by hypothesis: 20 ε after one step of 80 cells)
    march = 10 * (roundoff_per_step(flow) * steps + eps * cells)
    assert np.max(np.abs(flux - flux[0])) < march
    # the start, a point sink's series of n modes in the bin (or the orifice's exact averages), sums to Q to about
    # n ε (found by hypothesis: 54 ε from 265 modes, 4 cells, a point source narrower than a cell)
    z0 = virtual_origin(geometry, share * width, b_coeff) if source == "point" else 0.0
    modes = _series_terms(_Geometry(geometry, width, cells), b_coeff, z0) if z0 > 0.0 else 0
    start = 10 * eps * (modes + cells)
    assert abs(flux[0] - 1.0) < start
    assert flow.diagnostics.flux_drift < march + start
    assert np.all((flow.stagnant_boundary_m > 0) & (flow.stagnant_boundary_m <= flow.x_m.max() + width))
    assert np.all(np.diff(flow.streamlines_m, axis=0) >= -1e-12)  # streamlines ordered by their flux fraction


def test_a_wall_contact_the_grid_cannot_place_is_not_given():
    """The height where the flowing zone meets the wall (B = 5 mm, 0.3 m cone bin, 0.05 m outlet) does not depend
    on how far up the march goes while the z-steps resolve it (0.6 m and 2 m agree to 1 %); marched so far that it
    falls within the first MIN_CONTACT_STEPS steps (100 m: dz = 0.5 m; one step), it is not given, with the reason."""
    from hopper.flow.kinematic import MIN_CONTACT_STEPS

    fine, taller = (solve_kinematic("cone", 0.3, 0.05, h, 0.005) for h in (0.6, 2.0))
    assert fine.wall_contact_height_m == pytest.approx(taller.wall_contact_height_m, rel=0.01)
    assert fine.wall_contact_height_m > MIN_CONTACT_STEPS * fine.height_m / fine.steps
    for coarse in (solve_kinematic("cone", 0.3, 0.05, 100.0, 0.005), solve_kinematic("cone", 0.3, 0.05, 0.6, 0.005,
                                                                                       steps=1)):
        assert coarse.wall_contact_height_m is None
        assert "grid cannot place it" in coarse.wall_contact_reason
        assert coarse.to_dict()["wall_contact_reason"] == coarse.wall_contact_reason
    high = solve_kinematic("cone", 0.3, 0.05, 0.05, 0.005, steps=400)  # stops below the contact
    assert high.wall_contact_height_m is None and "does not reach the wall" in high.wall_contact_reason


def test_a_grid_that_does_not_resolve_the_case_says_so():
    """One z-step (77 % off the exact series) or 4 cells (1.3 across the outlet, 20 % off) is beyond GRID_TOLERANCE:
    the result carries the caveat, in the text and the JSON; the default grid (error about 1e-3) carries none."""
    from hopper.flow.kinematic import GRID_TOLERANCE, format_kinematic

    for coarse in (solve_kinematic("cone", 0.3, 0.05, 0.6, 0.005, steps=1),
                   solve_kinematic("cone", 0.3, 0.05, 0.6, 0.005, cells=4, steps=2000)):
        assert coarse.diagnostics.reference_error_field > GRID_TOLERANCE
        assert coarse.caveats and "does not resolve" in coarse.caveats[0]
        assert coarse.to_dict(levels=2)["caveats"] == list(coarse.caveats)
        assert f"caveat: {coarse.caveats[0]}" in format_kinematic(coarse, 3, True)
    fine = solve_kinematic("cone", 0.3, 0.05, 0.6, 0.005)
    assert fine.diagnostics.reference_error_field < GRID_TOLERANCE / 10 and fine.caveats == ()
