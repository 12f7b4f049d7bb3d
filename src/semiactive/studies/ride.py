"""Ride comfort and road holding on roads: the seed's Figs. 1 and 2 and its law on real roads.

- ``run_gamt_sweep``: the seed's Fig. 2 rebuilt: WP1 and WP2 (``semiactive.indicators``) of
  the passive Table 1 car against the relative damping GAMT (Eq. 1), on an ISO 8608 road of
  class C (geometric mean, Gd(n0) = 256e-6 m^3) at 30, 60, 90 and 120 km/h, several road seeds,
  all in ONE batch (speed x GAMT x seed); ``consistency`` finds where WP1 and WP2 rise
  together and fall together (the seed claims GAMT 0.1-0.25 and 0.4-0.6).
- ``run_iso_comparison``: the seed's law (TwoState c_min/c_max, SignSwitching) against the
  passive c_max damper on the same roads (paired), the Fig. 1 trade-off points and the
  ISO-road comparison table.
- ``run_measured``: the same comparison on a measured profile file (CSV or OpenCRG), only when
  one is given: no measured profile ships with the project, and none is ever synthesised here.

Compute only; figures and HTML are in ``semiactive.report.ride_section``. Nothing is tuned to
make a claim of the seed come out true: verdicts are computed from the runs.
"""

from __future__ import annotations

import math
import os
import pathlib
import time
from dataclasses import dataclass, field

import numpy as np

from .. import control, dampers, indicators, iso8608, roads
from .._validation import check_choice, check_number
from ..exceptions import ParameterError
from ..parameter_sets import parameter_set
from ..simulate import simulate
from ..vehicle import QuarterCar, damping_for_gamt, gamt
from .change import percent_change
from .frequency import intervals, runs_of_true, spectral_rms
from .goszczak2020 import SEED

KMH = 1.0 / 3.6
"""One km/h in m/s [m/s]."""
PROFILE_MIN_STEPS = 100
"""Fewest steps of the run over a measured profile [-]."""
SEED_CONSISTENT_RISE = (0.1, 0.25)
"""GAMT range where the seed (Fig. 2, from its ref. [5]) says WP1 and WP2 both grow [-]."""
SEED_CONSISTENT_FALL = (0.4, 0.6)
"""GAMT range where the seed says WP1 and WP2 both fall [-]."""
WIDE_BAND = (0.011, 10.0)
"""Spatial band up to ISO 8608:2016's recommended upper limit, 10 cycles/m [cycles/m]."""
ROAD_MARGIN = 10.0
"""Extra road length beyond speed x duration, so the last sample is inside the profile [m]."""


def _speeds(owner: str, value) -> tuple[float, ...]:
    speeds = np.atleast_1d(check_number(owner, "speeds", value, "positive", "m/s"))
    if speeds.ndim != 1:
        raise ParameterError(f"{owner}: `speeds` must be a flat sequence of speeds [m/s]")
    return tuple(float(v) for v in speeds)


@dataclass(frozen=True)
class RideSettings:
    """Settings of the ride study (road runs and frequency responses), SI units.

    road_class : str - ISO 8608 class of the random road [-]
    bound : str - level of the class: "mean" (geometric mean, the default and the standard's
        meaning of "a class C road"), "lower" or "upper" [-]
    speeds : tuple of float - travel speeds; default 30, 60, 90, 120 km/h [m/s]
    gamt_min : float - smallest relative damping GAMT of the sweep [-]
    gamt_max : float - largest GAMT [-]
    gamt_values : int - number of GAMT values, evenly spaced [-]
    seeds : int - number of road realisations (seeds 1..seeds) per speed [-]
    duration : float - simulated time per road run [s]
    dt : float - step of the road runs; <= 5 ms for the Wk weighting [s]
    c_min : float - soft damping of the semi-active damper (1 % of c_max) [N s/m]
    c_max : float - firm damping, and the passive reference damper (the seed's) [N s/m]
    frequency_min : float - lowest road-sine frequency [Hz]
    frequency_max : float - highest road-sine frequency [Hz]
    frequency_count : int - number of log-spaced frequencies [-]
    sine_amplitudes : tuple of float - road-sine amplitudes (the homogeneity check) [m]
    frequency_dt : float - step of the sine runs [s]
    settle_time : float - start-up time left out of the sine gains [s]
    window : float - averaging time of the sine gains [s]
    profile : str, PathLike or None - measured road profile file (.csv: ``distance [m], height
        [mm]`` columns, or .crg: OpenCRG); None: no measured profile [-]
    profile_speed : float - speed over the measured profile; default 60 km/h [m/s]
    profile_distance_unit : str or None - distance unit when the CSV header has none [-]
    profile_height_unit : str or None - height unit when the CSV header has none [-]
    """

    road_class: str = "C"
    bound: str = "mean"
    speeds: tuple = (30 * KMH, 60 * KMH, 90 * KMH, 120 * KMH)
    gamt_min: float = 0.05
    gamt_max: float = 1.0
    gamt_values: int = 40
    seeds: int = 4
    duration: float = 100.0
    dt: float = 1e-3
    c_min: float = SEED.soft_damping
    c_max: float = SEED.damping
    frequency_min: float = 0.5
    frequency_max: float = 20.0
    frequency_count: int = 40
    sine_amplitudes: tuple = (0.002, 0.01, 0.05)
    frequency_dt: float = 5e-4
    settle_time: float = 10.0
    window: float = 10.0
    profile: str | os.PathLike | None = None
    profile_speed: float = 60 * KMH
    profile_distance_unit: str | None = None
    profile_height_unit: str | None = None

    def __post_init__(self):
        owner = "RideSettings"
        iso8608.check_road_class(owner, self.road_class)
        check_choice(owner, "bound", self.bound, iso8608.BOUNDS)
        object.__setattr__(self, "speeds", _speeds(owner, self.speeds))
        units = {"gamt_min": ("positive", "-"), "gamt_max": ("positive", "-"),
                 "duration": ("positive", "s"), "dt": ("positive", "s"),
                 "c_min": ("non_negative", "N s/m"), "c_max": ("positive", "N s/m"),
                 "frequency_min": ("positive", "Hz"), "frequency_max": ("positive", "Hz"),
                 "frequency_dt": ("positive", "s"), "settle_time": ("non_negative", "s"),
                 "window": ("positive", "s"), "profile_speed": ("positive", "m/s")}
        for name, (rule, unit) in units.items():
            value = check_number(owner, name, getattr(self, name), rule, unit)
            if np.ndim(value):
                raise ParameterError(f"{owner}: `{name}` must be one number [{unit}]")
            object.__setattr__(self, name, value)
        for name, lowest in (("gamt_values", 3), ("seeds", 1), ("frequency_count", 2)):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, np.integer)) \
                    or value < lowest:
                raise ParameterError(f"{owner}: `{name}`={value!r} must be an integer >= "
                                     f"{lowest}")
        if self.gamt_max <= self.gamt_min:
            raise ParameterError(f"{owner}: `gamt_max`={self.gamt_max} must exceed "
                                 f"`gamt_min`={self.gamt_min}")
        if self.c_min >= self.c_max:
            raise ParameterError(f"{owner}: `c_min`={self.c_min} N s/m must be below "
                                 f"`c_max`={self.c_max} N s/m")
        if self.frequency_max <= self.frequency_min:
            raise ParameterError(f"{owner}: `frequency_max`={self.frequency_max} Hz must "
                                 f"exceed `frequency_min`={self.frequency_min} Hz")
        if self.dt > 5e-3:
            raise ParameterError(f"{owner}: `dt`={self.dt} s is too coarse for the ISO 2631-1 "
                                 "Wk weighting (sample rate >= 200 Hz): use dt <= 0.005 s")
        amplitudes = np.atleast_1d(check_number(owner, "sine_amplitudes",
                                                self.sine_amplitudes, "positive", "m"))
        object.__setattr__(self, "sine_amplitudes", tuple(float(a) for a in amplitudes))
        if self.profile is not None:
            object.__setattr__(self, "profile", os.fspath(self.profile))

    @property
    def gd_n0(self) -> float:
        """Road PSD level Gd(n0) of the class and bound [m^3]."""
        return iso8608.class_psd_level(self.road_class, self.bound)

    @property
    def gamt(self) -> np.ndarray:
        """The GAMT values of the sweep, evenly spaced [-]."""
        return np.linspace(self.gamt_min, self.gamt_max, self.gamt_values)

    @property
    def seed_values(self) -> np.ndarray:
        """Road seeds 1..seeds [-]."""
        return np.arange(1, self.seeds + 1)

    def to_dict(self) -> dict:
        """JSON-serialisable copy of the settings (speeds also in km/h for readers)."""
        out = {name: getattr(self, name) for name in self.__dataclass_fields__}
        out["speeds"] = list(self.speeds)
        out["speeds_kmh"] = [round(v / KMH, 6) for v in self.speeds]
        out["sine_amplitudes"] = list(self.sine_amplitudes)
        return out


def seed_car() -> QuarterCar:
    """The seed's Table 1 car."""
    return parameter_set("goszczak2020")


def iso_road(settings: RideSettings, speeds, seeds) -> roads.ISO8608:
    """One ISO 8608 road object for a batch of speeds and seeds, long enough for the fastest.

    settings : RideSettings - road class, bound and duration [-]
    speeds : array_like - speeds, shaped for broadcasting [m/s]
    seeds : array_like of int - seeds, shaped for broadcasting [-]
    """
    length = float(np.max(speeds)) * settings.duration + ROAD_MARGIN
    return roads.ISO8608(road_class=settings.road_class, bound=settings.bound,
                         speed=np.asarray(speeds, dtype=float), seed=np.asarray(seeds),
                         length=length)


@dataclass(frozen=True)
class GamtSweep:
    """Passive car on ISO roads: indices per (speed, GAMT, seed) and pooled over seeds.

    gamt : ndarray (G,) - relative damping [-]
    damping : ndarray (G,) - damping coefficients [N s/m]
    speeds : ndarray (S,) - speeds [m/s]
    seeds : ndarray (N,) - road seeds [-]
    a_w : ndarray (S, G, N) - Wk-weighted RMS body acceleration [m/s^2]
    tyre_load_ratio : ndarray (S, G, N) - sigma(F_dyn) / F_stat [-]
    travel_rms : ndarray (S, G, N) - RMS suspension travel [m]
    travel_peak : ndarray (S, G, N) - peak suspension travel [m]
    acceleration_rms : ndarray (S, G, N) - unweighted RMS body acceleration [m/s^2]
    elapsed : float - wall time of the batch run [s]
    case_steps : int - cases x steps of the batch [-]
    """

    gamt: np.ndarray
    damping: np.ndarray
    speeds: np.ndarray
    seeds: np.ndarray
    a_w: np.ndarray
    tyre_load_ratio: np.ndarray
    travel_rms: np.ndarray
    travel_peak: np.ndarray
    acceleration_rms: np.ndarray
    elapsed: float
    case_steps: int

    def pooled(self, name: str) -> np.ndarray:
        """An RMS index pooled over the seeds (the seeds' rides joined), (S, G) [its unit]."""
        return indicators.pooled_rms(getattr(self, name), axis=-1)

    def wp(self, definition=indicators.wp_from_indices) -> indicators.Indicators:
        """WP1 [s^2/m] and WP2 [-] from the pooled indices, (S, G) each."""
        return definition(self.pooled("a_w"), self.pooled("tyre_load_ratio"))


def run_gamt_sweep(settings: RideSettings | None = None, car: QuarterCar | None = None) \
        -> GamtSweep:
    """The Fig. 2 sweep: passive linear damper at every GAMT, every speed, every seed, one batch.

    Batch shape (speeds, GAMT values, seeds); the car starts riding on the road
    (initial_state="road"); only the summary is kept.

    settings : RideSettings or None - the study settings; None takes the defaults [-]
    car : QuarterCar or None - the vehicle; None takes the seed's Table 1 car [-]
    """
    settings = settings or RideSettings()
    car = car or seed_car()
    values = settings.gamt
    damping = np.asarray(damping_for_gamt(car, values), dtype=float)
    speeds = np.asarray(settings.speeds)
    seeds = settings.seed_values
    road = iso_road(settings, speeds[:, None, None], seeds[None, None, :])
    start = time.perf_counter()
    result = simulate(car, dampers.Linear(damping[None, :, None]), control.Passive(), road,
                      duration=settings.duration, dt=settings.dt, signals=[],
                      initial_state="road")
    elapsed = time.perf_counter() - start
    shape = result.batch_shape

    def get(key):
        return np.asarray(result.summary[key]).reshape(shape)

    return GamtSweep(values, damping, speeds, seeds, get(indicators.COMFORT_INDEX),
                     get(indicators.ROAD_HOLDING_INDEX), get("suspension_deflection_rms"),
                     get("suspension_deflection_peak"), get("body_acceleration_rms"),
                     elapsed, result.n_cases * (result.time.size - 1))


def segment_intervals(x, mask) -> list[tuple[float, float]]:
    """Ranges of x between grid points where a condition on the SEGMENTS holds.

    x : array_like (G,) - increasing grid [-]
    mask : array_like of bool (G - 1,) - condition on each segment [x_i, x_i+1] [-]
    returns : list of (x_start, x_end) of the maximal runs of True segments
    """
    x = np.asarray(x, dtype=float)
    return [(float(x[a]), float(x[b + 1])) for a, b in runs_of_true(mask)]


def consistency(gamt_values, wp1, wp2) -> dict:
    """Where WP1 and WP2 rise together, fall together, or conflict, along a GAMT grid.

    Judged on each segment between neighbouring grid points by the signs of the changes.

    gamt_values : array_like (G,) - increasing GAMT [-]
    wp1 : array_like (G,) - comfort indicator [s^2/m]
    wp2 : array_like (G,) - road-holding indicator [-]
    returns : dict - "rise_together", "fall_together", "conflict": lists of (start, end) GAMT
    """
    d1, d2 = np.diff(np.asarray(wp1, float)), np.diff(np.asarray(wp2, float))
    return {"rise_together": segment_intervals(gamt_values, (d1 > 0) & (d2 > 0)),
            "fall_together": segment_intervals(gamt_values, (d1 < 0) & (d2 < 0)),
            "conflict": segment_intervals(gamt_values, (d1 > 0) != (d2 > 0))}


def optimum(x, y) -> float:
    """Location of the maximum of y(x) on a grid, refined by the parabola through the best
    point and its neighbours (the grid end if the maximum is there) [unit of x].

    x : array_like (G,) - evenly spaced grid [-]
    y : array_like (G,) - values [-]
    """
    x, y = np.asarray(x, float), np.asarray(y, float)
    i = int(np.argmax(y))
    if i in (0, x.size - 1):
        return float(x[i])
    left, mid, right = y[i - 1], y[i], y[i + 1]
    curvature = left - 2 * mid + right
    shift = 0.5 * (left - right) / curvature if curvature < 0 else 0.0
    return float(x[i] + shift * (x[i + 1] - x[i]))


def covered_share(ranges, target) -> float:
    """Share of the interval ``target`` covered by a list of ranges [-].

    ranges : list of (start, end) - ranges [-]
    target : (start, end) - the interval to cover [-]
    """
    low, high = target
    covered = sum(max(0.0, min(b, high) - max(a, low)) for a, b in ranges)
    return covered / (high - low)


def seed_range_verdicts(findings: list[dict]) -> dict:
    """The seed's two Fig. 2 ranges against the sweep, from ``sweep_findings``: for "rise"
    (WP1 and WP2 grow together, GAMT 0.1-0.25) and "fall" (0.4-0.6), the claimed range [-],
    the share of it covered at each speed [-] and the verdict: "confirmed" where the range is
    covered at every speed, "partly confirmed" where some of it is at some speed, "not
    confirmed" otherwise."""
    out = {}
    for name, claimed in (("rise", SEED_CONSISTENT_RISE), ("fall", SEED_CONSISTENT_FALL)):
        covered = [r[f"seed_{name}_range_covered"] for r in findings]
        verdict = ("confirmed" if min(covered) >= 1.0 - 1e-9 else
                   "partly confirmed" if max(covered) > 0.0 else "not confirmed")
        out[name] = {"claimed": list(claimed), "covered": covered, "verdict": verdict,
                     "together": [r[f"{name}_together"] for r in findings]}
    return out


def sweep_findings(sweep: GamtSweep, definition=indicators.wp_from_indices) -> list[dict]:
    """Per speed: optimum GAMT for WP1 and WP2, consistency ranges, and how much of the seed's
    claimed ranges they cover; "*_unweighted": the ranges with the unweighted RMS body
    acceleration in place of a_w (a sensitivity to the unknown definition of WP1)."""
    wp1, wp2 = sweep.wp(definition)
    rows = []
    for s, speed in enumerate(sweep.speeds):
        ranges = consistency(sweep.gamt, wp1[s], wp2[s])
        unweighted = consistency(sweep.gamt, 1.0 / sweep.pooled("acceleration_rms")[s], wp2[s])
        rows.append({
            "speed": float(speed), "speed_kmh": float(speed / KMH),
            "gamt_best_comfort": optimum(sweep.gamt, wp1[s]),
            "gamt_best_road_holding": optimum(sweep.gamt, wp2[s]),
            "gamt_best_unweighted_acceleration": optimum(
                sweep.gamt, 1.0 / sweep.pooled("acceleration_rms")[s]),
            "wp1_max": float(wp1[s].max()), "wp2_max": float(wp2[s].max()),
            **ranges,
            "rise_together_unweighted": unweighted["rise_together"],
            "fall_together_unweighted": unweighted["fall_together"],
            "seed_rise_range_covered": covered_share(ranges["rise_together"],
                                                     SEED_CONSISTENT_RISE),
            "seed_fall_range_covered": covered_share(ranges["fall_together"],
                                                     SEED_CONSISTENT_FALL),
            "max_seed_spread_a_w": float(np.max(sweep.a_w[s].std(-1) / sweep.a_w[s].mean(-1))),
            "max_seed_spread_tyre": float(np.max(sweep.tyre_load_ratio[s].std(-1)
                                                 / sweep.tyre_load_ratio[s].mean(-1))),
        })
    return rows


COMPARISON_KEYS = {
    "a_w": (indicators.COMFORT_INDEX, "m/s^2"),
    "vdv": ("weighted_body_acceleration_vdv", "m/s^1.75"),
    "body_acceleration_peak": ("body_acceleration_peak", "m/s^2"),
    "tyre_load_ratio": (indicators.ROAD_HOLDING_INDEX, "-"),
    "lift_off_share": ("tyre_lift_off_share", "-"),
    "travel_rms": ("suspension_deflection_rms", "m"),
    "travel_peak": ("suspension_deflection_peak", "m"),
}
"""Metrics of the passive / semi-active comparison: name -> (summary key, unit)."""


def pool_metrics(summary, shape, keys=None) -> dict[str, np.ndarray]:
    """Comparison metrics pooled over the last (seed) axis of a batch, shape[:-1] each.

    RMS indices are pooled as sqrt(mean(x^2)), VDV as (mean(VDV^4))^(1/4) (the VDV of one
    record of the seeds' average fourth power), peaks as the maximum, shares and means as the
    mean.

    summary : Mapping - ``result.summary`` [-]
    shape : tuple - batch shape, seeds last [-]
    keys : dict or None - metric name -> (summary key, unit); None: ``COMPARISON_KEYS``; the
        pooling rule follows the name (``vdv``, ``*_peak``, ``*_share`` or ``*_mean``, else RMS)
    """
    out = {}
    for name, (key, _) in (COMPARISON_KEYS if keys is None else keys).items():
        values = np.asarray(summary[key], dtype=float).reshape(shape)
        if name == "vdv":
            out[name] = np.mean(values**4, axis=-1) ** 0.25
        elif name.endswith("_peak"):
            out[name] = values.max(axis=-1)
        elif name.endswith(("_share", "_mean")):
            out[name] = values.mean(axis=-1)
        else:
            out[name] = indicators.pooled_rms(values, axis=-1)
    return out


@dataclass(frozen=True)
class Comparison:
    """Passive (Linear c_max) vs semi-active (TwoState + the seed's law) on the same roads.

    speeds : ndarray (S,) - speeds [m/s]
    passive : dict - metric -> (S,) pooled over seeds (see COMPARISON_KEYS for units)
    semi_active : dict - metric -> (S,)
    passive_per_seed : dict - a_w and tyre-load ratio -> (S, N)
    semi_active_per_seed : dict - as passive_per_seed
    time : ndarray - sample times of the kept window [s]
    window : dict - kept histories of seed 1 ("passive"/"semi_active" -> signal -> (S, samples))
    elapsed : float - wall time of both runs [s]
    """

    speeds: np.ndarray
    passive: dict
    semi_active: dict
    passive_per_seed: dict
    semi_active_per_seed: dict
    time: np.ndarray
    window: dict = field(default_factory=dict)
    elapsed: float = 0.0

    def change_percent(self) -> dict[str, np.ndarray]:
        """Semi-active vs passive, 100 (semi / passive - 1), per metric, (S,); NaN where the
        passive value is 0 (e.g. no lift-off) [%]."""
        return {name: percent_change(self.semi_active[name], self.passive[name])
                for name in self.passive}


WINDOW_SIGNALS = ("road_displacement", "body_acceleration", "tyre_force", "damping_demand")
"""Histories kept of seed 1 for the time-history figure."""


def _pair(car, settings, road, duration, keep):
    passive = simulate(car, dampers.Linear(settings.c_max), control.Passive(), road,
                       duration=duration, dt=settings.dt, signals=keep, initial_state="road")
    semi = simulate(car, dampers.TwoState(c_min=settings.c_min, c_max=settings.c_max),
                    control.SignSwitching(), road, duration=duration, dt=settings.dt,
                    signals=keep, initial_state="road")
    return passive, semi


def run_iso_comparison(settings: RideSettings | None = None, car: QuarterCar | None = None,
                       window_seconds: float = 4.0) -> Comparison:
    """The seed's law and the passive c_max damper on the sweep's roads (same speeds, seeds,
    length: the runs are paired with each other and with the GAMT sweep).

    settings : RideSettings or None - the study settings [-]
    car : QuarterCar or None - the vehicle; None: the seed's Table 1 car [-]
    window_seconds : float - length of the kept history window, at the end of the run [s]
    """
    settings = settings or RideSettings()
    car = car or seed_car()
    speeds = np.asarray(settings.speeds)
    seeds = settings.seed_values
    road = iso_road(settings, speeds[:, None], seeds[None, :])
    start = time.perf_counter()
    passive, semi = _pair(car, settings, road, settings.duration, list(WINDOW_SIGNALS))
    elapsed = time.perf_counter() - start
    shape = passive.batch_shape
    keep = passive.time >= passive.time[-1] - window_seconds
    window = {}
    for name, result in (("passive", passive), ("semi_active", semi)):
        window[name] = {signal: result[signal].reshape(*shape, -1)[:, 0, keep]
                        for signal in WINDOW_SIGNALS}
    per_seed = [{"a_w": np.asarray(r.summary[indicators.COMFORT_INDEX]).reshape(shape),
                 "tyre_load_ratio": np.asarray(r.summary[indicators.ROAD_HOLDING_INDEX])
                 .reshape(shape)} for r in (passive, semi)]
    return Comparison(speeds, pool_metrics(passive.summary, shape),
                      pool_metrics(semi.summary, shape), per_seed[0], per_seed[1],
                      passive.time[keep], window, elapsed)


def pareto_position(passive_wp1, passive_wp2, gamt_values, point) -> dict:
    """Where a (WP1, WP2) point lies against the passive curve over GAMT.

    passive_wp1, passive_wp2 : array_like (G,) - the passive curve [s^2/m], [-]
    gamt_values : array_like (G,) - GAMT of its points [-]
    point : (wp1, wp2) - the point [s^2/m, -]
    returns : dict - "dominated_by": GAMT ranges of passive points better in BOTH indicators;
        "dominates": GAMT ranges of passive points it beats in both; "wp2_of_passive_at_same_wp1":
        best passive WP2 among points with WP1 >= the point's (None if none) [-]
    """
    wp1, wp2 = np.asarray(passive_wp1, float), np.asarray(passive_wp2, float)
    better = (wp1 >= point[0]) & (wp2 >= point[1])
    worse = (wp1 <= point[0]) & (wp2 <= point[1])
    as_comfortable = wp1 >= point[0]
    return {"dominated_by": intervals(gamt_values, better),
            "dominates": intervals(gamt_values, worse),
            "wp2_of_passive_at_same_wp1": float(wp2[as_comfortable].max())
            if as_comfortable.any() else None}


def tradeoff(sweep: GamtSweep, comparison: Comparison,
             definition=indicators.wp_from_indices) -> list[dict]:
    """The Fig. 1 plane per speed: the passive curve and the semi-active point, and where the
    point lies against the curve (``pareto_position``)."""
    wp1, wp2 = sweep.wp(definition)
    semi = definition(comparison.semi_active["a_w"], comparison.semi_active["tyre_load_ratio"])
    passive = definition(comparison.passive["a_w"], comparison.passive["tyre_load_ratio"])
    rows = []
    for s, speed in enumerate(sweep.speeds):
        point = (float(semi.wp1[s]), float(semi.wp2[s]))
        rows.append({"speed": float(speed), "speed_kmh": float(speed / KMH),
                     "semi_active_wp1": point[0], "semi_active_wp2": point[1],
                     "passive_c_max_wp1": float(passive.wp1[s]),
                     "passive_c_max_wp2": float(passive.wp2[s]),
                     **pareto_position(wp1[s], wp2[s], sweep.gamt, point)})
    return rows


@dataclass(frozen=True)
class MeasuredComparison:
    """Passive vs semi-active on a measured profile.

    path : str - the profile file [-]
    speed : float - travel speed [m/s]
    length : float - profile length [m]
    duration : float - simulated time [s]
    passive, semi_active : dict - metric -> float (see COMPARISON_KEYS for units)
    class_estimate : dict - fitted ISO 8608 level and class, or the reason none was fitted
    """

    path: str
    speed: float
    length: float
    duration: float
    passive: dict
    semi_active: dict
    class_estimate: dict

    def change_percent(self) -> dict[str, float]:
        """Semi-active vs passive per metric [%] (NaN where the passive value is 0)."""
        return {k: float(percent_change(self.semi_active[k], self.passive[k]))
                for k in self.passive}


def load_profile(path, speed: float, distance_unit=None, height_unit=None) -> roads.Measured:
    """A measured road from a file: ``.crg`` via OpenCRG, anything else as CSV.

    path : str or PathLike - the profile file [-]
    speed : float - travel speed [m/s]
    distance_unit, height_unit : str or None - CSV units when its header has none [-]
    """
    path = pathlib.Path(path)
    if not path.is_file():
        raise ParameterError(f"ride study: the measured profile {os.fspath(path)!r} does not "
                             "exist; give the path of a CSV (distance [m], height [mm]) or "
                             ".crg file")
    if path.suffix.lower() == ".crg":
        return roads.Measured.from_crg(path, speed)
    return roads.Measured.from_csv(path, speed, distance_unit=distance_unit,
                                   height_unit=height_unit)


def _class_estimate(road: roads.Measured) -> dict:
    try:
        estimate = iso8608.estimate_class(road.distance, road.height)
    except ParameterError as error:
        return {"gd_n0": None, "road_class": None, "note": str(error)}
    return {"gd_n0": estimate.gd_n0, "road_class": estimate.road_class, "note": ""}


def check_profile(settings: RideSettings, where: str = "ride study: `profile`",
                  speed_name: str = "`profile_speed`", speed: str | None = None) \
        -> roads.Measured:
    """The measured road of ``settings.profile``, loaded now so that a malformed file, one too
    short or too long for ``PROFILE_MIN_STEPS`` to ``MAX_STEPS`` steps, or too finely sampled
    for its speed fails before a study runs.

    settings : RideSettings - ``profile``, its units, ``profile_speed`` and ``dt`` [-]
    where : str - how messages name the profile, e.g. "paper: `--profile`" [-]
    speed_name : str - how messages name the speed, e.g. "`--profile-speed`" [-]
    speed : str or None - the speed with its unit as messages give it; None: in m/s [-]
    """
    from ..engine.batch import MAX_STEPS, check_road_step

    where = f"{where}={str(settings.profile)!r}"
    speed = f"{speed_name}={speed or f'{settings.profile_speed:g} m/s'}"
    try:
        road = load_profile(settings.profile, settings.profile_speed,
                            settings.profile_distance_unit, settings.profile_height_unit)
    except (OSError, ValueError) as error:  # ParameterError, or a file that is not text
        raise ParameterError(f"{where} is not a road profile: {error}") from None
    steps = math.floor(road.natural_duration / settings.dt + 1e-9)
    if not PROFILE_MIN_STEPS <= steps <= MAX_STEPS:
        raise ParameterError(
            f"{where} lasts {road.natural_duration:.4g} s at {speed}, {steps} steps of "
            f"{settings.dt:g} s; the ride study needs {PROFILE_MIN_STEPS} to {MAX_STEPS:.0e}: "
            "use another profile or speed")
    try:
        check_road_step(road, settings.dt)
    except ParameterError as error:
        raise ParameterError(f"{where} at {speed}: {error}; lower {speed_name} or give a less "
                             "finely sampled profile") from None
    return road


def run_measured(settings: RideSettings, car: QuarterCar | None = None) \
        -> MeasuredComparison | None:
    """The seed's law vs passive on the measured profile of ``settings.profile``; None when
    no profile is given (nothing is synthesised in its place).

    settings : RideSettings - ``profile``, ``profile_speed`` and the dampers [-]
    car : QuarterCar or None - the vehicle; None: the seed's Table 1 car [-]
    """
    if settings.profile is None:
        return None
    car = car or seed_car()
    road = check_profile(settings)
    steps = math.floor(road.natural_duration / settings.dt + 1e-9)
    duration = steps * settings.dt
    passive, semi = _pair(car, settings, road, duration, [])
    shape = (1, 1)  # one case, pooled over a one-seed axis
    return MeasuredComparison(
        settings.profile, settings.profile_speed, float(road.distance[-1] - road.distance[0]),
        duration, {k: float(v[0]) for k, v in pool_metrics(passive.summary, shape).items()},
        {k: float(v[0]) for k, v in pool_metrics(semi.summary, shape).items()},
        _class_estimate(road))


def gamt_of_passive(car: QuarterCar, c_max: float) -> float:
    """GAMT of the passive reference damper [-]; c_max [N s/m]."""
    return float(gamt(car, c_max))


def band_sensitivity(settings: RideSettings, car: QuarterCar | None = None,
                     damping: float | None = None, wide_band=WIDE_BAND) -> list[dict]:
    """How much the road's spatial band limits the indices, per speed (spectral integrals of
    the linear car, no simulation): index with the default band / index with ``wide_band``.

    settings : RideSettings - road level and speeds [-]
    car : QuarterCar or None - the vehicle; None: the seed's Table 1 car [-]
    damping : float or None - passive damping; None: ``settings.c_max`` [N s/m]
    wide_band : tuple of 2 floats - the wider spatial band [cycles/m]
    """
    car = car or seed_car()
    damping = settings.c_max if damping is None else damping
    rows = []
    for speed in settings.speeds:
        usual = spectral_rms(car, damping, settings.gd_n0, speed, iso8608.DEFAULT_BAND)
        wide = spectral_rms(car, damping, settings.gd_n0, speed, wide_band)
        rows.append({"speed": float(speed), "speed_kmh": float(speed / KMH),
                     "a_w_ratio": usual["weighted_body_acceleration_rms"]
                     / wide["weighted_body_acceleration_rms"],
                     "tyre_load_ratio_ratio": usual["dynamic_tyre_load_ratio"]
                     / wide["dynamic_tyre_load_ratio"],
                     "band": list(iso8608.DEFAULT_BAND), "wide_band": list(wide_band)})
    return rows
