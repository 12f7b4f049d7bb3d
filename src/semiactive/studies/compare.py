"""Every control law of the library against the passive damper, on the same roads, for two cars.

- ``law_entries``: each class of ``control.LAWS`` (Skyhook in its on-off and clipped forms, the
  seed's law also on the seed's own damper range) with the damper it needs: on-off laws on a
  ``TwoState``, continuous laws on a ``Continuous`` damper of the same range, the active LQR on
  an ideal force actuator, passive on a ``Linear`` damper at the car's nominal coefficient.
- ``run_comparison``: every law on the seed's chirp, a road step, a haversine bump and ISO 8608
  roads at 30-120 km/h (several seeds, one batch per law); a_w, VDV, dynamic tyre load,
  suspension travel and peak jerk, each relative to the passive row of the same car and road
  in the same run; the best law per metric and the laws that lose to passive.
- ``run_gains``: steady-state sine gains of every law (``frequency.frequency_response``) and
  their ratio to passive, with geometric means over frequency bands.
- ``run_study``: the table, the gains of every car and the seed's law near its 7.45-7.5 Hz
  jump (``studies.compare_hysteresis``).

- ``run_car_comparison``: the same laws on half and full cars (``CarCompareSettings``), every
  corner with the law and damper of its equivalent quarter car at that corner's passive
  coefficient, on a bump (the rear axle a wheelbase later) and ISO 8608 roads (two coherent
  tracks for the full car); the body's comfort metrics and each corner's tyre load and travel.

Compute only; figures are in ``report.compare_figures``, HTML in ``report.compare_section``.
Nothing is tuned to favour a law: the damper range is set per car from its cited passive
coefficient, and every verdict is computed from the runs.
"""

from __future__ import annotations

import functools
import math
import time
from dataclasses import dataclass, field

import numpy as np

from .. import _workers, control, dampers, iso8608, roads
from .._validation import check_choice
from ..engine import build
from ..exceptions import ParameterError
from ..parameter_sets import load, parameter_sets
from ..simulate import compile_ahead as start_compiling
from ..simulate import simulate
from ..vehicle import STANDARD_GRAVITY, QuarterCar, gamt
from . import frequency as freq
from . import ride
from .change import percent_change
from .compare_hysteresis import (HysteresisSettings, HysteresisStudy, check_integers,
                                 check_numbers, run_hysteresis)
from .ride import KMH

METRIC_KEYS = {
    "a_w": ride.COMPARISON_KEYS["a_w"],
    "vdv": ride.COMPARISON_KEYS["vdv"],
    "tyre_load_ratio": ride.COMPARISON_KEYS["tyre_load_ratio"],
    "travel_rms": ride.COMPARISON_KEYS["travel_rms"],
    "travel_peak": ride.COMPARISON_KEYS["travel_peak"],
    "jerk_peak": ("body_jerk_peak", "m/s^3"),
    "body_acceleration_peak": ride.COMPARISON_KEYS["body_acceleration_peak"],
    "lift_off_share": ride.COMPARISON_KEYS["lift_off_share"],
    "power_mean": ("damper_power_mean", "W"),
    "power_peak": ("damper_power_peak", "W"),
}
"""Metrics of every row: name -> (summary key, unit); pooled over seeds by
``ride.pool_metrics``."""
TABLE_METRICS = ("a_w", "vdv", "tyre_load_ratio", "travel_rms", "travel_peak", "jerk_peak")
"""The metrics of the comparison table, each relative to passive (lower is better)."""
FREQUENCY_BANDS = ((0.5, 2.0), (2.0, 8.0), (8.0, 20.0))
"""Bands of the frequency-resolved gains: body mode, between the modes, wheel hop [Hz]."""
JERK_GRID_LIMIT = 1.5
"""Peak jerk growing more than this when the step is halved is set by the grid, not the law [-]."""


class _SharedSettings:
    """What the quarter cars' (``CompareSettings``) and the half and full cars'
    (``CarCompareSettings``) comparison settings share: the checks of their common fields and
    the ISO-road part."""

    def _check_shared(self, owner: str):
        """Check (and normalise the ``speeds`` of) the fields both settings have, in the name
        of ``owner``; ParameterError on the first that breaks its rule."""
        if not isinstance(self.seed_range_row, bool):
            raise ParameterError(f"{owner}: `seed_range_row`={self.seed_range_row!r} must be "
                                 "True or False")
        iso8608.check_road_class(owner, self.road_class)
        object.__setattr__(self, "speeds", ride._speeds(owner, self.speeds))
        kmh = [round(v / KMH) for v in self.speeds]
        if len(set(kmh)) != len(kmh):
            raise ParameterError(f"{owner}: `speeds` must differ by at least 1 km/h (they name "
                                 f"the rows), got {[round(v / KMH, 2) for v in self.speeds]}")
        check_numbers(owner, self, {
            "soft_ratio": ("positive", "-"), "firm_ratio": ("positive", "-"),
            "active_force_ratio": ("positive", "-"), "duration": ("positive", "s"),
            "transient_duration": ("positive", "s"), "bump_height": ("finite", "m"),
            "bump_length": ("positive", "m"), "bump_speed": ("positive", "m/s"),
            "bump_start": ("non_negative", "s"), "dt": ("positive", "s")})
        check_integers(owner, self, {"seeds": 1})
        if not self.soft_ratio < 1.0 < self.firm_ratio:
            raise ParameterError(
                f"{owner}: need `soft_ratio` < 1 < `firm_ratio` (the semi-active range around "
                f"the passive damper), got {self.soft_ratio} and {self.firm_ratio}")
        if self.dt > 5e-3:
            raise ParameterError(f"{owner}: `dt`={self.dt} s is too coarse for the ISO 2631-1 "
                                 "Wk weighting (sample rate >= 200 Hz): use dt <= 0.005 s")

    def ride_settings(self) -> ride.RideSettings:
        """The ISO-road part as ``RideSettings``, for ``ride.iso_road``."""
        return ride.RideSettings(road_class=self.road_class, speeds=self.speeds,
                                 seeds=self.seeds, duration=self.duration, dt=self.dt)


@dataclass(frozen=True)
class CompareSettings(_SharedSettings):
    """Settings of the law comparison (SI units).

    cars : tuple of str - parameter sets compared [-]
    soft_ratio : float - c_min of the semi-active damper / the car's passive coefficient [-]
    firm_ratio : float - c_max / the passive coefficient [-]
    active_force_ratio : float - largest force of the active actuator / the sprung weight m1 g [-]
    seed_range_row : bool - also run the seed's law on the seed's range (1-100 % of passive) [-]
    speeds : tuple of float - ISO road speeds; default 30, 60, 90, 120 km/h [m/s]
    road_class : str - ISO 8608 class of the random roads (geometric-mean level) [-]
    seeds : int - road realisations per speed [-]
    duration : float - simulated time per ISO road run [s]
    transient_duration : float - simulated time of the step and the bump [s]
    step_height : float - road step height [m]
    step_time : float - time of the step [s]
    bump_height : float - haversine bump height [m]
    bump_length : float - bump length [m]
    bump_speed : float - speed over the bump [m/s]
    bump_start : float - time the tyre reaches the bump [s]
    dt : float - step of every road run; <= 5 ms for the Wk weighting [s]
    frequency_min, frequency_max : float - band of the sine gains [Hz]
    frequency_count : int - log-spaced sine frequencies [-]
    sine_amplitude : float - road sine amplitude of the gains [m]
    frequency_dt : float - step of the sine runs [s]
    settle_time : float - start-up time left out of the sine gains [s]
    window : float - averaging time of the sine gains [s]
    hysteresis : HysteresisSettings - the 7.45-7.5 Hz study
    """

    cars: tuple = ("goszczak2020", "megane")
    soft_ratio: float = 0.25
    firm_ratio: float = 2.0
    active_force_ratio: float = 1.0
    seed_range_row: bool = True
    speeds: tuple = (30 * KMH, 60 * KMH, 90 * KMH, 120 * KMH)
    road_class: str = "C"
    seeds: int = 4
    duration: float = 100.0
    transient_duration: float = 3.0
    step_height: float = 0.05
    step_time: float = 0.5
    bump_height: float = 0.05
    bump_length: float = 1.0
    bump_speed: float = 30 * KMH
    bump_start: float = 0.5
    dt: float = 1e-3
    frequency_min: float = 0.5
    frequency_max: float = 20.0
    frequency_count: int = 30
    sine_amplitude: float = 0.01
    frequency_dt: float = 5e-4
    settle_time: float = 10.0
    window: float = 5.0
    hysteresis: HysteresisSettings = field(default_factory=HysteresisSettings)

    def __post_init__(self):
        owner = "CompareSettings"
        cars = (self.cars,) if isinstance(self.cars, str) else tuple(self.cars)
        if not cars:
            raise ParameterError(f"{owner}: `cars` is empty; give at least one parameter set")
        for name in cars:
            check_choice(owner, "cars", name, list(parameter_sets()))
        object.__setattr__(self, "cars", cars)
        self._check_shared(owner)
        check_numbers(owner, self, {
            "step_height": ("finite", "m"), "step_time": ("non_negative", "s"),
            "frequency_min": ("positive", "Hz"), "frequency_max": ("positive", "Hz"),
            "sine_amplitude": ("positive", "m"), "frequency_dt": ("positive", "s"),
            "settle_time": ("non_negative", "s"), "window": ("positive", "s")})
        check_integers(owner, self, {"frequency_count": 2})
        if self.frequency_max <= self.frequency_min:
            raise ParameterError(f"{owner}: `frequency_max`={self.frequency_max} Hz must "
                                 f"exceed `frequency_min`={self.frequency_min} Hz")
        if self.transient_duration <= max(self.step_time, self.bump_start):
            raise ParameterError(f"{owner}: `transient_duration`={self.transient_duration} s "
                                 "must outlast the step and the start of the bump")
        if not isinstance(self.hysteresis, HysteresisSettings):
            raise ParameterError(f"{owner}: `hysteresis` must be a HysteresisSettings")


# --- cars and laws ------------------------------------------------------------------------------


@dataclass(frozen=True)
class CarSetup:
    """One car of the comparison and its dampers.

    name : str - parameter set [-]
    title : str - its title [-]
    car : QuarterCar - the vehicle
    passive : float - passive coefficient, the parameter set's nominal damper [N s/m]
    c_min, c_max : float - the semi-active range shared by every law [N s/m]
    max_force : float - largest force of the active actuator [N]
    gamt_passive : float - GAMT of the passive damper (seed's Eq. 1) [-]
    damping_ratios : tuple of 3 float - body damping ratio c / (2 sqrt(k1 m1)) of c_min,
        passive and c_max [-]
    """

    name: str
    title: str
    car: QuarterCar
    passive: float
    c_min: float
    c_max: float
    max_force: float
    gamt_passive: float
    damping_ratios: tuple


def car_setup(name: str, settings: CompareSettings) -> CarSetup:
    """The car ``name`` with its passive coefficient and the semi-active range around it."""
    entry = load(name)
    car, passive = entry.car, entry.damping
    critical = 2.0 * math.sqrt(car.spring_stiffness * car.sprung_mass)
    c_min, c_max = settings.soft_ratio * passive, settings.firm_ratio * passive
    return CarSetup(name, entry.title, car, passive, c_min, c_max,
                    settings.active_force_ratio * car.sprung_mass * STANDARD_GRAVITY,
                    float(gamt(car, passive)),
                    tuple(c / critical for c in (c_min, passive, c_max)))


@dataclass(frozen=True)
class LawEntry:
    """One row of the comparison: a law and the damper it runs on.

    key : str - identifier [-]
    label : str - name in tables and legends [-]
    law : Controller - the control law
    damper : Damper - its damper
    kind : str - "passive", "on-off", "continuous" or "active" [-]
    citation : str - the law's source [-]
    """

    key: str
    label: str
    law: control.Controller
    damper: dampers.Damper
    kind: str
    citation: str


def law_entries(setup: CarSetup, seed_range_row: bool = True) -> tuple[LawEntry, ...]:
    """Every law of ``control.LAWS`` for one car: passive on Linear(passive); on-off laws on
    TwoState(c_min, c_max); continuous laws on Continuous(c_min, c_max); the active LQR on
    Active(max_force). Skyhook appears on-off and clipped (gain = c_max); the seed's law also
    on the seed's own range, TwoState(0.01 passive, passive), when ``seed_range_row``."""
    laws = [("passive", "Passive", control.Passive()),
            ("sign_switching", "SignSwitching (seed)", control.SignSwitching()),
            ("power_driven", "PowerDriven", control.PowerDriven()),
            ("skyhook", "Skyhook on-off", control.Skyhook()),
            ("skyhook_clipped", "Skyhook clipped", control.Skyhook(gain=setup.c_max)),
            ("groundhook", "Groundhook on-off", control.Groundhook()),
            ("hybrid_hook", "HybridHook (alpha 0.5)", control.HybridHook(alpha=0.5)),
            ("add", "ADD", control.ADD()),
            ("skyhook_add", "SkyhookADD", control.SkyhookADD()),
            ("clipped_lqr", "ClippedLQR", control.ClippedLQR()),
            ("active_lqr", "ActiveLQR (active)", control.ActiveLQR())]
    entries = []
    for key, label, law in laws:
        if isinstance(law, control.Passive):
            damper, kind = dampers.Linear(setup.passive), "passive"
        elif type(law).active:
            damper, kind = dampers.Active(max_force=setup.max_force), "active"
        elif law.on_off:
            damper, kind = dampers.TwoState(setup.c_min, setup.c_max), "on-off"
        else:
            damper, kind = dampers.Continuous(setup.c_min, setup.c_max), "continuous"
        entries.append(LawEntry(key, label, law, damper, kind, type(law).citation))
        if key == "sign_switching" and seed_range_row:
            entries.append(LawEntry(
                "sign_switching_seed_range", "SignSwitching, seed range", law,
                dampers.TwoState(0.01 * setup.passive, setup.passive), "on-off",
                type(law).citation))
    return tuple(entries)


# --- the comparison table -----------------------------------------------------------------------


@dataclass(frozen=True)
class RoadCase:
    """A road of the table: key, label and the simulated time.

    key : str - "chirp", "step", "bump" or "iso_<speed km/h>" [-]
    label : str - description [-]
    duration : float - simulated time [s]
    """

    key: str
    label: str
    duration: float


def road_cases(settings: CompareSettings) -> tuple[RoadCase, ...]:
    """The roads of the table, in order."""
    chirp = roads.Chirp()
    cases = [RoadCase("chirp", f"seed chirp {chirp.amplitude * 100:g} cm, "
                      f"{chirp.start_frequency:g}-{chirp.end_frequency:g} Hz",
                      float(chirp.natural_duration)),
             RoadCase("step", f"step {settings.step_height * 100:g} cm",
                      settings.transient_duration),
             RoadCase("bump", f"bump {settings.bump_height * 100:g} cm x "
                      f"{settings.bump_length:g} m at {settings.bump_speed / KMH:.0f} km/h",
                      settings.transient_duration)]
    cases += [RoadCase(f"iso_{v / KMH:.0f}", f"ISO {settings.road_class} at {v / KMH:.0f} km/h",
                       settings.duration) for v in settings.speeds]
    return tuple(cases)


def _pooled(result, shape):
    return ride.pool_metrics(result.summary, shape, METRIC_KEYS)


def run_law_on_roads(setup: CarSetup, entry: LawEntry, settings: CompareSettings) -> dict:
    """One law on every road of ``road_cases``: road key -> metric -> value [METRIC_KEYS units],
    plus "iso_offset" -> the largest |mean suspension deflection| of an ISO run [m]."""
    car, damper, law, dt = setup.car, entry.damper, entry.law, settings.dt
    out = {}
    transients = {"chirp": (roads.Chirp(), None),
                  "step": (roads.Step(settings.step_height, settings.step_time),
                           settings.transient_duration),
                  "bump": (roads.Bump(settings.bump_height, settings.bump_length,
                                      settings.bump_speed, settings.bump_start),
                           settings.transient_duration)}
    for key, (road, duration) in transients.items():
        result = simulate(car, damper, law, road, duration=duration, dt=dt, signals=[])
        out[key] = {k: float(v[0]) for k, v in _pooled(result, (1, 1)).items()}
    speeds = np.asarray(settings.speeds)
    road = ride.iso_road(settings.ride_settings(), speeds[:, None],
                         np.arange(1, settings.seeds + 1)[None, :])
    result = simulate(car, damper, law, road, duration=settings.duration, dt=dt,
                      signals=["suspension_deflection"], initial_state="road")
    pooled = _pooled(result, result.batch_shape)
    for s, speed in enumerate(speeds):
        out[f"iso_{speed / KMH:.0f}"] = {k: float(v[s]) for k, v in pooled.items()}
    out["iso_offset"] = float(np.abs(result["suspension_deflection"].mean(axis=-1)).max())
    return out


@dataclass(frozen=True)
class TableRow:
    """One (car, road, law) row.

    car, road, law : str - keys of the car, the road and the law [-]
    values : dict - metric -> value [METRIC_KEYS units]
    change : dict - metric -> change against the passive row of the same car and road in the
        same run, 100 (value / passive - 1); NaN where the passive value is 0 [%]
    """

    car: str
    road: str
    law: str
    values: dict
    change: dict


@dataclass(frozen=True)
class Finding:
    """The best semi-active law for one car, road group and metric.

    car : str - parameter set [-]
    group : str - "chirp", "step", "bump" or "iso" (every ISO speed) [-]
    metric : str - one of TABLE_METRICS [-]
    law : str - the semi-active law with the lowest mean change over the group's roads
        (passive and the active law excluded) [-]
    change : tuple (low, high) - its change against passive over the group's roads [%]
    beats_passive : bool - its change is < 0 on every road of the group [-]
    active_change : tuple (low, high) - the active LQR's change, the upper reference [%]
    worse_than_passive : tuple of str - semi-active laws with a change > 0 on a road of the
        group [-]
    """

    car: str
    group: str
    metric: str
    law: str
    change: tuple
    beats_passive: bool
    active_change: tuple
    worse_than_passive: tuple


def road_group(key: str) -> str:
    """The group of a road key: "iso" for every ISO speed, else the key itself [-]."""
    return "iso" if key.startswith("iso_") else key


class _LawTable:
    """What the quarter-car and the car comparison tables answer alike, from their ``rows``
    (one per car, road and law, each with its ``change`` against passive), ``roads`` and
    ``laws``."""

    def row(self, car: str, road: str, law: str):
        """The row of one car, road and law."""
        try:
            return self._rows_by_key[car, road, law]
        except KeyError:
            raise KeyError(f"no row for car {car!r}, road {road!r}, law {law!r}") from None

    @functools.cached_property
    def _rows_by_key(self) -> dict:
        """(car, road, law) -> row, made once per table (its rows never change)."""
        return {(r.car, r.road, r.law): r for r in self.rows}

    @functools.cached_property
    def _findings_by_key(self) -> dict:
        """(car, group, metric) -> Finding of ``findings``, made once per table."""
        return {(f.car, f.group, f.metric): f for f in self.findings()}

    @property
    def groups(self) -> list[str]:
        """Road groups in table order (of "chirp", "step", "bump", "iso") [-]."""
        return list(dict.fromkeys(road_group(r.key) for r in self.roads))

    def semi_active(self, car: str) -> list[str]:
        """Keys of the semi-active laws of ``car`` (on-off and continuous) [-]."""
        return [e.key for e in self.laws[car] if e.kind in ("on-off", "continuous")]

    def changes(self, car: str, group: str, law: str, metric: str) -> np.ndarray:
        """Change of ``law`` against passive on each road of ``group`` [%]."""
        return np.array([self.row(car, r.key, law).change[metric] for r in self.roads
                         if road_group(r.key) == group])

    def change_range(self, car: str, group: str, law: str, metric: str) -> tuple:
        """(lowest, highest) change of ``law`` over the roads of ``group``; NaN when the
        metric is not excited there [%]."""
        values = self.changes(car, group, law, metric)
        if np.all(np.isnan(values)):
            return math.nan, math.nan
        return float(np.nanmin(values)), float(np.nanmax(values))

    def finding(self, car: str, group: str, metric: str) -> Finding:
        """The finding of one car, road group and metric."""
        try:
            return self._findings_by_key[car, group, metric]
        except KeyError:
            raise KeyError(f"no finding for {car!r}, {group!r}, {metric!r}") from None

    def dominating(self, car: str, group: str) -> list[str]:
        """Semi-active laws better than passive in a_w, tyre load and RMS travel at once on
        every road of ``group`` (for a car: the seat's a_w, the worst corner's tyre load and
        travel) [-]."""
        return [k for k in self.semi_active(car)
                if all(np.all(self.changes(car, group, k, m) < 0)
                       for m in ("a_w", "tyre_load_ratio", "travel_rms"))]


@dataclass(frozen=True)
class ComparisonTable(_LawTable):
    """Every law on every road for every car.

    settings : CompareSettings - the settings of the run
    setups : tuple of CarSetup - the cars and their dampers
    laws : dict - car -> tuple of LawEntry, in table order
    roads : tuple of RoadCase - the roads, in table order
    rows : tuple of TableRow - one per (car, road, law)
    jerk_grid_ratio : dict - car -> law -> peak jerk on the chirp at dt / 2 over that at dt [-]
    iso_offset : dict - car -> law -> largest |mean suspension deflection| on the ISO roads [m]
    elapsed : float - wall time, compilation included [s]
    """

    settings: CompareSettings
    setups: tuple
    laws: dict
    roads: tuple
    rows: tuple
    jerk_grid_ratio: dict
    iso_offset: dict
    elapsed: float

    def findings(self) -> list[Finding]:
        """Per car, road group and table metric: the best semi-active law and who loses."""
        out = []
        for setup in self.setups:
            semi = self.semi_active(setup.name)
            for group in self.groups:
                for metric in TABLE_METRICS:
                    changes = {k: self.changes(setup.name, group, k, metric) for k in semi}
                    best = min(changes, key=lambda k: float(np.mean(changes[k])))
                    out.append(Finding(
                        setup.name, group, metric, best,
                        self.change_range(setup.name, group, best, metric),
                        bool(np.all(changes[best] < 0)),
                        self.change_range(setup.name, group, "active_lqr", metric),
                        tuple(k for k in semi if np.any(changes[k] > 0))))
        return out

    def iso_offset_share(self, car: str) -> dict[str, float]:
        """law -> largest |mean suspension deflection| of its ISO runs over its smallest RMS
        travel on the ISO roads [-]."""
        iso = [r.key for r in self.roads if road_group(r.key) == "iso"]
        return {e.key: self.iso_offset[car][e.key]
                / min(self.row(car, k, e.key).values["travel_rms"] for k in iso)
                for e in self.laws[car]}

    def grid_set_jerk(self, car: str) -> list[str]:
        """Laws whose peak jerk grows by more than ``JERK_GRID_LIMIT`` when the step halves."""
        return [k for k, v in self.jerk_grid_ratio[car].items() if v > JERK_GRID_LIMIT]


def compile_ahead(settings: CompareSettings | None = None) -> None:
    """Start compiling the kernels of ``run_study`` in worker processes
    (``simulate.compile_ahead``): the law and damper of every row of every car (the gains and
    the hysteresis runs use the same kernels)."""
    settings = settings or CompareSettings()
    for name in settings.cars:
        setup = car_setup(name, settings)
        for entry in law_entries(setup, settings.seed_range_row):
            start_compiling(setup.car, entry.damper, entry.law, roads.Chirp(), dt=settings.dt,
                            signals=[])


def run_comparison(settings: CompareSettings | None = None) -> ComparisonTable:
    """Every law of ``law_entries`` on every road of ``road_cases`` for every car of
    ``settings.cars``; changes relative to the passive row of the same run."""
    settings = settings or CompareSettings()
    start = time.perf_counter()
    setups = tuple(car_setup(name, settings) for name in settings.cars)
    cases = road_cases(settings)
    rows, laws, jerk, offset = [], {}, {}, {}
    for setup in setups:
        entries = law_entries(setup, settings.seed_range_row)
        laws[setup.name] = entries
        runs = {e.key: run_law_on_roads(setup, e, settings) for e in entries}
        for road in cases:
            passive = runs["passive"][road.key]
            for e in entries:
                values = runs[e.key][road.key]
                rows.append(TableRow(setup.name, road.key, e.key, values,
                                     {m: float(percent_change(values[m], passive[m]))
                                      for m in values}))
        jerk[setup.name] = {e.key: _jerk_grid_ratio(setup, e, settings) for e in entries}
        offset[setup.name] = {e.key: runs[e.key]["iso_offset"] for e in entries}
    return ComparisonTable(settings, setups, laws, cases, tuple(rows), jerk, offset,
                           time.perf_counter() - start)


def _jerk_grid_ratio(setup, entry, settings):
    """Peak body jerk on the chirp at dt / 2 over that at dt [-]."""
    peaks = [simulate(setup.car, entry.damper, entry.law, roads.Chirp(), dt=dt, signals=[],
                      comfort_weighting=None).summary["body_jerk_peak"][0]
             for dt in (settings.dt, settings.dt / 2)]
    return float(peaks[1] / peaks[0])


# --- frequency-resolved gains --------------------------------------------------------------------


@dataclass(frozen=True)
class GainComparison:
    """Steady-state sine gains of every law of one car.

    car : str - parameter set [-]
    frequency : ndarray (F,) - road frequencies [Hz]
    amplitude : float - road amplitude [m]
    responses : dict - law key -> FrequencyResponse (from rest, ``frequency_response``)
    offset_tolerance : float - |mean deflection| / amplitude above which a response is offset [-]
    """

    car: str
    frequency: np.ndarray
    amplitude: float
    responses: dict
    offset_tolerance: float

    def ratio(self, law: str, output: str) -> np.ndarray:
        """Gain of ``law`` over the passive gain, (F,); < 1: the law is better [-]."""
        return self.responses[law].gains[output][0] / self.responses["passive"].gains[output][0]

    def band_ratios(self) -> dict:
        """law -> output -> geometric mean of ``ratio`` over each of FREQUENCY_BANDS [-]."""
        out = {}
        for law in self.responses:
            out[law] = {}
            for output in freq.OUTPUTS:
                ratio = self.ratio(law, output)
                out[law][output] = [
                    float(np.exp(np.mean(np.log(ratio[(self.frequency >= a)
                                                      & (self.frequency <= b)]))))
                    for a, b in FREQUENCY_BANDS]
        return out

    def offsets(self) -> dict:
        """law -> frequency ranges where the response settles offset from neutral, |mean
        deflection| > offset_tolerance x amplitude [Hz]; and the largest |mean| / amplitude."""
        out = {}
        for law, response in self.responses.items():
            mean = np.abs(response.mean_deflection[0])
            out[law] = {"ranges": freq.intervals(self.frequency, mean > self.offset_tolerance),
                        "largest": float(mean.max())}
        return out


def run_gains(setup: CarSetup, settings: CompareSettings, entries=None) -> GainComparison:
    """Sine gains of every law of ``law_entries`` (or ``entries``) for one car, from rest."""
    entries = entries or law_entries(setup, settings.seed_range_row)
    frequency = freq.sine_frequencies(settings.frequency_min, settings.frequency_max,
                                      settings.frequency_count)
    responses = {e.key: freq.frequency_response(
        setup.car, e.damper, e.law, frequency, (settings.sine_amplitude,),
        settle_time=settings.settle_time, window=settings.window, dt=settings.frequency_dt,
        label=e.label) for e in entries}
    return GainComparison(setup.name, frequency, settings.sine_amplitude, responses,
                          settings.hysteresis.offset_tolerance)


# --- everything ---------------------------------------------------------------------------------


@dataclass(frozen=True)
class CompareStudy:
    """The whole comparison: the table, the gains per car and the 7.45-7.5 Hz study.

    table : ComparisonTable
    gains : dict - car -> GainComparison
    hysteresis : HysteresisStudy
    elapsed : float - wall time of everything, compilation included [s]
    """

    table: ComparisonTable
    gains: dict
    hysteresis: HysteresisStudy
    elapsed: float


def run_study(settings: CompareSettings | None = None) -> CompareStudy:
    """Run the hysteresis study, the table and the gains of every car. With the kernels
    compiled, the hysteresis study is handed to the package's worker processes
    (``_workers.Job``; there its reference runs run one after the other) while this process
    runs the table and the gains, and runs here if no worker has started it by then. While
    the workers still compile kernels that ``compile_ahead`` asked for (a cold cache), this
    process takes it back and runs it first, its reference runs in parallel: it needs only
    the seed's kernel, compiled first, and the workers are busy. No result depends on where
    it runs."""
    settings = settings or CompareSettings()
    start = time.perf_counter()
    hysteresis = _workers.Job(run_hysteresis, (settings.hysteresis,))
    if build.compiling():
        hysteresis.take_back()
    table = run_comparison(settings)
    gains = {setup.name: run_gains(setup, settings, table.laws[setup.name])
             for setup in table.setups}
    return CompareStudy(table, gains, hysteresis.result(), time.perf_counter() - start)


# --- half and full cars -------------------------------------------------------------------------

CAR_MODELS = ("half_car", "full_car")
"""The parameter-set models of ``run_car_comparison`` (``parameter_sets(model)``) [-]."""
CAR_BODY_METRICS = {
    "a_w": ("weighted_seat_acceleration_rms", "m/s^2"),
    "vdv": ("weighted_seat_acceleration_vdv", "m/s^1.75"),
    "pitch_a_w": ("weighted_pitch_acceleration_rms", "rad/s^2"),
    "roll_a_w": ("weighted_roll_acceleration_rms", "rad/s^2"),
    "vtv": ("vibration_total_value", "m/s^2"),
}
"""Body metrics of a car row: name -> (summary key, unit); a_w and VDV at the seat (Wk), pitch
and roll a_w (We), the ISO 2631-1 vibration total value; roll for the full car only."""
CAR_CORNER_METRICS = {
    "tyre_load_ratio": ("dynamic_tyre_load_ratio", "-"),
    "travel_rms": ("suspension_deflection_rms", "m"),
    "travel_peak": ("suspension_deflection_peak", "m"),
    "lift_off_share": ("tyre_lift_off_share", "-"),
}
"""Corner metrics of a car row: name -> (summary key, unit), one value per corner; the row's
value is that of the worst corner (the largest)."""
CAR_TABLE_METRICS = ("a_w", "vdv", "pitch_a_w", "roll_a_w", "vtv", "tyre_load_ratio",
                     "travel_rms", "travel_peak")
"""The metrics of the car table, each relative to passive (lower is better); the corner
metrics at the worst corner."""
CAR_CORNER_TABLE_METRICS = ("tyre_load_ratio", "travel_rms")
"""The corner metrics the report gives per corner [-]."""
LAW_KEYS = ("passive", "sign_switching", "sign_switching_seed_range", "power_driven", "skyhook",
            "skyhook_clipped", "groundhook", "hybrid_hook", "add", "skyhook_add", "clipped_lqr",
            "active_lqr")
"""Keys of the rows of ``law_entries``, in table order [-]."""
WARM_UP = 2.0
"""Default warm-up of a car's ISO runs, when longer than the rear axle's delay + 1 s [s]."""
NEGLIGIBLE = 1e-12
"""A passive value below this [metric unit] is not excited (e.g. roll on identical tracks): its
changes are NaN, not a ratio of round-off [-]."""


def _vehicle_names() -> list[str]:
    return [name for model in CAR_MODELS for name in parameter_sets(model)]


def _check_vehicle(owner: str, car):
    """A half or full car's name or ``VehicleParameterSet``; ParameterError otherwise."""
    from ..cars import FullCar, HalfCar
    from ..parameter_sets import VehicleParameterSet

    if isinstance(car, VehicleParameterSet):
        return car
    if isinstance(car, (HalfCar, FullCar)):
        raise ParameterError(
            f"{owner}: `cars` holds a bare {type(car).__name__}, which carries no passive "
            "damping per corner: give its parameter set, e.g. dataclasses.replace("
            "semiactive.parameter_sets.load('ikenaga2000'), car=my_car) (a "
            "VehicleParameterSet), or a name")
    names = _vehicle_names()
    if isinstance(car, str) and car in parameter_sets():
        raise ParameterError(
            f"{owner}: `cars` names {car!r}, a quarter car: run it with CompareSettings "
            f"(run_comparison); the half and full cars are {', '.join(names)}")
    return check_choice(owner, "cars", car, names)


@dataclass(frozen=True)
class CarCompareSettings(_SharedSettings):
    """Settings of the law comparison on half and full cars (SI units).

    cars : tuple - half or full car parameter sets, by name (e.g. "ikenaga2000_half",
        "ikenaga2000") or as ``parameter_sets.VehicleParameterSet`` objects [-]
    laws : tuple of str or None - keys of ``LAW_KEYS`` to run, "passive" among them; None runs
        every law of ``law_entries`` [-]
    soft_ratio, firm_ratio : float - c_min, c_max / each corner's passive coefficient [-]
    active_force_ratio : float - largest force of each corner's actuator / its sprung load [-]
    seed_range_row : bool - also run the seed's law on the seed's range per corner [-]
    speeds : tuple of float - ISO road speeds [m/s]
    road_class : str - ISO 8608 class of the random roads [-]
    seeds : int - road realisations per speed [-]
    duration : float - simulated time per ISO road run [s]
    warm_up : float or None - start of each ISO run left out of the metrics (the car starts
        at rest; at least the rear wheels' delay, wheelbase / slowest speed); None: per car,
        ``WARM_UP`` or that delay + 1 s if longer, in whole steps dt [s]
    coherence : "isotropic", float or callable - left/right coherence gamma^2 of the full
        car's ISO tracks: "isotropic" = ``roads.IsotropicCoherence(car.track_width)``, a number
        in [0, 1], or a function of the spatial frequency [cycles/m]; the half car has one
        track [-]
    transient_duration : float - simulated time of the bump run [s]
    bump_height : float - haversine bump height, across both tracks [m]
    bump_length : float - bump length [m]
    bump_speed : float - speed over the bump, the Tracks speed of the wheelbase delay [m/s]
    bump_start : float - time the front tyres reach the bump [s]
    dt : float - step of every run; <= 5 ms for the Wk weighting [s]
    """

    cars: tuple = ("ikenaga2000_half", "ikenaga2000")
    laws: tuple | None = None
    soft_ratio: float = 0.25
    firm_ratio: float = 2.0
    active_force_ratio: float = 1.0
    seed_range_row: bool = True
    speeds: tuple = (30 * KMH, 60 * KMH, 90 * KMH, 120 * KMH)
    road_class: str = "C"
    seeds: int = 4
    duration: float = 100.0
    warm_up: float | None = None
    coherence: object = "isotropic"
    transient_duration: float = 3.0
    bump_height: float = 0.05
    bump_length: float = 1.0
    bump_speed: float = 30 * KMH
    bump_start: float = 0.5
    dt: float = 1e-3

    def __post_init__(self):
        owner = "CarCompareSettings"
        cars = (self.cars,) if isinstance(self.cars, str) else tuple(self.cars)
        if not cars:
            raise ParameterError(f"{owner}: `cars` is empty; give at least one half or full "
                                 f"car, e.g. ('ikenaga2000',)")
        object.__setattr__(self, "cars", tuple(_check_vehicle(owner, c) for c in cars))
        if self.laws is not None:
            laws = (self.laws,) if isinstance(self.laws, str) else tuple(self.laws)
            for key in laws:
                check_choice(owner, "laws", key, LAW_KEYS)
            if "passive" not in laws:
                raise ParameterError(
                    f"{owner}: `laws`={laws!r} has no 'passive': every change is against the "
                    "passive row of the same run; add 'passive'")
            if len(set(laws)) != len(laws):
                raise ParameterError(f"{owner}: `laws`={laws!r} names a law twice; name each "
                                     "once")
            object.__setattr__(self, "laws", tuple(k for k in LAW_KEYS if k in laws))
        self._check_shared(owner)
        if self.warm_up is not None:
            check_numbers(owner, self, {"warm_up": ("non_negative", "s")})
        if isinstance(self.coherence, str):
            check_choice(owner, "coherence", self.coherence, ["isotropic"])
        elif not callable(self.coherence):
            try:
                value = float(self.coherence)
            except (TypeError, ValueError):
                value = math.nan
            if not 0.0 <= value <= 1.0:
                raise ParameterError(
                    f"{owner}: `coherence`={self.coherence!r} must be 'isotropic', a number "
                    "gamma^2 in [0, 1] (1 identical tracks, 0 independent ones) or a function "
                    "of the spatial frequency [cycles/m]; give e.g. 'isotropic'")
            object.__setattr__(self, "coherence", value)


@dataclass(frozen=True)
class VehicleSetup:
    """One half or full car of the comparison and its dampers, per corner.

    name : str - parameter set [-]
    title : str - its title [-]
    model : str - "half_car" or "full_car" [-]
    car : HalfCar or FullCar - the vehicle
    corners : tuple of CarSetup - each corner as its equivalent quarter car
        (``car.equivalent_quarter_cars()``) with its passive coefficient (the parameter set's
        damping of that corner), c_min, c_max and actuator force, in ``car.corner_names``
        order [-]
    coherence : float, callable or None - the left/right coherence of the ISO tracks; None
        for the half car (one track) [-]
    warm_up : float - start of its ISO runs left out of the metrics [s]
    """

    name: str
    title: str
    model: str
    car: object
    corners: tuple
    coherence: object
    warm_up: float

    @property
    def corner_names(self) -> tuple:
        """The corners, in the car's order [-]."""
        return self.car.corner_names

    @property
    def passive(self) -> tuple:
        """Passive coefficient per corner [N s/m]."""
        return tuple(c.passive for c in self.corners)

    def metrics(self) -> tuple:
        """The table metrics of this car (roll only for the full car) [-]."""
        return tuple(m for m in CAR_TABLE_METRICS
                     if m != "roll_a_w" or "roll" in self.car.body_coordinates)


def vehicle_setup(car, settings: CarCompareSettings) -> VehicleSetup:
    """The half or full car ``car`` (a name or a ``VehicleParameterSet``) with every corner's
    passive coefficient and semi-active range; refuses a bump run or a warm-up too short for
    the rear axle's delay."""
    entry = load(car) if isinstance(car, str) else car
    vehicle, damping = entry.car, tuple(float(c) for c in entry.damping)
    corners = []
    for corner, quarter, passive in zip(vehicle.corner_names,
                                        vehicle.equivalent_quarter_cars(), damping):
        critical = 2.0 * math.sqrt(quarter.spring_stiffness * quarter.sprung_mass)
        c_min, c_max = settings.soft_ratio * passive, settings.firm_ratio * passive
        corners.append(CarSetup(
            f"{entry.name} {corner}", f"{entry.title}, {corner}", quarter, passive, c_min,
            c_max, settings.active_force_ratio * quarter.sprung_mass * STANDARD_GRAVITY,
            float(gamt(quarter, passive)), tuple(c / critical for c in (c_min, passive, c_max))))
    owner = "CarCompareSettings"
    lag = vehicle.wheelbase / settings.bump_speed
    passed = settings.bump_start + (vehicle.wheelbase + settings.bump_length) / settings.bump_speed
    if passed >= settings.transient_duration:
        raise ParameterError(
            f"{owner}: `transient_duration`={settings.transient_duration} s ends before the "
            f"rear axle of {entry.name!r} has passed the bump (at {passed:.3g} s: bump_start + "
            f"(wheelbase {vehicle.wheelbase:g} m + bump_length) / bump_speed, a delay of "
            f"{lag:.3g} s behind the front): give transient_duration >= {math.ceil(passed + 1)} s")
    iso_lag = vehicle.wheelbase / min(settings.speeds)
    warm_up = settings.warm_up
    if warm_up is None:
        warm_up = math.ceil(max(WARM_UP, iso_lag + 1.0) / settings.dt - 1e-9) * settings.dt
    if warm_up >= settings.duration:
        raise ParameterError(
            f"{owner}: `duration`={settings.duration} s is not longer than the warm-up of "
            f"{entry.name!r}'s ISO runs ({warm_up:.3g} s, left out of the metrics: the car "
            f"starts at rest and its rear axle meets the road {iso_lag:.3g} s after the "
            f"front at {min(settings.speeds) / KMH:.0f} km/h): give a duration of at least "
            f"{math.ceil(warm_up + 5)} s, or faster speeds")
    if warm_up < iso_lag:
        raise ParameterError(
            f"{owner}: `warm_up`={settings.warm_up} s is shorter than the rear axle's delay on "
            f"the ISO roads of {entry.name!r} (wheelbase {vehicle.wheelbase:g} m / "
            f"{min(settings.speeds) / KMH:.0f} km/h = {iso_lag:.3g} s), so the metrics would "
            f"include the rear wheels' flat lead-in: give warm_up >= {math.ceil(iso_lag + 1)} s")
    coherence = None
    if entry.model == "full_car":
        coherence = (roads.IsotropicCoherence(vehicle.track_width)
                     if settings.coherence == "isotropic" else settings.coherence)
    return VehicleSetup(entry.name, entry.title, entry.model, vehicle, tuple(corners),
                        coherence, float(warm_up))


@dataclass(frozen=True)
class CarLawEntry:
    """One row of the car comparison: a law on every corner, each corner with the damper
    ``law_entries`` gives its equivalent quarter car.

    key, label, kind, citation : as ``LawEntry`` [-]
    laws : dict - corner -> Controller (the same law; Skyhook clipped's gain is that corner's
        c_max) [-]
    dampers : dict - corner -> Damper [-]
    """

    key: str
    label: str
    kind: str
    citation: str
    laws: dict
    dampers: dict

    @property
    def law(self):
        """The law of the first corner, the row's representative [-]."""
        return next(iter(self.laws.values()))

    @property
    def damper(self):
        """The damper of the first corner, the row's representative [-]."""
        return next(iter(self.dampers.values()))


def car_law_entries(setup: VehicleSetup, laws=None,
                    seed_range_row: bool = True) -> tuple[CarLawEntry, ...]:
    """Every law of ``law_entries`` (or the keys ``laws``) per corner: each corner gets the law
    and the damper its equivalent quarter car gets, from that corner's passive coefficient."""
    per_corner = [law_entries(corner, seed_range_row) for corner in setup.corners]
    out = []
    for entries in zip(*per_corner):
        first = entries[0]
        if laws is not None and first.key not in laws:
            continue
        out.append(CarLawEntry(
            first.key, first.label, first.kind, first.citation,
            dict(zip(setup.corner_names, (e.law for e in entries))),
            dict(zip(setup.corner_names, (e.damper for e in entries)))))
    return tuple(out)


def car_road_cases(settings: CarCompareSettings) -> tuple[RoadCase, ...]:
    """The roads of the car table: the bump, then the ISO roads, in order."""
    cases = [RoadCase("bump", f"bump {settings.bump_height * 100:g} cm x "
                      f"{settings.bump_length:g} m at {settings.bump_speed / KMH:.0f} km/h",
                      settings.transient_duration)]
    cases += [RoadCase(f"iso_{v / KMH:.0f}", f"ISO {settings.road_class} at {v / KMH:.0f} km/h",
                       settings.duration) for v in settings.speeds]
    return tuple(cases)


def car_tracks(setup: VehicleSetup, settings: CarCompareSettings) -> dict:
    """The roads of one car as ``roads.Tracks``: "bump" (one bump across both tracks, the
    Tracks speed the bump's, so the rear axle meets it wheelbase / speed later) and "iso" (the
    batch of speeds x seeds; the full car's right track of the stated coherence, the half
    car's one track)."""
    bump = roads.Bump(settings.bump_height, settings.bump_length, settings.bump_speed,
                      settings.bump_start)
    road = ride.iso_road(settings.ride_settings(), np.asarray(settings.speeds)[:, None],
                         np.arange(1, settings.seeds + 1)[None, :])
    iso = (roads.Tracks(road) if setup.coherence is None
           else roads.Tracks.iso8608(road, setup.coherence))
    return {"bump": roads.Tracks(bump, speed=bump.speed), "iso": iso}


def _car_pooled(result, shape, n_corners):
    """(body metric -> pooled (shape[:-1]), corner metric -> pooled (shape[:-1] + (NC,)))."""
    body_keys = {k: v for k, v in CAR_BODY_METRICS.items() if v[0] in result.summary}
    body = ride.pool_metrics(result.summary, shape, body_keys)
    corners = {}
    for name, entry in CAR_CORNER_METRICS.items():
        values = np.asarray(result.summary[entry[0]], dtype=float)
        corners[name] = np.stack(
            [ride.pool_metrics({entry[0]: values[:, j]}, shape, {name: entry})[name]
             for j in range(n_corners)], axis=-1)
    return body, corners


def run_car_law_on_roads(setup: VehicleSetup, entry: CarLawEntry,
                         settings: CarCompareSettings) -> dict:
    """One law on the car's bump and ISO roads: road key -> {"body": metric -> value, "corners":
    metric -> (NC,) values} [CAR_BODY_METRICS, CAR_CORNER_METRICS units], plus "wheel_delays"
    -> corner -> delay of its wheel on the bump [s]."""
    tracks, nc, dt = car_tracks(setup, settings), len(setup.corner_names), settings.dt
    out = {}
    result = simulate(setup.car, entry.dampers, entry.laws, tracks["bump"],
                      duration=settings.transient_duration, dt=dt, signals=[])
    body, corners = _car_pooled(result, (1, 1), nc)
    out["bump"] = {"body": {k: float(v[0]) for k, v in body.items()},
                   "corners": {k: v[0] for k, v in corners.items()}}
    out["wheel_delays"] = dict(result.provenance["wheel_delays"])
    result = simulate(setup.car, entry.dampers, entry.laws, tracks["iso"],
                      duration=settings.duration, dt=dt, signals=[], warm_up=setup.warm_up)
    body, corners = _car_pooled(result, result.batch_shape, nc)
    for s, speed in enumerate(settings.speeds):
        out[f"iso_{speed / KMH:.0f}"] = {"body": {k: float(v[s]) for k, v in body.items()},
                                         "corners": {k: v[s] for k, v in corners.items()}}
    return out


def _change(value, passive) -> float:
    """percent_change, NaN where the passive value is not excited (< NEGLIGIBLE) [%]."""
    if not abs(passive) >= NEGLIGIBLE:
        return math.nan
    return float(percent_change(value, passive))


@dataclass(frozen=True)
class CarRow:
    """One (car, road, law) row of the car table.

    car, road, law : str - keys of the car, the road and the law [-]
    values : dict - metric -> value: body metrics, and corner metrics at the worst corner (the
        largest value over the corners) [CAR_BODY_METRICS, CAR_CORNER_METRICS units]
    change : dict - metric -> change of ``values`` against the passive row of the same car and
        road, 100 (value / passive - 1), the worst corners compared (they may differ); NaN
        where passive is not excited (< NEGLIGIBLE) [%]
    corners : dict - corner metric -> corner -> value [CAR_CORNER_METRICS units]
    corner_change : dict - corner metric -> corner -> change against that corner of the
        passive row [%]
    worst_corner : dict - corner metric -> the corner of the worst value [-]
    """

    car: str
    road: str
    law: str
    values: dict
    change: dict
    corners: dict
    corner_change: dict
    worst_corner: dict


@dataclass(frozen=True)
class CarComparisonTable(_LawTable):
    """Every law on the bump and the ISO roads for every half and full car.

    settings : CarCompareSettings - the settings of the run
    setups : tuple of VehicleSetup - the cars and their dampers
    laws : dict - car -> tuple of CarLawEntry, in table order
    roads : tuple of RoadCase - the roads, in table order
    rows : tuple of CarRow - one per (car, road, law)
    wheel_delays : dict - car -> corner -> when its wheel meets the bump after the front [s]
    elapsed : float - wall time, compilation included [s]
    """

    settings: CarCompareSettings
    setups: tuple
    laws: dict
    roads: tuple
    rows: tuple
    wheel_delays: dict
    elapsed: float

    def setup(self, car: str) -> VehicleSetup:
        """The setup of the car ``car``."""
        return next(s for s in self.setups if s.name == car)

    def findings(self) -> list[Finding]:
        """Per car, road group and table metric (where passive excites it): the best
        semi-active law, who loses to passive, the active LQR's change (NaN when not run)."""
        out = []
        for setup in self.setups:
            semi = self.semi_active(setup.name)
            run = {e.key for e in self.laws[setup.name]}
            for group in self.groups:
                for metric in setup.metrics():
                    changes = {k: self.changes(setup.name, group, k, metric) for k in semi}
                    if not semi or all(np.all(np.isnan(v)) for v in changes.values()):
                        continue
                    best = min(changes, key=lambda k: float(np.nanmean(changes[k])))
                    active = (self.change_range(setup.name, group, "active_lqr", metric)
                              if "active_lqr" in run else (math.nan, math.nan))
                    out.append(Finding(
                        setup.name, group, metric, best,
                        self.change_range(setup.name, group, best, metric),
                        bool(np.all(changes[best][~np.isnan(changes[best])] < 0)), active,
                        tuple(k for k in semi if np.any(changes[k] > 0))))
        return out


def run_car_comparison(settings: CarCompareSettings | None = None) -> CarComparisonTable:
    """Every law of ``car_law_entries`` on the bump and the ISO roads of ``car_road_cases`` for
    every car of ``settings.cars``; changes relative to the passive row of the same run."""
    settings = settings or CarCompareSettings()
    start = time.perf_counter()
    setups = tuple(vehicle_setup(car, settings) for car in settings.cars)
    names = [s.name for s in setups]
    if len(set(names)) != len(names):
        raise ParameterError(f"CarCompareSettings: `cars` names a car twice ({names}); name "
                             "each once")
    cases = car_road_cases(settings)
    rows, laws, delays = [], {}, {}
    for setup in setups:
        entries = car_law_entries(setup, settings.laws, settings.seed_range_row)
        laws[setup.name] = entries
        runs = {e.key: run_car_law_on_roads(setup, e, settings) for e in entries}
        delays[setup.name] = runs["passive"]["wheel_delays"]
        corners = setup.corner_names
        for road in cases:
            passive = runs["passive"][road.key]
            for e in entries:
                run = runs[e.key][road.key]
                values, change = dict(run["body"]), {}
                for m, v in run["body"].items():
                    change[m] = _change(v, passive["body"][m])
                per_corner, per_change, worst = {}, {}, {}
                for m, v in run["corners"].items():
                    j = int(np.argmax(v))
                    values[m], worst[m] = float(v[j]), corners[j]
                    change[m] = _change(values[m], float(np.max(passive["corners"][m])))
                    per_corner[m] = dict(zip(corners, map(float, v)))
                    per_change[m] = {c: _change(float(x), float(p))
                                     for c, x, p in zip(corners, v, passive["corners"][m])}
                rows.append(CarRow(setup.name, road.key, e.key, values, change, per_corner,
                                   per_change, worst))
    return CarComparisonTable(settings, setups, laws, cases, tuple(rows), delays,
                              time.perf_counter() - start)
