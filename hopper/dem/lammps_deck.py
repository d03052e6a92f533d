"""A hopper scene as a LAMMPS input deck (docs/reference.md §10.4): the same particles (hopper's own fill, written
as a LAMMPS data file), contact law, walls, gravity, time step and neighbour skin. `hopper dem run --engine lammps`
runs it (hopper.dem.lammps_engine); the deck is kept beside the results so that it can be rerun in any LAMMPS.

Translation (LAMMPS 2025.7 syntax, read in its documentation and source; docs/reference.md §10.4):

* units si; atom_style sphere; 3D spheres, or 2D discs (`dimension 2`, z periodic, `fix nve/sphere disc`,
  `fix enforce2d`); a 3D wedge (slot hopper) with a periodic depth is `boundary f p f` (the box spans the period
  along y, as hopper's), with walled depth `f f f` and its two end walls as `region plane`s. Masses are hopper's to rounding (5e-16): each atom's density is m/(4/3 π R³), as LAMMPS's
  read_data computes the mass of a sphere in 2D and 3D alike.
* contact law: `pair_style granular` with `hooke K ε damping coeff_restitution` (C = 2ζ√(m*K), hopper's
  restitution law exactly) or `hooke K γ_n damping mass_velocity` (C = m* γ_n), `tangential linear_history K_t
  C_t/C μ` and, with μ_r > 0, `rolling sds K_r γ_r μ_r` with γ_r = rolling_damping_ratio × C of the pair (LAMMPS
  takes one absolute rolling damping per type pair: exact for equal particles only, so polydisperse scenes with
  rolling damping are refused). The walls take the same models through `fix wall/gran[/region] granular`.
* walls: hopper's revolved segments become `region cone` (or `cylinder`) regions with both end faces open, a flat
  ring a cone FLAT_RING_HEIGHT high; 2D segments, and a 3D wedge's segments extruded along y, become `region
  prism` regions with the segment as one face (tilted by xy in 2D, by xz in 3D; the hopper's walls: one diameter
  thick, on the side away from the particles; extra segments, which act on both sides in hopper:
  SEGMENT_THICKNESS thick; the prism spans the slot's depth and beyond); extra planes `region plane`; the plug `fix wall/gran ... zplane 0.0
  NULL` (yplane in 2D), removed by `unfix plug`.
* what LAMMPS does its own way (docs/reference.md §10.4): the dashpots and histories see the half-step velocity,
  the linear dashpot is not weighted on a contact's first and last step, friction is capped at μ|F_n| and the
  tangential history is rotated keeping its length; hopper offers the first three as options (run.dashpot_velocity
  = "half_step", contact.dashpot_onset = "plain", contact.friction_limit = "absolute").

What a deck cannot hold is refused by name (`check_translatable`): Hertz contacts, re-insertion.
"""
from __future__ import annotations

import math

import numpy as np

from hopper import __version__
from hopper.dem.contact import ContactLaw
from hopper.dem.scene import Scene
from hopper.dem.walls import Wall
from hopper.errors import InvalidInput

#: the data file's name beside the deck (read_data)
DATA_SUFFIX = ".data"
#: thickness of the prism that stands for a 2D segment, in particle diameters (both faces act)
SEGMENT_THICKNESS = 1e-6
#: height of the cone that stands for a flat revolved ring (a cone needs lo < hi), in particle diameters
FLAT_RING_HEIGHT = 1e-6
#: the atom type of every particle (one law for all pairs)
ATOM_TYPE = 1


def _g(x: float) -> str:
    """A number in the deck: round-trip exact."""
    return repr(float(x))


def check_translatable(scene: Scene) -> None:
    """InvalidInput naming the first scene feature the LAMMPS deck cannot represent."""
    for table, law in (("contact", scene.particle_law), ("wall_contact", scene.wall_law)):
        if law.hertz:
            raise InvalidInput(f"{table}.hertz = true: --engine lammps translates linear (Hooke) contacts only; "
                               "LAMMPS's Hertz damping models scale with the overlap differently from hopper's")
        if law.rolling_friction > 0 and law.rolling_damping_ratio > 0 and scene.dispersity > 0:
            raise InvalidInput(
                f"{table}.rolling_damping_ratio = {law.rolling_damping_ratio:g} with particles.dispersity = "
                f"{scene.dispersity:g}: LAMMPS's rolling sds damping is one absolute constant per type pair, "
                "hopper's is a share of each pair's normal damping; use equal particles or rolling_damping_ratio = 0 "
                "with --engine lammps")
    if scene.run["reinsert"]:
        raise InvalidInput("run.reinsert = true: --engine lammps cannot put leaving particles back at random free "
                           "places as hopper does (LAMMPS's fix pour inserts on its own schedule)")


def _model(law: ContactLaw, meff: float) -> str:
    """The `granular` model words of `law` for contacts of reduced mass `meff` (it sets the absolute rolling
    damping only)."""
    if law.damping_rate is not None:
        normal = f"hooke {_g(law.stiffness)} {_g(law.damping_rate)} damping mass_velocity"
    else:
        normal = f"hooke {_g(law.stiffness)} {_g(law.restitution)} damping coeff_restitution"
    words = (f"{normal} tangential linear_history {_g(law.tangential_stiffness_ratio * law.stiffness)} "
             f"{_g(law.tangential_damping_ratio)} {_g(law.friction)}")
    if law.rolling_friction > 0:
        words += (f" rolling sds {_g(law.rolling_stiffness_ratio * law.stiffness)} "
                  f"{_g(law.rolling_damping_ratio * law.dashpot(meff))} {_g(law.rolling_friction)}")
    return words


def _segment_prism(name: str, wall: Wall, d: float, outward: bool, depth: float | None = None) -> str:
    """A segment (x, h) of the flow plane as a prism region (side out) one of whose faces is the segment: for the
    hopper's own walls a prism one diameter thick on the far side from the particles (the side away from the axis,
    or below a floor), for an extra two-sided segment a slab SEGMENT_THICKNESS thick (both faces act, within that
    thickness). 2D (depth None): h is y and the prism spans ±10 d along z; a 3D wedge's extruded segment: h is z and
    the prism spans the depth along y and 10 d beyond."""
    (x0, h0), (x1, h1) = wall.a[:2], wall.b[:2]
    t = d if outward else SEGMENT_THICKNESS * d
    across = 10.0 * d + (0.5 * depth if depth is not None else 0.0)
    if h0 == h1:
        lo, hi = sorted((x0, x1))
        h0, h1, tilt = h0 - t, h0, "0"
    else:
        if h1 < h0:
            (x0, h0), (x1, h1) = (x1, h1), (x0, h0)
        left = outward and x0 + x1 < 0  # the hopper's left wall: the prism extends to −x, its +x face is the wall
        lo, hi = (x0 - t, x0) if left else (x0, x0 + t)
        tilt = _g(x1 - x0)
    heights, sides = f"{_g(h0)} {_g(h1)}", f"{_g(-across)} {_g(across)}"
    # prism xlo xhi ylo yhi zlo zhi xy xz yz: x tilts along the height (y in 2D, z in 3D)
    extent = f"{heights} {sides} {tilt} 0 0" if depth is None else f"{sides} {heights} 0 {tilt} 0"
    return f"region {name} prism {_g(lo)} {_g(hi)} {extent} side out units box"


def _revolved_region(name: str, wall: Wall, d: float) -> str:
    """A revolved meridian segment as a cone (or cylinder) region about z with both end faces open."""
    (r0, z0), (r1, z1) = wall.a[:2], wall.b[:2]
    if z1 < z0 or (z1 == z0 and r1 < r0):
        (r0, z0), (r1, z1) = (r1, z1), (r0, z0)
    if r0 == r1:
        return f"region {name} cylinder z 0 0 {_g(r0)} {_g(z0)} {_g(z1)} side in open 1 open 2 units box"
    if z0 == z1:
        z0 -= FLAT_RING_HEIGHT * d
    return (f"region {name} cone z 0 0 {_g(r0)} {_g(r1)} {_g(z0)} {_g(z1)} side in open 1 open 2 "
            "units box")


def wall_commands(scene: Scene, model: str) -> list[str]:
    """Regions and wall fixes for every wall of the scene (fix IDs w0, w1, ...; the plug's ID is `plug`)."""
    out = []
    d = scene.d_min
    up = "z" if scene.dim == 3 else "y"
    for k, wall in enumerate(scene.walls()):
        name = f"w{k}"
        if wall.removable:
            out.append(f"fix plug all wall/gran granular {model} {up}plane 0.0 NULL")
            continue
        if wall.kind == "plane":
            p, n = wall.a, np.asarray(wall.b, float) / np.linalg.norm(wall.b)
            out.append(f"region {name} plane {' '.join(_g(c) for c in p)} {' '.join(_g(c) for c in n)} side in "
                       "units box")
        elif wall.kind in ("segment", "extruded"):
            out.append(_segment_prism(name, wall, scene.d_max, wall.name.startswith("hopper."),
                                      scene.depth if wall.kind == "extruded" else None))
        else:
            out.append(_revolved_region(name, wall, d))
        out.append(f"fix {name} all wall/gran/region granular {model} region {name}  # {wall.name}")
    return out


def write_data(path: str, scene: Scene, x: np.ndarray, v: np.ndarray, w: np.ndarray, rad: np.ndarray,
               mass: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> None:
    """A LAMMPS data file (atom_style sphere) of the particles, with velocities and angular velocities; atom i+1 is
    hopper's particle i. Written atomically."""
    from hopper.files import write_text

    density = mass / (4.0 / 3.0 * math.pi * rad**3)
    lines = [f"hopper scene {scene.data.get('scene', {}).get('name', '')!s} (hopper {__version__})", "",
             f"{len(rad)} atoms", "1 atom types", ""]
    for c, axis in enumerate("xyz"):
        lines.append(f"{_g(lo[c])} {_g(hi[c])} {axis}lo {axis}hi")
    lines += ["", "Atoms # sphere", ""]
    lines += [f"{i + 1} {ATOM_TYPE} {_g(2 * rad[i])} {_g(density[i])} {_g(x[i, 0])} {_g(x[i, 1])} {_g(x[i, 2])}"
              for i in range(len(rad))]
    lines += ["", "Velocities", ""]
    lines += [f"{i + 1} {_g(v[i, 0])} {_g(v[i, 1])} {_g(v[i, 2])} {_g(w[i, 0])} {_g(w[i, 1])} {_g(w[i, 2])}"
              for i in range(len(rad))]
    write_text(path, "\n".join(lines) + "\n", "LAMMPS data file")


#: the columns read_dump needs (a `dump custom` or `write_dump all custom` with these keywords, any order)
DUMP_COLUMNS = ("id", "x", "y", "z", "vx", "vy", "vz", "omegax", "omegay", "omegaz", "radius", "mass")


def dump_command(path: str) -> str:
    """The LAMMPS command that writes the current state as read_dump reads it."""
    return f"write_dump all custom {path} {' '.join(DUMP_COLUMNS)} modify format float %.17g"


def read_dump(path: str, n: int | None = None) -> dict:
    """The last frame of a LAMMPS text dump with DUMP_COLUMNS, as hopper's arrays indexed by atom ID − 1: x, v, w
    (n, 3), rad, mass (n,), active (1 for the atoms in the frame), step. `n`: the number of particles (default:
    the largest ID)."""
    with open(path, encoding="utf-8") as fh:
        lines = fh.read().splitlines()
    starts = [k for k, line in enumerate(lines) if line.startswith("ITEM: TIMESTEP")]
    if not starts:
        raise InvalidInput(f"{path!r} is not a LAMMPS dump (no ITEM: TIMESTEP)")
    frame = lines[starts[-1]:]
    step = int(frame[1])
    count = int(frame[3])
    head = next(k for k, line in enumerate(frame) if line.startswith("ITEM: ATOMS"))
    names = frame[head].split()[2:]
    missing = [c for c in DUMP_COLUMNS if c not in names]
    if missing:
        raise InvalidInput(f"{path!r}: the dump has no column {missing[0]!r} (it needs {' '.join(DUMP_COLUMNS)})")
    table = np.array([[float(v) for v in line.split()] for line in frame[head + 1: head + 1 + count]])
    col = {c: table[:, names.index(c)] for c in DUMP_COLUMNS}
    ids = col["id"].astype(np.int64) - 1
    n = int(ids.max()) + 1 if n is None else n
    out = {"x": np.zeros((n, 3)), "v": np.zeros((n, 3)), "w": np.zeros((n, 3)), "rad": np.zeros(n),
           "mass": np.zeros(n), "active": np.zeros(n, np.int8), "step": step}
    for key, cols in (("x", ("x", "y", "z")), ("v", ("vx", "vy", "vz")), ("w", ("omegax", "omegay", "omegaz"))):
        out[key][ids] = np.column_stack([col[c] for c in cols])
    out["rad"][ids] = col["radius"]
    out["mass"][ids] = col["mass"]
    out["active"][ids] = 1
    return out


def box(scene: Scene) -> tuple[np.ndarray, np.ndarray]:
    """The simulation box: hopper's cell-grid box, and in 2D a z slab of one largest diameter (periodic)."""
    args = scene.system_args()
    lo, hi = np.asarray(args["box_lo"], float).copy(), np.asarray(args["box_hi"], float).copy()
    if scene.dim == 2:
        lo[2], hi[2] = -0.5 * scene.d_max, 0.5 * scene.d_max
    return lo, hi


def _boundary(scene: Scene) -> str:
    """The `boundary` of the box: z periodic in 2D (a slab of discs), y periodic in a 3D wedge with a periodic depth,
    fixed elsewhere."""
    if scene.dim == 2:
        return "f f p"
    return "f p f" if scene.period_y > 0 else "f f f"


def deck_text(scene: Scene, data_file: str) -> str:
    """The setup deck (everything before the first `run`): the driver (lammps_engine) appends the runs."""
    check_translatable(scene)
    dim = scene.dim
    m = scene.smallest_mass()
    up = "z" if dim == 3 else "y"
    g = ("0 0 -1" if dim == 3 else "0 -1 0")
    above = "INF INF INF INF 0.0 INF" if dim == 3 else "INF INF 0.0 INF INF INF"
    below = (f"INF INF INF INF INF {_g(scene.run['remove_below'])}" if dim == 3
             else f"INF INF INF {_g(scene.run['remove_below'])} INF INF")
    lines = [
        f"# hopper scene {scene.data.get('scene', {}).get('name', '')!s}, translated by hopper {__version__} "
        "(hopper.dem.lammps_deck; docs/reference.md §10.4)",
        "# rerun: lmp -in THIS_FILE (the data file beside it); mpiexec -n N lmp -in THIS_FILE for N ranks",
        "units           si",
        f"dimension       {dim}",
        "atom_style      sphere",
        f"boundary        {_boundary(scene)}",
        "newton          off",
        "comm_modify     vel yes",
        f"read_data       {data_file}",
        f"neighbor        {_g(scene.run['skin'])} bin",
        "neigh_modify    delay 0",
        "pair_style      granular",
        f"pair_coeff      * * {_model(scene.particle_law, 0.5 * m)}",
        f"timestep        {_g(scene.time_step())}",
        f"fix             integrate all nve/sphere{' disc' if dim == 2 else ''}",
        *(["fix             plane all enforce2d"] if dim == 2 else []),
        f"fix             gravity all gravity {_g(scene.gravity)} vector {g}",
        *wall_commands(scene, _model(scene.wall_law, m)),
        f"region          above block {above} units box  # the outlet level: mass above it is still in",
        "variable        inside equal mass(all,above)",
        f"region          below block {below} units box  # run.remove_below: removed when the outlet is open",
        "compute         rot all erotate/sphere",
        "thermo_style    custom step atoms ke c_rot v_inside",
        "thermo_modify   lost ignore norm no",
        f"thermo          {scene.run['chunk_steps']}",
    ]
    return "\n".join(lines) + "\n"
