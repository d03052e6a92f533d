"""One DEM scene per half-angle, from the scene a sweep is given.

Each swept scene keeps the given scene's material, outlet (so the outlet-to-particle ratio), converging-section
height H, bin height and seed, and changes the half-angle θ_w. Its particle count is chosen so that the fill reaches
the same height h_f above the outlet:

    N(θ_w) = N_0 · V(h_f; θ_w) / V(h_f; θ_0),   V(h_f; θ_0) = Σ v_p / ν,

V(h; θ) the volume of the hopper up to height h (a cone frustum, or per metre of depth a trapezium in a wedge, 2D or
3D, and above H the bin's cylinder or slab), N_0 and Σ v_p the count and particle volume of the given scene (at θ_0), ν the solid
fraction of the material in steady flow (from its calibration). The discharge time grows with N, and the bin is made
tall enough to hold the particles as they are poured (`pour_bin_height`; above h_f it stays empty once they have
settled). `--quick` scales N_0 down to QUICK_PARTICLES at θ_0.
"""
from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from hopper.dem.budget import MAX_PARTICLE_STEPS, worst_work
from hopper.dem.scene import MAX_STATIC_OVERLAP, Scene, scene_from_dict, unchecked_scene
from hopper.dem.scene_schema import contact_laws
from hopper.errors import InvalidInput

#: --quick: particles at the given scene's half-angle (the others follow from the fill height): a first look. Enough
#: to fill the converging section of the example cone (12 d high at an outlet of 8 d), where the mass-flow index is
#: measured; with fewer, the free surface passes through the measuring slabs during the window
QUICK_PARTICLES = {2: 400, 3: 1500}
#: fill keys that fix the fill region in metres: they would not follow the half-angle
_FIXED_FILL = ("bottom", "top", "radius")


def check_sweepable(scene: Scene) -> None:
    """A sweep changes the half-angle of a converging hopper; refuse scenes where that means nothing."""
    if scene.flat:
        raise InvalidInput("the scene has a flat-bottomed bin ([hopper] half_angle = 90): a sweep needs a converging "
                           "hopper with half_angle, outlet and height")
    if scene.extra_walls:
        raise InvalidInput("the scene has extra [[walls]]: they would not follow the half-angle of a sweep; remove them")
    if not scene.measure["fields"]:
        raise InvalidInput("measure.fields = false: a sweep needs the velocity fields (the mass-flow index); remove it")
    fixed = [k for k in _FIXED_FILL if k in scene.data.get("fill", {})]
    if fixed:
        raise InvalidInput(f"fill.{fixed[0]} is set: a fixed fill region would not follow the half-angle of a sweep; "
                           "remove it (the fill then follows the hopper)")


def hopper_volume(geometry: str, r0: float, tan_t: float, height: float, top: float) -> float:
    """Volume (a cone, m³) or volume per metre of depth (a wedge, m²) of the hopper up to `top` above the outlet:
    converging section of outlet radius (or half-width) r0, wall slope tan_t and height `height`, then the bin."""
    h = min(top, height)
    r = r0 + h * tan_t
    rt = r0 + height * tan_t
    above = max(top - height, 0.0)
    if geometry == "cone":
        return math.pi / 3.0 * h * (r0 * r0 + r0 * r + r * r) + math.pi * rt * rt * above
    return h * (r0 + r) + 2.0 * rt * above


def height_for_volume(geometry: str, r0: float, tan_t: float, height: float, volume: float) -> float:
    """The height above the outlet up to which the hopper (as in `hopper_volume`) holds `volume` (bisection)."""
    lo, hi = 0.0, max(height, r0, 1e-12)
    while hopper_volume(geometry, r0, tan_t, height, hi) < volume:
        hi *= 2.0
    for _ in range(100):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if hopper_volume(geometry, r0, tan_t, height, mid) < volume else (lo, mid)
    return 0.5 * (lo + hi)


def _particle_volume(scene: Scene) -> float:
    """The particles' volume (m³), per metre of depth in a wedge (m²: discs' area, or a 3D wedge's over its depth),
    as hopper_volume."""
    rad = scene.radii()
    volume = float(np.sum(4.0 / 3.0 * math.pi * rad**3 if scene.dim == 3 else math.pi * rad**2))
    return volume / scene.plane_depth if scene.plane_flow else volume


def fill_height(scene: Scene, solid_fraction: float) -> float:
    """h_f: the height above the outlet that the scene's particles fill at solid fraction ν."""
    return height_for_volume(scene.geometry, 0.5 * scene.outlet, math.tan(scene.theta), scene.height,
                             _particle_volume(scene) / solid_fraction)


def pour_bin_height(scene: Scene, half_angle: float, count: int, scale: float = 1.0) -> float:
    """A bin height that holds `count` of the scene's particles as poured at `half_angle` (at fill.solid_fraction,
    inside a region one d_max narrower than the walls) in the scene's hopper with its outlet and converging height
    times `scale`, with 10 % to spare; at least the scene's own bin height."""
    outlet, height = scene.outlet * scale, scene.height * scale
    r0 = max(0.5 * outlet - scene.d_max, 0.25 * outlet)
    volume = _particle_volume(scene) * count / scene.count / scene.fill["solid_fraction"]
    top = height_for_volume(scene.geometry, r0, math.tan(math.radians(half_angle)), height, volume)
    return max(scene.bin_height, 1.1 * top + scene.d_max - height)


def resize(data: dict, scene: Scene, half_angle: float, ratio: float, scale: float = 1.0,
           time_factor: float | None = None) -> int:
    """In `data` (the dict of `scene`, to be changed in place): `ratio` times the scene's particles, a bin that holds
    them as poured at `half_angle` in the hopper scaled by `scale` (pour_bin_height), and run.discharge_time (or
    discharge_steps) lengthened by `time_factor` (default `ratio`; never shortened). Returns the new count."""
    count = max(1, int(round(scene.count * ratio)))
    data["particles"]["count"] = count
    data["hopper"]["bin_height"] = pour_bin_height(scene, half_angle, count, scale)
    run = data.setdefault("run", {})
    for key in ("discharge_time", "discharge_steps"):
        if key in run:
            scaled = run[key] * max(1.0, ratio if time_factor is None else time_factor)
            run[key] = int(math.ceil(scaled)) if key == "discharge_steps" else float(scaled)
    return count


def quick(scene: Scene) -> Scene:
    """The scene with QUICK_PARTICLES particles (everything else kept)."""
    data = scene.to_dict()
    data["particles"]["count"] = min(scene.count, QUICK_PARTICLES[scene.dim])
    return scene_from_dict(data)


def at_half_angle(scene: Scene, half_angle: float, solid_fraction: float) -> Scene:
    """The swept scene at `half_angle` (degrees): module docstring."""
    if not 0.0 < half_angle < 90.0:
        raise InvalidInput(f"half-angle {half_angle:g}°: must be between 0 and 90° (from the vertical)")
    h_f = fill_height(scene, solid_fraction)
    r0, H = 0.5 * scene.outlet, scene.height
    ratio = (hopper_volume(scene.geometry, r0, math.tan(math.radians(half_angle)), H, h_f)
             / hopper_volume(scene.geometry, r0, math.tan(scene.theta), H, h_f))
    data = scene.to_dict()
    data["hopper"]["half_angle"] = float(half_angle)
    count = resize(data, scene, half_angle, ratio)
    data["scene"]["name"] = f"{scene.name}, half-angle {half_angle:g}°"
    try:
        return scene_from_dict(data)
    except InvalidInput as exc:
        raise InvalidInput(f"the scene swept to {half_angle:g}° ({count} particles): {exc}") from None


def check_max_overlap(max_overlap: float | None) -> float:
    """--max-overlap: a fraction of the smallest diameter in (0, MAX_STATIC_OVERLAP], None for MAX_STATIC_OVERLAP;
    InvalidInput otherwise."""
    if max_overlap is None:
        return MAX_STATIC_OVERLAP
    if not (math.isfinite(max_overlap) and 0.0 < max_overlap <= MAX_STATIC_OVERLAP):
        raise InvalidInput(f"--max-overlap {max_overlap:g}: must be above 0 and at most {MAX_STATIC_OVERLAP:g} (the "
                           "largest static overlap a DEM scene accepts), as a fraction of the smallest diameter")
    return float(max_overlap)


def _round_up(x: float) -> float:
    """x rounded up to three significant figures, strictly above x."""
    unit = 10.0 ** (math.floor(math.log10(x)) - 2)
    return math.ceil(x / unit * (1.0 + 1e-12)) * unit


def stiffen(data: dict, max_overlap: float, seeds: Sequence[int]) -> dict[str, float]:
    """Raise, in the scene dict `data`, the stiffness of [contact] and then of [wall_contact] (which takes
    [contact]'s unless it gives its own) where the fill's weight would press the contacts together by `max_overlap`
    of the smallest diameter or more for any of the fill seeds `seeds` (the estimate of Scene.static_overlap, δ ∝ F/K
    for linear springs and δ ∝ (F/K)^(2/3) for Hertz): to K (δ/δ_max), or K (δ/δ_max)^(3/2), rounded up at the third
    significant figure, so the estimate falls just below δ_max. The other constants of the law (restitution, the
    friction and rolling coefficients, the ratios to K) are kept, and the time step follows K when it is set by
    run.steps_per_collision. A sweep over outlets keeps the fill height in outlet diameters, so the weight on a contact
    grows with the outlet; this holds the overlap, the inverse of the stiffness number κ = d/δ, at δ_max above the
    outlet where it reaches it. Returns {table: the stiffness it had} for each law raised (empty: none)."""
    raised = {}
    for table, which in (("contact", 0), ("wall_contact", 1)):
        worst = max(unchecked_scene({**data, "scene": {**data["scene"], "seed": int(s)}}).static_overlap()[table]
                    for s in seeds)
        if worst < max_overlap:
            continue
        law = contact_laws(data)[which]
        stiffness = _round_up(law.stiffness * (worst / max_overlap) ** (1.5 if law.hertz else 1.0))
        data.setdefault(table, {})["stiffness"] = stiffness
        raised[table] = law.stiffness
    return raised


def check_max_particle_steps(max_particle_steps: float | None) -> float | None:
    """--max-particle-steps: None, or a number of particle-steps at least the package's MAX_PARTICLE_STEPS (it
    raises the limit); InvalidInput otherwise."""
    if max_particle_steps is None:
        return None
    if not (math.isfinite(max_particle_steps) and max_particle_steps >= MAX_PARTICLE_STEPS):
        raise InvalidInput(f"--max-particle-steps {max_particle_steps:g}: must be at least {MAX_PARTICLE_STEPS:.0e}, "
                           "the limit a DEM scene has without it (it raises that limit for the large outlets)")
    return float(max_particle_steps)


def allow_work(data: dict, max_particle_steps: float | None) -> None:
    """Set run.max_particle_steps = `max_particle_steps` in the scene dict `data` if its run may take more than
    MAX_PARTICLE_STEPS at its step limits (hopper.dem.budget.worst_work). The limits are the settle cap (10 free-fall
    times) and the discharge cap, which a sweep scales by N/W from the given scene's (there eight or so full
    discharges): a run stops once its steady window has passed, for the 20° cone at D/d = 24 about 13 times sooner
    than that. Scenes within the package's limit are not changed (None: none is)."""
    if max_particle_steps is not None and worst_work(unchecked_scene(data)) > MAX_PARTICLE_STEPS:
        data.setdefault("run", {})["max_particle_steps"] = max_particle_steps


def at_outlet(scene: Scene, outlet_ratio: float, half_angle: float, solid_fraction: float,
              max_overlap: float | None = None, seeds: Sequence[int] = (),
              max_particle_steps: float | None = None) -> Scene:
    """The swept scene at `half_angle` (deg) with an outlet of `outlet_ratio` mean particle diameters (D/d, or B/d
    for a slot), keeping the converging height and the fill height in outlet diameters (H/D and h_f/D of the given
    scene), so that only D/d changes. The particle count follows from the volume as in `at_half_angle`; the discharge
    time is lengthened by N/W, W ∝ D^(5/2) (cone) or B^(3/2) per metre (slot), Beverloo's scaling. Where the deeper
    fill would press the contacts together by `max_overlap` of the smallest diameter or more (None: MAX_STATIC_OVERLAP;
    for any of the fill seeds `seeds`, default the scene's own), the contacts are stiffened just enough (`stiffen`).
    A scene whose run may take more than the package's work limit gets `max_particle_steps` as its own limit
    (`allow_work`; None: it is refused)."""
    if not (math.isfinite(outlet_ratio) and outlet_ratio > 1.0):
        raise InvalidInput(f"--outlets: {outlet_ratio:g} particle diameters is not an outlet (need more than 1)")
    if not 0.0 < half_angle < 90.0:
        raise InvalidInput(f"half-angle {half_angle:g}°: must be between 0 and 90° (from the vertical)")
    max_overlap = check_max_overlap(max_overlap)
    scale = outlet_ratio * scene.diameter / scene.outlet
    h_f = fill_height(scene, solid_fraction)
    r0, H = 0.5 * scene.outlet, scene.height
    ratio = (hopper_volume(scene.geometry, r0 * scale, math.tan(math.radians(half_angle)), H * scale, h_f * scale)
             / hopper_volume(scene.geometry, r0, math.tan(scene.theta), H, h_f))
    data = scene.to_dict()
    data["hopper"].update(half_angle=float(half_angle), outlet=scene.outlet * scale, height=H * scale)
    count = resize(data, scene, half_angle, ratio, scale, ratio / scale ** (2.5 if scene.geometry == "cone" else 1.5))
    data["scene"]["name"] = f"{scene.name}, half-angle {half_angle:g}°, outlet {outlet_ratio:g} d"
    try:
        stiffen(data, max_overlap, seeds or [scene.seed])
        allow_work(data, check_max_particle_steps(max_particle_steps))
        return scene_from_dict(data)
    except InvalidInput as exc:
        raise InvalidInput(f"the scene swept to {half_angle:g}° and D/d = {outlet_ratio:g} ({count} particles): "
                           f"{exc}") from None


def with_seed(scene: Scene, seed: int) -> Scene:
    """The scene filled from fill seed `seed` ([scene] seed; everything else kept)."""
    if seed == scene.seed:
        return scene
    data = scene.to_dict()
    data["scene"]["seed"] = int(seed)
    return scene_from_dict(data)


#: the outlet-to-particle diameter ratio below which the mean number of glass beads discharged between two clogs of a
#: flat-bottomed 3D silo diverges: R_c = 4.94 ± 0.03 (Zuriguel, Garcimartín, Maza, Pugnaloni & Pastor 2005, Phys.
#: Rev. E 71, 051303, as quoted in Zuriguel's review, arXiv:1412.5806 [R]: not read in the original). Thomas &
#: Durian (2015, Phys. Rev. Lett. 114, 178001) argue for an exponential growth instead, so that clogs become rare above
#: it but never impossible.
CLOGGING_RATIO_3D = 4.94


def clogging_warnings(scene: Scene) -> list[str]:
    """What the literature says about clogging at the scene's outlet, before a sweep starts (empty if nothing):
    discs in 2D can clog at any outlet width (Janda, Zuriguel, Garcimartín, Pugnaloni & Maza 2008, EPL 84, 44002: no
    critical outlet size in a 2D silo, the probability of a jam falls off exponentially with the outlet [R]); a 3D
    circular outlet below CLOGGING_RATIO_3D particle diameters clogs after a finite mean discharge; for a 3D slot no
    threshold was found. A run that clogs has no flow pattern and is left out of the transition
    (hopper.crosscheck.points)."""
    ratio = scene.outlet / scene.diameter
    if scene.dim == 2:
        return [f"the slot is {ratio:.3g} disc diameters wide: discs in a 2D silo can clog at any outlet width "
                "(Janda et al. 2008, EPL 84, 44002), more often the steeper the walls; a run that clogs gets no flow "
                "pattern and is left out of the transition"]
    if scene.geometry == "cone" and ratio < CLOGGING_RATIO_3D:
        return [f"the outlet is {ratio:.3g} particle diameters wide, below the {CLOGGING_RATIO_3D:g} at which the mean "
                "discharge between clogs of glass beads diverges (Zuriguel et al. 2005, Phys. Rev. E 71, 051303): "
                "most runs will clog and get no flow pattern"]
    return []
