"""No control."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numba

from .base import Controller


@numba.njit(inline="always")
def _firm(m, p):
    return 1.0


@dataclass(frozen=True)
class Passive(Controller):
    """No control: the damper is held at its firm setting (demand 1): TwoState at c_max,
    Hydraulic with the bypass closed."""

    demand: ClassVar = staticmethod(_firm)
    parameter_count: ClassVar[int] = 0
