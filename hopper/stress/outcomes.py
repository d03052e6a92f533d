"""How an integration of the radial-field ODEs ended: the status codes the compiled kernels return (hopper.stress.dop853,
hopper.stress.descent), in a module of their own so that the solvers can read them without importing numba."""

# dop853.integrate and integrate_with_velocity
REACHED = 0          #: integrated to the end point
CHARACTERISTIC = 1   #: stopped on the stress characteristic cos 2ψ = sin φ before the end point
NONPOSITIVE = 2      #: stopped because s ≤ 0
STEP_UNDERFLOW = 3   #: the step size fell below round-off for another reason
POLE = 4             #: (with the velocity) ψ reached 135°, where the velocity profile f vanishes

# descent.descent
DESCENDED = 0  #: ψ came back down through ψ_w: θ_down is the angle where it did
BELOW = 1      #: ψ turned down (ψ' < 0) before it reached ψ_w: no field on this trajectory
CUT = 2        #: stopped on the stress characteristic, at s ≤ 0 or by step underflow
OPEN = 3       #: still above ψ_w at θ_max
