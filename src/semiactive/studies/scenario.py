"""A scenario study: one car, a passive reference, one or more control laws (each on its
damper) and one or more roads, every law compared with passive on every road.

``run_scenario(scenario)`` runs the passive reference and every law on every road (one
compiled batch each; a road given with arrays, e.g. several seeds, is pooled over its cases
as ``ride.pool_metrics`` pools seeds) and returns a ``ScenarioResult``: per road the passive
metrics and, per law, its metrics and each metric's change and verdict against passive
(``change.versus_passive``). Compute only: the figures, histories and report are written by
``report.scenario_section``; the file format is read by ``semiactive.scenario``.
"""

from __future__ import annotations

import re
import time
from dataclasses import dataclass, field

import numpy as np

from .._validation import check_choice, check_number
from ..metrics import WEIGHTINGS
from ..control.base import Controller
from ..dampers import Damper
from ..exceptions import ParameterError
from ..progress import Progress
from ..roads.base import Road
from ..signals import SIGNALS
from ..simulate import simulate
from ..vehicle import QuarterCar
from . import ride
from .change import MetricChange, versus_passive
from .compare import METRIC_KEYS, TABLE_METRICS

HISTORY_FORMATS = ("netcdf", "csv")
"""File formats of the written histories: NetCDF (one file per road, every run on a ``run``
dimension) or CSV (one file per road and run)."""
FIGURE_SIGNAL = "body_acceleration"
"""The signal the report draws for every run (kept whatever ``histories`` asks)."""


@dataclass(frozen=True)
class RunSettings:
    """How every run of a scenario is made and what it keeps.

    dt : float - fixed step of every run [s]
    initial_state : str - "rest" (the car starts at rest) or "road" (riding rigidly on the
        road at t = 0, as for a random road) [-]
    warm_up : float - the first seconds of every run left out of its metrics (simulated, and
        in the histories): a whole number of steps dt, shorter than every road's run
        (``simulate(warm_up=...)``) [s]
    metrics : tuple of str - the compared metrics, names of ``compare.METRIC_KEYS``, each lower
        is better [-]
    histories : tuple of str - signals written as time histories (``semiactive.signals``); ()
        writes none [-]
    history_format : str - "netcdf" or "csv" [-]
    comfort_weighting : str - ISO 2631-1 weighting of a_w and VDV: "Wk" (vertical, seated),
        "Wd" (horizontal) or "Wf" (motion sickness) [-]
    """

    dt: float = 1e-3
    initial_state: str = "rest"
    warm_up: float = 0.0
    metrics: tuple = TABLE_METRICS
    histories: tuple = ()
    history_format: str = "netcdf"
    comfort_weighting: str = "Wk"

    def __post_init__(self):
        owner = "RunSettings"
        object.__setattr__(self, "dt", check_number(owner, "dt", self.dt, "positive", "s",
                                                    kind="time"))
        if np.ndim(self.dt):
            raise ParameterError(f"{owner}: `dt` must be one step, not an array")
        object.__setattr__(self, "warm_up", check_number(
            owner, "warm_up", self.warm_up, "non_negative", "s", kind="time"))
        if np.ndim(self.warm_up):
            raise ParameterError(f"{owner}: `warm_up` must be one time [s], not an array")
        check_choice(owner, "initial_state", self.initial_state, ("rest", "road"))
        check_choice(owner, "history_format", self.history_format, HISTORY_FORMATS)
        check_choice(owner, "comfort_weighting", self.comfort_weighting, WEIGHTINGS)
        for name, known in (("metrics", METRIC_KEYS), ("histories", SIGNALS)):
            values = getattr(self, name)
            if isinstance(values, str) or not isinstance(values, (tuple, list)):
                raise ParameterError(f"{owner}: `{name}`={values!r} must be a list of names, "
                                     f"e.g. [{', '.join(repr(k) for k in list(known)[:2])}]")
            for value in values:
                check_choice(owner, name, value, known)
            object.__setattr__(self, name, tuple(values))
        if not self.metrics:
            raise ParameterError(f"{owner}: `metrics` is empty: name at least one, e.g. "
                                 "['a_w', 'tyre_load_ratio']")


@dataclass(frozen=True)
class LawRun:
    """One controlled run of a scenario: a label, the law and the damper it drives.

    label : str - name in tables, legends and file names [-]
    law : Controller - the control law [-]
    damper : Damper - its damper [-]
    """

    label: str
    law: Controller
    damper: Damper


@dataclass(frozen=True)
class RoadRun:
    """One road of a scenario.

    label : str - name in tables and file names [-]
    road : Road - the road [-]
    duration : float or None - simulated time; None: the road's natural duration [s]
    """

    label: str
    road: Road
    duration: float | None = None


@dataclass(frozen=True)
class ComparisonScenario:
    """Everything a scenario study runs.

    title : str - the scenario's title [-]
    car_name : str - the parameter set of the car, or "custom" [-]
    car : QuarterCar - the vehicle [-]
    car_source : str - where the car's values come from ("" for a custom car) [-]
    passive : Damper - the reference damper, driven by the Passive law [-]
    laws : tuple of LawRun - the controlled runs [-]
    roads : tuple of RoadRun - the roads [-]
    run : RunSettings - step, start, metrics and histories [-]
    text : str - the scenario file as it was read, quoted in the report [-]
    """

    title: str
    car_name: str
    car: QuarterCar
    car_source: str
    passive: Damper
    laws: tuple
    roads: tuple
    run: RunSettings = field(default_factory=RunSettings)
    text: str = ""

    @property
    def units(self) -> dict[str, str]:
        """The compared metrics with their units."""
        return {name: METRIC_KEYS[name][1] for name in self.run.metrics}


@dataclass(frozen=True)
class LawOutcome:
    """One law on one road, against passive.

    label : str - the run's label [-]
    changes : tuple of MetricChange - every compared metric against passive [-]
    """

    label: str
    changes: tuple

    @property
    def better(self) -> tuple[str, ...]:
        """The metrics where the law beats passive."""
        return tuple(c.metric for c in self.changes if c.verdict == "better")

    @property
    def worse(self) -> tuple[str, ...]:
        """The metrics where the law loses to passive."""
        return tuple(c.metric for c in self.changes if c.verdict == "worse")

    def change(self, metric: str) -> MetricChange:
        """The change of ``metric``."""
        return next(c for c in self.changes if c.metric == metric)


@dataclass(frozen=True)
class RoadOutcome:
    """Every run on one road.

    label : str - the road's label [-]
    road : Road - the road [-]
    duration : float - simulated time [s]
    cases : int - cases pooled (the road's batch size) [-]
    passive : dict - metric -> the passive run's value [units of the metric]
    laws : tuple of LawOutcome - the controlled runs, in the scenario's order [-]
    results : dict - run label ("passive" first) -> Result, with the kept histories [-]
    """

    label: str
    road: Road
    duration: float
    cases: int
    passive: dict
    laws: tuple
    results: dict

    def best(self, metric: str) -> LawOutcome:
        """The law with the lowest value of ``metric`` (the first of equals)."""
        return min(self.laws, key=lambda law: law.change(metric).controlled)


@dataclass(frozen=True)
class ScenarioResult:
    """The outcome of ``run_scenario``.

    scenario : ComparisonScenario - what was run [-]
    roads : tuple of RoadOutcome - per road [-]
    elapsed : float - wall time of the runs [s]
    """

    scenario: ComparisonScenario
    roads: tuple
    elapsed: float

    def to_dict(self) -> dict:
        """The results as plain data, for metrics.json (the histories are not included)."""
        return {"title": self.scenario.title,
                "car": {"name": self.scenario.car_name, "source": self.scenario.car_source},
                "units": self.scenario.units,
                "roads": [{"label": road.label, "duration": road.duration,
                           "cases": road.cases, "passive": road.passive,
                           "laws": [{"label": law.label,
                                     "metrics": {c.metric: c.controlled for c in law.changes},
                                     "change_percent": {c.metric: c.change
                                                        for c in law.changes},
                                     "verdict": {c.metric: c.verdict for c in law.changes},
                                     "better": list(law.better), "worse": list(law.worse)}
                                    for law in road.laws],
                           "best": {metric: road.best(metric).label
                                    for metric in self.scenario.run.metrics}}
                          for road in self.roads],
                "elapsed_seconds": self.elapsed}


def slug(label: str) -> str:
    """``label`` as a file name part: lower case, runs of other characters as one "_"."""
    return re.sub(r"[^a-z0-9]+", "_", label.lower()).strip("_") or "run"


def _pooled_metrics(result, names) -> dict[str, float]:
    """The metrics ``names`` of a run, pooled over its cases."""
    keys = {name: METRIC_KEYS[name] for name in names}
    pooled = ride.pool_metrics(result.summary, (1, result.n_cases), keys)
    return {name: float(values[0]) for name, values in pooled.items()}


def run_scenario(scenario: ComparisonScenario, progress=None) -> ScenarioResult:
    """Run the passive reference and every law of ``scenario`` on every road.

    scenario : ComparisonScenario - the study [-]
    progress : Progress or None - announces one stage per road; None: silent [-]
    """
    from ..control import Passive

    progress = progress or Progress.silent()
    start = time.perf_counter()
    settings = scenario.run
    signals = sorted({FIGURE_SIGNAL, *settings.histories})
    outcomes = []
    for road_run in scenario.roads:
        results = {}
        with progress.stage(f"road {road_run.label}: passive and {len(scenario.laws)} laws"):
            for label, law, damper in (("passive", Passive(), scenario.passive),
                                       *((r.label, r.law, r.damper) for r in scenario.laws)):
                results[label] = simulate(
                    scenario.car, damper, law, road_run.road, duration=road_run.duration,
                    dt=settings.dt, signals=signals,
                    initial_state="road" if settings.initial_state == "road" else None,
                    comfort_weighting=settings.comfort_weighting, warm_up=settings.warm_up)
        passive = _pooled_metrics(results["passive"], settings.metrics)
        laws = tuple(LawOutcome(r.label, versus_passive(
            passive, _pooled_metrics(results[r.label], settings.metrics), scenario.units))
            for r in scenario.laws)
        passive_result = results["passive"]
        outcomes.append(RoadOutcome(road_run.label, road_run.road,
                                    float(passive_result.time[-1]), passive_result.n_cases,
                                    passive, laws, results))
    return ScenarioResult(scenario, tuple(outcomes), time.perf_counter() - start)
