"""Template of the compiled batch kernel; ``engine.build`` writes one module per (law, damper)
pair from it, with the lines between the ``<header>`` markers replaced by that pair's compiled
functions and the ``<summary>`` and ``<signals>`` markers by code generated from
``semiactive.signals``. Do not import this module to run it: the defaults below only make it
valid Python.

One call advances a batch of cases; cases run in parallel (``prange``). Per case, per step:
at every control sample (every ``period_steps`` steps) the sensing fills the measurement vector
from the state, the law gives its demand (an on-off law through its switching function and
the hysteresis), the rate limit applies, and the demand enters the delay line; the damper's
actuator moves towards the target of the delayed demand; signals are recorded into the kept
histories and into the summary accumulators; then the mechanics advance by one step:

- EXACT: s1 = Phi[level] s0 + G[level] d with precomputed exact maps for the damper's two
  levels (valid when its force is -a v with a piecewise constant on the step grid);
- RK4: classical Runge-Kutta on the mechanics, with a lagged actuator state taken from its exact
  exponential solution within the step, any damper force law, and the road from the cubic
  Hermite interpolant of its samples (the same road model the EXACT maps assume).

Nothing is allocated inside the time loop and no Python object is touched.
"""

import math

import numba
import numpy as np

from semiactive.control.base import on_off_demand, rate_limited
from semiactive.control.sensing import N_ESTIMATOR, exact_measure, is_exact, measure
from semiactive.engine.kernel import (
    EXACT, FLAG_OUT_OF_RANGE, N_SIGNALS, N_SUMMARY, accelerations, accumulate,
    accumulate_square, biquad, hermite,
)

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
# </header>


@numba.njit(inline="always")
def _step_force(v, a, q, table):
    return damper_force(v, a, q, table)


@numba.njit(cache=True, fastmath={"contract"})
def run_case(i, integrator, car, law_parameters, control, timing, sensing, damper_parameters,
             tables, table_of_case, levels, time_constant, maps, road_z, road_v, road_of_case,
             initial_state, keep, histories, summary, flags, sos, static_load, comfort, dt):
    """Advance case ``i`` of the batch; arguments as ``run_batch``."""
    n_samples = road_z.shape[1]
    n_keep = keep.shape[0]
    period_steps = timing[0]
    delay_steps = timing[1]
    m1, m2, k1, k2, c2 = car[i, 0], car[i, 1], car[i, 2], car[i, 3], car[i, 4]
    inv_m1, inv_m2 = 1.0 / m1, 1.0 / m2
    p = law_parameters[i]
    q = damper_parameters[i]
    table = tables[table_of_case[i]]
    hysteresis = control[i, 0]
    max_change = control[i, 1]
    soft, firm = levels[i, 0], levels[i, 1]
    tau = time_constant[i]
    decay_half = math.exp(-0.5 * dt / tau) if tau > 0.0 else 0.0
    zs = road_z[road_of_case[i]]
    vs = road_v[road_of_case[i]]
    level_0 = damper_target(0.0, q)
    level_1 = damper_target(1.0, q)
    soft_map = maps[i, 0]
    firm_map = maps[i, 1]
    x, vx, y, vy = (initial_state[i, 0], initial_state[i, 1], initial_state[i, 2],
                    initial_state[i, 3])
    estimator = np.zeros(N_ESTIMATOR)
    ring = np.zeros(delay_steps + 1)
    values = np.zeros(N_SIGNALS)
    sums = np.zeros(N_SUMMARY)
    squares = np.zeros(N_SUMMARY)
    peaks = np.zeros(N_SUMMARY)
    out_of_range = 0
    weighted_square = 0.0
    weighted_fourth = 0.0
    lift_off = 0
    f0 = (sos[0, 0], sos[0, 1], sos[0, 2], sos[0, 4], sos[0, 5])
    f1 = (sos[1, 0], sos[1, 1], sos[1, 2], sos[1, 4], sos[1, 5])
    f2 = (sos[2, 0], sos[2, 1], sos[2, 2], sos[2, 4], sos[2, 5])
    f3 = (sos[3, 0], sos[3, 1], sos[3, 2], sos[3, 4], sos[3, 5])
    w0 = w1 = w2 = w3 = w4 = w5 = w6 = w7 = 0.0
    held = 0.0
    demand = 0.0
    actuator = 0.0
    previous_acceleration = 0.0
    countdown = 0
    exact_sensing = is_exact(sensing)
    with_accelerations = LAW_READS_ACCELERATION or not exact_sensing
    ax = ay = 0.0
    for k in range(n_samples):
        z = zs[k]
        vz = vs[k]
        if countdown == 0:
            if k == 0:
                actuator = level_1  # the first sample measures with the firm setting
            if with_accelerations:  # as they are before this sample's demand acts
                fd = damper_force(vx - vy, actuator, q, table)
                ax, ay = accelerations(x, vx, y, vy, z, vz, fd, inv_m1, inv_m2, k1, k2, c2)
            if exact_sensing:
                m = exact_measure(x, vx, y, vy, z, ax, ay, soft, firm)
            else:
                m = measure(estimator, sensing, x, vx, y, vy, z, ax, ay, m1, m2, k2, soft, firm,
                            i, k)
            if LAW_ON_OFF:
                raw = on_off_demand(law_switching(m, p), held, hysteresis)
            else:
                raw = law_demand(m, p)
            held = raw if k == 0 else rate_limited(raw, held, max_change)
            if k == 0:
                ring[:] = held
            countdown = period_steps
        countdown -= 1
        if delay_steps > 0:
            slot = k % (delay_steps + 1)
            ring[slot] = held
            demand = ring[slot + 1 if slot < delay_steps else 0]
        else:
            demand = held
        target = damper_target(demand, q)
        if tau == 0.0 or k == 0:
            actuator = target
        v = vx - vy
        fd = damper_force(v, actuator, q, table)
        if DAMPER_HAS_RANGE and damper_out_of_range(v, q):
            out_of_range += 1
        ax, ay = accelerations(x, vx, y, vy, z, vz, fd, inv_m1, inv_m2, k1, k2, c2)
        if k == 0:
            previous_acceleration = ax
        jerk = (ax - previous_acceleration) / dt
        previous_acceleration = ax
        opening = actuator if ACTUATOR_IS_OPENING else 0.0
        tyre = k2 * (z - y) + c2 * (vz - vy)
        # <summary>
        accumulate(sums, squares, peaks, 0, ax)
        # </summary>
        if tyre <= -static_load[i]:
            lift_off += 1
        weighted, w0, w1 = biquad(f0, ax, w0, w1)
        weighted, w2, w3 = biquad(f1, weighted, w2, w3)
        weighted, w4, w5 = biquad(f2, weighted, w4, w5)
        weighted, w6, w7 = biquad(f3, weighted, w6, w7)
        weighted *= weighted
        weighted_square += weighted
        weighted_fourth += weighted * weighted
        if n_keep > 0:
            c = damper_coefficient(v, actuator, q, table)
            # <signals>
            values[0] = z
            # </signals>
            for j in range(n_keep):
                histories[j, i, k] = values[keep[j]]
        if k == n_samples - 1:
            break
        z1 = zs[k + 1]
        v1 = vs[k + 1]
        if integrator == EXACT:
            mp = firm_map if actuator == level_1 else soft_map
            nx = (mp[0] * x + mp[1] * vx + mp[2] * y + mp[3] * vy
                  + mp[4] * z + mp[5] * vz + mp[6] * z1 + mp[7] * v1)
            nvx = (mp[8] * x + mp[9] * vx + mp[10] * y + mp[11] * vy
                   + mp[12] * z + mp[13] * vz + mp[14] * z1 + mp[15] * v1)
            ny = (mp[16] * x + mp[17] * vx + mp[18] * y + mp[19] * vy
                  + mp[20] * z + mp[21] * vz + mp[22] * z1 + mp[23] * v1)
            nvy = (mp[24] * x + mp[25] * vx + mp[26] * y + mp[27] * vy
                   + mp[28] * z + mp[29] * vz + mp[30] * z1 + mp[31] * v1)
            x, vx, y, vy = nx, nvx, ny, nvy
        else:
            if tau > 0.0:
                a_mid = target + (actuator - target) * decay_half
                a_end = target + (actuator - target) * decay_half * decay_half
            else:
                a_mid = actuator
                a_end = actuator
            zm, vzm = hermite(z, vz, z1, v1, 0.5, dt)
            h = 0.5 * dt
            a1, b1 = ax, ay
            x2, vx2, y2, vy2 = x + h * vx, vx + h * a1, y + h * vy, vy + h * b1
            a2, b2 = accelerations(x2, vx2, y2, vy2, zm, vzm,
                                   _step_force(vx2 - vy2, a_mid, q, table),
                                   inv_m1, inv_m2, k1, k2, c2)
            x3, vx3, y3, vy3 = x + h * vx2, vx + h * a2, y + h * vy2, vy + h * b2
            a3, b3 = accelerations(x3, vx3, y3, vy3, zm, vzm,
                                   _step_force(vx3 - vy3, a_mid, q, table),
                                   inv_m1, inv_m2, k1, k2, c2)
            x4, vx4, y4, vy4 = x + dt * vx3, vx + dt * a3, y + dt * vy3, vy + dt * b3
            a4, b4 = accelerations(x4, vx4, y4, vy4, z1, v1,
                                   _step_force(vx4 - vy4, a_end, q, table),
                                   inv_m1, inv_m2, k1, k2, c2)
            x += dt * (vx + dt * (a1 + a2 + a3) / 6.0)
            y += dt * (vy + dt * (b1 + b2 + b3) / 6.0)
            vx += dt * (a1 + 2 * a2 + 2 * a3 + a4) / 6.0
            vy += dt * (b1 + 2 * b2 + 2 * b3 + b4) / 6.0
            actuator = a_end
    for j in range(N_SUMMARY):
        summary[i, j, 0] = sums[j] / n_samples
        summary[i, j, 1] = math.sqrt(squares[j] / n_samples)
        summary[i, j, 2] = peaks[j]
    flags[i, FLAG_OUT_OF_RANGE] = out_of_range
    comfort[i, 0] = math.sqrt(weighted_square / n_samples)
    comfort[i, 1] = (weighted_fourth * dt) ** 0.25
    comfort[i, 2] = lift_off / n_samples


@numba.njit(parallel=True, cache=True, fastmath={"contract"})
def run_batch(integrator, car, law_parameters, control, timing, sensing, damper_parameters,
              tables, table_of_case, levels, time_constant, maps, road_z, road_v, road_of_case,
              initial_state, keep, histories, summary, flags, sos, static_load, comfort, dt):
    """Advance every case of the batch over ``road_z.shape[1] - 1`` steps of ``dt`` [s].

    integrator : EXACT or RK4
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
    summary : (n, N_SUMMARY, 3) output: mean, RMS and peak of ``signals.SUMMARY_SIGNALS``
    flags : (n, N_FLAGS) output: counts of samples in trouble
    sos : (4, 6) comfort weighting filter at 1/dt; static_load : (n,) (m1 + m2) g [N]
    comfort : (n, 3) output: a_w [m/s^2], VDV [m/s^1.75], tyre lift-off share [-]
    """
    for i in numba.prange(car.shape[0]):
        run_case(i, integrator, car, law_parameters, control, timing, sensing,
                 damper_parameters, tables, table_of_case, levels, time_constant, maps, road_z,
                 road_v, road_of_case, initial_state, keep, histories, summary, flags, sos,
                 static_load, comfort, dt)
