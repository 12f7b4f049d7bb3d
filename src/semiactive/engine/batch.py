"""A run prepared for any back-end: the batch of cases, the time grid, the checks of the step,
and every per-case array the solvers read (``RunPlan``).

``plan(...)`` broadcasts the array parameters of the components into cases, refuses a step
that the car's fastest mode, the road or the comfort filter cannot bear, and evaluates each
component's contract once per distinct case: the law's parameter vector, the damper's vector,
table and levels, the roads' samples.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from .. import metrics
from .._validation import broadcast_shape, check_choice, check_number, check_whole_steps
from ..control.base import Controller
from ..control.measurements import BODY_RATES
from ..dampers import Damper
from ..exceptions import IncompatibleComponentsError, ParameterError
from ..roads.base import Road
from ..signals import (SIGNAL_INDEX, SIGNAL_NAMES, WEIGHTED_METRICS, all_metric_keys,
                       summary_keys)
from ..vehicle import STANDARD_GRAVITY, QuarterCar
from .kernel import EXACT, RK4
from .linear import eigenvalue_bound, eigenvalues

INTEGRATORS = ("auto", "exact", "rk4")
RK4_STABILITY_LIMIT = 2.5
"""Largest |lambda| dt allowed with RK4 (its stability boundary is 2.785 on the real axis)."""
SAMPLES_PER_PERIOD = 8
"""Fewest steps per period of the fastest oscillating mode (the sampled controller and the
recorded signals must resolve the wheel hop)."""
ROAD_SAMPLES_PER_PERIOD = 4
"""Fewest steps per period of the road's highest frequency: the engine's cubic-Hermite road
(exact derivatives at the samples) is then within about 2 % in amplitude."""
MAX_STEPS = 10**8
"""Most steps of one run (its time grid alone is then 0.8 GB; 28 h at dt = 1 ms)."""
MEMORY_LIMIT = 8 * 2**30
"""Largest memory the arrays of a run over its time grid may take: the time grid, the distinct
roads' samples and the kept histories [bytes]."""
CAR_FIELDS = ("sprung_mass", "unsprung_mass", "spring_stiffness", "tyre_stiffness",
              "tyre_damping")


@dataclasses.dataclass(frozen=True)
class Batch:
    """Per-case parameter values after broadcasting (one entry per batch field)."""

    shape: tuple[int, ...]
    values: dict[str, np.ndarray]  # "component.field" -> (n_cases,)
    swept: tuple[str, ...]
    _variants: dict = dataclasses.field(default_factory=dict, init=False, repr=False,
                                        compare=False)
    """``distinct``'s answers, so that every stage of a run shares one scalar copy of each
    distinct component (a random road generates its profile once per run, not per stage)."""

    @property
    def size(self) -> int:
        return math.prod(self.shape)

    def component(self, prefix, component, case):
        """Scalar copy of ``component`` for one case."""
        changes = {name.split(".", 1)[1]: self.values[name][case].item()
                   for name in self.swept if name.startswith(prefix + ".")}
        return dataclasses.replace(component, **changes) if changes else component

    def distinct_rows(self, prefixes, leading=()):
        """The distinct combinations of the swept fields of the components ``prefixes`` (rows,
        one column per field, sorted by the ``leading`` fields first) and the row of each case
        (n_cases,); one empty row when none of their fields is swept."""
        swept = [name for name in self.swept if name.split(".", 1)[0] in prefixes]
        if not swept:
            return np.zeros((1, 0)), np.zeros(self.size, dtype=np.int64)
        swept.sort(key=lambda name: name not in leading)  # stable: the others keep their order
        return unique_rows([self.values[name] for name in swept])

    def distinct(self, components: dict):
        """Scalar copies of the ``components`` ({prefix: component}), one tuple per distinct
        combination of their swept fields, and the index of each case's tuple (n_cases,)."""
        key = tuple((prefix, id(c)) for prefix, c in components.items())
        held = self._variants.get(key)
        if held is not None and all(a is b for a, b in zip(held[0], components.values())):
            return held[1], held[2]
        leading = {f"{prefix}.{field}" for prefix, c in components.items()
                   for field in getattr(c, "realisation_fields", ())}
        rows, index = self.distinct_rows(components, leading)
        if rows.shape[1] == 0:
            variants = [tuple(components.values())]
        else:
            first = np.unique(index, return_index=True)[1]  # each row's first case
            variants = [tuple(self.component(prefix, c, int(case))
                              for prefix, c in components.items()) for case in first]
            index = index.astype(np.int64)
        self._variants[key] = (tuple(components.values()), variants, index)
        return variants, index

    def columns(self, values) -> np.ndarray:
        """The scalars or arrays ``values``, each broadcast to the batch, as the columns of a
        contiguous (n_cases, len(values)) array."""
        return np.ascontiguousarray(np.column_stack(
            [np.broadcast_to(np.asarray(value, float), self.shape).reshape(-1)
             for value in values]))

    def per_case(self, components: dict, evaluate):
        """``evaluate(*scalar components)`` for every case, computed once per distinct
        combination and stacked: (n_cases, ...)."""
        variants, index = self.distinct(components)
        rows = np.array([np.asarray(evaluate(*variant), dtype=float) for variant in variants])
        return np.ascontiguousarray(rows[index])


def unique_rows(columns):
    """Unique rows of stacked per-case columns (in lexicographic order) and, for each case, its
    row index; a lexicographic sort of the columns, much faster than ``np.unique(axis=0)``."""
    table = np.column_stack(columns)
    if table.shape[0] == 0:
        return table, np.zeros(0, dtype=np.int64)
    order = np.lexsort(table.T[::-1])
    ordered = table[order]
    starts = np.concatenate([[True], np.any(ordered[1:] != ordered[:-1], axis=1)])
    inverse = np.empty(table.shape[0], dtype=np.int64)
    inverse[order] = np.cumsum(starts) - 1
    return ordered[starts], inverse


def broadcast(components: dict, extra: dict | None = None) -> Batch:
    """Broadcast the array fields of ``components`` ({prefix: component}) and the ``extra``
    per-case arrays ({"name.field": array}, such as ``initial_state_columns``) into cases."""
    arrays = {}
    for prefix, component in components.items():
        for field in component.batch_fields:
            arrays[f"{prefix}.{field}"] = np.asarray(getattr(component, field))
    arrays.update(extra or {})
    shape = broadcast_shape("simulate", "the array parameters of the components",
                            {k: a.shape for k, a in arrays.items()})
    values = {k: np.broadcast_to(a, shape).reshape(-1) for k, a in arrays.items()}
    swept = tuple(k for k, a in arrays.items() if a.ndim > 0)
    return Batch(tuple(shape), values, swept)


@dataclasses.dataclass(frozen=True)
class RunPlan:
    """Everything a back-end needs for one batch (arrays per case have n_cases rows).

    car, damper, controller, road : the components as given
    batch : Batch; time : sample times [s]; dt : step [s]
    warm_steps : the first samples (steps of dt) left out of the summary metrics: the summary
        covers the samples k >= warm_steps [-]
    period_steps, delay_steps : control period and delay in steps
    keep : names of the kept histories; metrics : keys of the streamed summary metrics
    integrator : EXACT or RK4
    car_values : (n, 5) m1, m2, k1, k2, c2; law_parameters : (n, n_p)
    control : (n, 2) hysteresis and largest demand change per control sample
    sensing : the Sensing vector at the control period
    damper_parameters : (n, n_q); tables : (n_tables, r, c); table_of_case : (n,)
    damper_forms : the damper classes whose kernels run the batch (``Damper.engine_form``);
        form_of_table : (n_tables,) the index of each table's cases' class among them
    levels : (n, 2) the damper's realised value at demand 0 and 1
    time_constant : (n,) [s]; initial_state : (n, 4); sos : comfort sections (m, 6)
    static_load : (n,) [N]; comfort_weighting : name or None
    diagnostics : what the inputs reveal about the result before it runs (a degenerate run)
    """

    car: QuarterCar
    damper: Damper
    controller: Controller
    road: Road
    batch: Batch
    time: np.ndarray
    dt: float
    warm_steps: int
    period_steps: int
    delay_steps: int
    keep: tuple[str, ...]
    metrics: tuple[str, ...]
    integrator: int
    car_values: np.ndarray
    law_parameters: np.ndarray
    control: np.ndarray
    sensing: np.ndarray
    damper_parameters: np.ndarray
    tables: np.ndarray
    table_of_case: np.ndarray
    damper_forms: tuple[type, ...]
    form_of_table: np.ndarray
    levels: np.ndarray
    time_constant: np.ndarray
    initial_state: np.ndarray
    sos: np.ndarray
    static_load: np.ndarray
    comfort_weighting: str | None
    diagnostics: tuple[str, ...] = ()

    @property
    def n_cases(self) -> int:
        return self.batch.size

    @property
    def on_off(self) -> bool:
        return bool(self.controller.on_off)

    def case_components(self, case):
        """Scalar (car, damper, controller, road) of one case."""
        b = self.batch
        return (b.component("car", self.car, case), b.component("damper", self.damper, case),
                b.component("controller", self.controller, case),
                b.component("road", self.road, case))


def check_types(car, damper, controller, road):
    """Refuse components of the wrong kind, or a law its damper cannot serve."""
    examples = {"car": 'sa.parameter_set("goszczak2020")', "damper": "sa.dampers.Linear(2200.0)",
                "controller": "sa.control.Passive()", "road": "sa.roads.Chirp()"}
    for name, value, cls in (("car", car, QuarterCar), ("damper", damper, Damper),
                             ("controller", controller, Controller), ("road", road, Road)):
        if not isinstance(value, cls):
            raise ParameterError(
                f"simulate: `{name}`={value!r} is not a {cls.__module__}.{cls.__name__}; "
                f"build one, e.g. {examples[name]}")
    law = type(controller)
    if (law.switching if controller.on_off else law.demand) is None:
        raise IncompatibleComponentsError(
            f"simulate: the {law.__name__} law defines no compiled rule (a `switching` "
            "function for an on-off law or a `demand` function); see docs/engine.md, "
            "'Extending'")
    if type(damper).target_law is None:
        raise IncompatibleComponentsError(
            f"simulate: the {type(damper).__name__} damper defines no compiled `target_law`; "
            "see docs/engine.md, 'Extending'")
    if not damper.controllable and type(controller).__name__ != "Passive":
        raise IncompatibleComponentsError(
            f"simulate: the {law.__name__} law cannot drive a {type(damper).__name__} damper, "
            "whose damping is fixed; use sa.dampers.TwoState(c_min=..., c_max=...) or the "
            "Passive controller")
    if damper.active != controller.active and type(controller).__name__ != "Passive":
        if damper.active:
            raise IncompatibleComponentsError(
                f"simulate: the {law.__name__} law asks for damping coefficients, but "
                "dampers.Active is a force actuator; use sa.control.ActiveLQR with it, or a "
                "semi-active damper (TwoState, Continuous, Hydraulic)")
        raise IncompatibleComponentsError(
            f"simulate: the {law.__name__} law commands an active force, which a "
            f"{type(damper).__name__} damper cannot give; use sa.dampers.Active(max_force=...)")


def check_reads(controller, model, coordinates):
    """Refuse a law that reads a body rate (``measurements.BODY_RATES``) of a coordinate the
    model ``model`` (its body ``coordinates``) has not."""
    for name in type(controller).reads:
        needed = BODY_RATES.get(name)
        if needed is not None and needed not in coordinates:
            has = {"heave": "the heave only", "pitch": "heave and pitch"}
            raise ParameterError(
                f"simulate: the {type(controller).__name__} law reads {name!r}, which a {model} "
                f"has not (its body has {has.get(coordinates[-1], ', '.join(coordinates))}); "
                "run it on a car with that motion (sa.HalfCar for pitch, sa.FullCar for roll)")


def time_grid(road, duration, dt):
    """(dt, sample times) of a run, refusing a step the road cannot bear, a duration that is not
    a whole number of steps and a run of more than ``MAX_STEPS`` steps."""
    dt = check_number("simulate", "dt", dt, "positive", "s", fix="give a step such as 1e-3 s")
    given = duration is not None
    if duration is None:
        duration = road.natural_duration
        if duration is None:
            raise ParameterError(
                f"simulate: `duration` is required for a {type(road).__name__} road, which has "
                "no natural length; give e.g. duration=5.0 (seconds)")
        if np.ndim(duration) > 0:
            raise ParameterError(
                f"simulate: the {type(road).__name__} roads of the batch last "
                f"{np.min(duration):g} to {np.max(duration):g} s; give one `duration` (at "
                f"most {np.min(duration):g} s to stay on every road)")
    duration = check_number("simulate", "duration", duration, "positive", "s")
    if not isinstance(dt, float) or not isinstance(duration, float):
        raise ParameterError("simulate: `dt` and `duration` must be scalars, not arrays")
    if dt >= duration:
        raise ParameterError(
            f"simulate: `dt`={dt} s is not smaller than `duration`={duration} s; use a step "
            f"of at most {duration / 100:g} s")
    check_road_step(road, dt)
    ratio = duration / dt
    if not ratio <= MAX_STEPS:
        source = ("`duration`" if given else
                  f"`duration` (None: the {type(road).__name__} road's natural duration)")
        raise ParameterError(
            f"simulate: {source}={duration:g} s at `dt`={dt:g} s is {ratio:.3g} steps, more "
            f"than the {MAX_STEPS:.0e} a run may take: use a larger `dt` (at least "
            f"{duration / MAX_STEPS:.3g} s) or a shorter run (at most {MAX_STEPS * dt:.4g} s "
            "at this step; split a long one)")
    n_steps = round(ratio)
    if abs(n_steps * dt - duration) > 1e-9 * duration:
        raise ParameterError(
            f"simulate: `duration`={duration} s is not a whole number of steps `dt`={dt} s; "
            f"use duration={n_steps * dt:.10g} s or a step that divides it")
    return dt, np.arange(n_steps + 1) * dt


def warm_up_steps(warm_up, dt, time):
    """The steps of ``dt`` [s] in the warm-up ``warm_up`` [s] that the summary leaves out of the
    run sampled at ``time`` [s], refusing a warm-up that is not one time >= 0, not a whole
    number of steps, or that leaves fewer than 2 samples in the summary (not shorter than the
    run)."""
    warm_up = check_number("simulate", "warm_up", warm_up, "non_negative", "s", kind="time",
                           fix="give the seconds left out of the summary, e.g. warm_up=1.0")
    if not isinstance(warm_up, float):
        raise ParameterError(
            f"simulate: `warm_up` is an array of shape {np.shape(warm_up)}: it must be one time "
            "[s], the same for every case of the batch; give e.g. warm_up=1.0")
    steps = round(warm_up / dt)
    try:
        check_whole_steps("simulate", "dt", dt, {"the warm-up `warm_up`": warm_up})
    except ParameterError as error:
        raise ParameterError(f"{error}; or keep the step and give warm_up="
                             f"{max(steps, 1) * dt:.10g} s") from None
    duration = float(time[-1])
    if steps > time.size - 2:
        raise ParameterError(
            f"simulate: `warm_up`={warm_up} s is not shorter than the run (`duration`="
            f"{duration:g} s): the summary must keep at least 2 samples; give a warm-up of at "
            f"most {duration - dt:.10g} s or a longer `duration`")
    return steps


def _whole_steps(controller, name, value, dt, minimum):
    ratio = value / dt
    steps = round(ratio)
    if steps < minimum or abs(steps - ratio) > 1e-9 * max(ratio, 1.0):
        raise ParameterError(
            f"{type(controller).__name__}: `{name}`={value} s is not a whole multiple of "
            f"`dt`={dt} s; use {name}={max(steps, minimum) * dt:.10g} s or a step that "
            "divides it")
    return steps


def control_timing(controller, dt, duration):
    """(period, delay) of the controller in whole steps."""
    period = 1 if controller.period is None else _whole_steps(controller, "period",
                                                             controller.period, dt, 1)
    delay = _whole_steps(controller, "delay", controller.delay, dt, 0)
    if controller.period is not None and controller.period >= duration:
        raise ParameterError(
            f"{type(controller).__name__}: `period`={controller.period} s is not shorter than "
            f"the run ({duration:g} s): the law would act once; give a period of at most "
            f"{duration / 10:g} s")
    if controller.delay >= duration:
        raise ParameterError(
            f"{type(controller).__name__}: `delay`={controller.delay} s is not shorter than "
            f"the run ({duration:g} s): no demand would ever act; give a delay of a few "
            "milliseconds")
    return period, delay


def check_step(combos, dt, integrator, damper):
    """Refuse a step too large for the fastest mode of any (car, coefficient) combination,
    naming the damper where its coefficient sets that mode. Only the combinations whose
    ``eigenvalue_bound`` exceeds a limit get their eigenvalues computed: the others pass both
    checks (|Im lambda| <= |lambda| <= the bound), and the worst combination of a failing
    check is always among the computed ones, so the verdict and the message are those of
    every combination's eigenvalues."""
    largest_rate = 2 * np.pi / (SAMPLES_PER_PERIOD * dt)  # |Im lambda| the checks allow [1/s]
    if integrator == RK4:
        largest_rate = min(largest_rate, RK4_STABILITY_LIMIT / dt)
    # a NaN bound is computed too
    combos = combos[~(eigenvalue_bound(*combos.T) <= largest_rate)]
    if combos.shape[0] == 0:
        return
    lam = eigenvalues(*combos.T)
    magnitude = np.abs(lam).max()
    oscillation = np.abs(lam.imag).max() / (2 * np.pi)
    if integrator == RK4 and magnitude * dt > RK4_STABILITY_LIMIT:
        limit = RK4_STABILITY_LIMIT / magnitude
        worst = combos[int(np.argmax(np.abs(lam).max(axis=-1)))]
        undamped = np.abs(eigenvalues(*worst[:5], 0.0)).max()
        cause, fix = "the car", ""
        if undamped * dt <= RK4_STABILITY_LIMIT:
            fields = ", ".join(f"`{f}`" for f in damper.range_fields)
            cause = (f"the car with the damper's firmest coefficient, {worst[5]:.4g} N s/m "
                     f"({type(damper).__name__}, set by {fields or 'its fields'})")
            fix = ", or a softer damper"
        raise ParameterError(
            f"simulate: `dt`={dt} s is too large for the fastest mode of {cause} "
            f"(|lambda| = {magnitude:.4g} 1/s) with the RK4 integrator: use dt <= {limit:.3g} s"
            f"{fix}")
    if oscillation * dt * SAMPLES_PER_PERIOD > 1.0:
        limit = 1.0 / (SAMPLES_PER_PERIOD * oscillation)
        raise ParameterError(
            f"simulate: `dt`={dt} s is too large for the fastest mode of the car, at "
            f"{oscillation:.3g} Hz (wheel hop), with the "
            f"{'exact' if integrator == EXACT else 'RK4'} integrator: use "
            f"dt <= {limit:.3g} s ({SAMPLES_PER_PERIOD} steps per period)")


def check_road_step(road, dt):
    """Refuse a step too coarse for the road's highest frequency."""
    highest = road.max_frequency
    if highest is None:
        return
    highest = float(np.max(highest))
    if highest * dt * ROAD_SAMPLES_PER_PERIOD > 1.0:
        limit = 1.0 / (ROAD_SAMPLES_PER_PERIOD * highest)
        raise ParameterError(
            f"simulate: `dt`={dt} s is too large for the {type(road).__name__} road, which "
            f"excites up to {highest:.4g} Hz: use dt <= {limit:.3g} s "
            f"({ROAD_SAMPLES_PER_PERIOD} steps per period), or smooth the road")


def control_diagnostics(controller, period_steps, delay_steps, n_steps, dt):
    """The diagnostic of a law whose demand acts fewer than twice within the run of
    ``n_steps`` steps of ``dt`` [s] (its samples every ``period_steps``, each acting
    ``delay_steps`` later): its first demand is then held to the end; empty when it acts at
    least twice."""
    acting = (n_steps - delay_steps) // period_steps + 1
    if acting >= 2:
        return ()
    name = type(controller).__name__
    return (f"control: the {name} law's demand acts {acting} time(s) within the run (`period`="
            f"{period_steps * dt:g} s, `delay`={delay_steps * dt:g} s, run {n_steps * dt:g} s): "
            "its first demand is held to the end; give a shorter `period` or `delay`, or a "
            "longer run",)


def road_diagnostics(road, duration):
    """The diagnostic of a road that never reaches the car: it starts at or after the end of
    the run ``duration`` [s] (in any case of the batch); empty when it does reach it."""
    onset = np.asarray(road.onset)
    late = onset >= duration
    if not np.any(late):
        return ()
    where = "" if onset.ndim == 0 else f" in {int(np.sum(late))} of {late.size} road variants"
    return (f"road: the {type(road).__name__} road starts at `{road.onset_field}`="
            f"{float(np.max(onset)):g} s, not before the end of the run ({duration:g} s){where}: "
            "it never reaches the car, which only shows its initial state; give a longer "
            f"`duration` or an earlier `{road.onset_field}`",)


def check_memory(batch, keep, samples):
    """Refuse a run whose arrays over the time grid (the grid, the distinct roads' samples, the
    kept histories) would exceed ``MEMORY_LIMIT``."""
    roads = len(batch.distinct_rows(("road",))[0])
    parts = {"the time grid": samples, f"{roads} distinct road(s)": 2 * roads * samples,
             f"{len(keep)} kept signal(s) of {batch.size} case(s)": len(keep) * batch.size
             * samples}
    needed = 8 * sum(parts.values())
    if needed > MEMORY_LIMIT:
        largest = max(parts, key=parts.get)
        raise ParameterError(
            f"simulate: the run needs {needed / 2**30:.1f} GiB over its {samples} samples, most "
            f"for {largest}; the limit is {MEMORY_LIMIT / 2**30:.0f} GiB: keep fewer signals "
            "(signals=[] keeps only the summary), simulate fewer cases or a shorter duration "
            "at a time")


def choose_integrator(integrator, damper):
    """EXACT where the damper allows it (a force -a v at two levels, no lag), else RK4."""
    choice = check_choice("simulate", "integrator", integrator, INTEGRATORS)
    if choice == "exact" and not damper.exact_levels:
        name = type(damper).__name__
        reason = (f"the {name} damper's force is nonlinear in the velocity"
                  if not damper.linear_in_velocity else
                  f"the {name} damper's coefficient takes more than two levels"
                  if not damper.two_levels else "the damper has a time constant > 0")
        raise IncompatibleComponentsError(
            "simulate: `integrator`='exact' needs a linear damper whose coefficient is constant "
            f"over each step, but {reason}; use integrator='rk4' or 'auto'")
    if choice == "rk4" or (choice == "auto" and not damper.exact_levels):
        return RK4
    return EXACT


def choice_list(name, values, choices, what, example, default):
    """The distinct names of the list ``values`` (the keyword ``name`` of simulate), each one of
    ``choices``; a string, or anything not a list of names, is refused naming ``what`` they
    are, with ``example`` and what None means (``default``)."""
    try:
        items = None if isinstance(values, str) else list(values)
    except TypeError:
        items = None
    if items is None:
        raise ParameterError(
            f"simulate: `{name}`={values!r} must be a list of {what} names, e.g. [{example!r}], "
            f"or None for {default}")
    for item in items:
        check_choice("simulate", name, item, choices)
    return tuple(dict.fromkeys(items))


def kept_signals(signals):
    """The names of the histories to keep (None: all)."""
    if signals is None:
        return SIGNAL_NAMES
    return choice_list("signals", signals, SIGNAL_NAMES, "signal", "body_acceleration",
                       "all ([] keeps none)")


def summary_metrics(summary, weighting):
    """The summary metrics to stream (None: the default set of ``signals.summary_keys``)."""
    if summary is None:
        return summary_keys(weighting is not None)
    keys = choice_list("summary", summary, all_metric_keys(), "metric", "body_acceleration_rms",
                       "the default set")
    for key in keys:
        if key in WEIGHTED_METRICS and weighting is None:
            raise ParameterError(
                f"simulate: `summary` asks for {key!r} but `comfort_weighting` is None; give "
                "a weighting (\"Wk\", \"Wd\" or \"Wf\") or leave the metric out")
    return keys


INITIAL_STATE_FIELDS = ("body_displacement", "body_velocity", "wheel_displacement",
                        "wheel_velocity")
"""The entries of an initial state [m, m/s, m, m/s]; an array of states sweeps them as the
batch fields ``initial_state.<entry>``."""


def _states(initial_state) -> np.ndarray:
    """``initial_state`` as a checked float array of shape (..., 4)."""
    try:
        shape = np.shape(initial_state)
    except ValueError:  # a ragged sequence
        shape = None
    if isinstance(initial_state, str) or not shape or shape[-1] != 4:
        given = (f"an array of shape {shape}" if shape and len(shape) > 1
                 else repr(initial_state))
        raise ParameterError(
            f"simulate: `initial_state`={given} must be 4 finite numbers "
            "[body displacement m, body velocity m/s, wheel displacement m, wheel velocity m/s],"
            " an array of such states (shape (..., 4): one per case, broadcast with the array "
            'parameters as they broadcast with each other) or "road"')
    return np.asarray(check_number("simulate", "initial_state", initial_state, kind="state"))


def checked_start(initial_state):
    """``initial_state`` checked once for ``initial_state_columns`` and ``initial_states``:
    None (at rest), "road", or the states as a float array of shape (..., 4)."""
    if initial_state is None or (isinstance(initial_state, str) and initial_state == "road"):
        return initial_state
    return _states(initial_state)


def initial_state_columns(start) -> dict:
    """The batch fields an array of initial states (shape (..., 4), ``...`` not empty) adds:
    {"initial_state.<entry>": (...) array}; none for None, "road" or a single state.
    ``start`` is ``checked_start(initial_state)``."""
    if start is None or isinstance(start, str) or start.ndim == 1:
        return {}
    return {f"initial_state.{entry}": start[..., j]
            for j, entry in enumerate(INITIAL_STATE_FIELDS)}


def initial_states(start, batch, road):
    """Initial state of every case (n_cases, 4): at rest, given (one state for every case, or
    one per case as ``initial_state_columns`` put them in the batch), or riding on the
    road. ``start`` is ``checked_start(initial_state)``."""
    if isinstance(start, str):  # "road"
        variants, road_of_case = batch.distinct({"road": road})
        state = np.array([[v.displacement(0.0), v.velocity(0.0)] for (v,) in variants])
        return np.ascontiguousarray(state[road_of_case][:, [0, 1, 0, 1]])
    if start is None:
        return np.zeros((batch.size, 4))
    if start.ndim == 1:
        return np.tile(start, (batch.size, 1))
    return np.ascontiguousarray(np.column_stack([batch.values[f"initial_state.{entry}"]
                                                 for entry in INITIAL_STATE_FIELDS]))


def comfort_filter(weighting, dt):
    """Second-order sections of the comfort weighting at the step's rate (none for None)."""
    if weighting is None:
        return np.zeros((0, 6))
    check_choice("simulate", "comfort_weighting", weighting, metrics.WEIGHTINGS)
    try:
        return metrics.weighting_sos(weighting, 1.0 / dt)
    except ParameterError as error:
        raise ParameterError(
            f"simulate: `dt`={dt} s is too coarse for the {weighting} comfort weighting "
            f"({error}); use a smaller dt or comfort_weighting=None") from None


def _damper_arrays(batch, damper):
    """(vectors (n, n_q), tables (n_tables, r, c), table of each case (n,), the damper
    classes the kernels run (``Damper.engine_form``), the index of each table's class) of the
    batch's dampers: vectors built field by field where they are just fields, else once per
    distinct damper; one table per distinct damper (the car kernels read it whatever the
    form), a single placeholder table for dampers without one."""
    if damper.vector_fields is not None:
        vectors = batch.columns([getattr(damper, f) for f in damper.vector_fields])
    else:
        vectors = batch.per_case({"damper": damper}, lambda d: d.vector())
    if type(damper).lookup_table is Damper.lookup_table:
        return (vectors, damper.lookup_table()[None], np.zeros(batch.size, dtype=np.int64),
                (damper.engine_form(),), np.zeros(1, dtype=np.int64))
    variants, table_of_case = batch.distinct({"damper": damper})
    tables = np.stack([d.lookup_table() for (d,) in variants])
    forms = [d.engine_form() for (d,) in variants]
    classes = tuple(dict.fromkeys(forms))
    return (np.ascontiguousarray(vectors), np.ascontiguousarray(tables), table_of_case,
            classes, np.array([classes.index(form) for form in forms], dtype=np.int64))


def plan(car, damper, controller, road, *, duration, dt, signals, integrator, initial_state,
         comfort_weighting, summary=None, warm_up=0.0,
         body=("QuarterCar", ("heave",))) -> RunPlan:
    """Check a run and prepare its per-case arrays (see ``RunPlan``); ``warm_up`` [s] is the
    time the summary leaves out (``simulate``); ``body`` (the model's name, its body
    coordinates) is the car a corner belongs to, whose rates a law may read."""
    check_types(car, damper, controller, road)
    check_reads(controller, *body)
    dt, time = time_grid(road, duration, dt)
    warm_steps = warm_up_steps(warm_up, dt, time)
    period_steps, delay_steps = control_timing(controller, dt, float(time[-1]))
    keep = kept_signals(signals)
    metrics_kept = summary_metrics(summary, comfort_weighting)
    components = {"car": car, "damper": damper, "controller": controller, "road": road}
    start = checked_start(initial_state)
    batch = broadcast(components, initial_state_columns(start))
    car_values = batch.columns([getattr(car, f) for f in CAR_FIELDS])
    integrator_code = choose_integrator(integrator, damper)
    coefficients = batch.columns(damper.coefficient_range())
    combos, _ = unique_rows([np.repeat(car_values[:, j], 2) for j in range(5)]
                            + [coefficients.reshape(-1)])
    check_step(combos, dt, integrator_code, damper)
    check_memory(batch, keep, time.size)
    sos = comfort_filter(comfort_weighting, dt)
    law_parameters = batch.per_case({"car": car, "controller": controller},
                                    lambda c, law: law.parameters(c))
    if law_parameters.ndim == 1 or law_parameters.shape[1] == 0:
        law_parameters = np.zeros((batch.size, 1))
    damper_parameters, tables, table_of_case, damper_forms, form_of_table = _damper_arrays(
        batch, damper)
    period = period_steps * dt
    max_change = (np.inf if controller.rate_limit is None
                  else controller.rate_limit * period)
    control = np.tile([controller.hysteresis, max_change], (batch.size, 1))
    time_constant = batch.columns([getattr(damper, "time_constant", 0.0)])[:, 0].copy()
    static_load = np.ascontiguousarray(
        (car_values[:, 0] + car_values[:, 1]) * STANDARD_GRAVITY)
    return RunPlan(
        car=car, damper=damper, controller=controller, road=road, batch=batch, time=time, dt=dt,
        warm_steps=warm_steps, period_steps=period_steps, delay_steps=delay_steps, keep=keep,
        metrics=metrics_kept, integrator=integrator_code, car_values=car_values,
        law_parameters=law_parameters, control=np.ascontiguousarray(control),
        sensing=controller.sensing.vector(period), damper_parameters=damper_parameters,
        tables=tables, table_of_case=table_of_case.astype(np.int64),
        damper_forms=damper_forms, form_of_table=form_of_table,
        levels=batch.columns(damper.levels()), time_constant=time_constant,
        initial_state=initial_states(start, batch, road), sos=sos,
        static_load=static_load, comfort_weighting=comfort_weighting,
        diagnostics=(control_diagnostics(controller, period_steps, delay_steps, time.size - 1,
                                         dt)
                     + road_diagnostics(road, float(time[-1]))))


def keep_indices(keep):
    """Signal indices of the kept histories (int64 array)."""
    return np.array([SIGNAL_INDEX[k] for k in keep], dtype=np.int64)
