"""The time-stepping kernel with a box periodic along y (a 3D slot hopper's periodic depth): contacts across the
boundary are the contacts inside it, momentum is conserved as particles cross, and a particle leaving through
y = +L/2 comes back at −L/2 moving as before."""
import numpy as np

from hopper.dem.system import System

from .conftest import DENSITY, law, make_system, pair_dt

L = 6.0  # the period (particle diameters: R = 0.5)


def periodic_system(positions, radii, velocities=None, pp=None, period=L, box=10.0) -> System:
    """Spheres, no gravity, no walls, periodic along y with `period`, the x and z extents ±box."""
    pp = pp or law()
    return System.create(3, np.asarray(positions, float), np.asarray(radii, float), DENSITY, [], pp, pp,
                         pair_dt(3, pp), np.zeros(3), [-box, -period / 2, -box], [box, period / 2, box], 0.1,
                         velocities=velocities, period_y=period)


def test_a_pair_touching_across_the_boundary_feels_the_force_it_feels_inside():
    """Overlap 0.1 across y = ±L/2: equal and opposite forces, the same (to round-off) as the same pair placed
    side by side in the middle of the box, pushing the particles apart through the boundary."""
    friction = law(friction=0.5)
    v = [[0.1, 0.2, -0.3], [-0.2, 0.1, 0.05]]
    across = periodic_system([[0.0, L / 2 - 0.45, 0.0], [0.1, -L / 2 + 0.45, 0.0]], [0.5, 0.5], v, friction)
    inside = make_system(3, [[0.0, -0.45, 0.0], [0.1, 0.45, 0.0]], [0.5, 0.5], velocities=v, pp=friction)
    f = across.arrays["f"]
    assert np.allclose(f[0], -f[1], rtol=0, atol=1e-12 * np.abs(f).max())
    assert f[0, 1] < 0 < f[1, 1]  # the partner's image is above particle 0 (at y = L/2 + 0.45)
    assert np.allclose(f, inside.arrays["f"], rtol=1e-9, atol=0)
    across.advance(200)
    inside.advance(200)
    shifted = across.arrays["x"].copy()
    shifted[:, 1] -= np.where(shifted[:, 1] > 0, L / 2, -L / 2)  # the images side by side about y = 0
    assert np.allclose(shifted, inside.arrays["x"], rtol=0, atol=1e-9)
    assert np.allclose(across.arrays["v"], inside.arrays["v"], rtol=0, atol=1e-9)


def test_momentum_is_conserved_to_round_off_as_particles_cross_the_boundary():
    """200 frictional spheres with random velocities, colliding for 6000 steps in a box periodic along y (x and z
    open): the total momentum stays what it was to round-off, while many particles cross y = ±L/2."""
    rng = np.random.default_rng(3)
    n = 200
    side = 5.0
    x = np.column_stack([rng.uniform(-side, side, n), rng.uniform(-L / 2, L / 2, n), rng.uniform(-side, side, n)])
    keep = [0]
    for i in range(1, n):  # no initial overlaps (minimum image along y)
        d = x[keep] - x[i]
        d[:, 1] -= L * np.round(d[:, 1] / L)
        if np.all(np.linalg.norm(d, axis=1) > 1.0):
            keep.append(i)
    x = x[keep]
    v = rng.normal(0.0, 5.0, x.shape)
    rough = law(friction=0.5, restitution=0.7, rolling_friction=0.2)
    s = periodic_system(x, rng.uniform(0.4, 0.5, len(x)), v, rough, box=3 * side)
    m = s.arrays["mass"][:, None]
    p0 = np.sum(m * s.arrays["v"], axis=0)
    scale = float(np.sum(m * np.linalg.norm(s.arrays["v"], axis=1)[:, None]))
    crossings = 0
    for _ in range(600):
        y = s.arrays["x"][:, 1].copy()
        s.advance(10)
        crossings += int(np.count_nonzero(np.abs(s.arrays["x"][:, 1] - y) > L / 2))
    assert np.all(np.abs(s.arrays["x"][:, 1]) <= L / 2)
    assert crossings > 50
    assert s.arrays["cnt"][1] > 10  # neighbour-list builds
    assert np.abs(np.sum(m * s.arrays["v"], axis=0) - p0).max() < 1e-13 * scale


def test_a_particle_leaving_through_the_top_of_the_period_comes_back_at_the_bottom():
    dt = pair_dt(3, law())
    steps = 100
    v = [0.3, 0.02 / (steps * dt), -0.1]  # 0.02 in y over the steps: from 0.01 below +L/2 to 0.01 above −L/2
    s = periodic_system([[0.0, L / 2 - 0.01, 0.0]], [0.5], [v])
    s.advance(steps)
    assert np.allclose(s.arrays["x"][0], [0.3 * steps * dt, -L / 2 + 0.01, -0.1 * steps * dt], rtol=0, atol=1e-12)
    assert np.array_equal(s.arrays["v"][0], v)
