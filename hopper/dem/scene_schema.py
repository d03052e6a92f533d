"""The tables of a DEM scene (the keys and their defaults: hopper.dem.scene's docstring), each read and checked on
its own with the package's field helpers (hopper.schema: a finite TOML number, an integer, a choice, ...): a
contact law (contact_laws), the hopper's geometry, the extra walls. `read_scene` gives the fields of a Scene;
hopper.dem.scene.scene_from_dict checks the whole against the machine. Every user error raises InvalidInput naming
the key.
"""
from __future__ import annotations

import math

import numpy as np

from hopper import schema
from hopper.dem import measure
from hopper.dem.cells import MIN_PERIODIC_CELLS
from hopper.dem.contact import DASHPOT_ONSETS, FRICTION_LIMITS, TANGENTIAL_HISTORIES, TORQUE_ARMS, ContactLaw
from hopper.dem.walls import Wall, wall_distance
from hopper.errors import InvalidInput
from hopper.schema import boolean, choice, integer, number
from hopper.validation import DENSITY_RANGE, GEOMETRIES, GRAVITY_RANGE, LENGTH_RANGE

#: standard acceleration of gravity, m/s² (3rd CGPM, 1901)
STANDARD_GRAVITY = 9.80665
#: the kernels keep a particle's nearby walls in a 64-bit mask (63 walls)
MAX_WALLS = 63
#: ... less the hopper's own (at most 5; 7 in a 3D wedge with walled depth, which leaves 56)
MAX_EXTRA_WALLS = 58
#: hopper.depth_boundary of a 3D wedge
DEPTH_BOUNDARIES = ("periodic", "walls")
#: run.dashpot_velocity: the velocity the dashpots and the contact histories see (hopper.dem.integrate.advance)
DASHPOT_VELOCITIES = ("predicted", "half_step")

_KEYS = {
    "scene": {"dimension", "seed", "gravity", "name"},
    "particles": {"count", "diameter", "dispersity", "density"},
    "contact": {"stiffness", "friction", "restitution", "damping_rate", "tangential_stiffness_ratio",
                "tangential_damping_ratio", "hertz", "hertz_reference_speed", "rolling_friction",
                "rolling_stiffness_ratio", "rolling_damping_ratio", "friction_limit", "dashpot_onset", "torque_arm",
                "tangential_history"},
    "hopper": {"geometry", "half_angle", "outlet", "height", "bin_height", "width", "depth", "depth_boundary"},
    "fill": {"bottom", "top", "radius", "velocity", "solid_fraction", "settle_steps", "ke_threshold",
             "settle_time_max"},
    "run": {"dt", "steps_per_collision", "skin", "discharge_time", "discharge_steps", "reinsert", "remove_below",
            "chunk_steps", "dashpot_velocity", "stop_after_window", "max_particle_steps"},
    "measure": {"window", "fields", "cell", "mass_flow_threshold", "band", "blocks"},
}

_KEYS["wall_contact"] = _KEYS["contact"]

_WALL_KEYS = {"type", "a", "b", "point", "normal", "name"}
_REQUIRED = {"scene": {"dimension"}, "particles": {"count", "diameter", "density"},
             "contact": {"stiffness", "friction"}, "hopper": {"half_angle", "outlet"}}


def _table(data: dict, name: str) -> dict:
    """The DEM table [name] with its keys (_KEYS) and required keys (_REQUIRED), {} if absent."""
    return schema.table(data, name, _KEYS[name], _REQUIRED.get(name, ()))


def contact_laws(data: dict) -> tuple[ContactLaw, ContactLaw, float | None]:
    """The particle and the wall contact law of a scene's [contact] and [wall_contact] tables (the wall's missing
    keys taken from [contact]) and the Hertz reference speed (m/s, None for linear springs); InvalidInput names the
    key. The one check of these tables, for DEM scenes and for the DEM tables of a design scene (hopper.scene)."""
    ct = _table(data, "contact")
    law, v_ref = _law(ct, "contact")
    wall_law, v_ref_w = _law(_table(data, "wall_contact"), "wall_contact", ct)
    return law, wall_law, v_ref or v_ref_w


def _law(t: dict, table: str, base: dict | None = None) -> tuple[ContactLaw, float | None]:
    merged = dict(base or {})
    merged.update(t)
    if "restitution" in t and "damping_rate" in t:
        raise InvalidInput(f"{table}: give restitution or damping_rate, not both")
    if "restitution" in t:
        merged.pop("damping_rate", None)
    if "damping_rate" in t:
        merged.pop("restitution", None)
    kw = {}
    for key in ("stiffness", "friction", "restitution", "damping_rate", "tangential_stiffness_ratio",
                "tangential_damping_ratio", "rolling_friction", "rolling_stiffness_ratio", "rolling_damping_ratio"):
        if key in merged:
            kw[key] = number(merged, table, key, nonneg=True)
    if "stiffness" not in kw or kw["stiffness"] <= 0:
        raise InvalidInput(f"{table}.stiffness must be positive")
    if "restitution" in kw and not 0 < kw["restitution"] <= 1:
        raise InvalidInput(f"{table}.restitution must be in (0, 1], got {kw['restitution']:g}")
    for key, allowed in (("friction_limit", FRICTION_LIMITS), ("dashpot_onset", DASHPOT_ONSETS),
                         ("torque_arm", TORQUE_ARMS), ("tangential_history", TANGENTIAL_HISTORIES)):
        if key in merged:
            kw[key] = choice(merged, table, key, allowed)
    hertz = boolean(merged, table, "hertz", False)
    v_ref = number(merged, table, "hertz_reference_speed", None, positive=True)
    if hertz and v_ref is None:
        raise InvalidInput(f"{table}.hertz_reference_speed is needed with hertz = true (it sets the time step)")
    try:
        return ContactLaw(hertz=hertz, **kw), v_ref
    except InvalidInput as exc:
        raise InvalidInput(f"{table}.{exc}") from None


def _extra_wall(w: dict, k: int, dim: int) -> Wall:
    name = f"walls[{k}]"
    if not isinstance(w, dict):
        raise InvalidInput(f"{name} must be a table")
    unknown = set(w) - _WALL_KEYS
    if unknown:
        raise InvalidInput(f"unknown key {name}.{sorted(unknown)[0]}")
    schema.text(w, name, "name")
    kind = w.get("type")
    if kind == "plane":
        keys, n = ("point", "normal"), 3
    elif kind in ("segment", "extruded", "revolved"):
        if (kind == "segment") != (dim == 2):
            raise InvalidInput(f"{name}.type = {kind!r} does not fit scene.dimension = {dim}")
        keys, n = ("a", "b"), 2
    else:
        raise InvalidInput(f"{name}.type must be plane, segment, extruded or revolved, got {kind!r}")
    for key in keys:
        if key not in w:
            raise InvalidInput(f"missing key {name}.{key} (a {kind} needs {' and '.join(keys)})")
    a, b = (schema.coords(f"{name}.{key}", w[key], n) for key in keys)
    return Wall(kind, a, b, w.get("name", name))


def _blocks_outlet(wall: Wall, r0: float, d_min: float) -> bool:
    """True if the wall leaves no gap of one particle diameter open across the outlet (sampled along x)."""
    row = wall.packed()
    xs = np.linspace(-r0, r0, 201)
    best = run = 0
    for s in xs:
        run = run + 1 if wall_distance(row, s, 0.0, 0.0)[0] > 0.5 * d_min else 0
        best = max(best, run)
    return best * (xs[1] - xs[0]) < d_min


def _geometry(ho: dict, dim: int, d_max: float) -> tuple[str, float | None, str | None]:
    """(geometry, depth, depth_boundary) of the [hopper] table: a 3D wedge needs hopper.depth (and may say
    hopper.depth_boundary); the other geometries take neither."""
    geometry = choice(ho, "hopper", "geometry", GEOMETRIES, "cone" if dim == 3 else "wedge")
    if dim == 2 and geometry != "wedge":
        raise InvalidInput(f"hopper.geometry = {geometry!r}: discs (scene.dimension = 2) flow in a plane, the "
                           "geometry is \"wedge\"")
    if dim == 2 or geometry == "cone":
        for key in ("depth", "depth_boundary"):
            if key in ho:
                raise InvalidInput(f"hopper.{key} is only for a 3D wedge (scene.dimension = 3, hopper.geometry = "
                                   f"\"wedge\"){'; 2D is per metre of depth' if dim == 2 else ''}")
        return geometry, None, None
    if "depth" not in ho:
        raise InvalidInput("missing key hopper.depth (a 3D wedge's length along the slot, m)")
    depth = number(ho, "hopper", "depth", bounds=LENGTH_RANGE)
    boundary = choice(ho, "hopper", "depth_boundary", DEPTH_BOUNDARIES, "periodic")
    if boundary == "walls" and depth <= d_max:
        raise InvalidInput(f"hopper.depth = {depth:g} m must be longer than the largest particle ({d_max:g} m) "
                           "between its end walls")
    return geometry, depth, boundary


def read_scene(data: dict) -> dict:
    """The fields of a Scene (hopper.dem.scene.Scene, all but `data`) from a scene dict as parsed from TOML, each table
    and key checked on its own; InvalidInput names the bad key. The checks of the whole scene against the machine are
    hopper.dem.scene.scene_from_dict's."""
    schema.tables(data, set(_KEYS) | {"walls"})
    sc = _table(data, "scene")
    schema.text(sc, "scene", "name")
    dim = sc["dimension"]
    if isinstance(dim, bool) or not isinstance(dim, int) or dim not in (2, 3):
        raise InvalidInput(f"scene.dimension must be the integer 2 (discs, wedge) or 3 (spheres, cone), got {dim!r}")
    seed = integer(sc, "scene", "seed", 0, minimum=0)
    gravity = number(sc, "scene", "gravity", STANDARD_GRAVITY, bounds=GRAVITY_RANGE)
    pa = _table(data, "particles")
    count = integer(pa, "particles", "count")
    diameter = number(pa, "particles", "diameter", bounds=LENGTH_RANGE)
    dispersity = number(pa, "particles", "dispersity", 0.0, nonneg=True)
    if dispersity >= 1:
        raise InvalidInput(f"particles.dispersity must be below 1, got {dispersity:g}")
    density = number(pa, "particles", "density", bounds=DENSITY_RANGE)
    law, wall_law, hertz_speed = contact_laws(data)
    ho = _table(data, "hopper")
    outlet = number(ho, "hopper", "outlet", bounds=LENGTH_RANGE)
    bin_height = number(ho, "hopper", "bin_height", 0.0, nonneg=True)
    d_max = diameter * (1 + dispersity)
    half = schema.half_angle(ho, "hopper")
    if half == 90.0:
        if "height" in ho:
            raise InvalidInput("hopper.height: a flat-bottomed bin (half_angle = 90) has no converging section")
        if "width" not in ho:
            raise InvalidInput("missing key hopper.width (needed with half_angle = 90)")
        width = number(ho, "hopper", "width", bounds=LENGTH_RANGE)
        if width <= outlet:
            raise InvalidInput(f"hopper.width = {width:g} m must exceed hopper.outlet = {outlet:g} m")
        if bin_height <= 0:
            raise InvalidInput("hopper.bin_height must be positive for a flat-bottomed bin")
        height = 0.0
    else:
        if "width" in ho:
            raise InvalidInput("hopper.width is only for flat-bottomed bins (half_angle = 90)")
        if "height" not in ho:
            raise InvalidInput("missing key hopper.height")
        height = number(ho, "hopper", "height", bounds=LENGTH_RANGE)
        width = None
    if outlet <= d_max:
        raise InvalidInput(f"hopper.outlet = {outlet:g} m must be wider than the largest particle ({d_max:g} m)")
    geometry, depth, depth_boundary = _geometry(ho, dim, d_max)
    walls_in = data.get("walls", [])
    if not isinstance(walls_in, list):
        raise InvalidInput("[[walls]] must be an array of tables")
    most = min(MAX_EXTRA_WALLS, MAX_WALLS - 7) if depth_boundary == "walls" else MAX_EXTRA_WALLS
    if len(walls_in) > most:
        raise InvalidInput(f"[[walls]]: at most {most} extra walls, got {len(walls_in)}")
    extra = tuple(_extra_wall(w, k, dim) for k, w in enumerate(walls_in))
    for k, w in enumerate(extra):
        if _blocks_outlet(w, 0.5 * outlet, diameter * (1 - dispersity)):
            raise InvalidInput(f"walls[{k}] closes the outlet (less than one particle diameter stays open)")
    fi = _table(data, "fill")
    fill = {
        "bottom": number(fi, "fill", "bottom", None),
        "top": number(fi, "fill", "top", None),
        "radius": number(fi, "fill", "radius", None, positive=True),
        "velocity": number(fi, "fill", "velocity", 0.0),
        "solid_fraction": number(fi, "fill", "solid_fraction", 0.2 if dim == 3 else 0.3, positive=True),
        "settle_steps": integer(fi, "fill", "settle_steps", None, minimum=0),
        "ke_threshold": number(fi, "fill", "ke_threshold", 1e-4, positive=True),
        "settle_time_max": number(fi, "fill", "settle_time_max", None, positive=True),
    }
    if fill["solid_fraction"] >= 0.5:
        raise InvalidInput("fill.solid_fraction must be below 0.5 (random placement cannot pack denser)")
    ru = _table(data, "run")
    run = {
        "dt": number(ru, "run", "dt", None, positive=True),
        "steps_per_collision": number(ru, "run", "steps_per_collision", 20.0, positive=True),
        "skin": number(ru, "run", "skin", 0.2 * d_max, positive=True),
        "discharge_time": number(ru, "run", "discharge_time", None, positive=True),
        "discharge_steps": integer(ru, "run", "discharge_steps", None),
        "reinsert": boolean(ru, "run", "reinsert", False),
        "remove_below": number(ru, "run", "remove_below", -d_max),
        "chunk_steps": integer(ru, "run", "chunk_steps", 200),
        "dashpot_velocity": choice(ru, "run", "dashpot_velocity", DASHPOT_VELOCITIES, "predicted"),
        "stop_after_window": boolean(ru, "run", "stop_after_window", False),
        "max_particle_steps": number(ru, "run", "max_particle_steps", None, positive=True),
    }
    if run["discharge_time"] is None and run["discharge_steps"] is None:
        raise InvalidInput("missing key run.discharge_time (or run.discharge_steps)")
    if run["remove_below"] >= 0:
        raise InvalidInput("run.remove_below must be below the outlet (negative)")
    if run["skin"] > d_max:
        raise InvalidInput(f"run.skin = {run['skin']:g} m must not exceed the largest particle diameter "
                           f"({d_max:g} m): the neighbour lists grow as the skin cubed")
    if depth_boundary == "periodic":
        shortest = MIN_PERIODIC_CELLS * (d_max + run["skin"])
        if depth < shortest:
            raise InvalidInput(
                f"hopper.depth = {depth:g} m is too short for a periodic depth: the cell list needs at least "
                f"{MIN_PERIODIC_CELLS} cells of d_max + run.skin along it, {shortest:g} m "
                f"({shortest / diameter:.3g} d)")
    me = _table(data, "measure")
    window = me.get("window", [0.1, 0.6])
    top = math.inf if run["reinsert"] else 1.0
    if not isinstance(window, (list, tuple)) or len(window) != 2:
        raise InvalidInput(f"measure.window must be a list [start, end], got {window!r}")
    window = [schema.finite(f"measure.window[{k}]", c) for k, c in enumerate(window)]
    if not 0 <= window[0] < window[1] <= top:
        raise InvalidInput(f"measure.window must be [start, end], fractions of the initial contents with "
                           f"0 ≤ start < end ≤ 1 (above 1 only with run.reinsert), got {window!r}")
    meas = {
        "window": [float(window[0]), float(window[1])],
        "fields": boolean(me, "measure", "fields", True),
        "cell": number(me, "measure", "cell", 2.0 * diameter, positive=True),
        "mass_flow_threshold": number(me, "measure", "mass_flow_threshold", measure.MASS_FLOW_INDEX_THRESHOLD,
                                    positive=True),
        "band": number(me, "measure", "band", 2.0 * diameter, positive=True),
        "blocks": integer(me, "measure", "blocks", 8, minimum=2),
    }
    return dict(dim=dim, seed=seed, gravity=gravity, count=count, diameter=diameter, dispersity=dispersity,
                density=density, particle_law=law, wall_law=wall_law, hertz_speed=hertz_speed, half_angle_deg=half,
                width=width, outlet=outlet, height=height, bin_height=bin_height, extra_walls=extra, fill=fill,
                run=run, measure=meas, geometry=geometry, depth=depth, depth_boundary=depth_boundary)
