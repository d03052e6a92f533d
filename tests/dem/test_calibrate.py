"""DEM calibration (hopper.dem.calibrate and its cells, protocol and results on hopper.dem.shearcell, `hopper dem
calibrate`; docs/reference.md §13; the pure maps are tests/dem/test_calibration_maps.py): the virial against the
energy, Lees–Edwards momentum and shear profile, the friction angles of frictionless and frictional discs, the wall
friction bound, seeds, and the CLI's JSON and error contract.

Small cells at a low stiffness number (κ = 300) keep the file fast; the README numbers come from `hopper bench
calibrate`."""
import copy
import json
import math
from dataclasses import replace

import numpy as np
import pytest
from click.testing import CliRunner

from hopper import units
from hopper.cli import main
from hopper.dem import calibrate as C
from hopper.dem import calibration_cells as cells
from hopper.dem import calibration_maps as maps
from hopper.dem import calibration_protocol as protocols
from hopper.dem import calibration_results as results
from hopper.dem import shearcell as S
from hopper.dem.scene import scene_from_dict
from hopper.errors import InvalidInput

KAPPA = 300.0

SCENE = {
    "scene": {"dimension": 2, "seed": 4, "gravity": 1.0},
    "particles": {"count": 1000, "diameter": 1.0, "dispersity": 0.2, "density": 1.0},
    "contact": {"stiffness": 1.0e4, "restitution": 0.5, "friction": 0.4},
    "wall_contact": {"friction": 0.2},
    "hopper": {"half_angle": 20.0, "outlet": 8.0, "height": 60.0, "bin_height": 100.0},
    "run": {"discharge_time": 10.0},
}


def scene(dim=2, friction=0.4, wall_friction=0.2, seed=4, **contact):
    data = copy.deepcopy(SCENE)
    data["scene"].update(dimension=dim, seed=seed)
    data["contact"].update(friction=friction, **contact)
    data["wall_contact"]["friction"] = wall_friction
    return scene_from_dict(data)


def pressure(sc, kappa=KAPPA):
    return maps.pressure_for_stiffness(sc.particle_law, sc.dim, sc.diameter, kappa)


def compacted(sc, n, kappa=KAPPA):
    p = pressure(sc, kappa)
    return cells.bulk_cell(sc, n, p, maps.time_step(sc, p))


# ------------------------------------------------------------------------------------------- the φ mapping


# ------------------------------------------------------------------------------------------- the cell itself
@pytest.mark.parametrize("dim, n", [(2, 200), (3, 300)])
def test_virial_is_the_derivative_of_the_elastic_energy(dim, n):
    """In a static frictionless packing (sheared first, so that pairs meet across the shifted Lees–Edwards images)
    the virial stress equals −(1/V) ∂E/∂ε: σ_yy from a stretch of y, σ_xy from an affine shear x → x + γ y, with
    E = Σ ½ K δ² summed here independently over all pairs and images."""
    sc = scene(dim, friction=0.0)
    cell, servo = compacted(sc, n)
    cells.shear(cell, servo, 1e-2, 0.15)
    cell.set_shear_rate(0.0)  # relax at the pressure, then hold the volume
    p = servo["pressure"]
    for mode in (S.AXIAL, S.OFF):
        cell.set_servo(mode, p, servo["gain"], servo["cap"])
        for _ in range(40):
            cell.advance(2000)
            if cell.kinetic_energy() < 1e-8 * p * cell.particle_volume:  # rattlers keep a little
                break
    assert cell.kinetic_energy() < 1e-8 * p * cell.particle_volume
    a, c = cell.a, cell.c
    x, rad, k = a["x"].copy(), a["rad"], sc.particle_law.stiffness
    lx, ly, lz, offset = c[S.LX], c[S.LY], c[S.LZ], c[S.OFFSET]
    assert offset > 0.5  # the images above are shifted by more than a radius

    def energy(stretch_y: float, gamma: float) -> float:
        X = x.copy()
        X[:, 1] *= stretch_y
        X[:, 0] += gamma * X[:, 1]
        height, shift = ly * stretch_y, offset + gamma * ly * stretch_y
        e = 0.0
        for i in range(len(X) - 1):
            d = X[i] - X[i + 1:]
            up, down = d[:, 1] > 0.5 * height, d[:, 1] < -0.5 * height
            d[up, 1] -= height
            d[up, 0] -= shift
            d[down, 1] += height
            d[down, 0] += shift
            d[:, 0] -= lx * np.floor(d[:, 0] / lx + 0.5)
            if dim == 3:
                d[:, 2] -= lz * np.floor(d[:, 2] / lz + 0.5)
            overlap = rad[i] + rad[i + 1:] - np.linalg.norm(d, axis=1)
            e += 0.5 * k * np.sum(overlap[overlap > 0] ** 2)
        return e

    volume = lx * ly * (lz if dim == 3 else 1.0)
    h = 1e-7
    syy = -(energy(1 + h, 0) - energy(1 - h, 0)) / (2 * h) / volume
    sxy = -(energy(1, h) - energy(1, -h)) / (2 * h) / volume
    sigma = cell.stress()
    assert sigma[1, 1] == pytest.approx(syy, rel=1e-5)
    assert sigma[0, 1] == pytest.approx(sxy, rel=1e-4, abs=1e-6 * syy)
    assert abs(sigma[0, 1]) > 1e-3 * syy


def test_static_packing_carries_the_applied_pressure():
    """Compacted under the servo and at rest, the bulk cell's virial pressure is the target, and the virial σ_yy
    of the wall cell's layer is the load that the piston carries and the bottom wall receives (force balance
    through the packing; the virial is over the box between wall and piston, whose particle centres lie within a
    radius of them, hence the 2 R/L_y correction)."""
    sc = scene(2, friction=0.5)
    p = pressure(sc)
    cell, servo = compacted(sc, 200)
    assert np.trace(cell.stress()[:2, :2]) / 2 == pytest.approx(p, rel=cells.SETTLED_STRESS)
    layer, _ = cells.wall_cell(sc, 200, p, p, maps.time_step(sc, p))
    layer.set_servo(S.OFF)
    layer.start_measuring()
    layer.advance(4000)
    m = layer.stop_measuring()
    area = layer.area
    assert m["top_fy"] / area == pytest.approx(p, rel=cells.SETTLED_STRESS)
    assert -m["wall_fy"] == pytest.approx(m["top_fy"], rel=1e-3)
    height = layer.c[S.LY]
    radius = float(np.mean(layer.a["rad"]))
    assert m["contact_stress"][1, 1] == pytest.approx(m["top_fy"] / area * (1 - 2 * radius / height), rel=0.02)


def test_lees_edwards_conserves_momentum_and_imposes_the_shear_rate():
    """At fixed volume, pair forces and the image shift conserve Σ m v_y and the peculiar momentum
    Σ m (v_x − γ̇ (y − L_y/2)) to round-off, and the time-averaged velocity profile has the imposed slope γ̇."""
    sc = scene(2, friction=0.4)
    cell, servo = compacted(sc, 300)
    rate = 1e-2 / servo["tg"]
    cell.set_servo(S.OFF)
    cell.set_shear_rate(rate)
    a = cell.a
    m = a["mass"]
    scale = float(np.sum(m * np.abs(a["v"][:, 0])))
    dt = cell.c[S.DT]
    steps = int(0.05 / (rate * dt))
    ys, vs = [], []
    for _ in range(20):
        cell.advance(steps)
        ly = cell.c[S.LY]
        ys.append(a["x"][:, 1].copy())
        vs.append(a["v"][:, 0].copy())
        assert abs(np.sum(m * a["v"][:, 1])) < 1e-12 * scale
        assert abs(np.sum(m * (a["v"][:, 0] - rate * (a["x"][:, 1] - 0.5 * ly)))) < 1e-10 * scale
    assert cell.c[S.OFFSET] > 0 and cell.c[S.BUILDS] > 0
    y, v = np.concatenate(ys), np.concatenate(vs)
    slope = np.polyfit(y, v, 1)[0]
    assert slope == pytest.approx(rate, rel=0.1)


# ------------------------------------------------------------------------------------------- φ of discs
@pytest.fixture(scope="module")
def disc_phi():
    """σ_xy/σ_yy and φ of frictionless and frictional (μ* = 0.4) discs at I = 1e-3 (0.6 strain, 3 blocks)."""
    out = {}
    for mu in (0.0, 0.4):
        sc = scene(2, friction=mu)
        cell, servo = compacted(sc, 300)
        cells.shear(cell, servo, protocols.PRESHEAR_INERTIAL_NUMBER, 0.5)
        cells.shear(cell, servo, 1e-3, 0.05)
        blocks = cells.shear(cell, servo, 1e-3, 0.6, 3)
        out[mu] = cells._rate_result(blocks, 2, 1e-3, 0.0, cell.c[S.DT], 300)
    return out


@pytest.mark.slow  # the disc_phi fixture: 1.2 strain of two 300-disc packings (90 s loaded)
def test_frictionless_discs_have_a_small_positive_friction_angle(disc_phi):
    """Frictionless discs still resist shear (geometric friction): da Cruz et al. (2005, PRE 72 021309, arXiv
    cond-mat/0503682, text to Figs. 6-7 [S-exc]) give μ*_min ≈ 0.11 for μ = 0 in plane shear. Allowed: 0.11 within
    ±0.04 and three standard errors."""
    r = disc_phi[0.0]
    assert r.phi > 3 * r.phi_error
    assert abs(r.stress_ratio - 0.11) < 0.04 + 3 * r.stress_ratio_error


@pytest.mark.slow
def test_friction_angle_rises_with_particle_friction(disc_phi):
    lo, hi = disc_phi[0.0], disc_phi[0.4]
    assert hi.phi - lo.phi > 3 * math.hypot(lo.phi_error, hi.phi_error)
    assert hi.solid_fraction < lo.solid_fraction  # frictional discs flow looser (da Cruz et al. 2005, Fig. 6a)


# ------------------------------------------------------------------------------------------- φ_w
WALL = protocols.Protocol(wall_particles=150, transient_slide=0.05, slide=0.2, wall_blocks=3)


@pytest.fixture(scope="module")
def walls():
    out = {}
    for mu_w in (0.05, 0.15, 1.0):
        sc = scene(2, friction=0.5, wall_friction=mu_w)
        p = pressure(sc)
        out[mu_w] = cells.measure_phi_w(sc, WALL, p, maps.time_step(sc, p))[0]
    return out


@pytest.mark.slow  # the walls fixture: three wall materials, three loads each (90 s loaded)
def test_wall_friction_never_exceeds_the_contact_friction(walls):
    """|F_t| ≤ μ_w max(F_n, 0) at every wall contact, so τ_w ≤ μ_w Σ max(F_n, 0)/A at every step (and in the
    mean); φ_w ≤ arctan μ_w up to the tensile dashpot forces, which friction_bound accounts for."""
    for mu_w, wall in walls.items():
        for load in wall.loads:
            assert load.shear_stress <= load.friction_bound * load.normal_stress * (1 + 1e-12)
            assert load.friction_bound == pytest.approx(mu_w, rel=1e-3)
        assert wall.phi_w <= math.degrees(math.atan(mu_w)) + 3 * wall.phi_w_error + 1e-9


@pytest.mark.slow
def test_wall_friction_rises_with_the_wall_material_and_is_capped_by_the_bulk(walls):
    """φ_w rises with μ_w. Walls much smoother than the material (μ* = 0.5 discs: σ_xy/σ_yy ≈ 0.28 in the bulk)
    let the layer slide on them, every wall contact at its Coulomb limit, so φ_w = arctan μ_w and the wall yield
    locus passes through the origin; a wall rougher than the material (μ_w = 1) does not let it slide, and φ_w stays
    far below arctan μ_w = 45°, set by the layer's own strength. The rough wall's slip at one load is chaotic: over
    fill seeds 2-4, before and after the shear cell moved onto the hopper's kernel (2026-12-20), single loads slipped
    0.15-0.92 and the mean over the loads 0.22-0.58 (φ_w 7.2-13.6°), so the layer is judged by its mean slip against
    the package's sliding criterion (MIN_SLIP), not by one load."""
    smooth, less, rough = walls[0.05], walls[0.15], walls[1.0]
    assert less.phi_w > smooth.phi_w + 3 * math.hypot(smooth.phi_w_error, less.phi_w_error)
    for mu_w, wall in ((0.05, smooth), (0.15, less)):
        assert wall.phi_w == pytest.approx(math.degrees(math.atan(mu_w)), abs=0.02 + 3 * wall.phi_w_error)
        assert wall.through_origin
        assert min(load.slip for load in wall.loads) > 0.8
    assert rough.phi_w < 25.0
    assert sum(load.slip for load in rough.loads) / len(rough.loads) < results.MIN_SLIP
    assert "does not slide" in results.wall_message(rough) and results.wall_message(smooth) == ""


# ------------------------------------------------------------------------------------------- reproducibility
TINY = protocols.Protocol(particles=200, wall_particles=120, preshear_strain=0.05, transient_strain=0.01, strain=0.04,
                  blocks=2, run_in_slide=0.02, transient_slide=0.01, slide=0.04, wall_blocks=2, loads=(1.0, 2.0))


def test_same_seed_gives_the_same_result_and_another_seed_does_not(nulls_without_reason):
    sc = scene(2, seed=11)
    prot = replace(TINY, pressure=pressure(sc))
    first = C.calibrate(sc, prot)
    one, two = first.to_dict(), C.calibrate(sc, prot).to_dict()
    other = C.calibrate(scene(2, seed=12), prot).to_dict()
    for d in (one, two, other):
        d.pop("wall_time")
    assert one == two
    assert one["phi"] != other["phi"]
    assert one["rates"][0]["intermediate"] is None  # discs
    assert nulls_without_reason(one) == []
    bare = replace(first, wall=None).to_dict()  # as without the wall test (protocol.wall = false)
    assert bare["wall"] is None and nulls_without_reason(bare) == []


def test_every_null_of_a_calibration_has_its_reason(nulls_without_reason):
    """The protocol's defaults, a restitution instead of a damping rate, plane flow's missing intermediate stress:
    each null says why (a whole calibration: test_same_seed_gives_the_same_result_and_another_seed_does_not)."""
    assert nulls_without_reason(protocols.Protocol().to_dict()) == []
    assert nulls_without_reason(scene(2).particle_law.to_dict()) == []
    assert scene(2).particle_law.damping_rate is None
    assert nulls_without_reason(maps.jenike_angle(np.diag([2.0, 1.0, 1.5]), 2)) == []


# ------------------------------------------------------------------------------------------- CLI
def _scene_file(tmp_path, **changes) -> str:
    data = copy.deepcopy(SCENE)
    for key, value in changes.items():
        table, name = key.split("__")
        data[table][name] = value
    lines = []
    for table, keys in data.items():
        lines.append(f"[{table}]")
        lines += [f"{k} = {json.dumps(v)}" for k, v in keys.items()]
    path = tmp_path / "scene.toml"
    path.write_text("\n".join(lines) + "\n")
    return str(path)


@pytest.mark.slow  # one quick calibration through the command line: about 15 s
def test_cli_json_follows_the_vocabulary(tmp_path, monkeypatch):
    """The JSON and then the text of one calibration: the second command reuses the first's result (the same scene
    and options; that a seed reproduces a calibration is tested above), so the material is calibrated once."""
    path = _scene_file(tmp_path)
    p = pressure(scene()) / 1e3
    done, calibrate = [], C.calibrate

    def once(*args, **kwargs):
        if not done:
            done.append(calibrate(*args, **kwargs))
        return done[0]

    monkeypatch.setattr(C, "calibrate", once)
    r = CliRunner().invoke(main, ["dem", "calibrate", path, "--quick", "--json", "--particles", "200", "--strain",
                                  "0.05", "--pressure", str(p)])
    assert r.exit_code == 0, (r.output, r.exception)
    data = json.loads(r.stdout)
    for key in units._keys(data):
        assert key in units.UNITS, key
    for key, unit in data["units"].items():
        assert unit in units.allowed(key), key
    assert data["units"]["stiffness"] == "N/m²"  # discs: per metre of depth
    for key in ("phi", "phi_error", "phi_w", "phi_w_error", "bulk_density", "inertial_number"):
        assert isinstance(data[key], float), key
    assert data["inertial_number"] == 1e-3 and data["inertial_number_slow"] == 5e-4
    assert data["parameters"]["seed"] == SCENE["scene"]["seed"] and data["version"]
    # the plan the budget is applied to bounds the steps the calibration took
    prot = replace(protocols.quick_protocol(2), particles=200, strain=0.05, pressure=p * 1e3)
    plan = C.planned_work(scene(), prot, p * 1e3, data["dt"])
    assert plan["steps"] <= data["steps"] <= plan["steps"] + plan["compaction_steps"]
    text = CliRunner().invoke(main, ["dem", "calibrate", path, "--quick", "--particles", "200", "--strain", "0.05",
                                     "--pressure", str(p)])
    assert text.exit_code == 0 and "φ_w (wall friction angle)" in text.stdout
    assert len(done) == 1 and f"{data['phi']:.2f} ± {data['phi_error']:.2f}°" in text.stdout


@pytest.mark.parametrize("changes, args, needle", [
    ({"particles__count": 0}, [], "particles.count"),
    ({"contact__friction": 0.0, "contact__restitution": 1.0}, [], "contact.restitution"),
    ({}, ["--inertial-number", "0.01"], "--inertial-number"),
    ({}, ["--pressure", "-1"], "--pressure"),
    ({}, ["--pressure", "nan"], "--pressure"),
    ({"scene__dimension": 3}, ["--particles", "60"], "more particles"),
])
def test_cli_bad_input_is_one_line_and_exit_2(tmp_path, changes, args, needle):
    path = _scene_file(tmp_path, **changes)
    r = CliRunner().invoke(main, ["dem", "calibrate", path, *args])
    assert r.exit_code == 2, (r.output, r.exception)
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("hopper: error:") and needle in lines[0], r.stderr
    assert "Traceback" not in r.output


# ---------------------------------------------------------------------------------------------- bounded work
@pytest.fixture
def no_cells(monkeypatch):
    """Fail the test if a calibration builds a cell: the refusals must come before any work."""
    def built(*args, **kwargs):
        raise AssertionError("a cell was built")

    monkeypatch.setattr(cells, "bulk_cell", built)
    monkeypatch.setattr(cells, "wall_cell", built)


def test_a_calibration_too_large_for_the_memory_is_refused_before_any_cell(no_cells):
    with pytest.raises(InvalidInput, match="GiB of memory"):
        C.calibrate(scene(), replace(protocols.Protocol(), particles=10**9))


def test_the_memory_estimate_bounds_the_arrays_of_a_shear_cell():
    sc = scene()
    n = 300
    rad = 0.5 * sc.diameter * np.ones(n)
    side = 30.0 * sc.diameter
    x, placed = S.random_placement(rad, np.zeros(3), np.array([side, side, 1.0]), 2, True,
                                   np.array([12345], np.uint64))
    assert placed == n
    cell = S.ShearCell(2, x, rad, sc.density, sc.particle_law, sc.wall_law, 1e-3, sc.run["skin"],
                       (side, side, 1.0), le=True)
    held = sum(a.nbytes for a in cell.a.values())
    assert held <= C.memory_estimate(sc, replace(protocols.Protocol(), particles=n, wall_particles=n))


@pytest.mark.parametrize("changes", [{"strain": 1e9}, {"inertial_number": 1e-12}, {"pressure": 1e-27}])
def test_a_calibration_over_the_particle_step_budget_is_refused_with_the_planned_work(no_cells, changes):
    from hopper.dem.budget import MAX_PARTICLE_STEPS

    sc = scene()
    protocol = replace(protocols.Protocol(), **{"pressure": pressure(sc), **changes})
    p = protocol.pressure
    planned = C.planned_work(sc, protocol, p, maps.time_step(sc, p))
    assert planned["particle_steps"] > MAX_PARTICLE_STEPS
    with pytest.raises(InvalidInput, match="particle-steps") as exc:
        C.calibrate(sc, protocol)
    assert f"{planned['particle_steps']:.3g} particle-steps" in str(exc.value)


def test_the_planned_work_scales_as_strain_over_the_inertial_number_and_one_over_root_pressure():
    sc = scene()
    base = replace(protocols.Protocol(), pressure=pressure(sc), preshear_strain=0.0, wall=False)
    dt = maps.time_step(sc, base.pressure)

    def steps(**changes):
        prot = replace(base, **changes)
        return C.planned_work(sc, prot, prot.pressure, dt)["steps"]

    assert steps(strain=2.0, transient_strain=0.2) == pytest.approx(2.0 * steps())
    assert steps(inertial_number=0.5e-3) == pytest.approx(2.0 * steps())
    assert steps(pressure=4.0 * base.pressure) == pytest.approx(0.5 * steps())


def test_a_pressure_that_presses_the_grains_into_each_other_is_refused(no_cells):
    sc = scene()
    with pytest.raises(InvalidInput, match="--pressure"):
        C.calibrate(sc, replace(protocols.Protocol(), pressure=1e33))
    from hopper.dem.scene import MAX_STATIC_OVERLAP

    law = sc.particle_law
    most = maps.pressure_for_stiffness(law, sc.dim, sc.diameter, sc.diameter / (MAX_STATIC_OVERLAP * sc.d_min))
    assert maps.contact_overlap(law, sc.dim, sc.diameter, most) == pytest.approx(MAX_STATIC_OVERLAP * sc.d_min)
    C.check_pressure(sc, 0.999 * most)
    with pytest.raises(InvalidInput):
        C.check_pressure(sc, 1.001 * most)


@pytest.mark.parametrize("args, needle", [
    (["--particles", "1000000000"], "GiB of memory"),
    (["--strain", "1e9"], "particle-steps"),
    (["--inertial-number", "1e-12"], "particle-steps"),
    (["--pressure", "1e-30"], "particle-steps"),
    (["--pressure", "1e30"], "--pressure"),
])
def test_cli_unbounded_calibrations_are_one_line_and_exit_2(tmp_path, no_cells, args, needle):
    r = CliRunner().invoke(main, ["dem", "calibrate", _scene_file(tmp_path), *args])
    assert r.exit_code == 2, (r.output, r.exception)
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("hopper: error:") and needle in lines[0], r.stderr


# ---------------------------------------------------------------------------------------------- what a result states
def _rates(sc, p):
    """Two stand-in RateResults (no cell is sheared): what calibrate() reports around them is under test."""
    rate = results.RateResult(
        inertial_number=1e-3, shear_rate=1.0, strain=1.0, steps=1, phi=24.0, phi_error=0.3, stress_ratio=0.4,
        stress_ratio_error=0.01, solid_fraction=0.58, solid_fraction_error=1e-3, normal_stress=p, principal_angle=45.0,
        normal_stress_difference=0.0, intermediate=0.3 if sc.dim == 3 else None,
        intermediate_reason="" if sc.dim == 3 else "plane flow", kinetic_fraction=0.0, coordination_number=4.0,
        phi_plane=True, block_phi=(24.0, 24.0))
    return (rate, replace(rate, inertial_number=5e-4)), 200, 1


@pytest.fixture
def no_shearing(monkeypatch):
    """calibrate() without its cells: measure_phi returns stand-in rates at the protocol's pressure."""
    monkeypatch.setattr(C, "measure_phi", lambda sc, protocol, p, dt, progress=None: _rates(sc, p))


@pytest.mark.parametrize("dim", [2, 3])
def test_a_result_states_the_measured_seed_spread_and_a_quick_one_its_bias(no_shearing, nulls_without_reason, dim):
    sc = scene(dim)
    p = pressure(sc)
    quick = C.calibrate(sc, replace(protocols.quick_protocol(dim), pressure=p, wall=False)).to_dict()
    full = C.calibrate(sc, replace(protocols.Protocol(), pressure=p, wall=False)).to_dict()
    assert quick["parameters"]["protocol"]["quick"] and not full["parameters"]["protocol"]["quick"]
    bias, error = protocols.QUICK_PHI_BIAS[3]
    assert error > 0  # measured over seeds (docs/reference.md §13.4)
    stated = f"{bias:+.1f} ± {error:.1f}°"
    assert stated in quick["message"] and protocols.REPEATABILITY_MATERIAL in quick["message"]
    assert "quick" not in full["message"] and full["quick_bias"] is None and full["quick_bias_reason"]
    if dim == 3:
        assert (quick["quick_bias"], quick["quick_bias_error"]) == (bias, error)
        # one seed's block error leaves out the spread over seeds, and says so, for each protocol its own
        for data, name in ((full, "full"), (quick, "quick")):
            spread, seeds = protocols.PHI_SEED_SPREAD[3][name]
            assert spread > 0 and seeds >= 3
            assert data["phi_seed_spread"] == spread and f"{spread:.1f}° over {seeds} seeds" in data["error_method"]
    else:
        assert quick["quick_bias"] is None and "discs" in quick["quick_bias_reason"]
        assert full["phi_seed_spread"] is None and "discs" in full["phi_seed_spread_reason"]
    for data in (quick, full):
        assert nulls_without_reason(data) == []
        for key in units._keys(data):
            assert key in units.UNITS, key


@pytest.mark.parametrize("dim", [2, 3])
def test_the_stiffness_number_reported_is_that_of_the_cell(no_shearing, dim):
    """κ = K/(P d^(dim−2)) for linear contacts (docs/reference.md §13.2), at the pressure the cell was sheared at:
    the one given, or the default one."""
    sc = scene(dim)
    k, d = sc.particle_law.stiffness, sc.diameter
    p = pressure(sc, 500.0)
    given = C.calibrate(sc, replace(protocols.quick_protocol(dim), pressure=p, wall=False)).to_dict()
    assert given["pressure"] == pytest.approx(p / 1e3)  # kPa
    assert given["stiffness_number"] == pytest.approx(k / (p * d ** (dim - 2)), rel=1e-12)
    default = C.calibrate(sc, replace(protocols.quick_protocol(dim), wall=False)).to_dict()
    p = default["pressure"] * 1e3
    assert p == pytest.approx(C.default_pressure(sc)[0])
    assert default["stiffness_number"] == pytest.approx(k / (p * d ** (dim - 2)), rel=1e-12)
