"""simulate(): the one orchestrator wiring a car, a damper, a controller and a road into a run."""

from __future__ import annotations

import inspect
import warnings

import numpy as np

from . import __version__
from ._validation import check_choice
from .control.base import Controller
from .dampers import Damper, Hydraulic
from .engine import batch as batching
from .engine import compressible, fast, reference, vehicles
from .engine.kernel import EXACT
from .exceptions import ParameterError, SemiactiveWarning, SimulationError
from .result import CarResult, Result
from .roads.base import Road
from .signals import SIGNAL_INDEX, metrics_of_histories
from .vehicle import QuarterCar

METHODS = ("fast", "reference")


def simulate(car: QuarterCar, damper: Damper, controller: Controller, road: Road, *,
             duration: float | None = None, dt: float = 5e-4, signals=None,
             method: str = "fast", integrator: str = "auto", initial_state=None,
             comfort_weighting: str | None = "Wk", summary=None, warm_up: float = 0.0,
             strict: bool = False) -> Result:
    """Simulate a batch of quarter cars (or half or full cars) and return their signals and
    summary metrics.

    car : QuarterCar, HalfCar or FullCar - the vehicle; a car returns a ``CarResult`` with a
        corner axis and the body's signals and comfort metrics (``docs/cars.md``)
    damper : Damper - the damper (Linear, TwoState, Continuous, Hydraulic, Active); for a car,
        one for every corner or a dict by corner name ("front", "rear_left", ...)
    controller : Controller - the control law (Passive, SignSwitching, Skyhook, ...); for a
        car, one for every corner or a dict by corner name
    road : Road - the road input (Chirp, Step, Bump, Sine, ISO8608, Measured); for a car, one
        road for both tracks or a ``roads.Tracks`` (the rear wheels meet it a wheelbase later)
    duration : float - simulated time; default: the road's natural duration [s]
    dt : float - fixed step of the mechanics and of the recorded signals [s]
    signals : list of str or None - time histories to keep; None keeps all, [] none (the
        summary is always computed) [-]
    method : str - "fast" (compiled batch engine) or "reference" (scipy solve_ivp with event
        location where the law allows it, in closed form where the car is linear between
        switches on a Sine road; one case at a time, for validation)
    integrator : str - "auto", "exact" (exact discretisation with a piecewise-constant
        coefficient) or "rk4" (classical Runge-Kutta, any damper)
    initial_state : array_like, "road" or None - [body displacement, body velocity, wheel
        displacement, wheel velocity] at t = 0, from static equilibrium, or an array of such
        states (shape (..., 4)), one per case like any array parameter (its leading shape
        broadcasts with theirs; ``result.coords`` then holds ``initial_state.<entry>``,
        ``engine.batch.INITIAL_STATE_FIELDS``); None starts at rest; "road" starts the car
        riding rigidly on the road (both masses at the road's height and velocity at t = 0,
        springs at their static deflection) [m, m/s, m, m/s]
    comfort_weighting : str or None - ISO 2631-1 weighting ("Wk", "Wd", "Wf") of the body
        acceleration for the streamed comfort metrics a_w and VDV in the summary; None leaves
        them out (they need dt <= 5 ms for Wk and Wd) [-]
    summary : list of str or None - the summary metrics to stream, by key
        (``semiactive.signals.all_metric_keys()``: any statistic of any signal, and the
        ``STREAMED`` metrics); None streams the default set (``signals.summary_keys``). The
        compiled engine computes only what is asked for [-]
    warm_up : float - the first seconds of the run, simulated as usual (histories, the
        controller, the actuator, the comfort weighting filter and the jerk all run through
        them) but left out of every summary metric: the summary covers [warm_up, duration],
        the samples from warm_up / dt on, and its means divide by their number. A whole number
        of steps dt, >= 0 and shorter than the run; ``duration`` stays the whole simulated
        time, and ``result.provenance["warm_up"]`` records it. A warm-up of a few seconds
        leaves out the start transient, such as the kick of initial_state="road" [s]
    strict : bool - raise SimulationError when the run's result is extrapolated or degenerate
        (``result.diagnostics``: a damper table overrun, a road that never reaches the car),
        before running where the inputs show it; False returns the result with its diagnostics
        and warns once (``SemiactiveWarning``)

    Any numeric parameter of a component may be an array: arrays broadcast (numpy rules) into
    a batch of cases that runs in one compiled call; ``result.batch_shape`` is their shape.
    """
    method = check_choice("simulate", "method", method, METHODS)
    if not isinstance(strict, bool):
        raise ParameterError(f"simulate: `strict`={strict!r} must be True or False")
    from .cars import FullCar, HalfCar

    if isinstance(car, (HalfCar, FullCar)):
        return _simulate_car(car, damper, controller, road, duration=duration, dt=dt,
                             signals=signals, method=method, integrator=integrator,
                             initial_state=initial_state, comfort_weighting=comfort_weighting,
                             summary=summary, warm_up=warm_up, strict=strict)
    plan = batching.plan(car, damper, controller, road, duration=duration, dt=dt,
                         signals=signals, integrator=integrator, initial_state=initial_state,
                         comfort_weighting=comfort_weighting, summary=summary,
                         warm_up=warm_up)
    if plan.diagnostics and strict:
        raise SimulationError("simulate (strict): " + "; ".join(plan.diagnostics))
    chambered = _chambered(damper)
    if chambered or method == "reference":
        solver = compressible if chambered else reference
        histories, table, diagnostics = _run_per_case(solver, plan)
        integrator_name = (compressible.SOLVER_NAME if chambered
                           else reference.solver_name(plan))
    else:
        histories, table, flags = fast.run(plan)
        diagnostics = fast.out_of_range_messages(flags, plan)
        integrator_name = "exact" if plan.integrator == EXACT else "rk4"
    diagnostics = [*plan.diagnostics, *diagnostics]
    _check_outcome(diagnostics, strict, np.isfinite(table).all(axis=1))
    event_located = method == "reference" and _event_located(plan)
    provenance = _provenance(plan, method, integrator_name, event_located,
                             (car, damper, controller, road), comfort_weighting)
    return Result(time=plan.time, signals=dict(zip(plan.keep, histories)),
                  summary=dict(zip(plan.metrics, table.T)),
                  coords={name: plan.batch.values[name] for name in plan.batch.swept},
                  batch_shape=plan.batch.shape, provenance=provenance, diagnostics=diagnostics)


AHEAD_STEPS = 8
"""Steps of the short run whose plan ``compile_ahead`` builds: a kernel's machine code depends
on the types of its arguments only, not on the run's length [-]."""


def compile_ahead(car, damper, controller, road, **options) -> None:
    """Start compiling, in a worker process, the kernel ``simulate(car, damper, controller,
    road, **options)`` runs, and return at once: a study that knows its runs before it makes
    them has their kernels compiled in parallel, one per core, while it computes, and
    ``simulate`` waits for a compilation still under way. Nothing is run; a kernel already
    compiled or cached, the reference method and a damper with chambers start nothing. The
    arguments are checked as ``simulate`` checks them, on the plan of a run of
    ``AHEAD_STEPS`` steps (its road samples included)."""
    from .cars import FullCar, HalfCar
    from .engine import build

    bound = inspect.signature(simulate).bind(car, damper, controller, road, **options)
    bound.apply_defaults()
    options = {name: bound.arguments[name] for name in bound.arguments
               if name not in ("car", "damper", "controller", "road", "method", "strict")}
    if bound.arguments["method"] == "reference" or _chambered(damper):
        return
    options.update(duration=AHEAD_STEPS * options["dt"], warm_up=0.0)
    if isinstance(car, (HalfCar, FullCar)):
        vehicles.prepare(vehicles.plan(car, damper, controller, road, **options),
                         load=build.compile_ahead)
    else:
        fast.prepare(batching.plan(car, damper, controller, road, **options),
                     load=build.compile_ahead, maps=False)


def _chambered(damper) -> bool:
    """Whether ``damper`` has compressible chambers: it runs on their stiff solver, not on a
    compiled kernel."""
    return isinstance(damper, Hydraulic) and damper.chambers is not None


def _simulate_car(car, damper, controller, road, *, method, strict, **options) -> CarResult:
    """simulate() for a car with several corners (``cars.HalfCar``, ``cars.FullCar``): one
    damper and one law per corner (one for all, or a dict by corner), the road one
    ``roads.Tracks`` (or one Road for both tracks); see ``engine.vehicles``."""
    plan = vehicles.plan(car, damper, controller, road, **options)
    if plan.diagnostics and strict:
        raise SimulationError("simulate (strict): " + "; ".join(plan.diagnostics))
    run = vehicles.run if method == "fast" else vehicles.run_reference
    histories, body_histories, table, body_table, flags = run(plan)
    diagnostics = list(plan.diagnostics)
    for j, (name, corner_plan) in enumerate(zip(car.corner_names, plan.corners)):
        diagnostics += [f"corner {name!r}: {message}" for message in
                        fast.out_of_range_messages(flags[:, j], corner_plan)]
    finite = np.isfinite(table).all(axis=(1, 2)) & np.isfinite(body_table).all(axis=1)
    _check_outcome(diagnostics, strict, finite, depth=2)
    body_names = vehicles.body_metric_names(car, plan.sos.shape[0] > 0)
    units = {**vehicles.body_signal_units(car),
             **{key: entry[0] for key, entry in vehicles.BODY_METRICS.items()},
             vehicles.TOTAL_VALUE: vehicles.TOTAL_VALUE_ENTRY[0]}
    provenance = _provenance(plan, method,
                             "rk4" if method == "fast" else "DOP853 (sampled control)", False,
                             (car, damper, controller, road), options["comfort_weighting"])
    provenance["wheel_delays"] = dict(zip(car.corner_names, plan.delays[0].tolist()))
    if plan.sos.shape[0]:
        provenance["rotational_weighting"] = vehicles.ROTATIONAL_WEIGHTING
    body_signals = (dict(zip(vehicles.body_signal_names(car), body_histories))
                    if plan.keep else {})
    return CarResult(time=plan.time, signals=dict(zip(plan.keep, histories)),
                     body_signals=body_signals,
                     summary={key: table[:, :, o] for o, key in enumerate(plan.metrics)},
                     body_summary={key: body_table[:, o] for o, key in enumerate(body_names)},
                     body_units=units, corner_names=car.corner_names, coords=plan.coords,
                     batch_shape=plan.shape, provenance=provenance, diagnostics=diagnostics)


def _check_outcome(diagnostics, strict, finite, depth=1):
    """Raise on the run's diagnostics when ``strict``, on a case with non-finite values (the
    flags ``finite`` per case) always; else warn once of the diagnostics, at the line that
    called simulate (``depth``: the calls between it and this function)."""
    if diagnostics and strict:
        raise SimulationError("simulate (strict): " + "; ".join(diagnostics))
    if not np.all(finite):
        raise SimulationError(
            f"simulate: case {int(np.flatnonzero(~finite)[0])} produced non-finite values; "
            "reduce `dt` or check its parameters")
    if diagnostics:
        warnings.warn("semiactive.simulate: " + "; ".join(diagnostics), SemiactiveWarning,
                      stacklevel=2 + depth)


def _provenance(plan, method, integrator, event_located, components, comfort_weighting):
    """The provenance of a run: version, method and integrator, the time grid, the control's
    timing and the components (car, damper, controller, road) as given."""
    provenance = {
        "semiactive_version": __version__, "method": method, "integrator": integrator,
        "dt": plan.dt, "duration": float(plan.time[-1]),
        "warm_up": float(plan.time[plan.warm_steps]),
        "control_period_steps": plan.period_steps, "control_delay_steps": plan.delay_steps,
        "control": ("continuous (event location)" if event_located
                    else f"sampled every {plan.period_steps * plan.dt:g} s"),
        "components": dict(zip(("car", "damper", "controller", "road"),
                               (repr(c) for c in components))),
    }
    if plan.sos.shape[0]:
        provenance["comfort_weighting"] = comfort_weighting
    return provenance


def _event_located(plan):
    from .engine.segments import CaseControl
    return CaseControl(plan, 0).event_located


def _run_per_case(solver, plan):
    """Run the cases one at a time with a per-case solver (the reference, or the stiff solver of
    compressible chambers): the back-end outputs of ``fast.run`` (histories, summary table)
    and the diagnostics, the summary evaluated from the histories by the kernel's terms over
    the same window (``signals.metrics_of_histories``)."""
    n = plan.n_cases
    histories = np.empty((len(plan.keep), n, plan.time.size))
    table = np.empty((n, len(plan.metrics)))
    kept = [SIGNAL_INDEX[name] for name in plan.keep]
    diagnostics = []
    for i in range(n):
        signals, messages = solver.simulate_case(plan, i)
        histories[:, i] = signals[kept]
        table[i] = metrics_of_histories(signals, plan.metrics, plan.sos, plan.static_load[i],
                                        plan.dt, plan.warm_steps)
        diagnostics += [f"case {i}: {message}" for message in messages]
    return histories, table, diagnostics
