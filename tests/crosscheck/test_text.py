"""The sweeps as text (hopper.crosscheck.text): what the tables and fit lines say is what the summary holds."""
import re

from hopper.crosscheck import beverloo_fit
from hopper.crosscheck.text import format_outlet_summary

C_TRUE, K_TRUE = 1.1, 1.2
"""Beverloo's C_∞ and k of the synthetic points (not DEM points: exact values of the fitted form)."""


def _point(half_angle: float, ratio: float) -> dict:
    v = C_TRUE * (1.0 - K_TRUE / ratio) ** 2.5
    return {"half_angle": half_angle, "outlet_ratio": ratio, "particles": int(10 * ratio ** 3), "seeds": [1, 2, 3],
            "members_with_flow_pattern": 3, "flow_pattern": "mass", "mass_flow_index": 0.7, "index_error": 0.01,
            "index_seed_scatter": 0.02, "dimensionless_discharge": v, "dimensionless_discharge_error": 0.01 * v,
            "dimensionless_discharge_seed_scatter": 0.02 * v, "wall_time": 10.0}


def _summary() -> dict:
    pts = [_point(15.0, r) for r in (6.0, 8.0, 12.0, 16.0)] + [_point(25.0, r) for r in (6.0, 8.0)]
    return {"geometry": "cone", "points": pts, "fit_form": "V/√(g D) = C_∞ (1 − k d/D)^(5/2)",
            "material": {"phi": 30.0, "phi_error": 0.5, "phi_w": 15.0, "phi_w_error": 0.2},
            "fits": beverloo_fit.fits(pts, "cone", 30.0, 15.0, 0.003), "wall_time": 1.0, "machine": "this machine",
            "date": "today"}


def test_the_outlet_summary_has_a_row_per_point_and_the_fit_that_recovers_c_and_k():
    text = format_outlet_summary(_summary(), "out", markdown=True)
    rows = [line for line in text.splitlines() if re.match(r"\| \d+° \|", line)]
    assert len(rows) == 6 and rows[0].startswith("| 15° | 6 |")
    assert "DEM points (not measurements)" in text.splitlines()[0]
    fit = re.search(r"15° \(mass flow\): C_∞ = ([\d.]+) ± ([\d.]+), k = ([\d.]+) ± ([\d.]+)", text)
    assert fit, text
    c, dc, k, dk = map(float, fit.groups())
    assert abs(c - C_TRUE) <= max(3 * dc, 1e-3) and abs(k - K_TRUE) <= max(3 * dk, 1e-2)


def test_a_half_angle_with_too_few_points_prints_no_fit_with_the_reason():
    text = format_outlet_summary(_summary(), "out")
    assert "25°: no fit: 2 points with a discharge rate; the fit needs at least 3" in text
    assert "(DEM points)" in text  # the terminal table is labelled as DEM points too


def test_the_points_whose_contacts_were_stiffened_are_named_with_their_stiffness():
    s = _summary()
    given = {"contact_stiffness": 1.0e6, "wall_contact_stiffness": 1.0e6}
    s.update(given, max_overlap=0.01)
    for p in s["points"]:
        p.update(given)
    assert "stiffened" not in format_outlet_summary(s, "out")
    s["points"][3].update(contact_stiffness=1.27e6, wall_contact_stiffness=1.27e6)
    line = next(line for line in format_outlet_summary(s, "out").splitlines() if line.startswith("stiffened"))
    assert "below 0.01 d_min" in line and line.endswith("15° at D/d 16: contact 1.27e+06, wall_contact 1.27e+06")


def test_the_points_whose_work_limit_was_raised_are_named():
    s = _summary()
    assert "work limit" not in format_outlet_summary(s, "out")
    s["max_particle_steps"] = 4e11
    s["points"][3]["max_particle_steps"] = 4e11
    line = next(line for line in format_outlet_summary(s, "out").splitlines() if line.startswith("work limit"))
    assert line == "work limit raised to 4e+11 particle-steps (--max-particle-steps) for: 15° at D/d 16"
