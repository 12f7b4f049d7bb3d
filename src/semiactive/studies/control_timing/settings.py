"""Settings of the control-timing study and the laws it may run, SI units."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ... import control, iso8608
from ..._validation import check_choice, check_number
from ...exceptions import ParameterError
from ..goszczak2020 import SEED
from ..ride import KMH

LAW_CLASSES: dict[str, type] = {law.__name__: law for law in control.LAWS
                                if not law.active and law is not control.Passive}
"""The semi-active laws of the library by name (ActiveLQR needs an active actuator and is
left out, Passive is the reference)."""


def _tuple(owner, name, value, rule, unit):
    values = np.atleast_1d(check_number(owner, name, value, rule, unit))
    if values.ndim != 1 or values.size == 0:
        raise ParameterError(f"{owner}: `{name}` must be a flat, non-empty sequence [{unit}]")
    return tuple(float(v) for v in values)


def _law_names(owner, name, value):
    names = (value,) if isinstance(value, str) else tuple(value)
    if not names:
        raise ParameterError(f"{owner}: `{name}` is empty; give law names such as "
                             "('SignSwitching', 'Skyhook')")
    for law in names:
        check_choice(owner, name, law, LAW_CLASSES)
    return names


def _whole_steps(owner, name, value, dt):
    steps = value / dt
    if abs(steps - round(steps)) > 1e-9 * max(1.0, steps) or round(steps) < 1:
        raise ParameterError(f"{owner}: `{name}`={value!r} s is not a whole multiple of "
                             f"`dt`={dt!r} s; the controller samples on the simulation grid")


@dataclass(frozen=True)
class TimingSettings:
    """Settings of the control-timing study, SI units.

    road_class : str - ISO 8608 class of the random road [-]
    bound : str - level of the class: "mean" (geometric mean), "lower" or "upper" [-]
    speeds : tuple of float - travel speeds; default 50 and 90 km/h [m/s]
    seeds : int - road realisations (seeds 1..seeds) per speed; indices are pooled over them [-]
    duration : float - simulated time per road run [s]
    dt : float - simulation step, also the "every step" controller and the step of every jerk;
        <= 5 ms for the Wk weighting [s]
    c_min : float - soft damping of the semi-active dampers [N s/m]
    c_max : float - firm damping, and the passive reference damper (the seed's) [N s/m]
    laws : tuple of str - laws of the sensing and timing study (names in ``LAW_CLASSES``); on-off
        laws drive a TwoState damper, continuous ones a Continuous damper [-]
    periods : tuple of float - controller periods, whole multiples of dt [s]
    delay_periods : int - computation delay in controller periods (the demand computed at a
        sample acts this many periods later) [-]
    sensor_seed : int - seed of the production sensors' noise [-]
    calibrated_sprung_mass : float - sprung mass the ride-height neutral was calibrated at [kg]
    loaded_sprung_mass : float - sprung mass after the payload change [kg]
    neutral_time_constants : tuple of float - time constants of the "filtered" neutral [s]
    settle_multiple : float - a filtered neutral counts as settled after this many time
        constants; the comfort of the neutral study is compared after settle_multiple x the
        largest time constant [-]
    mismatch_window : float - window of the switching mismatch history [s]
    jerk_laws : tuple of str - laws of the jerk study (on-off laws) [-]
    hysteresis_fractions : tuple of float - hysteresis bands, as fractions of the RMS of the
        law's switching function in its free run [-]
    rate_limits : tuple of float - rate limits of the demand [1/s]
    valve_time_constants : tuple of float - first-order lags of the TwoState coefficient [s]
    kept_gain : float - share of a comfort gain a variant must keep to count as keeping it [-]
    """

    road_class: str = "C"
    bound: str = "mean"
    speeds: tuple = (50 * KMH, 90 * KMH)
    seeds: int = 4
    duration: float = 100.0
    dt: float = 5e-4
    c_min: float = SEED.soft_damping
    c_max: float = SEED.damping
    laws: tuple = tuple(LAW_CLASSES)
    periods: tuple = (1e-3, 5e-3, 10e-3, 25e-3)
    delay_periods: int = 1
    sensor_seed: int = 1
    calibrated_sprung_mass: float = 350.0
    loaded_sprung_mass: float = 450.0
    neutral_time_constants: tuple = (0.5, 2.0, 10.0)
    settle_multiple: float = 5.0
    mismatch_window: float = 2.0
    jerk_laws: tuple = ("SignSwitching", "Skyhook")
    hysteresis_fractions: tuple = (0.03, 0.1, 0.3, 1.0)
    rate_limits: tuple = (1000.0, 300.0, 100.0, 30.0, 10.0)
    valve_time_constants: tuple = (1e-3, 3e-3, 10e-3, 30e-3)
    kept_gain: float = 0.9

    def __post_init__(self):
        owner = "TimingSettings"
        iso8608.check_road_class(owner, self.road_class)
        check_choice(owner, "bound", self.bound, iso8608.BOUNDS)
        object.__setattr__(self, "speeds", _tuple(owner, "speeds", self.speeds, "positive",
                                                  "m/s"))
        for name, rule, unit in (("duration", "positive", "s"), ("dt", "positive", "s"),
                                 ("c_min", "non_negative", "N s/m"),
                                 ("c_max", "positive", "N s/m"),
                                 ("calibrated_sprung_mass", "positive", "kg"),
                                 ("loaded_sprung_mass", "positive", "kg"),
                                 ("settle_multiple", "positive", "-"),
                                 ("mismatch_window", "positive", "s"),
                                 ("kept_gain", "fraction", "-")):
            value = check_number(owner, name, getattr(self, name), rule, unit)
            if np.ndim(value):
                raise ParameterError(f"{owner}: `{name}` must be one number [{unit}]")
            object.__setattr__(self, name, value)
        for name, rule, unit in (("periods", "positive", "s"),
                                 ("neutral_time_constants", "positive", "s"),
                                 ("hysteresis_fractions", "positive", "-"),
                                 ("rate_limits", "positive", "1/s"),
                                 ("valve_time_constants", "positive", "s")):
            object.__setattr__(self, name, _tuple(owner, name, getattr(self, name), rule, unit))
        for name, lowest in (("seeds", 1), ("delay_periods", 0), ("sensor_seed", 0)):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, np.integer)) \
                    or value < lowest:
                raise ParameterError(f"{owner}: `{name}`={value!r} must be an integer >= "
                                     f"{lowest}")
        object.__setattr__(self, "laws", _law_names(owner, "laws", self.laws))
        object.__setattr__(self, "jerk_laws", _law_names(owner, "jerk_laws", self.jerk_laws))
        for law in self.jerk_laws:
            if not LAW_CLASSES[law]().on_off:
                raise ParameterError(f"{owner}: `jerk_laws` holds {law!r}, a continuous law; "
                                     "hysteresis needs an on-off law such as 'SignSwitching'")
        if self.c_min >= self.c_max:
            raise ParameterError(f"{owner}: `c_min`={self.c_min} N s/m must be below "
                                 f"`c_max`={self.c_max} N s/m")
        if self.dt > 5e-3:
            raise ParameterError(f"{owner}: `dt`={self.dt} s is too coarse for the ISO 2631-1 "
                                 "Wk weighting (sample rate >= 200 Hz): use dt <= 0.005 s")
        for period in self.periods:
            _whole_steps(owner, "periods", period, self.dt)
        if self.settle_multiple * max(self.neutral_time_constants) > 0.8 * self.duration:
            raise ParameterError(
                f"{owner}: {self.settle_multiple:g} x the largest neutral time constant "
                f"({max(self.neutral_time_constants):g} s) leaves less than 20 % of the "
                f"{self.duration:g} s run to judge the settled neutral; lengthen `duration` or "
                "shorten `neutral_time_constants`")
        if self.mismatch_window > self.duration / 4:
            raise ParameterError(f"{owner}: `mismatch_window`={self.mismatch_window} s must "
                                 f"be at most a quarter of `duration`={self.duration} s")

    @property
    def seed_values(self) -> np.ndarray:
        """Road seeds 1..seeds [-]."""
        return np.arange(1, self.seeds + 1)

    def delay(self, period: float) -> float:
        """Computation delay of a controller of this period [s]."""
        return self.delay_periods * period

    def to_dict(self) -> dict:
        """JSON-serialisable copy of the settings (speeds also in km/h)."""
        out = {name: getattr(self, name) for name in self.__dataclass_fields__}
        out = {k: list(v) if isinstance(v, tuple) else v for k, v in out.items()}
        out["speeds_kmh"] = [round(v / KMH, 6) for v in self.speeds]
        return out
