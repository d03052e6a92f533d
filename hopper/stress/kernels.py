"""The radial-field kernels as the solvers call them: `integrate`, `integrate_with_velocity` (hopper.stress.dop853)
and `descent` (hopper.stress.descent), from the module compiled ahead of time (hopper.stress.aot) or else numba's.

Importing numba and loading its cached kernels costs about a second of start-up, more than a whole answer of
`hopper stress` takes once compiled (docs/benchmarks.md, Start-up); the module compiled ahead of time loads in about a
millisecond and gives the same numbers bit for bit (tests/stress/test_kernels.py compares the CLI's JSON on both).
Where it cannot be built (no C compiler), the numba dispatchers are used; BACKEND says which is in use and REASON
why not the compiled module. HOPPER_KERNELS=numba selects the dispatchers.
"""
from __future__ import annotations

import importlib
import os

from hopper.stress import aot

SELECT = "HOPPER_KERNELS"
"""The environment variable that selects the numba dispatchers (HOPPER_KERNELS=numba)."""
AHEAD_OF_TIME = "compiled ahead of time (numba.pycc)"
NUMBA = "numba dispatchers"


def _select():
    """(BACKEND, REASON, the module whose attributes are the kernels)."""
    if os.environ.get(SELECT) == "numba":
        reason = f"{SELECT}=numba"
    else:
        module, reason = aot.load_or_build()
        if module is not None:
            return AHEAD_OF_TIME, "", module
    return NUMBA, reason, None


BACKEND, REASON, _compiled = _select()


def _kernel(name: str):
    module = _compiled or importlib.import_module(f"hopper.stress.{aot.EXPORTS[name][0]}")
    return getattr(module, name)


integrate = _kernel("integrate")
"""dop853.integrate: one shot of (s, ψ) from θ0 to θ1 (rad), see there."""
integrate_with_velocity = _kernel("integrate_with_velocity")
"""dop853.integrate_with_velocity: (s, ψ, ln f) from θ0 to θ1 (rad), see there."""
descent = _kernel("descent")
"""descent.descent: the angle where ψ comes back down to ψ_w (rad), see there."""
