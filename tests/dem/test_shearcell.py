"""The Lees–Edwards boundary of the bulk shear cell (hopper.dem.shearcell; docs/reference.md §13) on its own: the
image of the box above moves at exactly U = γ̇ L_y (its shift grows by U dt a step), a particle that leaves
through the top re-enters at the bottom with v_x − U, and a pair seen through the image feels the force of the
same pair inside the box in the same affine flow (Lees & Edwards 1972), and a sheared packing carries the same shear
stress across the boundary as across any plane inside. Small systems built directly, reduced units
(tests/dem/conftest.py); the calibration's sheared packings are tested in tests/dem/test_calibrate.py."""
import copy

import numpy as np
import pytest

from hopper.dem import calibration_cells as C
from hopper.dem import shearcell as S
from hopper.dem.scene import scene_from_dict
from hopper.dem.system import System
from hopper.errors import SolverFailure

from .conftest import DENSITY, law, pair_dt
from .test_calibrate import SCENE, compacted, scene

BOX = (10.0, 10.0, 1.0)
RATE = 0.1  # γ̇: U = γ̇ L_y = 1.0
OFFSET = 2.5


def cell(positions, velocities, lw=None, dt=None):
    """A 2D Lees–Edwards cell of discs of radius 0.5 at the positions and lab velocities given, sheared at RATE
    with its image shifted by OFFSET, forces evaluated at this state."""
    lw = lw or law(stiffness=1.0e4, restitution=0.5, friction=0.4)
    positions = np.array([[*p, 0.0] for p in positions])
    c = S.ShearCell(2, positions, np.full(len(positions), 0.5), DENSITY, lw, lw, dt or pair_dt(2, lw), 0.1, BOX,
                    le=True)
    c.c[S.RATE], c.c[S.OFFSET] = RATE, OFFSET
    c.a["v"][:, :2] = velocities
    c.refresh()
    return c


def affine(y: float) -> float:
    """The mean flow the boundary drives, u(y) = γ̇ (y − L_y/2)."""
    return RATE * (y - 0.5 * BOX[1])


def test_the_image_shift_grows_at_the_shear_rate_times_the_height():
    one = cell([(5.0, 5.0)], [(affine(5.0), 0.0)])
    dt, steps = one.c[S.DT], 1000
    one.advance(steps)
    assert one.c[S.OFFSET] == pytest.approx((OFFSET + RATE * BOX[1] * dt * steps) % BOX[0], rel=1e-12)


@pytest.mark.parametrize("vy", [2.0, -2.0])
def test_a_particle_crossing_the_boundary_takes_the_image_velocity(vy):
    """Leaving through the top (bottom), a free particle re-enters at the bottom (top) with v_x − U (+ U) and x
    shifted back (on) by the image's shift: it keeps its velocity relative to the affine flow."""
    lw = law(stiffness=1.0e4, restitution=0.5, friction=0.4)
    dt = pair_dt(2, lw)
    y = BOX[1] - 0.5 * dt * vy if vy > 0 else -0.5 * dt * vy  # half a step from the boundary
    vx = affine(y) + 0.3
    one = cell([(5.0, y)], [(vx, vy)], lw, dt)
    one.advance(1)
    side = 1.0 if vy > 0 else -1.0
    assert one.a["v"][0, 0] == pytest.approx(vx - side * RATE * BOX[1], rel=1e-12)
    assert one.a["v"][0, 0] - affine(one.a["x"][0, 1]) == pytest.approx(vx - affine(y + dt * vy), rel=1e-12)
    assert one.a["x"][0, 1] == pytest.approx(y + dt * vy - side * BOX[1], abs=1e-12)
    assert one.a["x"][0, 0] == pytest.approx((5.0 + dt * vx - side * one.c[S.OFFSET]) % BOX[0], abs=1e-12)


def test_a_pair_across_the_boundary_feels_the_force_of_the_same_pair_inside():
    """Disc i near the top touches disc j near the bottom through the image above (x + OFFSET, v_x + U); the same
    pair moved down by L_y/2 (j's image now inside the box), in the same affine flow and with the same peculiar
    velocities, must give the same forces and torques, normal dashpot and tangential force included."""
    yi, yj = 9.8, 0.75  # j's image at y = 10.75: the discs overlap by 0.01
    xi, xj_image = 5.0, 5.0 + np.sqrt(0.99**2 - 0.95**2)
    peculiar_i, peculiar_j = (0.1, 0.02), (-0.05, -0.01)
    across = cell([(xi, yi), (xj_image - OFFSET, yj)],
                  [(affine(yi) + peculiar_i[0], peculiar_i[1]), (affine(yj) + peculiar_j[0], peculiar_j[1])])
    h = 0.5 * BOX[1]
    inside = cell([(xi, yi - h), (xj_image, yj + BOX[1] - h)],
                  [(affine(yi - h) + peculiar_i[0], peculiar_i[1]),
                   (affine(yj + BOX[1] - h) + peculiar_j[0], peculiar_j[1])])
    f_inside = inside.a["f"][:, :2]
    assert np.all(np.abs(f_inside) > 0.0)
    # the pair's tangential force (perpendicular to the branch) is not zero: it carries the relative velocity
    branch = np.array([xi - xj_image, yi - (yj + BOX[1])])
    normal = branch / np.linalg.norm(branch)
    assert abs(f_inside[0] @ np.array([-normal[1], normal[0]])) > 1e-4 * np.linalg.norm(f_inside[0])
    assert across.a["f"][:, :2] == pytest.approx(f_inside, rel=1e-9, abs=1e-12 * np.abs(f_inside).max())
    assert across.a["tq"][:, 2] == pytest.approx(inside.a["tq"][:, 2], rel=1e-9, abs=1e-12)
    assert across.stress() == pytest.approx(inside.stress(), rel=1e-9, abs=1e-12 * np.abs(inside.stress()).max())


def plane_shear_stress(sheared: S.ShearCell, heights) -> np.ndarray:
    """σ_xy across each horizontal plane y = y0 by the method of planes: the x force that the pairs crossing it
    (through the nearest image) exert on the particles above it, per unit length (discs). The forces are the
    kernel's own (compute_forces on the crossing pairs alone, at the predicted velocities of the last step and on a
    copy of their contact histories); the kinetic flux is left out (small at I = 1e-2)."""
    a, c = sheared.a, sheared.c
    x, lx, ly = a["x"], c[S.LX], c[S.LY]
    n = len(x)
    i, j = np.repeat(np.arange(n), np.diff(a["nb_start"])), a["nb_j"]
    yi, yj = x[i, 1], x[j, 1].copy()
    yj[yi - yj > 0.5 * ly] += ly
    yj[yi - yj < -0.5 * ly] -= ly
    lo, hi = np.minimum(yi, yj), np.maximum(yi, yj)
    out = []
    for y0 in heights:
        crossing = np.zeros(len(j), bool)
        for level in (y0 - ly, y0, y0 + ly):
            crossing |= (lo < level) & (level < hi)
        order = np.argsort(i[crossing], kind="stable")
        start = np.concatenate([[0], np.cumsum(np.bincount(i[crossing], minlength=n))])
        f, tq = np.zeros((n, 3)), np.zeros((n, 3))
        S.compute_forces(x, a["vp"], a["wp"], f, tq, a["rad"], a["mass"], a["kind"], start,
                         j[crossing][order].copy(), a["nb_slot"][crossing][order].copy(), a["ph"].copy(),
                         a["pfree"].copy(), a["wslot"].copy(), a["wph"].copy(), a["wfree"].copy(), a["cnt"].copy(),
                         a["pp"], a["pw"], a["pl"], a["sim"], a["g"], c, np.zeros(S.INST_SIZE))
        above = (x[:, 1] - y0) % ly < 0.5 * ly
        out.append(f[above, 0].sum() / lx)
    return np.array(out)


def test_a_sheared_packing_carries_a_uniform_shear_stress_across_the_boundary_and_inside():
    """Steady simple shear has no body force, so σ_xy is the same across every horizontal plane: across the
    Lees–Edwards boundary (y0 = 0) as across seven planes inside, each within three standard errors (40 snapshots
    over 0.4 strain at I = 1e-2, after 0.3 strain of preshear) and 4 % of their mean, and their mean is the virial
    σ_xy of the contacts (docs/reference.md §13). Momentum conservation makes σ_xy uniform in any steady state, so
    this checks the stress the boundary transmits, not U: a 5 % error in U passes it and fails the tests above."""
    sc = scene(2, friction=0.4)
    sheared, servo = compacted(sc, 300)
    C.shear(sheared, servo, 1e-2, 0.3)
    rate = sheared.c[S.RATE]
    steps = int(0.01 / (rate * sheared.c[S.DT]))
    planes, virial = [], []
    for _ in range(40):
        sheared.advance(steps)
        planes.append(plane_shear_stress(sheared, np.linspace(0.0, 1.0, 8, endpoint=False) * sheared.c[S.LY]))
        virial.append(sheared.a["inst"][S.SIG + 1])
    planes = np.array(planes)
    mean, error = planes.mean(axis=0), planes.std(axis=0, ddof=1) / np.sqrt(len(planes))
    overall = mean.mean()
    assert abs(overall) > 10 * error.max()  # the cell is sheared
    for y_mean, y_error in zip(mean, error):
        assert abs(y_mean - overall) < 3 * y_error and abs(y_mean / overall - 1) < 0.04, (mean, error)
    assert overall == pytest.approx(np.mean(virial), rel=0.03)


def _pair_run(dashpot_velocity: str, steps: int = 60, **contact):
    """Two discs of the test scene (hopper.dem.scene; its [contact] updated by `contact`) colliding obliquely,
    spinning, in free space: stepped by the scene's shear cell (at rest, far from its boundaries) and by the
    hopper's System with the same integrator option. Returns (cell, system) after `steps` steps, through the
    collision."""
    data = copy.deepcopy(SCENE)
    data["run"]["dashpot_velocity"] = dashpot_velocity
    data["contact"].update(contact)
    sc = scene_from_dict(data)
    x = np.array([[9.5, 10.0, 0.0], [10.42, 10.26, 0.0]])
    v = np.array([[0.4, 0.1, 0.0], [-0.4, -0.05, 0.0]])
    rad = np.array([0.5, 0.45])
    dt = pair_dt(2, sc.particle_law)
    cell = S.ShearCell.of_scene(sc, x, rad, dt, (20.0, 20.0, 1.0), le=True)
    cell.a["v"][:] = v
    cell.a["w"][:, 2] = (3.0, -1.0)
    cell.refresh()
    hopper = System.create(2, x, rad, sc.density, [], sc.particle_law, sc.wall_law, dt, np.zeros(3), [-1.0] * 3,
                           [21.0] * 3, sc.run["skin"], velocities=v,
                           half_step=sc.run["dashpot_velocity"] == "half_step")
    hopper.arrays["w"][:, 2] = (3.0, -1.0)
    hopper.refresh()
    cell.advance(steps)
    hopper.advance(steps)
    return cell, hopper


@pytest.mark.parametrize("dashpot_velocity", ["predicted", "half_step"])
def test_the_shear_cell_steps_with_the_integrator_of_its_scene(dashpot_velocity):
    """The shear cell of a scene is stepped as the hopper steps that scene: with run.dashpot_velocity = "half_step"
    (LAMMPS's convention) the dashpots and histories see the half-step velocity in both, by default the predicted
    one: the same step functions and the same contact loop, so the same trajectory to the last bit, while through a
    collision the two conventions part at O(dt)."""
    cell, hopper = _pair_run(dashpot_velocity)
    other, _ = _pair_run("half_step" if dashpot_velocity == "predicted" else "predicted")
    for k in ("x", "v", "w"):
        assert np.array_equal(cell.a[k], hopper.arrays[k]), k
    assert np.abs(other.a["v"] - cell.a["v"]).max() > 1e-6 * np.abs(cell.a["v"]).max()


@pytest.mark.parametrize("option", [{"torque_arm": "contact_point"}, {"tangential_history": "rotated"},
                                    {"dashpot_onset": "plain"}, {"friction_limit": "absolute"},
                                    {"rolling_friction": 0.1}])
def test_a_contact_option_reaches_the_hopper_and_the_shear_cell_alike(option):
    """A [contact] option of the scene changes the collision, and changes it the same in the hopper and in the
    shear cell (one contact loop, hopper.dem.integrate.pair_forces): the two stay identical to the last bit."""
    cell, hopper = _pair_run("predicted", **option)
    plain, plain_hopper = _pair_run("predicted")
    for k in ("x", "v", "w"):
        assert np.array_equal(cell.a[k], hopper.arrays[k]), k
    assert not np.array_equal(cell.a["w"], plain.a["w"]) and not np.array_equal(hopper.arrays["w"],
                                                                               plain_hopper.arrays["w"])


def test_a_disc_rebounds_from_the_rigid_plate_with_the_restitution_of_the_law():
    """A plate particle (wall cell, ShearCell.freeze_top) is a rigid body: it keeps its velocity exactly, and a free
    disc hitting it head-on sees the reduced mass m* = m of its own (hopper.dem.integrate.RIGID_MASS), so that it
    rebounds with ε times its speed, ε the law's restitution (eq. 13.1 with m_p = 2 m*; docs/reference.md §11)
    to the O(dt) of 50 steps a collision."""
    lw = law(stiffness=1.0e4, restitution=0.5, friction=0.4)
    dt = pair_dt(2, lw)
    plate_vx, v0 = 0.02, 0.1
    cell = S.ShearCell(2, np.array([[5.0, 5.4, 0.0], [5.0, 4.35, 0.0]]), np.full(2, 0.5), DENSITY, lw, lw, dt, 0.1,
                       (10.0, 6.0, 1.0), le=False)
    assert cell.freeze_top(1.0) == 1 and cell.a["kind"].tolist() == [1, 0]
    cell.set_plate_velocity(plate_vx)
    cell.a["v"][1] = (plate_vx, v0, 0.0)  # no tangential slip: a head-on collision
    cell.refresh()
    steps = int(3 * 0.15 / v0 / dt)  # approach, contact and part
    x_plate = cell.a["x"][0].copy()
    for _ in range(steps):
        x_plate[0] += dt * plate_vx
    cell.advance(steps)
    assert cell.a["v"][0].tolist() == [plate_vx, 0.0, 0.0] and np.array_equal(cell.a["x"][0], x_plate)
    assert cell.a["v"][1, 1] == pytest.approx(-0.5 * v0, rel=0.02)


def test_a_cell_narrower_than_three_neighbour_ranges_is_refused():
    """Along a periodic axis the 3-cell stencil needs three distinct cells (hopper.dem.cells.MIN_PERIODIC_CELLS): a
    box of 2.5 across holds two cells of 2 R + skin = 1.1, and is refused rather than pairing twice."""
    lw = law(stiffness=1.0e4, restitution=0.5, friction=0.4)
    with pytest.raises(SolverFailure, match="narrower than three neighbour ranges"):
        S.ShearCell(2, np.array([[0.5, 0.5, 0.0], [1.5, 5.0, 0.0]]), np.full(2, 0.5), DENSITY, lw, lw, 1e-3, 0.1,
                    (2.5, 10.0, 1.0), le=True)
