"""hopper: design and analysis of hoppers and silos.

Angles are in degrees at every public edge (API and CLI); stresses are reported as coefficients of ρ_b g r unless a
name says otherwise. The solvers are imported on first use (`hopper.solve_radial_field` loads the compiled radial-field kernels,
hopper.stress.kernels), and so is `__version__` (importlib.metadata), so that importing the package, and
`hopper --help`, stay fast.
"""
from importlib import import_module

from hopper.errors import HopperError, InvalidInput, NoMassFlowLimit, NoRadialField


def _installed_version() -> str:
    """The installed distribution's version, or "0+unknown" in a source tree that is not installed (read on first
    access of `hopper.__version__`: importlib.metadata costs tens of milliseconds of start-up)."""
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("hopper")
    except PackageNotFoundError:
        return "0+unknown"


#: public name → the module that defines it (imported on first access, PEP 562)
_LAZY = {
    "RadialField": "hopper.stress.radial",
    "solve_radial_field": "hopper.stress.radial",
    "arnold_mclean_half_angle": "hopper.stress.limits",
    "critical_half_angle": "hopper.stress.limits",
    "existence_limit": "hopper.stress.limits",
    "velocity_limit": "hopper.stress.limits",
}

__all__ = ["HopperError", "InvalidInput", "NoMassFlowLimit", "NoRadialField", "__version__", *_LAZY]


def __getattr__(name: str):
    if name == "__version__":
        globals()[name] = value = _installed_version()
        return value
    if name in _LAZY:
        value = getattr(import_module(_LAZY[name]), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'hopper' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(__all__)
