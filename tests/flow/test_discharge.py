"""The discharge entry point: models, applicability, rates and their scaling."""
import math

import pytest
from hypothesis import given, settings, strategies as st

from hopper import __version__, defaults
from hopper.units import annotate
from hopper.errors import InvalidInput
from hopper.flow import discharge as d

NGUYEN = dict(geometry="cone", phi=25.0, phi_w=15.0, outlet=0.05)


def test_every_model_gives_a_positive_number_for_the_default_case():
    results = d.discharge_all(half_angle=20.0, particle_diameter=0.002, **NGUYEN)
    assert [r.model for r in results] == list(d.MODELS)
    for r in results:
        assert r.applies and r.dimensionless_discharge > 0 and r.mass_flow_rate_kg_s > 0
        assert r.mass_flow_rate_kg_s == pytest.approx(defaults.BULK_DENSITY * r.volumetric_flow_rate_m3_s)


def test_json_keys_and_version():
    data = annotate(d.discharge("mcjs", half_angle=20.0, **NGUYEN).to_dict())
    for key in ("dimensionless_discharge", "mass_flow_rate", "volumetric_flow_rate", "model"):
        assert key in data
    assert data["version"] == __version__ and data["units"]["mass_flow_rate"] == "kg/s"
    assert data["unverified"] and all(isinstance(note, str) for note in data["unverified"])


@pytest.mark.parametrize("model", ["mcjs", "hourglass", "johanson"])
@pytest.mark.parametrize("geometry, power", [("cone", 2.5), ("wedge", 1.5)])
def test_mass_rate_scaling_with_outlet_density_and_gravity(model, geometry, power):
    base = dict(geometry=geometry, phi=30.0, phi_w=12.0, half_angle=15.0)
    w = d.discharge(model, outlet=0.04, **base).mass_flow_rate_kg_s
    assert d.discharge(model, outlet=0.12, **base).mass_flow_rate_kg_s / w == pytest.approx(3.0**power, rel=1e-9)
    assert d.discharge(model, outlet=0.04, g=4 * 9.80665, **base).mass_flow_rate_kg_s / w == pytest.approx(2.0, rel=1e-9)
    assert d.discharge(model, outlet=0.04, density=3040.0, **base).mass_flow_rate_kg_s / w == pytest.approx(2.0)


def test_beverloo_tends_to_the_outlet_power_law_for_fine_particles():
    """(D − k d)^(5/2): with d ≪ D the rate scales as D^(5/2)."""
    base = dict(geometry="cone", phi=30.0, phi_w=12.0, half_angle=15.0, particle_diameter=1e-7)
    ratio = d.discharge("beverloo", outlet=0.2, **base).mass_flow_rate_kg_s / d.discharge("beverloo", outlet=0.1, **base).mass_flow_rate_kg_s
    assert ratio == pytest.approx(2**2.5, rel=1e-5)


def test_mcjs_and_johanson_do_not_apply_beyond_the_mass_flow_limit():
    for model in ("mcjs", "johanson"):
        r = d.discharge(model, half_angle=50.0, **NGUYEN)  # limit ≈ 46.5°
        assert not r.applies and r.mass_flow_rate_kg_s is None
        assert "mass-flow" in r.reason
        assert r.to_dict()["dimensionless_discharge"] is None


def test_beverloo_without_a_particle_diameter_says_so():
    r = d.discharge("beverloo", half_angle=20.0, **NGUYEN)
    assert not r.applies and "particle diameter" in r.reason


@pytest.mark.parametrize("bad", [dict(outlet=-1.0), dict(phi_w=30.0), dict(half_angle=95.0), dict(outlet=math.nan),
                                 dict(geometry="pyramid")])
def test_bad_input_raises_invalid_input_naming_it(bad):
    args = {**NGUYEN, "half_angle": 20.0, **bad}
    with pytest.raises(InvalidInput):
        d.discharge("mcjs", **args)


def test_unknown_model():
    with pytest.raises(InvalidInput, match="model"):
        d.dimensionless("magic", "cone", 25.0, 15.0, 20.0)


@settings(max_examples=25, deadline=None)
@given(model=st.sampled_from(d.MODELS), geometry=st.sampled_from(["cone", "wedge"]), phi=st.floats(5.0, 70.0),
       fraction=st.floats(0.0, 0.95), half_angle=st.floats(0.5, 80.0), outlet=st.floats(1e-3, 2.0),
       particle=st.one_of(st.none(), st.floats(1e-5, 1e-2)))
def test_any_valid_input_gives_finite_positive_rates_or_a_reason(model, geometry, phi, fraction, half_angle, outlet,
                                                                  particle):
    r = d.discharge(model, geometry=geometry, phi=phi, phi_w=fraction * phi, half_angle=half_angle, outlet=outlet,
                    particle_diameter=particle)
    if r.applies:
        values = (r.dimensionless_discharge, r.mass_flow_rate_kg_s, r.volumetric_flow_rate_m3_s)
        assert all(math.isfinite(v) and v > 0 for v in values)
    else:
        assert r.reason and r.mass_flow_rate_kg_s is None and r.volumetric_flow_rate_m3_s is None


def test_no_model_gives_a_rate_where_the_particles_cannot_pass_the_outlet():
    """An outlet of 1.2 d is narrower than Beverloo's empty annulus k d = 1.5 d: no model gives a rate (mcjs,
    hour-glass and Johanson, which know nothing of the particle size, gave one), and all say the same why."""
    from hopper.flow.discharge import discharge_all

    results = discharge_all(phi=25.0, phi_w=15.0, half_angle=20.0, outlet=1.2e-3, particle_diameter=1e-3)
    assert not any(r.applies for r in results)
    assert len({r.reason for r in results}) == 1 and "cannot pass" in results[0].reason
    wide = discharge_all(phi=25.0, phi_w=15.0, half_angle=20.0, outlet=1.6e-3, particle_diameter=1e-3)
    assert all(r.applies for r in wide)


def test_below_the_checked_half_angles_the_rates_say_they_are_extrapolations():
    """Every model's V/√(g D) grows without bound as θ_w → 0 (the hour-glass and Johanson as θ_w^-1/2, Beverloo with
    Rose–Tanaka as θ_w^-0.35: checked here from the rates at 0.01° and 0.1°), so a rate below the smallest checked
    half-angle carries a caveat that says so, and one at or above it none."""
    from hopper.flow.discharge import SMALLEST_CHECKED_HALF_ANGLE, dimensionless, discharge

    for model, power in (("hourglass", 0.5), ("johanson", 0.5), ("mcjs", 0.5), ("beverloo", 0.35)):
        a, b = (dimensionless(model, "cone", 25, 15, t, 0.05, 0.002) for t in (0.01, 0.1))
        assert math.log10(a / b) == pytest.approx(power, abs=0.02), model
    kw = dict(phi=25, phi_w=15, outlet=0.05, particle_diameter=0.002)
    steep = discharge("hourglass", half_angle=0.01, **kw)
    assert len(steep.caveats) == 1 and "extrapolation" in steep.caveats[0]
    assert steep.to_dict()["caveats"] == list(steep.caveats)
    assert discharge("hourglass", half_angle=SMALLEST_CHECKED_HALF_ANGLE, **kw).caveats == ()


def test_a_wedge_beyond_jenikes_plane_flow_line_says_its_mass_flow_models_assume_mass_flow():
    """The wedge's radial field exists far beyond Jenike's plane-flow line (43.0° at φ = 25°, φ_w = 15°), so mcjs and
    Johanson answer there; each result says it assumes mass flow where his chart says funnel flow, and inside the
    line says nothing."""
    kw = dict(geometry="wedge", phi=25.0, phi_w=15.0, outlet=0.05)
    for model in ("mcjs", "johanson"):
        assert not any("plane-flow" in c for c in d.discharge(model, half_angle=30.0, **kw).caveats)
        beyond = d.discharge(model, half_angle=70.0, **kw).caveats
        assert any("assumes mass flow" in c and "funnel flow" in c for c in beyond)
    assert not any("plane-flow" in c for c in d.discharge("beverloo", half_angle=70.0, **kw).caveats)


def test_a_size_term_without_the_outlet_is_refused_not_dropped():
    """V/√(g D) with a particle diameter and no outlet silently returned the value without the size term."""
    with pytest.raises(InvalidInput, match="needs the outlet"):
        d.dimensionless("mcjs", "cone", 25.0, 15.0, 20.0, particle_diameter=0.01)
