"""hopper against LAMMPS (the [lammps] extra, installed by .ci/run): the same contact forces on a frozen state, the
same trajectories to round-off with LAMMPS's conventions, the same discharge rates over fill seeds (docs/reference.md
§10.4). LAMMPS runs in this process (hopper.dem.lammps.load_lammps) or through `hopper dem run --engine lammps`."""
import copy
import math
import os

import numpy as np
import pytest

from hopper.dem import lammps_deck
from hopper.dem.contact import LAMMPS_CONVENTIONS, ContactLaw
from hopper.dem.lammps import load_lammps
from hopper.dem.lammps_engine import run_scene
from hopper.dem.scene import scene_from_dict
from hopper.dem.simulate import Simulation
from hopper.dem.system import System
from hopper.dem.walls import Wall

pytestmark = pytest.mark.lammps  # skipped without the [lammps] extra (tests/conftest.py)


def new_lammps():
    """A silent LAMMPS instance in this process (load_lammps puts the wheel's MPI library in place first)."""
    return load_lammps().lammps(cmdargs=["-screen", "none", "-log", "none"])

#: a 3D cone with a bin (spheres, d = m = g = 1) and a 2D wedge with a bin (discs)
CONE = {
    "scene": {"dimension": 3, "seed": 5, "gravity": 1.0},
    "particles": {"count": 400, "diameter": 1.0, "density": 6 / math.pi},
    "contact": {"stiffness": 2.0e4, "restitution": 0.5, "friction": 0.5},
    "wall_contact": {"friction": 0.3},
    "hopper": {"half_angle": 25.0, "outlet": 5.0, "height": 8.0, "bin_height": 20.0},
    "fill": {"ke_threshold": 1e-3},
    "run": {"discharge_time": 20.0},
}
WEDGE = copy.deepcopy(CONE)
WEDGE["scene"]["dimension"] = 2
WEDGE["particles"].update(count=250, density=4 / math.pi)
WEDGE["hopper"].update(outlet=6.0, height=12.0, bin_height=40.0)
#: a 3D wedge (slot hopper, spheres): periodic depth (`boundary f p f`) and walled depth (two end planes)
SLOT = copy.deepcopy(CONE)
SLOT["particles"]["count"] = 500
SLOT["hopper"].update(geometry="wedge", outlet=6.0, height=10.0, bin_height=30.0, depth=4.0)
SLOT_WALLS = copy.deepcopy(SLOT)
SLOT_WALLS["hopper"]["depth_boundary"] = "walls"


def scene_with(base: dict, contact: dict | None = None, run: dict | None = None, **tables) -> dict:
    d = copy.deepcopy(base)
    d["contact"].update(contact or {})
    d["run"].update(run or {})
    for name, table in tables.items():
        d.setdefault(name, {}).update(table)
    return d


def lammps_instance(scene, x, v, w, tmp, system=None):
    """LAMMPS with the scene's deck (lammps_deck) and the particles at x with velocities v, w: the scene's particles
    in the order of creation, or `system`'s in its rows (its radii and masses; the rows move when hopper renumbers
    its particles, hopper.dem.ordering)."""
    s = system or System.create(positions=x, velocities=v, refresh=False, **scene.system_args())
    lo, hi = lammps_deck.box(scene)
    lammps_deck.write_data(os.path.join(tmp, "t.data"), scene, x, v, w, s.rad, s.mass, lo, hi)
    L = new_lammps()
    cwd = os.getcwd()
    os.chdir(tmp)
    try:
        L.commands_string(lammps_deck.deck_text(scene, "t.data"))
    finally:
        os.chdir(cwd)
    return L


def gathered(L, name: str, n: int) -> np.ndarray:
    ids = np.frombuffer(L.gather_atoms_concat("id", 0, 1), dtype=np.intc) - 1
    out = np.zeros((n, 3))
    out[ids] = np.frombuffer(L.gather_atoms_concat(name, 1, 3)).reshape(-1, 3)
    return out


def settled(d: dict, steps: int):
    sim = Simulation(scene_from_dict(d))
    sim.system.advance(steps)
    return sim


def hopper_forces(system: System, v: np.ndarray, w: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """hopper's forces and torques at the system's positions with velocities v, w and touching contacts without
    history, as LAMMPS computes them before its first step (the history is not advanced then: dt → 0 here): every
    list pair and every particle–wall pair holds a zero history row."""
    from hopper.dem import integrate as K
    a = {k: val.copy() for k, val in system.arrays.items()}
    a["sim"][K.DT] = 1e-300
    pairs, (n, nw) = len(a["nb_j"]), a["wslot"].shape
    a["nb_slot"] = np.arange(pairs, dtype=np.int32)
    a["ph"], a["pfree"] = np.zeros((pairs, a["ph"].shape[1])), np.zeros(pairs, np.int32)
    a["wslot"] = np.arange(n * nw, dtype=np.int32).reshape(n, nw)
    a["wph"], a["wfree"] = np.zeros((n * nw, a["wph"].shape[1])), np.zeros(n * nw, np.int32)
    a["cnt"][K.PAIR_FREE] = a["cnt"][K.WALL_FREE] = 0
    f, t = np.zeros_like(v), np.zeros_like(v)
    System(system.dim, a).compute_forces(v, w, f, t)
    return f, t


@pytest.mark.parametrize("base", [CONE, WEDGE, SLOT, SLOT_WALLS], ids=["cone", "wedge", "slot", "slot-walls"])
def test_frozen_state_forces_agree_term_by_term(base, tmp_path):
    """One frozen state of a settling fill (cone: cone, bin and plug walls with their rims; wedge: prism walls; slot:
    prisms tilted along z, pairs across the periodic depth, or the two end planes of a walled depth) with
    random velocities and spins. (1) At rest: the normal springs of every pair and wall contact. (2) Moving, with
    friction and rolling caps out of reach (μ = μ_r = 1e6: LAMMPS zeroes a capped force whose history is still
    zero, which it is before its first step): the normal and tangential dashpots, the contact-point velocity of
    spinning particles, the rolling dashpot (R* of pairs and of curved walls) and every torque. With LAMMPS's torque
    lever (R − δ/2) for pairs, hopper's forces and torques are LAMMPS's to round-off (measured 1e-13 of the
    largest)."""
    uncapped = {"friction": 1e6, "rolling_friction": 1e6, **LAMMPS_CONVENTIONS}
    for contact, moving in (({}, False), (uncapped, True)):
        sim = settled(scene_with(base, contact, wall_contact={"friction": 1e6} if moving else {}), 3000)
        s = sim.system
        rng = np.random.default_rng(0)
        v, w = np.zeros_like(s.x), np.zeros_like(s.x)
        if moving:
            v = s.v + 0.3 * rng.standard_normal(s.x.shape)
            w = 0.5 * rng.standard_normal(s.x.shape)
            if s.dim == 2:
                v[:, 2] = 0.0
                w[:, :2] = 0.0
        fh, th = hopper_forces(s, v, w)
        L = lammps_instance(sim.scene, s.x, v, w, str(tmp_path), s)
        L.command("run 0")
        fl, tl = gathered(L, "f", len(s.rad)), gathered(L, "torque", len(s.rad))
        L.close()
        assert np.abs(fh - fl).max() <= 1e-11 * np.abs(fh).max()
        assert np.abs(th - tl).max() <= 1e-11 * max(np.abs(th).max(), 1.0)


@pytest.mark.parametrize("base, mu_r, steps", [(CONE, 0.0, 1000), (CONE, 0.2, 1000), (WEDGE, 0.1, 1000),
                                               (SLOT, 0.1, 500)],
                         ids=["cone", "cone-rolling", "wedge-rolling", "slot-rolling"])
def test_trajectories_agree_to_round_off_with_lammps_conventions(base, mu_r, steps, tmp_path):
    """From a frozen state at rest, hopper with LAMMPS's conventions (run.dashpot_velocity = "half_step" and
    contact.LAMMPS_CONVENTIONS) and LAMMPS run the same 1000 steps: positions agree to round-off (measured 1e-12;
    later a contact that opens or closes within the last bits of a coordinate splits them, as two runs of one
    engine on different machines would). The slot (pairs across its periodic depth) agrees to 4e-13 for
    505 steps and splits by 3e-9 between steps 505 and 555 (measured): it runs 500."""
    d = scene_with(base, {"rolling_friction": mu_r, **LAMMPS_CONVENTIONS}, {"dashpot_velocity": "half_step"})
    sim = settled(d, 5000)
    s = sim.system
    x = s.by_id("x")  # the settled particles in the scene's order (hopper renumbers them, hopper.dem.ordering)
    zero = np.zeros_like(x)
    mine = System.create(positions=x, **sim.scene.system_args())
    L = lammps_instance(sim.scene, x, zero, zero, str(tmp_path))
    L.command(f"run {steps}")
    mine.advance(steps)
    xl, vl = gathered(L, "x", len(x)), gathered(L, "v", len(x))
    L.close()
    assert np.abs(xl - mine.by_id("x")).max() < 1e-9
    assert np.abs(vl - mine.by_id("v")).max() < 1e-8 * np.abs(mine.v).max()
    assert np.abs(mine.v).max() > 0.05  # the fill was moving: contacts were made and broken


def _impact(law: ContactLaw, steps: int, half_step: bool, model: str):
    """A sphere (d = m = 1) hitting the plane z = 0 at 60° with spin; hopper and LAMMPS's `granular` wall."""
    v0, w0 = (math.sin(math.pi / 3), 0.0, -math.cos(math.pi / 3)), (0.0, 3.0, 1.0)
    s = System.create(3, np.array([[0, 0, 0.5005]]), np.array([0.5]), 6 / math.pi,
                      [Wall("plane", (0, 0, 0), (0, 0, 1), "floor")], law, law, 1e-4, np.array([0, 0, -1.0]),
                      [-5] * 3, [5] * 3, 0.2, velocities=np.array([v0]), half_step=half_step)
    s.arrays["w"][0] = w0
    s.advance(steps)
    L = new_lammps()
    L.commands_string(f"""
atom_style sphere
boundary f f f
comm_modify vel yes
region box block -5 5 -5 5 -5 5 units box
create_box 1 box
create_atoms 1 single 0 0 0.5005 units box
set type 1 diameter 1.0
set type 1 density {6 / math.pi!r}
velocity all set {v0[0]!r} 0 {v0[2]!r} units box
set atom 1 omega {w0[0]} {w0[1]} {w0[2]}
pair_style none
timestep 1e-4
fix 1 all nve/sphere
fix g all gravity 1.0 vector 0 0 -1
fix w all wall/gran granular {model} zplane 0.0 NULL
run {steps}
""")
    out = (L.numpy.extract_atom("v")[0].copy(), L.numpy.extract_atom("omega")[0].copy())
    L.close()
    return (s.v[0].copy(), s.w[0].copy()), out


def test_an_oblique_wall_impact_with_rolling_resistance_is_lammps_s():
    """The integrators: a spinning sphere bouncing off a wall, rolling resistance on (rolling sds at its cap). With
    the half-step velocity, the plain dashpot and μ|F_n|, hopper gives LAMMPS's velocities to 1e-15; hopper's own
    defaults (the predicted velocity, the weighted dashpot onset) differ by about 1e-2 of the speed."""
    kw = dict(stiffness=2e5, friction=0.5, damping_rate=50.0, rolling_friction=0.2)
    model = ("hooke 200000.0 50.0 damping mass_velocity tangential linear_history 57142.857142857145 0.5 0.5 "
             "rolling sds 57142.857142857145 25.0 0.2")
    (vh, wh), (vl, wl) = _impact(ContactLaw(**kw, **LAMMPS_CONVENTIONS), 600, True, model)
    assert np.abs(vh - vl).max() < 1e-14 and np.abs(wh - wl).max() < 1e-13
    (vh, wh), _ = _impact(ContactLaw(**kw), 600, False, model)
    assert 1e-3 < np.abs(vh - vl).max() < 3e-2


SMALL = scene_with(CONE, hopper={"half_angle": 25.0, "outlet": 5.0, "height": 8.0, "bin_height": 16.0},
                   particles={"count": 300})


@pytest.mark.slow  # eight 300-sphere discharges, four of them on 2 MPI ranks (227 s loaded)
def test_engines_agree_on_the_discharge_rate_over_fill_seeds(tmp_path):
    """The engine-agreement test: a 300-sphere cone (ε = 0.5, μ = 0.5, μ_w = 0.3, rolling resistance μ_r = 0.1)
    over four fill seeds on each engine (`--engine lammps` on 2 MPI ranks: the deck, its data file, the driver):
    the mean rates agree within two combined standard errors of the seed means, and within 10 %."""
    rates = {"hopper": [], "lammps": []}
    for seed in range(1, 5):
        d = scene_with(SMALL, {"rolling_friction": 0.1}, scene={"seed": seed})
        sc = scene_from_dict(d)
        rates["hopper"].append(Simulation(sc).run().mass_flow_rate)
        out, fields = run_scene(sc, str(tmp_path / f"s{seed}.lmp"), ranks=2)
        assert out["status"] == "measured" and fields is not None
        rates["lammps"].append(out["mass_flow_rate"])
    means = {k: np.mean(r) for k, r in rates.items()}
    errors = {k: np.std(r, ddof=1) / math.sqrt(len(r)) for k, r in rates.items()}
    combined = math.hypot(*errors.values())
    assert abs(means["hopper"] - means["lammps"]) < 2 * combined
    assert means["hopper"] == pytest.approx(means["lammps"], rel=0.1)


@pytest.mark.slow  # a 500-sphere slot discharge on each engine
def test_engines_agree_on_the_slot_rate_per_metre_of_depth(tmp_path):
    """A slot hopper (spheres in a wedge, periodic depth 4 d, μ_r = 0.1): the same discharge rate per metre of depth
    from hopper and from `--engine lammps` (`boundary f p f`, tilted prism walls), within two combined standard
    errors of the two rates."""
    sc = scene_from_dict(scene_with(SLOT, {"rolling_friction": 0.1}))
    mine = Simulation(sc).run()
    out, fields = run_scene(sc, str(tmp_path / "slot.lmp"), ranks=1)
    assert mine.status == out["status"] == "measured" and fields is not None
    combined = math.hypot(mine.mass_flow_rate_error, out["mass_flow_rate_error"])
    assert abs(mine.mass_flow_rate - out["mass_flow_rate"]) < 2 * combined


def test_a_state_goes_to_lammps_and_comes_back_unchanged(tmp_path):
    """hopper's particles written as a LAMMPS data file (write_data), read by LAMMPS, written back as a dump
    (dump_command) and read into hopper's arrays (read_dump): positions, velocities, spins and radii to the last
    bit, masses to rounding (LAMMPS computes them from a density: 4/3 π R³ ρ)."""
    sim = settled(scene_with(CONE, particles={"dispersity": 0.1}), 2000)
    s = sim.system
    rng = np.random.default_rng(1)
    w = rng.standard_normal(s.x.shape)
    L = lammps_instance(sim.scene, s.x, s.v, w, str(tmp_path), s)
    L.command(lammps_deck.dump_command(str(tmp_path / "state.dump")))
    L.close()
    back = lammps_deck.read_dump(str(tmp_path / "state.dump"), len(s.rad))
    for key, mine in (("x", s.x), ("v", s.v), ("w", w), ("rad", s.rad)):
        assert np.array_equal(back[key], mine), key
    assert np.allclose(back["mass"], s.mass, rtol=1e-15, atol=0)  # measured: 4.4e-16
    assert back["active"].all() and back["step"] == 0
