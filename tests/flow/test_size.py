"""The size term D − k d of the discharge models (hopper.flow.size) against its closed form."""
import math

import pytest

from hopper.errors import InvalidInput
from hopper.flow.discharge import discharge, dimensionless
from hopper.flow.size import NO_SIZE_TERM

CONTINUUM = ("mcjs", "hourglass", "johanson")
SCENE = dict(phi=30.0, phi_w=12.0, half_angle=20.0)


@pytest.mark.parametrize("geometry", ["cone", "wedge"])
@pytest.mark.parametrize("model", CONTINUUM)
def test_rate_with_particles_is_the_rate_of_the_effective_outlet(model, geometry):
    """W(D, d) = W(D − k d, no particles): D − k d everywhere the model puts D (area and exit radius)."""
    outlet, d, k = 0.05, 0.003, 1.5
    with_size = discharge(model, geometry=geometry, outlet=outlet, particle_diameter=d, **SCENE)
    effective = discharge(model, geometry=geometry, outlet=outlet - k * d, **SCENE)
    assert with_size.mass_flow_rate_kg_s == pytest.approx(effective.mass_flow_rate_kg_s, rel=1e-12)
    assert with_size.annulus_k == k and "k = 1.5" in with_size.size_term
    assert f"effective outlet {'D' if geometry == 'cone' else 'B'} − k·d" in with_size.size_term  # slot: its width B
    assert effective.size_term == NO_SIZE_TERM and effective.to_dict()["annulus_k"] is None


@pytest.mark.parametrize("geometry, exponent", [("cone", 2.5), ("wedge", 1.5)])
@pytest.mark.parametrize("model", CONTINUUM)
def test_ratio_is_the_closed_form(model, geometry, exponent):
    """V/√(g D) with and without particles differ by (1 − k d/D)^(5/2) (cone) or ^(3/2) (slot, per metre); a user's
    k enters the same way."""
    outlet, d = 0.04, 0.004
    bare = dimensionless(model, geometry, outlet=outlet, **SCENE)
    for k in (1.0, 1.5, 2.2):
        sized = dimensionless(model, geometry, outlet=outlet, particle_diameter=d, annulus_k=k, **SCENE)
        assert sized / bare == pytest.approx((1 - k * d / outlet) ** exponent, rel=1e-12)


def test_beverloo_takes_the_users_k():
    """Beverloo's own k is the same option: (1 − k d/D)^(5/2) with the given k."""
    a = dimensionless("beverloo", "cone", outlet=0.04, particle_diameter=0.004, annulus_k=1.0, **SCENE)
    b = dimensionless("beverloo", "cone", outlet=0.04, particle_diameter=0.004, annulus_k=2.0, **SCENE)
    assert a / b == pytest.approx((0.9 / 0.8) ** 2.5, rel=1e-12)


@pytest.mark.parametrize("model", ["mcjs", "hourglass", "johanson", "beverloo"])
def test_outlet_at_k_d_gives_no_rate_for_every_model_with_the_users_k(model):
    """An outlet not wider than k d (with the k given) gives no rate, and says why, in every model."""
    r = discharge(model, outlet=0.02, particle_diameter=0.01, annulus_k=2.0, **SCENE)
    assert not r.applies and "not wider than k·d" in r.reason
    assert discharge(model, outlet=0.02, particle_diameter=0.01, annulus_k=1.9, **SCENE).applies


@pytest.mark.parametrize("k", [-0.1, 10.5, math.nan, math.inf])
def test_bad_k_is_refused(k):
    with pytest.raises(InvalidInput, match="annulus_k"):
        discharge("mcjs", outlet=0.05, particle_diameter=0.003, annulus_k=k, **SCENE)
