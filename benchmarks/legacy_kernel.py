"""The batch kernel as it was before the control-law contract (semiactive 0.1.0, commit
1d3d4db), kept verbatim in its loop as the baseline of `make bench`: the seed's law was an
integer kind and the damper a branch. Not part of the package; only the benchmark runs it, and
only with its coefficient damper: its table damper's lookup is the package's
``table_coefficient``, which reads ``hydraulics.table_cells`` since the eleventh session, not
the raw table it was written for."""

from __future__ import annotations

import math

import numba
import numpy as np

from semiactive.hydraulics import table_coefficient

SIGN_SWITCHING = 1
N_SIGNALS = 16
N_SUMMARY = 8

EXACT = 0
RK4 = 1

COEFFICIENT_DAMPER = 0  # force on the body -c (x' - y'), actuator state c [N s/m]
TABLE_DAMPER = 1  # force -v c_eq(|v|, k) from a log-coefficient table, actuator state k [-]

N_COMFORT_SECTIONS = 4
N_FLAGS = 1
FLAG_TABLE_OVERRUN = 0  # samples with |suspension velocity| beyond the damper table

COMFORT_METRICS = ("weighted_body_acceleration_rms", "weighted_body_acceleration_vdv",
                   "tyre_lift_off_share")
"""Streaming metrics of the ``comfort`` output, in order: ISO 2631-1 a_w [m/s^2] and VDV
[m/s^1.75] of the frequency-weighted body acceleration, and the share of samples with the
total tyre load F_stat + F_dyn <= 0 [-]."""

@numba.njit(cache=True, inline="always")
def _demand(kind, deflection, deflection_velocity):
    if kind == SIGN_SWITCHING:
        return 1.0 if deflection * deflection_velocity < 0.0 else 0.0
    return 1.0  # PASSIVE: firm


@numba.njit(cache=True, inline="always")
def _coefficient(damper_kind, state, deflection_velocity, table, max_speed):
    """Damping coefficient realised by the actuator state [N s/m]."""
    if damper_kind == TABLE_DAMPER:
        return table_coefficient(table, max_speed, deflection_velocity, state)
    return state


@numba.njit(cache=True, inline="always")
def _accelerations(x, vx, y, vy, z, vz, c, inv_m1, inv_m2, k1, k2, c2):
    """Body and wheel accelerations [m/s^2]; inv_m1, inv_m2 are 1/m1, 1/m2 [1/kg]."""
    suspension = k1 * (y - x) + c * (vy - vx)
    return suspension * inv_m1, (k2 * (z - y) + c2 * (vz - vy) - suspension) * inv_m2


@numba.njit(cache=True, inline="always")
def _stage(x, vx, y, vy, z, vz, state, damper_kind, table, max_speed, inv_m1, inv_m2, k1, k2,
           c2):
    c = _coefficient(damper_kind, state, vx - vy, table, max_speed)
    return _accelerations(x, vx, y, vy, z, vz, c, inv_m1, inv_m2, k1, k2, c2)


@numba.njit(cache=True, inline="always")
def _hermite(z0, v0, z1, v1, theta, dt):
    """Cubic Hermite interpolant and its derivative at the fraction theta of the step."""
    t2 = theta * theta
    t3 = t2 * theta
    z = ((2 * t3 - 3 * t2 + 1) * z0 + (t3 - 2 * t2 + theta) * dt * v0
         + (3 * t2 - 2 * t3) * z1 + (t3 - t2) * dt * v1)
    dz = ((6 * t2 - 6 * theta) * z0 / dt + (3 * t2 - 4 * theta + 1) * v0
          + (6 * theta - 6 * t2) * z1 / dt + (3 * t2 - 2 * theta) * v1)
    return z, dz


@numba.njit(cache=True, inline="always")
def _biquad(section, x, s0, s1):
    """One direct-form-II-transposed section (as scipy's sosfilt): (y, new s0, new s1)."""
    b0, b1, b2, a1, a2 = section
    y = b0 * x + s0
    return y, b1 * x - a1 * y + s1, b2 * x - a2 * y


def pad_sections(sos):
    """Weighting sections padded with pass-through sections to the kernel's fixed four."""
    if sos.shape[0] > N_COMFORT_SECTIONS:
        raise ValueError(f"the kernel runs at most {N_COMFORT_SECTIONS} filter sections")
    padded = np.zeros((N_COMFORT_SECTIONS, 6))
    padded[:, 0] = padded[:, 3] = 1.0
    padded[:sos.shape[0]] = sos
    return padded


@numba.njit(cache=True, inline="always")
def _accumulate(sums, peaks, j, value):
    sums[j] += value * value
    magnitude = abs(value)
    if magnitude > peaks[j]:
        peaks[j] = magnitude


@numba.njit(parallel=True, cache=True, fastmath={"contract"})
def run_batch(integrator, damper_kind, phi, gain, levels, time_constant, tables, table_of_case,
              table_max_speed, car, road_z, road_v, road_of_case, controller_kind, period_steps,
              initial_state, keep, histories, summary, flags, sos, static_load, comfort, dt):
    """Advance every case of the batch over ``road_z.shape[1] - 1`` steps of ``dt`` [s].

    integrator : EXACT or RK4; damper_kind : COEFFICIENT_DAMPER or TABLE_DAMPER
    phi, gain : (n, 2, 4, 4) exact maps for the soft (0) and firm (1) level (EXACT only)
    levels : (n, 2) actuator state at the soft and firm level: coefficients [N s/m] or
        bypass openings [-]
    time_constant : (n,) lag of the actuator state behind its level [s] (0 = instant)
    tables : (n_tables, n_speeds, n_openings) ln c_eq tables (TABLE_DAMPER), table_of_case (n,)
        int, table_max_speed : (n_tables,) [m/s]
    car : (n, 5) m1 [kg], m2 [kg], k1 [N/m], k2 [N/m], c2 [N s/m]
    road_z, road_v : (n_roads, n_steps + 1) road samples [m], [m/s]; road_of_case : (n,) int
    controller_kind : int; period_steps : int, control period in steps
    initial_state : (n, 4) [m, m/s, m, m/s]
    keep : (n_keep,) signal indices to record into histories (n_keep, n, n_steps + 1)
    summary : (n, N_SUMMARY, 2) output: RMS and peak of the summary signals, in the order of
        ``semiactive.signals.SUMMARY_SIGNALS``
    flags : (n, N_FLAGS) output: counts of samples in trouble (FLAG_TABLE_OVERRUN)
    sos : (N_COMFORT_SECTIONS, 6) comfort weighting filter at 1/dt, see ``pad_sections``
    static_load : (n,) static tyre load (m1 + m2) g [N]
    comfort : (n, 3) output: the ``COMFORT_METRICS``
    """
    n_cases = phi.shape[0]
    n_samples = road_z.shape[1]
    n_keep = keep.shape[0]
    for i in numba.prange(n_cases):
        inv_m1, inv_m2 = 1.0 / car[i, 0], 1.0 / car[i, 1]
        k1, k2, c2 = car[i, 2], car[i, 3], car[i, 4]
        tau = time_constant[i]
        decay_half = math.exp(-0.5 * dt / tau) if tau > 0.0 else 0.0
        zs = road_z[road_of_case[i]]
        vs = road_v[road_of_case[i]]
        table = tables[table_of_case[i]]
        max_speed = table_max_speed[table_of_case[i]]
        maps = np.empty((2, 32))
        for level in range(2):
            for r in range(4):
                for col in range(4):
                    maps[level, 8 * r + col] = phi[i, level, r, col]
                    maps[level, 8 * r + 4 + col] = gain[i, level, r, col]
        x, vx, y, vy = (initial_state[i, 0], initial_state[i, 1], initial_state[i, 2],
                        initial_state[i, 3])
        values = np.zeros(N_SIGNALS)
        sums = np.zeros(N_SUMMARY)
        peaks = np.zeros(N_SUMMARY)
        overrun = 0
        weighted_square = 0.0
        weighted_fourth = 0.0
        lift_off = 0
        f0 = (sos[0, 0], sos[0, 1], sos[0, 2], sos[0, 4], sos[0, 5])
        f1 = (sos[1, 0], sos[1, 1], sos[1, 2], sos[1, 4], sos[1, 5])
        f2 = (sos[2, 0], sos[2, 1], sos[2, 2], sos[2, 4], sos[2, 5])
        f3 = (sos[3, 0], sos[3, 1], sos[3, 2], sos[3, 4], sos[3, 5])
        p0 = q0 = p1 = q1 = p2 = q2 = p3 = q3 = 0.0
        demand = _demand(controller_kind, x - y, vx - vy)
        state = levels[i, 1] if demand > 0.5 else levels[i, 0]
        previous_acceleration = 0.0
        countdown = 0
        for k in range(n_samples):
            z = zs[k]
            vz = vs[k]
            if countdown == 0:
                demand = _demand(controller_kind, x - y, vx - vy)
                countdown = period_steps
            countdown -= 1
            level = 1 if demand > 0.5 else 0
            target = levels[i, level]
            if tau == 0.0:
                state = target
            c = _coefficient(damper_kind, state, vx - vy, table, max_speed)
            if damper_kind == TABLE_DAMPER and abs(vx - vy) > max_speed:
                overrun += 1
            ax, _ = _accelerations(x, vx, y, vy, z, vz, c, inv_m1, inv_m2, k1, k2, c2)
            if k == 0:
                previous_acceleration = ax
            jerk = (ax - previous_acceleration) / dt
            previous_acceleration = ax
            damper = c * (vy - vx)
            tyre = k2 * (z - y) + c2 * (vz - vy)
            # order of semiactive.signals.SUMMARY_SIGNALS
            _accumulate(sums, peaks, 0, ax)
            _accumulate(sums, peaks, 1, x)
            _accumulate(sums, peaks, 2, jerk)
            _accumulate(sums, peaks, 3, y)
            _accumulate(sums, peaks, 4, x - y)
            _accumulate(sums, peaks, 5, vx - vy)
            _accumulate(sums, peaks, 6, damper)
            _accumulate(sums, peaks, 7, tyre)
            if tyre <= -static_load[i]:
                lift_off += 1
            weighted, p0, q0 = _biquad(f0, ax, p0, q0)
            weighted, p1, q1 = _biquad(f1, weighted, p1, q1)
            weighted, p2, q2 = _biquad(f2, weighted, p2, q2)
            weighted, p3, q3 = _biquad(f3, weighted, p3, q3)
            weighted *= weighted
            weighted_square += weighted
            weighted_fourth += weighted * weighted
            if n_keep > 0:
                values[0] = z
                values[1] = vz
                values[2] = x
                values[3] = vx
                values[4] = ax
                values[5] = y
                values[6] = vy
                values[7] = x - y
                values[8] = vx - vy
                values[9] = k1 * (y - x)
                values[10] = damper
                values[11] = tyre
                values[12] = c
                values[13] = demand
                values[14] = jerk
                values[15] = state if damper_kind == TABLE_DAMPER else 0.0
                for j in range(n_keep):
                    histories[j, i, k] = values[keep[j]]
            if k == n_samples - 1:
                break
            z1 = zs[k + 1]
            v1 = vs[k + 1]
            if integrator == EXACT:
                m = maps[level]
                nx = (m[0] * x + m[1] * vx + m[2] * y + m[3] * vy
                      + m[4] * z + m[5] * vz + m[6] * z1 + m[7] * v1)
                nvx = (m[8] * x + m[9] * vx + m[10] * y + m[11] * vy
                       + m[12] * z + m[13] * vz + m[14] * z1 + m[15] * v1)
                ny = (m[16] * x + m[17] * vx + m[18] * y + m[19] * vy
                      + m[20] * z + m[21] * vz + m[22] * z1 + m[23] * v1)
                nvy = (m[24] * x + m[25] * vx + m[26] * y + m[27] * vy
                       + m[28] * z + m[29] * vz + m[30] * z1 + m[31] * v1)
                x, vx, y, vy = nx, nvx, ny, nvy
            else:
                if tau > 0.0:
                    s_mid = target + (state - target) * decay_half
                    s_end = target + (state - target) * decay_half * decay_half
                else:
                    s_mid = state
                    s_end = state
                zm, vzm = _hermite(z, vz, z1, v1, 0.5, dt)
                h = 0.5 * dt
                a1, b1 = _accelerations(x, vx, y, vy, z, vz, c, inv_m1, inv_m2, k1, k2, c2)
                a2, b2 = _stage(x + h * vx, vx + h * a1, y + h * vy, vy + h * b1, zm, vzm,
                                s_mid, damper_kind, table, max_speed, inv_m1, inv_m2, k1, k2, c2)
                a3, b3 = _stage(x + h * (vx + h * a1), vx + h * a2, y + h * (vy + h * b1),
                                vy + h * b2, zm, vzm, s_mid, damper_kind, table, max_speed,
                                inv_m1, inv_m2, k1, k2, c2)
                a4, b4 = _stage(x + dt * (vx + h * a2), vx + dt * a3, y + dt * (vy + h * b2),
                                vy + dt * b3, z1, v1, s_end, damper_kind, table, max_speed,
                                inv_m1, inv_m2, k1, k2, c2)
                x += dt * (vx + dt * (a1 + a2 + a3) / 6.0)
                y += dt * (vy + dt * (b1 + b2 + b3) / 6.0)
                vx += dt * (a1 + 2 * a2 + 2 * a3 + a4) / 6.0
                vy += dt * (b1 + 2 * b2 + 2 * b3 + b4) / 6.0
                state = s_end
        for j in range(N_SUMMARY):
            summary[i, j, 0] = math.sqrt(sums[j] / n_samples)
            summary[i, j, 1] = peaks[j]
        flags[i, FLAG_TABLE_OVERRUN] = overrun
        comfort[i, 0] = math.sqrt(weighted_square / n_samples)
        comfort[i, 1] = (weighted_fourth * dt) ** 0.25
        comfort[i, 2] = lift_off / n_samples
