"""Domain exceptions of semiactive.

Every message names the argument, the value given, the rule it breaks and a fix.
"""


class ParameterError(ValueError):
    """A parameter value breaks a physical or numerical rule (raised before anything runs)."""


class IncompatibleComponentsError(ValueError):
    """Two components cannot work together (for example a control law on a fixed damper)."""


class SimulationError(RuntimeError):
    """A run went wrong in a way its inputs could not reveal beforehand."""


class UnknownKeyError(ParameterError, KeyError):
    """A name looked up in a mapping of the package (a signal, a metric) does not exist; a
    ``KeyError`` too, so ``try: ... except KeyError`` keeps working."""

    def __str__(self):
        return str(self.args[0]) if self.args else ""


class SemiactiveWarning(UserWarning):
    """A run finished but its result is extrapolated or degenerate (``result.diagnostics``
    says why); ``simulate(..., strict=True)`` raises ``SimulationError`` instead."""
