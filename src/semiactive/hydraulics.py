"""Hydraulic damper physics: orifice flow, valve sizing, parallel bypass, bulk modulus.

The seed (Goszczak et al. 2020, section 3) replaces the linear damper by a hydraulic actuator
(piston 40 mm, rod 12 mm) pushing its swept flow through a damping valve, later with a
controllable bypass valve in parallel. This module is the pure physics of that damper.

Conventions
-----------
- Orifice law (Amesim-style flow-number law)::

      Q = Cq(lambda) A_o sqrt(2 |dp| / rho) sign(dp),   Cq = Cq_max tanh(2 lambda / lambda_crit),
      lambda = (d / nu) sqrt(2 |dp| / rho)

  Small dp is laminar, Q = G dp with G = Cq_max (2 / lambda_crit) (d / nu) (2 / rho) A_o
  (``laminar_conductance``); large dp is turbulent, Q = Cq_max A_o sqrt(2 dp / rho).
- Actuator: symmetric (the seed uses the annulus area A in both directions); the valves see the
  same pressure drop dp, Q_d(dp) + Q_b(dp, k) = A v and F = A dp.
- Sign: ``hydraulic_damper_force`` is the force RESISTING the motion, with the sign of the
  velocity (positive velocity = extension, positive force = resisting extension); the force on
  the body is its negative.
- Opening k in [0, 1] scales the bypass orifice AREA linearly from the leakage area
  (``leakage_fraction`` of the full area, default 0) to the full area. Its diameter scales as
  the square root, so its laminar conductance scales as k^1.5 and its turbulent one as k.
- Default bypass (``size_bypass``): the full-open bypass alone passes the characteristic flow
  at 1 % of the characteristic pressure drop, so the open damper's equivalent coefficient at
  the characteristic speed is below 1 % of the closed one ("almost no damping", as in the seed).
- Default fluid: a mineral damper oil, density 850 kg/m^3 (range 850-880) and kinematic
  viscosity 2e-5 m^2/s = 20 cSt (range 10-60 cSt, strongly temperature dependent).

Kernels and vectorised functions
--------------------------------
Each ``*_kernel`` is a ``numba.njit(cache=True)`` function of scalar floats for compiled loops;
it does not validate (validate once at construction). The public vectorised function of the same
name validates, then runs that kernel elementwise through a numba ufunc (numpy broadcasting).
In a loop, ``hydraulic_damper_force_kernel`` solves exactly (safeguarded Newton, ~0.1-0.2 us);
``table_force`` on the ``table_cells`` of a ``damping_table`` is a bilinear lookup, within 0.6 %
on the seed damper. It never raises: out of the table it holds c_eq (force linear in v); the
caller flags the range.
Where both valves stay close to laminar over the whole speed range (a large critical flow
number, as the seed's 1e6), ``near_laminar_coefficient_kernel`` gives c_eq in closed form, the
tanh law's series about the laminar limit: within 2e-8 of the exact solve on the seed's damper,
and plain arithmetic, so a kernel's lanes run it as vector code (it is inlined into them, not
cached on its own); ``near_laminar_error`` says where it holds (``NEAR_LAMINAR_TOLERANCE``).
"""

from __future__ import annotations

import functools
import math

import numba
import numpy as np
from numba.core import types
from numba.extending import intrinsic, overload

from ._validation import check_choice, check_number
from .exceptions import ParameterError

DAMPER_OIL_DENSITY = 850.0  # default oil density [kg/m^3]
DAMPER_OIL_KINEMATIC_VISCOSITY = 2.0e-5  # default oil kinematic viscosity, 20 cSt [m^2/s]
MAX_FLOW_COEFFICIENT = 0.7  # Amesim's default turbulent flow coefficient [-]
CRITICAL_FLOW_NUMBER = 1000.0  # Amesim's default critical flow number [-]
BYPASS_PRESSURE_FRACTION = 0.01  # full-open bypass drop at Q_c over the valve's dp_c [-]

_TANH_ONE = math.tanh(1.0)
_RELATIVE_TOLERANCE = 1e-13
_MAX_ITERATIONS = 100


# ---------------------------------------------------------------- compiled scalar kernels


@numba.njit(cache=True)
def flow_number_kernel(pressure_drop, hydraulic_diameter, density, kinematic_viscosity):
    """Flow number lambda = (d_h / nu) sqrt(2 |dp| / rho) [-]; see ``flow_number``."""
    return hydraulic_diameter / kinematic_viscosity * math.sqrt(2.0 * abs(pressure_drop) / density)


@numba.njit(cache=True)
def flow_coefficient_kernel(flow_number, max_flow_coefficient, critical_flow_number):
    """Flow coefficient Cq_max tanh(2 lambda / lambda_crit) [-]; see ``flow_coefficient``."""
    return max_flow_coefficient * math.tanh(2.0 * flow_number / critical_flow_number)


@numba.njit(cache=True)
def orifice_flow_kernel(pressure_drop, diameter, density, kinematic_viscosity,
                        max_flow_coefficient, critical_flow_number):
    """Signed volume flow [m^3/s] through a round orifice; see ``orifice_flow``."""
    jet_speed = math.sqrt(2.0 * abs(pressure_drop) / density)
    number = flow_number_kernel(pressure_drop, diameter, density, kinematic_viscosity)
    coefficient = flow_coefficient_kernel(number, max_flow_coefficient, critical_flow_number)
    return math.copysign(coefficient * 0.25 * math.pi * diameter**2 * jet_speed, pressure_drop)


@numba.njit(cache=True)
def _root(value, degree):
    """value^(1/degree) for degree 1, 2 or 3 [-]."""
    if degree == 1:
        return value
    if degree == 2:
        return math.sqrt(value)
    return value ** (1.0 / 3.0)


@numba.njit(cache=True)
def _solve_tanh_sum(target, gain_1, rate_1, gain_2, rate_2, power):
    """Root x >= 0 of x^p (g1 tanh(r1 x) + g2 tanh(r2 x)) = target (p = 1 or 2; g1, r1 > 0;
    g2, r2 >= 0).

    The left side is strictly increasing. Bounds: tanh z <= min(z, 1) gives the lower one;
    tanh z >= tanh(1) min(z, 1) (concavity) applied to one term gives the upper one. Newton steps
    are kept inside the shrinking bracket, else bisection: it always converges.
    """
    if target <= 0.0:
        return 0.0
    low = max(_root(target / (gain_1 * rate_1 + gain_2 * rate_2), power + 1),
              _root(target / (gain_1 + gain_2), power))
    high = max(_root(target / (_TANH_ONE * gain_1 * rate_1), power + 1),
               _root(target / (_TANH_ONE * gain_1), power))
    if gain_2 > 0.0:
        high = min(high, max(_root(target / (_TANH_ONE * gain_2 * rate_2), power + 1),
                             _root(target / (_TANH_ONE * gain_2), power)))
    x = low
    for _ in range(_MAX_ITERATIONS):
        tanh_1 = math.tanh(rate_1 * x)
        tanh_2 = math.tanh(rate_2 * x)
        sum_tanh = gain_1 * tanh_1 + gain_2 * tanh_2
        x_power = x if power == 1 else x * x
        residual = x_power * sum_tanh - target
        if residual > 0.0:
            high = x
        else:
            low = x
        slope = ((1.0 if power == 1 else 2.0 * x) * sum_tanh + x_power
                 * (gain_1 * rate_1 * (1.0 - tanh_1**2) + gain_2 * rate_2 * (1.0 - tanh_2**2)))
        step = residual / slope
        if abs(step) <= _RELATIVE_TOLERANCE * x:
            return x - step
        x = x - step
        if not low < x < high:
            x = 0.5 * (low + high)
    return x


@numba.njit(cache=True)
def size_orifice_kernel(flow_rate, pressure_drop, density, kinematic_viscosity,
                        max_flow_coefficient, critical_flow_number):
    """Diameter [m] of the orifice whose full law passes through (dp_c, Q_c) ("consistent")."""
    jet_speed = math.sqrt(2.0 * pressure_drop / density)
    return _solve_tanh_sum(flow_rate, max_flow_coefficient * 0.25 * math.pi * jet_speed,
                           2.0 * jet_speed / (kinematic_viscosity * critical_flow_number),
                           0.0, 0.0, 2)


def _bypass_diameter_at(bypass_diameter, opening, leakage_fraction):
    """Bypass diameter [m] at ``opening``: area linear in the opening from the leakage area."""
    return bypass_diameter * (leakage_fraction + (1.0 - leakage_fraction) * opening) ** 0.5


_bypass_diameter_at_kernel = numba.njit(cache=True)(_bypass_diameter_at)


@numba.njit(cache=True)
def parallel_valve_pressure_drop_kernel(flow_rate, damping_valve_diameter, bypass_diameter,
                                        opening, leakage_fraction, density, kinematic_viscosity,
                                        max_flow_coefficient, critical_flow_number):
    """Signed pressure drop [Pa] across the parallel valves; see ``parallel_valve_pressure_drop``
    (the opening is clamped to [0, 1] here).

    Solved for the jet speed u = sqrt(2 |dp| / rho): sum_i Cq_max A_i u tanh(2 d_i u /
    (nu lambda_crit)) = |Q|, relative tolerance 1e-13 on u.
    """
    opening = min(max(opening, 0.0), 1.0)  # no NaN inside loops
    open_diameter = _bypass_diameter_at_kernel(bypass_diameter, opening, leakage_fraction)
    rate = 2.0 / (kinematic_viscosity * critical_flow_number)
    gain = max_flow_coefficient * 0.25 * math.pi
    jet_speed = _solve_tanh_sum(abs(flow_rate), gain * damping_valve_diameter**2,
                                rate * damping_valve_diameter, gain * open_diameter**2,
                                rate * open_diameter, 1)
    return math.copysign(0.5 * density * jet_speed**2, flow_rate)


@numba.njit(cache=True)
def hydraulic_damper_force_kernel(velocity, active_area, damping_valve_diameter, bypass_diameter,
                                  opening, leakage_fraction, density, kinematic_viscosity,
                                  max_flow_coefficient, critical_flow_number):
    """Force [N] resisting the motion, sign of the velocity; see ``hydraulic_damper_force``."""
    return active_area * parallel_valve_pressure_drop_kernel(
        active_area * velocity, damping_valve_diameter, bypass_diameter, opening,
        leakage_fraction, density, kinematic_viscosity, max_flow_coefficient,
        critical_flow_number)


@numba.njit(cache=True)
def effective_bulk_modulus_kernel(pressure, liquid_bulk_modulus, air_fraction,
                                  atmospheric_pressure, polytropic_index):
    """Effective bulk modulus [Pa] of oil with entrained air; see ``effective_bulk_modulus``."""
    absolute = atmospheric_pressure + pressure
    n = polytropic_index
    numerator = 1.0 + air_fraction * (atmospheric_pressure / absolute) ** (1.0 / n)
    denominator = 1.0 + (air_fraction * atmospheric_pressure ** (1.0 / n)
                         / (n * absolute ** ((n + 1.0) / n)) * liquid_bulk_modulus)
    return liquid_bulk_modulus * numerator / denominator


CELL_WIDTH = 4
"""Numbers per cell of ``table_cells``: a corner's c_eq and the cell's three differences [-]."""


def table_cells(table):
    """The bilinear interpolation cells [N s/m] of a ``damping_table``, the form the compiled
    lookups read (``table_coefficient``, ``Hydraulic.lookup_table``).

    table : 2-D float array (speeds, openings) - c_eq on ``damping_table_grid`` [N s/m]
    Returns a float array of shape (speeds - 1, CELL_WIDTH * (openings - 1)): cell (i, j), in
    columns CELL_WIDTH j to CELL_WIDTH j + 3 of row i, holds the corner c = c[i, j], the step
    to the next opening d_k = c[i, j+1] - c[i, j], the step to the next speed
    d_v = c[i+1, j] - c[i, j] and the cross term d_vk = c[i+1, j+1] - c[i+1, j] - d_k, so that
    the bilinear interpolant at the cell's fractions (s, t) in speed and sqrt(opening) is
    c + t d_k + s (d_v + t d_vk): three multiply-adds on four neighbouring numbers, where the
    corners' form took four loads from two rows and eleven operations (1.18x the hydraulic
    table kernel's speed; docs/engine.md, "Speed"). Four numbers per cell where the table has
    one per point: 1000 KiB for the default 401 x 81 grid against its 254 KiB, held once per
    distinct damper of a batch.
    """
    t = np.asarray(table, dtype=float)
    if t.ndim != 2 or min(t.shape) < 2:
        raise ParameterError(f"table_cells: `table` has shape {t.shape}: give a damping_table, "
                             "a 2-D array with at least 2 speeds and 2 openings")
    corner = t[:-1, :-1]
    d_k = t[:-1, 1:] - corner
    d_v = t[1:, :-1] - corner
    d_vk = (t[1:, 1:] - t[1:, :-1]) - d_k
    cells = np.stack([corner, d_k, d_v, d_vk], axis=-1)
    return np.ascontiguousarray(cells.reshape(corner.shape[0], CELL_WIDTH * corner.shape[1]))


@numba.njit(cache=True, fastmath=False)
def table_coefficient(cells, max_speed, speed, opening):
    """Equivalent damping coefficient c_eq(|v|, k) [N s/m] from the ``table_cells`` of a
    ``damping_table``, interpolated bilinearly in (|v|, sqrt k) on the table's grid (index
    found in O(1), no transcendental function on the speed path: it runs in every
    Runge-Kutta stage).

    cells : 2-D float array - ``table_cells(damping_table(max_speed, ...))`` [N s/m]
    max_speed : float - the table's last speed [m/s]
    speed : float - damper velocity (its sign is ignored) [m/s]
    opening : float - bypass opening [-]

    Out of range, never an error (it runs inside compiled loops): the speed and the opening are
    clamped to the grid, so beyond ``max_speed`` c_eq is held and the force grows linearly. The
    caller detects |velocity| > max_speed and reports it.

    ``fastmath=False`` is explicit so that the lookup never inherits its caller's
    ``fastmath={"contract"}`` (numba passes a caller's flags to a callee that sets none), and
    its products fuse only where it says so (``_fused_multiply_add``): with contraction left to
    LLVM, which products it fuses depends on how the copy of the kernel it sits in was
    optimised, and a freshly compiled kernel and the same kernel loaded from the cache differed
    in the last bits.
    """
    return scaled_table_coefficient(cells, cells.shape[0] / max_speed, speed, opening)


@numba.njit(cache=True, fastmath=False)
def scaled_table_coefficient(cells, speed_scale, speed, opening):
    """``table_coefficient`` with the speed scale (speeds - 1) / max_speed [s/m] given, as the
    engine gives it from the damper's vector: no division per lookup (one per lane and
    Runge-Kutta stage cost as much as the rest of the lookup's arithmetic)."""
    column, weight = table_opening_terms(cells, opening)
    return table_coefficient_of_terms(cells, speed_scale, speed, column, weight)


@numba.njit(inline="always")
def table_opening_terms(cells, opening):
    """(column, t): the first column [-] of the ``table_cells`` cell at or below the
    ``opening``'s place on the sqrt k axis, a whole number as a float, and the weight t in
    [0, 1] of the next opening [-]; the opening [-] clamped to [0, 1] (a NaN one to 0). The
    part of the lookup that depends on the opening alone (its square root): a kernel computes
    it once per opening state of a step, in vector code (inlined, with its caller's fast-math
    flags)."""
    openings = cells.shape[1] // CELL_WIDTH + 1
    # the product rounded on its own, as a multiply-add of +0 (which LLVM keeps without the
    # no-signed-zeros flag): a caller's ``contract`` cannot fuse it into ``u - j``, so every
    # compilation gives the weight of the lookup's own arithmetic
    u = _fused_multiply_add(math.sqrt(min(max(0.0, opening), 1.0)), openings - 1.0, 0.0)
    j = min(int(u), openings - 2)
    return float(CELL_WIDTH * j), u - j


@numba.njit(inline="always")
def _table_speed_row(rows, speed_scale, speed):
    """(i, s): the row [-] of the ``rows`` speed rows of ``table_cells`` at or below the
    ``speed`` [m/s] (its sign ignored, scaled by ``speed_scale`` [s/m], clamped to the table)
    and its fraction s in [0, 1] to the next speed [-]. A NaN speed (a diverged run) gives
    the first row (numba's ``max(0.0, nan)`` is 0.0), so that no index leaves the table."""
    s = min(max(0.0, abs(speed) * speed_scale), float(rows))
    i = min(int(s), rows - 1)
    return i, s - i


@numba.njit(inline="always")
def _table_blend(s, weight, corner, d_k, d_v, d_vk):
    """The bilinear value c + t d_k + s (d_v + t d_vk) [N s/m] of one cell of ``table_cells``
    at its fractions ``s`` in speed and ``weight`` t in opening [-]."""
    fma = _fused_multiply_add
    return fma(s, fma(weight, d_vk, d_v), fma(weight, d_k, corner))


@numba.njit(cache=True, fastmath=False)
def table_coefficient_of_terms(cells, speed_scale, speed, column, weight):
    """c_eq [N s/m] from ``table_cells``, bilinear in (|v|, sqrt k), at the ``speed`` [m/s]
    (clamped to the table, scaled by ``speed_scale`` = (speeds - 1) / max_speed [s/m]) and the
    opening's ``table_opening_terms`` (``column``, ``weight``) [-]."""
    i, s = _table_speed_row(cells.shape[0], speed_scale, speed)
    # unsigned indices (never negative here): no wrap-around code for negative ones
    i0, j0 = np.uintp(i), np.uintp(column)
    return _table_blend(s, weight, cells[i0, j0], cells[i0, j0 + np.uintp(1)],
                        cells[i0, j0 + np.uintp(2)], cells[i0, j0 + np.uintp(3)])


@numba.njit(inline="always")
def table_cell_place(cells, speed_scale, speed, column):
    """The flat index [-] (C order, a whole number as a float) in ``table_cells`` of the first
    of the CELL_WIDTH numbers ``table_coefficient_of_terms`` reads at this ``speed`` [m/s]
    (scaled by ``speed_scale`` [s/m]) and the opening's ``column`` [-]: the part of the lookup
    before its loads, which a kernel computes in vector code and whose cells it gathers."""
    i = _table_speed_row(cells.shape[0], speed_scale, speed)[0]
    return float(i * cells.shape[1]) + column


@numba.njit(inline="always")
def table_coefficient_of_cell(cells, speed_scale, speed, weight, cell):
    """``table_coefficient_of_terms`` [N s/m] from the ``cell`` [N s/m] (its CELL_WIDTH numbers,
    read at ``table_cell_place``) at this ``speed`` [m/s] and opening ``weight`` [-], the same
    bits: the part of the lookup after its loads, in vector code."""
    s = _table_speed_row(cells.shape[0], speed_scale, speed)[1]
    return _table_blend(s, weight, cell[0], cell[1], cell[2], cell[3])


NEAR_LAMINAR_TOLERANCE = 1e-4
"""Largest relative error of the near-laminar series (``near_laminar_coefficient_kernel``)
against the exact valve solve, over |v| <= max_speed and every opening, for a damper to be
computed by it instead of its table (``near_laminar_error``) [-]."""

_TANH_SERIES = (1.0, 1.0 / 3.0, 2.0 / 15.0, 17.0 / 315.0)
"""|coefficients| of tanh(x) / x = 1 - x^2/3 + 2 x^4/15 - 17 x^6/315 + ... [-]."""


def _series_sums(diameter, kinematic_viscosity, max_flow_coefficient, critical_flow_number):
    """(s_0, s_1, s_2, s_3) = t_n g a^(2n+1) of one orifice of ``diameter`` [m], with
    g = Cq_max pi d^2 / 4 [m^2], a = 2 d / (nu lambda_crit) [s/m] and t_n the tanh series'
    coefficients: its flow is g u tanh(a u) = sum_n (-1)^n s_n u^(2n+2) (u the jet speed),
    s_n in [m^2 (s/m)^(2n+1)]. Plain arithmetic: runs on floats, arrays and in kernels."""
    area = max_flow_coefficient * 0.25 * math.pi * diameter**2
    rate = 2.0 * diameter / (kinematic_viscosity * critical_flow_number)
    return (_TANH_SERIES[0] * area * rate, _TANH_SERIES[1] * area * rate**3,
            _TANH_SERIES[2] * area * rate**5, _TANH_SERIES[3] * area * rate**7)


def _fused_multiply_add(a, b, c):
    """a b + c: in Python (floats, arrays) as written; compiled, one fused multiply-add
    (``_compiled_fused_multiply_add``), rounded once. Fused explicitly, the same in every
    compilation, where a ``contract`` flag leaves which products fuse to LLVM (see
    ``near_laminar_coefficient_kernel``)."""
    return a * b + c


@intrinsic
def _llvm_fma(typing_context, a, b, c):
    def codegen(context, builder, signature, arguments):
        return builder.fma(*[context.cast(builder, x, t, types.float64)
                             for x, t in zip(arguments, signature.args)])
    return types.float64(a, b, c), codegen


@overload(_fused_multiply_add)
def _compiled_fused_multiply_add(a, b, c):
    if all(isinstance(x, types.Float) for x in (a, b, c)):
        return lambda a, b, c: _llvm_fma(a, b, c)
    return None


def _compiled_as_written(function):
    """Decorator: ``function`` (arithmetic only, written for floats and arrays) compiles as
    written where compiled code calls it, inlined at numba's IR level (an ``overload`` of
    itself), so one definition serves Python, arrays and kernels, and none is cached on its
    own (see ``near_laminar_coefficient_kernel``)."""
    @functools.wraps(function)  # the overload's signature is the function's
    def typing(*arguments):
        return function
    overload(function, inline="always")(typing)
    return function


@_compiled_as_written
def near_laminar_opening_terms(opening, active_area, density, leakage_fraction,
                               valve_0, valve_1, valve_2, valve_3,
                               bypass_0, bypass_1, bypass_2, bypass_3):
    """(q0, q1, q2, q3): the coefficients of c_eq = q0 + q1 s + q2 s^2 + q3 s^3 in the speed
    s = |v|, the parallel valves' near-laminar series at the bypass ``opening`` k
    [N s/m, N s^2/m^2, N s^3/m^3, N s^4/m^4]: the part of ``_near_laminar_coefficient`` that
    depends on the opening alone (a kernel computes it once per opening state of a step, not
    once per Runge-Kutta stage). Arithmetic only, on floats and arrays alike.

    With u the jet speed and w = u^2 = 2 dp / rho, the valves pass
    Q = S_0 w - S_1 w^2 + S_2 w^3 - S_3 w^4 + ..., S_n = valve_n + bypass_n r^(2n+3), where
    valve_n, bypass_n are ``_series_sums`` of the damping orifice and of the full-open bypass
    and r = d_b(k) / d_b the bypass diameter ratio. The series reverted for w at Q = A |v| to
    fourth order, y = Q / S_0, b_n = S_n / S_0:
    w = y (1 + b_1 y + (2 b_1^2 - b_2) y^2 + (5 b_1^3 - 5 b_1 b_2 + b_3) y^3), and
    F = A rho w / 2, written as the cubic in s (y = s A / S_0), whose chain from a stage's
    speed to its force is s^2 and two multiply-adds side by side, not a Horner chain through y.
    opening : float - bypass opening k, from 0 (closed) to 1 [-]
    active_area : float - actuator area A [m^2]; density : float - oil density [kg/m^3]
    leakage_fraction : float - bypass area fraction open at k = 0 [-]
    valve_n, bypass_n : float - the sums s_n [m^2 (s/m)^(2n+1)]
    """
    fma = _fused_multiply_add
    w = fma(1.0 - leakage_fraction, opening, leakage_fraction)
    r3 = w * np.sqrt(w)
    r5 = r3 * w
    r7 = r5 * w
    inverse = 1.0 / fma(bypass_0, r3, valve_0)
    b1 = fma(bypass_1, r5, valve_1) * inverse
    b2 = fma(bypass_2, r7, valve_2) * inverse
    b3 = fma(bypass_3 * r7, w, valve_3) * inverse
    scale = active_area * inverse  # y / s [m/s]
    q0 = 0.5 * density * active_area * scale
    q1 = q0 * b1 * scale
    q2 = q0 * fma(2.0 * b1, b1, -b2) * scale * scale
    q3 = q0 * fma(b1, fma(5.0 * b1, b1, -5.0 * b2), b3) * scale * scale * scale
    return q0, q1, q2, q3


@_compiled_as_written
def near_laminar_cubic(speed, q0, q1, q2, q3):
    """c_eq = q0 + q1 s + q2 s^2 + q3 s^3 [N s/m] at the speed s = |``speed``| [m/s], from the
    ``near_laminar_opening_terms`` of an opening."""
    fma = _fused_multiply_add
    s = np.abs(speed)
    return fma(s * s, fma(q3, s, q2), fma(q1, s, q0))


def _near_laminar_coefficient(speed, opening, active_area, density, leakage_fraction,
                              valve_0, valve_1, valve_2, valve_3,
                              bypass_0, bypass_1, bypass_2, bypass_3):
    """c_eq = F / |v| [N s/m] of the parallel valves from the tanh law's series about the
    laminar limit (``near_laminar_opening_terms``, then ``near_laminar_cubic``): arithmetic
    only, on floats and arrays alike, and in compiled loops
    (``near_laminar_coefficient_kernel``) as vector code. At v = 0 it is the laminar
    A^2 / (G_d + G_b) exactly; its error grows with the speed (near_laminar_error measures it).
    speed : float - damper speed |v| (its sign is ignored) [m/s]; the other arguments as in
    ``near_laminar_opening_terms``
    """
    q0, q1, q2, q3 = near_laminar_opening_terms(
        opening, active_area, density, leakage_fraction, valve_0, valve_1, valve_2, valve_3,
        bypass_0, bypass_1, bypass_2, bypass_3)
    return near_laminar_cubic(speed, q0, q1, q2, q3)


# The series and its two parts (``_compiled_as_written``) are inlined into a kernel at numba's
# IR level, not cached as functions of their own: when the series had been run on its own
# first, and cached, every hydraulic kernel compiled after it ran 3.8x slower, with the same
# bits (most likely it linked the cached copy and called it from a lane loop that then stayed
# scalar; docs/engine.md, "Caching"). Inlined, they take their caller's fast-math flags, and
# with them ``contract``, which lets LLVM fuse a product into a sum differently in different
# compilations; every product that feeds a sum here is an explicit ``_fused_multiply_add``,
# so there is nothing left for it to fuse and the bits are the same in every compilation
# (another block size, a worker's copy).
near_laminar_coefficient_kernel = numba.njit(inline="always")(_near_laminar_coefficient)


def near_laminar_sums(damping_valve_diameter, bypass_diameter, kinematic_viscosity,
                      max_flow_coefficient, critical_flow_number):
    """The eight sums of ``near_laminar_coefficient_kernel`` (damping valve's s_0..s_3, then the
    full-open bypass's) as a list [m^2 (s/m)^(2n+1)]; arguments as in
    ``parallel_valve_pressure_drop`` [m], [m], [m^2/s], [-], [-] (floats or arrays)."""
    fluid = (kinematic_viscosity, max_flow_coefficient, critical_flow_number)
    return [*_series_sums(damping_valve_diameter, *fluid), *_series_sums(bypass_diameter, *fluid)]


def near_laminar_error(max_speed, active_area, damping_valve_diameter, bypass_diameter,
                       density=DAMPER_OIL_DENSITY,
                       kinematic_viscosity=DAMPER_OIL_KINEMATIC_VISCOSITY,
                       max_flow_coefficient=MAX_FLOW_COEFFICIENT,
                       critical_flow_number=CRITICAL_FLOW_NUMBER, leakage_fraction=0.0):
    """Largest relative error [-] of the near-laminar series' force against the exact valve
    solve (``hydraulic_damper_force``) for one damper, over 40 speeds up to ``max_speed`` and
    the table's 81 openings (uniform in sqrt k). The error is zero at v = 0 and grows with the
    speed (the series' remainder, ~ (a u)^8), so the grid's last speed bounds it; between its
    openings it varies smoothly (tests: random points stay within 1 % of the grid's value).

    Arguments as in ``damping_table`` (one damper, scalars) [m/s], [m^2], [m], [m], [kg/m^3],
    [m^2/s], [-], [-], [-].
    """
    speeds, openings = damping_table_grid(max_speed, 41, 81)
    speeds, openings = speeds[1:, None], openings[None, :]
    geometry = (active_area, damping_valve_diameter, bypass_diameter)
    fluid = (density, kinematic_viscosity, max_flow_coefficient, critical_flow_number)
    exact = hydraulic_damper_force(speeds, *geometry, openings, *fluid,
                                   leakage_fraction=leakage_fraction)
    series = speeds * _near_laminar_coefficient(
        speeds, openings, active_area, density, leakage_fraction,
        *near_laminar_sums(damping_valve_diameter, bypass_diameter, *fluid[1:]))
    return float(np.max(np.abs(series / exact - 1.0)))


@numba.njit(cache=True)
def table_force(cells, max_speed, velocity, opening):
    """Damper force [N] resisting the motion, F = v c_eq(|v|, k), from the ``table_cells`` of a
    ``damping_table`` (see ``table_coefficient`` for the arguments and the out-of-range
    rule)."""
    return velocity * table_coefficient(cells, max_speed, velocity, opening)


# ---------------------------------------------------------------- elementwise ufuncs


@numba.vectorize(cache=True)
def _flow_number_ufunc(pressure_drop, diameter, density, viscosity):
    return flow_number_kernel(pressure_drop, diameter, density, viscosity)


@numba.vectorize(cache=True)
def _flow_coefficient_ufunc(number, coefficient, critical):
    return flow_coefficient_kernel(number, coefficient, critical)


@numba.vectorize(cache=True)
def _orifice_flow_ufunc(pressure_drop, diameter, density, viscosity, coefficient, critical):
    return orifice_flow_kernel(pressure_drop, diameter, density, viscosity, coefficient, critical)


@numba.vectorize(cache=True)
def _size_orifice_ufunc(flow_rate, pressure_drop, density, viscosity, coefficient, critical):
    return size_orifice_kernel(flow_rate, pressure_drop, density, viscosity, coefficient, critical)


@numba.vectorize(cache=True)
def _pressure_drop_ufunc(flow_rate, valve, bypass, opening, leakage, density, viscosity,
                         coefficient, critical):
    return parallel_valve_pressure_drop_kernel(flow_rate, valve, bypass, opening, leakage,
                                               density, viscosity, coefficient, critical)


@numba.vectorize(cache=True)
def _damper_force_ufunc(velocity, area, valve, bypass, opening, leakage, density, viscosity,
                        coefficient, critical):
    return hydraulic_damper_force_kernel(velocity, area, valve, bypass, opening, leakage,
                                         density, viscosity, coefficient, critical)


@numba.vectorize(cache=True)
def _bulk_modulus_ufunc(pressure, liquid, air, atmospheric, index):
    return effective_bulk_modulus_kernel(pressure, liquid, air, atmospheric, index)


# ---------------------------------------------------------------- validated vectorised API


def _fluid(owner, density, kinematic_viscosity, max_flow_coefficient, critical_flow_number):
    """Validate the fluid and flow-law parameters shared by every orifice function."""
    return (check_number(owner, "density", density, "positive", "kg/m^3",
                         "damper oil is 850-880 kg/m^3"),
            check_number(owner, "kinematic_viscosity", kinematic_viscosity, "positive", "m^2/s",
                         "damper oil is 1e-5 to 6e-5 m^2/s (10-60 cSt)"),
            check_number(owner, "max_flow_coefficient", max_flow_coefficient, "positive", "",
                         "a sharp-edged orifice has about 0.7"),
            check_number(owner, "critical_flow_number", critical_flow_number, "positive", "",
                         "Amesim's default is 1000; 1e6 makes the valve laminar"))


def annulus_area(piston_diameter, rod_diameter):
    """Active (annulus) area pi/4 (D^2 - d^2) of a single-rod actuator [m^2].

    piston_diameter : float or array_like - piston (bore) diameter D [m]
    rod_diameter : float or array_like - piston rod diameter d, smaller than D [m]
    """
    owner = "annulus_area"
    piston = check_number(owner, "piston_diameter", piston_diameter, "positive", "m")
    rod = check_number(owner, "rod_diameter", rod_diameter, "non_negative", "m")
    if np.any(np.asarray(rod) >= piston):
        raise ParameterError(
            f"{owner}: `rod_diameter`={rod_diameter!r} m must be smaller than "
            f"`piston_diameter`={piston_diameter!r} m: check the two are not swapped and in m")
    return 0.25 * np.pi * (piston**2 - rod**2)


def flow_number(pressure_drop, hydraulic_diameter, density=DAMPER_OIL_DENSITY,
                kinematic_viscosity=DAMPER_OIL_KINEMATIC_VISCOSITY):
    """Flow number lambda = (d_h / nu) sqrt(2 |dp| / rho), a Reynolds number on the jet speed [-].

    pressure_drop : float or array_like - pressure drop across the orifice [Pa]
    hydraulic_diameter : float or array_like - hydraulic diameter d_h [m]
    density : float or array_like - oil density rho [kg/m^3]
    kinematic_viscosity : float or array_like - oil kinematic viscosity nu [m^2/s]
    """
    owner = "flow_number"
    density, kinematic_viscosity, _, _ = _fluid(owner, density, kinematic_viscosity, 1.0, 1.0)
    return _flow_number_ufunc(check_number(owner, "pressure_drop", pressure_drop, "finite", "Pa"),
                              check_number(owner, "hydraulic_diameter", hydraulic_diameter,
                                           "positive", "m"), density, kinematic_viscosity)


def flow_coefficient(flow_number, max_flow_coefficient=MAX_FLOW_COEFFICIENT,
                     critical_flow_number=CRITICAL_FLOW_NUMBER):
    """Flow coefficient Cq = Cq_max tanh(2 lambda / lambda_crit) [-].

    flow_number : float or array_like - flow number lambda, >= 0 [-]
    max_flow_coefficient : float or array_like - turbulent limit Cq_max [-]
    critical_flow_number : float or array_like - laminar/turbulent transition lambda_crit [-]
    """
    owner = "flow_coefficient"
    _, _, max_flow_coefficient, critical_flow_number = _fluid(
        owner, 1.0, 1.0, max_flow_coefficient, critical_flow_number)
    number = check_number(owner, "flow_number", flow_number, "non_negative", "")
    return _flow_coefficient_ufunc(number, max_flow_coefficient, critical_flow_number)


def orifice_flow(pressure_drop, diameter, density=DAMPER_OIL_DENSITY,
                 kinematic_viscosity=DAMPER_OIL_KINEMATIC_VISCOSITY,
                 max_flow_coefficient=MAX_FLOW_COEFFICIENT,
                 critical_flow_number=CRITICAL_FLOW_NUMBER):
    """Signed volume flow through a round orifice [m^3/s], smooth and odd in the pressure drop.

    pressure_drop : float or array_like - upstream minus downstream pressure [Pa]
    diameter : float or array_like - orifice diameter (also its hydraulic diameter) [m]
    density : float or array_like - oil density [kg/m^3]
    kinematic_viscosity : float or array_like - oil kinematic viscosity [m^2/s]
    max_flow_coefficient : float or array_like - turbulent flow coefficient Cq_max [-]
    critical_flow_number : float or array_like - transition flow number lambda_crit [-]
    """
    owner = "orifice_flow"
    fluid = _fluid(owner, density, kinematic_viscosity, max_flow_coefficient,
                   critical_flow_number)
    return _orifice_flow_ufunc(check_number(owner, "pressure_drop", pressure_drop, "finite", "Pa"),
                               check_number(owner, "diameter", diameter, "positive", "m"), *fluid)


def laminar_conductance(diameter, density=DAMPER_OIL_DENSITY,
                        kinematic_viscosity=DAMPER_OIL_KINEMATIC_VISCOSITY,
                        max_flow_coefficient=MAX_FLOW_COEFFICIENT,
                        critical_flow_number=CRITICAL_FLOW_NUMBER):
    """Small-pressure-drop slope dQ/d(dp) of ``orifice_flow`` [m^3/(s Pa)].

    G = Cq_max (2 / lambda_crit) (d / nu) (2 / rho) (pi d^2 / 4), from tanh(x) ~ x.
    diameter : float or array_like - orifice diameter [m]
    density, kinematic_viscosity, max_flow_coefficient, critical_flow_number : as in
        ``orifice_flow`` [kg/m^3], [m^2/s], [-], [-]
    """
    owner = "laminar_conductance"
    rho, nu, cq, critical = _fluid(owner, density, kinematic_viscosity, max_flow_coefficient,
                                   critical_flow_number)
    diameter = check_number(owner, "diameter", diameter, "non_negative", "m")
    return cq * (2.0 / critical) * (diameter / nu) * (2.0 / rho) * 0.25 * np.pi * diameter**2


def size_orifice(flow_rate, pressure_drop, density=DAMPER_OIL_DENSITY,
                 kinematic_viscosity=DAMPER_OIL_KINEMATIC_VISCOSITY,
                 max_flow_coefficient=MAX_FLOW_COEFFICIENT,
                 critical_flow_number=CRITICAL_FLOW_NUMBER, rule="consistent"):
    """Orifice diameter [m] from a characteristic flow rate and pressure drop.

    rule "consistent": the full flow-number law passes through (dp_c, Q_c) (a bracketed root,
    monotone in d). Rule "turbulent": A_o = Q_c / (Cq_max sqrt(2 dp_c / rho)), which coincides
    with it only when the point is deep turbulent. Which one Amesim uses is not documented; the
    seed's observation (linear only with lambda_crit = 1e6) fits "consistent".
    flow_rate : float or array_like - characteristic flow rate Q_c [m^3/s]
    pressure_drop : float or array_like - characteristic pressure drop dp_c [Pa]
    density, kinematic_viscosity, max_flow_coefficient, critical_flow_number : as in
        ``orifice_flow`` [kg/m^3], [m^2/s], [-], [-]
    rule : str - "consistent" or "turbulent" [-]
    """
    owner = "size_orifice"
    rule = check_choice(owner, "rule", rule, ("consistent", "turbulent"))
    fluid = _fluid(owner, density, kinematic_viscosity, max_flow_coefficient,
                   critical_flow_number)
    flow = check_number(owner, "flow_rate", flow_rate, "positive", "m^3/s",
                        "give the magnitude, e.g. active area x characteristic speed")
    drop = check_number(owner, "pressure_drop", pressure_drop, "positive", "Pa",
                        "e.g. characteristic force / active area")
    if rule == "turbulent":
        area = flow / (fluid[2] * np.sqrt(2.0 * drop / fluid[0]))
        return np.sqrt(4.0 * area / np.pi)
    return _size_orifice_ufunc(flow, drop, *fluid)


def size_bypass(flow_rate, pressure_drop, density=DAMPER_OIL_DENSITY,
                kinematic_viscosity=DAMPER_OIL_KINEMATIC_VISCOSITY,
                max_flow_coefficient=MAX_FLOW_COEFFICIENT,
                critical_flow_number=CRITICAL_FLOW_NUMBER,
                pressure_fraction=BYPASS_PRESSURE_FRACTION):
    """Full-open bypass diameter [m]: passes ``flow_rate`` at ``pressure_fraction`` x
    ``pressure_drop`` (consistent sizing), so k = 1 leaves almost no damping.

    flow_rate : float or array_like - damping valve's characteristic flow rate [m^3/s]
    pressure_drop : float or array_like - damping valve's characteristic pressure drop [Pa]
    density, kinematic_viscosity, max_flow_coefficient, critical_flow_number : as in
        ``orifice_flow`` [kg/m^3], [m^2/s], [-], [-]
    pressure_fraction : float or array_like - bypass pressure drop over ``pressure_drop`` [-]
    """
    fraction = check_number("size_bypass", "pressure_fraction", pressure_fraction, "positive",
                            "", "0.01 leaves about 1 % of the closed damping")
    return size_orifice(flow_rate, fraction * check_number(
        "size_bypass", "pressure_drop", pressure_drop, "positive", "Pa"), density,
        kinematic_viscosity, max_flow_coefficient, critical_flow_number)


def _valves(owner, damping_valve_diameter, bypass_diameter, opening, leakage_fraction):
    """Validate the valve geometry shared by the parallel-valve functions."""
    return (check_number(owner, "damping_valve_diameter", damping_valve_diameter, "positive", "m",
                         "size it with size_orifice"),
            check_number(owner, "bypass_diameter", bypass_diameter, "non_negative", "m",
                         "size it with size_bypass; 0 means no bypass"),
            check_number(owner, "opening", opening, "fraction", "",
                         "0 is the bypass closed, 1 fully open"),
            check_number(owner, "leakage_fraction", leakage_fraction, "fraction", "",
                         "bypass area fraction left open at opening 0"))


def parallel_valve_pressure_drop(flow_rate, damping_valve_diameter, bypass_diameter, opening,
                                 density=DAMPER_OIL_DENSITY,
                                 kinematic_viscosity=DAMPER_OIL_KINEMATIC_VISCOSITY,
                                 max_flow_coefficient=MAX_FLOW_COEFFICIENT,
                                 critical_flow_number=CRITICAL_FLOW_NUMBER,
                                 leakage_fraction=0.0):
    """Signed pressure drop [Pa] that drives ``flow_rate`` through the damping valve and the
    bypass in parallel: Q_d(dp) + Q_b(dp, k) = Q (relative tolerance ~1e-13).

    flow_rate : float or array_like - total flow through the two valves [m^3/s]
    damping_valve_diameter : float or array_like - damping orifice diameter [m]
    bypass_diameter : float or array_like - full-open bypass orifice diameter [m]
    opening : float or array_like - bypass opening k in [0, 1], scales its area [-]
    density, kinematic_viscosity, max_flow_coefficient, critical_flow_number : as in
        ``orifice_flow``, shared by both valves [kg/m^3], [m^2/s], [-], [-]
    leakage_fraction : float or array_like - bypass area fraction open at k = 0 [-]
    """
    owner = "parallel_valve_pressure_drop"
    valve, bypass, opening, leakage = _valves(owner, damping_valve_diameter, bypass_diameter,
                                              opening, leakage_fraction)
    fluid = _fluid(owner, density, kinematic_viscosity, max_flow_coefficient,
                   critical_flow_number)
    return _pressure_drop_ufunc(check_number(owner, "flow_rate", flow_rate, "finite", "m^3/s"),
                                valve, bypass, opening, leakage, *fluid)


def hydraulic_damper_force(velocity, active_area, damping_valve_diameter, bypass_diameter,
                           opening, density=DAMPER_OIL_DENSITY,
                           kinematic_viscosity=DAMPER_OIL_KINEMATIC_VISCOSITY,
                           max_flow_coefficient=MAX_FLOW_COEFFICIENT,
                           critical_flow_number=CRITICAL_FLOW_NUMBER, leakage_fraction=0.0):
    """Force resisting the motion [N], F = A dp(A v), with the sign of the velocity.

    velocity : float or array_like - damper (suspension) velocity, positive in extension [m/s]
    active_area : float or array_like - actuator active area A, see ``annulus_area`` [m^2]
    damping_valve_diameter, bypass_diameter, opening, leakage_fraction : as in
        ``parallel_valve_pressure_drop`` [m], [m], [-], [-]
    density, kinematic_viscosity, max_flow_coefficient, critical_flow_number : as in
        ``orifice_flow`` [kg/m^3], [m^2/s], [-], [-]
    """
    owner = "hydraulic_damper_force"
    valves = _valves(owner, damping_valve_diameter, bypass_diameter, opening, leakage_fraction)
    fluid = _fluid(owner, density, kinematic_viscosity, max_flow_coefficient,
                   critical_flow_number)
    return _damper_force_ufunc(check_number(owner, "velocity", velocity, "finite", "m/s"),
                               check_number(owner, "active_area", active_area, "positive", "m^2"),
                               *valves, *fluid)


def equivalent_damping_coefficient(velocity, active_area, damping_valve_diameter,
                                   bypass_diameter, opening, density=DAMPER_OIL_DENSITY,
                                   kinematic_viscosity=DAMPER_OIL_KINEMATIC_VISCOSITY,
                                   max_flow_coefficient=MAX_FLOW_COEFFICIENT,
                                   critical_flow_number=CRITICAL_FLOW_NUMBER,
                                   leakage_fraction=0.0):
    """Equivalent linear coefficient c_eq = F(v) / v [N s/m]; at v = 0 its limit
    A^2 / (G_d + G_b(k)) from the laminar conductances.

    Parameters as in ``hydraulic_damper_force`` [m/s], [m^2], [m], [m], [-], [kg/m^3], [m^2/s],
    [-], [-], [-].
    """
    force = hydraulic_damper_force(velocity, active_area, damping_valve_diameter,
                                   bypass_diameter, opening, density, kinematic_viscosity,
                                   max_flow_coefficient, critical_flow_number, leakage_fraction)
    fluid = (density, kinematic_viscosity, max_flow_coefficient, critical_flow_number)
    conductance = (laminar_conductance(damping_valve_diameter, *fluid) + laminar_conductance(
        _bypass_diameter_at(bypass_diameter, opening, leakage_fraction), *fluid))
    velocity = np.asarray(velocity, dtype=float)
    moving = velocity != 0.0
    ratio = np.divide(force, velocity, out=np.zeros(np.broadcast(force, velocity).shape),
                      where=moving)
    return np.where(moving, ratio, np.asarray(active_area) ** 2 / conductance)[()]


TABLE_SPEED_POINTS = 401
"""Speeds of the engine's hydraulic tables (``damping_table``'s default) [-]."""


def damping_table_grid(max_speed, speed_points=TABLE_SPEED_POINTS, opening_points=81):
    """Grid of ``damping_table``: speeds uniform in [0, max_speed], openings uniform in
    sqrt(k), i.e. clustered near k = 0 where c_eq falls fastest.

    max_speed : float - last speed of the table [m/s]
    speed_points : int - number of speeds, >= 2 [-]
    opening_points : int - number of openings, >= 2 [-]
    Returns (speeds [m/s], openings [-]) as 1-D float arrays.
    """
    owner = "damping_table_grid"
    max_speed = check_number(owner, "max_speed", max_speed, "positive", "m/s",
                             "cover the largest suspension speed expected, e.g. 5 m/s")
    for name, points in (("speed_points", speed_points), ("opening_points", opening_points)):
        if not isinstance(points, (int, np.integer)) or points < 2:
            raise ParameterError(f"{owner}: `{name}`={points!r} must be an integer >= 2: "
                                 "e.g. 401 speeds and 81 openings")
    return (np.linspace(0.0, max_speed, speed_points),
            np.linspace(0.0, 1.0, opening_points) ** 2)


def damping_table(max_speed, active_area, damping_valve_diameter, bypass_diameter,
                  density=DAMPER_OIL_DENSITY, kinematic_viscosity=DAMPER_OIL_KINEMATIC_VISCOSITY,
                  max_flow_coefficient=MAX_FLOW_COEFFICIENT,
                  critical_flow_number=CRITICAL_FLOW_NUMBER, leakage_fraction=0.0,
                  speed_points=TABLE_SPEED_POINTS, opening_points=81):
    """Exact c_eq [N s/m] on ``damping_table_grid``, for ``table_coefficient`` in loops (through
    its ``table_cells``).

    c_eq is even in v and flat at v = 0, and smooth in sqrt(k). On the seed damper (max_speed
    5 m/s, 401 x 81 points) the interpolated force is within 0.6 % of the exact one everywhere
    and within 0.15 % for 99 % of random points (see the tests).
    max_speed, speed_points, opening_points : as in ``damping_table_grid`` [m/s], [-], [-]
    active_area, damping_valve_diameter, bypass_diameter, density, kinematic_viscosity,
        max_flow_coefficient, critical_flow_number, leakage_fraction : one damper, scalars, as
        in ``hydraulic_damper_force`` [m^2], [m], [m], [kg/m^3], [m^2/s], [-], [-], [-]
    Returns a float array of shape (speed_points, opening_points).
    """
    speeds, openings = damping_table_grid(max_speed, speed_points, opening_points)
    scalars = dict(active_area=active_area, damping_valve_diameter=damping_valve_diameter,
                   bypass_diameter=bypass_diameter, density=density,
                   kinematic_viscosity=kinematic_viscosity,
                   max_flow_coefficient=max_flow_coefficient,
                   critical_flow_number=critical_flow_number, leakage_fraction=leakage_fraction)
    arrays = [name for name, value in scalars.items() if np.ndim(value) != 0]
    if arrays:
        raise ParameterError(f"damping_table: `{arrays[0]}` is an array: a table holds one "
                             "damper, give scalars and build one table per case")
    return equivalent_damping_coefficient(speeds[:, None], opening=openings[None, :], **scalars)


def effective_bulk_modulus(pressure, liquid_bulk_modulus, air_fraction,
                           atmospheric_pressure=101325.0, polytropic_index=1.4):
    """Effective bulk modulus [Pa] of oil with entrained air (Simscape form).

    E = E_l [1 + a (p_a / (p_a + p))^(1/n)] / [1 + a p_a^(1/n) E_l / (n (p_a + p)^((n+1)/n))]
    pressure : float or array_like - gauge pressure p, above -atmospheric_pressure [Pa]
    liquid_bulk_modulus : float or array_like - pure-oil bulk modulus E_l (~1.5e9) [Pa]
    air_fraction : float or array_like - entrained air volume fraction a at p_a [-]
    atmospheric_pressure : float or array_like - atmospheric pressure p_a [Pa]
    polytropic_index : float or array_like - polytropic index n of the air (1 to 1.4) [-]
    """
    owner = "effective_bulk_modulus"
    atmospheric = check_number(owner, "atmospheric_pressure", atmospheric_pressure, "positive",
                               "Pa")
    pressure = check_number(owner, "pressure", pressure, "finite", "Pa")
    if np.any(np.asarray(pressure) <= -atmospheric):
        raise ParameterError(f"{owner}: `pressure`={float(np.min(pressure))!r} Pa must be above "
                             f"-atmospheric_pressure={-atmospheric!r} Pa: it is a gauge pressure")
    return _bulk_modulus_ufunc(
        pressure, check_number(owner, "liquid_bulk_modulus", liquid_bulk_modulus, "positive",
                               "Pa", "mineral oil is about 1.5e9 Pa"),
        check_number(owner, "air_fraction", air_fraction, "fraction", ""), atmospheric,
        check_number(owner, "polytropic_index", polytropic_index, "positive", "",
                     "1 isothermal, 1.4 adiabatic"))
