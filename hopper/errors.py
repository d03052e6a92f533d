"""The package's exceptions: everything a user can cause raises a HopperError."""


class HopperError(Exception):
    """Base class of every error a user of hopper can cause; the CLI maps it to exit status 2."""


class InvalidInput(HopperError, ValueError):
    """An input outside its valid range (angle, size, NaN, ...). The message names the input."""


class RougherWall(InvalidInput):
    """φ_w ≥ φ: the wall is at least as rough as the material (tables leave such cells blank)."""


class NoRadialField(HopperError):
    """No radial stress field exists for these parameters; the message gives the reason."""


class NoMassFlowLimit(HopperError):
    """The model gives no mass-flow limit here (e.g. plane flow from the radial field); the message says why."""


class OutsideChart(HopperError):
    """The inputs lie outside the range a digitised design chart covers; the message gives that range."""


class AboveChartLine(OutsideChart):
    """Beyond the corner of a design chart's boundary line, where the line is horizontal: the chart gives mass flow
    at no half-angle (funnel flow), which is an answer, not a gap."""


class NonFiniteResult(HopperError):
    """A computation gave inf or NaN (usually from inputs at the edge of floating point): never passed on as a value."""


class SolverFailure(HopperError):
    """A numerical method did not converge or stopped early; the message says which and where."""


class NotApplicable(HopperError):
    """A model does not apply to these inputs; the message says why (the CLI prints it instead of a number)."""
