"""The seed's law and its continuous form.

The seed (Goszczak et al. 2020, section 2) asks for high damping when the spring term
k1 (y - x) and the damping term c1 (y' - x') of its Eq. 2 have opposite signs, i.e. when
z_def dz_def/dt < 0 (z_def = x - y; the product does not depend on which way the difference is
taken). That is the on-off law of Rakheja & Sankar (1985) and the two-state form of the
continuous law of Alanoly & Sankar (1987), the power-driven damper of Morselli & Zanasi (2008):
c = clip(-k z_def / dz_def, c_min, c_max), which cancels the suspension force whenever a
dissipative force can (the seed's "theoretical possibility to neutralise forces by continuous
change of damping").
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numba

from .._validation import check_number
from .base import Controller
from .measurements import (
    DEFLECTION, DEFLECTION_VELOCITY, linear_clipped_demand, linear_clipped_force, linear_gains,
)


@numba.njit(inline="always")
def _sign_switching(m, p):
    return m[DEFLECTION] * m[DEFLECTION_VELOCITY]


def sign_switching_function(suspension_deflection, suspension_velocity):
    """The seed's switching function s = z_def dz_def/dt [m^2/s] (arrays or floats): firm
    where s < 0.

    suspension_deflection : float or ndarray - body minus wheel displacement [m]
    suspension_velocity : float or ndarray - its time derivative [m/s]
    """
    return suspension_deflection * suspension_velocity


@dataclass(frozen=True)
class SignSwitching(Controller):
    """The seed's law (Goszczak et al. 2020): firm when the spring and damping terms of Eq. 2
    have opposite signs, s = z_def dz_def/dt < 0, soft otherwise. Reads the suspension
    deflection and velocity only (a ride-height sensor)."""

    switching: ClassVar = staticmethod(_sign_switching)
    reads: ClassVar[tuple[str, ...]] = ("suspension_deflection", "suspension_velocity")
    locatable: ClassVar[bool] = True
    switching_unit: ClassVar[str] = "m^2/s"
    citation: ClassVar[str] = ("Goszczak et al. 2020, doi:10.21595/jve.2020.20578; "
                               "Rakheja & Sankar 1985, J. Vib. Acoust. Stress Reliab. Des. 107(4)")
    parameter_count: ClassVar[int] = 0


@dataclass(frozen=True)
class PowerDriven(Controller):
    """Continuous power-driven damper (Alanoly & Sankar 1987; Morselli & Zanasi 2008): the
    coefficient c = -k z_def / dz_def that cancels the spring force, clipped to the damper's
    range, where z_def dz_def/dt < 0; the softest setting elsewhere. With ``stiffness`` made
    large it is the seed's on-off law.

    stiffness : float or None - the spring stiffness k the damper cancels; None takes the
        car's spring_stiffness [N/m]
    """

    stiffness: float | None = None

    clipped_force: ClassVar = staticmethod(linear_clipped_force)  # F = -k z_def
    demand: ClassVar = staticmethod(linear_clipped_demand)
    reads: ClassVar[tuple[str, ...]] = ("suspension_deflection", "suspension_velocity")
    citation: ClassVar[str] = ("Alanoly & Sankar 1987, J. Mech. Trans. Autom. Des. 109(2); "
                               "Morselli & Zanasi 2008, Control Eng. Pract. 16(11)")
    parameter_count: ClassVar[int] = 4

    def __post_init__(self):
        if self.stiffness is not None:
            object.__setattr__(self, "stiffness", check_number(
                "PowerDriven", "stiffness", self.stiffness, "positive", "N/m",
                fix="give the stiffness the damper should cancel, or None for the car's"))
        super().__post_init__()

    @property
    def batch_fields(self):
        return () if self.stiffness is None else ("stiffness",)

    def parameters(self, car):
        k = car.spring_stiffness if self.stiffness is None else self.stiffness
        return linear_gains(deflection=-float(k))
