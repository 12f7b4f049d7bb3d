"""ISO 2631-1 whole-body vibration metrics and quarter-car suspension indices.

Pure functions on numpy arrays in SI units. A signal is 1-D (time) or 2-D (case, time); every
reduction works along the last (time) axis like numpy's: a scalar for 1-D, shape (n_case,) for
2-D. Weightings follow ISO 2631-1:1997 Annex A: "Wk" (vertical), "Wd" (horizontal), "We"
(rotational: roll, pitch and yaw on the seat), "Wf" (motion sickness); ``weighting=None`` means
unweighted. ``weighting_response`` is the analogue response, ``weighting_sos`` its digital
filter, ``sos_step`` that filter sample by sample. ``COMFORT_FACTORS``, ``vibration_total_value``
and ``seat_comfort`` combine the seat's vertical acceleration with the body's pitch and roll
(half or full car) into the ISO 2631-1 vibration total value.
"""

from __future__ import annotations

import functools
import math
import types
from collections import namedtuple
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
from numba import njit
from scipy import optimize
from scipy import signal as sps

from ._validation import broadcast_shape, check_choice, check_number, closest_choice
from .exceptions import ParameterError


# Annex A corner frequencies f1..f4 [Hz] and Q4 [-], the upward step (f5, Q5, f6, Q6) or None,
# and the band (lowest, highest frequency) the weighting is defined for [Hz].
_Weighting = namedtuple("_Weighting", "f1 f2 f3 f4 q4 step band")
_WEIGHTINGS = {
    "Wk": _Weighting(0.4, 100.0, 12.5, 12.5, 0.63, (2.37, 0.91, 3.35, 0.91), (0.5, 80.0)),
    "Wd": _Weighting(0.4, 100.0, 2.0, 2.0, 0.63, None, (0.5, 80.0)),
    "We": _Weighting(0.4, 100.0, 1.0, 1.0, 0.63, None, (0.5, 80.0)),
    "Wf": _Weighting(0.08, 0.63, math.inf, 0.25, 0.86, (0.0625, 0.80, 0.10, 0.80), (0.1, 0.5)),
}
WEIGHTINGS = tuple(_WEIGHTINGS)
"""Names of the available frequency weightings."""

_SAMPLES_PER_TOP_PERIOD = 2.5  # sample_rate >= 2.5 x the top band frequency
_PHASE_WEIGHT = 0.1  # weight of phase [rad] against log-magnitude [Np] in the filter fit
_POLE_CAP = 20.0  # fitted prototype poles stay below 20 x sample_rate [rad/s]

_COMFORT_BANDS = (
    (0.0, 0.315, "not uncomfortable"),
    (0.315, 0.63, "a little uncomfortable"),
    (0.5, 1.0, "fairly uncomfortable"),
    (0.8, 1.6, "uncomfortable"),
    (1.25, 2.5, "very uncomfortable"),
    (2.0, math.inf, "extremely uncomfortable"),
)


# --- Weighting filters ---------------------------------------------------------------------------


def _quadratic(frequency, quality):
    """Coefficients of 1 + s/(Q w) + (s/w)^2 in s, highest power first; w [rad/s], Q [-]."""
    return np.array([1.0 / frequency**2, 1.0 / (quality * frequency), 1.0])


def _flat_sections(p: _Weighting, warp):
    """Hh and Hs (both flat above their corners) as (numerator, denominator) pairs in s; ``warp``
    maps each corner [rad/s] to the one used (identity for the analogue filter)."""
    w1 = warp(2 * math.pi * p.f1)
    sections = [(np.array([1.0 / w1**2, 0.0, 0.0]), _quadratic(w1, math.sqrt(0.5)))]
    if p.step is not None:
        f5, q5, f6, q6 = p.step
        numerator = (f5 / f6) ** 2 * _quadratic(warp(2 * math.pi * f5), q5)
        sections.append((numerator, _quadratic(warp(2 * math.pi * f6), q6)))
    return sections


def _sloped_sections(p: _Weighting):
    """Ht and Hl (both falling at high frequency) as (numerator, denominator) pairs in s."""
    w3, w4 = 2 * math.pi * p.f3, 2 * math.pi * p.f4
    transition = (np.array([1.0 / w3, 1.0]), _quadratic(w4, p.q4))
    low_pass = (np.array([1.0]), _quadratic(2 * math.pi * p.f2, math.sqrt(0.5)))
    return [transition, low_pass]


def _response(sections, s):
    """Product of the sections' rational functions at the complex frequencies ``s`` [rad/s]."""
    result = np.ones_like(s)
    for numerator, denominator in sections:
        result = result * np.polyval(numerator, s) / np.polyval(denominator, s)
    return result


def _weighting_name(owner: str, weighting) -> str:
    folded = {name.casefold(): name for name in WEIGHTINGS}
    close = folded.get(weighting.casefold()) if isinstance(weighting, str) else None
    if close is not None and weighting != close:
        raise ParameterError(
            f"{owner}: `weighting`={weighting!r} is not one of {list(WEIGHTINGS)} (names are "
            f"case-sensitive); did you mean {close!r}?")
    return check_choice(owner, "weighting", weighting, WEIGHTINGS)


def _analogue(p: _Weighting, frequency):
    sections = _flat_sections(p, lambda w: w) + _sloped_sections(p)
    return _response(sections, 2j * math.pi * frequency)


def weighting_response(weighting: str, frequency) -> np.ndarray:
    """Exact analogue frequency response of an ISO 2631-1 Annex A weighting, Hh Hl Ht Hs.

    weighting : str - "Wk", "Wd", "We" or "Wf" [-]
    frequency : float or array_like - frequencies, >= 0 [Hz]
    returns : complex ndarray, same shape as ``frequency`` - the weighting W(j 2 pi f) [-]
    """
    p = _WEIGHTINGS[_weighting_name("weighting_response", weighting)]
    frequency = check_number("weighting_response", "frequency", frequency, "non_negative", "Hz")
    return np.asarray(_analogue(p, np.asarray(frequency, dtype=float)))


@functools.lru_cache(maxsize=64)
def _design(name: str, sample_rate: float) -> np.ndarray:
    p = _WEIGHTINGS[name]
    low, high = p.band
    frequency = np.geomspace(low / 5, min(0.45 * sample_rate, 5 * high), 400)
    # Through the bilinear map the digital response at f is the prototype's at s_digital.
    s_digital = 2j * sample_rate * np.tan(math.pi * frequency / sample_rate)
    flat = _flat_sections(p, lambda w: 2 * sample_rate * math.tan(w / (2 * sample_rate)))
    fixed = _response(flat, s_digital)
    target = _analogue(p, frequency)

    def fitted(x):
        corners = np.exp(x[:8])  # (w_zero, Q_zero, w_pole, Q_pole) of each section
        return [(_quadratic(*corners[i:i + 2]), _quadratic(*corners[i + 2:i + 4])) for i in (0, 4)]

    def residual(x):
        log_ratio = np.log(fixed * _response(fitted(x), s_digital) * np.exp(x[8]) / target)
        phase = np.unwrap(log_ratio.imag) - 2 * math.pi * frequency * x[9] / sample_rate
        return np.concatenate([log_ratio.real, _PHASE_WEIGHT * phase])

    # Start from the matched-z design: poles and zeros z = exp(s T), zeros at infinity -> z = 0,
    # written as prototype roots 2 fs tanh(s / (2 fs)) (the inverse bilinear map of exp(s T)).
    start = []
    for numerator, denominator in _sloped_sections(p):
        for roots in (np.roots(numerator), np.roots(denominator)):
            mapped = 2 * sample_rate * np.tanh(roots.astype(complex) / (2 * sample_rate))
            first, second = np.append(mapped, [-2.0 * sample_rate] * (2 - len(roots)))
            corner = math.sqrt((first * second).real)  # 1 + s/(Q w) + (s/w)^2 from its roots
            start += [math.log(corner), math.log(corner / -(first + second).real)]
    # Capping the pole frequencies of the prototypes keeps the fit out of a basin where a pole
    # pair parks at Nyquist (it found 1.5 % errors near 230 Hz without the cap).
    upper = np.full(10, np.inf)
    upper[[2, 6]] = math.log(_POLE_CAP * sample_rate)
    start = np.minimum(start + [0.0, 1.0], upper - 1e-9)
    with np.errstate(all="ignore"):
        x = optimize.least_squares(residual, start, bounds=(-np.inf, upper), method="trf",
                                   xtol=1e-8, ftol=1e-8, max_nfev=200).x
        sections = flat + fitted(x)  # a zero pushed to infinity underflows to a 0 coefficient
    rows = []
    for numerator, denominator in sections:
        b, a = sps.bilinear(numerator, denominator, fs=sample_rate)
        rows.append(np.concatenate([b, a]) / a[0])
    sos = np.ascontiguousarray(rows, dtype=float)
    sos[0, :3] *= math.exp(x[8])
    sos.setflags(write=False)
    return sos


def _sample_rate(owner: str, sample_rate) -> float:
    value = check_number(owner, "sample_rate", sample_rate, "positive", "Hz")
    if not isinstance(value, float):
        raise ParameterError(f"{owner}: `sample_rate` is an array: give one sample rate in Hz "
                             "(split cases sampled at different rates into separate calls)")
    return value


def _sos(owner: str, weighting, sample_rate: float) -> np.ndarray:
    name = _weighting_name(owner, weighting)
    top = _WEIGHTINGS[name].band[1]
    minimum = _SAMPLES_PER_TOP_PERIOD * top
    if sample_rate < minimum:
        raise ParameterError(
            f"{owner}: `sample_rate`={sample_rate!r} Hz is too low for weighting {name!r}: its "
            f"band reaches {top} Hz, which needs sample_rate >= {minimum} Hz "
            f"({_SAMPLES_PER_TOP_PERIOD} samples per period of {top} Hz); record or simulate "
            f"with a time step <= {1 / minimum:.6g} s")
    return _design(name, sample_rate)


def weighting_sos(weighting: str, sample_rate: float) -> np.ndarray:
    """Digital filter realising an ISO 2631-1 weighting, as scipy second-order sections.

    Design: Hh and Hs (flat above their corners) by the bilinear transform with each corner
    frequency pre-warped (the Hs gain keeps its exact value at 0 Hz). Ht and Hl, whose slopes
    the bilinear map would warp and whose 100 Hz corner may sit at or above Nyquist, become two
    bilinear-mapped biquads whose prototype corner frequencies and quality factors (positive, so
    every pole and zero stays inside the unit circle) and gain are fitted on the digital
    frequency axis, starting from the matched-z design: a bounded least-squares fit of the
    log-magnitude error of the whole cascade against ``weighting_response``, plus 0.1 x its
    phase error after a free constant time shift, on 400 log-spaced points from band_low / 5 to
    min(0.45 sample_rate, 5 band_high). Measured over the band: magnitude within 0.35 % for Wk,
    Wd and We at every rate from 200 Hz up (0.16 % at 200 Hz, 0.1 % at 1 kHz), within 1.4 % for Wf
    (ISO 8041-1 allows +12 % / -11 %); phase within 4.2 degrees (Wf: 6) of the analogue phase
    advanced by a constant 0.75 to 1.7 samples, a time shift that changes none of the metrics.
    Designs are cached per (weighting, sample_rate).

    Rule: sample_rate >= 2.5 x the top of the band, i.e. 200 Hz for Wk, Wd and We (0.5-80 Hz) and
    1.25 Hz for Wf (0.1-0.5 Hz); lower rates raise ParameterError.

    weighting : str - "Wk", "Wd", "We" or "Wf" [-]
    sample_rate : float - sample rate of the signal to weight [Hz]
    returns : float64 ndarray, shape (n_sections, 6) - rows [b0, b1, b2, 1, a1, a2]
    """
    return _sos("weighting_sos", weighting, _sample_rate("weighting_sos", sample_rate)).copy()


@njit(cache=True)
def sos_step(sos, state, x):
    """Advance a direct-form-II-transposed cascade of second-order sections by one sample.

    Same arithmetic as ``scipy.signal.sosfilt``; a zero ``state`` is a filter at rest.

    sos : float64 ndarray, shape (n_sections, 6) - sections, for example from ``weighting_sos`` [-]
    state : float64 ndarray, shape (n_sections, 2) - filter memory, updated in place [input unit]
    x : float - input sample [input unit]
    returns : float - output sample [input unit]
    """
    y = x
    for i in range(sos.shape[0]):
        out = sos[i, 0] * y + state[i, 0]
        state[i, 0] = sos[i, 1] * y - sos[i, 4] * out + state[i, 1]
        state[i, 1] = sos[i, 2] * y - sos[i, 5] * out
        y = out
    return y


# --- ISO 2631-1 metrics --------------------------------------------------------------------------


def _signal(owner: str, value, name: str = "signal", unit: str = "m/s^2") -> np.ndarray:
    array = check_number(owner, name, value, "finite", unit)
    if np.ndim(array) not in (1, 2):
        raise ParameterError(f"{owner}: `{name}` has {np.ndim(array)} dimensions: give a 1-D "
                             "time history or a 2-D (case, time) array")
    return array


def _weighted(owner: str, signal, sample_rate, weighting):
    x = _signal(owner, signal)
    rate = _sample_rate(owner, sample_rate)
    if weighting is None:
        return np.array(x), rate
    return sps.sosfilt(np.array(_sos(owner, weighting, rate)), x, axis=-1), rate


def _rms(x):
    return np.sqrt(np.mean(x**2, axis=-1))


def _peak(x):
    return np.max(np.abs(x), axis=-1)


def weight(signal, sample_rate: float, weighting: str | None = "Wk") -> np.ndarray:
    """Frequency-weighted time history (filter at rest at the first sample).

    signal : array_like, 1-D or 2-D (case, time) - acceleration [m/s^2]
    sample_rate : float - sample rate [Hz]
    weighting : str or None - "Wk", "Wd", "We", "Wf", or None for no weighting [-]
    returns : ndarray, same shape - weighted acceleration [m/s^2]
    """
    return _weighted("weight", signal, sample_rate, weighting)[0]


def rms(signal):
    """Root mean square along the last axis.

    signal : array_like, 1-D or 2-D (case, time) - any time history [its unit]
    returns : float or ndarray (n_case,) - RMS [unit of the signal]
    """
    return _rms(_signal("rms", signal, unit=""))


def peak(signal):
    """Largest absolute value along the last axis.

    signal : array_like, 1-D or 2-D (case, time) - any time history [its unit]
    returns : float or ndarray (n_case,) - peak [unit of the signal]
    """
    return _peak(_signal("peak", signal, unit=""))


def weighted_rms(signal, sample_rate: float, weighting: str | None = "Wk"):
    """Weighted RMS acceleration a_w of ISO 2631-1 (basic method), over the whole record.

    signal : array_like, 1-D or 2-D (case, time) - acceleration [m/s^2]
    sample_rate : float - sample rate [Hz]
    weighting : str or None - "Wk", "Wd", "We", "Wf", or None for no weighting [-]
    returns : float or ndarray (n_case,) - a_w [m/s^2]
    """
    return _rms(_weighted("weighted_rms", signal, sample_rate, weighting)[0])


def _running_rms(owner, x, sample_rate, integration_time, averaging):
    tau = check_number(owner, "integration_time", integration_time, "positive", "s")
    averaging = check_choice(owner, "averaging", averaging, ("linear", "exponential"))
    if tau * sample_rate < 1:
        raise ParameterError(
            f"{owner}: `integration_time`={tau!r} s is shorter than one sample (1/{sample_rate:g}"
            f" Hz): use integration_time >= {1 / sample_rate:.6g} s")
    squares = x**2
    if averaging == "linear":
        window = round(tau * sample_rate)
        total = np.cumsum(squares, axis=-1)
        moving = total.copy()
        moving[..., window:] -= total[..., :-window]
        mean = moving / window
    else:
        decay = math.exp(-1.0 / (tau * sample_rate))
        mean = sps.lfilter([1.0 - decay], [1.0, -decay], squares, axis=-1)
    return np.sqrt(np.maximum(mean, 0.0))


def running_rms(signal, sample_rate: float, weighting: str | None = "Wk",
                integration_time: float = 1.0, averaging: str = "linear") -> np.ndarray:
    """Running RMS of the weighted acceleration, ISO 2631-1 clause 6.3.1.

    ``averaging="linear"`` (default) is the standard's eq. (2): the mean square over the last
    round(integration_time x sample_rate) samples; ``"exponential"`` is its eq. (3), the mean
    square with weight exp(-(t0 - t) / integration_time), discretised exactly per sample. The
    signal counts as zero before its first sample, so the first integration_time ramps up.

    signal : array_like, 1-D or 2-D (case, time) - acceleration [m/s^2]
    sample_rate : float - sample rate [Hz]
    weighting : str or None - "Wk", "Wd", "We", "Wf", or None for no weighting [-]
    integration_time : float - integration time tau, 1 s in the standard [s]
    averaging : str - "linear" or "exponential" [-]
    returns : ndarray, same shape as ``signal`` - running RMS [m/s^2]
    """
    x, rate = _weighted("running_rms", signal, sample_rate, weighting)
    return _running_rms("running_rms", x, rate, integration_time, averaging)


def _mtvv(owner, x, sample_rate, integration_time, averaging):
    running = _running_rms(owner, x, sample_rate, integration_time, averaging)
    duration = x.shape[-1] / sample_rate
    if duration < integration_time:
        raise ParameterError(
            f"{owner}: `signal` lasts {duration:g} s, less than `integration_time`="
            f"{integration_time!r} s, so no running RMS covers a full window: give a longer "
            "record or a shorter integration_time")
    return np.max(running, axis=-1)


def mtvv(signal, sample_rate: float, weighting: str | None = "Wk",
         integration_time: float = 1.0, averaging: str = "linear"):
    """Maximum transient vibration value: the largest ``running_rms``, ISO 2631-1 eq. (4).

    signal : array_like, 1-D or 2-D (case, time), lasting at least ``integration_time`` -
        acceleration [m/s^2]
    sample_rate : float - sample rate [Hz]
    weighting : str or None - "Wk", "Wd", "We", "Wf", or None for no weighting [-]
    integration_time : float - integration time tau [s]
    averaging : str - "linear" or "exponential" (see ``running_rms``) [-]
    returns : float or ndarray (n_case,) - MTVV [m/s^2]
    """
    x, rate = _weighted("mtvv", signal, sample_rate, weighting)
    return _mtvv("mtvv", x, rate, integration_time, averaging)


def _vdv(x, sample_rate):
    return (np.sum(x**4, axis=-1) / sample_rate) ** 0.25


def vdv(signal, sample_rate: float, weighting: str | None = "Wk"):
    """Vibration dose value (integral of a_w^4 dt)^(1/4), ISO 2631-1 eq. (5), rectangle rule.

    signal : array_like, 1-D or 2-D (case, time) - acceleration [m/s^2]
    sample_rate : float - sample rate [Hz]
    weighting : str or None - "Wk", "Wd", "We", "Wf", or None for no weighting [-]
    returns : float or ndarray (n_case,) - VDV [m/s^1.75]
    """
    x, rate = _weighted("vdv", signal, sample_rate, weighting)
    return _vdv(x, rate)


def crest_factor(signal, sample_rate: float, weighting: str | None = "Wk"):
    """Crest factor: peak over RMS of the weighted acceleration (NaN for an all-zero signal).

    signal : array_like, 1-D or 2-D (case, time) - acceleration [m/s^2]
    sample_rate : float - sample rate [Hz]
    weighting : str or None - "Wk", "Wd", "We", "Wf", or None for no weighting [-]
    returns : float or ndarray (n_case,) - crest factor [-]
    """
    x, _ = _weighted("crest_factor", signal, sample_rate, weighting)
    with np.errstate(invalid="ignore"):
        return _peak(x) / _rms(x)


@dataclass(frozen=True)
class BasicMethodCheck:
    """Whether the basic method (a_w alone) of ISO 2631-1 clause 6.2 suffices for a record.

    crest_factor : float or ndarray - peak / a_w; the basic method holds up to 9 [-]
    mtvv_ratio : float or ndarray - MTVV / a_w; additional methods advised above 1.5 [-]
    vdv_ratio : float or ndarray - VDV / (a_w T^(1/4)); additional methods advised above 1.75 [-]
    suffices : bool or ndarray of bool - all three within their limits [-]
    """

    crest_factor: float | np.ndarray
    mtvv_ratio: float | np.ndarray
    vdv_ratio: float | np.ndarray
    suffices: bool | np.ndarray


def basic_method_check(signal, sample_rate: float, weighting: str | None = "Wk",
                       integration_time: float = 1.0) -> BasicMethodCheck:
    """Check the ISO 2631-1 limits of the basic evaluation method (MTVV with linear averaging).

    signal : array_like, 1-D or 2-D (case, time), lasting at least ``integration_time`` -
        acceleration [m/s^2]
    sample_rate : float - sample rate [Hz]
    weighting : str or None - "Wk", "Wd", "We", "Wf", or None for no weighting [-]
    integration_time : float - running RMS integration time [s]
    returns : BasicMethodCheck - the three ratios and the verdict
    """
    x, rate = _weighted("basic_method_check", signal, sample_rate, weighting)
    a_w = _rms(x)
    maximum = _mtvv("basic_method_check", x, rate, integration_time, "linear")
    with np.errstate(invalid="ignore"):
        crest = _peak(x) / a_w
        mtvv_ratio = maximum / a_w
        vdv_ratio = _vdv(x, rate) / (a_w * (x.shape[-1] / rate) ** 0.25)
    suffices = (crest <= 9.0) & (mtvv_ratio <= 1.5) & (vdv_ratio <= 1.75)
    return BasicMethodCheck(crest, mtvv_ratio, vdv_ratio, suffices)


def comfort_reaction(a_w: float) -> tuple[str, ...]:
    """Likely reactions to a weighted RMS acceleration in public transport, ISO 2631-1 Annex C.

    The bands overlap on purpose, so a value can match two labels; each band is taken as
    [lower, upper): 0.63 m/s^2 is "fairly uncomfortable" only.

    a_w : float - weighted RMS acceleration, >= 0 [m/s^2]
    returns : tuple of str - the matching labels, from mildest to strongest
    """
    value = check_number("comfort_reaction", "a_w", a_w, "non_negative", "m/s^2")
    if not isinstance(value, float):
        raise ParameterError("comfort_reaction: `a_w` is an array: give one value in m/s^2 "
                             "(for a batch: [comfort_reaction(a) for a in a_w])")
    return tuple(label for low, high, label in _COMFORT_BANDS if low <= value < high)


COMFORT_FACTORS = types.MappingProxyType({
    "x": 1.0, "y": 1.0, "z": 1.0, "roll": 0.63, "pitch": 0.4, "yaw": 0.2})
"""Multiplying factors k of ISO 2631-1:1997 clause 8.2 (Table 1) for the comfort of a seated
person, measured on the seat surface: translational x, y, z (weighted with Wd, Wd, Wk) 1, 1, 1
[-]; rotational roll (rx), pitch (ry) and yaw (rz), all weighted with We, 0.63, 0.4, 0.2
[m/rad], so that k a_w of an angular acceleration [rad/s^2] is in m/s^2. Read-only."""

_AXIS_UNITS = {"x": "m/s^2", "y": "m/s^2", "z": "m/s^2",
               "roll": "rad/s^2", "pitch": "rad/s^2", "yaw": "rad/s^2"}


def vibration_total_value(components):
    """Vibration total value a_v = sqrt(sum_i (k_i a_w,i)^2), ISO 2631-1 eq. (9), with the
    comfort factors k_i of ``COMFORT_FACTORS``.

    components : mapping {axis: a_w} - the weighted r.m.s. of each axis measured, keyed by a
        name of ``COMFORT_FACTORS`` ("x", "y", "z", "roll", "pitch", "yaw"); each a_w is a float
        or an array (one per case; the arrays broadcast together), >= 0 [m/s^2 for x, y, z;
        rad/s^2 for roll, pitch, yaw]
    returns : float or ndarray (broadcast shape of the a_w) - a_v [m/s^2]
    """
    owner = "vibration_total_value"
    valid = list(COMFORT_FACTORS)
    if not isinstance(components, Mapping) or not components:
        raise ParameterError(
            f"{owner}: `components`={components!r} is not a non-empty mapping: give "
            f"{{axis: weighted r.m.s.}} with axes among {valid}, e.g. {{'z': 0.4, 'pitch': 0.1}}")
    values = {}
    for axis, value in components.items():
        if axis not in COMFORT_FACTORS:
            close = closest_choice(axis, valid) if isinstance(axis, str) else None
            hint = f"; did you mean {close!r}?" if close else ""
            raise ParameterError(
                f"{owner}: `components` has the axis {axis!r}, which is not one of {valid}"
                f"{hint} (name each weighted r.m.s. by its axis)")
        values[axis] = check_number(
            owner, f"components[{axis!r}]", value, "non_negative", _AXIS_UNITS[axis],
            fix="a weighted r.m.s. is never negative: give weighted_rms(...) of that axis")
    broadcast_shape(owner, "the values of `components`",
                    {f"components[{axis!r}]": np.shape(v) for axis, v in values.items()})
    total = sum((COMFORT_FACTORS[axis] * np.asarray(v)) ** 2 for axis, v in values.items())
    result = np.sqrt(total)
    return float(result) if result.ndim == 0 else result


@dataclass(frozen=True)
class SeatComfort:
    """ISO 2631-1 comfort of a seated occupant from the vertical seat acceleration and the body's
    pitch and roll (a half or a full car).

    vertical_rms : float or ndarray (n_case,) - Wk-weighted r.m.s. of the vertical [m/s^2]
    pitch_rms : float, ndarray (n_case,) or None - We-weighted r.m.s. of the pitch angular
        acceleration, None when not given [rad/s^2]
    roll_rms : float, ndarray (n_case,) or None - We-weighted r.m.s. of the roll angular
        acceleration, None when not given [rad/s^2]
    vertical_vdv : float or ndarray (n_case,) - Wk-weighted VDV of the vertical [m/s^1.75]
    total_value : float or ndarray (n_case,) - vibration total value of the axes given, eq. (9)
        with ``COMFORT_FACTORS`` (z 1, pitch 0.4 m/rad, roll 0.63 m/rad) [m/s^2]
    """

    vertical_rms: float | np.ndarray
    pitch_rms: float | np.ndarray | None
    roll_rms: float | np.ndarray | None
    vertical_vdv: float | np.ndarray
    total_value: float | np.ndarray


def seat_comfort(vertical, sample_rate: float, *, pitch=None, roll=None) -> SeatComfort:
    """ISO 2631-1 comfort (basic method, whole record) of a seated occupant of a half or full
    car: the vertical seat acceleration weighted with Wk, the body's pitch and roll angular
    accelerations weighted with We, each axis's weighted r.m.s., the vertical VDV and the
    vibration total value ``vibration_total_value`` of the axes given. Window the arrays
    (e.g. drop a warm-up) before calling.

    vertical : array_like, 1-D or 2-D (case, time) - vertical seat acceleration [m/s^2]
    sample_rate : float - sample rate of all three signals, >= 200 Hz [Hz]
    pitch : array_like or None - pitch angular acceleration, same shape as ``vertical``; None
        leaves the axis out [rad/s^2]
    roll : array_like or None - roll angular acceleration, same shape as ``vertical``; None
        leaves the axis out [rad/s^2]
    returns : SeatComfort - r.m.s. per axis, vertical VDV and total value
    """
    owner = "seat_comfort"
    rate = _sample_rate(owner, sample_rate)
    z = _signal(owner, vertical, "vertical", "m/s^2")
    angular = {}
    for name, value in (("pitch", pitch), ("roll", roll)):
        if value is None:
            continue
        x = _signal(owner, value, name, "rad/s^2")
        if x.shape != z.shape:
            raise ParameterError(
                f"{owner}: `{name}` has shape {x.shape} but `vertical` has {z.shape}: give "
                "signals sampled together, with the same cases and samples")
        angular[name] = x
    _sos(owner, "Wk", rate)  # refuse a too low rate naming seat_comfort (Wk and We: 200 Hz)
    a_w = {"z": weighted_rms(z, rate, "Wk")}
    for name, x in angular.items():
        a_w[name] = weighted_rms(x, rate, "We")
    return SeatComfort(a_w["z"], a_w.get("pitch"), a_w.get("roll"), vdv(z, rate, "Wk"),
                       vibration_total_value(a_w))


# --- Suspension indices --------------------------------------------------------------------------


def _per_case(owner: str, name: str, value, x, unit: str):
    """A positive per-case parameter (scalar or one per row of ``x``), shaped to broadcast."""
    array = np.asarray(check_number(owner, name, value, "positive", unit))
    if array.ndim and array.shape != x.shape[:-1]:
        raise ParameterError(f"{owner}: `{name}` has shape {array.shape} but the signal has "
                             f"{x.shape[:-1] or 'no'} cases: give one value or one per case")
    return array[..., None]


def dynamic_tyre_load_ratio(tyre_force, static_load):
    """RMS dynamic tyre load over the static load (road-holding index; 1/3 is a classic limit).

    tyre_force : array_like, 1-D or 2-D (case, time) - dynamic tyre force, + = compression [N]
    static_load : float or array_like (n_case,) - static tyre load, (m_s + m_us) g, > 0 [N]
    returns : float or ndarray (n_case,) - RMS(F_dyn) / F_stat [-]
    """
    force = _signal("dynamic_tyre_load_ratio", tyre_force, "tyre_force", "N")
    load = _per_case("dynamic_tyre_load_ratio", "static_load", static_load, force, "N")
    return _rms(force / load)


def lift_off_share(tyre_force, static_load):
    """Share of samples without tyre contact, F_stat + F_dyn <= 0.

    ``<=`` rather than ``<`` so that models clipping the tyre force at lift-off (total exactly
    zero) count those samples too.

    tyre_force : array_like, 1-D or 2-D (case, time) - dynamic tyre force, + = compression [N]
    static_load : float or array_like (n_case,) - static tyre load, > 0 [N]
    returns : float or ndarray (n_case,) - share of samples, from 0 to 1 [-]
    """
    force = _signal("lift_off_share", tyre_force, "tyre_force", "N")
    load = _per_case("lift_off_share", "static_load", static_load, force, "N")
    return np.mean(load + force <= 0.0, axis=-1)


@dataclass(frozen=True)
class TravelStatistics:
    """Suspension working space used by a record.

    rms : float or ndarray (n_case,) - RMS suspension deflection [m]
    peak : float or ndarray (n_case,) - largest absolute suspension deflection [m]
    """

    rms: float | np.ndarray
    peak: float | np.ndarray


def suspension_travel(deflection) -> TravelStatistics:
    """RMS and peak suspension travel (about 3 x RMS must fit the stroke).

    deflection : array_like, 1-D or 2-D (case, time) - body minus wheel displacement [m]
    returns : TravelStatistics - RMS and peak [m]
    """
    x = _signal("suspension_travel", deflection, "deflection", "m")
    return TravelStatistics(_rms(x), _peak(x))


def travel_beyond_share(deflection, stroke_limit):
    """Share of samples where the suspension travel exceeds the stroke, |deflection| > limit.

    deflection : array_like, 1-D or 2-D (case, time) - suspension deflection [m]
    stroke_limit : float or array_like (n_case,) - allowed travel either way, > 0 [m]
    returns : float or ndarray (n_case,) - share of samples, from 0 to 1 [-]
    """
    x = _signal("travel_beyond_share", deflection, "deflection", "m")
    limit = _per_case("travel_beyond_share", "stroke_limit", stroke_limit, x, "m")
    return np.mean(np.abs(x) > limit, axis=-1)


def jerk_sample(acceleration, previous, sample_rate):
    """One sample of ``jerk`` [m/s^3]: the backward difference (a_k - a_(k-1)) f_s of the
    ``acceleration`` a_k [m/s^2] from the ``previous`` sample a_(k-1) [m/s^2] at the
    ``sample_rate`` f_s [Hz] (floats or arrays). The one definition of the jerk: ``jerk``
    runs it on whole records, each compiled kernel (``jerk_sample_kernel``) on every sample as
    it streams it (0 at the first sample, which has no previous one)."""
    return (acceleration - previous) * sample_rate


jerk_sample_kernel = njit(inline="always")(jerk_sample)
"""``jerk_sample`` compiled, inlined into the kernels."""


def jerk(acceleration, sample_rate: float) -> np.ndarray:
    """Time derivative of an acceleration as the engine streams it (``body_jerk``): the
    backward difference (a_k - a_(k-1)) f_s between samples (``jerk_sample``), 0 at the first
    sample; same length. Used by every solver.

    acceleration : array_like, 1-D or 2-D (case, time), at least 2 samples - acceleration [m/s^2]
    sample_rate : float - sample rate [Hz]
    returns : ndarray, same shape - jerk [m/s^3]
    """
    x = _signal("jerk", acceleration, "acceleration", "m/s^2")
    rate = _sample_rate("jerk", sample_rate)
    if x.shape[-1] < 2:
        raise ParameterError(f"jerk: `acceleration` has {x.shape[-1]} samples along time: give "
                             "at least 2")
    previous = np.concatenate([x[..., :1], x[..., :-1]], axis=-1)  # the first: itself
    return jerk_sample(x, previous, rate)
