"""The pure maps of a DEM calibration (hopper.dem.calibrate; docs/reference.md §13): a stress tensor to Jenike's φ,
the wall yield locus fitted to the wall loads, the scene's stress level, the stiffness number and the pressure that
gives one, the time step of the cells, and the means with their standard errors.
"""
from __future__ import annotations

import math

import numpy as np

from hopper.dem.contact import ContactLaw, collision_time_eq13_2
from hopper.dem.measure import section_area
from hopper.dem.scene import Scene
from hopper.dem.system import particle_mass
from hopper.errors import SolverFailure

#: a Hertz contact's time step is taken at this multiple of the overlap under the mean contact force
HERTZ_OVERLAP_FACTOR = 10.0


def jenike_angle(sigma: np.ndarray, dim: int) -> dict:
    """φ (deg) from a compressive-positive stress tensor under the Jenike–Shield assumptions (module docstring):
    sin φ = (σ_1 − σ_3)/(σ_1 + σ_3) with the principal stresses of the flow plane (x, y); in 3D the full tensor's
    if σ_zz lies outside them. Also: stress_ratio σ_xy/σ_yy (μ_eff of the μ(I) literature), principal_angle (deg,
    of σ_1 from the flow direction x; 45° when coaxial in simple shear), normal_stress_difference
    (σ_xx − σ_yy)/σ_yy, intermediate (3D: b = (σ_2 − σ_3)/(σ_1 − σ_3) of the full tensor)."""
    s = 0.5 * (sigma + sigma.T)
    sxx, syy, sxy = s[0, 0], s[1, 1], s[0, 1]
    centre = 0.5 * (sxx + syy)
    radius = math.hypot(0.5 * (sxx - syy), sxy)
    s1, s3 = centre + radius, centre - radius
    plane = True
    out = {"intermediate": None, "intermediate_reason": "plane flow (discs): no intermediate principal stress"}
    if dim == 3:
        ev = np.linalg.eigvalsh(s)
        e3, e2, e1 = ev
        out["intermediate"] = float((e2 - e3) / (e1 - e3)) if e1 > e3 else None
        out["intermediate_reason"] = "" if e1 > e3 else "σ_1 = σ_3: b = (σ_2 − σ_3)/(σ_1 − σ_3) is undefined"
        if not s3 <= s[2, 2] <= s1:
            s1, s3, plane = float(e1), float(e3), False
    if not centre > 0:
        raise SolverFailure("the sheared cell carries no compressive stress (σ_xx + σ_yy ≤ 0): no steady flow")
    out.update(phi=math.degrees(math.asin(min(1.0, (s1 - s3) / (s1 + s3)))), stress_ratio=abs(sxy) / syy,
               principal_angle=math.degrees(0.5 * math.atan2(2.0 * abs(sxy), sxx - syy)),
               normal_stress_difference=(sxx - syy) / syy, phi_plane=plane)
    return out


def mean_error(values) -> tuple[float, float]:
    a = np.asarray(values, float)
    return float(a.mean()), float(a.std(ddof=1) / math.sqrt(len(a))) if len(a) > 1 else math.inf


def weighted_mean(values, errors) -> tuple[float, float]:
    v, e = np.asarray(values, float), np.asarray(errors, float)
    if not np.all(np.isfinite(e) & (e > 0)):
        return float(v.mean()), float(np.max(e))
    w = 1.0 / e**2
    return float(np.sum(w * v) / np.sum(w)), float(1.0 / math.sqrt(np.sum(w)))


def scene_stress(scene: Scene) -> float:
    """The scene's stress level (Pa): the weight of its fill over the hopper's widest cross-section, g Σm / A
    (A = π r_top² in a cone, 2 r_top L in a 3D wedge of depth L, 2 r_top per unit depth in 2D), the estimate behind
    Scene.static_overlap."""
    mass = float(np.sum(particle_mass(scene.dim, scene.radii(), scene.density)))
    area = section_area(scene.top_radius, scene.plane_depth)
    return scene.gravity * mass / area


def contact_overlap(law: ContactLaw, dim: int, d: float, pressure: float) -> float:
    """Overlap of two mean particles (R* = d/4) pressed by the mean contact force P d^(dim−1) [D]."""
    force = pressure * d ** (dim - 1)
    if law.hertz:
        return (force / (law.stiffness * math.sqrt(0.25 * d))) ** (2.0 / 3.0)
    return force / law.stiffness


def stiffness_number(law: ContactLaw, dim: int, d: float, pressure: float) -> float:
    """κ = d/δ: the mean diameter over the overlap under the mean contact force (linear: κ = K/(P d^(dim−2)))."""
    return d / contact_overlap(law, dim, d, pressure)


def pressure_for_stiffness(law: ContactLaw, dim: int, d: float, kappa: float) -> float:
    """The pressure (Pa) at which stiffness_number is kappa."""
    delta = d / kappa
    force = law.stiffness * math.sqrt(0.25 * d) * delta**1.5 if law.hertz else law.stiffness * delta
    return force / d ** (dim - 1)


def time_step(scene: Scene, pressure: float) -> float:
    """The scene's time step (docs/reference.md §11.3); for Hertz contacts no larger than t_c/steps_per_collision at
    HERTZ_OVERLAP_FACTOR times the overlap under the mean contact force (the shear cell's contacts may be pressed
    harder than the scene's reference impact)."""
    dt = scene.time_step()
    law = scene.particle_law
    if law.hertz:
        m = float(particle_mass(scene.dim, np.array([0.5 * scene.d_min]), scene.density)[0])
        reff = 0.25 * scene.d_min
        delta = HERTZ_OVERLAP_FACTOR * contact_overlap(law, scene.dim, scene.diameter, pressure)
        h = math.sqrt(reff * delta)
        tc = collision_time_eq13_2(m, law.stiffness * h, law.dashpot(0.5 * m) * h)
        steps = scene.run["steps_per_collision"]
        dt = min(dt, tc / steps)
    return dt

#: the wall yield locus misses the origin only where its intercept exceeds this many of its own standard errors
INTERCEPT_SIGNIFICANCE = 2.0
#: the resolution (deg) φ_w is reported to (`hopper dem calibrate` prints two decimals): an intercept that moves φ_w
#: at the smallest load by less than this does not matter to any answer [D, a convention]
PHI_W_RESOLUTION = 0.01


def passes_through_origin(fit: dict, smallest_load: float) -> bool:
    """True unless the intercept a of fit_wall_locus both is significant, |a| > INTERCEPT_SIGNIFICANCE × its
    standard error, and matters: the wall friction angle at the smallest normal stress σ_min (Pa) of the affine fit,
    atan(a/σ_min + b), differs from the through-origin φ_w = atan b_0 by PHI_W_RESOLUTION or more (docs/reference.md
    §13.3). Significance alone is not enough: every wall contact at its Coulomb limit makes τ_w/σ_w exact to rounding,
    so the fit resolves intercepts of 1e-4 of the loads that change φ_w by thousandths of a degree."""
    if abs(fit["intercept"]) <= INTERCEPT_SIGNIFICANCE * fit["intercept_error"]:
        return True
    at_smallest = math.degrees(math.atan(fit["intercept"] / smallest_load + fit["slope"]))
    return abs(at_smallest - math.degrees(math.atan(fit["slope0"]))) < PHI_W_RESOLUTION


def fit_wall_locus(sigma: np.ndarray, tau: np.ndarray, tau_error: np.ndarray) -> dict:
    """Least squares of τ = b σ (through the origin) and τ = a + b σ, every load weighted alike (as in a wall
    friction test). The errors are the larger of the propagated errors of the τ (σ is the servo's, far better
    known) and the scatter of the loads about the line (which also catches loads that did not reach the same
    state). Returns slope0, slope0_error, slope, slope_error, intercept, intercept_error."""
    s, t, e = (np.asarray(v, float) for v in (sigma, tau, tau_error))
    n = len(s)
    sxx = float(np.sum(s * s))
    b0 = float(np.sum(s * t) / sxx)
    var0 = float(np.sum(s * s * e * e)) / sxx**2
    if n > 1:
        var0 = max(var0, float(np.sum((t - b0 * s) ** 2)) / (n - 1) / sxx)
    out = {"slope0": b0, "slope0_error": math.sqrt(var0)}
    sm = float(np.mean(s))
    sdev = s - sm
    ss = float(np.sum(sdev * sdev))
    if n >= 2 and ss > 0:
        b = float(np.sum(sdev * t) / ss)
        a = float(np.mean(t)) - b * sm
        # propagated: b = Σ c_k τ_k with c = (σ − σ̄)/Σ(σ − σ̄)², a = Σ (1/n − σ̄ c_k) τ_k
        c = sdev / ss
        vb, va = float(np.sum(c * c * e * e)), float(np.sum((1.0 / n - sm * c) ** 2 * e * e))
        if n > 2:
            r2 = float(np.sum((t - a - b * s) ** 2)) / (n - 2)
            vb, va = max(vb, r2 / ss), max(va, r2 * (1.0 / n + sm * sm / ss))
        out.update(slope=b, slope_error=math.sqrt(vb), intercept=a, intercept_error=math.sqrt(va))
    else:
        out.update(slope=b0, slope_error=out["slope0_error"], intercept=0.0, intercept_error=math.inf)
    return out
