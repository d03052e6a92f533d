"""The cross-check's charts (hopper.charts.crosscheck): the sweep over outlets draws the DEM points, Beverloo's form
fitted to them and its D/d → ∞ limit, labelled as DEM."""
import numpy as np
import pytest

from hopper.charts.crosscheck import outlets_figure
from hopper.crosscheck import beverloo_fit


def _summary(c: float, k: float) -> dict:
    """Points on V/√(g B) = C (1 − k/R)^(3/2) exactly (a slot), 1 % errors, and the package's fit of them."""
    ratios = [6.0, 8.0, 12.0, 16.0, 24.0]
    pts = [{"half_angle": 20.0, "outlet_ratio": r, "dimensionless_discharge": c * (1 - k / r) ** 1.5,
            "dimensionless_discharge_error": 0.01 * c * (1 - k / r) ** 1.5, "flow_pattern": "mass"} for r in ratios]
    return {"geometry": "wedge", "outlets": ratios, "points": pts, "scene": "a slot", "material": {"phi": 30.0,
            "phi_w": 15.0}, "fits": beverloo_fit.fits(pts, "wedge", 30.0, 15.0, 0.003)}


def test_the_outlet_chart_draws_the_fit_through_the_points_towards_its_limit():
    summary = _summary(1.6, 1.4)
    fit = summary["fits"][0]
    assert fit["c_infinity"] == pytest.approx(1.6, rel=1e-6) and fit["beverloo_k"] == pytest.approx(1.4, rel=1e-5)
    ax = outlets_figure(summary).axes[0]
    curve = next(line for line in ax.get_lines() if line.get_label().startswith("fit 20°"))
    r, v = (np.asarray(a) for a in curve.get_data())
    assert np.allclose(v, 1.6 * (1 - 1.4 / r) ** 1.5) and v[-1] < 1.6 and v[-1] > 0.85 * 1.6
    limit = next(line for line in ax.get_lines() if line.get_linestyle() == ":")
    assert limit.get_ydata()[0] == pytest.approx(1.6, rel=1e-6)
    assert ax.figure.get_suptitle() == "DEM (a slot; engine: hopper)"
    assert "DEM 20° (mass flow)" in [t.get_text() for t in ax.get_legend().texts]
