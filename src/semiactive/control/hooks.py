"""Skyhook, groundhook and their hybrid: laws that emulate a damper to a fixed reference.

Convention: z_def = body - wheel displacement, v_def its rate, v_s the body and v_us the wheel
velocity; the damper force on the body is -c v_def. A semi-active damper can only realise a
force F with F v_def <= 0.

- Skyhook (Karnopp, Crosby & Harwood 1974): the ideal force -c_sky v_s (a damper to the sky)
  is dissipative where v_s v_def > 0. On-off: firm there, soft elsewhere (switching function
  -v_s v_def). Clipped continuous form with ``gain`` = c_sky: c = c_sky v_s / v_def there.
- Groundhook (Valasek et al. 1997): the force +c_gnd v_us (a damper to the ground) is
  dissipative where v_us v_def < 0: on-off firm there (switching function v_us v_def);
  continuous c = -c_gnd v_us / v_def.
- Hybrid (Goncalves & Ahmadian 2003): c = G [alpha sigma_sky + (1 - alpha) sigma_gnd] / v_def
  with sigma_sky = v_s where v_s v_def > 0 (else 0) and sigma_gnd = -v_us where v_us v_def < 0
  (else 0); alpha = 1 is skyhook, alpha = 0 groundhook. It has no on-off form: since
  v_def = v_s - v_us, v_def^2 = v_s v_def - v_us v_def > 0 wherever the damper moves, so one of
  the two terms is always active, and "firm wherever the hybrid force is dissipative" is the
  passive firm damper for any 0 < alpha < 1. Without a ``gain``, G is the damper's firm level.

With its gain made large each continuous form is its on-off form (the hybrid's, at alpha = 1
and 0, the on-off skyhook and groundhook).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numba
import numpy as np

from .._validation import check_number
from .base import Controller
from .measurements import (
    BODY_VELOCITY, DEFLECTION_VELOCITY, FIRM_LEVEL, WHEEL_VELOCITY, clipped_law_demand,
    linear_clipped_demand, linear_clipped_force, linear_gains,
)


@numba.njit(inline="always")
def _skyhook_switching(m, p):
    return -m[BODY_VELOCITY] * m[DEFLECTION_VELOCITY]


@numba.njit(inline="always")
def _groundhook_switching(m, p):
    return m[WHEEL_VELOCITY] * m[DEFLECTION_VELOCITY]


@numba.njit(inline="always")
def _hybrid_force_per_gain(m, p):
    """alpha sigma_sky + (1 - alpha) sigma_gnd, the velocity the hybrid damper acts on [m/s]."""
    velocity = m[DEFLECTION_VELOCITY]
    body = m[BODY_VELOCITY]
    wheel = m[WHEEL_VELOCITY]
    sky = body if body * velocity > 0.0 else 0.0
    ground = -wheel if wheel * velocity < 0.0 else 0.0
    return p[1] * sky + (1.0 - p[1]) * ground


@numba.njit(inline="always")
def _hybrid_force(m, p):
    sigma = _hybrid_force_per_gain(m, p)
    gain = p[0] if p[0] > 0.0 else m[FIRM_LEVEL]
    return gain * sigma, sigma * m[DEFLECTION_VELOCITY] > 0.0


@dataclass(frozen=True)
class _GainLaw(Controller):
    """A law with an on-off form (gain None) and a clipped continuous form (gain given)."""

    gain: float | None = None

    def __post_init__(self):
        if self.gain is not None:
            object.__setattr__(self, "gain", check_number(
                type(self).__name__, "gain", self.gain, "positive", "N s/m",
                fix="give the reference damping in N s/m, or None for the on-off law"))
        super().__post_init__()

    @property
    def on_off(self):
        return self.gain is None

    @property
    def batch_fields(self):
        return () if self.gain is None else ("gain",)

    def _gain(self):
        """The continuous form's gain [N s/m] (0 for the on-off form, which reads none)."""
        return 0.0 if self.gain is None else float(self.gain)


@dataclass(frozen=True)
class Skyhook(_GainLaw):
    """Skyhook (Karnopp et al. 1974): firm where v_s v_def > 0 (on-off, ``gain`` None), or the
    clipped coefficient gain v_s / v_def there (continuous).

    gain : float or None - sky damping c_sky of the continuous form [N s/m]
    """

    switching: ClassVar = staticmethod(_skyhook_switching)
    clipped_force: ClassVar = staticmethod(linear_clipped_force)  # F = gain v_s
    demand: ClassVar = staticmethod(linear_clipped_demand)
    reads: ClassVar[tuple[str, ...]] = ("suspension_velocity", "body_velocity")
    switching_unit: ClassVar[str] = "m^2/s^2"
    citation: ClassVar[str] = "Karnopp, Crosby & Harwood 1974, J. Eng. Ind. 96(2)"
    parameter_count: ClassVar[int] = 4

    def parameters(self, car):
        return linear_gains(body_velocity=self._gain())


@dataclass(frozen=True)
class Groundhook(_GainLaw):
    """Groundhook (Valasek et al. 1997): firm where v_us v_def < 0 (on-off, ``gain`` None), or
    the clipped coefficient -gain v_us / v_def there (continuous); for road holding.

    gain : float or None - ground damping c_gnd of the continuous form [N s/m]
    """

    switching: ClassVar = staticmethod(_groundhook_switching)
    clipped_force: ClassVar = staticmethod(linear_clipped_force)  # F = -gain v_us
    demand: ClassVar = staticmethod(linear_clipped_demand)
    reads: ClassVar[tuple[str, ...]] = ("suspension_velocity", "wheel_velocity")
    switching_unit: ClassVar[str] = "m^2/s^2"
    citation: ClassVar[str] = "Valasek, Novak, Sika & Vaculin 1997, Veh. Syst. Dyn. 27(5-6)"
    parameter_count: ClassVar[int] = 4

    def parameters(self, car):
        return linear_gains(wheel_velocity=-self._gain())


@dataclass(frozen=True)
class HybridHook(_GainLaw):
    """Hybrid skyhook-groundhook (Goncalves & Ahmadian 2003): the clipped coefficient
    G [alpha sigma_sky + (1 - alpha) sigma_gnd] / v_def (see the module docstring); a
    continuous law only.

    alpha : float - skyhook share, 1 = skyhook, 0 = groundhook [-]
    gain : float or None - G [N s/m]; None takes the damper's firm level
    """

    alpha: float = 0.5

    clipped_force: ClassVar = staticmethod(_hybrid_force)
    demand: ClassVar = staticmethod(clipped_law_demand(_hybrid_force))
    reads: ClassVar[tuple[str, ...]] = ("suspension_velocity", "body_velocity", "wheel_velocity")
    switching_unit: ClassVar[str] = "m^2/s^2"
    citation: ClassVar[str] = "Goncalves & Ahmadian 2003, Shock Vib. 10(1)"
    parameter_count: ClassVar[int] = 2

    def __post_init__(self):
        object.__setattr__(self, "alpha", check_number(
            "HybridHook", "alpha", self.alpha, "fraction", "-",
            fix="alpha is the skyhook share: 1 = skyhook, 0 = groundhook"))
        super().__post_init__()

    @property
    def on_off(self):
        return False

    @property
    def batch_fields(self):
        return ("alpha",) if self.gain is None else ("gain", "alpha")

    def parameters(self, car):
        return np.array([0.0 if self.gain is None else float(self.gain), float(self.alpha)])


