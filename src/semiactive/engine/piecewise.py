"""Closed-form segments of the reference solver: a car linear between switches on a sine road.

A damper with ``exact_levels`` (force -c v, c at one of its levels, no lag) makes the quarter
car linear and time-invariant between two changes of its demand:

    s' = A(c) s + B u(t),  s = [x, x', y, y'],  u = [z, z'].

On a ``Sine`` road z = a sin(w t + phi) each segment then has an exact solution,

    s(t) = p(t) + V exp(L (t - t0)) V^-1 (s(t0) - p(t0)),

p(t) = Re(P e^{i w t}) the steady response, P = (i w I - A)^-1 B a e^{i phi} [-i, w], and
A = V diag(L) V^-1. The reference solver (``reference``) runs its usual stops and event
location (``segments.integrate``) with these segments in place of DOP853's: each state exact
to rounding, each switching event found by checks of the law's switching function spaced
``CHECKS_PER_PERIOD`` times per period of the fastest motion (the road's, or the car's fastest
mode |L| / 2 pi), not only at a solver's steps, and located between the two checks that
bracket its crossing by Brent's method to ``ROOT_TOLERANCE`` (as ``solve_ivp`` locates it). The
closed form, the checks and the root are one compiled call per segment (``_first_switch``).
A car whose modal matrix V is ill-conditioned (a repeated mode), or a law whose switching
function is not a numba function, keeps DOP853.
"""

from __future__ import annotations

import functools
import math
from types import SimpleNamespace

import numba
import numpy as np
from numba.core import types

from .._compiled import keyed_numba_cache
from ..exceptions import SimulationError
from ..roads import Sine
from .segments import _SWITCHING_RULE, _compiled, _exact_measurement

CHECKS_PER_PERIOD = 32
"""Checks of the event functions per period of the fastest motion of a segment [-]."""
MAX_CONDITION = 1e8
"""Largest condition number of the modal matrix V for which the closed form is used [-]."""
ROOT_TOLERANCE = 4 * np.finfo(float).eps
"""Absolute [s] and relative [-] tolerance of the event roots (as ``solve_ivp``'s)."""
MAX_ROOT_ITERATIONS = 100
"""Most steps of Brent's method for one root (``scipy.optimize.brentq``'s default; a root
between two checks takes about ten) [-]."""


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


@numba.njit(cache=True)
def _real_part(amplitude, omega, time):
    """Re(amplitude e^{i w t}) of a complex ``amplitude`` at ``time`` [s]; omega [rad/s]."""
    return amplitude.real * math.cos(omega * time) - amplitude.imag * math.sin(omega * time)


@numba.njit(cache=True)
def _state_into(state, time, t0, modal, eigenvalues, vectors, steady, omega):
    """Write s(t) (4,) of the segment from ``t0`` at ``time`` [s] into ``state``:
    sum_j V[:, j] modal_j exp(L_j (t - t0)) + Re(P e^{i w t}) [m, m/s, m, m/s] (modal,
    eigenvalues, vectors, steady: the segment's and its Mode's complex arrays; omega [rad/s]).
    In real arithmetic and scalar loops: numba's complex exp, array expressions and slice
    stores cost seconds of compilation."""
    for r in range(4):
        state[r] = 0.0
    tau = time - t0
    for j in range(4):
        size = math.exp(eigenvalues[j].real * tau)
        angle = eigenvalues[j].imag * tau
        er, ei = size * math.cos(angle), size * math.sin(angle)
        m = modal[j]
        dr, di = m.real * er - m.imag * ei, m.real * ei + m.imag * er
        for r in range(4):
            v = vectors[r, j]
            state[r] += v.real * dr - v.imag * di
    for r in range(4):
        state[r] += _real_part(steady[r], omega, time)


@numba.njit(cache=True)
def _states_at(times, t0, modal, eigenvalues, vectors, steady, omega):
    """``_state_into`` at each of ``times`` (n,) [s]: (4, n) [m, m/s, m, m/s]."""
    out = np.empty((4, times.shape[0]))
    state = np.empty(4)
    for k in range(times.shape[0]):
        _state_into(state, times[k], t0, modal, eigenvalues, vectors, steady, omega)
        for r in range(4):
            out[r, k] = state[r]
    return out


@numba.njit(cache=True)
def _switching_of(rule, p, levels, threshold, state, time, road, omega):
    """The law's switching function less ``threshold`` in ``state`` (4,) [m, m/s, m, m/s] at
    ``time`` [s]: ``rule`` of its exact measurements (``segments._exact_measurement``) on the
    road height Re(road e^{i w t}) [m] (road: the sine's complex amplitude)."""
    return rule(_exact_measurement(state, _real_part(road, omega, time), levels), p) - threshold


@numba.njit(cache=True)
def _switching_at(rule, p, levels, threshold, state, time, t0, modal, eigenvalues, vectors,
                  steady, road, omega):
    """``_switching_of`` the closed form's state at ``time`` [s] (written into ``state``)."""
    _state_into(state, time, t0, modal, eigenvalues, vectors, steady, omega)
    return _switching_of(rule, p, levels, threshold, state, time, road, omega)


@numba.njit(cache=True)
def _crosses(before, after, rising):
    """Whether a change from ``before`` to ``after`` crosses zero upwards (``rising``) or
    downwards (solve_ivp's rule for an event's direction; a function that stays at 0 does
    not cross)."""
    if before == after:
        return False
    if rising:
        return before <= 0.0 <= after
    return before >= 0.0 >= after


@numba.njit(cache=True)
def _brent(rule, p, levels, threshold, state, a, b, fa, fb, args):
    """The time in [a, b] [s] where the switching function (``_switching_at``, f(a) = fa and
    f(b) = fb of opposite signs) crosses zero, to ``ROOT_TOLERANCE``: Brent's method (R. P.
    Brent, Algorithms for Minimization without Derivatives, 1973, ch. 4): inverse quadratic
    or secant steps while they shrink the bracket fast enough, else bisection; NaN when
    ``MAX_ROOT_ITERATIONS`` steps do not reach the tolerance."""
    if fa == 0.0:
        return a
    if fb == 0.0:
        return b
    c, fc = a, fa
    d = e = b - a
    for _ in range(MAX_ROOT_ITERATIONS):
        if (fb > 0.0) == (fc > 0.0):  # keep the root between b and c
            c, fc = a, fa
            d = e = b - a
        if abs(fc) < abs(fb):  # b the best estimate
            a, b, c = b, c, b
            fa, fb, fc = fb, fc, fb
        tolerance = 0.5 * (ROOT_TOLERANCE + ROOT_TOLERANCE * abs(b))
        half = 0.5 * (c - b)
        if abs(half) <= tolerance or fb == 0.0:
            return b
        if abs(e) >= tolerance and abs(fa) > abs(fb):
            s = fb / fa
            if a == c:  # secant
                num, den = 2.0 * half * s, 1.0 - s
            else:  # inverse quadratic interpolation through a, b and c
                q, r = fa / fc, fb / fc
                num = s * (2.0 * half * q * (q - r) - (b - a) * (r - 1.0))
                den = (q - 1.0) * (r - 1.0) * (s - 1.0)
            if num > 0.0:
                den = -den
            else:
                num = -num
            if 2.0 * num < min(3.0 * half * den - abs(tolerance * den), abs(e * den)):
                e, d = d, num / den
            else:
                d = e = half
        else:
            d = e = half
        a, fa = b, fb
        b += d if abs(d) > tolerance else (tolerance if half > 0.0 else -tolerance)
        fb = _switching_at(rule, p, levels, threshold, state, b, *args)
    return math.nan  # not converged: SineSegments raises


def _first_switch(rule, p, levels, threshold, rising, start, t0, t1, step, modal,
                  eigenvalues, vectors, steady, road, omega):
    """(time [s], fired) of the segment from ``t0`` in ``start`` (4,) [m, m/s, m, m/s]: the
    first crossing in (t0, t1] of the law's switching function less ``threshold``, upwards
    when ``rising``, checked every ``step`` [s] and located by ``_brent``; (t1, False) when
    it does not cross."""
    args = (t0, modal, eigenvalues, vectors, steady, road, omega)
    state = np.empty(4)
    a = t0
    fa = _switching_of(rule, p, levels, threshold, start, t0, road, omega)
    k = 0
    while a < t1:
        k += 1
        b = min(t0 + k * step, t1)
        fb = _switching_at(rule, p, levels, threshold, state, b, *args)
        if _crosses(fa, fb, rising):
            return _brent(rule, p, levels, threshold, state, a, b, fa, fb, args), True
        a, fa = b, fb
    return t1, False


_COMPLEX = types.Array(types.complex128, 1, "C")


@functools.cache
def _compiled_first_switch():
    """``_first_switch`` compiled on first use (loaded from the package's numba cache after the
    first run), the law's switching function a numba function argument (``segments``'
    ``_SWITCHING_RULE``): one compiled search serves every law."""
    vector = types.Array(types.float64, 1, "C")
    signature = types.Tuple((types.float64, types.boolean))(
        _SWITCHING_RULE, vector, vector, types.float64, types.boolean, vector, types.float64,
        types.float64, types.float64, _COMPLEX, _COMPLEX,
        types.Array(types.complex128, 2, "C"), _COMPLEX, types.complex128, types.float64)
    with keyed_numba_cache():
        return numba.njit(signature, cache=True)(_first_switch)


class Mode:
    """The car at one damper coefficient on one sine road: the closed form of its segments.

    car_values : (m1, m2, k1, k2, c2) [kg, kg, N/m, N/m, N s/m]; coefficient [N s/m];
    road : Sine
    """

    def __init__(self, car_values, coefficient, road: Sine):
        a = system_matrix(car_values, coefficient)
        eigenvalues, vectors = np.linalg.eig(a)
        self.eigenvalues = np.ascontiguousarray(eigenvalues, dtype=complex)
        self.vectors = np.ascontiguousarray(vectors, dtype=complex)
        self.condition = float(np.linalg.cond(self.vectors))
        self.inverse = np.linalg.inv(self.vectors)
        self.omega = 2.0 * np.pi * road.frequency
        forcing = road.amplitude * np.exp(1j * road.phase) * np.array([-1j, self.omega])
        self.road = complex(forcing[0])  # z(t) = Re(road e^{i w t})
        self.steady = np.linalg.solve(1j * self.omega * np.eye(4) - a,
                                      input_matrix(car_values) @ forcing)
        fastest = max(self.omega, float(np.max(np.abs(self.eigenvalues))))
        self.check_step = 2.0 * np.pi / (fastest * CHECKS_PER_PERIOD)

    def steady_state(self, time):
        """p(t) = Re(P e^{i w t}) at ``time`` (one [s], or (n,)): (4,) or (4, n) [m, m/s]
        (``_real_part``, as the closed form takes it)."""
        times = np.atleast_1d(np.asarray(time, dtype=float))
        out = np.array([[_real_part(amplitude, self.omega, t) for t in times]
                        for amplitude in self.steady])
        return out[:, 0] if np.ndim(time) == 0 else out

    def modal(self, t0, state):
        """Modal coordinates V^-1 (s(t0) - p(t0)) of the segment starting at ``t0`` [s] in
        ``state`` (4,) [m, m/s, m, m/s]."""
        return self.inverse @ (state - self.steady_state(t0))

    def states(self, t0, modal, time):
        """s(t) at ``time`` (one [s], or (n,)) of the segment from ``t0`` [s]: (4,) or (4, n)
        [m, m/s, m, m/s] (``_state_into``)."""
        times = np.atleast_1d(np.asarray(time, dtype=float))
        out = _states_at(np.ascontiguousarray(times), float(t0), modal, self.eigenvalues,
                         self.vectors, self.steady, self.omega)
        return out[:, 0] if np.ndim(time) == 0 else out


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
        event function goes from negative to positive); the result has solve_ivp's fields.
        Every event is a law's switching event (``segments.CaseControl.switching_event``),
        located by ``_first_switch``."""
        t0, t1 = float(span[0]), float(span[1])
        state = np.asarray(state, float)
        actuator = state[4]
        mode = self.modes[float(actuator)]  # the actuator sits at one of the damper's levels
        modal = np.ascontiguousarray(mode.modal(t0, state[:4]))

        def dense(time):
            time = np.atleast_1d(np.asarray(time, float))
            return np.vstack([mode.states(t0, modal, time), np.full(time.size, actuator)])

        times = [_compiled_first_switch()(*event.switching, event.direction > 0,
                                          np.ascontiguousarray(state[:4]), t0, t1,
                                          mode.check_step, modal, mode.eigenvalues,
                                          mode.vectors, mode.steady, mode.road, mode.omega)
                 for event in events or ()]
        if any(np.isnan(time) for time, _ in times):
            raise SimulationError(
                f"the switching event of the segment from t={t0:.6g} s was not located in "
                f"{MAX_ROOT_ITERATIONS} steps of Brent's method; use method='fast' or report "
                "the case")
        end = min([t1, *(time for time, fired in times if fired)])
        fired = [np.array([end]) if is_first and time == end else np.empty(0)
                 for time, is_first in times]
        end_state = np.append(mode.states(t0, modal, end), actuator)
        return SimpleNamespace(success=True, status=int(end < t1), t=np.array([t0, end]),
                               y=np.column_stack([state, end_state]), sol=dense,
                               t_events=fired, message="")


def segment_solver(plan, case: int):
    """The closed-form segment solver of ``case`` of ``plan``, or None where it does not apply
    (not a Sine road, a damper without ``exact_levels``, an active damper, an on-off law whose
    switching function is not a numba function, a car with a repeated mode): the reference
    solver then uses DOP853."""
    _, damper, controller, road = plan.case_components(case)
    if type(road) is not Sine or type(damper).active or not damper.exact_levels:
        return None
    if plan.on_off and not _compiled(type(controller).switching):
        return None
    car_values = plan.car_values[case]
    modes = {coefficient: Mode(car_values, coefficient, road)
             for coefficient in type(damper).level_coefficients(plan.damper_parameters[case])}
    if max(mode.condition for mode in modes.values()) > MAX_CONDITION:
        return None
    return SineSegments(modes)
