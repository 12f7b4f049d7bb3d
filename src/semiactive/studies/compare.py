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

Compute only; figures are in ``report.compare_figures``, HTML in ``report.compare_section``.
Nothing is tuned to favour a law: the damper range is set per car from its cited passive
coefficient, and every verdict is computed from the runs.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from .. import control, dampers, iso8608, roads
from .._validation import check_choice
from ..exceptions import ParameterError
from ..parameter_sets import load, parameter_sets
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


@dataclass(frozen=True)
class CompareSettings:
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
            "transient_duration": ("positive", "s"), "step_height": ("finite", "m"),
            "step_time": ("non_negative", "s"), "bump_height": ("finite", "m"),
            "bump_length": ("positive", "m"), "bump_speed": ("positive", "m/s"),
            "bump_start": ("non_negative", "s"), "dt": ("positive", "s"),
            "frequency_min": ("positive", "Hz"), "frequency_max": ("positive", "Hz"),
            "sine_amplitude": ("positive", "m"), "frequency_dt": ("positive", "s"),
            "settle_time": ("non_negative", "s"), "window": ("positive", "s")})
        check_integers(owner, self, {"seeds": 1, "frequency_count": 2})
        if not self.soft_ratio < 1.0 < self.firm_ratio:
            raise ParameterError(
                f"{owner}: need `soft_ratio` < 1 < `firm_ratio` (the semi-active range around "
                f"the passive damper), got {self.soft_ratio} and {self.firm_ratio}")
        if self.frequency_max <= self.frequency_min:
            raise ParameterError(f"{owner}: `frequency_max`={self.frequency_max} Hz must "
                                 f"exceed `frequency_min`={self.frequency_min} Hz")
        if self.dt > 5e-3:
            raise ParameterError(f"{owner}: `dt`={self.dt} s is too coarse for the ISO 2631-1 "
                                 "Wk weighting (sample rate >= 200 Hz): use dt <= 0.005 s")
        if self.transient_duration <= max(self.step_time, self.bump_start):
            raise ParameterError(f"{owner}: `transient_duration`={self.transient_duration} s "
                                 "must outlast the step and the start of the bump")
        if not isinstance(self.hysteresis, HysteresisSettings):
            raise ParameterError(f"{owner}: `hysteresis` must be a HysteresisSettings")

    def ride_settings(self) -> ride.RideSettings:
        """The ISO-road part as ``RideSettings``, for ``ride.iso_road``."""
        return ride.RideSettings(road_class=self.road_class, speeds=self.speeds,
                                 seeds=self.seeds, duration=self.duration, dt=self.dt)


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


@dataclass(frozen=True)
class ComparisonTable:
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

    def row(self, car: str, road: str, law: str) -> TableRow:
        """The row of one car, road and law."""
        for r in self.rows:
            if (r.car, r.road, r.law) == (car, road, law):
                return r
        raise KeyError(f"no row for car {car!r}, road {road!r}, law {law!r}")

    @property
    def groups(self) -> list[str]:
        """Road groups in table order ("chirp", "step", "bump", "iso") [-]."""
        return list(dict.fromkeys(road_group(r.key) for r in self.roads))

    def semi_active(self, car: str) -> list[str]:
        """Keys of the semi-active laws of ``car`` (on-off and continuous) [-]."""
        return [e.key for e in self.laws[car] if e.kind in ("on-off", "continuous")]

    def changes(self, car: str, group: str, law: str, metric: str) -> np.ndarray:
        """Change of ``law`` against passive on each road of ``group`` [%]."""
        return np.array([self.row(car, r.key, law).change[metric] for r in self.roads
                         if road_group(r.key) == group])

    def change_range(self, car: str, group: str, law: str, metric: str) -> tuple:
        """(lowest, highest) change of ``law`` over the roads of ``group`` [%]."""
        values = self.changes(car, group, law, metric)
        return float(values.min()), float(values.max())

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

    def finding(self, car: str, group: str, metric: str) -> Finding:
        """The finding of one car, road group and metric."""
        for f in self.findings():
            if (f.car, f.group, f.metric) == (car, group, metric):
                return f
        raise KeyError(f"no finding for {car!r}, {group!r}, {metric!r}")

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

    def dominating(self, car: str, group: str) -> list[str]:
        """Semi-active laws better than passive in a_w, tyre load and RMS travel at once on
        every road of ``group`` [-]."""
        return [k for k in self.semi_active(car)
                if all(np.all(self.changes(car, group, k, m) < 0)
                       for m in ("a_w", "tyre_load_ratio", "travel_rms"))]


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
    """Run the table, the gains of every car and the hysteresis study."""
    settings = settings or CompareSettings()
    start = time.perf_counter()
    table = run_comparison(settings)
    gains = {setup.name: run_gains(setup, settings, table.laws[setup.name])
             for setup in table.setups}
    hysteresis = run_hysteresis(settings.hysteresis)
    return CompareStudy(table, gains, hysteresis, time.perf_counter() - start)
