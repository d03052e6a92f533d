"""Discrete element simulation of hopper discharge: 2D discs in wedges, 3D spheres in cones.

    from hopper.dem import load_scene, Simulation
    result = Simulation(load_scene("examples/dem-wedge.toml")).run()
    result.mass_flow_rate, result.flow_pattern   # None and "undetermined" with result.reason, flow_pattern_reason

Modules: contact (the contact law, eqs. 13.1-13.2, rolling resistance), walls, cells (cell and neighbour lists),
integrate (the compiled time stepping), system (the arrays), fill (initial placement), scene (TOML scenes; their
tables read by scene_schema, what a run may cost checked by budget), simulate (phases, checkpoints), measure
(rates, fields, flow pattern), snapshot (extended XYZ), repose (the angle of repose of a poured pile), lammps (the
LAMMPS yardstick), lammps_deck and lammps_engine (a scene run by LAMMPS), calibrate (φ, φ_w and the bulk density
of a scene's material; its protocol, maps, results and cells in calibration_*, on shearcell's cells).
"""
from hopper import kernel_cache  # noqa: F401  (before any kernel is compiled)
from hopper.dem.contact import ContactLaw
from hopper.dem.scene import Scene, load_scene, scene_from_dict
from hopper.dem.simulate import DemResult, DemRunFailed, Interrupted, Simulation
from hopper.dem.walls import Wall

__all__ = ["ContactLaw", "DemResult", "DemRunFailed", "Interrupted", "Scene", "Simulation", "Wall", "load_scene",
           "scene_from_dict"]
