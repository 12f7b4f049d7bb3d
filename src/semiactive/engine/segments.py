"""What the per-case solvers share: the controller of one case and the solve loop.

``CaseControl`` runs the same compiled pieces as the kernel (sensing, the law, hysteresis,
rate limit) on one case, with the demand acting after the controller's delay.
``integrate`` is the one event and segment loop of the reference and the compressible solvers:
scipy ``solve_ivp`` from stop to stop (road breakpoints, control samples, delayed demands, the
end), with event location on the law's switching function where the law allows it (an on-off
law that is ``locatable``, see ``control.base``, with exact sensing (``sensing.is_exact``: no
noise, no neutral error and no neutral estimation), no delay, no rate limit and no period);
every other law is sampled on the time grid, as the kernel samples it. The actuator state is
the fifth state of every per-case solver.
"""

from __future__ import annotations

import functools

import numba
import numpy as np
from numba.core import types
from numba.core.dispatcher import Dispatcher
from scipy.integrate import solve_ivp

from .._compiled import keyed_numba_cache
from ..control.base import on_off_demand, rate_limited
from ..control.measurements import HEAVE_VELOCITY, N_MEASUREMENTS
from ..control.sensing import N_ESTIMATOR, exact_measure, is_exact, measure
from ..exceptions import SimulationError
from .batch import RunPlan

ACTUATOR = 4
"""Index of the actuator state in a per-case solver's state vector."""
MAX_SWITCHES = 100_000
"""Most switching events in one run before the solver suspects a sliding mode and stops."""
SWITCH_OFFSET = 1e-300
"""The switching event fires when the switching function crosses -/+ max(hysteresis,
SWITCH_OFFSET) in the leaving direction rather than 0: a car at rest (s identically 0) must not
fire it forever."""


_VECTOR, _MATRIX = types.Array(types.float64, 1, "C"), types.Array(types.float64, 2, "C")
_DAMPER_LAW = types.FunctionType(types.float64(types.float64, types.float64, _VECTOR, _MATRIX))
"""A damper's compiled law f(v, a, q, table) as a function argument: numba passes each law
as a pointer of this type, so one compiled loop serves every damper and is cached once (a
dispatcher as the argument would be compiled, and cached anew, in every process)."""
_SWITCHING_RULE = types.FunctionType(types.float64(types.UniTuple(types.float64,
                                                                  N_MEASUREMENTS), _VECTOR))
"""An on-off law's compiled switching function s(m, p) as a function argument."""


def _law_over_samples(law, velocity, actuator, q, table):
    out = np.empty(velocity.shape[0])
    for i in range(velocity.shape[0]):
        out[i] = law(velocity[i], actuator[i], q, table)
    return out


@numba.njit(inline="always", cache=True)
def _exact_measurement(state, z, levels):
    """The measurement tuple of exact sensing at ``state`` [m, m/s, m, m/s] on the road height
    ``z`` [m], the accelerations left out (``switching_value``): inlined into the closed
    form's compiled event search (``piecewise._first_switch``), and called from Python by the
    event functions of the reference solver (a microsecond a call; cached, so that a process
    does not compile it again)."""
    return exact_measure(state[0], state[1], state[2], state[3], z, 0.0, 0.0, levels[0],
                         levels[1], state[1], 0.0, 0.0, 0.0, 0.0)


@functools.cache
def _compiled_law_loop():
    """``_law_over_samples`` compiled on first use (loaded from the package's numba cache
    after the first run), not when the package is imported."""
    with keyed_numba_cache():
        return numba.njit(types.float64[::1](_DAMPER_LAW, _VECTOR, _VECTOR, _VECTOR, _MATRIX),
                          cache=True)(_law_over_samples)


def _contiguous(values):
    """``values`` as a writable C-contiguous float array (a copy only where it is not one),
    the types the compiled loops take."""
    return np.require(values, dtype=float, requirements=["C", "W"])


def _compiled(function) -> bool:
    """Whether ``function`` is a numba-compiled function (a law of the contract), which the
    compiled loops take; any other callable is called sample by sample."""
    return isinstance(function, Dispatcher)


def law_over_samples(law, velocity, actuator, q, table):
    """``law(v, a, q, table)`` (a damper's force [N] or coefficient [N s/m] law) at every
    sample of ``velocity`` [m/s] and ``actuator`` [the damper's actuator unit], (n,) arrays:
    the values of its calls one by one, in one compiled loop instead of a Python call per
    sample."""
    if not _compiled(law):
        return np.array([law(v, a, q, table) for v, a in zip(velocity, actuator)])
    return _compiled_law_loop()(law, _contiguous(velocity), _contiguous(actuator),
                                _contiguous(q), _contiguous(table))


class CaseControl:
    """The controller of case ``case`` of ``plan`` (a scalar copy of each component)."""

    def __init__(self, plan: RunPlan, case: int):
        controller = plan.controller
        law = type(controller)
        damper = type(plan.damper)
        self.case = case
        self.p = plan.law_parameters[case]
        self.q = plan.damper_parameters[case]
        self.table = plan.tables[plan.table_of_case[case]]
        self.car = plan.car_values[case]
        self.levels = plan.levels[case]
        self.hysteresis, self.max_change = plan.control[case]
        self.sensing = plan.sensing
        self.on_off = plan.on_off
        self.rule = law.switching if self.on_off else law.demand
        self.target_of = damper.target_law
        self.time_constant = float(plan.time_constant[case])
        self.period_steps = plan.period_steps
        self.delay_steps = plan.delay_steps
        self.event_located = (self.on_off and law.locatable and controller.period is None
                              and plan.delay_steps == 0 and controller.rate_limit is None
                              and is_exact(plan.sensing))
        self.estimator = np.zeros(N_ESTIMATOR)
        self.held = 0.0
        self.started = False

    def target(self, demand):
        """The actuator target of ``demand``."""
        return self.target_of(demand, self.q)

    def _measure(self, k, state, z, accelerations, estimator):
        x, vx, y, vy = state[:4]
        return measure(estimator, self.sensing, x, vx, y, vy, z, accelerations[0],
                       accelerations[1], self.car[0], self.car[1], self.car[3], self.levels[0],
                       self.levels[1], self.case, k)

    def sample(self, k, state, z, accelerations, car_entries=None):
        """The controller's output at sample ``k`` of the grid (state, road height [m] and
        accelerations [m/s^2] at that time; for a corner of a car, ``car_entries`` the
        measurements from ``heave_velocity`` on: the body's rates and the wheelbase preview),
        updating its estimator and hold."""
        m = self._measure(k, state, z, accelerations, self.estimator)
        if car_entries is not None:
            m = m[:HEAVE_VELOCITY] + tuple(float(r) for r in car_entries)
        if self.on_off:
            raw = on_off_demand(self.rule(m, self.p), self.held, self.hysteresis)
        else:
            raw = self.rule(m, self.p)
        self.held = raw if not self.started else rate_limited(raw, self.held, self.max_change)
        self.started = True
        return float(self.held)

    def switching_value(self, state, z):
        """The law's switching function at ``state`` [m, m/s, m, m/s] on the road height ``z``
        [m] with exact sensing (event location, which only such a law has)."""
        return self.rule(_exact_measurement(state, z, self.levels), self.p)

    def switching_event(self, demand, road):
        """Terminal solve_ivp event where the on-off law leaves its current ``demand``; its
        ``switching`` (the law's switching function, its parameters, the damper's levels and
        the threshold it crosses) is what the closed form's compiled search reads
        (``piecewise``)."""
        direction = 1.0 if demand > 0.5 else -1.0
        offset = max(self.hysteresis, SWITCH_OFFSET)

        def switch(t, s, *args):
            return self.switching_value(s, float(road.displacement(t))) - direction * offset
        switch.terminal = True
        switch.direction = direction
        switch.switching = (self.rule, _contiguous(self.p), _contiguous(self.levels),
                            direction * offset)
        return switch


def stops(plan: RunPlan, road, control: CaseControl):
    """(road breakpoints, {sample time: step index}, {application time: sample time}, all stops)
    of one case on the time grid [s]."""
    time = plan.time
    end = float(time[-1])
    breakpoints = {float(b) for b in road.breakpoints() if 0.0 < b < end}
    samples, applications = {}, {}
    if not control.event_located:
        for k in range(control.period_steps, time.size - 1, control.period_steps):
            samples[float(time[k])] = k
            if k + control.delay_steps < time.size - 1:
                applications[float(time[k + control.delay_steps])] = float(time[k])
    return breakpoints, samples, applications, sorted(
        breakpoints | set(samples) | set(applications) | {end})


def integrate(plan: RunPlan, road, control: CaseControl, rhs, state, *, method, rtol, atol,
              jac=None, extra_events=(), on_extra_event=None, on_segment=None,
              solver=solve_ivp):
    """Integrate one case from stop to stop; returns the (t0, dense solution, demand) segments.

    rhs(t, s, demand) : the state derivative; state : the initial state, actuator at index 4
    solver : called as ``solve_ivp`` from stop to stop (``piecewise.SineSegments`` where a
        segment has a closed form)
    extra_events : further terminal events (solve_ivp convention); on_extra_event(sol, t) is
        called when one fires (it raises to end the run); on_segment(sol) after every solve
    """
    c2, m2 = plan.car_values[control.case, 4], plan.car_values[control.case, 1]
    breakpoints, samples, applications, all_stops = stops(plan, road, control)

    def accelerations(t, s, demand):
        derivative = rhs(t, s, demand)
        return derivative[1], derivative[3]

    state = np.array(state, dtype=float)
    z0 = float(road.displacement(0.0))
    state[ACTUATOR] = control.target(1.0)  # the first sample measures with the firm setting
    if control.event_located:
        demand = 1.0 if control.switching_value(state, z0) < 0.0 else 0.0
        control.held = demand
    else:
        demand = control.sample(0, state, z0, accelerations(0.0, state, 1.0))
    state[ACTUATOR] = control.target(demand)
    pending = {}
    segments = []
    t0 = 0.0
    for stop in all_stops:
        while t0 < stop:
            events = list(extra_events)
            if control.event_located:
                events.append(control.switching_event(demand, road))
            options = {} if jac is None else {"jac": jac}
            sol = solver(rhs, (t0, stop), state, method=method, rtol=rtol, atol=atol,
                         dense_output=True, events=events or None, args=(demand,), **options)
            if not sol.success:
                raise SimulationError(
                    f"{method} solver failed at t={sol.t[-1]:.6g} s: {sol.message}; check the "
                    "parameters or use method='fast'")
            segments.append((t0, sol.sol, demand))
            if on_segment is not None:
                on_segment(sol)
            state = sol.y[:, -1].copy()
            t0 = float(sol.t[-1])
            if sol.status == 1:
                if any(sol.t_events[j].size for j in range(len(extra_events))):
                    on_extra_event(sol, t0)
                demand = 1.0 - demand
                if control.time_constant == 0.0:
                    state[ACTUATOR] = control.target(demand)
            if len(segments) > MAX_SWITCHES:
                raise SimulationError(
                    f"the {type(plan.controller).__name__} law switched more than "
                    f"{MAX_SWITCHES} times by t={t0:.4g} s (a sliding mode?); give the "
                    "controller a period or use method='fast'")
        if stop in breakpoints:
            jump = road.displacement(stop) - road.displacement(np.nextafter(stop, -np.inf))
            state[3] += c2 * jump / m2
        if stop in samples:
            pending[stop] = control.sample(samples[stop], state, float(road.displacement(stop)),
                                           accelerations(stop, state, demand))
        if stop in applications:
            demand = pending.pop(applications[stop])
            if control.time_constant == 0.0:
                state[ACTUATOR] = control.target(demand)
    return segments


def evaluate_segments(segments, time, n_states):
    """States (n_states, n) and demand (n,) at ``time`` from (t0, dense, demand) segments; a
    sample on a segment boundary belongs to the later segment."""
    states = np.empty((n_states, time.size))
    demand = np.empty(time.size)
    starts = np.array([segment[0] for segment in segments])
    bounds = np.append(np.searchsorted(time, starts, side="left"), time.size)
    for (_, dense, d), first, end in zip(segments, bounds[:-1], bounds[1:]):
        if end > first:  # the samples from this segment's start to the next one's
            states[:, first:end] = dense(time[first:end])[:n_states]
            demand[first:end] = d
    return states, demand
