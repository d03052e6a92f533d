"""`hopper design` (hopper/design.py, hopper/regime.py, hopper/cli/design.py): the models it picks, the numbers it
gives against the API they come from, the regime checks switching on scenes built to cross them."""
import copy
import math
import json
import pathlib
import re
import tomllib

import pytest
from click.testing import CliRunner

from hopper.cli import main
from hopper.design import run_design, summary_lines
from hopper.scene import default_scene, scene_from_dict

EXAMPLES = sorted((pathlib.Path(__file__).parent.parent / "examples").glob("design-*.toml"))


@pytest.mark.parametrize("path", EXAMPLES, ids=[p.name for p in EXAMPLES])
def test_every_example_scene_runs(path):
    r = CliRunner().invoke(main, ["design", str(path), "--json"])
    assert r.exit_code == 0, r.output
    d = json.loads(r.stdout)
    assert d["steps"] and d["total_time"] > 0


def test_the_json_holds_every_number_of_the_text():
    """Every number printed in the summary (but the times, which differ between runs) is in the JSON."""
    r_text = CliRunner().invoke(main, ["design"])
    r_json = CliRunner().invoke(main, ["design", "--json"])
    doc = r_json.stdout
    values = []

    def walk(x):
        if isinstance(x, dict):
            for v in x.values():
                walk(v)
        elif isinstance(x, list):
            for v in x:
                walk(v)
        elif isinstance(x, (int, float)) and not isinstance(x, bool):
            values.append(float(x))

    walk(json.loads(doc))
    text = re.sub(r"time per step.*", "", r_text.stdout).replace("EN 1991-4", "")  # a standard's name, no number
    for token, percent in re.findall(r"(?<![\w.])([-+]?\d+(?:\.\d+)?(?:e[-+]?\d+)?)( ?%)?", text):
        x = float(token) / (100.0 if percent else 1.0)  # a percentage in the text is a fraction in the JSON
        if x in (0.0, 1.0, 2.0) or token in ("13", "0.59", "0.5", "0.7"):  # words and the checks' stated bounds
            continue
        step = 0.5 * 10 ** (_exponent(token)) / (100.0 if percent else 1.0)
        assert any(abs(v - x) <= step * max(1.0, abs(v) / abs(x)) for v in values), token


def _exponent(token: str) -> int:
    """The place of the last digit printed: 0.506 → -3, 6.3e+04 → 3."""
    mantissa, _, exp = token.lower().partition("e")
    decimals = len(mantissa.split(".")[1]) if "." in mantissa else 0
    return (int(exp) if exp else 0) - decimals


def test_the_cheapest_model_answers_the_flow_pattern():
    """φ ≥ 30° and clearly inside mass flow: Arnold–McLean decides, and the radial-field limit agrees with it."""
    from hopper.stress.limits import critical_half_angle

    scene = scene_from_dict({"material": {"phi": 40.0, "phi_w": 20.0, "bulk_density": 1500.0},
                             "hopper": {"geometry": "cone", "half_angle": 15.0, "outlet": 0.1}})
    r = run_design(scene).steps["flow_pattern"]
    assert "Arnold–McLean" in r.model and r.flow_pattern == "mass"
    assert r.mass_flow_limit <= critical_half_angle(40.0, 20.0) <= r.mass_flow_limit + 0.35
    near = scene_from_dict({"material": {"phi": 40.0, "phi_w": 20.0, "bulk_density": 1500.0},
                            "hopper": {"geometry": "cone", "half_angle": 27.1, "outlet": 0.1}})
    r = run_design(near).steps["flow_pattern"]
    assert "radial stress field" in r.model and r.flow_pattern == "mass"
    assert r.margin == pytest.approx(critical_half_angle(40.0, 20.0) - 27.1, abs=1e-9)


def test_funnel_flow_takes_only_the_models_that_hold_there():
    scene = scene_from_dict({"material": {"phi": 40.0, "phi_w": 20.0, "bulk_density": 1500.0,
                                          "particle_diameter": 0.002},
                             "hopper": {"geometry": "cone", "half_angle": 35.0, "outlet": 0.1}})
    d = run_design(scene)
    assert d.steps["flow_pattern"].flow_pattern == "funnel"
    assert [r.model for r in d.steps["discharge"].results] == ["beverloo"]


BEADS = {"material": {"phi": 30.0, "phi_w": 12.0, "bulk_density": 1500.0, "particle_density": 2500.0,
                      "particle_diameter": 0.002},
         "hopper": {"geometry": "cone", "half_angle": 15.0, "outlet": 0.1}}


def _verdicts(data: dict) -> dict:
    return {c.name: c.verdict for c in run_design(scene_from_dict(data)).steps["regime"].checks}


def test_regime_checks_switch_for_a_fine_powder_in_air():
    coarse = _verdicts(BEADS)
    fine = copy.deepcopy(BEADS)
    fine["material"]["particle_diameter"] = 3e-5
    fine = _verdicts(fine)
    assert coarse["bagnold_number"] == "ok" and fine["bagnold_number"] == "fails"


def test_the_later_steps_qualify_the_discharge_rate():
    """Found in review: the cohesive powder's design sized its outlet against arching (minimum 0.152 m) yet gave a
    rate and a band for a 0.05 m outlet; a fine powder in air's viscous regime kept its band. The discharge step now
    carries what the outlet and regime steps say; coarse beads in a wide outlet carry nothing."""
    arching = tomllib.loads((pathlib.Path(__file__).parent.parent / "examples/design-cohesive-powder.toml").read_text())
    arching["hopper"]["outlet"] = 0.05
    design = run_design(scene_from_dict(arching))
    assert design.steps["outlet"].design.min_outlet > 0.05
    notes = design.steps["discharge"].to_dict()["qualifiers"]
    assert notes[0].startswith("the outlet step finds that the outlet 0.05 m arches") and "bagnold number" in notes[1]
    assert any(text == f"caveat: {notes[0]}" for _, text in summary_lines(design))
    fine = copy.deepcopy(BEADS)
    fine["material"]["particle_diameter"] = 3e-4  # the Bagnold number between the viscous and the inertial regime
    assert _verdicts(fine)["bagnold_number"] == "caution"
    assert "upper bound" in run_design(scene_from_dict(fine)).steps["discharge"].qualifiers[0]
    assert run_design(scene_from_dict(BEADS)).steps["discharge"].qualifiers == ()
    floating = copy.deepcopy(arching)
    floating["material"].update(particle_density=1000.0, bulk_density=600.0)
    floating["fluid"] = {"density": 1000.0, "viscosity": 1e-3}  # as dense as water: no rate, nothing to qualify
    assert run_design(scene_from_dict(floating)).steps["discharge"].to_dict()["qualifiers"] == []


def test_an_answer_the_scene_has_no_data_for_says_what_it_needs():
    """Found in review: without a bin the wall loads vanished from the summary and the JSON without a word; now the
    answers not asked for want of data say what they need, in the text and in the JSON's `not_asked`."""
    data = {"material": {"phi": 30.0, "phi_w": 15.0, "bulk_density": 1500.0},
            "hopper": {"geometry": "cone", "half_angle": 20.0, "outlet": 0.1}}
    design = run_design(scene_from_dict(data))
    assert "wall_loads" not in design.steps and set(design.to_dict()["not_asked"]) == {"wall_loads", "outlet"}
    assert ("wall loads", "not asked: needs hopper.bin_width and hopper.bin_height") in summary_lines(design)
    assert set(run_design(default_scene()).not_asked) == {"outlet"}  # the beads have a bin, no flow function


def test_the_discharge_step_says_which_flow_pattern_its_models_took():
    """A 60° wedge of the discs' material (φ = 17.1°, below Jenike's plane-flow charts: undetermined in theory),
    where the DEM sweep found funnel flow: Beverloo alone answers, and the step's flow pattern says so."""
    data = {"material": {"phi": 17.14, "phi_w": 15.11, "bulk_density": 1520.0, "particle_diameter": 0.0023},
            "hopper": {"geometry": "wedge", "half_angle": 60.0, "outlet": 0.0184}}
    design = run_design(scene_from_dict(data))
    assert design.steps["flow_pattern"].flow_pattern == "undetermined"
    step = design.steps["discharge"].to_dict()
    assert [r["model"] for r in step["results"]] == ["beverloo"] and step["flow_pattern"] == "funnel"
    assert step["flow_pattern_source"].startswith("the DEM evidence: the DEM sweeps found funnel flow")


CONTACT = {"stiffness": 1e6, "friction": 0.5}


def test_regime_checks_switch_for_a_stiff_and_a_soft_contact():
    stiff, soft = copy.deepcopy(BEADS), copy.deepcopy(BEADS)
    stiff["contact"] = CONTACT
    soft["contact"] = {**CONTACT, "stiffness": 1e-4}
    assert _verdicts(stiff)["campbell_stiffness"] == "ok" and _verdicts(soft)["campbell_stiffness"] == "fails"
    assert _verdicts(BEADS)["campbell_stiffness"] == "not evaluated"


def test_the_regime_numbers_follow_their_definitions(nulls_without_reason):
    """k, α and Ba from their definitions; the Stokes number of §13.6.2 is Ba/9 (V = D γ̇), so it is reported
    inside the Bagnold check, not as a check of its own; a null value says why."""
    d = run_design(scene_from_dict({**BEADS, "contact": {**CONTACT, "stiffness": 2e4}})).steps["regime"].to_dict()
    rate = d["shear_rate"]
    checks = {c["name"]: c for c in d["checks"]}
    assert set(checks) == {"campbell_stiffness", "solids_fraction", "bagnold_number"}
    assert rate == pytest.approx(2 * d["outlet_velocity"] / 0.1)
    assert checks["campbell_stiffness"]["value"] == pytest.approx(2e4 / (2500 * 0.002**3 * rate**2))
    assert checks["campbell_stiffness"]["contact_stiffness"] == 2e4
    ba = checks["bagnold_number"]["value"]
    assert ba == pytest.approx(2500 * 0.002**2 * rate / 1.7894e-5)
    m_p, v = 2500 * math.pi * 0.002**3 / 6, 0.002 * rate  # St = 2 m_p V/(3π μ D²), V = D γ̇ (Brennen §13.6.2)
    assert checks["bagnold_number"]["stokes_number"] == pytest.approx(ba / 9)
    assert checks["bagnold_number"]["stokes_number"] == pytest.approx(2 * m_p * v / (3 * math.pi * 1.7894e-5
                                                                                     * 0.002**2))
    assert "eq. 13.21" in checks["bagnold_number"]["equation"]
    assert checks["solids_fraction"]["value"] == pytest.approx(0.6)
    regime = run_design(scene_from_dict(BEADS)).steps["regime"].to_dict()
    assert nulls_without_reason(regime) == [] and nulls_without_reason(d) == []
    bare = regime["checks"][0]
    assert bare["value"] is None and "[contact]" in bare["value_reason"]
    assert bare["contact_stiffness"] is None and bare["contact_stiffness_reason"]


@pytest.mark.parametrize("stiffness, needle", [('"abc"', "contact.stiffness must be a number"),
                                               ("-5", "contact.stiffness"), ("true", "contact.stiffness"),
                                               ("1e6\nfrictio = 0.5", "unknown key contact.frictio")])
def test_the_contact_stiffness_is_validated_as_the_dem_validates_it(stiffness, needle):
    import tomllib

    from hopper.errors import InvalidInput

    text = ('[material]\nphi = 30.0\nphi_w = 12.0\nbulk_density = 1500.0\n[hopper]\ngeometry = "cone"\n'
            f'half_angle = 15.0\noutlet = 0.1\n[contact]\nfriction = 0.5\nstiffness = {stiffness}\n')
    with pytest.raises(InvalidInput, match=re.escape(needle)):
        scene_from_dict(tomllib.loads(text))


def test_a_dem_table_that_is_not_a_table_is_refused():
    from hopper.errors import InvalidInput

    for table in ("contact", "run", "particles"):
        with pytest.raises(InvalidInput, match=re.escape(f"[{table}] must be a table")):
            scene_from_dict({**BEADS, table: 5})


def test_campbell_reads_a_plane_and_a_hertz_stiffness_in_newtons_per_metre():
    """A 2D (wedge) stiffness is per metre of depth: times one diameter, k = K/(ρ_s D² γ̇²). A Hertz stiffness
    (F = K √R* δ^3/2) is taken at the overlap of an impact at v = D γ̇: the secant K_eff = K √(R* δ) must give back
    ½ m* v² = ∫F dδ = (2/5) K √R* δ^5/2 (energy conservation, R* = D/4, m* = m_p/2)."""
    from hopper import regime
    from hopper.dem.contact import ContactLaw

    d, rho, v_out, outlet = 0.002, 2500.0, 1.0, 0.1
    rate = regime.shear_rate(v_out, outlet)
    plane = regime.campbell(rate, d, rho, ContactLaw(stiffness=1e6, friction=0.5), 2)
    assert plane.value == pytest.approx(1e6 / (rho * d**2 * rate**2))
    for dim in (2, 3):
        hertz = regime.campbell(rate, d, rho, ContactLaw(stiffness=1e9, friction=0.5, hertz=True), dim)
        k_eff = hertz.extra["contact_stiffness"] / (d if dim == 2 else 1.0)
        r_eff = d / 4
        delta = (k_eff / 1e9) ** 2 / r_eff
        m_p = rho * (math.pi * d**3 / 6 if dim == 3 else math.pi * d**2 / 4)
        assert 0.4 * 1e9 * math.sqrt(r_eff) * delta**2.5 == pytest.approx(0.5 * (m_p / 2) * (d * rate) ** 2)
        assert "Hertz" in hertz.extra["method"]
        assert hertz.value == pytest.approx(hertz.extra["contact_stiffness"] / (rho * d**3 * rate**2))


def test_only_what_the_scene_asks_is_computed():
    data = copy.deepcopy(BEADS)
    data["analysis"] = {"discharge": False, "regime": False}
    d = run_design(scene_from_dict(data))
    assert set(d.steps) == {"flow_pattern"}
    assert set(run_design(default_scene()).steps) == {"flow_pattern", "discharge", "wall_loads", "regime"}
    # a bin without its height: no wall loads (nothing is put in its place), and a funnel-flow outlet design,
    # which needs the consolidation at the bottom of the bin, is not answered and says why
    data = copy.deepcopy(BEADS)
    data["hopper"].update(bin_width=0.5, half_angle=50.0)
    data["material"]["flowability"] = 3.0
    d = run_design(scene_from_dict(data))
    assert "wall_loads" not in d.steps and "wall_loads" not in d.skipped
    assert d.steps["flow_pattern"].flow_pattern == "funnel" and d.steps["outlet"].status == "skipped"
    assert "needs hopper.bin_width and hopper.bin_height" in d.skipped["outlet"]


def _pattern(phi, phi_w, half_angle):
    return run_design(scene_from_dict({"material": {"phi": phi, "phi_w": phi_w, "bulk_density": 1500.0},
                                       "hopper": {"geometry": "cone", "half_angle": half_angle,
                                                  "outlet": 0.1}})).steps["flow_pattern"]


def test_a_field_whose_velocity_vanishes_inside_the_hopper_is_funnel_flow():
    """φ = 25°, φ_w = 15°: the field exists up to 46.47°, but from 44.03° (`hopper critical-angle`'s velocity limit)
    its velocity profile vanishes inside the hopper, where mcjs does not apply: the wall material is stagnant, so a
    45° hopper is funnel flow (with the existence limit and why), a 20° one mass flow. Below φ = 25° the limit's
    error is the spread of the criteria."""
    from hopper.flow.discharge import discharge
    from hopper.stress.radial import solve_radial_field

    wide, narrow = _pattern(25.0, 15.0, 45.0), _pattern(25.0, 15.0, 20.0)
    assert wide.flow_pattern == "funnel" and narrow.flow_pattern == "mass"
    zero = solve_radial_field(25.0, 15.0, 45.0, "cone").velocity_zero_angle
    assert zero is not None and f"vanishes at θ = {zero:.2f}°" in wide.reason
    assert not discharge("mcjs", phi=25.0, phi_w=15.0, half_angle=45.0, outlet=0.1).applies
    assert narrow.reason is None and narrow.margin_error is not None
    low = _pattern(24.0, 12.0, 30.0)  # the error is the criteria's spread, not a tolerance (docs/reference.md §3.6)
    lo, hi = low.criteria.spread
    assert low.margin_error == pytest.approx(hi - lo) and "indicative only" in low.reason


def test_where_fields_come_and_go_the_velocity_criterion_is_where_the_design_finds_the_wall_stagnant():
    """φ = 24.5°, φ_w = 14.7°: no field 0.01° below the existence limit 54.67°, where the velocity search starts (it
    raised SolverFailure there). The velocity criterion the flow pattern reports lies inside the spread, and it is
    where the design's own field (its velocity profile, solved at the half-angle) starts to vanish inside the
    hopper: funnel flow 0.05° above it, mass flow 0.05° below."""
    r = _pattern(24.5, 14.7, 40.0)
    row = next(c for c in r.criteria.criteria if c.name == "velocity")
    v = row.value
    assert v is not None and row.reason is None
    assert r.criteria.spread[0] <= v <= r.mass_flow_limit
    above, below = _pattern(24.5, 14.7, v + 0.05), _pattern(24.5, 14.7, v - 0.05)
    assert above.flow_pattern == "funnel" and "vanishes" in above.reason
    assert below.flow_pattern == "mass" and "vanishes" not in (below.reason or "")


@pytest.mark.parametrize("phi", [21.0, 22.0])
@pytest.mark.parametrize("half_angle", [80.0, 85.0, 89.9])
def test_a_steep_cone_whose_field_exists_to_the_flat_bottom_agrees_with_mcjs(phi, half_angle):
    """The field exists up to 89.9° for φ = 21–22°, φ_w = 10° (no existence limit), but mcjs finds the velocity
    vanishing inside these hoppers: funnel flow, as at 90° (a flat bottom), never mass flow."""
    from hopper.flow.discharge import discharge

    r = _pattern(phi, 10.0, half_angle)
    assert not discharge("mcjs", phi=phi, phi_w=10.0, half_angle=half_angle, outlet=0.1).applies
    assert r.flow_pattern == "funnel" and r.mass_flow_limit is None and "vanishes" in r.reason


@pytest.mark.parametrize("phi, phi_w", [(40.0, 39.0), (60.0, 55.0)])
def test_a_negative_arnold_mclean_value_is_not_reported_as_a_limit(phi, phi_w):
    """θ_AM < 0 where the radial field exists at no half-angle: funnel flow without a mass-flow limit, saying why."""
    from hopper.stress.limits import arnold_mclean_half_angle

    assert arnold_mclean_half_angle(phi, phi_w) < 0.0
    r = _pattern(phi, phi_w, 10.0)
    assert r.flow_pattern == "funnel" and r.mass_flow_limit is None and r.margin is None
    assert "at any half-angle" in r.reason and "no mass-flow limit" in r.reason


def test_a_solver_failure_leaves_the_flow_pattern_undetermined(monkeypatch):
    """A SolverFailure of the limit search is no evidence of mass flow: undetermined, with its reason."""
    from hopper.errors import SolverFailure
    from hopper.stress import limits

    def fails(*args, **kwargs):
        raise SolverFailure("the bisection did not converge (test)")

    monkeypatch.setattr(limits, "existence_limit", fails)
    r = _pattern(25.0, 15.0, 20.0)
    assert r.flow_pattern == "undetermined" and "did not converge (test)" in r.reason
    assert (r.status, r.outcome.reason) == ("failed", r.reason)


DEM_SCENE = """
[material]
name = "discs, DEM check"
phi = 25.0
phi_w = 15.0
bulk_density = 1500.0
particle_diameter = 0.004
particle_density = 2500.0

[hopper]
geometry = "wedge"
half_angle = 20.0
outlet = 0.032
bin_width = 0.12
bin_height = 0.06

[analysis]
dem = true

[particles]
count = 300
dispersity = 0.2

[contact]
stiffness = 1.0e6
restitution = 0.5
friction = 0.5

[run]
discharge_time = 2.0
"""


def test_the_dem_runs_only_when_asked_and_on_the_scene_it_was_given(tmp_path):
    from hopper.dem.scene import scene_from_dict as dem_scene
    from hopper.scene import dem_scene_dict, load

    path = tmp_path / "dem.toml"
    path.write_text(DEM_SCENE)
    scene = load(str(path))
    dem = dem_scene(dem_scene_dict(scene))
    assert (dem.dim, dem.count, dem.diameter, dem.half_angle_deg, dem.outlet) == (2, 300, 0.004, 20.0, 0.032)
    assert dem.height == pytest.approx((0.12 - 0.032) / 2 / math.tan(math.radians(20.0)))
    r = CliRunner().invoke(main, ["design", str(path), "--json"])
    assert r.exit_code == 0, r.output
    d = json.loads(r.stdout)["dem"]
    assert d["particles"] == 300 and (d["mass_flow_rate"] is None) == (d["status"] != "measured")
    assert "dem" not in json.loads(CliRunner().invoke(main, ["design", "--json"]).stdout)


def test_wall_loads_take_phi_w_from_a_table_at_the_stress_they_act_at():
    """A table [[0.01, 5], [1, 20]] (kPa, deg): the loads act at kPa, where the table holds 20°, so the peak is the
    φ_w = 20° one (4.12 kPa), not the 5° one of its lowest point (13.43 kPa); the φ_w used is echoed."""
    from hopper.stress.walls import wall_loads

    data = {"material": {"phi": 25.0, "wall_friction": [[0.01, 5.0], [1.0, 20.0]], "bulk_density": 1520.0},
            "hopper": {"geometry": "cone", "half_angle": 20.0, "outlet": 0.05, "bin_width": 0.3, "bin_height": 0.6}}
    r = run_design(scene_from_dict(data)).steps["wall_loads"].to_dict()
    direct = wall_loads(25.0, 20.0, 20.0, "cone", 0.05, 0.3, 0.6, 1520.0, rows=101)
    assert r["phi_w"] == pytest.approx(20.0, abs=1e-5) and r["phi_w_stress"] > 1.0
    assert r["peak_wall_normal_stress"] == pytest.approx(float(max(direct.slice_wall_normal_kpa.max(),
                                                                   direct.wall_normal_kpa.max())), rel=1e-6)
    assert "material.wall_friction" in r["phi_w_source"]
    given = run_design(scene_from_dict({**data, "material": {"phi": 25.0, "phi_w": 20.0, "bulk_density": 1520.0}}))
    assert given.steps["wall_loads"].wall.source == "given (material.phi_w)"


def test_the_funnel_flow_peak_is_the_larger_of_the_hopper_filling_load_and_janssen():
    """In funnel flow the hopper's passive stresses do not develop, but its wall carries the filling load (EN 1991-4's
    F_f on the slice, hopper.stress.walls.filling_loads_checked): the peak is the larger of that and Janssen's bin
    pressure, with its height above the apex. Here (φ = 40°, φ_w = 20°, a 30.5° cone under a 1.2 m bin) F_f ≈ 0.89
    far exceeds Janssen's K = 0.36, so the hopper governs, below the transition at (D/2)/tan θ = 1.02 m."""
    from hopper.stress.walls import filling_loads_checked

    data = {"material": {"phi": 40.0, "phi_w": 20.0, "bulk_density": 1500.0},
            "hopper": {"geometry": "cone", "half_angle": 30.5, "outlet": 0.1, "bin_width": 1.2, "bin_height": 1.0}}
    d = run_design(scene_from_dict(data))
    assert d.steps["flow_pattern"].flow_pattern == "funnel"
    peak = d.steps["wall_loads"].peak
    f = filling_loads_checked(40.0, 20.0, 30.5, "cone", 0.1, 1.2, 1.0, 1500.0, rows=101)
    hopper, bin_ = f.hopper_wall_normal_pa / 1e3, f.bin_wall_normal_pa / 1e3
    assert hopper.max() > bin_.max()
    assert (peak.stress, peak.region, peak.model) == (pytest.approx(hopper.max()), "hopper", "filling (EN 1991-4)")
    assert f.heights_m[0] <= peak.height < 0.6 / math.tan(math.radians(30.5))
    assert peak.datum == "the hopper's virtual apex"


@pytest.mark.parametrize("change, says", [
    ({"hopper": {"outlet": 0.0024}}, "cannot pass"),  # 1.2 d
    ({"fluid": {"density": 2500.0, "viscosity": 1e-3}}, "not denser than the fluid"),  # as dense as the particles
])
def test_no_discharge_rate_and_no_trusted_regime_where_nothing_can_discharge(change, says):
    """An outlet the particles cannot pass, or particles no denser than the fluid: no model gives a rate (the reason
    said once), so the regime has no outlet velocity to check and is not called trusted."""
    data = copy.deepcopy(BEADS)
    for table, values in change.items():
        data[table] = {**data.get(table, {}), **values}
    d = run_design(scene_from_dict(data))
    r = d.steps["discharge"]
    assert not any(x.applies for x in r.results) and says in r.reason
    assert (r.status, r.outcome.reason) == ("not_applicable", r.reason)
    regime = d.steps["regime"]
    assert regime.shear_rate is None and "trusted" not in regime.to_dict() and regime.status == "not_applicable"


def test_the_steps_echo_the_flow_pattern_they_assume_also_when_it_is_not_asked():
    """A funnel-flow cone with analysis.flow_pattern = false: the discharge and the wall loads still take funnel
    flow's models (Beverloo alone, the filling load), derived by the flow-pattern model and echoed with where it came
    from, never an assumed mass flow."""
    data = {"material": {"phi": 40.0, "phi_w": 20.0, "bulk_density": 1500.0, "particle_diameter": 0.002},
            "hopper": {"geometry": "cone", "half_angle": 35.0, "outlet": 0.1, "bin_width": 1.0, "bin_height": 1.0},
            "analysis": {"flow_pattern": False}}
    d = run_design(scene_from_dict(data))
    assert "flow_pattern" not in d.steps
    for name in ("discharge", "wall_loads"):
        assumed = d.steps[name].assumed
        assert assumed.flow_pattern == "funnel" and "analysis.flow_pattern = false" in assumed.source
    assert [x.model for x in d.steps["discharge"].results] == ["beverloo"]
    assert d.steps["wall_loads"].model.startswith("EN 1991-4 filling load")


def test_the_summary_says_funnel_flow_inside_the_existence_limit_is_despite_it():
    """A 45° cone of φ = 25°, φ_w = 15° is funnel flow 1.47° inside Jenike's existence limit (the velocity vanishes
    inside): the summary says "although", never a bare "funnel flow: … inside the mass-flow limit"."""
    d = run_design(scene_from_dict({"material": {"phi": 25.0, "phi_w": 15.0, "bulk_density": 1500.0},
                                    "hopper": {"geometry": "cone", "half_angle": 45.0, "outlet": 0.1}}))
    text = dict(summary_lines(d))["flow pattern"]
    assert text.startswith("funnel flow: although 1.47° inside the mass-flow limit 46.47°")


def _verdict_of(geometry: str, phi: float, phi_w: float, half_angle: float) -> dict:
    s = copy.deepcopy(default_scene().data)
    s["material"].update(phi=phi, phi_w=phi_w)
    s["hopper"].update(geometry=geometry, half_angle=half_angle)
    return run_design(scene_from_dict(s)).steps["flow_pattern"]


def test_a_wedge_gets_a_verdict_with_its_margin_from_jenikes_plane_flow_chart():
    """φ = 40°, φ_w = 20°: Jenike's plane-flow line (Schulze Fig. 10.41, pixel-read) at 34.92° ± 0.33°
    (docs/reference.md §3.5), about 8° above the cone's limit: a 30° wedge is mass flow by about 4.9°, a 40° one
    funnel flow, and a half-angle within the reading error of the line is uncertain."""
    from hopper.stress.jenike_chart import chart_limit

    line = chart_limit(40.0, 20.0, "wedge")
    r = _verdict_of("wedge", 40.0, 20.0, 30.0)
    assert (r.flow_pattern, r.uncertain) == ("mass", False)
    assert r.margin == pytest.approx(line.critical_half_angle - 30.0) and r.margin_error == line.error
    assert "Fig. 10.41" in r.reason
    assert _verdict_of("wedge", 40.0, 20.0, 40.0).flow_pattern == "funnel"
    assert _verdict_of("wedge", 40.0, 20.0, line.critical_half_angle - 0.1).uncertain


def test_a_wedge_outside_the_charts_is_undetermined_and_says_why():
    r = _verdict_of("wedge", 22.0, 10.0, 20.0)
    assert r.flow_pattern == "undetermined" and r.mass_flow_limit is None
    assert "chart" in r.reason and "25" in r.reason and r.status == "not_applicable"


def test_below_phi_28_the_spread_of_the_criteria_is_the_margins_error_and_inside_it_the_pattern_is_uncertain():
    """φ = 25°, φ_w = 15° (the default glass beads): the criteria span Arnold–McLean 40.2° to the existence limit
    46.5° (docs/reference.md §3.6). A 20° cone is mass flow with that spread, not a solver tolerance, as its error;
    a 42° cone lies inside the spread, so its pattern is uncertain and the summary says so."""
    from hopper.stress.criteria import mass_flow_criteria

    lo, hi = mass_flow_criteria(25.0, 15.0).spread
    r = _verdict_of("cone", 25.0, 15.0, 20.0)
    assert (r.flow_pattern, r.uncertain) == ("mass", False)
    assert r.margin_error == pytest.approx(hi - lo) and r.margin_error > 5.0
    assert r.to_dict()["limit_spread"] == [lo, hi] and len(r.criteria.criteria) == 5
    assert r.margin_to_lowest == pytest.approx(lo - 20.0)  # below the lowest criterion every criterion gives mass flow
    assert r.to_dict()["margin_to_lowest_criterion"] == r.margin_to_lowest
    r = _verdict_of("cone", 25.0, 15.0, 42.0)
    assert r.uncertain and r.reason.startswith("uncertain") and r.margin_to_lowest < 0


def test_the_discharge_step_leads_with_the_recommended_rate_whose_velocity_the_regime_takes():
    """The built-in glass beads: the recommended model's rate and band (inside the DEM evidence: D/d = 21.7 at 20°, which
    the 20° cone's sweep over D/d = 6–24 covers), and the regime checks at that model's outlet velocity, not the first
    model's."""
    d = run_design(default_scene())
    r = d.steps["discharge"]
    rec = r.recommendation
    chosen = next(x for x in r.results if x.model == rec.model)
    assert rec.mass_flow_rate == chosen.mass_flow_rate_kg_s and rec.covered
    lo, hi = rec.band
    assert lo == pytest.approx(rec.mass_flow_rate / (1 + rec.relative_error))
    assert hi == pytest.approx(rec.mass_flow_rate / (1 - rec.relative_error))
    assert r.outcome.error == rec.relative_error
    area = math.pi * d.scene.hopper.outlet ** 2 / 4
    assert d.steps["regime"].outlet_velocity == pytest.approx(chosen.volumetric_flow_rate_m3_s / area)
    assert summary_lines(d)[1][1].startswith(f"recommended {rec.model}")


def test_the_scenes_annulus_k_reaches_every_discharge_model():
    """material.annulus_k = 1.0: every model's rate is its rate at D − 1.0 d, and the recommendation is outside the
    evidence, which was measured with k = 1.5."""
    data = copy.deepcopy(default_scene().data)
    data["material"]["annulus_k"] = 1.0
    r = run_design(scene_from_dict(data)).steps["discharge"].to_dict()
    assert all(x["annulus_k"] == 1.0 for x in r["results"])
    assert "k = 1 (evidence k = 1.5)" in r["recommended"]["outside"]
    default = {x.model: x.mass_flow_rate_kg_s for x in run_design(default_scene()).steps["discharge"].results}
    d, outlet = data["material"]["particle_diameter"], data["hopper"]["outlet"]
    ratio = ((outlet - d) / (outlet - 1.5 * d)) ** 2.5
    for x in r["results"]:
        assert x["mass_flow_rate"] == pytest.approx(default[x["model"]] * ratio, rel=1e-9), x["model"]


def _count_friction_checks(monkeypatch) -> list:
    """Every call of hopper.validation.friction_pair from here on, under each name the solvers on the discharge
    and wall-load paths bind it by (they import it by name)."""
    from hopper import validation
    from hopper.outlet import design as outlet_module
    from hopper.stress import shooting, slice as slice_method, walls

    calls, check = [], validation.friction_pair

    def counted(phi, phi_w):
        calls.append((phi, phi_w))
        return check(phi, phi_w)

    for module in (validation, shooting, slice_method, walls, outlet_module):
        monkeypatch.setattr(module, "friction_pair", counted)
    return calls


MEASURED = {"material": {"phi": 40.0, "wall_friction": [[0.5, 22.0], [8.0, 18.0]], "bulk_density": 1200.0,
                         "flow_function": [[0.5, 0.4], [2.0, 1.0], [8.0, 2.6]]},
            "hopper": {"geometry": "cone", "half_angle": 15.0, "outlet": 0.3, "bin_width": 1.2, "bin_height": 2.0}}
"""A material measured in a shear tester, made up for the tests (not a published one): a wall-friction table and a
flow function."""


def test_the_discharge_wall_load_and_outlet_steps_check_no_friction_angle_again(monkeypatch):
    """The scene's φ and φ_w were checked when it was read (hopper.scene, in the API's ranges): the discharge step
    (every model and the radial field behind mcjs, solved here afresh), the wall loads (a table's φ_w searched at the
    stress it acts at), the outlet design (a flow factor per φ_w) and the stagnant-wall check take them as they are.
    Before, one design of the built-in scene called friction_pair 12 times on these paths (35 in all; the rest are
    inside hopper.stress.limits and criteria), and the outlet and wall-load steps more with a table."""
    from hopper import design
    from hopper.flow.discharge import radial_field

    scene, measured = default_scene(), scene_from_dict(MEASURED)
    radial_field.cache_clear()  # the field behind mcjs and the stagnant-wall check is solved within the count
    calls = _count_friction_checks(monkeypatch)
    result = design.discharge(scene, "mass")
    assert [r.model for r in result.results if r.applies] and "mcjs" in result.model
    assert design.wall_loads(scene, "mass").peak.stress > 0
    assert design._stagnant_wall(scene.material.phi, scene.material.wall_angle, scene.hopper.half_angle) is None
    assert design.wall_loads(measured, "mass").wall.stress > 0
    assert design.outlet(measured, "mass").design.min_outlet > 0
    assert calls == []


@pytest.mark.parametrize("call", ["discharge", "wall_loads", "radial_field", "outlet_design"])
def test_the_public_functions_behind_the_steps_still_check_the_friction_angles(call, monkeypatch):
    """The API whose checks the design's steps skip is as strict as before: φ_w ≥ φ is a RougherWall, φ = 95° and
    a negative φ_w are refused, through friction_pair (the outlet design refuses those two before it, by φ's range and
    its WallFriction)."""
    from hopper.errors import InvalidInput, RougherWall
    from hopper.flow.discharge import discharge, radial_field
    from hopper.outlet.design import outlet_design
    from hopper.outlet.flowfunction import FlowFunction
    from hopper.stress.walls import wall_loads

    run = {"discharge": lambda p, w: discharge("johanson", phi=p, phi_w=w, half_angle=20.0, outlet=0.05),
           "wall_loads": lambda p, w: wall_loads(p, w, 20.0, "cone", 0.05, 0.3, 0.6, 1520.0),
           "radial_field": lambda p, w: radial_field(p, w, 20.0, "cone"),
           "outlet_design": lambda p, w: outlet_design(p, w, 20.0, "cone", FlowFunction(flowability=4.0))}[call]
    calls = _count_friction_checks(monkeypatch)
    with pytest.raises(RougherWall):
        run(30.0, 30.0)
    for phi, phi_w in ((95.0, 10.0), (30.0, -1.0)):
        with pytest.raises(InvalidInput):
            run(phi, phi_w)
    assert len(calls) == (1 if call == "outlet_design" else 3)


def test_the_outlet_and_wall_load_steps_build_no_flow_function_or_wall_friction(monkeypatch):
    """The scene's FlowFunction and WallFriction are built (and checked) once, when it is read; the steps use them."""
    from hopper.outlet import flowfunction

    scene = scene_from_dict(MEASURED)
    assert isinstance(scene.material.wall_friction, flowfunction.WallFriction)
    assert isinstance(scene.material.flow_function, flowfunction.FlowFunction)
    built = []
    for cls in (flowfunction.FlowFunction, flowfunction.WallFriction):
        monkeypatch.setattr(cls, "__post_init__", lambda self, cls=cls: built.append(cls.__name__))
    design = run_design(scene)
    assert {"outlet", "wall_loads"} <= set(design.steps) and built == []


def _fails(*args, **kwargs):
    from hopper.errors import SolverFailure

    raise SolverFailure("the shooting did not converge (test)")


def test_a_step_whose_solver_fails_says_so_and_the_design_goes_on(monkeypatch):
    """The wall loads' solver raises SolverFailure: the step is "failed" with the solver's message, the outlet and
    regime steps after it are still answered, and the JSON and the text say so (exit 0)."""
    from hopper.stress import walls

    monkeypatch.setattr(walls, "wall_loads_checked", _fails)
    d = run_design(scene_from_dict(MEASURED))
    step = d.steps["wall_loads"]
    assert (step.status, step.outcome.reason) == ("failed", "the shooting did not converge (test)")
    assert d.steps["outlet"].status == d.steps["regime"].status == "answered"
    assert d.skipped == {"wall_loads": "the shooting did not converge (test)"}
    data = d.to_dict()
    assert data["wall_loads"]["status"] == "failed" and "wall_loads" not in [s["name"] for s in data["steps"]]
    assert ("wall loads", "not answered: the shooting did not converge (test)") in summary_lines(d)


def test_a_flow_pattern_whose_solver_fails_is_undetermined_not_mass_flow(monkeypatch):
    """The criteria beside the radial-field limit raise SolverFailure (the built-in φ = 25° beads take that path):
    the flow pattern is not assumed to be mass flow; the wall loads take "undetermined" and say so. The discharge
    reads the mass flow the DEM found at the beads' material, 20° and D/d = 21.7 (the 20° cone's outlet sweep), and
    says that is where it came from."""
    from hopper.stress import criteria

    monkeypatch.setattr(criteria, "mass_flow_criteria", _fails)
    d = run_design(default_scene())
    assert d.steps["flow_pattern"].status == "failed"
    assert "undetermined" in d.steps["wall_loads"].assumed.source
    assert d.steps["wall_loads"].assumed.flow_pattern == "undetermined"
    discharge = d.to_dict()["discharge"]
    assert discharge["flow_pattern"] == "mass" and "(theory: undetermined)" in discharge["flow_pattern_source"]


def test_a_model_that_does_not_apply_is_not_applicable_beside_those_that_answer():
    """φ = 25°, φ_w = 15°, a 45° cone taken as mass flow (every model runs; D/d = 50 is beyond every sweep, so the DEM
    settles no pattern): mcjs does not apply (the field's velocity vanishes inside the hopper), the closed forms
    answer, so the step answers."""
    from hopper import design

    scene = scene_from_dict({"material": {"phi": 25.0, "phi_w": 15.0, "bulk_density": 1500.0,
                                          "particle_diameter": 0.002},
                             "hopper": {"geometry": "cone", "half_angle": 45.0, "outlet": 0.1}})
    step = design.discharge(scene, "mass")
    assert step.recommendation.dem_flow_pattern is None
    statuses = {r["model"]: r["status"] for r in step.to_dict()["results"]}
    assert statuses["mcjs"] == "not_applicable" and statuses["beverloo"] == "answered"
    assert step.status == "answered" and step.chosen.model != "mcjs"


@pytest.mark.parametrize("path", EXAMPLES, ids=[p.name for p in EXAMPLES])
def test_the_json_has_a_status_for_every_step(path):
    from hopper.results import STATUSES

    d = json.loads(CliRunner().invoke(main, ["design", str(path), "--json"]).stdout)
    names = [s["name"] for s in d["steps"]]
    assert names and all(d[n]["status"] in STATUSES and s["status"] == d[n]["status"]
                         for n, s in zip(names, d["steps"]))
    assert all(d[n]["status"] in ("skipped", "failed") for n in d["skipped"])


def test_bad_input_inside_a_step_is_an_error_not_a_skipped_step(monkeypatch):
    """InvalidInput from the discharge step is bad input (exit 2, one line), not a step the design leaves out; only
    the wall loads and the outlet skip with what the scene does not give them (a bin's size, a flow function)."""
    from hopper import design
    from hopper.errors import InvalidInput

    def bad(*args, **kwargs):
        raise InvalidInput("outlet = -1 m must be positive (test)")

    monkeypatch.setattr(design, "discharge", bad)
    r = CliRunner().invoke(main, ["design"])
    assert r.exit_code == 2 and "hopper: error: outlet = -1 m must be positive (test)" in r.output
