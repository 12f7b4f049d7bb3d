"""Frequency-domain evaluation of suspension laws, linear or not.

A (possibly nonlinear) law has no transfer function, but it has a steady-state response to a
road sine. ``frequency_response`` runs one batch of road sines over a band (``Sine`` with an
array of frequencies, and of amplitudes), lets the start-up die out, and reports per output the
gain = RMS of the output over the last whole periods of the road / RMS of the road over the same
samples. For a linear car this gain is |H(f)| (the analytic ``analytic_gains``, from
``vehicle.transmissibility``), which the tests check to 1 %. For an on-off law the gain may
depend on the amplitude; the seed's law is homogeneous (scaling the road scales the motion and
leaves every switching instant unchanged), so it should not: ``amplitude_spread`` measures it.

``spectral_rms`` gives the exact RMS responses of a LINEAR car on an ISO 8608 road from |H| and
the road PSD, the oracle for random-road runs.

Compute only; the figures are in ``semiactive.report.ride_section``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .. import control, dampers, iso8608, metrics, roads
from .._validation import check_number
from ..exceptions import ParameterError
from ..simulate import simulate
from ..vehicle import QuarterCar, transmissibility

OUTPUTS = ("body_acceleration", "tyre_force", "suspension_deflection")
"""Outputs of the frequency study: one per criterion of the seed (comfort, road holding,
working space)."""
GAIN_UNITS = {"body_acceleration": "(m/s^2)/m", "tyre_force": "N/m",
              "suspension_deflection": "m/m"}
"""Units of the gains (output amplitude per road amplitude)."""
OUTPUT_LABELS = {"body_acceleration": "body acceleration", "tyre_force": "dynamic tyre load",
                 "suspension_deflection": "suspension travel"}


def sine_frequencies(low: float = 0.5, high: float = 20.0, count: int = 40) -> np.ndarray:
    """Log-spaced excitation frequencies from ``low`` to ``high`` [Hz].

    low : float - lowest frequency [Hz]
    high : float - highest frequency, > low [Hz]
    count : int - number of frequencies, >= 2 [-]
    """
    low = check_number("sine_frequencies", "low", low, "positive", "Hz")
    high = check_number("sine_frequencies", "high", high, "positive", "Hz")
    if high <= low or int(count) != count or count < 2:
        raise ParameterError(f"sine_frequencies: need high > low and an integer count >= 2, got "
                             f"low={low}, high={high}, count={count!r}")
    return np.geomspace(low, high, int(count))


def whole_period_window(n_samples: int, dt: float, frequency: float, settle_time: float):
    """Index range (start, stop) of the last whole road periods after ``settle_time``.

    The window ends at the last sample and holds round(k T / dt) samples, k the largest number
    of whole periods T = 1 / frequency that fit after ``settle_time`` (at least one).

    n_samples : int - samples of the record [-]
    dt : float - sample interval [s]
    frequency : float - road frequency [Hz]
    settle_time : float - time left for the start-up transient [s]
    """
    period = 1.0 / frequency
    available = (n_samples - 1) * dt - settle_time
    periods = math.floor(available / period + 1e-9)
    if periods < 1:
        raise ParameterError(
            f"whole_period_window: no whole period of {frequency:g} Hz fits after the "
            f"settling time {settle_time:g} s; simulate at least {settle_time + period:g} s")
    length = round(periods * period / dt)
    return n_samples - length, n_samples, periods


def steady_state_gains(time, road_displacement, outputs: dict, frequency, settle_time: float):
    """Gain of each output: RMS over the last whole road periods / RMS of the road there.

    time : ndarray (n_samples,) - sample times, uniform [s]
    road_displacement : ndarray (n_cases, n_samples) - road input [m]
    outputs : dict - name -> ndarray (n_cases, n_samples) of that output [its unit]
    frequency : array_like (n_cases,) - road frequency of each case [Hz]
    settle_time : float - start-up time left out [s]
    returns : (gains, periods) - dict name -> (n_cases,) [output unit / m], and the number of
        whole periods used per case [-]
    """
    dt = float(time[1] - time[0])
    frequency = np.asarray(frequency, dtype=float).reshape(-1)
    gains = {name: np.empty(frequency.size) for name in outputs}
    periods = np.empty(frequency.size, dtype=int)
    for i, f in enumerate(frequency):
        start, stop, periods[i] = whole_period_window(time.size, dt, f, settle_time)
        road_rms = np.sqrt(np.mean(road_displacement[i, start:stop] ** 2))
        for name, history in outputs.items():
            gains[name][i] = np.sqrt(np.mean(history[i, start:stop] ** 2)) / road_rms
    return gains, periods


def steady_state_mean(time, history, frequency, settle_time: float) -> np.ndarray:
    """Mean of a history over the same last whole road periods as ``steady_state_gains``.

    time : ndarray (n_samples,) - sample times, uniform [s]
    history : ndarray (n_cases, n_samples) - the signal [its unit]
    frequency : array_like (n_cases,) - road frequency of each case [Hz]
    settle_time : float - start-up time left out [s]
    returns : ndarray (n_cases,) - the mean per case [unit of the history]
    """
    dt = float(time[1] - time[0])
    frequency = np.asarray(frequency, dtype=float).reshape(-1)
    out = np.empty(frequency.size)
    for i, f in enumerate(frequency):
        start, stop, _ = whole_period_window(time.size, dt, f, settle_time)
        out[i] = np.mean(history[i, start:stop])
    return out


@dataclass(frozen=True)
class FrequencyResponse:
    """Steady-state sine gains of one law over frequency and amplitude.

    frequency : ndarray (F,) - road frequencies [Hz]
    amplitude : ndarray (A,) - road amplitudes [m]
    gains : dict - output name -> ndarray (A, F) of gains [see GAIN_UNITS]
    periods : ndarray (F,) - whole road periods averaged per frequency [-]
    label : str - the law, for legends [-]
    mean_deflection : ndarray (A, F) or None - mean suspension deflection over the same
        window divided by the road amplitude (0 for a linear car; an on-off law may settle
        on a solution offset from the neutral position, which the travel gain includes) [m/m]
    """

    frequency: np.ndarray
    amplitude: np.ndarray
    gains: dict
    periods: np.ndarray
    label: str
    mean_deflection: np.ndarray | None = None

    def amplitude_spread(self) -> dict[str, float]:
        """Largest relative spread of each gain over the amplitudes, max over frequencies of
        (max - min) / mean [-]; 0 for a homogeneous law."""
        return {name: float(np.max((g.max(axis=0) - g.min(axis=0)) / g.mean(axis=0)))
                for name, g in self.gains.items()}


def frequency_response(car: QuarterCar, damper, controller, frequencies=None, amplitudes=(0.01,),
                       *, settle_time: float = 10.0, window: float = 10.0, dt: float = 5e-4,
                       label: str = "") -> FrequencyResponse:
    """Steady-state gains of a car with a damper and law to road sines, in one batch.

    The batch is Sine(amplitude=(A, 1), frequency=(1, F)); the car starts at rest (the sine
    starts at zero height), runs ``settle_time`` + ``window`` seconds and the gains are taken
    over the last whole periods (``steady_state_gains``).

    car : QuarterCar - the vehicle (scalar parameters)
    damper : Damper - the damper
    controller : Controller - the law
    frequencies : array_like or None - road frequencies; None: 40 log-spaced, 0.5-20 Hz [Hz]
    amplitudes : array_like - road amplitudes [m]
    settle_time : float - time left for the start-up transient [s]
    window : float - time over which the gains are averaged (whole periods within it, at
        least one period of the lowest frequency) [s]
    dt : float - simulation step [s]
    label : str - name of the law for legends [-]
    """
    frequency = sine_frequencies() if frequencies is None else np.asarray(
        check_number("frequency_response", "frequencies", frequencies, "positive", "Hz"),
        dtype=float).reshape(-1)
    amplitude = np.asarray(check_number("frequency_response", "amplitudes", amplitudes,
                                        "positive", "m"), dtype=float).reshape(-1)
    settle_time = check_number("frequency_response", "settle_time", settle_time,
                               "non_negative", "s")
    window = check_number("frequency_response", "window", window, "positive", "s")
    window = max(window, 1.0 / frequency.min())
    duration = math.ceil((settle_time + window) / dt - 1e-9) * dt
    road = roads.Sine(amplitude=amplitude[:, None], frequency=frequency[None, :])
    result = simulate(car, damper, controller, road, duration=duration, dt=dt,
                      signals=["road_displacement", *OUTPUTS], comfort_weighting=None)
    cases = np.broadcast_to(frequency[None, :], (amplitude.size, frequency.size)).reshape(-1)
    gains, periods = steady_state_gains(result.time, result["road_displacement"],
                                        {name: result[name] for name in OUTPUTS}, cases,
                                        settle_time)
    offset = steady_state_mean(result.time, result["suspension_deflection"], cases, settle_time)
    shape = (amplitude.size, frequency.size)
    return FrequencyResponse(frequency, amplitude,
                             {name: g.reshape(shape) for name, g in gains.items()},
                             periods.reshape(shape)[0], label or type(controller).__name__,
                             offset.reshape(shape) / amplitude[:, None])


def analytic_gains(car: QuarterCar, damping: float, frequencies) -> dict[str, np.ndarray]:
    """|H(f)| of a linear quarter car for the outputs of the frequency study.

    car : QuarterCar - the vehicle (scalar parameters)
    damping : float - suspension damping coefficient [N s/m]
    frequencies : array_like - frequencies [Hz]
    returns : dict - output name -> |H| over ``frequencies`` [see GAIN_UNITS]
    """
    response = transmissibility(car, damping, frequencies)
    return {name: np.abs(response[name]) for name in OUTPUTS}


def seed_law_responses(car: QuarterCar, c_min: float, c_max: float, frequencies=None,
                       amplitudes=(0.01,), *, settle_time: float = 10.0, window: float = 10.0,
                       dt: float = 5e-4) -> dict:
    """Passive (linear, c_max) and semi-active (the seed's law on a TwoState damper) sine gains,
    and the analytic gains of the linear car at c_max and at c_min.

    car : QuarterCar - the vehicle
    c_min : float - soft damping of the semi-active damper [N s/m]
    c_max : float - firm damping, also the passive damper's [N s/m]
    frequencies, amplitudes, settle_time, window, dt : see ``frequency_response``
    returns : dict - "passive", "semi_active" (FrequencyResponse), "analytic_firm",
        "analytic_soft" (dicts of |H|)
    """
    common = {"frequencies": frequencies, "amplitudes": amplitudes, "settle_time": settle_time,
                  "window": window, "dt": dt}
    passive = frequency_response(car, dampers.Linear(c_max), control.Passive(),
                                 label=f"passive (c = {c_max:g} N s/m)", **common)
    semi = frequency_response(car, dampers.TwoState(c_min=c_min, c_max=c_max),
                              control.SignSwitching(),
                              label=f"semi-active, seed law ({c_min:g}/{c_max:g} N s/m)",
                              **common)
    return {"passive": passive, "semi_active": semi,
            "analytic_firm": analytic_gains(car, c_max, passive.frequency),
            "analytic_soft": analytic_gains(car, c_min, passive.frequency)}


def runs_of_true(mask) -> list[tuple[int, int]]:
    """First and last index of every maximal run of True in ``mask`` (1-D bool array_like)."""
    flags = np.concatenate([[False], np.asarray(mask, dtype=bool), [False]])
    edges = np.flatnonzero(np.diff(flags.astype(int)))
    return [(int(a), int(b) - 1) for a, b in zip(edges[::2], edges[1::2])]


def intervals(frequency, mask) -> list[tuple[float, float]]:
    """Contiguous runs of True in ``mask`` as (first, last) frequencies [Hz].

    frequency : array_like (F,) - increasing frequencies [Hz]
    mask : array_like of bool (F,) - the condition at each frequency [-]
    """
    frequency = np.asarray(frequency, dtype=float)
    return [(float(frequency[a]), float(frequency[b])) for a, b in runs_of_true(mask)]


def spectral_rms(car: QuarterCar, damping: float, gd_n0: float, speed: float,
                 band=iso8608.DEFAULT_BAND, points: int = 20000) -> dict[str, float]:
    """Exact stationary RMS responses of a LINEAR car on an ISO 8608 road (w = 2).

    sigma^2 = integral over the road's temporal band [n_low v, n_high v] of |H(f)|^2 Gq(f) df,
    with Gq(f) = Gd(n0) n0^2 v / f^2, the one-sided road PSD at speed v, and, for a_w, |H|
    times the ISO 2631-1 Wk weighting (trapezoidal rule on ``points`` log-spaced frequencies).

    car : QuarterCar - the vehicle (scalar parameters)
    damping : float - suspension damping coefficient [N s/m]
    gd_n0 : float - road PSD level Gd(n0) [m^3]
    speed : float - travel speed [m/s]
    band : tuple of 2 floats - spatial band of the road (n_low, n_high) [cycles/m]
    points : int - integration points [-]
    returns : dict - "weighted_body_acceleration_rms" [m/s^2], "body_acceleration_rms"
        [m/s^2], "dynamic_tyre_load_ratio" [-], "suspension_deflection_rms" [m]
    """
    n_low, n_high = iso8608.check_band("spectral_rms", band)
    speed = check_number("spectral_rms", "speed", speed, "positive", "m/s")
    gd_n0 = check_number("spectral_rms", "gd_n0", gd_n0, "positive", "m^3")
    f = np.geomspace(n_low * speed, n_high * speed, int(points))
    road_psd = gd_n0 * iso8608.REFERENCE_FREQUENCY**2 * speed / f**2
    response = transmissibility(car, damping, f)

    def rms(gain):
        return float(np.sqrt(np.trapezoid(np.abs(gain) ** 2 * road_psd, f)))

    weighting = metrics.weighting_response("Wk", f)
    return {"weighted_body_acceleration_rms": rms(response["body_acceleration"] * weighting),
            "body_acceleration_rms": rms(response["body_acceleration"]),
            "dynamic_tyre_load_ratio": rms(response["tyre_force"]) / float(car.static_tyre_load),
            "suspension_deflection_rms": rms(response["suspension_deflection"])}


def seed_law_findings(responses: dict) -> dict:
    """What ``seed_law_responses`` shows: the passive gains' largest deviation from the
    analytic |H| [-], the amplitude spreads [-], the fewest road periods averaged [-], and per
    output the gains at the middle amplitude, the semi-active / passive ratio [-], the
    frequency ranges where the seed's law is better or worse [Hz] and its best and worst ratio
    with their frequencies [-, Hz]."""
    passive, semi = responses["passive"], responses["semi_active"]
    middle = passive.amplitude.size // 2
    f = passive.frequency
    out = {"frequency": f, "amplitudes": passive.amplitude,
           "passive_vs_analytic_max_deviation": {
               name: float(np.max(np.abs(passive.gains[name] / responses["analytic_firm"][name]
                                         - 1.0))) for name in OUTPUTS},
           "semi_active_amplitude_spread": semi.amplitude_spread(),
           "passive_amplitude_spread": passive.amplitude_spread(),
           "periods_averaged_min": int(passive.periods.min())}
    for name in OUTPUTS:
        ratio = semi.gains[name][middle] / passive.gains[name][middle]
        out[name] = {"gain_passive": passive.gains[name][middle],
                     "gain_semi_active": semi.gains[name][middle], "ratio": ratio,
                     "semi_active_better": intervals(f, ratio < 1.0),
                     "semi_active_worse": intervals(f, ratio > 1.0),
                     "best_ratio": float(ratio.min()),
                     "best_ratio_frequency": float(f[int(np.argmin(ratio))]),
                     "worst_ratio": float(ratio.max()),
                     "worst_ratio_frequency": float(f[int(np.argmax(ratio))])}
    return out
