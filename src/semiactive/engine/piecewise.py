"""Closed-form segments of the reference solver: a car linear between switches on a sine road.

A damper with ``exact_levels`` (force -c v, c at one of its levels, no lag) makes the quarter
car linear and time-invariant between two changes of its demand:

    s' = A(c) s + B u(t),  s = [x, x', y, y'],  u = [z, z'].

On a ``Sine`` road z = a sin(w t + phi) each segment then has an exact solution,

    s(t) = p(t) + V exp(L (t - t0)) V^-1 (s(t0) - p(t0)),

p(t) = Re(P e^{i w t}) the steady response, P = (i w I - A)^-1 B a e^{i phi} [-i, w], and
A = V diag(L) V^-1. The reference solver (``reference``) runs its usual stops and event
location (``segments.integrate``) with these segments in place of DOP853's: each state exact
to rounding, each switching event located by Brent's method (as ``solve_ivp`` does) on the
closed form between checks of the event functions spaced ``CHECKS_PER_PERIOD`` times per
period of the fastest motion (the road's, or the car's fastest mode |L| / 2 pi), not only at
a solver's steps. A car whose modal matrix V is ill-conditioned (a repeated mode) keeps
DOP853.
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
from scipy.optimize import brentq

from ..roads import Sine

CHECKS_PER_PERIOD = 32
"""Checks of the event functions per period of the fastest motion of a segment [-]."""
CHECKS_AT_ONCE = 64
"""Check times whose states one call of the closed form evaluates [-]."""
MAX_CONDITION = 1e8
"""Largest condition number of the modal matrix V for which the closed form is used [-]."""
ROOT_TOLERANCE = 4 * np.finfo(float).eps
"""Absolute [s] and relative [-] tolerance of the event roots (as ``solve_ivp``'s)."""


def system_matrix(car_values, coefficient):
    """A (4, 4) of s' = A s + B u for the state [x, x', y, y'] [1/s, 1/s^2].

    car_values : (m1, m2, k1, k2, c2) [kg, kg, N/m, N/m, N s/m]; coefficient : damper c [N s/m]
    """
    m1, m2, k1, k2, c2 = car_values
    c = coefficient
    return np.array([[0.0, 1.0, 0.0, 0.0],
                     [-k1 / m1, -c / m1, k1 / m1, c / m1],
                     [0.0, 0.0, 0.0, 1.0],
                     [k1 / m2, c / m2, -(k1 + k2) / m2, -(c + c2) / m2]])


def input_matrix(car_values):
    """B (4, 2) of s' = A s + B u, u = [z, z'] [1/s^2, 1/s]."""
    m2, k2, c2 = car_values[1], car_values[3], car_values[4]
    return np.array([[0.0, 0.0], [0.0, 0.0], [0.0, 0.0], [k2 / m2, c2 / m2]])


class Mode:
    """The car at one damper coefficient on one sine road: the closed form of its segments.

    car_values : (m1, m2, k1, k2, c2) [kg, kg, N/m, N/m, N s/m]; coefficient [N s/m];
    road : Sine
    """

    def __init__(self, car_values, coefficient, road: Sine):
        a = system_matrix(car_values, coefficient)
        self.eigenvalues, self.vectors = np.linalg.eig(a)
        self.condition = float(np.linalg.cond(self.vectors))
        self.inverse = np.linalg.inv(self.vectors)
        self.omega = 2.0 * np.pi * road.frequency
        forcing = road.amplitude * np.exp(1j * road.phase) * np.array([-1j, self.omega])
        self.steady = np.linalg.solve(1j * self.omega * np.eye(4) - a,
                                      input_matrix(car_values) @ forcing)
        fastest = max(self.omega, float(np.max(np.abs(self.eigenvalues))))
        self.check_step = 2.0 * np.pi / (fastest * CHECKS_PER_PERIOD)

    def steady_state(self, time):
        """p(t) at ``time`` (one [s], or (n,)): (4,) or (4, n) [m, m/s]."""
        return np.real(np.multiply.outer(self.steady, np.exp(1j * self.omega * time)))

    def modal(self, t0, state):
        """Modal coordinates V^-1 (s(t0) - p(t0)) of the segment starting at ``t0`` [s] in
        ``state`` (4,) [m, m/s, m, m/s]."""
        return self.inverse @ (state - self.steady_state(t0))

    def states(self, t0, modal, time):
        """s(t) at ``time`` (one [s], or (n,)) of the segment from ``t0`` [s]: (4,) or (4, n)
        [m, m/s, m, m/s]."""
        decay = np.exp(np.multiply.outer(self.eigenvalues, np.subtract(time, t0)))
        free = self.vectors @ (modal * decay.T).T
        return np.real(free) + self.steady_state(time)


class SineSegments:
    """The segment solver of one case: called as ``solve_ivp`` is by ``segments.integrate``
    (the state's fifth entry, the actuator, is the damper coefficient and stays constant).

    modes : dict - damper coefficient -> Mode, one per level of the damper [N s/m]
    """

    def __init__(self, modes: dict):
        self.modes = modes

    def __call__(self, rhs, span, state, events=None, **_):
        """Solve from span[0] to span[1] [s] from ``state`` (5,), stopping at the first
        terminal event that fires (``solve_ivp``'s conventions: direction > 0 fires where an
        event function goes from negative to positive); the result has solve_ivp's fields."""
        t0, t1 = float(span[0]), float(span[1])
        state = np.asarray(state, float)
        actuator = state[4]
        mode = self.modes[float(actuator)]  # the actuator sits at one of the damper's levels
        modal = mode.modal(t0, state[:4])

        def dense(time):
            time = np.atleast_1d(np.asarray(time, float))
            return np.vstack([mode.states(t0, modal, time), np.full(time.size, actuator)])

        def at(time):
            return np.append(mode.states(t0, modal, time), actuator)

        events = list(events or [])
        end, fired = t1, [np.empty(0) for _ in events]
        if events:
            end, fired = _first_event(events, dense, at, t0, t1, mode.check_step, state)
        end_state = at(end)
        return SimpleNamespace(success=True, status=int(end < t1), t=np.array([t0, end]),
                               y=np.column_stack([state, end_state]), sol=dense,
                               t_events=fired, message="")


def _first_event(events, dense, at, t0, t1, step, state):
    """(time [s], per-event arrays of the time it fired) of the earliest terminal event in
    (t0, t1], checking the event functions every ``step`` [s] and locating a crossing by
    Brent's method on the closed form (``dense``: states (5, n) at n times, ``at``: the state
    (5,) at one); (t1, empty arrays) when none fires."""
    previous = np.array([event(t0, state) for event in events])
    a = t0
    while a < t1:  # CHECKS_AT_ONCE check times evaluated in one call of the closed form
        times = np.minimum(a + step * np.arange(1, CHECKS_AT_ONCE + 1), t1)
        times = times[: int(np.searchsorted(times, t1)) + 1]
        states = dense(times)
        values = np.array([_values_at(event, times, states) for event in events])
        before = np.column_stack([previous, values[:, :-1]])
        fires = np.array([_fires(event, b, v) for event, b, v in zip(events, before, values)])
        crossed = np.flatnonzero(fires.any(axis=0))
        if crossed.size:  # the first check interval where an event fires
            k = int(crossed[0])
            start = float(times[k - 1]) if k else a
            roots = [_root(event, at, start, float(times[k])) if fires[j, k] else None
                     for j, event in enumerate(events)]
            first = min(root for root in roots if root is not None)
            return first, [np.array([first]) if root == first else np.empty(0)
                           for root in roots]
        a, previous = float(times[-1]), values[:, -1]
    return t1, [np.empty(0) for _ in events]


def _values_at(event, times, states):
    """The event function at ``times`` (n,) [s] of the closed form's ``states`` (5, n): by its
    ``at_samples`` where it has one (``segments.CaseControl.switching_event``: one compiled
    call for all), else call by call."""
    at_samples = getattr(event, "at_samples", None)
    if at_samples is not None:
        return at_samples(times, states)
    return np.array([event(b, states[:, k]) for k, b in enumerate(times)])


def _fires(event, before, after):
    """Where the event function's change from ``before`` to ``after`` (arrays) crosses zero in
    the event's direction (solve_ivp's rule; a function that stays at 0 does not fire)."""
    direction = getattr(event, "direction", 0.0)
    up, down = (before <= 0.0) & (0.0 <= after), (before >= 0.0) & (0.0 >= after)
    crosses = up if direction > 0 else down if direction < 0 else up | down
    return crosses & (before != after)


def _root(event, at, a, b):
    """The time in [a, b] [s] where ``event`` crosses zero on the closed form ``at``."""
    return brentq(lambda t: event(t, at(t)), a, b, xtol=ROOT_TOLERANCE,
                  rtol=ROOT_TOLERANCE)


def segment_solver(plan, case: int):
    """The closed-form segment solver of ``case`` of ``plan``, or None where it does not apply
    (not a Sine road, a damper without ``exact_levels``, an active damper, a car with a
    repeated mode): the reference solver then uses DOP853."""
    _, damper, _, road = plan.case_components(case)
    if type(road) is not Sine or type(damper).active or not damper.exact_levels:
        return None
    car_values = plan.car_values[case]
    modes = {coefficient: Mode(car_values, coefficient, road)
             for coefficient in type(damper).level_coefficients(plan.damper_parameters[case])}
    if max(mode.condition for mode in modes.values()) > MAX_CONDITION:
        return None
    return SineSegments(modes)
