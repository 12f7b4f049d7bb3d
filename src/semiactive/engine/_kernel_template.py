"""Template of the compiled batch kernel; ``engine.build`` writes one module per (law, damper,
integrator, summary metrics, block size) from it, with the lines between the ``<name>``
markers replaced by code generated for that combination (the law's and the damper's compiled
functions, the parameter tuples, the streamed metrics from ``semiactive.signals.METRICS``,
the recorded signals from ``semiactive.signals.SIGNALS``). Do not import this module to run
it: the defaults below only make it valid Python.

Cases run in blocks of ``BLOCK`` lanes advanced in lockstep (structure of arrays): the time
loop is outside, and each phase of a step is one loop over the lanes with no branch that
differs between lanes, which the compiler turns into vector instructions. Blocks run in
parallel threads (``build.BatchKernel``); lanes that fill a block repeat one of its cases
and are not written, so every lane runs the same instructions and no result depends on the
block size or the number of threads. The cases of a block share one damper table where the
damper's laws read it (``Damper.reads_table``, ``fast.lane_cases``), so that no array view is
made inside the lane loops. Per step:

- at a control sample (every ``period_steps`` steps, the same step for every lane) the
  sensing fills each lane's measurement tuple, the law gives its demand (an on-off law through
  its switching function and the hysteresis), the rate limit applies, and the demand enters
  the delay line;
- when histories are kept, the signals of the sample are written;
- the damper's actuator moves towards the target of the delayed demand, the streamed metrics
  take the sample, and the mechanics advance by one step (after the last sample too: that
  state is never read, and a uniform step keeps the loop free of branches):
  EXACT: s1 = Phi[level] s0 + G[level] d with the exact maps of the damper's two levels
  (valid when its force is -a v with a piecewise constant on the step grid), selected per lane;
  RK4: classical Runge-Kutta on the mechanics, with a lagged actuator state taken from its
  exact exponential solution within the step, any damper force law, and the road from the
  cubic Hermite interpolant of its samples (the same road model the EXACT maps assume).
  With a force law that vectorises (``Damper.force_vectorises``) the whole step is one lane
  loop, its stage states in registers; otherwise the stages' lane loops keep their states in
  the workspace, in groups of lanes (two where it gathers cells), and between them the lanes'
  table cells are gathered (``Damper.cell_width``: the loops compute the cells' places and
  blend them in vector code; where ``build.GATHERS_CELLS``) or, for a force that reads no
  cells or a machine whose kernels do not gather them, the forces computed in a lane loop of
  their own. A
  damper's actuator terms (``Damper.terms_law``) are computed once per actuator state of a
  step, in vector code.

The summary leaves out the warm-up, the first ``warm_steps`` samples: at step ``warm_steps``
(the same for every lane, a branch outside the lane loops) every accumulator starts again
from 0, the start value of every reduction (a sum, or a running maximum of terms >= 0), and
the finish divides by the ``n_samples - warm_steps`` samples of the window; the weighting
filter, the jerk's previous sample, the controller and the actuator run through the warm-up,
and the out-of-range flags count the whole run.

A block whose lanes share one road reads that road's two samples once per step; a block on
several roads copies its lanes' samples, ``CHUNK`` steps at a time, into a small
(CHUNK + 1, BLOCK) buffer that stays in the L1 cache, the next copy's samples prefetched a
chunk ahead (``kernel.prefetch``). Nothing is allocated inside the time loop and no Python
object is touched.
"""

import math

import numba
import numpy as np

from semiactive.control.base import on_off_demand, rate_limited
from semiactive.control.sensing import N_ESTIMATOR, exact_measure, measure
from semiactive.engine.kernel import (EXACT, FLAG_OUT_OF_RANGE, accelerations, biquad,
                                     copy_across, gather_cells, hermite, prefetch,
                                     running_max, zeros_on_lines)
from semiactive.metrics import jerk_sample_kernel as jerk_sample

# <header>
from semiactive.control.seed import SignSwitching as _Law  # noqa: E402
from semiactive.dampers import TwoState as _Damper  # noqa: E402

law_switching = _Law.switching
law_demand = _Law.switching
LAW_ON_OFF = True
LAW_READS_ACCELERATION = False
damper_target = _Damper.target_law
damper_force = _Damper.force_law
damper_coefficient = _Damper.coefficient_law
damper_out_of_range = _Damper.out_of_range_law
DAMPER_HAS_RANGE = False
ACTUATOR_IS_OPENING = False
FORCE_VECTORISES = True
IMPORTABLE = True
SENSED = False
INTEGRATOR = EXACT
N_TERMS = 1
DAMPER_HAS_TERMS = False
CELL_WIDTH = 0
GROUPS = 1
WS_LANES = 24
BLOCK = 16
CHUNK = 32
CACHE_LINE = 8
N_ACCUMULATORS = 1
TRACK_JERK = False
WEIGHTED = False
N_P = 1
N_Q = 2
# </header>

R_X, R_VX, R_Y, R_VY = 0, 1, 2, 3  # rows of the block's workspace: the state
R_HELD, R_ACTUATOR, R_PREVIOUS, R_PREVIOUS_KEPT, R_OUT = 4, 5, 6, 7, 8
R_CAR = 9  # m1, m2, k1, k2, c2
R_INV_M1, R_INV_M2 = 14, 15
R_SOFT, R_FIRM, R_LEVEL_1, R_TAU, R_DECAY_HALF = 16, 17, 18, 19, 20
R_HYSTERESIS, R_MAX_CHANGE, R_STATIC = 21, 22, 23
R_WEIGHTING = 24  # the weighting filter's 8 states
R_Z, R_VZ, R_Z1, R_V1, R_DEMAND = 32, 33, 34, 35, 36  # the road over this step, the demand
R_WEIGHTED_INPUT = 37  # the sample's body acceleration, which the weighting filter takes
R_SOFT_MAP = 40  # the exact maps, 32 rows each
R_FIRM_MAP = 72
R_P = 104  # the law's parameters, then the damper's, then the metrics' accumulators
R_Q = R_P + N_P
R_ACC = R_Q + N_Q
R_K_STATE = R_ACC + N_ACCUMULATORS  # Runge-Kutta: the stage state (x, x', y, y'), the
R_K_ACTUATOR = R_K_STATE + 4  # actuator at the sample and at the end, the stage's damper
R_K_FORCE = R_K_ACTUATOR + 2  # force, the road at mid-step (z, z'), the stages' accelerations
R_K_ROAD = R_K_FORCE + 1
R_K_RATES = R_K_ROAD + 2
R_K_TERMS = R_K_RATES + 6  # the damper's actuator terms at the sample, mid-step and end
R_END_TERMS = R_K_TERMS + 2 * N_TERMS  # the end's, which the next step's sample reads
R_K_PLACE = R_K_TERMS + 3 * N_TERMS  # the stage's table cell: its place, then its numbers
R_K_CELL = R_K_PLACE + 1
ROWS = R_K_CELL + CELL_WIDTH
GROUP_LANES = BLOCK // GROUPS  # the lanes of each of the phased step's groups of lanes
# (``build.lane_groups``: two where it gathers cells, one otherwise)


@numba.njit(inline="always")
def _actuator_as_term(actuator, q, table):
    return (actuator,)


@numba.njit(inline="always")
def _force_of_actuator_term(velocity, terms, q, table):
    return damper_force(velocity, terms[0], q, table)


# the damper's actuator terms (``Damper.terms_law``), or the actuator state as the one term
if DAMPER_HAS_TERMS:
    damper_terms, damper_force_of_terms = _Damper.terms_law, _Damper.force_of_terms_law
else:
    damper_terms, damper_force_of_terms = _actuator_as_term, _force_of_actuator_term
# the force from a table cell (``Damper.cell_width``), or from the terms in lane loops of its
# own (``_stage_inputs``), where neither cell law is called
if CELL_WIDTH > 0:
    damper_cell_place, damper_force_of_cell = _Damper.cell_place_law, _Damper.force_of_cell_law
else:
    damper_cell_place = damper_force_of_cell = damper_force_of_terms


@numba.njit(inline="always")
def _parameters(WS, l):
    # <law_tuple>
    return (WS[R_P, l],)
    # </law_tuple>


@numba.njit(inline="always")
def _damper_vector(WS, l):
    # <damper_tuple>
    return (WS[R_Q, l], WS[R_Q + 1, l])
    # </damper_tuple>


@numba.njit(inline="always")
def _cell_at(WS, l):
    """The table cell of lane ``l``'s stage, gathered into rows R_K_CELL on."""
    # <cell_tuple>
    return (WS[R_K_CELL + 0, l],)
    # </cell_tuple>


@numba.njit(inline="always")
def _terms_at(WS, row, l):
    """The damper's actuator terms of lane ``l`` kept from workspace row ``row`` on."""
    # <terms_tuple>
    return (WS[row + 0, l],)
    # </terms_tuple>


@numba.njit
def _control(m, p, held, hysteresis, max_change, unlimited):
    """The demand held after this control sample, from the measurement tuple ``m``; no rate
    limit where ``unlimited`` (the first sample, or a block with no limit)."""
    if LAW_ON_OFF:
        raw = on_off_demand(law_switching(m, p), held, hysteresis)
    else:
        raw = law_demand(m, p)
    return raw if unlimited else rate_limited(raw, held, max_change)


@numba.njit(inline="always")
def _exact_control(WS, l, table, unlimited):
    """The demand lane ``l`` holds after a control sample with exact sensing: the law's demand
    from the model's values (the accelerations as they are before this sample's demand acts),
    after the hysteresis and the rate limit."""
    x, vx, y, vy, z = WS[R_X, l], WS[R_VX, l], WS[R_Y, l], WS[R_VY, l], WS[R_Z, l]
    ax = ay = 0.0
    if LAW_READS_ACCELERATION:
        fd = damper_force(vx - vy, WS[R_ACTUATOR, l], _damper_vector(WS, l), table)
        ax, ay = accelerations(x, vx, y, vy, z, WS[R_VZ, l], fd, WS[R_INV_M1, l],
                               WS[R_INV_M2, l], WS[R_CAR + 2, l], WS[R_CAR + 3, l],
                               WS[R_CAR + 4, l])
    m = exact_measure(x, vx, y, vy, z, ax, ay, WS[R_SOFT, l], WS[R_FIRM, l], vx, 0.0, 0.0, 0.0,
                      0.0)
    return _control(m, _parameters(WS, l), WS[R_HELD, l], WS[R_HYSTERESIS, l],
                    WS[R_MAX_CHANGE, l], unlimited)


@numba.njit
def _sensed_control(WS, l, table, sensing, estimator, case, k, unlimited):
    """As ``_exact_control`` through the sensing model ``sensing`` (noise, estimation), which
    advances the lane's ``estimator``."""
    x, vx, y, vy, z = WS[R_X, l], WS[R_VX, l], WS[R_Y, l], WS[R_VY, l], WS[R_Z, l]
    m1, m2, k2 = WS[R_CAR, l], WS[R_CAR + 1, l], WS[R_CAR + 3, l]
    fd = damper_force(vx - vy, WS[R_ACTUATOR, l], _damper_vector(WS, l), table)
    ax, ay = accelerations(x, vx, y, vy, z, WS[R_VZ, l], fd, WS[R_INV_M1, l], WS[R_INV_M2, l],
                           WS[R_CAR + 2, l], k2, WS[R_CAR + 4, l])
    m = measure(estimator, sensing, x, vx, y, vy, z, ax, ay, m1, m2, k2, WS[R_SOFT, l],
                WS[R_FIRM, l], case, k)
    return _control(m, _parameters(WS, l), WS[R_HELD, l], WS[R_HYSTERESIS, l],
                    WS[R_MAX_CHANGE, l], unlimited)


@numba.njit(inline="always")
def _actuator_now(WS, l, target, first):
    """The actuator state of lane ``l`` at this sample for its ``target``: the target itself
    where the actuator has no lag or at the first sample, else the lagged state the last step
    left. The EXACT integrator runs only dampers without lag (its maps need the damper at one
    of its two levels), so there it is the target, with no per-lane test."""
    if INTEGRATOR == EXACT:
        return target
    return target if (WS[R_TAU, l] == 0.0 or first) else WS[R_ACTUATOR, l]


@numba.njit(inline="always")
def _demand(WS, l, delayed):
    """The demand [-] acting on lane ``l`` now: the delay line's (``delayed``) or the held."""
    return WS[R_DEMAND, l] if delayed else WS[R_HELD, l]


@numba.njit
def _record(WS, l, table, histories, keep, i, k, first, delayed, dt):
    """Write the kept signals of lane ``l`` (case ``i``) at step ``k`` into ``histories``."""
    x, vx, y, vy, z, vz = WS[R_X, l], WS[R_VX, l], WS[R_Y, l], WS[R_VY, l], WS[R_Z, l], WS[R_VZ, l]
    k1, k2, c2 = WS[R_CAR + 2, l], WS[R_CAR + 3, l], WS[R_CAR + 4, l]
    q = _damper_vector(WS, l)
    demand = _demand(WS, l, delayed)
    target = damper_target(demand, q)
    actuator = _actuator_now(WS, l, target, first)
    fd = damper_force(vx - vy, actuator, q, table)
    ax, ay = accelerations(x, vx, y, vy, z, vz, fd, WS[R_INV_M1, l], WS[R_INV_M2, l], k1, k2, c2)
    jerk = 0.0 if first else jerk_sample(ax, WS[R_PREVIOUS_KEPT, l], 1.0 / dt)
    WS[R_PREVIOUS_KEPT, l] = ax
    opening = actuator if ACTUATOR_IS_OPENING else 0.0
    c = damper_coefficient(vx - vy, actuator, q, table)
    for j in range(keep.shape[0]):
        # <signals>
        histories[j, i, k] = z
        # </signals>


@numba.njit(inline="always")
def _map_row(WS, row, l, x, vx, y, vy, z, vz, z1, v1):
    """One row of an exact map (its 8 coefficients from workspace row ``row``) applied to the
    state and the road at both ends of the step; the road's terms first and the state's in two
    pairs, so that the chain from one step's state to the next is three operations long."""
    road = (WS[row + 4, l] * z + WS[row + 5, l] * vz + WS[row + 6, l] * z1
            + WS[row + 7, l] * v1)
    return (road + WS[row, l] * x + WS[row + 1, l] * vx) + (WS[row + 2, l] * y
                                                            + WS[row + 3, l] * vy)


@numba.njit(inline="always")
def _exact_row(WS, r, l, firm, x, vx, y, vy, z, vz, z1, v1):
    """Row r of the exact map of the lane's level: both levels' rows computed, one selected
    (a select of two loads would become one load from a selected address, which does not
    vectorise)."""
    soft = _map_row(WS, R_SOFT_MAP + 8 * r, l, x, vx, y, vy, z, vz, z1, v1)
    firm_value = _map_row(WS, R_FIRM_MAP + 8 * r, l, x, vx, y, vy, z, vz, z1, v1)
    return firm_value if firm else soft


@numba.njit(inline="always")
def _actuate(WS, l, table, first, unlimited, law_in_loop, delayed):
    """(target, actuator) of lane ``l`` at this sample, the held demand written: the law,
    computed in every lane and kept where this step is a control sample (``law_in_loop``), the
    demand acting now (the delayed one with a delay line), the damper's target of it and its
    actuator state."""
    q = _damper_vector(WS, l)
    fresh = _exact_control(WS, l, table, unlimited)
    held = fresh if law_in_loop else WS[R_HELD, l]
    # ``held`` as a value, not ``_demand``'s second load: a select of two loads becomes one
    # load from a selected address, which keeps this lane loop scalar (2.5x slower)
    target = damper_target(WS[R_DEMAND, l] if delayed else held, q)
    actuator = _actuator_now(WS, l, target, first)
    WS[R_HELD, l] = held
    return target, actuator


@numba.njit(inline="always")
def _sample(WS, l, table, fd, actuator, first, delayed, dt):
    """The accelerations (ax, ay) [m/s^2] of lane ``l`` at this sample under the damper force
    ``fd`` [N] of its ``actuator`` state; the out-of-range count, the jerk and the streamed
    metrics take the sample, and the body acceleration is kept for the comfort weighting
    (``_weigh``)."""
    x, vx, y, vy, z, vz = WS[R_X, l], WS[R_VX, l], WS[R_Y, l], WS[R_VY, l], WS[R_Z, l], WS[R_VZ, l]
    k1, k2, c2, inv_m1, inv_m2 = WS[R_CAR + 2, l], WS[R_CAR + 3, l], WS[R_CAR + 4, l], WS[R_INV_M1, l], WS[R_INV_M2, l]
    q = _damper_vector(WS, l)
    demand = _demand(WS, l, delayed)
    v = vx - vy
    if DAMPER_HAS_RANGE:
        WS[R_OUT, l] += 1.0 if damper_out_of_range(v, q) else 0.0
    ax, ay = accelerations(x, vx, y, vy, z, vz, fd, inv_m1, inv_m2, k1, k2, c2)
    if TRACK_JERK:
        jerk = 0.0 if first else jerk_sample(ax, WS[R_PREVIOUS, l], 1.0 / dt)
        WS[R_PREVIOUS, l] = ax
    if WEIGHTED:
        WS[R_WEIGHTED_INPUT, l] = ax
    static_load_l = WS[R_STATIC, l]
    # <accumulate>
    WS[R_ACC, l] += ax * ax
    # </accumulate>
    return ax, ay


@numba.njit(inline="always")
def _weigh(WS, l, f0, f1, f2, f3):
    """The ISO 2631-1 weighting filter (its four sections ``f0`` to ``f3``: b0, b1, b2, a1, a2)
    on lane ``l``'s body acceleration of this sample (row R_WEIGHTED_INPUT, which ``_sample``
    wrote) and the weighted metrics, in a lane loop of their own after the step's: there the
    filter's twenty coefficients stay in registers, which in the step's lane loop were reloaded
    from the stack for every eight lanes (the seed's kernel 1.03-1.08x faster with the default
    summary over five processes, the same bits; the series, the table and the weighting alone
    within 0.93-1.06x)."""
    weighted, WS[R_WEIGHTING + 0, l], WS[R_WEIGHTING + 1, l] = biquad(f0, WS[R_WEIGHTED_INPUT, l], WS[R_WEIGHTING + 0, l], WS[R_WEIGHTING + 1, l])
    weighted, WS[R_WEIGHTING + 2, l], WS[R_WEIGHTING + 3, l] = biquad(f1, weighted, WS[R_WEIGHTING + 2, l], WS[R_WEIGHTING + 3, l])
    weighted, WS[R_WEIGHTING + 4, l], WS[R_WEIGHTING + 5, l] = biquad(f2, weighted, WS[R_WEIGHTING + 4, l], WS[R_WEIGHTING + 5, l])
    weighted, WS[R_WEIGHTING + 6, l], WS[R_WEIGHTING + 7, l] = biquad(f3, weighted, WS[R_WEIGHTING + 6, l], WS[R_WEIGHTING + 7, l])
    # <accumulate_weighted>
    WS[R_ACC, l] += weighted * weighted
    # </accumulate_weighted>


@numba.njit(inline="always")
def _lagged(target, actuator, decay_half):
    """(mid-step, end) actuator states [its unit] from the ``actuator`` state at the sample
    towards ``target``, on the exact exponential solution of the lag (``decay_half`` =
    exp(-dt / (2 tau)), 0 without lag)."""
    return (target + (actuator - target) * decay_half,
            target + (actuator - target) * decay_half * decay_half)


@numba.njit(inline="always")
def _advanced(x, vx, y, vy, step, vx_s, vy_s, ax, ay):
    """A Runge-Kutta stage state: the step's start state (x, vx, y, vy) advanced by ``step``
    [s] at a stage's velocities ``vx_s``, ``vy_s`` [m/s] and accelerations ``ax``, ``ay``
    [m/s^2]."""
    return x + step * vx_s, vx + step * ax, y + step * vy_s, vy + step * ay


@numba.njit(inline="always")
def _rk4_state(x, vx, y, vy, a1, a2, a3, a4, b1, b2, b3, b4, dt):
    """The state after the step of ``dt`` [s] from (x, vx, y, vy), from the four stages'
    body (a) and wheel (b) accelerations [m/s^2]."""
    sixth = dt * (1.0 / 6.0)  # a product, not a division per lane: the divider is shared
    return (x + dt * (vx + sixth * (a1 + a2 + a3)),
            vx + sixth * (a1 + 2 * a2 + 2 * a3 + a4),
            y + dt * (vy + sixth * (b1 + b2 + b3)),
            vy + sixth * (b1 + 2 * b2 + 2 * b3 + b4))


@numba.njit(inline="always")
def _rates(WS, l, x, vx, y, vy, zs, vzs, fd):
    """(body, wheel) accelerations [m/s^2] of lane ``l`` at the stage state (x, vx, y, vy)
    under the road ``zs`` [m], ``vzs`` [m/s] and the damper force ``fd`` [N]."""
    return accelerations(x, vx, y, vy, zs, vzs, fd, WS[R_INV_M1, l], WS[R_INV_M2, l],
                         WS[R_CAR + 2, l], WS[R_CAR + 3, l], WS[R_CAR + 4, l])


@numba.njit(inline="always")
def _stage_place(WS, l, table, terms_row):
    """Lane ``l``'s table cell place at its stage state with the actuator terms of rows
    ``terms_row`` on, into row R_K_PLACE (a force from a cell; nothing otherwise)."""
    if CELL_WIDTH > 0:
        WS[R_K_PLACE, l] = damper_cell_place(WS[R_K_STATE + 1, l] - WS[R_K_STATE + 3, l],
                                             _terms_at(WS, terms_row, l),
                                             _damper_vector(WS, l), table)


@numba.njit(inline="always")
def _stage_inputs(WS, table, first_lane, lanes, terms_row):
    """Between two lane loops of the phased step, for the ``lanes`` lanes from ``first_lane``
    on: their table cells gathered from their places (``gather_cells``), or, for a force law
    that does not vectorise and reads no cells, their damper forces at their stage states
    into row R_K_FORCE, in a lane loop of its own (its lanes' work independent, so that it
    overlaps)."""
    if CELL_WIDTH > 0:
        gather_cells(WS, R_K_PLACE, R_K_CELL, table, first_lane, lanes, CELL_WIDTH)
    else:
        for l in range(first_lane, first_lane + lanes):
            WS[R_K_FORCE, l] = damper_force_of_terms(
                WS[R_K_STATE + 1, l] - WS[R_K_STATE + 3, l], _terms_at(WS, terms_row, l),
                _damper_vector(WS, l), table)


@numba.njit(inline="always")
def _stage_force(WS, l, table, terms_row):
    """The damper force [N] of lane ``l`` at its stage state (its cell's, with the terms of
    rows ``terms_row`` on, or row R_K_FORCE's)."""
    if CELL_WIDTH > 0:
        return damper_force_of_cell(WS[R_K_STATE + 1, l] - WS[R_K_STATE + 3, l], _cell_at(WS, l),
                                    _terms_at(WS, terms_row, l), _damper_vector(WS, l), table)
    return WS[R_K_FORCE, l]


@numba.njit(inline="always")
def _stage_rates(WS, l, table, terms_row, zs, vzs):
    """(body, wheel) accelerations [m/s^2] of lane ``l`` at its stage state in the workspace,
    under the road ``zs`` [m], ``vzs`` [m/s] and the stage's damper force (``_stage_force``
    with the terms of rows ``terms_row`` on)."""
    return _rates(WS, l, WS[R_K_STATE, l], WS[R_K_STATE + 1, l], WS[R_K_STATE + 2, l],
                  WS[R_K_STATE + 3, l], zs, vzs, _stage_force(WS, l, table, terms_row))


@numba.njit(inline="always")
def _next_stage(WS, l, step, ax, ay):
    """The next Runge-Kutta stage state of lane ``l``: the step's start state advanced by
    ``step`` [s] at the current stage's velocities and accelerations ``ax``, ``ay``."""
    (WS[R_K_STATE, l], WS[R_K_STATE + 1, l], WS[R_K_STATE + 2, l],
     WS[R_K_STATE + 3, l]) = _advanced(WS[R_X, l], WS[R_VX, l], WS[R_Y, l], WS[R_VY, l], step,
                                       WS[R_K_STATE + 1, l], WS[R_K_STATE + 3, l], ax, ay)


@numba.njit(inline="always")
def _keep_terms(WS, row, l, terms):
    """Keep the actuator ``terms`` of lane ``l`` in workspace rows ``row`` on."""
    for j in range(N_TERMS):
        WS[row + j, l] = terms[j]


@numba.njit(inline="always")
def _rk4_lane(WS, l, table, first, unlimited, law_in_loop, delayed, kept_terms, dt):
    """One Runge-Kutta step of lane ``l`` in registers, for a force law that vectorises: the
    law and the actuator at the sample, the damper's actuator terms (``damper_terms``) at the
    sample, mid-step and the end, the four stages, the streamed metrics and the new state.
    A damper with terms of its own (``DAMPER_HAS_TERMS``) takes the sample's from the workspace
    where every lane's actuator lags and this is not the first step (``kept_terms``): the last
    step's end terms, which are the sample's (its state at the sample is the state the last
    step ended with, the same bits); the first stage's force then does not wait for the law,
    which the stages after it do (the seed's hydraulic damper: 1.17x faster with the RMS only,
    1.26x with the default summary). Elsewhere (an ideal valve, the first step) it computes
    them from the sample's actuator state. The test is the same for every lane, and each branch
    holds the whole terms code, so the compiler makes two lane loops and neither waits for the
    other's inputs (with only the sample's terms in the branch it became a select, and the
    lagged kernel waited for the law again: about 0.9x). An ideal valve's terms were once
    computed in a lane loop of their own before this one, which evaluated the law a second
    time: 2.2x slower than now, the same bits. Without terms of its own (the actuator state is
    the one term) the terms are the states themselves, and a second lane loop for the sample's
    would cost more compilation than the lag's saved wait (1.07x on a lagged two-state damper,
    about 2 s more per kernel)."""
    target, actuator = _actuate(WS, l, table, first, unlimited, law_in_loop, delayed)
    middle, end = _lagged(target, actuator, WS[R_DECAY_HALF, l])
    q = _damper_vector(WS, l)
    if DAMPER_HAS_TERMS and kept_terms:  # both branches whole, not a select (see above)
        terms = _terms_at(WS, R_END_TERMS, l)
        terms_middle, terms_end = damper_terms(middle, q, table), damper_terms(end, q, table)
    else:
        terms = damper_terms(actuator, q, table)
        terms_middle, terms_end = damper_terms(middle, q, table), damper_terms(end, q, table)
    if DAMPER_HAS_TERMS:
        _keep_terms(WS, R_END_TERMS, l, terms_end)
    x, vx, y, vy = WS[R_X, l], WS[R_VX, l], WS[R_Y, l], WS[R_VY, l]
    z1, v1 = WS[R_Z1, l], WS[R_V1, l]
    a1, b1 = _sample(WS, l, table, damper_force_of_terms(vx - vy, terms, q, table), actuator,
                     first, delayed, dt)
    zm, vzm = hermite(WS[R_Z, l], WS[R_VZ, l], z1, v1, 0.5, dt)
    x2, vx2, y2, vy2 = _advanced(x, vx, y, vy, 0.5 * dt, vx, vy, a1, b1)
    a2, b2 = _rates(WS, l, x2, vx2, y2, vy2, zm, vzm,
                    damper_force_of_terms(vx2 - vy2, terms_middle, q, table))
    x3, vx3, y3, vy3 = _advanced(x, vx, y, vy, 0.5 * dt, vx2, vy2, a2, b2)
    a3, b3 = _rates(WS, l, x3, vx3, y3, vy3, zm, vzm,
                    damper_force_of_terms(vx3 - vy3, terms_middle, q, table))
    x4, vx4, y4, vy4 = _advanced(x, vx, y, vy, dt, vx3, vy3, a3, b3)
    a4, b4 = _rates(WS, l, x4, vx4, y4, vy4, z1, v1,
                    damper_force_of_terms(vx4 - vy4, terms_end, q, table))
    WS[R_X, l], WS[R_VX, l], WS[R_Y, l], WS[R_VY, l] = _rk4_state(
        x, vx, y, vy, a1, a2, a3, a4, b1, b2, b3, b4, dt)
    WS[R_ACTUATOR, l] = end


@numba.njit(inline="always")
def _phase_sample(WS, first_lane, lanes, table, first, unlimited, law_in_loop, delayed,
                  kept_terms):
    """The phased step's first lane loop, over ``lanes`` lanes from ``first_lane`` on: the law
    and the actuator at the sample, at mid-step and at the end, and their terms, in vector
    code (the sample's the last step's end terms where ``kept_terms``, as in ``_rk4_lane``:
    one opening's square root fewer per lane, the table's kernel 1.01-1.12x with the RMS
    only over four processes, the same bits); the first stage's state (the step's start), its
    cell place and its inputs (``_stage_inputs``)."""
    for l in range(first_lane, first_lane + lanes):
        target, actuator = _actuate(WS, l, table, first, unlimited, law_in_loop, delayed)
        middle, end = _lagged(target, actuator, WS[R_DECAY_HALF, l])
        WS[R_K_ACTUATOR, l], WS[R_K_ACTUATOR + 1, l] = actuator, end
        q = _damper_vector(WS, l)
        if DAMPER_HAS_TERMS and kept_terms:  # row by row: as ``_keep_terms`` of ``_terms_at``
            for j in range(N_TERMS):  # the table's kernel ran at 0.29x (fifteenth session)
                WS[R_K_TERMS + j, l] = WS[R_END_TERMS + j, l]
        else:
            _keep_terms(WS, R_K_TERMS, l, damper_terms(actuator, q, table))
        _keep_terms(WS, R_K_TERMS + N_TERMS, l, damper_terms(middle, q, table))
        _keep_terms(WS, R_END_TERMS, l, damper_terms(end, q, table))
        for j in range(4):
            WS[R_K_STATE + j, l] = WS[R_X + j, l]
        _stage_place(WS, l, table, R_K_TERMS)
    _stage_inputs(WS, table, first_lane, lanes, R_K_TERMS)


@numba.njit(inline="always")
def _phase_first_stage(WS, first_lane, lanes, table, first, delayed, dt):
    """The first stage's accelerations (the sample's: the metrics take them), the road at
    mid-step, and the second stage's state, cell place and inputs."""
    for l in range(first_lane, first_lane + lanes):
        a1, b1 = _sample(WS, l, table, _stage_force(WS, l, table, R_K_TERMS),
                         WS[R_K_ACTUATOR, l], first, delayed, dt)
        WS[R_K_ROAD, l], WS[R_K_ROAD + 1, l] = hermite(WS[R_Z, l], WS[R_VZ, l], WS[R_Z1, l],
                                                       WS[R_V1, l], 0.5, dt)
        WS[R_K_RATES, l], WS[R_K_RATES + 1, l] = a1, b1
        _next_stage(WS, l, 0.5 * dt, a1, b1)
        _stage_place(WS, l, table, R_K_TERMS + N_TERMS)
    _stage_inputs(WS, table, first_lane, lanes, R_K_TERMS + N_TERMS)


@numba.njit(inline="always")
def _phase_inner_stage(WS, first_lane, lanes, table, rates_row, step, next_terms_row):
    """The second or third stage's accelerations (at mid-step, into rows ``rates_row`` and
    on) and the next stage's state (the start advanced by ``step`` [s]), its cell place and
    its inputs (with the terms of rows ``next_terms_row`` on)."""
    for l in range(first_lane, first_lane + lanes):
        a, b = _stage_rates(WS, l, table, R_K_TERMS + N_TERMS, WS[R_K_ROAD, l],
                            WS[R_K_ROAD + 1, l])
        WS[rates_row, l], WS[rates_row + 1, l] = a, b
        _next_stage(WS, l, step, a, b)
        _stage_place(WS, l, table, next_terms_row)
    _stage_inputs(WS, table, first_lane, lanes, next_terms_row)


@numba.njit(inline="always")
def _phase_last_stage(WS, first_lane, lanes, table, dt):
    """The last stage's accelerations and the step's new state and actuator state."""
    for l in range(first_lane, first_lane + lanes):
        a4, b4 = _stage_rates(WS, l, table, R_END_TERMS, WS[R_Z1, l], WS[R_V1, l])
        a1, b1 = WS[R_K_RATES, l], WS[R_K_RATES + 1, l]
        a2, b2 = WS[R_K_RATES + 2, l], WS[R_K_RATES + 3, l]
        a3, b3 = WS[R_K_RATES + 4, l], WS[R_K_RATES + 5, l]
        WS[R_X, l], WS[R_VX, l], WS[R_Y, l], WS[R_VY, l] = _rk4_state(
            WS[R_X, l], WS[R_VX, l], WS[R_Y, l], WS[R_VY, l], a1, a2, a3, a4, b1, b2, b3, b4,
            dt)
        WS[R_ACTUATOR, l] = WS[R_K_ACTUATOR + 1, l]


@numba.njit(cache=True, nogil=True, fastmath={"contract"}, error_model="numpy")
def run_block(b, car, law_parameters, control, timing, sensing, damper_parameters, tables,
              table_of_case, levels, time_constant, maps, road_z, road_v, road_of_case,
              initial_state, keep, histories, summary, flags, sos, static_load, dt, warm_steps,
              lane_case, lane_writes):
    """Advance the cases of block ``b`` (the lanes ``b * BLOCK`` to ``(b + 1) * BLOCK - 1``
    of ``lane_case``) over ``road_z.shape[1] - 1`` steps of ``dt`` [s]. ``build.BatchKernel``
    runs every block of a batch, on several threads: this function releases the GIL.

    car : (n, 5) m1 [kg], m2 [kg], k1 [N/m], k2 [N/m], c2 [N s/m]
    law_parameters : (n, n_p) the law's parameter vector per case
    control : (n, 2) hysteresis [switching unit] and largest demand change per sample [-]
    timing : (2,) int - control period and delay, in steps
    sensing : (n_sensing,) the ``Sensing.vector`` of the controller
    damper_parameters : (n, n_q) the damper's vector per case; tables : (n_tables, r, c) its
        tables, table_of_case : (n,) int
    levels : (n, 2) the damper's realised value at demand 0 and 1 (law units)
    time_constant : (n,) lag of the actuator state behind its target [s] (0 = instant)
    maps : (n, 2, 32) exact maps Phi | G, row-major, for the actuator at target(0) and
        target(1) (EXACT only)
    road_z, road_v : (n_roads, n_steps + 1) road samples [m], [m/s]; road_of_case : (n,) int
    initial_state : (n, 4) [m, m/s, m, m/s]
    keep : (n_keep,) signal indices to record into histories (n_keep, n, n_steps + 1)
    summary : (n, n_metrics) output: the kernel's streamed metrics, in its order, over the
        samples k >= warm_steps
    flags : (n, N_FLAGS) output: counts of samples in trouble (over the whole run)
    sos : (4, 6) comfort weighting filter at 1/dt; static_load : (n,) (m1 + m2) g [N]
    warm_steps : int - the first samples, left out of the summary (the warm-up / dt) [-]
    lane_case : (n_blocks * BLOCK,) int - the case of each lane, blocks one after the other,
        every block's cases sharing one table; lane_writes : (n_blocks * BLOCK,) bool - the
        lane that writes its case's outputs (the others repeat a case to fill a block)
    """
    n_samples = road_z.shape[1]
    n_summary = n_samples - warm_steps  # the samples the summary covers
    n_keep = keep.shape[0]
    period_steps = timing[0]
    delay_steps = timing[1]
    case = lane_case[b * BLOCK:(b + 1) * BLOCK]
    writes = lane_writes[b * BLOCK:(b + 1) * BLOCK]
    table = tables[table_of_case[case[0]]]  # the block's table, where its laws read one
    n_p = law_parameters.shape[1]
    n_q = damper_parameters.shape[1]
    WS = zeros_on_lines((ROWS, WS_LANES))  # every per-lane value in one array (rows named above,
    # the lanes past BLOCK padding: build.workspace_lanes)
    ring = zeros_on_lines((delay_steps + 1, BLOCK))
    estimators = np.zeros((BLOCK, N_ESTIMATOR))
    ZB = zeros_on_lines((CHUNK + 1, BLOCK))
    VB = zeros_on_lines((CHUNK + 1, BLOCK))
    for l in range(BLOCK):
        i = case[l]
        for j in range(5):
            WS[R_CAR + j, l] = car[i, j]
        WS[R_INV_M1, l], WS[R_INV_M2, l] = 1.0 / car[i, 0], 1.0 / car[i, 1]
        for j in range(n_p):
            WS[R_P + j, l] = law_parameters[i, j]
        for j in range(n_q):
            WS[R_Q + j, l] = damper_parameters[i, j]
        for j in range(32):
            WS[R_SOFT_MAP + j, l] = maps[i, 0, j]
            WS[R_FIRM_MAP + j, l] = maps[i, 1, j]
        WS[R_SOFT, l], WS[R_FIRM, l] = levels[i, 0], levels[i, 1]
        WS[R_LEVEL_1, l] = damper_target(1.0, _damper_vector(WS, l))
        tau = time_constant[i]
        WS[R_TAU, l] = tau
        WS[R_DECAY_HALF, l] = math.exp(-0.5 * dt / tau) if tau > 0.0 else 0.0
        WS[R_HYSTERESIS, l], WS[R_MAX_CHANGE, l] = control[i, 0], control[i, 1]
        WS[R_STATIC, l] = static_load[i]
        for j in range(4):
            WS[R_X + j, l] = initial_state[i, j]
        WS[R_ACTUATOR, l] = WS[R_LEVEL_1, l]  # the first sample measures with the firm setting
    f0 = (sos[0, 0], sos[0, 1], sos[0, 2], sos[0, 4], sos[0, 5])
    f1 = (sos[1, 0], sos[1, 1], sos[1, 2], sos[1, 4], sos[1, 5])
    f2 = (sos[2, 0], sos[2, 1], sos[2, 2], sos[2, 4], sos[2, 5])
    f3 = (sos[3, 0], sos[3, 1], sos[3, 2], sos[3, 4], sos[3, 5])
    lane_road = np.empty(BLOCK, np.intp)
    for l in range(BLOCK):
        lane_road[l] = road_of_case[case[l]]
    one_road = True  # every lane of the block on one road: read once per step, no buffer
    for l in range(BLOCK):
        one_road = one_road and lane_road[l] == lane_road[0]
    rate_free = True  # no lane's demand rate limited: the limit is skipped (with an infinite
    for l in range(BLOCK):  # limit it returns the demand itself, so the bits are the same)
        rate_free = rate_free and WS[R_MAX_CHANGE, l] == np.inf
    lagged = True  # every lane's actuator lags: each step starts where the last one ended
    for l in range(BLOCK):
        lagged = lagged and WS[R_TAU, l] > 0.0
    # the short lane loops that copy numbers into rows the step's lane loops read run to
    # ``n_lanes``, BLOCK as a number the compiler does not know: with BLOCK it unrolls them
    # into one scalar store per lane, and a vector load of such a row then waits for the
    # stores to reach the cache (the seed's kernel with the RMS only ran 1.15-1.35x slower,
    # per-case roads 1.1-1.4x)
    n_lanes = case.shape[0]
    countdown = 0
    t = CHUNK
    for k in range(n_samples):
        if one_road:  # this step's road, where the lane loops below read it
            r, k1 = lane_road[0], min(k + 1, n_samples - 1)
            z0, v0, z1, v1 = road_z[r, k], road_v[r, k], road_z[r, k1], road_v[r, k1]
            for l in range(n_lanes):
                WS[R_Z, l], WS[R_VZ, l], WS[R_Z1, l], WS[R_V1, l] = z0, v0, z1, v1
        else:
            if t == CHUNK:  # the next CHUNK steps of every lane's road, and one more sample:
                # four at a time while all four are in the run (1.1x), the rest one by one,
                # those past the run the last sample
                s = 0
                while s + 4 <= CHUNK + 1 and k + s + 4 <= n_samples:
                    copy_across(ZB, s, road_z, lane_road, k + s, BLOCK)
                    copy_across(VB, s, road_v, lane_road, k + s, BLOCK)
                    s += 4
                for s in range(s, CHUNK + 1):
                    ks = min(k + s, n_samples - 1)
                    for l in range(BLOCK):
                        ZB[s, l] = road_z[lane_road[l], ks]
                        VB[s, l] = road_v[lane_road[l], ks]
                t = 0
            for l in range(n_lanes):
                WS[R_Z, l], WS[R_VZ, l] = ZB[t, l], VB[t, l]
                WS[R_Z1, l], WS[R_V1, l] = ZB[t + 1, l], VB[t + 1, l]
            if t % CACHE_LINE == 0:  # the line the next buffer's copy reads here, a chunk on
                ahead = min(k + CHUNK, n_samples - 1)  # (per-case roads 1.08-1.1x faster)
                for l in range(BLOCK):
                    prefetch(road_z, lane_road[l], ahead)
                    prefetch(road_v, lane_road[l], ahead)
            t += 1
        first = k == 0
        unlimited = first or rate_free  # no rate limit at this sample
        kept_terms = lagged and not first  # the sample's actuator terms are the last end's
        if k == warm_steps:  # the summary's window starts: every accumulator from 0
            for j in range(N_ACCUMULATORS):
                for l in range(BLOCK):
                    WS[R_ACC + j, l] = 0.0
        control_now = countdown == 0
        if countdown == 0:
            countdown = period_steps
        countdown -= 1
        law_in_loop = control_now and not SENSED and n_keep == 0
        if control_now and not law_in_loop:
            if SENSED:  # the sensing model's kernel (``build.kernel``'s ``sensed``)
                for l in range(BLOCK):
                    WS[R_HELD, l] = _sensed_control(WS, l, table, sensing, estimators[l],
                                                    case[l], k, unlimited)
            else:
                for l in range(BLOCK):
                    WS[R_HELD, l] = _exact_control(WS, l, table, unlimited)
        if delay_steps > 0 and not first:  # the demand acting now: HELD delay_steps steps ago
            slot = (k + 1) % (delay_steps + 1)
            for l in range(n_lanes):  # lane loops, not slices: a slice assignment's shape
                WS[R_DEMAND, l] = ring[slot, l]  # check cost about 1.4 s of compilation each
        delayed = delay_steps > 0 and not first
        if n_keep > 0:
            for l in range(BLOCK):
                if writes[l]:
                    _record(WS, l, table, histories, keep, case[l], k, first, delayed, dt)
        if INTEGRATOR == EXACT:
            for l in range(BLOCK):
                actuator = _actuate(WS, l, table, first, unlimited, law_in_loop, delayed)[1]
                fd = damper_force(WS[R_VX, l] - WS[R_VY, l], actuator, _damper_vector(WS, l),
                                  table)
                x, vx, y, vy, z, vz = WS[R_X, l], WS[R_VX, l], WS[R_Y, l], WS[R_VY, l], WS[R_Z, l], WS[R_VZ, l]
                z1, v1 = WS[R_Z1, l], WS[R_V1, l]
                firm = actuator == WS[R_LEVEL_1, l]
                # the next state before the sample's metrics, which read this one from the
                # workspace, and stored after them: the next step's chain starts earlier
                # (1.04-1.08x with the default summary, 1.03-1.12x on per-case roads, the
                # same bits; in the Runge-Kutta lane loop the same order ran 0.85-0.98x)
                new_x = _exact_row(WS, 0, l, firm, x, vx, y, vy, z, vz, z1, v1)
                new_vx = _exact_row(WS, 1, l, firm, x, vx, y, vy, z, vz, z1, v1)
                new_y = _exact_row(WS, 2, l, firm, x, vx, y, vy, z, vz, z1, v1)
                new_vy = _exact_row(WS, 3, l, firm, x, vx, y, vy, z, vz, z1, v1)
                _sample(WS, l, table, fd, actuator, first, delayed, dt)
                WS[R_X, l], WS[R_VX, l], WS[R_Y, l], WS[R_VY, l] = new_x, new_vx, new_y, new_vy
                WS[R_ACTUATOR, l] = actuator
        elif FORCE_VECTORISES:  # the whole Runge-Kutta step in one lane loop, in registers
            for l in range(BLOCK):
                _rk4_lane(WS, l, table, first, unlimited, law_in_loop, delayed, kept_terms,
                          dt)
        else:  # the phased step: vector lane loops, the stages in WS, between them the
            # lanes' cells gathered (or their forces computed); in GROUPS groups of lanes, so
            # that one group's gather overlaps the other's vector code. Each phase is called once,
            # in a loop over the groups (and the two inner stages): numba inlines a call's
            # whole body at each call site, and the ten sites of the two groups took about
            # half of the table kernel's compilation
            for g in range(GROUPS):
                _phase_sample(WS, g * GROUP_LANES, GROUP_LANES, table, first, unlimited,
                              law_in_loop, delayed, kept_terms)
            for g in range(GROUPS):
                _phase_first_stage(WS, g * GROUP_LANES, GROUP_LANES, table, first,
                                   delayed, dt)
            for stage in range(2):  # the second stage (to mid-step) and the third (to the end)
                for g in range(GROUPS):
                    _phase_inner_stage(WS, g * GROUP_LANES, GROUP_LANES, table,
                                       R_K_RATES + 2 + 2 * stage, (0.5 + 0.5 * stage) * dt,
                                       R_K_TERMS + N_TERMS if stage == 0 else R_END_TERMS)
            for g in range(GROUPS):
                _phase_last_stage(WS, g * GROUP_LANES, GROUP_LANES, table, dt)
        if WEIGHTED:  # the comfort weighting of this sample, in a lane loop of its own
            for l in range(BLOCK):
                _weigh(WS, l, f0, f1, f2, f3)
        if delay_steps > 0:  # this step's demand enters the delay line (every slot at first)
            slot = k % (delay_steps + 1)
            for s in range(0 if first else slot, delay_steps + 1 if first else slot + 1):
                for l in range(n_lanes):
                    ring[s, l] = WS[R_HELD, l]
    for l in range(BLOCK):
        i = case[l]
        if not writes[l]:
            continue
        static_load_l = WS[R_STATIC, l]
        # <finish>
        summary[i, 0] = math.sqrt(WS[R_ACC, l] / n_summary)
        # </finish>
        flags[i, FLAG_OUT_OF_RANGE] = int(WS[R_OUT, l])
