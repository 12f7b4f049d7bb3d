"""What the ECU measures, and how it estimates what a law reads.

``Sensing()`` is ideal: every measurement is the model's exact value. ``Sensing.production()``
is the sensor set of production systems (a ride-height sensor on the suspension, a body and a
wheel accelerometer: ZF/Sachs CDC uses body and wheel accelerometers, MagneRide ride-height
sensors) with the estimation an ECU runs at its control period T:

- suspension velocity: the filtered derivative of the ride-height reading d,
  v_k = b v_(k-1) + (1 - b) (d_k - d_(k-1)) / T, b = exp(-2 pi f_d T) (``derivative_cutoff`` f_d);
- body and wheel velocity: the leaky (high-passed) integral of the accelerometer,
  v_k = e^(-w_i T) v_(k-1) + (1 - e^(-w_i T)) / w_i a_k, the zero-order-hold solution of
  v' = a - w_i v over one period driven by the newest reading (w_i = 2 pi f_i,
  ``integration_cutoff`` f_i, which removes the drift a pure integral of a noisy, biased
  accelerometer has);
- tyre deflection: -(m1 a_body + m2 a_wheel) / k2 from the two accelerometers (the tyre force
  carries both masses; the tyre damping c2 is neglected);
- seeded white noise on each sensor (standard deviations below), reproducible per case and
  sample: the same seed gives the same noise in the compiled engine and the reference solver.

The neutral position (the seed's proposal): the ride-height sensor's zero is the static
deflection at the calibrated load; a payload change dm moves the real static position down
by dm g / k1 (``stale_neutral_offset``). ``neutral_offset`` is that error of the reading
(positive: the sensor reads more extension than there is). ``neutral_estimation`` says how the
ECU corrects it: "none" (a stale calibration), "at_stops" (the reading is taken as the neutral
at the start of the run, when the car stands still, as the seed proposes at traffic lights) or
"filtered" (a first-order low-pass of the reading, time constant ``neutral_time_constant``,
starting from the stale calibration).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import numba
import numpy as np

from .._validation import check_choice, check_number
from ..exceptions import ParameterError
from .measurements import measurements

MODES = ("ideal", "production")
NEUTRAL_ESTIMATIONS = ("none", "at_stops", "filtered")
STANDARD_GRAVITY = 9.80665

# layout of the flat sensing vector (``Sensing.vector``)
(_MODE, _DEFLECTION_NOISE, _BODY_NOISE, _WHEEL_NOISE, _SEED, _DERIVATIVE_DECAY,
 _INTEGRATION_DECAY, _INTEGRATION_GAIN, _NEUTRAL_OFFSET, _NEUTRAL_MODE, _NEUTRAL_DECAY,
 _PERIOD) = range(12)
N_SENSING = 12
# layout of the estimator state
(_V_DEFLECTION, _V_BODY, _V_WHEEL, _PREVIOUS_READING, _NEUTRAL, _STARTED) = range(6)
N_ESTIMATOR = 6


@dataclass(frozen=True)
class Sensing:
    """Sensors and estimation of the controller (see the module docstring).

    mode : str - "ideal" (exact measurements) or "production" (ride-height sensor and two
        accelerometers with the ECU's estimation)
    deflection_noise : float - standard deviation of the ride-height reading (production) [m]
    body_acceleration_noise : float - standard deviation of the body accelerometer [m/s^2]
    wheel_acceleration_noise : float - standard deviation of the wheel accelerometer [m/s^2]
    seed : int or None - seed of the sensor noise; required when any noise is > 0
    derivative_cutoff : float - bandwidth of the filtered derivative of the deflection [Hz]
    integration_cutoff : float - corner of the leaky integration of the accelerometers [Hz]
    neutral_offset : float - error of the ride-height sensor's neutral position [m]
    neutral_estimation : str - "none", "at_stops" or "filtered"
    neutral_time_constant : float - time constant of the "filtered" neutral estimate [s]
    """

    mode: str = "ideal"
    deflection_noise: float = 0.0
    body_acceleration_noise: float = 0.0
    wheel_acceleration_noise: float = 0.0
    seed: int | None = None
    derivative_cutoff: float = 30.0
    integration_cutoff: float = 0.2
    neutral_offset: float = 0.0
    neutral_estimation: str = "none"
    neutral_time_constant: float = 10.0

    citation: ClassVar[str] = ("sensor sets: ZF/Sachs CDC (body and wheel accelerometers), "
                               "GM MagneRide (ride-height sensors); supplier material")

    def __post_init__(self):
        check_choice("Sensing", "mode", self.mode, MODES)
        check_choice("Sensing", "neutral_estimation", self.neutral_estimation,
                     NEUTRAL_ESTIMATIONS)
        for name, rule, unit, kind in (
                ("deflection_noise", "non_negative", "m", "displacement"),
                ("body_acceleration_noise", "non_negative", "m/s^2", None),
                ("wheel_acceleration_noise", "non_negative", "m/s^2", None),
                ("derivative_cutoff", "positive", "Hz", "frequency"),
                ("integration_cutoff", "positive", "Hz", "frequency"),
                ("neutral_offset", "finite", "m", "displacement"),
                ("neutral_time_constant", "positive", "s", "time_constant")):
            value = check_number("Sensing", name, getattr(self, name), rule, unit, kind=kind)
            if not isinstance(value, float):
                raise ParameterError(f"Sensing: `{name}` must be one number, not an array")
            object.__setattr__(self, name, value)
        noises = {name: getattr(self, name) for name in
                  ("deflection_noise", "body_acceleration_noise", "wheel_acceleration_noise")}
        noisy = [name for name, value in noises.items() if value > 0.0]
        if noisy and self.mode != "production":
            raise ParameterError(
                f"Sensing: `{noisy[0]}`={noises[noisy[0]]!r} is sensor noise, given with "
                "`mode`='ideal', whose measurements are exact; use mode='production' (or "
                "Sensing.production(...)), or no noise")
        if self.seed is not None and (isinstance(self.seed, bool) or not isinstance(
                self.seed, (int, np.integer)) or self.seed < 0):
            raise ParameterError(f"Sensing: `seed`={self.seed!r} must be a non-negative int")
        if noisy and self.seed is None:
            raise ParameterError(
                "Sensing: sensor noise needs a `seed` so that the run can be repeated; give "
                "e.g. seed=1")

    @classmethod
    def production(cls, seed=None, *, deflection_noise=0.5e-3, body_acceleration_noise=0.05,
                   wheel_acceleration_noise=0.5, **options):
        """Production sensors with typical noise: ride-height sensor 0.5 mm, body
        accelerometer 0.05 m/s^2, wheel accelerometer 0.5 m/s^2 (standard deviations per
        sample); ``seed`` is required while any noise is > 0."""
        return cls(mode="production", deflection_noise=deflection_noise,
                   body_acceleration_noise=body_acceleration_noise,
                   wheel_acceleration_noise=wheel_acceleration_noise, seed=seed, **options)

    @property
    def ideal(self) -> bool:
        """True when the law reads the model's exact values: ideal sensors, no neutral error
        and no neutral estimation (which, even without an error, makes the deflection the
        law reads relative to an estimated neutral); ``is_exact`` of its vector."""
        return is_exact(self.vector(1.0))

    def vector(self, period: float) -> np.ndarray:
        """The flat vector the compiled estimator reads, for a control period [s]."""
        f_i = 2 * math.pi * self.integration_cutoff
        decay = math.exp(-f_i * period)
        return np.array([
            MODES.index(self.mode), self.deflection_noise, self.body_acceleration_noise,
            self.wheel_acceleration_noise, float(self.seed or 0),
            math.exp(-2 * math.pi * self.derivative_cutoff * period), decay,
            (1.0 - decay) / f_i, self.neutral_offset,
            NEUTRAL_ESTIMATIONS.index(self.neutral_estimation),
            math.exp(-period / self.neutral_time_constant), period], dtype=float)


def stale_neutral_offset(car, calibrated_sprung_mass):
    """Error of a ride-height neutral calibrated at ``calibrated_sprung_mass`` [kg] when the
    car carries ``car.sprung_mass``: (m_cal - m) g / k1 [m]. A heavier car sits lower by
    (m - m_cal) g / k1 than the calibrated neutral, so at its real static position the sensor
    reads that much compression (a negative offset)."""
    mass = check_number("stale_neutral_offset", "calibrated_sprung_mass",
                        calibrated_sprung_mass, "positive", "kg")
    return (mass - car.sprung_mass) * STANDARD_GRAVITY / car.spring_stiffness


@numba.njit(inline="always")
def _splitmix(x):
    x = (x + np.uint64(0x9E3779B97F4A7C15))
    x = (x ^ (x >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
    x = (x ^ (x >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
    return x ^ (x >> np.uint64(31))


@numba.njit
def gaussian(seed, case, sample, channel):
    """Standard normal number, a pure function of (seed, case, sample, channel) (splitmix64
    counter hash and Box-Muller): reproducible in any order and on any thread [-]."""
    key = _splitmix(np.uint64(seed) * np.uint64(0x100000001B3) + np.uint64(case))
    key = _splitmix(key ^ (np.uint64(sample) * np.uint64(4) + np.uint64(channel)))
    other = _splitmix(key)
    u1 = ((key >> np.uint64(11)) + np.uint64(1)) * (1.0 / 9007199254740993.0)
    u2 = (other >> np.uint64(11)) * (1.0 / 9007199254740992.0)
    return math.sqrt(-2.0 * math.log(u1)) * math.cos(2.0 * math.pi * u2)


def is_exact(sensing) -> bool:
    """True when ``sensing`` (a ``Sensing.vector``) reads the model's exact values: ideal
    mode, no neutral error and no neutral estimation (``exact_measure`` then suffices; the
    engine then runs a kernel without the sensing model, ``engine.build.kernel``)."""
    return bool(sensing[_MODE] == 0.0 and sensing[_NEUTRAL_OFFSET] == 0.0
                and sensing[_NEUTRAL_MODE] == 0.0)


@numba.njit(inline="always")
def exact_measure(x, vx, y, vy, z, body_acceleration, wheel_acceleration, soft_level,
                  firm_level, heave_velocity, pitch_velocity, roll_velocity,
                  preview_road_velocity, preview_available):
    """The measurement tuple of the model's exact values (arguments as ``measure``; the body's
    rates [m/s, rad/s, rad/s] and the wheelbase preview [m/s, -]: a quarter car gives vx, 0,
    0 and 0, 0)."""
    return measurements(x - y, vx - vy, vx, body_acceleration, vy, wheel_acceleration, y - z,
                        soft_level, firm_level, heave_velocity, pitch_velocity, roll_velocity,
                        preview_road_velocity, preview_available)


@numba.njit(cache=True)
def measure(estimator, sensing, x, vx, y, vy, z, body_acceleration, wheel_acceleration, m1, m2,
            k2, soft_level, firm_level, case, sample):
    """The measurement tuple at one control sample; advances the estimator.

    estimator : (N_ESTIMATOR,) state, zeros at the start of a run
    sensing : ``Sensing.vector``; x, vx, y, vy : body and wheel displacement [m] and velocity
        [m/s]; z : road displacement [m]; body_acceleration, wheel_acceleration [m/s^2]
    m1, m2 : body and wheel mass [kg]; k2 : tyre stiffness [N/m]; soft_level, firm_level :
        the damper's levels (``measurements``); case, sample : indices of the noise stream
    """
    seed = np.int64(sensing[_SEED])
    reading = x - y + sensing[_NEUTRAL_OFFSET]
    production = sensing[_MODE] > 0.5
    if production:
        reading += sensing[_DEFLECTION_NOISE] * gaussian(seed, case, sample, 0)
    if estimator[_STARTED] == 0.0:
        estimator[_PREVIOUS_READING] = reading
        if sensing[_NEUTRAL_MODE] == 1.0:  # at_stops: the car stands at its neutral position
            estimator[_NEUTRAL] = reading
        estimator[_STARTED] = 1.0
    if sensing[_NEUTRAL_MODE] == 2.0:
        decay = sensing[_NEUTRAL_DECAY]
        estimator[_NEUTRAL] = decay * estimator[_NEUTRAL] + (1.0 - decay) * reading
    deflection = reading - estimator[_NEUTRAL]
    if not production:
        return measurements(deflection, vx - vy, vx, body_acceleration, vy, wheel_acceleration,
                            y - z, soft_level, firm_level, vx, 0.0, 0.0, 0.0, 0.0)
    a_body = body_acceleration + sensing[_BODY_NOISE] * gaussian(seed, case, sample, 1)
    a_wheel = wheel_acceleration + sensing[_WHEEL_NOISE] * gaussian(seed, case, sample, 2)
    b = sensing[_DERIVATIVE_DECAY]
    estimator[_V_DEFLECTION] = (b * estimator[_V_DEFLECTION] + (1.0 - b)
                                * (reading - estimator[_PREVIOUS_READING]) / sensing[_PERIOD])
    estimator[_PREVIOUS_READING] = reading
    decay = sensing[_INTEGRATION_DECAY]
    gain = sensing[_INTEGRATION_GAIN]
    estimator[_V_BODY] = decay * estimator[_V_BODY] + gain * a_body
    estimator[_V_WHEEL] = decay * estimator[_V_WHEEL] + gain * a_wheel
    return measurements(deflection, estimator[_V_DEFLECTION], estimator[_V_BODY], a_body,
                        estimator[_V_WHEEL], a_wheel, -(m1 * a_body + m2 * a_wheel) / k2,
                        soft_level, firm_level, estimator[_V_BODY], 0.0, 0.0, 0.0, 0.0)
