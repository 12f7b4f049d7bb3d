"""Reference solver: scipy ``solve_ivp`` (DOP853, tight tolerances) with event location.

A case linear between switches on a sine road (a damper with ``exact_levels``) is solved in
closed form instead (``piecewise``): the same stops and events, each segment exact.

On-off laws whose switching surface can be located switch exactly where their switching
function crosses zero (continuous-time control); every other law is sampled on the time grid
as the compiled engine samples it (``segments``). The actuator state is a fifth state (its
first-order lag, or a jump at each demand change); the damper force is the damper's
``reference_force_law`` (for a Hydraulic damper the exact parallel-valve solve, not the
engine's table); the road is evaluated from its exact functions and the integration restarts
at every road breakpoint (an ideal step gives the wheel the tyre-damping impulse c2 dz / m2).
It is slow and meant for validating the compiled engine, one case at a time.
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp

from .. import metrics
from ..signals import evaluate
from . import piecewise
from .batch import RunPlan
from .segments import (ACTUATOR, CaseControl, evaluate_segments, integrate,
                       law_over_samples)

SOLVER_NAME = "DOP853+events"
CLOSED_FORM_NAME = "closed form (linear between switches, sine road)+events"
MIXED_NAME = "closed form where it applies, else DOP853 (+events)"
RTOL = 1e-10
ATOL = 1e-12


def solver_name(plan: RunPlan) -> str:
    """How the reference solves ``plan``: CLOSED_FORM_NAME when every case has a closed form
    (``piecewise.segment_solver``), SOLVER_NAME (DOP853) when none has, else MIXED_NAME."""
    closed = [piecewise.segment_solver(plan, i) is not None for i in range(plan.n_cases)]
    if all(closed):
        return CLOSED_FORM_NAME
    return MIXED_NAME if any(closed) else SOLVER_NAME


def force_law(damper_class):
    """The reference force law of a damper class: f(v, a, q, table) -> force on the body [N]."""
    return damper_class.reference_force_law or damper_class.force_law


def simulate_case(plan: RunPlan, case: int):
    """Integrate one case: its signals sampled at ``plan.time`` (n_signals, n_samples) and a
    list of diagnostic messages (always empty here)."""
    _, damper, _, road = plan.case_components(case)
    control = CaseControl(plan, case)
    m1, m2, k1, k2, c2 = plan.car_values[case]
    force = force_law(type(damper))
    q, table, tau = control.q, control.table, control.time_constant

    def rhs(t, s, demand):
        x, vx, y, vy, actuator = s
        z = road.displacement(t)
        vz = road.velocity(t)
        suspension = k1 * (y - x) + force(vx - vy, actuator, q, table)
        lag = (control.target(demand) - actuator) / tau if tau > 0.0 else 0.0
        return [vx, suspension / m1, vy, (k2 * (z - y) + c2 * (vz - vy) - suspension) / m2, lag]

    state = np.concatenate([plan.initial_state[case], [0.0]])
    segments = integrate(plan, road, control, rhs, state, method="DOP853", rtol=RTOL, atol=ATOL,
                         solver=piecewise.segment_solver(plan, case) or solve_ivp)
    states, demand = evaluate_segments(segments, plan.time, 5)
    actuator = states[ACTUATOR]
    velocity = states[1] - states[3]
    damper_force = law_over_samples(force, velocity, actuator, q, table)
    coefficient = law_over_samples(type(damper).coefficient_law, velocity, actuator, q, table)
    exact = np.abs(velocity) > 0.0
    if type(damper).linear_in_velocity is False and not damper.active:
        coefficient[exact] = -damper_force[exact] / velocity[exact]
    opening = actuator if getattr(type(damper), "actuator_is_opening", False) else 0.0 * actuator
    return sample_signals(plan, case, road, states, damper_force, coefficient, demand,
                          opening), []


def sample_signals(plan: RunPlan, case, road, states, damper_force, coefficient, demand,
                   opening):
    """All signals (n_signals, n) of a per-case solver from its sampled states (x, x', y, y'
    first) and damper quantities, by the definitions of ``semiactive.signals``."""
    m1, m2, k1, k2, c2 = plan.car_values[case]
    time = plan.time
    x, vx, y, vy = states[:4]
    z = road.displacement(time)
    vz = road.velocity(time)
    suspension = k1 * (y - x) + damper_force
    ax = suspension / m1
    ay = (k2 * (z - y) + c2 * (vz - vy) - suspension) / m2
    quantities = dict(z=z, vz=vz, x=x, vx=vx, y=y, vy=vy, ax=ax, ay=ay, k1=k1, k2=k2, c2=c2,
                      fd=damper_force, c=coefficient, demand=demand, opening=opening,
                      jerk=metrics.jerk(ax, 1.0 / plan.dt))
    return evaluate(quantities)
