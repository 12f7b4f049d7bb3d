"""Deterministic roads: the seed's variable sinusoid (chirp), step, haversine bump and sine.

Every road gives displacement z(t) [m] and its exact derivative z'(t) [m/s], vectorised over
time. Numeric fields may be arrays (a batch of roads).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from .._validation import check_fields
from ..exceptions import ParameterError
from .base import Road


def _time(time) -> np.ndarray:
    return np.asarray(time, dtype=float)


def haversine_rise(phase):
    """Smooth 0 -> 1 rise (1 - cos(pi s)) / 2 for s in [0, 1], 0 before, 1 after, and its
    derivative with respect to s; ``phase`` s is dimensionless [-]."""
    s = np.clip(phase, 0.0, 1.0)
    inside = (phase > 0.0) & (phase < 1.0)
    return 0.5 * (1.0 - np.cos(np.pi * s)), np.where(inside, 0.5 * np.pi * np.sin(np.pi * s), 0.0)


@dataclass(frozen=True)
class Chirp(Road):
    """The seed's variable sinusoid: z = A sin(phi(t)) with the frequency rising linearly.

    amplitude : float - displacement amplitude A [m]
    start_frequency : float - frequency at t = 0 [Hz]
    end_frequency : float - frequency reached at t = (end - start) / sweep_rate, held after [Hz]
    sweep_rate : float - rate of frequency change [Hz/s]

    Instantaneous frequency f(t) = start + sweep_rate t up to the end frequency, then constant
    (the phase stays continuous). Defaults are the seed's: 0.1 m, 0.5 -> 2.5 Hz at 0.2 Hz/s,
    which lasts 10 s (``natural_duration``).
    """

    amplitude: float = 0.1
    start_frequency: float = 0.5
    end_frequency: float = 2.5
    sweep_rate: float = 0.2

    citation: ClassVar[str] = ("Goszczak et al. 2020, doi:10.21595/jve.2020.20578 (the variable "
                               "sinusoid, Fig. 6)")
    batch_fields: ClassVar[tuple[str, ...]] = (
        "amplitude", "start_frequency", "end_frequency", "sweep_rate")

    def __post_init__(self):
        check_fields(self, {"amplitude": ("finite", "displacement"),
                             "start_frequency": ("positive", "frequency"),
                             "end_frequency": ("positive", "frequency"),
                             "sweep_rate": ("positive", "sweep_rate")})
        if np.any(np.asarray(self.end_frequency) < np.asarray(self.start_frequency)):
            raise ParameterError(
                f"Chirp: `end_frequency`={self.end_frequency!r} Hz is below `start_frequency`="
                f"{self.start_frequency!r} Hz: the sweep rises; swap them or raise end_frequency")

    @property
    def sweep_duration(self):
        """Time taken to sweep from the start to the end frequency [s]."""
        return (self.end_frequency - self.start_frequency) / self.sweep_rate

    @property
    def natural_duration(self):
        return float(np.max(self.sweep_duration))

    @property
    def max_frequency(self):
        return self.end_frequency

    def frequency(self, time) -> np.ndarray:
        """Instantaneous frequency at ``time`` [s] -> [Hz]."""
        t = _time(time)
        return np.minimum(self.start_frequency + self.sweep_rate * t, self.end_frequency)

    def time_at_frequency(self, frequency):
        """Time [s] at which the sweep passes ``frequency`` [Hz] (inverse of ``frequency``)."""
        return (np.asarray(frequency) - self.start_frequency) / self.sweep_rate

    def _phase(self, t):
        sweep_end = self.sweep_duration
        ts = np.minimum(t, sweep_end)
        phase = 2 * np.pi * (self.start_frequency * ts + 0.5 * self.sweep_rate * ts * ts)
        return phase + 2 * np.pi * self.end_frequency * np.maximum(t - sweep_end, 0.0)

    def displacement(self, time):
        self._scalar()
        return self.amplitude * np.sin(self._phase(_time(time)))

    def velocity(self, time):
        self._scalar()
        t = _time(time)
        return self.amplitude * 2 * np.pi * self.frequency(t) * np.cos(self._phase(t))


@dataclass(frozen=True)
class Sine(Road):
    """Pure sinusoid z = A sin(2 pi f t + phase).

    amplitude : float - displacement amplitude [m]
    frequency : float - excitation frequency [Hz]
    phase : float - phase at t = 0 [rad]
    """

    amplitude: float = 0.01
    frequency: float = 1.0
    phase: float = 0.0

    batch_fields: ClassVar[tuple[str, ...]] = ("amplitude", "frequency", "phase")

    def __post_init__(self):
        check_fields(self, {"amplitude": ("finite", "displacement"),
                             "frequency": ("positive", "frequency"), "phase": ("finite", None)})

    @property
    def max_frequency(self):
        return self.frequency

    def displacement(self, time):
        self._scalar()
        return self.amplitude * np.sin(2 * np.pi * self.frequency * _time(time) + self.phase)

    def velocity(self, time):
        self._scalar()
        omega = 2 * np.pi * self.frequency
        return self.amplitude * omega * np.cos(omega * _time(time) + self.phase)


@dataclass(frozen=True)
class Step(Road):
    """Step of the road height at ``time``; instantaneous or with a smooth (haversine) rise.

    height : float - height of the step [m]
    time : float - time the step starts [s]
    rise_time : float - duration of the haversine rise z = h (1 - cos(pi (t - time)/rise)) / 2;
        0 gives an ideal step (the reference solver treats it as a jump) [s]
    """

    height: float = 0.05
    time: float = 0.5
    rise_time: float = 0.0

    citation: ClassVar[str] = ("Goszczak et al. 2020, doi:10.21595/jve.2020.20578 (the step, "
                               "Fig. 6)")
    batch_fields: ClassVar[tuple[str, ...]] = ("height", "time", "rise_time")
    onset_field: ClassVar[str] = "time"

    def __post_init__(self):
        check_fields(self, {"height": ("finite", "displacement"),
                             "time": ("non_negative", "time"),
                             "rise_time": ("non_negative", "time")})

    @property
    def max_frequency(self):
        """1 / rise_time for a haversine rise (its half cosine); None for an ideal step."""
        rise = np.asarray(self.rise_time)
        return None if np.all(rise == 0.0) else 1.0 / np.where(rise > 0, rise, np.inf)

    def _rise(self, time):
        t = _time(time)
        if self.rise_time == 0.0:
            return np.where(t >= self.time, 1.0, 0.0), np.zeros_like(t)
        return haversine_rise((t - self.time) / self.rise_time)

    def displacement(self, time):
        self._scalar()
        return self.height * self._rise(time)[0]

    def velocity(self, time):
        self._scalar()
        return self.height * self._rise(time)[1] / (self.rise_time or 1.0)

    def breakpoints(self):
        if self.rise_time == 0.0:
            return (float(self.time),)
        return (float(self.time), float(self.time + self.rise_time))


@dataclass(frozen=True)
class Bump(Road):
    """Haversine bump of given height and length crossed at constant speed.

    height : float - bump height [m]
    length : float - bump length along the road [m]
    speed : float - vehicle speed [m/s]
    start_time : float - time the tyre reaches the bump [s]

    z = h (1 - cos(2 pi v (t - start) / L)) / 2 while on the bump, 0 elsewhere.
    """

    height: float = 0.05
    length: float = 1.0
    speed: float = 12.5
    start_time: float = 0.5

    batch_fields: ClassVar[tuple[str, ...]] = ("height", "length", "speed", "start_time")
    onset_field: ClassVar[str] = "start_time"

    def __post_init__(self):
        check_fields(self, {"height": ("finite", "displacement"),
                             "length": ("positive", "length"), "speed": ("positive", "speed"),
                             "start_time": ("non_negative", "time")})

    @property
    def max_frequency(self):
        """speed / length, the frequency of the bump's cosine [Hz]."""
        return self.speed / self.length

    @property
    def crossing_time(self):
        """Time the tyre spends on the bump, length / speed [s]."""
        return self.length / self.speed

    def _shape(self, time):
        s = (_time(time) - self.start_time) / self.crossing_time
        inside = (s > 0.0) & (s < 1.0)
        value = np.where(inside, 0.5 * (1.0 - np.cos(2 * np.pi * s)), 0.0)
        slope = np.where(inside, np.pi * np.sin(2 * np.pi * s), 0.0)
        return value, slope

    def displacement(self, time):
        self._scalar()
        return self.height * self._shape(time)[0]

    def velocity(self, time):
        self._scalar()
        return self.height * self._shape(time)[1] / self.crossing_time

    def breakpoints(self):
        return (float(self.start_time), float(self.start_time + self.crossing_time))
