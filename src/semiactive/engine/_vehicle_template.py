"""Template of the compiled batch kernel of a car with several corners (``cars.HalfCar``,
``cars.FullCar``); ``engine.build`` writes one module per (law, damper, summary metrics,
body and corner counts, block size) from it, as it does for the quarter car from
``_kernel_template``: the lines between the ``<name>`` markers are replaced by code generated
for that combination (the law's and the damper's compiled functions, the parameter tuples,
the streamed metrics of ``semiactive.signals.METRICS`` for every corner, the recorded
signals). Do not import this module to run it: the defaults below only make it valid Python.

The car is a rigid body (heave, pitch and, for the full car, roll: the ``N_BODY`` body
coordinates, from static equilibrium, small angles) on ``N_CORNERS`` corners. Corner ``j``
is a quarter-car suspension between the body point above it, whose displacement is
``J[j] . body`` (``cars.HalfCar.kinematics``), and its wheel on its own road. Each corner has
its damper and its law, the quarter car's compiled functions, fed with the corner's
measurements (the body point's displacement, velocity and acceleration in place of the
quarter car's body). The suspension force of corner ``j`` on the body is
F_j = k1_j (y_j - x_j) + fd_j; the body's generalised forces are J^T F, each divided by its
mass or inertia; the wheel's acceleration is (k2 (z - y) + c2 (z' - y') - F_j) / m2_j.

Cases run in blocks of ``BLOCK`` lanes advanced in lockstep, as in the quarter car's kernel:
every phase of a step is a loop over the corners (or the body coordinates) around a loop
over the lanes, with no branch that differs between lanes, so that the lane loops become
vector instructions. The mechanics advance by classical Runge-Kutta (the quarter car's RK4
with its cubic Hermite road and the actuator's exact lag within the step); the controller
samples, holds, delays and rate-limits each corner's demand as the quarter car's does, with
ideal sensing. The summary leaves out the first ``warm_steps`` samples, as the quarter car's.
"""

import math

import numba
import numpy as np

from semiactive.control.base import on_off_demand, rate_limited
from semiactive.control.sensing import exact_measure
from semiactive.engine.kernel import (FLAG_OUT_OF_RANGE, biquad, hermite, running_max,
                                     zeros_on_lines)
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
IMPORTABLE = True
BLOCK = 16
CHUNK = 32
N_ACCUMULATORS = 1
TRACK_JERK = False
WEIGHTED = False
N_P = 1
N_Q = 2
N_BODY = 2
N_CORNERS = 2
# </header>

NB, NC = N_BODY, N_CORNERS
# rows of the block's workspace: the body
B_POS, B_VEL = 0, NB  # body coordinates and their rates
B_FILTERS = 2 * NB  # three weighting filters (seat, pitch, roll), 8 states each
B_SUMS = B_FILTERS + 24  # the body's accumulators (N_BODY_METRICS)
N_BODY_METRICS = 8
B_END = B_SUMS + N_BODY_METRICS
# rows of a corner, from its first row B_END + corner * STRIDE
C_Y, C_VY, C_K1, C_K2, C_C2, C_INV_M2 = 0, 1, 2, 3, 4, 5
C_HELD, C_ACTUATOR, C_PREVIOUS, C_PREVIOUS_KEPT, C_OUT = 6, 7, 8, 9, 10
C_SOFT, C_FIRM, C_LEVEL_1, C_TAU, C_DECAY_HALF = 11, 12, 13, 14, 15
C_HYSTERESIS, C_MAX_CHANGE, C_STATIC = 16, 17, 18
C_WEIGHTING = 19  # the corner's comfort weighting filter, 8 states
C_Z, C_VZ, C_Z1, C_V1, C_ZM, C_VZM = 27, 28, 29, 30, 31, 32  # the road over this step
C_DEMAND = 33  # the demand acting over this step
C_PREVIEW, C_PREVIEW_AVAILABLE = 34, 35  # the wheelbase preview's road velocity, its flag
C_P = 36  # the law's parameters, then the damper's, then the metrics' accumulators
C_Q = C_P + N_P
C_ACC = C_Q + N_Q
STRIDE = C_ACC + N_ACCUMULATORS
ROWS = B_END + NC * STRIDE
N_BODY_SIGNALS = 3 * NB + 1  # each coordinate, its rate and acceleration; the seat's


@numba.njit(inline="always")
def _parameters(WS, cr, l):
    # <law_tuple>
    return (WS[cr + C_P, l],)
    # </law_tuple>


@numba.njit(inline="always")
def _damper_vector(WS, cr, l):
    # <damper_tuple>
    return (WS[cr + C_Q, l], WS[cr + C_Q + 1, l])
    # </damper_tuple>


@numba.njit(inline="always")
def _control(m, p, held, hysteresis, max_change, first):
    """The demand held after this control sample, from the measurement tuple ``m``."""
    if LAW_ON_OFF:
        raw = on_off_demand(law_switching(m, p), held, hysteresis)
    else:
        raw = law_demand(m, p)
    return raw if first else rate_limited(raw, held, max_change)


@numba.njit
def _record(WS, l, tables, table_of, kinematics, seat_row, inverse_body, histories,
            body_histories, keep, i, k, first, delayed, dt, case):
    """Write the kept signals of lane ``l`` (case ``i``) at step ``k``: every corner's into
    ``histories`` (n_keep, n, NC, n_samples), the body's into ``body_histories``."""
    # <constants>
    CR0 = B_END
    # </constants>
    # <record>
    pass
    # </record>


@numba.njit(cache=True, nogil=True, fastmath={"contract"}, error_model="numpy")
def run_block(b, inverse_body, kinematics, seat_row, car, law_parameters, control, timing,
              damper_parameters, tables, table_of, levels, time_constant, road_z, road_v,
              road_of, preview_of, preview_available, keep, histories, body_histories, summary,
              body_summary, flags, sos, sos_rotation, static_load, dt, warm_steps, lane_case,
              lane_writes):
    """Advance the cases of block ``b`` (the lanes ``b * BLOCK`` to ``(b + 1) * BLOCK - 1``
    of ``lane_case``) over ``road_z.shape[1] - 1`` steps of ``dt`` [s]. ``build.BatchKernel``
    runs every block of a batch, on several threads: this function releases the GIL.

    inverse_body : (NB,) 1 / (sprung mass [kg], pitch inertia [kg m^2], roll inertia)
    kinematics : (NC, NB) the body point above each corner per body coordinate [m/m, m/rad];
        seat_row : (NB,) the same for the seat
    car : (n, NC, 5) per corner: its equivalent quarter car's m1, and m2 [kg], k1, k2 [N/m],
        c2 [N s/m]
    law_parameters : (n, NC, n_p); control : (n, NC, 2) hysteresis and largest demand change
        per sample; timing : (2,) int - control period and delay, in steps
    damper_parameters : (n, NC, n_q); tables : (n_tables, r, c), table_of : (n, NC) int
    levels : (n, NC, 2) the damper's realised value at demand 0 and 1; time_constant :
        (n, NC) [s]
    road_z, road_v : (n_roads, n_samples) road samples [m], [m/s]; road_of : (n, NC) int
    preview_of : (n, NC) int - the row of road_v a corner's law previews (its road ahead, as
        the front wheel met it); preview_available : (n, NC) 1 where it has a preview, else 0
    keep : (n_keep,) signal indices; histories : (n_keep, n, NC, n_samples) output;
        body_histories : (N_BODY_SIGNALS, n, n_samples) output when n_keep > 0
    summary : (n, NC, n_metrics) output, the streamed metrics of every corner;
        body_summary : (n, N_BODY_METRICS) output: seat acceleration RMS and peak [m/s^2],
        pitch and roll acceleration RMS [rad/s^2], weighted seat acceleration RMS [m/s^2] and
        VDV [m/s^1.75], weighted pitch and roll acceleration RMS [rad/s^2]
    flags : (n, NC, N_FLAGS) output; sos : (4, 6) comfort weighting of the vertical
        accelerations, sos_rotation : (4, 6) the rotational weighting, at 1/dt
    static_load : (n, NC) static tyre load per corner [N]; warm_steps : the first samples left
        out of the summary; lane_case, lane_writes : as the quarter car's kernel
    """
    n_samples = road_z.shape[1]
    n_summary = n_samples - warm_steps
    n_keep = keep.shape[0]
    period_steps = timing[0]
    delay_steps = timing[1]
    case = lane_case[b * BLOCK:(b + 1) * BLOCK]
    writes = lane_writes[b * BLOCK:(b + 1) * BLOCK]
    n_p = law_parameters.shape[2]
    n_q = damper_parameters.shape[2]
    WS = zeros_on_lines((ROWS, BLOCK))
    ring = zeros_on_lines((delay_steps + 1, NC, BLOCK))
    ZB = zeros_on_lines((CHUNK + 1, NC, BLOCK))
    VB = zeros_on_lines((CHUNK + 1, NC, BLOCK))
    PB = zeros_on_lines((CHUNK, NC, BLOCK))
    lane_road = np.empty((NC, BLOCK), np.intp)
    lane_preview = np.empty((NC, BLOCK), np.intp)
    for l in range(BLOCK):
        i = case[l]
        for corner in range(NC):
            cr = B_END + corner * STRIDE
            lane_road[corner, l] = road_of[i, corner]
            lane_preview[corner, l] = preview_of[i, corner]
            WS[cr + C_PREVIEW_AVAILABLE, l] = preview_available[i, corner]
            WS[cr + C_K1, l], WS[cr + C_K2, l] = car[i, corner, 2], car[i, corner, 3]
            WS[cr + C_C2, l], WS[cr + C_INV_M2, l] = car[i, corner, 4], 1.0 / car[i, corner, 1]
            for j in range(n_p):
                WS[cr + C_P + j, l] = law_parameters[i, corner, j]
            for j in range(n_q):
                WS[cr + C_Q + j, l] = damper_parameters[i, corner, j]
            WS[cr + C_SOFT, l], WS[cr + C_FIRM, l] = levels[i, corner, 0], levels[i, corner, 1]
            WS[cr + C_LEVEL_1, l] = damper_target(1.0, _damper_vector(WS, cr, l))
            tau = time_constant[i, corner]
            WS[cr + C_TAU, l] = tau
            WS[cr + C_DECAY_HALF, l] = math.exp(-0.5 * dt / tau) if tau > 0.0 else 0.0
            WS[cr + C_HYSTERESIS, l] = control[i, corner, 0]
            WS[cr + C_MAX_CHANGE, l] = control[i, corner, 1]
            WS[cr + C_STATIC, l] = static_load[i, corner]
            WS[cr + C_ACTUATOR, l] = WS[cr + C_LEVEL_1, l]  # the first sample: firm
    f0 = (sos[0, 0], sos[0, 1], sos[0, 2], sos[0, 4], sos[0, 5])
    f1 = (sos[1, 0], sos[1, 1], sos[1, 2], sos[1, 4], sos[1, 5])
    f2 = (sos[2, 0], sos[2, 1], sos[2, 2], sos[2, 4], sos[2, 5])
    f3 = (sos[3, 0], sos[3, 1], sos[3, 2], sos[3, 4], sos[3, 5])
    r0 = (sos_rotation[0, 0], sos_rotation[0, 1], sos_rotation[0, 2], sos_rotation[0, 4],
          sos_rotation[0, 5])
    r1 = (sos_rotation[1, 0], sos_rotation[1, 1], sos_rotation[1, 2], sos_rotation[1, 4],
          sos_rotation[1, 5])
    r2 = (sos_rotation[2, 0], sos_rotation[2, 1], sos_rotation[2, 2], sos_rotation[2, 4],
          sos_rotation[2, 5])
    r3 = (sos_rotation[3, 0], sos_rotation[3, 1], sos_rotation[3, 2], sos_rotation[3, 4],
          sos_rotation[3, 5])
    # <constants>
    CR0 = B_END
    # </constants>
    countdown = 0
    t = CHUNK
    h = 0.5 * dt
    for k in range(n_samples):
        if t == CHUNK:  # the next CHUNK steps of every lane's roads, and one more sample
            for s in range(CHUNK + 1):
                ks = min(k + s, n_samples - 1)
                for corner in range(NC):
                    for l in range(BLOCK):
                        ZB[s, corner, l] = road_z[lane_road[corner, l], ks]
                        VB[s, corner, l] = road_v[lane_road[corner, l], ks]
            for s in range(CHUNK):
                ks = min(k + s, n_samples - 1)
                for corner in range(NC):
                    for l in range(BLOCK):
                        PB[s, corner, l] = road_v[lane_preview[corner, l], ks]
            t = 0
        for corner in range(NC):
            cr = B_END + corner * STRIDE
            for l in range(BLOCK):
                z0, v0 = ZB[t, corner, l], VB[t, corner, l]
                z1, v1 = ZB[t + 1, corner, l], VB[t + 1, corner, l]
                WS[cr + C_Z, l], WS[cr + C_VZ, l], WS[cr + C_Z1, l], WS[cr + C_V1, l] = (
                    z0, v0, z1, v1)
                WS[cr + C_ZM, l], WS[cr + C_VZM, l] = hermite(z0, v0, z1, v1, 0.5, dt)
                WS[cr + C_PREVIEW, l] = PB[t, corner, l]
        t += 1
        first = k == 0
        if k == warm_steps:  # the summary's window starts: every accumulator from 0
            for corner in range(NC):
                cr = B_END + corner * STRIDE
                for j in range(N_ACCUMULATORS):
                    for l in range(BLOCK):
                        WS[cr + C_ACC + j, l] = 0.0
            for j in range(N_BODY_METRICS):
                for l in range(BLOCK):
                    WS[B_SUMS + j, l] = 0.0
        control_now = countdown == 0
        if countdown == 0:
            countdown = period_steps
        countdown -= 1
        law_in_loop = control_now and n_keep == 0  # the step's lane loop runs the law
        if control_now and not law_in_loop:
            # <control>
            pass
            # </control>
        delayed = delay_steps > 0 and not first
        if delayed:  # the demand acting now: the one held delay_steps steps ago
            for corner in range(NC):
                cr = B_END + corner * STRIDE
                for l in range(BLOCK):
                    WS[cr + C_DEMAND, l] = ring[(k + 1) % (delay_steps + 1), corner, l]
        if n_keep > 0:
            for l in range(BLOCK):
                if writes[l]:
                    _record(WS, l, tables, table_of, kinematics, seat_row, inverse_body,
                            histories, body_histories, keep, case[l], k, first, delayed, dt,
                            case)
        # <step>
        pass
        # </step>
        if delay_steps > 0:  # this step's demands enter the delay line (every slot at first)
            slot = k % (delay_steps + 1)
            for corner in range(NC):
                cr = B_END + corner * STRIDE
                for s in range(0 if first else slot, delay_steps + 1 if first else slot + 1):
                    for l in range(BLOCK):  # lane loops, not slices (as the quarter car's)
                        ring[s, corner, l] = WS[cr + C_HELD, l]
    for l in range(BLOCK):
        i = case[l]
        if not writes[l]:
            continue
        for corner in range(NC):
            cr = B_END + corner * STRIDE
            static_load_l = WS[cr + C_STATIC, l]
            # <finish>
            summary[i, corner, 0] = math.sqrt(WS[cr + C_ACC, l] / n_summary)
            # </finish>
            flags[i, corner, FLAG_OUT_OF_RANGE] = int(WS[cr + C_OUT, l])
        body_summary[i, 0] = math.sqrt(WS[B_SUMS, l] / n_summary)
        body_summary[i, 1] = WS[B_SUMS + 1, l]
        body_summary[i, 2] = math.sqrt(WS[B_SUMS + 2, l] / n_summary)
        body_summary[i, 3] = math.sqrt(WS[B_SUMS + 3, l] / n_summary)
        body_summary[i, 4] = math.sqrt(WS[B_SUMS + 4, l] / n_summary)
        body_summary[i, 5] = (WS[B_SUMS + 5, l] * dt) ** 0.25
        body_summary[i, 6] = math.sqrt(WS[B_SUMS + 6, l] / n_summary)
        body_summary[i, 7] = math.sqrt(WS[B_SUMS + 7, l] / n_summary)
