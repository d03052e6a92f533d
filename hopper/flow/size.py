"""The size term of the discharge models: the effective outlet D − k d (cone) or B − k d (slot).

Beverloo et al. (1961), Chem. Eng. Sci. 15, 260–269, found that a ring of width k d/2 next to the edge of the outlet
carries no flow (the "empty annulus"), so the rate goes with the effective outlet D − k d; k = 1.5 for spheres
(hopper.flow.correlations.BEVERLOO_K_SPHERES, [S] Mathews et al. 2013; Mathews & Wu 2016 give 1.0–1.5 for spheres,
docs/reference.md §4.1). hopper applies the same term to the continuum models (`mcjs`, hour-glass, Johanson), which
know no particle size: each gives W = ρ_b A_o(D) √(g D) F(φ, φ_w, θ_w), with D in the area and in the length of the
exit surface r_e = D/(2 sin θ_w) (hopper.flow.exit), and the size term puts D − k d for D everywhere [D]:

    W(D, d) = W(D − k d, 0),   so   V/√(g D) = F · (1 − k d/D)^(m + 3/2)

(m = 1 cone: exponent 5/2; m = 0 slot, per metre: 3/2; V = Q/A_o on the real outlet, as the DEM measures it).
Beverloo's own formula is F_Beverloo (1 − k d/D)^(m + 3/2) already (docs/reference.md §4.1). docs/reference.md §4.8.
"""
from hopper import validation
from hopper.errors import InvalidInput, NotApplicable

ANNULUS_K_RANGE = (0.0, 10.0)
"""The k a user may give, [0, 10]: 0 is no annulus; published k are 1.0–1.5 for spheres and "greater for
non-spherical" (Mathews & Wu 2016, docs/reference.md §4.1); beyond 10 it is not an empty annulus but a unit error."""

NO_SIZE_TERM = "no size term: the particle diameter is not given"


def annulus_k(value: float, name: str = "annulus_k") -> float:
    """The empty-annulus coefficient k (dimensionless) in ANNULUS_K_RANGE, or InvalidInput naming `name`."""
    k = validation.finite(name, value)
    lo, hi = ANNULUS_K_RANGE
    if not lo <= k <= hi:
        raise InvalidInput(f"{name} = {k:g} is outside its range [{lo:g}, {hi:g}] (Beverloo's k: 1.0–1.5 for "
                           "spheres)")
    return k


def effective_fraction(outlet: float, particle_diameter: float, k: float) -> float:
    """(D − k d)/D (dimensionless; outlet and diameter in m); NotApplicable where the outlet is not wider than k d:
    the particles cannot pass, and no model gives a rate."""
    fraction = 1.0 - k * particle_diameter / outlet
    if fraction <= 0.0:
        raise NotApplicable(f"the outlet {outlet:g} m is not wider than k·d = {k * particle_diameter:g} m (Beverloo's "
                            f"empty annulus, k = {k:g}): the particles cannot pass, no model gives a rate")
    return fraction


def size_factor(m: int, outlet: float, particle_diameter: float, k: float) -> float:
    """(1 − k d/D)^(m + 3/2): W(D, d)/W(D, 0) of a model whose W ∝ A_o(D) √(g D) (module docstring)."""
    return effective_fraction(outlet, particle_diameter, k) ** (m + 1.5)


def describe(particle_diameter: float | None, k: float, geometry: str) -> str:
    """What the result says about its size term: D − k·d for a cone's outlet diameter, B − k·d for a wedge's
    (a slot's) width."""
    if particle_diameter is None:
        return NO_SIZE_TERM
    outlet = "B" if geometry == "wedge" else "D"
    return (f"effective outlet {outlet} − k·d with k = {k:g}, d = {particle_diameter:g} m (Beverloo's empty annulus, "
            "docs/reference.md §4.8)")
