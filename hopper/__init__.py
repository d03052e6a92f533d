"""hopper: design and analysis of hoppers and silos.

Angles are in degrees at every public edge (API and CLI); stresses are reported as coefficients of ρ_b g r unless a
name says otherwise. The solvers are imported on first use (`hopper.solve_radial_field` loads the compiled radial-field kernels,
hopper.stress.kernels), so that importing the package, and `hopper --help`, stay fast; `__version__` is a constant
(hopper._version).
"""
from importlib import import_module

from hopper._version import __version__
from hopper.errors import HopperError, InvalidInput, NoMassFlowLimit, NoRadialField


#: public name → the module that defines it (imported on first access, PEP 562)
_LAZY = {
    "RadialField": "hopper.stress.radial",
    "solve_radial_field": "hopper.stress.radial",
    "arnold_mclean_half_angle": "hopper.stress.limits",
    "critical_half_angle": "hopper.stress.limits",
    "existence_limit": "hopper.stress.limits",
    "lowest_limit": "hopper.stress.criteria",
    "velocity_limit": "hopper.stress.limits",
}

__all__ = ["HopperError", "InvalidInput", "NoMassFlowLimit", "NoRadialField", "__version__", *_LAZY]


def __getattr__(name: str):
    if name in _LAZY:
        value = getattr(import_module(_LAZY[name]), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'hopper' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(__all__)
