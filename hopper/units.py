"""One vocabulary for the numbers in hopper's JSON: a key means one quantity, with one unit, in every command.

Keys are snake_case names of the quantity without a unit suffix (`half_angle`, `outlet`, `mass_flow_rate`). Every
JSON document hopper prints carries, at its top level, `version` (the tool's version) and `units`: the unit of each
dimensional key that occurs anywhere in it. `UNITS` below is the registry; a test walks every command's JSON and
checks that each key is registered and that `units` agrees with it.

Units are written as in the help texts, without the brackets: deg, rad, m, s, kg, kg/m³, kg/s, m³/s, m/s, Pa, kPa,
N/m, 1/s. Plane flow (wedges, 2D discs) is per metre of depth: a rate in kg/s becomes kg/(s·m) there, which is why
some keys allow more than one unit (a tuple: the default first; a result states the one it uses in `units`).
Keys that are dimensionless (stress coefficients over ρ_b g r, ratios, counts)
are registered as DIMENSIONLESS and left out of the `units` map; keys that hold text are registered as TEXT.
"""
from __future__ import annotations

from collections.abc import Iterable, Mapping
from typing import Any

DIMENSIONLESS = "1"
TEXT = "text"
AS_GIVEN = "as given"
"""A key whose value is an input document in its own units (a DEM scene's tables, SI or reduced as its file says;
hopper/dem/scene.py): its keys are the scene file's, not this vocabulary's, and are not walked."""

#: plane flow (wedge, 2D DEM): the unit of an extensive quantity per metre of depth
PER_DEPTH = {"kg/s": "kg/(s·m)", "m³/s": "m²/s", "kg": "kg/m", "N": "N/m", "N/m": "N/m²"}

UNITS: dict[str, str | tuple[str, ...]] = {
    # ------------------------------------------------------------------ the result itself
    "version": TEXT, "units": TEXT, "model": TEXT, "method": TEXT, "message": TEXT, "reason": TEXT,
    "status": TEXT, "source": TEXT, "sources": TEXT, "geometry": TEXT, "output": TEXT, "format": TEXT,
    "seconds": "s", "applies": TEXT, "unverified": TEXT, "equation": TEXT, "caveats": TEXT, "name": TEXT,
    # ------------------------------------------------------------------ material and hopper
    "phi": "deg", "phi_w": "deg", "half_angle": "deg", "density": "kg/m³", "particle_diameter": "m",
    "outlet": "m", "gravity": "m/s²",
    # ------------------------------------------------------------------ radial stress field (hopper stress)
    "s_axis": DIMENSIONLESS, "s_wall": DIMENSIONLESS, "wall_normal": DIMENSIONLESS, "wall_shear": DIMENSIONLESS,
    "axis_slope": DIMENSIONLESS, "beta_w": "deg", "psi_max": "deg", "velocity_zero_angle": "deg", "velocity_zero_angle_reason": TEXT,
    "solver": TEXT, "rtol": DIMENSIONLESS, "shots": DIMENSIONLESS, "rhs_evaluations": DIMENSIONLESS,
    "wall_residual": "rad", "wall_friction_residual": DIMENSIONLESS, "second_solution": TEXT,
    "profile": TEXT, "theta": "deg", "s": DIMENSIONLESS, "psi": "deg", "sigma_rr": DIMENSIONLESS,
    "sigma_tt": DIMENSIONLESS, "sigma_rt": DIMENSIONLESS, "sigma_pp": DIMENSIONLESS, "velocity_ratio": DIMENSIONLESS,
    "mass_flow_limit": "deg", "margin": "deg", "flow_pattern_uncertain": TEXT, "criteria": TEXT, "criterion": TEXT,
    "limit_spread": "deg", "limit_spread_reason": TEXT, "at_least": "deg",
    # ------------------------------------------------------------------ mass-flow limit (hopper critical-angle)
    "critical_half_angle": "deg", "existence_limit": "deg", "arnold_mclean": "deg", "velocity_limit": "deg",
    "velocity_limit_reason": TEXT, "arnold_mclean_reason": TEXT, "mass_flow_limit_reason": TEXT,
    # Jenike's charts as read (hopper.stress.jenike_chart.ChartLimit.to_dict; the cone's beside the radial field)
    "critical_half_angle_error": "deg", "reading_error": "deg", "interpolation_error": "deg", "chart": TEXT,
    "chart_reason": TEXT,
    # ------------------------------------------------------------------ wall loads (hopper walls)
    "bin_diameter": "m", "bin_width": "m", "bin_height": "m", "hopper_height": "m", "outlet_height": "m",
    "transition_height": "m", "heights": "m", "region": TEXT, "wall_normal_stress": "kPa", "wall_shear_stress": "kPa",
    "slice_wall_normal_stress": "kPa", "slice_wall_shear_stress": "kPa", "radial_slice_wall_normal_stress": "kPa",
    "radial_slice_wall_shear_stress": "kPa", "filling_wall_normal_stress": "kPa", "filling_wall_shear_stress": "kPa",
    "filling_wall_ratio": DIMENSIONLESS, "filling_slice_exponent": DIMENSIONLESS,
    "effective_wall_friction": DIMENSIONLESS, "switch_stress": "kPa", "switch_stress_radial": "kPa",
    "bin_wall_normal_at_transition": "kPa", "transition_vertical_stress": "kPa", "wall_ratio": DIMENSIONLESS,
    "slice_exponent": DIMENSIONLESS, "slice_wall_normal": DIMENSIONLESS, "slice_wall_normal_reason": TEXT,
    "radial_wall_ratio": DIMENSIONLESS,
    "radial_slice_exponent": DIMENSIONLESS, "distribution_factor": DIMENSIONLESS, "lateral_ratio": DIMENSIONLESS,
    "lateral_ratio_source": TEXT, "characteristic_depth": "m", "janssen_asymptote": "kPa",
    "janssen_asymptote_reason": TEXT, "methods": TEXT,
    "hopper_radial": TEXT, "hopper_slice": TEXT, "hopper_radial_slice": TEXT, "hopper_filling": TEXT,
    "bin_janssen": TEXT, "switch": TEXT, "steep_hopper": TEXT,
    # ------------------------------------------------------------------ discharge (hopper discharge)
    "dimensionless_discharge": DIMENSIONLESS, "mass_flow_rate": "kg/s", "volumetric_flow_rate": "m³/s",
    "results": TEXT, "half_angles": "deg", "models": TEXT, "time_per_evaluation": "s", "values": (DIMENSIONLESS, "deg"),
    "difference_from_mcjs": DIMENSIONLESS, "score": TEXT, "table_cells": DIMENSIONLESS,
    "table_cells_with_values": DIMENSIONLESS, "table_time": "s", "points_scored": DIMENSIONLESS,
    "points_not_applicable": DIMENSIONLESS, "rms_relative_error": DIMENSIONLESS, "max_relative_error": DIMENSIONLESS,
    "rms_relative_error_reason": TEXT, "max_relative_error_reason": TEXT,
    "scores": TEXT, "annulus_k": DIMENSIONLESS, "size_term": TEXT,
    # the recommended rate (hopper.flow.recommend) and its evidence rows (hopper/data/discharge_evidence.csv)
    "recommended": TEXT, "relative_error": DIMENSIONLESS, "mass_flow_rate_band": "kg/s", "covered": TEXT,
    "outside": TEXT, "evidence": TEXT, "half_angle_min": "deg", "half_angle_max": "deg",
    "outlet_over_diameter": DIMENSIONLESS, "flow_pattern_model": TEXT, "tolerances": TEXT,
    "model_errors_size_term": TEXT, "evidence_flow_pattern": TEXT, "dem_flow_pattern": TEXT, "reasons": TEXT,
    "mass_flow_limit_error": "deg",
    "qualifiers": TEXT, "not_asked": TEXT,
    # ------------------------------------------------------------------ kinematic model (hopper kinematic)
    "height": "m", "b_coefficient": "m", "flow_rate": ("m³/s", "1"), "outlet_condition": TEXT, "scheme": TEXT,
    "cells": DIMENSIONLESS, "steps": DIMENSIONLESS, "stagnant_fraction": DIMENSIONLESS, "virtual_origin": "m",
    "plug_velocity": ("m/s", "1/m²", "1/m"), "wall_contact_height": "m", "wall_contact_reason": TEXT, "diagnostics": TEXT,
    "flux_drift": DIMENSIONLESS, "min_velocity_ratio": DIMENSIONLESS, "symmetry_error": DIMENSIONLESS,
    "reference_error_top": DIMENSIONLESS, "reference_error_field": DIMENSIONLESS, "reference_terms": DIMENSIONLESS,
    "reference_heights": DIMENSIONLESS, "outlet_cells": DIMENSIONLESS, "solve_time": "s", "reference_time": "s",
    "x": "m", "z": "m", "velocity": ("m/s", "1/m²", "1/m"), "horizontal_velocity": ("m/s", "1/m²", "1/m"),
    "flux": ("m³/s", "1"), "centre_velocity": ("m/s", "1/m²", "1/m"), "wall_velocity": ("m/s", "1/m²", "1/m"),
    "stagnant_boundary": "m", "flowing_at_wall": TEXT, "streamline_fractions": DIMENSIONLESS, "streamlines": "m",
    "case": TEXT, "repeats": DIMENSIONLESS, "error_top": DIMENSIONLESS, "error_field": DIMENSIONLESS,
    "order": DIMENSIONLESS,
    # ------------------------------------------------------------------ design tables (hopper table)
    "title": TEXT, "row_label": TEXT, "column_label": TEXT, "value_label": TEXT, "rows": "deg", "columns": "deg",
    "parameters": TEXT, "quantity": TEXT,
    # ------------------------------------------------------------------ outlet design (hopper outlet)
    "flow_factor": DIMENSIONLESS, "flow_factor_reason": TEXT, "arching_function": DIMENSIONLESS,
    "outlet_stress": DIMENSIONLESS, "flowability": DIMENSIONLESS, "flow_function_points": "kPa",
    "flow_function_source": TEXT, "wall_friction_points": TEXT, "consolidation_stress": "kPa", "critical_stress": "kPa",
    "critical_consolidation_stress": "kPa", "min_outlet": "m", "min_outlet_reason": TEXT, "rathole_diameter": "m",
    "rathole_diameter_reason": TEXT, "rathole_lower_bound": "m", "rathole_upper_bound": "m", "rathole_diameter_at_least": "m",
    "rathole_consolidation_stress": "kPa", "rathole_function": DIMENSIONLESS, "rathole_flow_factor": DIMENSIONLESS,
    "time_after_field": "s", "chart_points_with_values": DIMENSIONLESS,
    # ------------------------------------------------------------------ design (hopper design)
    "scene": TEXT, "scene_file": TEXT, "material_name": TEXT, "material_source": TEXT, "bulk_density": "kg/m³",
    "particle_density": "kg/m³", "fluid_density": "kg/m³", "fluid_viscosity": "Pa s", "analysis": TEXT,
    "flow_pattern_result": TEXT, "discharge": TEXT, "wall_loads": TEXT, "outlet_design": TEXT,
    "funnel_flow": TEXT, "regime": TEXT, "dem": TEXT, "margin_error": "deg", "margin_to_lowest_criterion": "deg",
    "spread": DIMENSIONLESS,
    "peak_wall_normal_stress": "kPa", "peak_height": "m", "peak_region": TEXT, "peak_model": TEXT,
    "shear_rate": "1/s", "outlet_velocity": "m/s", "checks": TEXT, "value": DIMENSIONLESS, "bound": TEXT,
    "verdict": TEXT, "consequence": TEXT, "trusted": TEXT, "value_reason": TEXT, "shear_rate_reason": TEXT,
    "contact_stiffness": "N/m", "contact_stiffness_reason": TEXT, "stokes_number": DIMENSIONLESS,
    "stokes_number_reason": TEXT, "skipped": TEXT, "total_time": "s", "report": TEXT,
    "peak_height_datum": TEXT, "phi_w_source": TEXT, "phi_w_stress": "kPa", "rathole_phi_w": "deg",
    "flow_pattern_source": TEXT, "fluid_name": TEXT,
    # ------------------------------------------------------------------ benchmarks (hopper bench ...)
    "machine": TEXT, "date": TEXT, "cases": TEXT, "reference": TEXT, "reference_check": DIMENSIONLESS,
    "tolerance": DIMENSIONLESS, "max_error": DIMENSIONLESS, "median_error": DIMENSIONLESS,
    "median_time": "s", "max_time": "s", "cases_converged": DIMENSIONLESS, "limit_time": "s", "chart_time": "s",
    "chart_points": DIMENSIONLESS, "command": TEXT, "min_time": "s", "target_time": "s",
    # ------------------------------------------------------------------ charts
    "image_width": "px", "image_height": "px",
}


def allowed(key: str) -> tuple[str, ...]:
    """The units a registered key may carry: its default, the per-depth form of each, and any alternatives
    (KeyError for an unregistered key)."""
    unit = UNITS[key]
    units = unit if isinstance(unit, tuple) else (unit,)
    return tuple(dict.fromkeys([*units, *(PER_DEPTH[u] for u in units if u in PER_DEPTH)]))


def _keys(data: Any) -> Iterable[str]:
    if isinstance(data, Mapping):
        for key, value in data.items():
            if key == "units":
                continue
            yield key
            if UNITS.get(key) != AS_GIVEN:
                yield from _keys(value)
    elif isinstance(data, (list, tuple)):
        for value in data:
            yield from _keys(value)


def units_of(data: Mapping, plane: bool = False) -> dict[str, str]:
    """{key: unit} for every dimensional registered key in `data` (nested too); plane: per metre of depth."""
    out = {}
    for key in _keys(data):
        unit = UNITS.get(key)
        if isinstance(unit, tuple):
            unit = unit[0]
        if unit is None or unit in (DIMENSIONLESS, TEXT, AS_GIVEN):
            continue
        out[key] = PER_DEPTH.get(unit, unit) if plane else unit
    return dict(sorted(out.items()))


def annotate(data: Mapping, plane: bool = False, overrides: Mapping[str, str] | None = None) -> dict:
    """`data` with its `units` map (defaults from UNITS, per metre of depth if `plane`; `overrides` for keys whose
    unit depends on the result, e.g. velocities per unit flow rate) and the tool's `version`."""
    from hopper import __version__

    units = units_of(data, plane)
    units.update(overrides or {})
    return {**data, "units": dict(sorted(units.items())), "version": __version__}


# ---------------------------------------------------------------------- DEM (hopper.dem, hopper dem ..., bench dem)
UNITS.update({
    # hopper dem run (hopper.dem.simulate.DemResult.to_dict); 2D scenes are per metre of depth (plane=True)
    "mass_flow_rate": "kg/s", "mass_flow_rate_error": "kg/s", "window": "s", "run_end": TEXT,
    "flow_pattern": TEXT, "flow_pattern_metric": DIMENSIONLESS, "flow_pattern_metric_error": DIMENSIONLESS, "flow_pattern_reason": TEXT,
    "flow_pattern_metric_definition": TEXT, "mass_flow_threshold": DIMENSIONLESS, "slab_ratios": DIMENSIONLESS,
    "beverloo": TEXT, "k": DIMENSIONLESS, "rose_tanaka": TEXT,
    "coefficient": DIMENSIONLESS, "stagnant_angle": "deg", "dem_scene": AS_GIVEN,
    "bulk_solid_fraction": DIMENSIONLESS,
    "settle_kinetic_energy": DIMENSIONLESS, "settle_kinetic_energy_threshold": DIMENSIONLESS, "settled": TEXT,
    "particle_steps_per_second": "1/s", "settle_particle_steps_per_second": "1/s",
    "discharge_particle_steps_per_second": "1/s", "wall_time": "s", "steps": DIMENSIONLESS, "dt": "s",
    "collision_time": "s", "particles": DIMENSIONLESS, "discharged_mass": "kg", "discharged_fraction": DIMENSIONLESS,
    # hopper bench dem (hopper.bench.dem.run_bench): the deck's reduced units read as SI (unit_system)
    "deck": TEXT, "unit_system": TEXT, "settle_steps": DIMENSIONLESS, "discharge_steps": DIMENSIONLESS,
    "outlet_radius": "m", "repeats": DIMENSIONLESS, "hopper": TEXT, "lammps": TEXT, "runs": TEXT,
    "settle_cpu_particle_steps_per_second": "1/s", "discharge_cpu_particle_steps_per_second": "1/s",
    "reported_particle_steps_per_second": "1/s", "particle_discharge_rate": "1/s",
    "particle_discharge_rate_error": "1/s", "particles_left": DIMENSIONLESS, "settle_ratio": DIMENSIONLESS,
    "discharge_ratio": DIMENSIONLESS, "discharge_cpu_ratio": DIMENSIONLESS,
    # hopper dem run --engine: which engine ran the scene, on how many MPI ranks (the deck: "deck", above)
    "engine": TEXT, "ranks": DIMENSIONLESS,
    # hopper bench dem --seeds [--scene] (hopper.bench.dem.run_seeds, run_scene_seeds): rates per fill seed and their
    # agreement; the yardstick's rates are particles per unit time, a scene's mass flow rates
    "seeds": TEXT, "lammps_classic": TEXT, "hopper_mean": ("1/s", "kg/s"), "hopper_standard_error": ("1/s", "kg/s"),
    "lammps_mean": ("1/s", "kg/s"), "lammps_standard_error": ("1/s", "kg/s"), "lammps_classic_mean": "1/s",
    "lammps_classic_standard_error": "1/s", "combined_error": ("1/s", "kg/s"), "combined_errors_apart": DIMENSIONLESS,
    # hopper bench dem --memory (run_memory): peak resident memory of whole runs, bytes
    "peak_memory": "B", "bytes_per_particle": "B",
    # hopper bench dem --repose (run_repose): poured piles (hopper.dem.repose)
    "piles": TEXT, "angles_of_repose": "deg", "angle_of_repose": "deg", "angle_of_repose_error": "deg",
})

# ---------------------------------------------------------------------- DEM calibration (hopper dem calibrate)
UNITS.update({
    # hopper dem calibrate (hopper.dem.calibration_results.Calibration.to_dict; 2D per metre of depth, plane=True)
    "phi_error": "deg", "phi_w_error": "deg", "bulk_density_error": "kg/m³", "solid_fraction": DIMENSIONLESS,
    "solid_fraction_error": DIMENSIONLESS, "inertial_number": DIMENSIONLESS, "phi_fast": "deg",
    "phi_fast_error": "deg", "phi_slow": "deg", "phi_slow_error": "deg", "inertial_number_slow": DIMENSIONLESS,
    "rates_agree": TEXT, "error_method": TEXT, "rates": TEXT, "strain": DIMENSIONLESS,
    "stress_ratio": DIMENSIONLESS, "stress_ratio_error": DIMENSIONLESS, "normal_stress": "kPa",
    "principal_angle": "deg", "normal_stress_difference": DIMENSIONLESS, "intermediate": DIMENSIONLESS,
    "intermediate_reason": TEXT, "damping_rate_reason": TEXT, "pressure_requested_reason": TEXT,
    "particles_reason": TEXT, "wall_particles_reason": TEXT, "wall_reason": TEXT, "phi_w_reason": TEXT,
    "phi_w_error_reason": TEXT,
    "kinetic_fraction": DIMENSIONLESS, "coordination_number": DIMENSIONLESS, "phi_plane": TEXT, "block_phi": "deg",
    "wall": TEXT, "fit_slope": DIMENSIONLESS, "fit_slope_error": DIMENSIONLESS, "fit_intercept": "kPa",
    "fit_intercept_error": "kPa", "through_origin": TEXT, "loads": TEXT, "friction_ratio": DIMENSIONLESS,
    "friction_ratio_error": DIMENSIONLESS, "friction_bound": DIMENSIONLESS, "slip": DIMENSIONLESS,
    "wall_shear_stress_error": "kPa", "plate_particles": DIMENSIONLESS, "sliding_velocity": "m/s",
    "wall_friction_coefficient": DIMENSIONLESS, "phi_w_bound": "deg", "pressure": "kPa", "pressure_source": TEXT,
    "scene_stress": "kPa", "stiffness_number": DIMENSIONLESS, "dimension": DIMENSIONLESS,
    "quick_bias": "deg", "quick_bias_error": "deg", "quick_bias_reason": TEXT,
    "quick_bias_error_reason": TEXT, "phi_seed_spread": "deg", "phi_seed_spread_reason": TEXT,
    # parameters: the two contact laws (hopper.dem.contact.ContactLaw.to_dict; stiffness N/m, or for Hertz N/m² in
    # 3D and N/m³ per metre of depth in 2D) and the protocol (slides in mean particle diameters)
    "contact": TEXT, "wall_contact": TEXT, "stiffness": ("N/m", "N/m²", "N/m³"), "friction": DIMENSIONLESS,
    # a sweep over outlets: the stiffness each point ran with, and the static overlap (over d_min) it was held below
    "contact_stiffness": ("N/m", "N/m²", "N/m³"), "wall_contact_stiffness": ("N/m", "N/m²", "N/m³"),
    "max_overlap": DIMENSIONLESS, "max_particle_steps": DIMENSIONLESS,
    "restitution": DIMENSIONLESS, "damping_rate": "1/s", "tangential_stiffness_ratio": DIMENSIONLESS,
    "tangential_damping_ratio": DIMENSIONLESS, "hertz": TEXT, "rolling_friction": DIMENSIONLESS,
    "rolling_stiffness_ratio": DIMENSIONLESS, "rolling_damping_ratio": DIMENSIONLESS, "friction_limit": TEXT,
    "dashpot_onset": TEXT, "torque_arm": TEXT, "tangential_history": TEXT, "dispersity": DIMENSIONLESS, "protocol": TEXT, "seed": DIMENSIONLESS,
    "wall_seed": DIMENSIONLESS, "pressure_requested": "kPa", "slow_factor": DIMENSIONLESS,
    "wall_particles": DIMENSIONLESS, "preshear_strain": DIMENSIONLESS, "transient_strain": DIMENSIONLESS,
    "blocks": DIMENSIONLESS, "load_factors": DIMENSIONLESS, "run_in_slide": DIMENSIONLESS,
    "transient_slide": DIMENSIONLESS, "slide": DIMENSIONLESS, "wall_blocks": DIMENSIONLESS,
    # hopper bench calibrate (hopper.bench.calibrate): one row per run
    "kind": TEXT, "quick": TEXT, "wall_friction": DIMENSIONLESS,
})

# ---------------------------------------------------------------------- theory meets DEM (hopper crosscheck)
UNITS.update({
    # hopper crosscheck (hopper.crosscheck.sweep.summarise); 2D sweeps per metre of depth (plane=True)
    "material": TEXT, "calibration_message": TEXT, "theory": TEXT, "dem_transition": TEXT, "points": TEXT,
    "model_errors": TEXT, "mcjs": TEXT, "hourglass": TEXT, "johanson": TEXT,
    "mass_flow_index": DIMENSIONLESS, "index_error": DIMENSIONLESS, "mass_flow_index_definition": TEXT,
    # theory and DEM like with like (hopper.crosscheck.profiles, theory.field_comparison)
    "velocity_profile": TEXT, "velocity_ratio_error": DIMENSIONLESS, "field_comparison": TEXT,
    "without_flow_pattern": TEXT, "field_transition": TEXT, "theta_reference": "deg",
    "field_index": DIMENSIONLESS, "index_difference": DIMENSIONLESS, "field_index_reason": TEXT,
    "profile_rms_difference": DIMENSIONLESS, "profile_rms_difference_error": DIMENSIONLESS,
    "profile_rms_difference_reason": TEXT,
    "dimensionless_discharge_error": DIMENSIONLESS, "mass_flow_limit_band": "deg", "transition_angle": "deg",
    "transition_range": "deg", "transition_reason": TEXT, "transition_differences": TEXT, "converging_height": "m",
    # Jenike's chart beside the radial field (hopper.crosscheck.theory.mass_flow_limit)
    "chart_limit": "deg", "chart_limit_error": "deg", "chart_limit_sources": TEXT, "chart_limit_reason": TEXT,
    # a point as an ensemble of fill seeds (hopper.crosscheck.ensemble)
    "seeds": DIMENSIONLESS, "members": TEXT, "members_with_flow_pattern": DIMENSIONLESS,
    "seed_flow_patterns": TEXT, "index_block_error": DIMENSIONLESS, "index_seed_scatter": DIMENSIONLESS,
    "dimensionless_discharge_block_error": DIMENSIONLESS, "dimensionless_discharge_seed_scatter": DIMENSIONLESS,
    "seed_transitions": TEXT, "transition_seed_interval": "deg", "transition_seed_interval_reason": TEXT,
    # a sweep over outlet sizes (hopper.crosscheck.outlets, hopper.crosscheck.beverloo_fit)
    "outlets": DIMENSIONLESS, "outlet_ratio": DIMENSIONLESS, "fits": TEXT, "fit_form": TEXT, "exponent": DIMENSIONLESS,
    "c_infinity": DIMENSIONLESS, "c_infinity_error": DIMENSIONLESS, "beverloo_k": DIMENSIONLESS,
    "beverloo_k_error": DIMENSIONLESS, "reduced_chi_squared": DIMENSIONLESS, "points_fitted": DIMENSIONLESS,
    "fit_reason": TEXT, "flow_patterns": TEXT, "continuum_limits": TEXT, "relative_difference": DIMENSIONLESS,
    "off": TEXT, "on": TEXT,
    # the outlet sweeps among the package's DEM points (hopper.crosscheck.outlet_evidence)
    "outlet_sweeps": TEXT, "sweep": TEXT,
    # hopper bench crosscheck (hopper.bench.crosscheck.run_bench): relative errors, wall times to each target
    "targets": DIMENSIONLESS, "discharged_window": DIMENSIONLESS, "rate_relative_error": DIMENSIONLESS, "index_relative_error": DIMENSIONLESS,
    "rate_wall_time_to": "s", "index_wall_time_to": "s", "settle_wall_time": "s", "discharge_wall_time": "s",
})
