"""The contract of a control law, and the timing every law shares.

A law is one frozen dataclass whose class carries its compiled rule:

- ``switching(m, p)`` for an on-off law: a plain numba function of the measurement vector ``m``
  (``measurements.MEASUREMENTS``) and the law's flat parameter vector ``p``; the law asks for
  the firm setting (demand 1) where it is < 0 and the soft one (demand 0) where it is > 0;
- ``demand(m, p) -> [0, 1]`` for a continuous law (0 = softest, 1 = firmest);
- ``clipped_force(m, p) -> (F, possible)`` for a clipped continuous law, whose demand asks for
  the coefficient F / v_def [N s/m] where a semi-active damper can give it (``possible``, the
  law's F v_def > 0) and the softest setting elsewhere: its ``demand`` is then
  ``measurements.clipped_law_demand`` of it, and the library's clipped laws share one kernel;
- ``constant_switching(m, p)`` for a law whose demand never changes (``Passive``): a
  switching function of that demand's constant sign, so that the engine runs the law in its
  damper's on-off family kernel instead of compiling one of its own (the same demand, the
  same bits); the law stays what it is everywhere else;
- ``parameters(car)``: the vector ``p`` for one case (scalar fields, one ``QuarterCar``);
- ``parameter_count``: the length of that vector, the same for every instance; a library law
  (``LAWS``) declares it, so that its kernel is compiled once for the laws of its family
  (``engine.build.law_family``); None, the default for a user's law, compiles one of its own;
- ``reads``: the measurements it uses (listings, and the kernel computes the accelerations at
  a control sample only for a law that reads one; an empty tuple means it may read all);
- ``locatable``: True when the reference solver may switch it in continuous time at the zeros
  of its switching function. That needs a surface the state crosses rather than slides on:
  on the zero set, ds/dt must not depend on the demand. The seed's s = z_def v_def has it (at
  v_def = 0 the damper force is 0 whatever the coefficient); skyhook's s = -v_s v_def does not
  (at v_s = 0, ds/dt = -a_s v_def and a_s carries -c v_def / m1: soft drives s back below 0,
  firm above it, a sliding mode in which an on-off damper chatters at the control rate), nor
  groundhook's, nor a law that reads the acceleration the damper changes. Laws that are not
  locatable are sampled on the time grid by the reference solver, as the engine samples them.

The compiled engine, the reference solver and the compressible solver all call these same
functions; nothing else in the package knows which laws exist. The damper turns the demand into
its actuator target (``dampers``). Shared by every law, and applied in this order at each control
sample: sensing (``sensing.Sensing``), the law, hysteresis (on-off laws), the rate limit, the
computation delay; between samples the demand is held (zero-order hold).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numba
import numpy as np

from .._validation import check_number, check_shapes
from ..exceptions import ParameterError
from .sensing import Sensing


@dataclass(frozen=True)
class Controller:
    """Base class of control laws: the timing and sensing of the controller.

    period : float or None - control period, a whole multiple of the simulation step; None
        runs the law every step [s]
    delay : float - computation and actuation delay: the demand computed at a sample acts
        this much later, a whole number of steps [s]
    hysteresis : float - on-off laws only: the switching function must pass -hysteresis to go
        firm and +hysteresis to go soft, in the unit of the law's switching function
        (see its ``switching_unit``); 0 switches at the surface [switching unit]
    rate_limit : float or None - largest change of the demand per second (blending between the
        levels, against switching jerk); None leaves it free [1/s]
    sensing : Sensing - what the ECU measures and how it estimates the velocities; default ideal
        [-]
    """

    period: float | None = None
    delay: float = 0.0
    hysteresis: float = 0.0
    rate_limit: float | None = None
    sensing: Sensing = Sensing()

    switching: ClassVar = None
    demand: ClassVar = None
    clipped_force: ClassVar = None
    constant_switching: ClassVar = None
    reads: ClassVar[tuple[str, ...]] = ()
    locatable: ClassVar[bool] = False
    switching_unit: ClassVar[str] = "-"
    citation: ClassVar[str] = ""
    active: ClassVar[bool] = False
    batch_fields: ClassVar[tuple[str, ...]] = ()
    parameter_count: ClassVar[int | None] = None

    def __post_init__(self):
        name = type(self).__name__
        if self.period is not None:
            object.__setattr__(self, "period", _scalar(name, "period", check_number(
                name, "period", self.period, "positive", kind="time",
                fix="give the control period in seconds, or None to run every step")))
        object.__setattr__(self, "delay", _scalar(name, "delay", check_number(
            name, "delay", self.delay, "non_negative", kind="time",
            fix="give the computation delay in seconds, 0 for none")))
        object.__setattr__(self, "hysteresis", _scalar(name, "hysteresis", check_number(
            name, "hysteresis", self.hysteresis, "non_negative", self.switching_unit)))
        if self.hysteresis > 0.0 and not self.on_off:
            raise ParameterError(
                f"{name}: `hysteresis`={self.hysteresis!r} needs an on-off law (one with a "
                "switching function); use `rate_limit` to soften a continuous law")
        if self.rate_limit is not None:
            object.__setattr__(self, "rate_limit", _scalar(name, "rate_limit", check_number(
                name, "rate_limit", self.rate_limit, "positive", "1/s",
                fix="give the largest demand change per second, e.g. 50.0, or None")))
        if not isinstance(self.sensing, Sensing):
            raise ParameterError(
                f"{name}: `sensing`={self.sensing!r} is not a sa.control.Sensing; give "
                "sa.control.Sensing() (ideal) or sa.control.Sensing.production(seed=1)")
        check_shapes(name, self, self.batch_fields)

    @property
    def on_off(self) -> bool:
        """True for a law defined by a switching function (demand 0 or 1)."""
        return type(self).switching is not None

    def parameters(self, car) -> np.ndarray:
        """The law's flat parameter vector ``p`` for one case (scalar fields) and its car
        (``QuarterCar`` with scalar fields); default: the ``batch_fields`` in order."""
        return np.array([float(getattr(self, f)) for f in self.batch_fields], dtype=float)


def _scalar(owner, name, value):
    if not isinstance(value, float):
        raise ParameterError(
            f"{owner}: `{name}` is an array; one run has one controller timing: call "
            f"simulate once per {name}")
    return value


@numba.njit(inline="always")
def on_off_demand(switching_value, previous_demand, hysteresis):
    """Demand of an on-off law from its switching function value: 1 (firm) below
    -hysteresis, 0 (soft) above +hysteresis, ``previous_demand`` held in between [-]."""
    if switching_value < -hysteresis:
        return 1.0
    if switching_value > hysteresis:
        return 0.0
    if hysteresis == 0.0:  # on the surface itself: soft, as the seed's rule (s < 0 is firm)
        return 0.0
    return previous_demand


@numba.njit(inline="always")
def rate_limited(demand, previous_demand, max_change):
    """``demand`` moved from ``previous_demand`` by at most ``max_change`` (inf: free) [-]."""
    change = demand - previous_demand
    if change > max_change:
        return previous_demand + max_change
    if change < -max_change:
        return previous_demand - max_change
    return demand


def check_positive_gain(owner, name, value, unit):
    """A law gain or limit: finite and > 0 (float or array over the batch)."""
    return check_number(owner, name, value, "positive", unit)
