"""No control."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import numba

from .base import Controller


@numba.njit(inline="always")
def _firm(m, p):
    return 1.0


@numba.njit(inline="always")
def _firm_switching(m, p):
    return -math.inf  # below any -hysteresis: firm, as _firm


@dataclass(frozen=True)
class Passive(Controller):
    """No control: the damper is held at its firm setting (demand 1): TwoState at c_max,
    Hydraulic with the bypass closed."""

    demand: ClassVar = staticmethod(_firm)
    constant_switching: ClassVar = staticmethod(_firm_switching)
    parameter_count: ClassVar[int] = 0
