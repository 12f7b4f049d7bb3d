"""The measurement vector every control law may read, one named table.

A law's ``demand(m, p)`` and ``switching(m, p)`` get ``m``, a tuple of floats laid out as
``MEASUREMENTS`` (a tuple, not an array: the compiled kernel keeps it in registers); the
constants below are its indices (numba folds them into the compiled
code). With ideal sensing the entries are the exact values of the model; with production
sensing (``sensing.Sensing``) they are what an ECU estimates from its sensors. Sign convention:
``suspension_deflection = body - wheel displacement`` (positive = extension), velocities and
accelerations positive up.

``soft_level`` and ``firm_level`` are not measurements but the damper's realised value at
demand 0 and 1, in the unit a law commands: a damping coefficient [N s/m], or a force [N] for
the ideal actuator ``dampers.Active``. A law that computes a desired coefficient turns it into
a demand with ``coefficient_demand``.
"""

from __future__ import annotations

import numba
import numpy as np

MEASUREMENTS: dict[str, tuple[str, str]] = {
    "suspension_deflection": ("m", "body minus wheel displacement from the calibrated neutral "
                                   "position, z_def (ride-height sensor)"),
    "suspension_velocity": ("m/s", "time derivative of the suspension deflection"),
    "body_velocity": ("m/s", "absolute body velocity (integrated body accelerometer)"),
    "body_acceleration": ("m/s^2", "body acceleration (body accelerometer)"),
    "wheel_velocity": ("m/s", "absolute wheel velocity (integrated wheel accelerometer)"),
    "wheel_acceleration": ("m/s^2", "wheel acceleration (wheel accelerometer)"),
    "tyre_deflection": ("m", "wheel minus road displacement; estimated from the two "
                             "accelerometers as -(m1 a_body + m2 a_wheel) / k2 in production "
                             "sensing"),
    "soft_level": ("N s/m or N", "the damper's realised coefficient (force for Active) at "
                                 "demand 0"),
    "firm_level": ("N s/m or N", "the same at demand 1"),
    "heave_velocity": ("m/s", "the body's heave velocity at its centre of gravity (a half or "
                              "full car); the body velocity (a quarter car)"),
    "pitch_velocity": ("rad/s", "the body's pitch rate, nose up positive (a half or full car "
                                "only)"),
    "roll_velocity": ("rad/s", "the body's roll rate, left side up positive (a full car only)"),
    "preview_road_velocity": ("m/s", "the road velocity this wheel meets `preview_time` s from "
                                     "now, as the front wheel of its track met it (a rear "
                                     "corner of a car, for a law with a preview_time); 0 "
                                     "elsewhere"),
    "preview_available": ("-", "1 where preview_road_velocity holds a preview, else 0"),
}

MEASUREMENT_NAMES: tuple[str, ...] = tuple(MEASUREMENTS)
N_MEASUREMENTS = len(MEASUREMENTS)

(DEFLECTION, DEFLECTION_VELOCITY, BODY_VELOCITY, BODY_ACCELERATION, WHEEL_VELOCITY,
 WHEEL_ACCELERATION, TYRE_DEFLECTION, SOFT_LEVEL, FIRM_LEVEL, HEAVE_VELOCITY, PITCH_VELOCITY,
 ROLL_VELOCITY, PREVIEW_ROAD_VELOCITY, PREVIEW_AVAILABLE) = range(N_MEASUREMENTS)

BODY_RATES = {"heave_velocity": "heave", "pitch_velocity": "pitch", "roll_velocity": "roll"}
"""The measurements of the body's rates, with the body coordinate each needs: a law that reads
one runs only on a car that has that coordinate (a quarter car has only the heave)."""

@numba.njit(inline="always")
def measurements(suspension_deflection, suspension_velocity, body_velocity, body_acceleration,
                 wheel_velocity, wheel_acceleration, tyre_deflection, soft_level, firm_level,
                 heave_velocity, pitch_velocity, roll_velocity, preview_road_velocity,
                 preview_available):
    """The measurement tuple ``m`` from its entries, in the order of ``MEASUREMENTS``."""
    return (suspension_deflection, suspension_velocity, body_velocity, body_acceleration,
            wheel_velocity, wheel_acceleration, tyre_deflection, soft_level, firm_level,
            heave_velocity, pitch_velocity, roll_velocity, preview_road_velocity,
            preview_available)


assert measurements.py_func.__code__.co_varnames[:N_MEASUREMENTS] == MEASUREMENT_NAMES


@numba.njit(inline="always")
def coefficient_demand(coefficient, m):
    """Demand in [0, 1] that asks the damper for ``coefficient`` [N s/m]: 0 at or below its
    soft level, 1 at or above its firm level, linear between (a damper with equal levels gets
    1 when asked for more than its level, else 0)."""
    soft = m[SOFT_LEVEL]
    firm = m[FIRM_LEVEL]
    if firm <= soft:
        return 1.0 if coefficient > soft else 0.0
    u = (coefficient - soft) / (firm - soft)
    return min(max(u, 0.0), 1.0)


@numba.njit(inline="always")
def clipped_demand(asked, m):
    """Demand of a clipped continuous law from its ``clipped_force`` (F [N], possible [bool]):
    the coefficient F / v_def [N s/m] through ``coefficient_demand`` where the damper can give
    it (``possible``: F v_def > 0, a semi-active damper only resists), else the softest
    setting, 0."""
    force, possible = asked
    if not possible:
        return 0.0
    return coefficient_demand(force / m[DEFLECTION_VELOCITY], m)


def clipped_law_demand(force_rule):
    """The ``demand(m, p)`` of a clipped continuous law whose ``clipped_force`` is the compiled
    ``force_rule(m, p)``: ``clipped_demand`` of it, the one rule every such law shares."""

    @numba.njit(inline="always")
    def demand(m, p):
        return clipped_demand(force_rule(m, p), m)

    return demand


@numba.njit(inline="always")
def linear_clipped_force(m, p):
    """The clipped force of a linear feedback law (skyhook, groundhook, power-driven, clipped
    LQR): F = p0 z_def + p1 v_s + p2 z_tyre + p3 v_us [N] from its four gains p [N/m, N s/m,
    N/m, N s/m], possible where F v_def > 0. A gain of 0 adds an exact 0: a law with one gain
    gets its one product, rounded once."""
    force = (p[0] * m[DEFLECTION] + p[1] * m[BODY_VELOCITY] + p[2] * m[TYRE_DEFLECTION]
             + p[3] * m[WHEEL_VELOCITY])
    return force, force * m[DEFLECTION_VELOCITY] > 0.0


linear_clipped_demand = clipped_law_demand(linear_clipped_force)
"""The demand of every linear clipped law, one compiled function: their kernels are one."""


def linear_gains(deflection=0.0, body_velocity=0.0, tyre_deflection=0.0, wheel_velocity=0.0):
    """The parameter vector of a linear clipped law: its gains on z_def [N/m], v_s [N s/m],
    z_tyre [N/m] and v_us [N s/m] (``linear_clipped_force``)."""
    return np.array([deflection, body_velocity, tyre_deflection, wheel_velocity], dtype=float)
