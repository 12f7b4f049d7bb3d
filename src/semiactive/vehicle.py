"""The two-mass quarter car of the seed study (Goszczak et al. 2020, Eqs. 2-5).

Coordinates are measured from static equilibrium, positive up: ``x`` the body (sprung mass),
``y`` the wheel (unsprung mass), ``z`` the road. The suspension force on the body is the seed's
Eq. 2, F_yx = c1 (y' - x') + k1 (y - x); the tyre force on the wheel is Eq. 3,
F_zy = c2 (z' - y') + k2 (z - y).
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import ClassVar

import numpy as np

from ._validation import check_number, check_shapes
from .exceptions import ParameterError

STANDARD_GRAVITY = 9.80665
"""Standard acceleration of gravity [m/s^2]."""


@dataclass(frozen=True)
class QuarterCar:
    """Two-mass quarter car (body on a spring and damper, wheel on a linear tyre).

    sprung_mass : float - sprung (body) mass of the quarter car, the seed's m1 [kg]
    unsprung_mass : float - unsprung (wheel) mass, the seed's m2 [kg]
    spring_stiffness : float - suspension spring stiffness, the seed's k1 [N/m]
    tyre_stiffness : float - radial tyre stiffness, the seed's k2 [N/m]
    tyre_damping : float - tyre damping coefficient, the seed's c2 [N s/m]

    Any field may be an array: simulate() broadcasts arrays into a batch of cases.
    """

    sprung_mass: float
    unsprung_mass: float
    spring_stiffness: float
    tyre_stiffness: float
    tyre_damping: float = 0.0

    batch_fields: ClassVar[tuple[str, ...]] = (
        "sprung_mass", "unsprung_mass", "spring_stiffness", "tyre_stiffness", "tyre_damping")

    def __post_init__(self):
        rules = {"sprung_mass": ("positive", "mass"), "unsprung_mass": ("positive", "mass"),
                 "spring_stiffness": ("positive", "stiffness"),
                 "tyre_stiffness": ("positive", "stiffness"),
                 "tyre_damping": ("non_negative", "damping")}
        for field in fields(self):
            rule, kind = rules[field.name]
            value = check_number("QuarterCar", field.name, getattr(self, field.name), rule,
                                 kind=kind, fix="give a physical value")
            object.__setattr__(self, field.name, value)
        check_shapes("QuarterCar", self, self.batch_fields)

    def natural_frequencies(self) -> tuple[np.ndarray | float, np.ndarray | float]:
        """Natural frequencies of the undamped two-mass system (body mode, wheel-hop mode) [Hz]."""
        omega_body, omega_wheel = undamped_natural_frequencies(
            self.sprung_mass, self.unsprung_mass, self.spring_stiffness, self.tyre_stiffness)
        return omega_body / (2 * np.pi), omega_wheel / (2 * np.pi)

    def static_deflections(self) -> tuple[np.ndarray | float, np.ndarray | float]:
        """Static compression of the suspension spring, m1 g / k1, and of the tyre,
        (m1 + m2) g / k2, under gravity [m]."""
        spring = self.sprung_mass * STANDARD_GRAVITY / self.spring_stiffness
        tyre = (self.sprung_mass + self.unsprung_mass) * STANDARD_GRAVITY / self.tyre_stiffness
        return spring, tyre

    @property
    def static_tyre_load(self):
        """Static wheel load (m1 + m2) g [N]."""
        return (self.sprung_mass + self.unsprung_mass) * STANDARD_GRAVITY


def undamped_natural_frequencies(sprung_mass, unsprung_mass, spring_stiffness, tyre_stiffness):
    """Natural radian frequencies of the undamped two-mass system, lower then higher [rad/s].

    The roots of det(K - w^2 M) = 0 with M = diag(m1, m2), K = [[k1, -k1], [-k1, k1 + k2]]:
    w^2 = (b -/+ sqrt(b^2 - 4 k1 k2 / (m1 m2))) / 2, b = k1/m1 + (k1 + k2)/m2.

    sprung_mass : float or ndarray - body mass m1 [kg]
    unsprung_mass : float or ndarray - wheel mass m2 [kg]
    spring_stiffness : float or ndarray - suspension stiffness k1 [N/m]
    tyre_stiffness : float or ndarray - tyre stiffness k2 [N/m]
    """
    b = spring_stiffness / sprung_mass + (spring_stiffness + tyre_stiffness) / unsprung_mass
    root = np.sqrt(b * b - 4 * spring_stiffness * tyre_stiffness / (sprung_mass * unsprung_mass))
    lower = 2 * spring_stiffness * tyre_stiffness / (sprung_mass * unsprung_mass) / (b + root)
    return np.sqrt(lower), np.sqrt((b + root) / 2)


def gamt(car: QuarterCar, damping):
    """The seed's relative damping GAMT = c1 / (2 m1 w01), Eq. 1 [-].

    w01 is the lower natural radian frequency of the UNDAMPED two-mass system, as the seed
    defines it (not sqrt(k1/m1), which would give the body damping ratio).

    car : QuarterCar - the vehicle
    damping : float or ndarray - suspension damping coefficient c1 [N s/m]
    """
    omega_body = _body_frequency("gamt", car)
    damping = check_number("gamt", "damping", damping, "non_negative", kind="damping",
                           fix="give the suspension damping coefficient c1")
    return damping / (2 * car.sprung_mass * omega_body)


def damping_for_gamt(car: QuarterCar, relative_damping):
    """Damping coefficient c1 [N s/m] giving the relative damping GAMT (inverse of ``gamt``).

    car : QuarterCar - the vehicle
    relative_damping : float or ndarray - GAMT [-]
    """
    omega_body = _body_frequency("damping_for_gamt", car)
    relative_damping = check_number("damping_for_gamt", "relative_damping", relative_damping,
                                    "non_negative", kind="relative_damping",
                                    fix="give GAMT, e.g. 0.3")
    return relative_damping * 2 * car.sprung_mass * omega_body


def _body_frequency(owner, car):
    """The lower undamped natural radian frequency w01 of ``car`` [rad/s], refusing what is not
    a QuarterCar."""
    if not isinstance(car, QuarterCar):
        raise ParameterError(f"{owner}: `car`={car!r} is not a QuarterCar; give one, e.g. "
                             'sa.parameter_set("goszczak2020")')
    omega_body, _ = undamped_natural_frequencies(
        car.sprung_mass, car.unsprung_mass, car.spring_stiffness, car.tyre_stiffness)
    return omega_body


def transmissibility(car: QuarterCar, damping, frequency) -> dict[str, np.ndarray]:
    """Steady-state complex response of a linear quarter car to a road sine z = Re(Z e^{jwt}).

    Solves (-w^2 M + j w C + K) [X, Y] = [0, (k2 + j w c2) Z] per frequency (independent of the
    engine's state-space form). Returns, per unit road displacement amplitude, complex arrays
    over ``frequency``: "body_displacement" [m/m], "body_acceleration" [(m/s^2)/m],
    "wheel_displacement" [m/m], "suspension_deflection" [m/m], "tyre_force" [N/m].

    car : QuarterCar - vehicle with scalar parameters
    damping : float - suspension damping coefficient c1 [N s/m]
    frequency : array_like - excitation frequencies [Hz]
    """
    w = 2 * np.pi * np.asarray(frequency, dtype=float)
    m1, m2 = car.sprung_mass, car.unsprung_mass
    k1, k2, c2 = car.spring_stiffness, car.tyre_stiffness, car.tyre_damping
    s = 1j * w
    suspension = k1 + s * damping
    tyre = k2 + s * c2
    a11 = m1 * s**2 + suspension
    a22 = m2 * s**2 + suspension + tyre
    determinant = a11 * a22 - suspension**2
    wheel = a11 * tyre / determinant
    body = suspension * tyre / determinant
    return {"body_displacement": body, "body_acceleration": s**2 * body,
            "wheel_displacement": wheel, "suspension_deflection": body - wheel,
            "tyre_force": tyre * (1 - wheel)}
