"""Design scenes: one TOML file that describes one hopper and one material, parsed once into validated values that
every model takes (`hopper design`).

Tables and keys (units in brackets; defaults in parentheses; docs/reference.md for the models):

[material]  phi [deg] (required); phi_w [deg] or wall_friction = [[σ1 kPa, φ_w deg], ...] (one of them);
            bulk_density [kg/m³] (required); particle_diameter [m]; particle_density [kg/m³];
            flow_function = [[σ1 kPa, σc kPa], ...] or flowability [-] (for the outlet design);
            b_coefficient [m] (the kinematic model's B, for a funnel-flow bin); annulus_k [-] (the discharge
            models' empty-annulus k of D − k d, 1.5: hopper.flow.size); name; source
[hopper]    geometry = "cone" | "wedge" (required); half_angle [deg] (required; 90 for a flat-bottomed bin);
            outlet [m] (required); bin_width [m] (diameter of a circular bin, width of a plane one); bin_height [m]
            (height of the vertical bin above the hopper; the wall loads, the funnel-flow field and the funnel-flow
            outlet design need bin_width and bin_height)
[fluid]     density [kg/m³], viscosity [Pa s]: the interstitial gas or liquid (air by default)
[analysis]  flow_pattern, discharge, wall_loads, outlet, funnel_flow, regime, dem: true or false (what to answer;
            by default everything the scene has the data for, and no DEM)
[particles], [contact], [wall_contact], [fill], [run], [measure]: the DEM's tables (hopper/dem/scene.py), run only
            when [analysis] dem = true; the particle diameter and density come from [material]. Each must be a
            table; [contact] and [wall_contact] are checked whenever given, as the DEM checks them (the regime
            check reads the contact stiffness from [contact])

Unknown tables and keys, missing required values, wrong types and out-of-range values are refused with a message
that names the key and the allowed range (InvalidInput); the fields are read with hopper.schema, and each number's
range is the API's own (hopper.validation: LENGTH_RANGE, DENSITY_RANGE, ...), so a value the API takes a scene
takes. A DEM scene (with [scene] dimension) is refused with the
command that runs it.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from hopper import defaults, schema
from hopper.errors import InvalidInput
from hopper.flow.correlations import BEVERLOO_K_SPHERES
from hopper.flow.size import annulus_k
from hopper.schema import number
from hopper.validation import (DENSITY_RANGE, FLOWABILITY_RANGE, FLUID_DENSITY_RANGE, FRICTION_ANGLE_RANGE, GEOMETRIES,
                               LENGTH_RANGE, VISCOSITY_RANGE, WALL_FRICTION_RANGE)

if TYPE_CHECKING:
    from hopper.dem.contact import ContactLaw
    from hopper.outlet.flowfunction import FlowFunction, WallFriction

AIR_DENSITY = 1.225
"""kg/m³: air at sea level, 15 °C, 101.325 kPa (the ISO 2533 / ICAO standard atmosphere) [R]."""
AIR_VISCOSITY = 1.7894e-5
"""Pa s: dynamic viscosity of air in the same standard atmosphere [R]."""

_KEYS = {
    "material": {"name", "phi", "phi_w", "wall_friction", "bulk_density", "particle_diameter", "particle_density",
                 "flow_function", "flowability", "b_coefficient", "annulus_k", "source"},
    "hopper": {"geometry", "half_angle", "outlet", "bin_width", "bin_height"},
    "fluid": {"name", "density", "viscosity"},
    "analysis": {"flow_pattern", "discharge", "wall_loads", "outlet", "funnel_flow", "regime", "dem"},
}
DEM_TABLES = ("particles", "contact", "wall_contact", "fill", "run", "measure")
ANALYSES = ("flow_pattern", "discharge", "wall_loads", "outlet", "funnel_flow", "regime", "dem")


@dataclass(frozen=True)
class Material:
    """A bulk solid: friction angles (deg), densities (kg/m³), sizes (m), strength (kPa). The wall friction and the
    flow function are the outlet design's objects (hopper.outlet.flowfunction), built and checked once when the scene
    is read: every model takes them, or the values read from them, as they are."""

    phi: float
    wall_friction: WallFriction
    """φ_w: the given angle (material.phi_w) or the measured points [σ1 kPa, φ_w deg] (material.wall_friction)."""
    bulk_density: float
    particle_diameter: float | None = None
    particle_density: float | None = None
    flow_function: FlowFunction | None = None
    """σc(σ1): the measured points (material.flow_function) or a constant flowability; None without either."""
    b_coefficient: float | None = None
    name: str = ""
    source: str = ""
    annulus_k: float = BEVERLOO_K_SPHERES

    @property
    def phi_w(self) -> float | None:
        """The given φ_w (deg), None for a measured table."""
        return self.wall_friction.angle

    @property
    def flowability(self) -> float | None:
        """The constant flowability ff_c, None for measured points or no flow function."""
        return None if self.flow_function is None else self.flow_function.flowability

    @property
    def wall_angle(self) -> float:
        """φ_w for the models that take one value: the given one, or the measured point at the lowest stress (the
        outlet, where the stresses are small, governs arching and the mass-flow limit)."""
        return self.phi_w if self.phi_w is not None else self.wall_friction.points[0][1]

    @property
    def solids_fraction(self) -> float | None:
        return None if self.particle_density is None else self.bulk_density / self.particle_density


@dataclass(frozen=True)
class Hopper:
    """The geometry: cone or wedge, half-angle (deg; 90 = flat bottom), outlet and bin (m)."""

    geometry: str
    half_angle: float
    outlet: float
    bin_width: float | None = None
    bin_height: float | None = None

    @property
    def flat_bottom(self) -> bool:
        return self.half_angle == 90.0

    @property
    def hopper_height(self) -> float | None:
        """Vertical height of the converging section, from the outlet to the bin (m)."""
        if self.bin_width is None or self.flat_bottom:
            return None
        return 0.5 * (self.bin_width - self.outlet) / math.tan(math.radians(self.half_angle))


@dataclass(frozen=True)
class Fluid:
    """The interstitial fluid: density (kg/m³) and dynamic viscosity (Pa s)."""

    density: float = AIR_DENSITY
    viscosity: float = AIR_VISCOSITY
    name: str = "air (ISO 2533 standard atmosphere at sea level) [R]"


@dataclass(frozen=True)
class DesignScene:
    """A validated design scene; `data` is the dict it came from, `analysis` what to answer."""

    material: Material
    hopper: Hopper
    fluid: Fluid
    analysis: dict
    data: dict = field(default_factory=dict, compare=False)
    path: str = "built-in glass-bead scene"
    contact: ContactLaw | None = None
    """The particle contact law of [contact] (hopper.dem.contact.ContactLaw), validated as the DEM validates it;
    None without [contact]."""

    def to_dict(self) -> dict:
        m, h, f = self.material, self.hopper, self.fluid
        return {"scene_file": self.path, "material_name": m.name, "material_source": m.source, "phi": m.phi,
                "phi_w": m.phi_w, "wall_friction_points": [{"consolidation_stress": s, "phi_w": w}
                                                           for s, w in m.wall_friction.points],
                "bulk_density": m.bulk_density, "particle_diameter": m.particle_diameter, "annulus_k": m.annulus_k,
                "particle_density": m.particle_density, "geometry": h.geometry, "half_angle": h.half_angle,
                "outlet": h.outlet, "bin_width": h.bin_width, "bin_height": h.bin_height,
                "fluid_density": f.density, "fluid_viscosity": f.viscosity, "fluid_name": f.name,
                "analysis": dict(self.analysis)}


def scene_from_dict(data: dict, path: str = "scene") -> DesignScene:
    """Validate a design scene dict (as parsed from TOML); InvalidInput names the bad key and its range (the physical
    ranges of hopper.validation, the API's own)."""
    if isinstance(data, dict) and "scene" in data and "material" not in data:
        raise InvalidInput("this is a DEM scene: run it with `hopper dem run`; a design scene has [material] and "
                           "[hopper] with geometry (see examples/design-*.toml)")
    schema.tables(data, set(_KEYS) | set(DEM_TABLES))
    material = _material(schema.table(data, "material", _KEYS["material"], needed=True))
    d = material.particle_diameter
    h = schema.table(data, "hopper", _KEYS["hopper"], needed=True)
    geometry = schema.choice(h, "hopper", "geometry", GEOMETRIES)
    half = schema.half_angle(h, "hopper")
    outlet = number(h, "hopper", "outlet", bounds=LENGTH_RANGE, required=True)
    bin_width = number(h, "hopper", "bin_width", bounds=LENGTH_RANGE)
    if bin_width is not None and not bin_width > outlet:
        raise InvalidInput(f"hopper.bin_width = {bin_width:g} m must exceed hopper.outlet = {outlet:g} m")
    if half == 90.0 and bin_width is None:
        raise InvalidInput("missing key hopper.bin_width (a flat-bottomed bin, half_angle = 90, needs its width)")
    bin_height = number(h, "hopper", "bin_height", bounds=LENGTH_RANGE)
    if d is not None and not outlet > d:
        raise InvalidInput(f"hopper.outlet = {outlet:g} m must be wider than material.particle_diameter = {d:g} m")
    hopper = Hopper(geometry, half, outlet, bin_width, bin_height)

    f = schema.table(data, "fluid", _KEYS["fluid"])
    fluid = Fluid(number(f, "fluid", "density", AIR_DENSITY, bounds=FLUID_DENSITY_RANGE),
                  number(f, "fluid", "viscosity", AIR_VISCOSITY, bounds=VISCOSITY_RANGE),
                  schema.text(f, "fluid", "name", "given in [fluid]") if f
                  else f"{Fluid().name}, the default (no [fluid] given)")

    a = schema.table(data, "analysis", _KEYS["analysis"])
    has_bin = bin_width is not None and bin_height is not None
    missing = lacking(material, hopper)
    analysis = {"flow_pattern": True, "discharge": True, **{key: key not in missing for key in ANALYSIS_NEEDS},
                "regime": True, "dem": False, **{key: schema.boolean(a, "analysis", key) for key in a}}
    for key in missing:
        if analysis[key]:
            raise InvalidInput(f"analysis.{key} = true needs {ANALYSIS_NEEDS[key]}")
    contact = _dem_tables(data)
    if analysis["dem"]:
        for table in ("particles", "contact", "run"):
            if table not in data:
                raise InvalidInput(f"analysis.dem = true needs the DEM table [{table}] (hopper/dem/scene.py)")
        if d is None or material.particle_density is None:
            raise InvalidInput("analysis.dem = true needs material.particle_diameter and material.particle_density")
        if not has_bin:
            raise InvalidInput("analysis.dem = true needs hopper.bin_width and hopper.bin_height: the DEM's hopper is "
                               "built from them (its converging height from the bin width), nothing stands in for them")
        given = sorted({"diameter", "density"} & set(data["particles"] if isinstance(data["particles"], dict) else ()))
        if given:
            raise InvalidInput(f"particles.{given[0]}: a design scene takes the particles' diameter and density from "
                               "material.particle_diameter and material.particle_density; give them there only")
    return DesignScene(material, hopper, fluid, analysis, data, path, contact)


ANALYSIS_NEEDS = {"wall_loads": "hopper.bin_width and hopper.bin_height",
                  "outlet": "material.flow_function or material.flowability",
                  "funnel_flow": "material.b_coefficient, hopper.bin_width and hopper.bin_height"}
"""What each answer bound to data needs: a scene asks it by default only with that data, and refuses it without."""


def lacking(material: Material, hopper: Hopper) -> dict[str, str]:
    """{answer: what it needs} of the ANALYSIS_NEEDS this material and hopper lack the data for."""
    has_bin = hopper.bin_width is not None and hopper.bin_height is not None
    missing = {"wall_loads": not has_bin, "outlet": material.flow_function is None,
               "funnel_flow": material.b_coefficient is None or not has_bin}
    return {key: ANALYSIS_NEEDS[key] for key, lacks in missing.items() if lacks}


def _material(m: dict) -> Material:
    """The [material] table as a Material, its wall friction and flow function built (and so checked) once, as the
    outlet design reads them (hopper.outlet.flowfunction: σ1 increasing strictly, 0 ≤ σc ≤ σ1), the key named."""
    from hopper.outlet.flowfunction import FlowFunction, WallFriction

    phi = number(m, "material", "phi", bounds=FRICTION_ANGLE_RANGE, required=True)
    if ("phi_w" in m) == ("wall_friction" in m):
        raise InvalidInput("material: give phi_w or wall_friction (points [σ1 kPa, φ_w deg]), one of them")
    phi_w = number(m, "material", "phi_w", bounds=WALL_FRICTION_RANGE)
    if phi_w is not None and not phi_w < phi:
        raise InvalidInput(f"material.phi_w = {phi_w:g}° must be below material.phi = {phi:g}° (a wall at least as "
                           "rough as the material shears inside the material)")
    points = schema.pairs(m, "material", "wall_friction")
    for k, (s1, w) in enumerate(points, start=1):
        if not (s1 > 0 and 0 <= w < phi):
            raise InvalidInput(f"material.wall_friction point {k}: need σ1 > 0 kPa and 0 ≤ φ_w < φ = {phi:g}°")
    bulk = number(m, "material", "bulk_density", bounds=DENSITY_RANGE, required=True)
    d = number(m, "material", "particle_diameter", bounds=LENGTH_RANGE)
    rho_s = number(m, "material", "particle_density", bounds=DENSITY_RANGE)
    if rho_s is not None and bulk > rho_s:
        raise InvalidInput(f"material.bulk_density = {bulk:g} kg/m³ exceeds particle_density = {rho_s:g} kg/m³")
    if "flow_function" in m and "flowability" in m:
        raise InvalidInput("material: give flow_function or flowability, not both")
    strength = schema.pairs(m, "material", "flow_function")
    flowability = number(m, "material", "flowability", bounds=FLOWABILITY_RANGE)
    name, source = schema.text(m, "material", "name"), schema.text(m, "material", "source")
    try:
        wall = WallFriction(points=points) if points else WallFriction(angle=phi_w)
        flow_function = (FlowFunction(points=strength, source=source) if strength else
                         FlowFunction(flowability=flowability) if flowability is not None else None)
    except InvalidInput as exc:
        raise InvalidInput(f"material.{exc}") from None
    k = annulus_k(m["annulus_k"], "material.annulus_k") if "annulus_k" in m else BEVERLOO_K_SPHERES
    return Material(phi, wall, bulk, d, rho_s, flow_function, number(m, "material", "b_coefficient",
                                                                         bounds=LENGTH_RANGE), name, source, k)


def _dem_tables(data: dict) -> ContactLaw | None:
    """Check the DEM tables a design scene has: each a table, and [contact] with [wall_contact] valid contact laws
    (hopper.dem.scene_schema.contact_laws, the check `hopper dem run` makes); the particle law, or None without
    [contact]. InvalidInput names the table or key."""
    for table in DEM_TABLES:
        if table in data and not isinstance(data[table], dict):
            raise InvalidInput(f"[{table}] must be a table, got {data[table]!r}")
    if "contact" not in data and "wall_contact" not in data:
        return None
    from hopper.dem.scene_schema import contact_laws

    return contact_laws(data)[0]


def load(path: str) -> DesignScene:
    """Read and validate a design scene TOML file."""
    return scene_from_dict(schema.read_toml(path), path)


def load_dem_scene(path: str):
    """The DEM scene (hopper.dem.scene.Scene) of a file in either format: a DEM scene as it is, or a design scene with
    its DEM tables ([particles], [contact], [run], ...), the particles and the hopper taken from [material] and
    [hopper] (dem_scene_dict). One file serves `hopper design` and `hopper dem run`."""
    from hopper.dem.scene import load_scene, scene_from_dict as dem_scene_from_dict

    data = schema.read_toml(path)
    if "material" not in data:
        return load_scene(path)
    for table in ("particles", "contact", "run"):
        if table not in data:
            raise InvalidInput(f"a design scene needs the DEM table [{table}] to run in the DEM (hopper/dem/scene.py)")
    scene = scene_from_dict({**data, "analysis": {**data.get("analysis", {}), "dem": True}}, path)
    return dem_scene_from_dict(dem_scene_dict(scene))


def dem_scene_dict(scene: DesignScene) -> dict:
    """The DEM scene (hopper/dem/scene.py) of a design scene: its DEM tables, with the particles' diameter and density
    from [material] and the hopper from [hopper] (the converging height derived from the bin width; the scene
    validation requires the bin and refuses a diameter or density in [particles])."""
    m, h = scene.material, scene.hopper
    data = {key: dict(scene.data[key]) for key in ("particles", "contact", "wall_contact", "fill", "run", "measure")
            if key in scene.data}
    data["particles"] = {**data["particles"], "diameter": m.particle_diameter, "density": m.particle_density}
    hopper = {"half_angle": h.half_angle, "outlet": h.outlet, "bin_height": h.bin_height}
    if h.flat_bottom:
        hopper["width"] = h.bin_width
    else:
        hopper["height"] = h.hopper_height
    data["hopper"] = hopper
    data["scene"] = {"dimension": 3 if h.geometry == "cone" else 2, "name": m.name or scene.path}
    return data


def default_scene() -> DesignScene:
    """The built-in glass-bead scene (hopper.defaults): a 20° cone under a 0.3 m × 0.6 m bin."""
    return scene_from_dict({
        "material": {"name": "glass beads", "phi": defaults.PHI, "phi_w": defaults.PHI_W,
                     "bulk_density": defaults.BULK_DENSITY, "particle_diameter": defaults.PARTICLE_DIAMETER,
                     "particle_density": GLASS_DENSITY,
                     "source": "φ, φ_w: Brennen (2005) fig. 13.7 caption; ρ_b, d: Mathews et al. (2013) Table 3; "
                               "ρ_s: Mathews et al. (2013) Table 2"},
        "hopper": {"geometry": defaults.GEOMETRY, "half_angle": defaults.HALF_ANGLE, "outlet": defaults.OUTLET,
                   "bin_width": defaults.BIN_WIDTH, "bin_height": defaults.BIN_HEIGHT},
    }, "built-in glass-bead scene")


GLASS_DENSITY = 2750.0
"""Particle density of glass beads, kg/m³: Mathews et al. (2013), Table 2 (docs/reference.md §4.1 [S])."""
