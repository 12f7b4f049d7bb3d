"""ISO 8608 road roughness: class table, displacement PSD, profile generation and estimation.

Convention (used everywhere in semiactive): the *spatial* form of the one-sided displacement PSD,
``Gd(n) = Gd(n0) (n / n0)^-w`` with the spatial frequency n in cycles/m, n0 = 0.1 cycles/m and
waviness w = 2, so Gd is in m^2 / (cycles/m) = m^3. The variance of the road height is the
integral of Gd(n) over n > 0. A road "of class C" is the class's geometric mean unless a bound is
chosen. The angular form (Omega = 2 pi n [rad/m], Gd(Omega) = Gd(n) / (2 pi)) is only reached
through ``angular_psd_level`` / ``spatial_psd_level``.
"""

from __future__ import annotations

import csv
import io
import math
from dataclasses import dataclass
from functools import lru_cache
from importlib import resources
from typing import NamedTuple

import numpy as np
import scipy.fft
import scipy.signal

from ._validation import check_choice, check_number
from .exceptions import ParameterError

REFERENCE_FREQUENCY = 0.1
"""n0, the reference spatial frequency of ISO 8608 [cycles/m]."""
ISO_WAVINESS = 2.0
"""w, the waviness (negative log-log slope of Gd) of the ISO classes [-]."""
DEFAULT_BAND = (0.011, 2.83)
"""The usual spatial band of ISO 8608 (octave centres 1/64 ... 2 cycles/m) [cycles/m]."""
BOUNDS = ("lower", "mean", "upper")
MIN_PERIOD_WAVELENGTHS = 4.0
"""``generate_profile`` builds a periodic profile at least this many longest wavelengths
(1 / n_low) long, so the lowest in-band frequency is resolved to a quarter of itself [-]."""
PROFILE_MEMORY_LIMIT = 2**30
"""Largest memory the synthesis of one profile and its spline may take [bytes]; a profile
needing more is refused before anything is allocated (at the default spacing about 300 km)."""
PROFILE_BYTES_PER_SAMPLE = 160
"""Peak memory per sample of the synthesis period [bytes]: about 40 for the inverse FFT and 150
for the cubic spline through the profile (measured with tracemalloc, numpy 2.4, scipy 1.17)."""


@dataclass(frozen=True)
class RoadClass:
    """One row of the ISO 8608 class table; a limit the standard does not give is None.

    letter : str - class letter, "A" (smoothest) to "H" [-]
    lower : float or None - lower limit of Gd(n0) [m^3]
    mean : float - geometric mean of the limits, the class's nominal level [m^3]
    upper : float or None - upper limit of Gd(n0) [m^3]
    """

    letter: str
    lower: float | None
    mean: float
    upper: float | None


@lru_cache(maxsize=1)
def class_table() -> dict[str, RoadClass]:
    """The ISO 8608 classes A-H read from the packaged ``data/iso8608_classes.csv`` (with its
    source in its header), as a dict letter -> RoadClass."""
    text = resources.files("semiactive").joinpath("data", "iso8608_classes.csv").read_text(
        encoding="utf-8")
    rows = [line for line in text.splitlines() if line and not line.startswith("#")]
    reader = csv.reader(io.StringIO("\n".join(rows)))
    header = next(reader)
    expected = ["class", "lower [m^3]", "mean [m^3]", "upper [m^3]"]
    if header != expected:
        raise ParameterError(f"iso8608_classes.csv: header {header} must be {expected}")
    table = {}
    for letter, *limits in reader:
        lower, mean, upper = (float(value) if value else None for value in limits)
        table[letter] = RoadClass(letter, lower, mean, upper)
    return table


def check_road_class(owner: str, road_class) -> str:
    """Validate an ISO 8608 class letter ("A" to "H"), suggesting the closest one.

    owner : str - class or function the letter belongs to, for the message [-]
    road_class : str - the letter given [-]
    """
    letters = list(class_table())
    if not isinstance(road_class, str):
        raise ParameterError(f"{owner}: `road_class`={road_class!r} is not a class letter: give "
                             f"one of {letters} as a string, e.g. 'C'")
    if road_class.upper() in letters and road_class not in letters:
        raise ParameterError(f"{owner}: `road_class`={road_class!r} is not one of {letters}; "
                             f"did you mean {road_class.upper()!r}?")
    return check_choice(owner, "road_class", road_class, letters)


def class_psd_level(road_class: str, bound: str = "mean") -> float:
    """Gd(n0) of an ISO 8608 class [m^3].

    road_class : str - class letter "A" to "H" [-]
    bound : str - "mean" (geometric mean, the nominal level), "lower" or "upper" limit [-]
    """
    letter = check_road_class("class_psd_level", road_class)
    bound = check_choice("class_psd_level", "bound", bound, BOUNDS)
    level = getattr(class_table()[letter], bound)
    if level is None:
        raise ParameterError(f"class_psd_level: class {letter} has no {bound} limit in ISO 8608 "
                             f"(`road_class`={letter!r} with `bound`={bound!r}; A has no lower, "
                             "H no upper limit): use bound='mean'")
    return level


def classify_level(gd_n0: float) -> str:
    """Letter of the ISO 8608 class whose limits hold ``gd_n0`` (lower limit included).

    gd_n0 : float - displacement PSD level at n0 [m^3]
    """
    gd_n0 = check_number("classify_level", "gd_n0", gd_n0, "positive", "m^3")
    return next(row.letter for row in class_table().values()
                if row.upper is None or gd_n0 < row.upper)


def check_band(owner: str, band) -> tuple[float, float]:
    """Validate a spatial band (n_low, n_high), 0 < n_low < n_high, and return it as floats.

    owner : str - class or function the band belongs to, for the message [-]
    band : tuple of 2 floats - lower and upper spatial frequency [cycles/m]
    """
    try:
        n_low, n_high = band
    except (TypeError, ValueError):
        raise ParameterError(f"{owner}: `band`={band!r} must be a pair (n_low, n_high) in "
                             "cycles/m, e.g. (0.011, 2.83)") from None
    n_low = check_number(owner, "band[0]", n_low, "positive", "cycles/m")
    n_high = check_number(owner, "band[1]", n_high, "positive", "cycles/m")
    if np.ndim(n_low) or np.ndim(n_high) or n_low >= n_high:
        raise ParameterError(f"{owner}: `band`={band!r} needs two numbers n_low < n_high "
                             "[cycles/m]: swap them or widen the band, e.g. (0.011, 2.83)")
    return n_low, n_high


def check_seed(owner: str, seed):
    """Validate a random seed (integer >= 0, or an integer array for a batch); returns int or
    a read-only int64 array. Integral floats (1.0) are accepted: batch tables store seeds
    beside float parameters.

    owner : str - class or function the seed belongs to, for the message [-]
    seed : int or array of int - seed of numpy's default_rng [-]
    """
    try:
        array = np.asarray(seed)
    except (TypeError, ValueError, OverflowError):
        array = np.asarray(None)
    numeric = array.dtype != bool and (np.issubdtype(array.dtype, np.integer)
                                       or np.issubdtype(array.dtype, np.floating))
    if (not numeric or array.size == 0 or not np.all(np.isfinite(array))
            or np.any(array != np.round(array)) or np.any(array < 0) or np.any(array >= 2**63)):
        raise ParameterError(f"{owner}: `seed`={seed!r} must be an integer >= 0 (or an array "
                             "of them): give e.g. seed=1")
    if array.ndim == 0:
        return int(array)
    array = np.array(array, dtype=np.int64)
    array.setflags(write=False)
    return array


def displacement_psd(spatial_frequency, gd_n0, waviness=ISO_WAVINESS):
    """One-sided displacement PSD Gd(n) = Gd(n0) (n / n0)^-w [m^3].

    spatial_frequency : array_like - spatial frequency n > 0 [cycles/m]
    gd_n0 : float - PSD level at n0 = 0.1 cycles/m [m^3]
    waviness : float - w, the slope of the log-log spectrum; 2 for the ISO classes [-]
    """
    n = check_number("displacement_psd", "spatial_frequency", spatial_frequency, "positive",
                     "cycles/m")
    gd_n0 = check_number("displacement_psd", "gd_n0", gd_n0, "positive", "m^3")
    waviness = check_number("displacement_psd", "waviness", waviness, "positive")
    with np.errstate(over="ignore", under="ignore", invalid="ignore"):
        psd = gd_n0 * (np.asarray(n) / REFERENCE_FREQUENCY) ** -waviness
    return _representable("displacement_psd", psd, "Gd(n) [m^3]",
                          ("gd_n0", "spatial_frequency", "waviness"), zero_ok=True)


def angular_psd_level(gd_n0, waviness=ISO_WAVINESS):
    """Gd(Omega0) of the angular form Gd(Omega) = Gd(Omega0) (Omega / Omega0)^-w, Omega0 = 1
    rad/m, equivalent to the spatial level ``gd_n0`` [m^3/rad] (0.06283 gd_n0 for w = 2).

    gd_n0 : float - spatial PSD level at n0 = 0.1 cycles/m [m^3]
    waviness : float - w [-]
    """
    gd_n0 = check_number("angular_psd_level", "gd_n0", gd_n0, "positive", "m^3")
    waviness = check_number("angular_psd_level", "waviness", waviness, "positive")
    level = gd_n0 * (2 * math.pi * REFERENCE_FREQUENCY) ** waviness / (2 * math.pi)
    return _representable("angular_psd_level", level, "Gd(Omega0) [m^3/rad]",
                          ("gd_n0", "waviness"))


def spatial_psd_level(gd_omega0, waviness=ISO_WAVINESS):
    """Gd(n0) equivalent to the angular level Gd(Omega0); inverse of ``angular_psd_level``
    [m^3].

    gd_omega0 : float - angular PSD level at Omega0 = 1 rad/m [m^3/rad]
    waviness : float - w [-]
    """
    gd_omega0 = check_number("spatial_psd_level", "gd_omega0", gd_omega0, "positive",
                             "m^3/rad")
    waviness = check_number("spatial_psd_level", "waviness", waviness, "positive")
    with np.errstate(divide="ignore", over="ignore", under="ignore"):
        level = (gd_omega0 * (2 * math.pi)
                 / np.float64(2 * math.pi * REFERENCE_FREQUENCY) ** waviness)
    return _representable("spatial_psd_level", level, "Gd(n0) [m^3]", ("gd_omega0", "waviness"))


def _representable(owner: str, value, what: str, culprits: tuple, zero_ok: bool = False):
    """``value`` unless float64 could not hold it: ParameterError if an element is inf or NaN
    (overflow) or, unless ``zero_ok``, 0 (underflow of a quantity that is > 0).

    owner : str - function computing the value, for the message [-]
    value : float or ndarray - the result [unit of what]
    what : str - name and unit of the result, for the message [-]
    culprits : tuple of str - the arguments whose extreme values can cause it [-]
    zero_ok : bool - accept 0, where an underflow is harmless (a PSD far above its band) [-]
    """
    array = np.asarray(value)
    if np.all(np.isfinite(array) & ((array > 0) | zero_ok)):
        return float(array) if array.ndim == 0 else array
    names = ", ".join(f"`{name}`" for name in culprits)
    raise ParameterError(f"{owner}: {what} is not representable in float64 (it overflows to "
                         f"inf or underflows to 0): use moderate values of {names} (the ISO "
                         "classes have waviness 2, Gd(n0) 1e-6 to 1e-1 m^3)")


def _psd_integral(gd_n0, n_low, n_high, waviness):
    """Integral of Gd(n) from n_low to n_high, vectorised, no validation [m^2]."""
    if waviness == 1.0:
        return gd_n0 * REFERENCE_FREQUENCY * np.log(n_high / n_low)
    return (gd_n0 * REFERENCE_FREQUENCY ** waviness
            * (n_high ** (1 - waviness) - n_low ** (1 - waviness)) / (1 - waviness))


def check_variance(owner: str, gd_n0, n_low: float, n_high: float, waviness: float):
    """Height variance of the PSD over [n_low, n_high] (as ``band_variance``, arguments
    validated), or ParameterError if float64 cannot hold it: an extreme waviness or level over
    a wide band overflows, or a tiny level underflows to 0 (a flat road) [m^2].

    owner : str - class or function the profile belongs to, for the message [-]
    gd_n0 : float or ndarray - PSD level at n0 [m^3]
    n_low, n_high : float - band limits [cycles/m]
    waviness : float - w [-]
    """
    try:
        with np.errstate(over="ignore", under="ignore", invalid="ignore"):
            integral = _psd_integral(gd_n0, n_low, n_high, waviness)
    except OverflowError:
        integral = math.inf
    if np.all(np.isfinite(integral) & (integral > 0)):
        return integral
    raise ParameterError(
        f"{owner}: the height variance of Gd(n0)={gd_n0!r} m^3 with waviness={waviness!r} over "
        f"{n_low!r} to {n_high!r} cycles/m is {integral!r} m^2 in float64 (overflow or "
        "underflow): give Gd(n0) in m^3 (class C is 256e-6), a moderate `waviness` (the ISO "
        "classes have 2) and a road `band`, e.g. (0.011, 2.83)")


def band_variance(gd_n0, n_low, n_high, waviness=ISO_WAVINESS):
    """Variance of the road height in the band from n_low to n_high [m^2]; for w = 2 it is
    Gd(n0) n0^2 (1/n_low - 1/n_high).

    gd_n0 : float - PSD level at n0 [m^3]
    n_low : float - lower band limit [cycles/m]
    n_high : float - upper band limit [cycles/m]
    waviness : float - w [-]
    """
    gd_n0 = _one_number("band_variance", "gd_n0", gd_n0, "m^3")
    n_low, n_high = check_band("band_variance", (n_low, n_high))
    waviness = _one_number("band_variance", "waviness", waviness)
    return float(check_variance("band_variance", gd_n0, n_low, n_high, waviness))


def _one_number(owner: str, name: str, value, unit: str = "") -> float:
    """``value`` checked by ``check_number`` as a positive float, refusing an array."""
    number = check_number(owner, name, value, "positive", unit)
    if np.ndim(number):
        raise ParameterError(f"{owner}: `{name}` must be one number, not an array: compute "
                             "one case at a time")
    return number


def octave_bands(band=DEFAULT_BAND) -> np.ndarray:
    """Edges of the (near-)octave bands splitting ``band`` into round(log2(n_high/n_low))
    equal ratios; the default band gives the 8 ISO octaves centred on 1/64 ... 2 cycles/m
    [cycles/m].

    band : tuple of 2 floats - (n_low, n_high) [cycles/m]
    """
    n_low, n_high = check_band("octave_bands", band)
    if not math.isfinite(n_high / n_low):
        raise ParameterError(f"octave_bands: `band`={band!r} spans a ratio beyond float64: "
                             "give limits within 1e300 of each other, e.g. (0.011, 2.83)")
    count = max(1, round(math.log2(n_high / n_low)))
    return n_low * (n_high / n_low) ** (np.arange(count + 1) / count)


def generate_profile(gd_n0, length, spacing, seed, band=DEFAULT_BAND, waviness=ISO_WAVINESS):
    """Random road profile with the PSD Gd(n) inside ``band`` and nothing outside it.

    Random-phase sum of cosines z(x) = sum_i A_i cos(2 pi n_i x + phi_i), evaluated by one
    inverse real FFT (O(N log N)). The n_i are the harmonics of a period P (P = the profile
    length, or 4 / n_low for short roads) that lie inside the band; each takes the PSD
    integral over its share of the band, A_i = sqrt(2 int Gd dn) (~ sqrt(2 Gd(n_i) dn)), and a
    phase phi_i ~ U(0, 2 pi) from numpy's ``default_rng(seed)``. Over one whole period the
    variance equals ``band_variance`` exactly.

    gd_n0 : float - PSD level at n0 = 0.1 cycles/m [m^3]
    length : float - profile length; the last sample is at the first multiple of ``spacing``
        >= length [m]
    spacing : float - distance between samples, < 1 / (2 n_high) [m]
    seed : int - seed of the random phases; same arguments and seed, same profile [-]
    band : tuple of 2 floats - (n_low, n_high) [cycles/m]
    waviness : float - w [-]

    Returns (distance, height): sample positions from 0 [m] and road heights [m].
    """
    owner = "generate_profile"
    gd_n0 = _one_number(owner, "gd_n0", gd_n0, "m^3")
    length = _one_number(owner, "length", length, "m")
    spacing = _one_number(owner, "spacing", spacing, "m")
    seed = check_seed(owner, seed)
    if np.ndim(seed):
        raise ParameterError(f"{owner}: `seed` must be one integer, not an array: generate one "
                             "profile at a time")
    n_low, n_high = check_band(owner, band)
    waviness = _one_number(owner, "waviness", waviness)
    if spacing * n_high >= 0.5:
        raise ParameterError(f"{owner}: `spacing`={spacing!r} m cannot resolve n_high={n_high} "
                             f"cycles/m (Nyquist): use spacing < {0.5 / n_high:.6g} m")
    check_variance(owner, gd_n0, n_low, n_high, waviness)
    samples, period = synthesis_size(owner, length, spacing, n_low)
    resolution, first, last = harmonic_range(owner, (n_low, n_high), period, spacing)
    harmonic = np.arange(first, last + 1)
    frequency = harmonic * resolution
    edges = np.concatenate(([n_low], 0.5 * (frequency[1:] + frequency[:-1]), [n_high]))
    amplitude = np.sqrt(2.0 * _psd_integral(gd_n0, edges[:-1], edges[1:], waviness))
    phase = np.random.default_rng(seed).uniform(0.0, 2.0 * math.pi, harmonic.size)
    spectrum = np.zeros(period // 2 + 1, dtype=complex)
    spectrum[harmonic] = 0.5 * period * amplitude * np.exp(1j * phase)
    height = scipy.fft.irfft(spectrum, n=period)[:samples]
    return spacing * np.arange(samples), height


def synthesis_size(owner: str, length: float, spacing: float, n_low: float) -> tuple[int, int]:
    """(samples, period) of the profile ``generate_profile`` synthesises: the samples from 0 to
    the first multiple of ``spacing`` >= ``length``, and the FFT period, at least
    MIN_PERIOD_WAVELENGTHS longest wavelengths; ParameterError, before anything is allocated,
    if the period needs more memory than PROFILE_MEMORY_LIMIT.

    owner : str - class or function the profile belongs to, for the message [-]
    length : float - profile length, > 0 [m]
    spacing : float - distance between samples, >= 0 (0 when 1 / (8 n_high) underflows) [m]
    n_low : float - lower band limit, > 0 [cycles/m]
    """
    steps = length / spacing if spacing > 0 else math.inf
    product = n_low * spacing
    wavelengths = MIN_PERIOD_WAVELENGTHS / product if product > 0 else math.inf
    if max(steps + 1.0, wavelengths) > PROFILE_MEMORY_LIMIT / PROFILE_BYTES_PER_SAMPLE:
        raise ParameterError(_budget_message(owner, length, spacing, n_low, steps + 1.0,
                                             wavelengths))
    samples = math.ceil(steps - 1e-9) + 1
    return samples, max(samples, math.ceil(wavelengths))


def _budget_message(owner, length, spacing, n_low, samples, wavelengths) -> str:
    """Why a profile of ``samples`` samples, on a period of at least ``wavelengths`` samples,
    exceeds PROFILE_MEMORY_LIMIT, and what to change (arguments as ``synthesis_size``)."""
    fitting = PROFILE_MEMORY_LIMIT / PROFILE_BYTES_PER_SAMPLE
    period = max(samples, wavelengths)
    head = (f"{owner}: synthesising this profile takes a period of {period:.3g} samples, "
            f"~{PROFILE_BYTES_PER_SAMPLE * period / 2**30:.3g} GiB, over the "
            f"{PROFILE_MEMORY_LIMIT / 2**30:g} GiB budget (iso8608.PROFILE_MEMORY_LIMIT): ")
    coarser = "or a coarser `spacing` (a lower `band`[1] allows one: spacing <= 1 / (4 n_high))"
    if samples >= wavelengths:
        return head + (f"`length`={length!r} m at a spacing of {spacing:.4g} m is too long; a "
                       "run of T s at speed v needs only length = v T (25 m for 1 s at 25 m/s)"
                       f": use length <= {(fitting - 1) * spacing:.4g} m, {coarser}")
    return head + (f"`band`[0]={n_low!r} cycles/m needs {MIN_PERIOD_WAVELENGTHS:g} / (n_low "
                   f"spacing) samples: use band[0] >= "
                   f"{MIN_PERIOD_WAVELENGTHS / (fitting * spacing):.3g} cycles/m, {coarser}")


def harmonic_range(owner: str, band: tuple[float, float], period: int,
                   spacing: float) -> tuple[float, int, int]:
    """(resolution [cycles/m], first, last) of the synthesis: the harmonics first..last of the
    period (its frequency resolution 1 / (period spacing)) that lie inside ``band``;
    ParameterError if there are none.

    owner : str - class or function the profile belongs to, for the message [-]
    band : tuple of 2 floats - validated (n_low, n_high) [cycles/m]
    period : int - FFT period [samples]
    spacing : float - distance between samples [m]
    """
    n_low, n_high = band
    resolution = 1.0 / (period * spacing)
    if not resolution > 0:
        raise ParameterError(f"{owner}: the synthesis period of {period} samples of "
                             f"{spacing:.3g} m overflows float64: use a `band` and `spacing` of "
                             "road scales, e.g. band=(0.011, 2.83) and spacing=None")
    first, last = math.ceil(n_low / resolution), math.floor(n_high / resolution)
    if last < first:
        raise ParameterError(f"{owner}: `band`={band!r} is narrower than the frequency "
                             f"resolution {resolution:.3g} cycles/m of this profile: widen the "
                             "band or lengthen the road")
    return resolution, first, last


def _uniform_spacing(owner: str, distance, height) -> float:
    """The spacing of an evenly spaced profile [m]; ParameterError unless ``distance`` and
    ``height`` are 1-D arrays of >= 8 finite real numbers, ``distance`` evenly increasing."""
    try:
        given = np.asarray(distance), np.asarray(height)
    except ValueError:   # a ragged nesting of sequences
        given = np.asarray(None), np.asarray(None)
    if any(array.dtype.kind not in "iuf" for array in given):   # complex would lose its imag
        raise ParameterError(f"{owner}: `distance` and `height` must be arrays of real numbers "
                             f"[m], not of {given[0].dtype.name} and {given[1].dtype.name}")
    distance, height = (array.astype(float) for array in given)
    if distance.ndim != 1 or height.shape != distance.shape or distance.size < 8:
        raise ParameterError(f"{owner}: `distance` and `height` must be 1-D arrays of the same "
                             f"length >= 8, got shapes {distance.shape} and {height.shape}")
    if not (np.all(np.isfinite(distance)) and np.all(np.isfinite(height))):
        raise ParameterError(f"{owner}: `distance` and `height` must be finite: remove or "
                             "repair the NaN or inf samples")
    steps = np.diff(distance)
    spacing = (distance[-1] - distance[0]) / (distance.size - 1)
    if spacing <= 0 or np.max(np.abs(steps - spacing)) > 1e-6 * spacing:
        raise ParameterError(f"{owner}: `distance` must be evenly spaced and increasing (steps "
                             f"{steps.min():.6g} to {steps.max():.6g} m): resample the profile "
                             "onto a uniform grid first, e.g. with np.interp")
    return float(spacing)


def estimate_psd(distance, height, segment_length=None):
    """One-sided displacement PSD of a measured or generated profile, by Welch's method
    (Hann window, 50 % overlap, mean removed per segment).

    distance : array_like - evenly spaced sample positions [m]
    height : array_like - road heights [m]
    segment_length : float or None - Welch segment length; None takes a quarter of the record
        (7 averages); the frequency resolution is 1 / segment_length [m]

    Returns (spatial_frequency [cycles/m], psd [m^3]).
    """
    owner = "estimate_psd"
    spacing = _uniform_spacing(owner, distance, height)
    samples = np.size(height)
    if segment_length is None:
        per_segment = max(8, samples // 4)
    else:
        segment_length = check_number(owner, "segment_length", segment_length, "positive", "m")
        per_segment = round(segment_length / spacing)
        if not 8 <= per_segment <= samples:
            raise ParameterError(f"{owner}: `segment_length`={segment_length!r} m must hold 8 "
                                 f"samples and fit the record ({samples * spacing:.6g} m)")
    return scipy.signal.welch(np.asarray(height, dtype=float), fs=1.0 / spacing,
                              nperseg=per_segment, scaling="density")


class ClassEstimate(NamedTuple):
    """Result of ``estimate_class``: fitted level Gd(n0) [m^3] and class letter [-]."""

    gd_n0: float
    road_class: str


def estimate_class(distance, height, band=DEFAULT_BAND, segment_length=None) -> ClassEstimate:
    """Fit Gd(n0) with the ISO slope w = 2 to a profile's PSD and name its class.

    The Welch PSD (see ``estimate_psd``) is reduced to one level per octave band of ``band``
    (band power / model power of Gd(n0) = 1), then log Gd(n0) is the least-squares fit of the
    log levels with the slope fixed at -2, i.e. their mean: each octave weighs the same.

    distance : array_like - evenly spaced sample positions [m]
    height : array_like - road heights [m]
    band : tuple of 2 floats - (n_low, n_high) of the fit [cycles/m]
    segment_length : float or None - Welch segment length, see ``estimate_psd`` [m]
    """
    frequency, psd = estimate_psd(distance, height, segment_length)
    edges = octave_bands(band)
    log_levels = []
    for low, high in zip(edges[:-1], edges[1:]):
        inside = (frequency >= low) & (frequency < high)
        if inside.any():
            model = (frequency[inside] / REFERENCE_FREQUENCY) ** -ISO_WAVINESS
            log_levels.append(np.log(psd[inside].sum() / model.sum()))
    if not log_levels:
        raise ParameterError(f"estimate_class: no PSD bin falls in `band`={band!r}: the record "
                             "or `segment_length` is too short; use a longer profile")
    level = float(np.exp(np.mean(log_levels)))
    return ClassEstimate(level, classify_level(level))
