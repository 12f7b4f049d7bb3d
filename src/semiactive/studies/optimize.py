"""Multi-objective optimisation of damper and law parameters: comfort and road holding together,
under a suspension-travel limit, over a set of road cases (NSGA-II, pymoo).

The seed paper (Goszczak et al. 2020) ends on optimising comfort and handling together; this is
that optimisation for any scenario of ``studies.sweep``:

- **variables**: any continuous parameter the engine batches (``continuous_parameters``):
  ``damper.c_min``, ``damper.c_max``, ``damper.time_constant`` (switching time),
  ``controller.gain``, ``controller.crossover_frequency``, the derived ``damper.gamt``, a car's
  masses and stiffnesses..., each between (lower, upper) bounds in its unit;
- **objectives** (each lower is better), each the MEAN over the cases: by default comfort, the
  ISO 2631-1 a_w [m/s^2], and road holding, sigma(F_dyn) / F_stat [-]; any summary metric may
  be one, and one objective makes a single-objective run (pymoo's GA);
- **the constraint**: the LARGEST peak suspension deflection over the cases, <= ``travel_limit``
  [m]. The peak, not the RMS: the stroke is a hard limit that the largest excursion meets, and
  "3 x RMS fits the stroke" assumes a Gaussian response, which a switching law does not give;
  the largest over the cases, not the mean: the stroke must fit on every road;
- **cases**: a full-factorial set of road (or other) parameters, e.g. speeds x seeds x road
  classes; every candidate is evaluated on every case.

How it runs. pymoo's NSGA-II with its default operators (random initial population, simulated
binary crossover, polynomial mutation, duplicates eliminated) proposes a population per
generation; the whole population is ONE call of ``sweep`` (listed design: each candidate's
variables repeated for every case, the cases tiled; one chunk of population x cases), so
``workers`` and ``scheduler`` run the generations on dask.distributed exactly as they run a
sweep. A candidate its components refuse (a c_min above its c_max) is not run; it is
infeasible. The front is the non-dominated feasible set of EVERY candidate evaluated, not only
of the last population. Seeded: the same seed gives the same candidates and the same front, bit
for bit (an engine result depends on its case only, not on its batch).

The result carries the references of the seed's Fig. 1, on the same cases and with the same
metrics: the passive curve (a ``Linear`` damper at ``damping_for_gamt(car, GAMT)`` over a GAMT
grid, one ``sweep`` over ``damper.gamt``) and the library's laws at their defaults on their
dampers (``studies.compare.law_entries``). Figures and the report: ``report.optimize_figures``.
"""

from __future__ import annotations

import dataclasses
import datetime
import json
import math
import time
from collections.abc import Mapping

import numpy as np

from .. import __version__, control, dampers
from .._validation import check_number, closest_choice
from ..exceptions import ParameterError
from ..indicators import COMFORT_INDEX, ROAD_HOLDING_INDEX
from ..progress import Progress
from ..signals import all_metric_keys, metric
from ..vehicle import STANDARD_GRAVITY, damping_for_gamt, gamt
from . import compare
from .frequency import intervals
from .ride import RideSettings
from .sweep import (DERIVED, Scenario, batched, check_parameter, connect, parameter_names,
                    parameter_unit, plan_sweep, sweep, vary)

DEFAULT_OBJECTIVES = (COMFORT_INDEX, ROAD_HOLDING_INDEX)
"""Comfort (ISO 2631-1 a_w [m/s^2]) and road holding (sigma(F_dyn) / F_stat [-])."""
PLANE = (COMFORT_INDEX, ROAD_HOLDING_INDEX)
"""The metrics of the trade-off plane (the seed's Fig. 1), computed whatever the objectives."""
TRAVEL_METRIC = "suspension_deflection_peak"
"""The metric of the travel constraint: its largest value over the cases <= travel_limit [m]."""
TRAVEL_WORST = "suspension_deflection_peak_worst"
"""Name of the constraint's value (the largest peak deflection over the cases) in datasets."""
DEFAULT_PASSIVE_GAMT = tuple(np.linspace(RideSettings.gamt_min, RideSettings.gamt_max,
                                         RideSettings.gamt_values).tolist())
"""GAMT grid of the passive reference: the seed's Fig. 2 sweep, 0.05-1.0 in 40 values [-]."""
DEFAULT_LAWS = ("sign_switching", "skyhook", "skyhook_clipped", "groundhook")
"""Laws drawn by default: the seed's, on-off and clipped skyhook, groundhook (one compiled
kernel each, 20-40 s the first time); "all" runs every law of the compare study."""
DOMINANCE_REFINEMENT = 10
"""Points per GAMT segment at which the passive curve is interpolated for dominance [-]."""
REFUSED = 1.0
"""Constraint value of a candidate its components refuse (not run) [-]."""


# --- the problem --------------------------------------------------------------------------------


def continuous_parameters(scenario: Scenario) -> tuple[str, ...]:
    """The parameters of ``scenario`` an optimisation can vary: real numbers (a field typed
    float, or a derived parameter) that the engine batches (one value per case in one run)."""
    return tuple(name for name in parameter_names(scenario)
                 if _is_real(scenario, name) and batched(scenario, name))


def _is_real(scenario: Scenario, name: str) -> bool:
    if name in DERIVED:
        return True
    part, _, field = name.partition(".")
    kinds = {f.name: str(f.type) for f in dataclasses.fields(getattr(scenario, part))}
    return "float" in kinds[field]


def check_variable(scenario: Scenario, name, bounds) -> tuple[float, float]:
    """(lower, upper) of one variable: a continuous batch parameter of ``scenario`` with finite
    bounds, lower < upper, in its unit; ParameterError naming the variable otherwise."""
    check_parameter("optimize: `variables`", scenario, name)
    allowed = continuous_parameters(scenario)
    part, _, field = name.partition(".")
    owner = type(getattr(scenario, part)).__name__
    if not _is_real(scenario, name):
        kind = next(str(f.type) for f in dataclasses.fields(getattr(scenario, part))
                    if f.name == field)
        raise ParameterError(
            f"optimize: `variables` names {name!r}, of type {kind} in {owner}: the optimiser "
            "varies real numbers only; put it in `cases` to evaluate every candidate on each "
            f"of its values, or vary one of {', '.join(allowed)}")
    if name not in allowed:
        hint = (" (it is None in this scenario: give it a value, e.g. the clipped form's "
                "gain, to make it a batch field)" if _batched_once_set(scenario, name) else "")
        raise ParameterError(
            f"optimize: `variables` names {name!r}, which {owner} cannot take as one value per "
            f"case of a batch{hint}, so a generation would not be one run: vary one of "
            f"{', '.join(allowed)}")
    unit = parameter_unit(scenario, name)
    where = f"optimize: `variables[{name!r}]`={bounds!r}"
    rule = (f"must be [lower, upper] bounds, two finite numbers with lower < upper [{unit}]: "
            f"give e.g. {_example_bounds(scenario, name)}")
    if isinstance(bounds, (str, bytes, Mapping)) or np.ndim(bounds) != 1 or len(bounds) != 2:
        raise ParameterError(f"{where} {rule}")
    for bound in bounds:
        if isinstance(bound, bool) or not isinstance(bound, (int, float, np.integer,
                                                             np.floating)) \
                or not math.isfinite(bound):
            raise ParameterError(f"{where} {rule}")
    lower, upper = float(bounds[0]), float(bounds[1])
    if not lower < upper:
        raise ParameterError(f"{where} {rule}")
    return lower, upper


def _batched_once_set(scenario: Scenario, name: str) -> bool:
    """Whether parameter ``name``, None in ``scenario``, would be a batch field with a value
    (a law's gain in its clipped form)."""
    part, _, field = name.partition(".")
    component = getattr(scenario, part)
    if getattr(component, field) is not None:
        return False
    try:
        trial = dataclasses.replace(component, **{field: 1.0})
    except (ParameterError, TypeError, ValueError):
        return False
    return field in trial.batch_fields


def _example_bounds(scenario: Scenario, name: str) -> str:
    """Bounds around the scenario's value of ``name`` (half to twice), for messages."""
    part, _, field = name.partition(".")
    value = getattr(getattr(scenario, part), field, None) if name not in DERIVED else None
    if isinstance(value, float) and value > 0:
        return f"[{0.5 * value:g}, {2 * value:g}]"
    return "[0.1, 0.6]" if name == "damper.gamt" else "[100.0, 2000.0]"


def check_case(scenario: Scenario, name, values) -> tuple:
    """The values of one case parameter, each given to its component (and the runs on them
    planned); ParameterError naming the case otherwise."""
    check_parameter("optimize: `cases`", scenario, name)
    if isinstance(values, (str, bytes)) or np.ndim(values) != 1 or not len(values):
        raise ParameterError(f"optimize: `cases[{name!r}]`={values!r} must be a non-empty list "
                             "of values, e.g. [15.0, 30.0]")
    try:
        plan_sweep(scenario, {name: values}, (TRAVEL_METRIC,))
    except ParameterError as error:
        raise ParameterError(f"optimize: {_renamed(error, {}, [name])}") from None
    return tuple(np.asarray(values).tolist())


def _check_objectives(objectives) -> tuple[str, ...]:
    example = list(DEFAULT_OBJECTIVES)
    if isinstance(objectives, str) or not isinstance(objectives, (list, tuple)) \
            or not objectives:
        raise ParameterError(f"optimize: `objectives`={objectives!r} must be a non-empty list "
                             f"of summary metrics (each lower is better), e.g. {example}")
    known = all_metric_keys()
    for key in objectives:
        if key not in known:
            close = closest_choice(key, list(known))
            hint = f"; did you mean {close!r}?" if close else ""
            raise ParameterError(
                f"optimize: `objectives` names {key!r}, not a summary metric{hint}: give "
                f"metrics of semiactive.signals.all_metric_keys(), e.g. {example}")
    if len(set(objectives)) != len(objectives):
        raise ParameterError(f"optimize: `objectives`={list(objectives)!r} names a metric "
                             "twice: give each once")
    return tuple(objectives)


def _check_count(name: str, value, lowest: int, example: int) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < lowest:
        raise ParameterError(f"optimize: `{name}`={value!r} must be a whole number >= {lowest}: "
                             f"give e.g. {example}")
    return int(value)


def _renamed(error: ParameterError, variables, cases) -> str:
    """The message of a ``plan_sweep`` error as the optimiser's: the sweep's
    ``parameters[...]`` named as the ``variables[...]`` or ``cases[...]`` it comes from, its
    ``parameters`` as the arguments they come from."""
    message = str(error).removeprefix("sweep: ")
    for name in variables:
        message = message.replace(f"`parameters[{name!r}]`", f"`variables[{name!r}]`")
    for name in cases:
        message = message.replace(f"`parameters[{name!r}]`", f"`cases[{name!r}]`")
    given = [label for label, names in (("variables", variables), ("cases", cases)) if names]
    return message.replace("`parameters`", " and ".join(f"`{label}`" for label in given))


@dataclasses.dataclass(frozen=True)
class OptimizationProblem:
    """An optimisation, checked as it is made: nothing runs on a bad one.

    scenario : Scenario - the base case every candidate varies
    variables : mapping - parameter name (``continuous_parameters(scenario)``) -> (lower,
        upper) bounds in the parameter's unit (c_min [N s/m], gain [N s/m], time_constant [s],
        gamt [-], ...)
    cases : mapping or None - parameter name -> list of values, in its unit (road.speed [m/s],
        road.seed [-], road.road_class [-], ...); every candidate runs on every combination
        (full factorial); None: the scenario's own road only
    objectives : tuple of str - summary metrics to minimise, each the mean over the cases [-]
    travel_limit : float or None - the largest peak suspension deflection over the cases a
        feasible candidate may have (the stroke limit, one direction) [m]; None: no constraint
    population : int - candidates per generation [-]
    generations : int - generations, each one batch of population x cases runs [-]
    seed : int - seed of the optimiser's random numbers (the roads have their own) [-]
    passive_gamt : tuple of float - GAMT grid of the passive reference curve [-]
    laws : tuple of str or "all" - keys of ``compare.law_entries`` drawn as reference points,
        each at its defaults on its damper: on-off laws on TwoState and continuous ones on
        Continuous over the scenario damper's (c_min, c_max), or compare's (0.25 c, 2 c) around
        a Linear damper's c; () none [-]
    """

    scenario: Scenario
    variables: Mapping
    cases: Mapping | None = None
    objectives: tuple = DEFAULT_OBJECTIVES
    travel_limit: float | None = None
    population: int = 24
    generations: int = 10
    seed: int = 1
    passive_gamt: tuple = DEFAULT_PASSIVE_GAMT
    laws: tuple | str = DEFAULT_LAWS

    def __post_init__(self):
        if not isinstance(self.scenario, Scenario):
            raise ParameterError(f"optimize: `scenario`={self.scenario!r} is not a Scenario: "
                                 "build one, e.g. sa.Scenario(car, damper, controller, road, "
                                 "duration=20.0)")
        if self.scenario.comfort_weighting is None:
            raise ParameterError("optimize: the scenario has no comfort_weighting, which the "
                                 "a_w of the comfort / road-holding plane needs: give one, "
                                 "e.g. Scenario(..., comfort_weighting='Wk')")
        if not isinstance(self.variables, Mapping) or not self.variables:
            raise ParameterError(f"optimize: `variables`={self.variables!r} must be a non-empty "
                                 "mapping of parameter name to [lower, upper] bounds, e.g. "
                                 "{'damper.c_min': [100.0, 2000.0]}")
        variables = {name: check_variable(self.scenario, name, bounds)
                     for name, bounds in self.variables.items()}
        object.__setattr__(self, "variables", variables)
        object.__setattr__(self, "cases", self._checked_cases())
        object.__setattr__(self, "objectives", _check_objectives(self.objectives))
        if self.travel_limit is not None:
            limit = check_number("optimize", "travel_limit", self.travel_limit, "positive", "m",
                                 fix="give the stroke available from the static position, "
                                     "e.g. 0.08")
            if np.ndim(limit):
                raise ParameterError(f"optimize: `travel_limit`={self.travel_limit!r} must be "
                                     "one number [m], e.g. 0.08")
            object.__setattr__(self, "travel_limit", float(limit))
        for name, lowest, example in (("population", 1, 24), ("generations", 1, 10),
                                      ("seed", 0, 1)):
            object.__setattr__(self, name, _check_count(name, getattr(self, name), lowest,
                                                        example))
        grid = check_number("optimize", "passive_gamt", self.passive_gamt, "positive", "-",
                            fix="give GAMT values, e.g. 0.05 to 1.0")
        if np.ndim(grid) != 1 or np.size(grid) < 2 or np.any(np.diff(grid) <= 0):
            raise ParameterError(f"optimize: `passive_gamt` must be at least two increasing "
                                 f"GAMT values [-], got {self.passive_gamt!r}: give e.g. "
                                 "[0.05, 0.1, 0.2, 0.3, 0.5, 1.0]")
        object.__setattr__(self, "passive_gamt", tuple(float(g) for g in grid))
        object.__setattr__(self, "laws", self._checked_laws())
        self._plan()

    def _checked_cases(self) -> dict:
        if self.cases is None:
            return {}
        if not isinstance(self.cases, Mapping):
            raise ParameterError(f"optimize: `cases`={self.cases!r} must be a mapping of "
                                 "parameter name to a list of values, e.g. {'road.speed': "
                                 "[15.0, 30.0], 'road.seed': [1, 2]}")
        for name in self.cases:
            if name in self.variables:
                raise ParameterError(f"optimize: `cases` names {name!r}, which `variables` "
                                     "names too: a parameter is optimised or evaluated over, "
                                     "not both; remove it from one of them")
        return {name: check_case(self.scenario, name, values)
                for name, values in self.cases.items()}

    def _checked_laws(self) -> tuple[str, ...]:
        laws = self.laws
        if isinstance(laws, str) and laws != "all" or not isinstance(laws, (str, list, tuple)):
            raise ParameterError(f"optimize: `laws`={laws!r} must be a list of law keys of the "
                                 f"compare study, \"all\" or [] for none, e.g. "
                                 f"{list(DEFAULT_LAWS)}")
        if laws != "all" and not laws:
            return ()
        entries = _law_entries(self.scenario)
        if entries is None:
            raise ParameterError(
                f"optimize: `laws`={laws!r}: the laws are drawn on the scenario damper's range, "
                f"and {type(self.scenario.damper).__name__} has none (a Linear, TwoState or "
                "Continuous damper has): give laws = [] for none")
        known = [entry.key for entry in entries]
        if laws == "all":
            return tuple(known)
        for key in laws:
            if key not in known:
                close = closest_choice(key, known)
                hint = f"; did you mean {close!r}?" if close else ""
                raise ParameterError(f"optimize: `laws` names {key!r}, not a law of the compare "
                                     f"study{hint}: choose from {', '.join(known)}")
        if len(set(laws)) != len(laws):
            raise ParameterError(f"optimize: `laws`={list(laws)!r} names a law twice")
        return tuple(laws)

    @property
    def metrics(self) -> tuple[str, ...]:
        """The metrics every point runs: the objectives, the plane and the travel, in the
        library's order (so that the optimisation and its references share kernels) [-]."""
        wanted = set(self.objectives) | set(PLANE) | {TRAVEL_METRIC}
        return tuple(key for key in all_metric_keys() if key in wanted)

    def case_table(self) -> dict[str, np.ndarray]:
        """Each case parameter's value in every case of the full factorial, (k,) arrays, the
        first parameter varying slowest; {} without cases."""
        if not self.cases:
            return {}
        grids = np.meshgrid(*(np.arange(len(v)) for v in self.cases.values()), indexing="ij")
        return {name: np.asarray(values)[grid.ravel()]
                for (name, values), grid in zip(self.cases.items(), grids)}

    @property
    def n_cases(self) -> int:
        """Number of cases every candidate runs (1 without cases: the scenario's own) [-]."""
        return math.prod(len(v) for v in self.cases.values())

    def _plan(self) -> None:
        """Plan the runs as they will be made (the bounds' corners on every case, the passive
        curve, each law), so that a bad case value or a scenario that cannot run fails now."""
        table = self.case_table()
        corners = {name: np.array(bounds) for name, bounds in self.variables.items()}
        try:
            plan_sweep(self.scenario, _listed(corners, table), self.metrics, design="listed")
        except ParameterError as error:
            raise ParameterError(f"optimize: {_renamed(error, self.variables, self.cases)}") \
                from None
        passive = {"damper.gamt": np.asarray(self.passive_gamt)}
        try:
            plan_sweep(passive_scenario(self.scenario), _listed(passive, table), self.metrics,
                       design="listed")
        except ParameterError as error:
            raise ParameterError(f"optimize: the passive reference cannot run: "
                                 f"{_renamed(error, {}, self.cases)}") from None
        if table:
            for entry in self.law_entries():
                try:
                    plan_sweep(_law_scenario(self.scenario, entry), table, self.metrics,
                               design="listed")
                except ParameterError as error:
                    raise ParameterError(f"optimize: `laws`: {entry.key} cannot run: "
                                         f"{_renamed(error, {}, self.cases)}") from None

    def law_entries(self) -> tuple:
        """The ``compare.LawEntry`` of each law of ``laws``, on its damper [-]."""
        if not self.laws:
            return ()
        return tuple(e for e in _law_entries(self.scenario) if e.key in self.laws)

    def to_dict(self) -> dict:
        """The problem as JSON-ready data (units in the names' docs)."""
        return {"scenario": repr(self.scenario),
                "variables": {name: {"bounds": list(bounds),
                                     "unit": parameter_unit(self.scenario, name)}
                              for name, bounds in self.variables.items()},
                "cases": {name: list(values) for name, values in self.cases.items()},
                "n_cases": self.n_cases, "objectives": list(self.objectives),
                "objectives_are": "the mean over the cases",
                "travel_metric": TRAVEL_METRIC, "travel_limit": self.travel_limit,
                "travel_is": "the largest over the cases",
                "population": self.population, "generations": self.generations,
                "seed": self.seed, "algorithm": self.algorithm,
                "passive_gamt": list(self.passive_gamt), "laws": list(self.laws)}

    @property
    def algorithm(self) -> str:
        """The pymoo algorithm: NSGA-II, or GA for one objective [-]."""
        return "GA" if len(self.objectives) == 1 else "NSGA2"


def passive_scenario(scenario: Scenario) -> Scenario:
    """``scenario`` with the passive reference: a Linear damper (its coefficient set through
    ``damper.gamt``) and no control."""
    return dataclasses.replace(scenario, damper=dampers.Linear(), controller=control.Passive())


def _law_scenario(scenario: Scenario, entry) -> Scenario:
    return dataclasses.replace(scenario, damper=entry.damper, controller=entry.law)


def _law_entries(scenario: Scenario):
    """compare's laws (passive left out: it is the curve) on the scenario damper's range, or
    None when the damper has no range."""
    damper, car = scenario.damper, scenario.car
    settings = compare.CompareSettings()
    if isinstance(damper, dampers.TwoState):  # and Continuous
        passive, c_min, c_max = float(damper.c_max), float(damper.c_min), float(damper.c_max)
    elif isinstance(damper, dampers.Linear):
        passive = float(damper.coefficient)
        c_min, c_max = settings.soft_ratio * passive, settings.firm_ratio * passive
    else:
        return None
    critical = 2.0 * math.sqrt(car.spring_stiffness * car.sprung_mass)
    setup = compare.CarSetup("scenario", "the scenario's car", car, passive, c_min, c_max,
                             settings.active_force_ratio * car.sprung_mass * STANDARD_GRAVITY,
                             float(gamt(car, passive)),
                             tuple(c / critical for c in (c_min, passive, c_max)))
    return tuple(e for e in compare.law_entries(setup, seed_range_row=False)
                 if e.kind != "passive")


def _listed(points: dict, table: dict) -> dict:
    """The listed-design parameters of ``points`` (name -> (n,)) on every case of ``table``
    (name -> (k,)): each point repeated k times, the cases tiled n times."""
    n = len(next(iter(points.values())))
    k = len(next(iter(table.values()))) if table else 1
    columns = {name: np.repeat(np.asarray(values), k) for name, values in points.items()}
    columns.update({name: np.tile(values, n) for name, values in table.items()})
    return columns


# --- running ------------------------------------------------------------------------------------


def _run_points(scenario: Scenario, points: dict, table: dict, metrics, scheduler) -> dict:
    """metric -> (n, k) values of ``n`` points (name -> (n,) values; {} for the scenario
    itself, n = 1) on the ``k`` cases of ``table``: one ``sweep`` call, one chunk."""
    n = len(next(iter(points.values()))) if points else 1
    k = len(next(iter(table.values()))) if table else 1
    if not points and not table:
        summary = scenario.simulate(metrics).summary
        return {key: np.asarray(summary[key], dtype=float).reshape(1, 1) for key in metrics}
    parameters = _listed(points, table) if points else table
    data = sweep(scenario, parameters, metrics, design="listed", chunk_size=n * k,
                 scheduler=scheduler)
    return {key: data[key].values.reshape(n, k) for key in metrics}


def _accepted(scenario: Scenario, names, row) -> bool:
    """Whether the components take the candidate ``row`` (values of ``names``)."""
    try:
        vary(scenario, dict(zip(names, row.tolist())))
    except (ParameterError, TypeError, ValueError):
        return False
    return True


class _History:
    """Every candidate evaluated: variables, generation, accepted, per-case metrics."""

    def __init__(self, problem: OptimizationProblem, scheduler):
        self.problem = problem
        self.scheduler = scheduler
        self.table = problem.case_table()
        self.rows, self.generations, self.accepted, self.values = [], [], [], []
        self.batches = 0

    def evaluate(self, x: np.ndarray):
        """(F, G) of the population ``x`` (n, variables) for pymoo, after running it."""
        problem, names = self.problem, list(self.problem.variables)
        accepted = np.array([_accepted(problem.scenario, names, row) for row in x], dtype=bool)
        values = {key: np.full((len(x), problem.n_cases), np.nan)
                  for key in problem.metrics}
        if accepted.any():
            run = _run_points(problem.scenario,
                              {name: x[accepted, j] for j, name in enumerate(names)},
                              self.table, problem.metrics, self.scheduler)
            self.batches += 1
            for key in problem.metrics:
                values[key][accepted] = run[key]
        self.rows.append(np.array(x, dtype=float))
        self.generations.append(np.full(len(x), len(self.rows), dtype=np.int32))
        self.accepted.append(accepted)
        self.values.append(values)
        objectives = np.column_stack([values[key].mean(axis=1) for key in problem.objectives])
        constraints = [np.where(accepted, 0.0, REFUSED)]
        if problem.travel_limit is not None:
            worst = values[TRAVEL_METRIC].max(axis=1)
            constraints.append(np.where(accepted, worst - problem.travel_limit, 0.0))
        return objectives, np.column_stack(constraints)

    def dataset(self):
        """Every candidate as a Dataset on ``candidate`` (and ``case``)."""
        problem = self.problem
        x = np.concatenate(self.rows)
        values = {key: np.concatenate([v[key] for v in self.values]) for key in problem.metrics}
        data = _points(problem, "candidate", values, {"candidate": np.arange(len(x))})
        for j, name in enumerate(problem.variables):
            lower, upper = problem.variables[name]
            data[name] = ("candidate", x[:, j],
                          {"units": parameter_unit(problem.scenario, name),
                           "long_name": f"variable, bounds [{lower:g}, {upper:g}]"})
        data["generation"] = ("candidate", np.concatenate(self.generations),
                              {"units": "-", "long_name": "generation that proposed it"})
        accepted = np.concatenate(self.accepted)
        data["accepted"] = ("candidate", accepted,
                            {"long_name": "its components took it (else it did not run)"})
        return data


def _points(problem: OptimizationProblem, dim: str, values: dict, coords: dict):
    """A Dataset of points on ``dim``: each metric's mean over the cases, the worst travel, the
    per-case values on (``dim``, case) and whether the point meets the travel limit."""
    import xarray as xr

    table = problem.case_table()
    k = problem.n_cases
    data = xr.Dataset(coords=coords)
    for name, column in table.items():
        data.coords[name] = ("case", column,
                             {"units": parameter_unit(problem.scenario, name)})
    for key in problem.metrics:
        unit, meaning = metric(key)[:2]
        data[key] = (dim, values[key].mean(axis=1),
                     {"units": unit, "long_name": f"mean over the {k} cases of {meaning}"})
        data[f"{key}_per_case"] = ((dim, "case"), values[key],
                                   {"units": unit, "long_name": f"{meaning}, per case"})
    worst = values[TRAVEL_METRIC].max(axis=1)
    data[TRAVEL_WORST] = (dim, worst, {"units": "m", "long_name": "largest peak suspension "
                                       f"deflection over the {k} cases"})
    limit = problem.travel_limit
    data["feasible"] = (dim, np.isfinite(worst) & (worst <= limit if limit else True),
                        {"long_name": "meets the travel limit" if limit else
                         "no travel limit given"})
    return data


def _front_index(data, problem: OptimizationProblem) -> np.ndarray:
    """Candidates of the non-dominated feasible set, by the first objective; a candidate
    proposed twice counts once."""
    from pymoo.util.nds.non_dominated_sorting import NonDominatedSorting

    objectives = problem.objectives
    feasible = np.flatnonzero(data["feasible"].values)
    if not feasible.size:
        return feasible
    f = np.column_stack([data[key].values[feasible] for key in objectives])
    front = feasible[NonDominatedSorting().do(f, only_non_dominated_front=True)]
    x = np.column_stack([data[name].values[front] for name in problem.variables])
    _, first = np.unique(x, axis=0, return_index=True)
    front = front[np.sort(first)]
    order = np.lexsort([data[key].values[front] for key in reversed(objectives)])
    return front[order]


def _dominates(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Whether each point of ``a`` (..., m) dominates each of ``b`` (..., m): no objective
    worse, one better (every objective minimised)."""
    return np.all(a <= b, axis=-1) & np.any(a < b, axis=-1)


@dataclasses.dataclass(frozen=True)
class OptimizationResult:
    """What ``optimize`` found, with its references (every dataset carries units).

    problem : OptimizationProblem - what was optimised, checked
    front : xarray.Dataset - the non-dominated feasible candidates on ``candidate`` (their
        indices in ``candidates``), sorted by the first objective: the variables, each
        metric's mean over the cases (the objectives and the a_w / tyre-load plane), the worst
        travel, the generation, and the per-case values on (candidate, case)
    candidates : xarray.Dataset - every candidate evaluated (the history), as ``front`` plus
        ``accepted`` (its components took it), ``feasible`` and ``on_front``
    passive : xarray.Dataset - the passive reference on ``gamt`` (with its ``damping`` [N s/m]):
        the same metrics on the same cases
    laws : xarray.Dataset or None - the library's laws on ``law`` (with ``label``, ``kind``,
        ``definition``, ``damper``): the same metrics on the same cases; None without laws
    batches : int - compiled batches the optimisation ran (one per generation) [-]
    elapsed : float - wall time, compilation included [s]
    created : str - when it finished (UTC, ISO 8601) [-]
    """

    problem: OptimizationProblem
    front: object
    candidates: object
    passive: object
    laws: object
    batches: int
    elapsed: float
    created: str

    def passive_dominance(self, refine: int = DOMINANCE_REFINEMENT) -> dict:
        """Which front points dominate the passive curve (no objective worse, one better),
        against the curve interpolated linearly in GAMT between its computed points.

        refine : int - points per GAMT segment; 1 compares with the computed points only [-]
        returns : dict - "gamt": (K,) the GAMT values compared [-]; "dominates": (front, K)
            bool; "ranges": per front point, the GAMT ranges (first, last) of the passive
            curve it dominates; "any": the GAMT ranges some front point dominates;
            "feasible": (K,) whether the passive damper meets the travel limit there
            (interpolated); "any_feasible": the ranges of "any" where it does [-]
        """
        refine = _check_count("refine", refine, 1, DOMINANCE_REFINEMENT)
        grid = self.passive["gamt"].values
        fine = np.concatenate([np.linspace(a, b, refine, endpoint=False)
                               for a, b in zip(grid[:-1], grid[1:])] + [grid[-1:]])
        objectives = self.problem.objectives
        curve = np.column_stack([np.interp(fine, grid, self.passive[key].values)
                                 for key in objectives])
        points = np.column_stack([self.front[key].values for key in objectives])
        mask = _dominates(points[:, None, :], curve[None, :, :])
        limit = self.problem.travel_limit
        worst = np.interp(fine, grid, self.passive[TRAVEL_WORST].values)
        feasible = worst <= limit if limit else np.ones(fine.size, dtype=bool)
        return {"gamt": fine, "dominates": mask,
                "ranges": [intervals(fine, row) for row in mask],
                "any": intervals(fine, mask.any(axis=0)), "feasible": feasible,
                "any_feasible": intervals(fine, mask.any(axis=0) & feasible)}

    def laws_dominated(self) -> dict[str, list[int]]:
        """law key -> the front candidates that dominate it (in the objectives) [-]."""
        if self.laws is None:
            return {}
        objectives = self.problem.objectives
        points = np.column_stack([self.front[key].values for key in objectives])
        return {str(key): [int(c) for c, d in zip(self.front["candidate"].values,
                                                  _dominates(points, np.array(
                                                      [self.laws[k].sel(law=key).item()
                                                       for k in objectives]))) if d]
                for key in self.laws["law"].values}

    def to_dict(self) -> dict:
        """The result as JSON-ready data: the problem, the front, the references, what
        dominates what, the counts and the provenance."""
        from pymoo import __version__ as pymoo_version

        columns = [*self.problem.variables, *self.problem.metrics, TRAVEL_WORST, "generation"]
        front = [{"candidate": int(c), **{name: self.front[name].values[i].item()
                                          for name in columns}}
                 for i, c in enumerate(self.front["candidate"].values)]
        dominance = self.passive_dominance()
        passive = {name: self.passive[name].values.tolist()
                   for name in ("gamt", "damping", *self.problem.metrics, TRAVEL_WORST,
                                "feasible")}
        laws = [] if self.laws is None else [
            {"key": str(key), **{name: self.laws[name].values[i].item()
                                 for name in ("label", "kind", "definition", "damper",
                                              *self.problem.metrics, TRAVEL_WORST,
                                              "feasible")}}
            for i, key in enumerate(self.laws["law"].values)]
        candidates = self.candidates
        return {"problem": self.problem.to_dict(), "front": front, "passive": passive,
                "laws": laws,
                "front_dominates_passive": {
                    "gamt_ranges": dominance["any"],
                    "gamt_ranges_where_passive_meets_the_travel_limit":
                        dominance["any_feasible"],
                    "per_point": {int(c): r for c, r in zip(self.front["candidate"].values,
                                                            dominance["ranges"])},
                    "against": "the passive curve interpolated linearly in GAMT"},
                "laws_dominated_by_front": self.laws_dominated(),
                "evaluated": int(candidates.sizes["candidate"]),
                "refused": int((~candidates["accepted"].values).sum()),
                "feasible": int(candidates["feasible"].values.sum()),
                "batches": self.batches, "elapsed": self.elapsed, "created": self.created,
                "semiactive_version": __version__, "pymoo_version": pymoo_version}


def _pymoo_problem(problem: OptimizationProblem, history: _History):
    """The vectorised pymoo problem: bounds, objectives, constraints (refused; travel), its
    ``_evaluate`` running a whole population through ``history``."""
    from pymoo.core.problem import Problem

    class Batch(Problem):
        def _evaluate(self, x, out, *args, **kwargs):
            out["F"], out["G"] = history.evaluate(x)

    bounds = np.array(list(problem.variables.values()))
    return Batch(n_var=len(bounds), n_obj=len(problem.objectives),
                 n_ieq_constr=1 + (problem.travel_limit is not None), xl=bounds[:, 0],
                 xu=bounds[:, 1])


def stages(problem: OptimizationProblem) -> int:
    """Stages ``solve`` announces: each generation, the passive curve, the laws if any [-]."""
    return problem.generations + 1 + bool(problem.laws)


def solve(problem: OptimizationProblem, *, workers: int | None = None,
          scheduler: str | None = None, progress: Progress | None = None) \
        -> OptimizationResult:
    """Run a checked ``OptimizationProblem`` (see ``optimize``)."""
    from pymoo.algorithms.moo.nsga2 import NSGA2
    from pymoo.algorithms.soo.nonconvex.ga import GA

    progress = progress or Progress.silent()
    started = time.perf_counter()
    client, cluster, _ = connect(workers, scheduler)
    address = cluster.scheduler_address if cluster is not None else scheduler
    try:
        history = _History(problem, address)
        kind = GA if problem.algorithm == "GA" else NSGA2
        algorithm = kind(pop_size=problem.population)
        algorithm.setup(_pymoo_problem(problem, history),
                        termination=("n_gen", problem.generations), seed=problem.seed)
        for generation in range(1, problem.generations + 1):
            with progress.stage(f"generation {generation}/{problem.generations}: "
                                f"{problem.population} candidates x {problem.n_cases} "
                                "cases"):
                algorithm.next()
        table = problem.case_table()
        with progress.stage(f"passive reference at {len(problem.passive_gamt)} GAMT values"):
            gamt_grid = np.asarray(problem.passive_gamt)
            passive = _points(problem, "gamt", _run_points(
                passive_scenario(problem.scenario), {"damper.gamt": gamt_grid}, table,
                problem.metrics, address), {"gamt": ("gamt", gamt_grid, {"units": "-"})})
        passive.coords["damping"] = ("gamt", np.asarray(damping_for_gamt(
            problem.scenario.car, gamt_grid), dtype=float), {"units": "N s/m"})
        laws = None
        if problem.laws:
            with progress.stage(f"{len(problem.laws)} laws of the library"):
                laws = _laws(problem, table, address)
    finally:
        if client is not None:
            client.close()
        if cluster is not None:
            cluster.close()
    candidates = history.dataset()
    index = _front_index(candidates, problem)
    candidates["on_front"] = ("candidate", np.isin(candidates["candidate"].values, index),
                              {"long_name": "on the front"})
    front = candidates.isel(candidate=index).drop_vars(["accepted", "feasible", "on_front"])
    created = datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds")
    attrs = {"title": "semiactive optimisation", "semiactive_version": __version__,
             "created": created, "problem": json.dumps(problem.to_dict())}
    for data in (front, candidates, passive, *([laws] if laws is not None else [])):
        data.attrs = dict(attrs)
    return OptimizationResult(problem, front, candidates, passive, laws, history.batches,
                              time.perf_counter() - started, created)


def _laws(problem: OptimizationProblem, table: dict, address):
    """The library's laws on their dampers, one sweep each, as a Dataset on ``law``."""
    entries = problem.law_entries()
    runs = [_run_points(_law_scenario(problem.scenario, e), {}, table, problem.metrics,
                        address) for e in entries]
    values = {key: np.concatenate([run[key] for run in runs]) for key in problem.metrics}
    data = _points(problem, "law", values, {"law": [e.key for e in entries]})
    for name, column in (("label", [e.label for e in entries]),
                         ("kind", [e.kind for e in entries]),
                         ("definition", [repr(e.law) for e in entries]),
                         ("damper", [repr(e.damper) for e in entries])):
        data.coords[name] = ("law", column)
    return data


def optimize(scenario: Scenario, variables: Mapping, *, cases: Mapping | None = None,
             objectives=DEFAULT_OBJECTIVES, travel_limit: float | None = None,
             population: int = 24, generations: int = 10, seed: int = 1,
             passive_gamt=DEFAULT_PASSIVE_GAMT, laws=DEFAULT_LAWS, workers: int | None = None,
             scheduler: str | None = None, progress: Progress | None = None) \
        -> OptimizationResult:
    """Optimise parameters of ``scenario`` for comfort and road holding together (NSGA-II).

    scenario : Scenario - the base case (car, damper, law, road, run settings)
    variables : mapping - parameter -> (lower, upper) bounds in its unit, e.g.
        {"damper.c_min": (100.0, 2000.0) [N s/m], "controller.gain": (500.0, 8000.0) [N s/m],
        "damper.time_constant": (0.0, 0.02) [s], "damper.gamt": (0.1, 0.6) [-]};
        ``continuous_parameters(scenario)`` lists what may vary
    cases : mapping or None - parameter -> values every candidate is evaluated on (full
        factorial) in its unit, e.g. {"road.speed": (15.0, 30.0), "road.seed": (1, 2)}
        (speeds in m/s); None: the scenario's road only
    objectives : sequence of str - summary metrics to minimise, each the mean over the cases;
        default a_w [m/s^2] and sigma(F_dyn) / F_stat [-]; one objective runs pymoo's GA [-]
    travel_limit : float or None - largest allowed peak suspension deflection over the cases
        [m]; None: unconstrained
    population : int - candidates per generation [-]
    generations : int - generations; each runs ONE batch of population x cases [-]
    seed : int - the optimiser's seed: the same seed gives the same front, bit for bit [-]
    passive_gamt : sequence of float - GAMT grid of the passive reference curve [-]
    laws : sequence of str or "all" - compare-study laws drawn as reference points; () none [-]
    workers : int or None - run the batches on a local dask.distributed cluster of this many
        processes, started once for the whole run [-]
    scheduler : str or None - address of a running dask scheduler to run the batches on [-]
    progress : Progress or None - announces each generation, the passive curve and the laws
        (``stages(problem)`` stages); None: silent [-]
    returns : OptimizationResult - the front, every candidate, the passive curve and the laws
    """
    problem = OptimizationProblem(scenario, variables, cases, objectives, travel_limit,
                                  population, generations, seed, passive_gamt, laws)
    return solve(problem, workers=workers, scheduler=scheduler, progress=progress)
