"""Acceleration-driven laws: ADD and the mixed skyhook-ADD.

- ADD, the acceleration-driven damper (Savaresi et al. 2005): firm where the body acceleration
  and the suspension velocity have the same sign, a_s v_def > 0 (switching function
  -a_s v_def); comfort-optimal above the body resonance.
- SH-ADD (Savaresi & Spelta 2007): the skyhook rule where a_s^2 <= alpha^2 v_s^2, the ADD rule
  elsewhere, alpha = 2 pi f_c the crossover; close to the optimal comfort bound over the band.

Both read the body acceleration, which changes the moment the damper does: the reference
solver samples them instead of locating their switching events.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import numba
import numpy as np

from .._validation import check_number
from .base import Controller
from .measurements import BODY_ACCELERATION, BODY_VELOCITY, DEFLECTION_VELOCITY


@numba.njit(inline="always")
def _add_switching(m, p):
    return -m[BODY_ACCELERATION] * m[DEFLECTION_VELOCITY]


@numba.njit(inline="always")
def _sh_add_switching(m, p):
    acceleration = m[BODY_ACCELERATION]
    body = m[BODY_VELOCITY]
    if acceleration * acceleration <= p[0] * p[0] * body * body:
        return -body * m[DEFLECTION_VELOCITY] * p[0]  # skyhook, scaled to the ADD's unit
    return -acceleration * m[DEFLECTION_VELOCITY]


@dataclass(frozen=True)
class ADD(Controller):
    """Acceleration-driven damper (Savaresi et al. 2005): firm where a_s v_def > 0."""

    switching: ClassVar = staticmethod(_add_switching)
    reads: ClassVar[tuple[str, ...]] = ("suspension_velocity", "body_acceleration")
    switching_unit: ClassVar[str] = "m^2/s^3"
    citation: ClassVar[str] = "Savaresi, Silani & Bittanti 2005, J. Dyn. Syst. Meas. Control 127(2)"
    parameter_count: ClassVar[int] = 0


@dataclass(frozen=True)
class SkyhookADD(Controller):
    """Mixed skyhook-ADD (Savaresi & Spelta 2007): skyhook where a_s^2 <= (2 pi f_c)^2 v_s^2,
    ADD elsewhere.

    crossover_frequency : float or None - f_c [Hz]; None takes sqrt(2) times the body's
        undamped frequency sqrt(k1 / m1) / (2 pi), the invariant point of the body
        transmissibility above which less damping is better (our choice of default)
    """

    crossover_frequency: float | None = None

    switching: ClassVar = staticmethod(_sh_add_switching)
    reads: ClassVar[tuple[str, ...]] = ("suspension_velocity", "body_velocity",
                                        "body_acceleration")
    switching_unit: ClassVar[str] = "m^2/s^3"
    citation: ClassVar[str] = "Savaresi & Spelta 2007, J. Dyn. Syst. Meas. Control 129(4)"
    parameter_count: ClassVar[int] = 1

    def __post_init__(self):
        if self.crossover_frequency is not None:
            object.__setattr__(self, "crossover_frequency", check_number(
                "SkyhookADD", "crossover_frequency", self.crossover_frequency, "positive", "Hz",
                fix="give the skyhook/ADD crossover in Hz (about 1.5-3 Hz for a car), or None"))
        super().__post_init__()

    @property
    def batch_fields(self):
        return () if self.crossover_frequency is None else ("crossover_frequency",)

    def parameters(self, car):
        if self.crossover_frequency is None:
            return np.array([math.sqrt(2.0 * car.spring_stiffness / car.sprung_mass)])
        return np.array([2.0 * math.pi * float(self.crossover_frequency)])
