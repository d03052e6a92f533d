"""Independent solvers of the radial stress field, for checking and benchmarking the compiled shooting.

* `scipy_integrate`: the same shooting, but each shot by `scipy.integrate.solve_ivp` (Python right-hand
  side), with a terminal event on the stress characteristic.
* `solve_bvp_field`: collocation by `scipy.integrate.solve_bvp` (Kierzenka & Shampine's 4th-order
  Lobatto IIIa method) on the two ODEs with the axis and wall conditions as boundary conditions; it
  shares only the equations with the shooting, not the numerics.
"""
import math

import numpy as np
from scipy.integrate import solve_bvp, solve_ivp

from hopper.errors import SolverFailure
from hopper.stress import dop853
from hopper.stress.equations import rhs_array
from hopper.stress.shooting import Problem


def scipy_integrate(method: str):
    """An integrator with the signature of `dop853.integrate` that uses solve_ivp(method=...)."""
    def integrate(theta0, theta1, s0, psi0, S, m, rtol, atol):
        def characteristic(t, y):
            return S - math.cos(2.0 * y[1]) - 1e-9
        characteristic.terminal = True

        def nonpositive(t, y):
            return y[0]
        nonpositive.terminal = True
        try:
            with np.errstate(all="ignore"):
                sol = solve_ivp(lambda t, y: rhs_array(t, y[0], y[1], S, m), (theta0, theta1), [s0, psi0],
                                method=method, rtol=rtol, atol=atol, events=(characteristic, nonpositive))
        except ValueError as exc:  # e.g. non-finite values next to the singularity: the reference failed, say so
            raise SolverFailure(f"scipy {method} shot from s(0) = {s0:.6g} failed: {exc}") from None
        s, psi = sol.y[:, -1]
        if sol.status == 0:
            status = dop853.REACHED
        elif sol.status == 1 and sol.t_events[0].size:
            status = dop853.CHARACTERISTIC
        elif sol.status == 1:
            status = dop853.NONPOSITIVE
        else:  # the step size underflowed before the wall: the compiled integrator's STEP_UNDERFLOW, a shot that
            status = dop853.STEP_UNDERFLOW  # does not reach the wall (the root found must still reach it, find_root)
        return status, sol.t[-1], s, psi, sol.t.size, sol.nfev, float(np.max(sol.y[1]))
    integrate.name = f"scipy {method}"
    return integrate


def solve_bvp_field(problem: Problem, guess_s_axis: float, guess_axis_slope: float,
                    tol: float = 1e-8, max_nodes: int = 200000) -> tuple[float, float, float]:
    """(s_axis, s_wall, ψ_wall) by solve_bvp, started from a rough guess of the axis state."""
    S, m, th_w = problem.S, problem.m, problem.theta_w
    theta0 = problem.theta0
    mesh = np.unique(np.concatenate([np.geomspace(max(theta0, 1e-9 * th_w), th_w, 40), np.linspace(theta0, th_w, 40)]))
    a = guess_axis_slope
    y0 = np.vstack([np.full(mesh.size, guess_s_axis),
                    0.5 * math.pi + a * mesh + (problem.beta_w - a * th_w) * (mesh / th_w) ** 2])

    def fun(t, y):
        return np.vstack(rhs_array(t, y[0], y[1], S, m))

    def bc(ya, yb):
        if m == 1:
            slope = (ya[1] - 0.5 * math.pi) / theta0
            axis = ya[0] * ((3 + 2 * m) * S - 1 + 2 * (1 + m) * S * slope) - 1.0
        else:
            axis = ya[1] - 0.5 * math.pi
        return np.array([axis, yb[1] - problem.psi_w])

    with np.errstate(all="ignore"):
        sol = solve_bvp(fun, bc, mesh, y0, tol=tol, bc_tol=tol * 1e-2, max_nodes=max_nodes)
    if not sol.success:
        raise SolverFailure(f"solve_bvp did not converge: {sol.message}")
    s_axis = float(sol.sol(theta0)[0])
    s_w, psi_w = sol.sol(th_w)
    return s_axis, float(s_w), float(psi_w)
