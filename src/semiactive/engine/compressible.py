"""Stiff-safe integration of the hydraulic damper with compressible chambers.

Model (``chambers.ChamberModel`` on a ``dampers.Hydraulic``): a double-acting through-rod
actuator, the seed's annulus area A on both sides, chamber 1 compressed in extension::

    z_def = x - y,  v = x' - y'                     (positive = extension)
    V1 = V0 - A z_def,            V2 = V0 + A z_def
    Q12 = Q_d(p1 - p2) + Q_b(p1 - p2, k)            (flow-number law of each valve)
    dp1/dt = beta(p1) / V1 (A v - w1 Q12),   dp2/dt = beta(p2) / V2 (w2 Q12 - A v)
    force on the body  F = -A (p1 - p2)

beta is ``hydraulics.effective_bulk_modulus`` at the gauge pressure (absolute - atmospheric).
The valves pass a MASS flow rho_up Q12 (Q12 from the flow-number law, rho_up the density of the
upstream chamber): w_i = rho_up / rho_i is 1 for the upstream chamber and exp(int dp / beta) > 1
for the downstream one, where the oil has expanded. The oil mass rho(p1) V1 + rho(p2) V2 is then
conserved exactly. (The common volumetric form, w1 = w2 = 1, loses mass at the rate
(rho1 - rho2) Q12 ~ rho (p1 - p2) Q12 / beta, i.e. in proportion to the dissipated power: the
mean pressure drifts down by about (dissipated energy) / (2 V0) whatever beta is, -210 bar
after the seed's 10 s chirp with 570 cm^3 chambers.) w_i -> 1 as beta -> infinity.

In the quasi-static limit (beta -> infinity) A v = Q12(p1 - p2), so p1 - p2 = dp(A v) and
F = -Hydraulic.force(v): the model tends to ``engine.reference``. Mechanics, road breakpoints
(with the ideal-step impulse c2 dz / m2 on the wheel), the control (any law: event location
or sampling, sensing, delay) and the bypass opening with its first-order lag (a state;
time_constant 0 makes it jump with the demand) come from the loop the reference solver uses
(``engine.segments``).

State s = [x, x', y, y', k, p1, p2] (SI, absolute pressures). The pressure modes are stiff
(relaxation rate 2 beta (G_d + G_b) / V0: ~3e4 1/s with the bypass closed on the seed damper
and its 57 cm^3 chambers, 100 times more with it open), so the integrator is scipy's Radau
(implicit, L-stable, order 5) with the analytic Jacobian below. Both chambers start at the
precharge pressure.

Reported, not raised: a chamber pressure below ``minimum_pressure`` (cavitation risk, with the
precharge that would avoid it), flagged non-physical below vacuum (the model has no cavitation:
with pure liquid the pressure simply goes negative). Raised (``SimulationError``): the piston
reaching the end of a chamber (|z_def| near chamber_volume / A), where the model has no meaning.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numba
import numpy as np

from ..exceptions import SimulationError
from ..hydraulics import (
    _bypass_diameter_at_kernel,
    effective_bulk_modulus_kernel,
    orifice_flow_kernel,
)
from ..signals import SIGNAL_INDEX
from .batch import RunPlan
from .reference import sample_signals
from .segments import CaseControl, evaluate_segments, integrate

SOLVER_NAME = "Radau (compressible chambers)"

RTOL = 1e-8
"""Relative tolerance of the Radau integration [-]."""
ATOL_MECHANICS = 1e-12
"""Absolute tolerance of displacements [m], velocities [m/s] and the opening [-]."""
ATOL_PRESSURE = 1e-3
"""Absolute tolerance of the chamber pressures [Pa]."""
END_OF_STROKE_FRACTION = 0.01
"""A chamber whose volume falls to this fraction of ``chamber_volume`` ends the run: the piston
has reached the end of its stroke [-]."""
PRESSURE_FLOOR = 1.0
"""Smallest absolute pressure at which the bulk modulus is evaluated (below vacuum it is not
defined with entrained air) [Pa]."""

_STATES = 7
_GAUSS_NODES, _GAUSS_WEIGHTS = np.polynomial.legendre.leggauss(8)
_OPENING, _P1, _P2 = 4, 5, 6

# indices into the parameter vector of the compiled right-hand side
(_M1, _M2, _K1, _K2, _C2, _AREA, _VALVE, _BYPASS, _LEAKAGE, _RHO, _NU, _CQ, _CRITICAL,
 _VOLUME, _LIQUID, _AIR, _ATMOSPHERIC, _INDEX, _TAU) = range(19)


# ---------------------------------------------------------------- compiled physics


@numba.njit(cache=True)
def orifice_conductance_kernel(pressure_drop, diameter, density, kinematic_viscosity,
                               max_flow_coefficient, critical_flow_number):
    """Slope dQ/d(dp) [m^3/(s Pa)] of ``hydraulics.orifice_flow_kernel`` at ``pressure_drop``
    [Pa] (diameter [m], density [kg/m^3], kinematic_viscosity [m^2/s], Cq_max [-],
    lambda_crit [-]); the laminar conductance at dp = 0.

    With u = sqrt(2 |dp| / rho), a = 2 d / (nu lambda_crit):
    dQ/d(dp) = Cq_max (pi d^2 / 4) [tanh(a u) / u + a sech^2(a u)] / rho.
    """
    speed = math.sqrt(2.0 * abs(pressure_drop) / density)
    rate = 2.0 * diameter / (kinematic_viscosity * critical_flow_number)
    x = rate * speed
    tanh_over_speed = rate if speed == 0.0 else math.tanh(x) / speed
    sech2 = 1.0 - math.tanh(x) ** 2
    return (max_flow_coefficient * 0.25 * math.pi * diameter**2
            * (tanh_over_speed + rate * sech2) / density)


@numba.njit(cache=True)
def orifice_area_sensitivity_kernel(pressure_drop, diameter, density, kinematic_viscosity,
                                    max_flow_coefficient, critical_flow_number):
    """Slope dQ/dA_o [m/s] of the orifice flow with respect to its area at fixed pressure drop
    (the diameter follows the area, d = sqrt(4 A_o / pi)); arguments as in
    ``orifice_conductance_kernel``.

    dQ/dA_o = sign(dp) Cq_max u [tanh(a u) + (a u / 2) sech^2(a u)].
    """
    speed = math.sqrt(2.0 * abs(pressure_drop) / density)
    x = 2.0 * diameter / (kinematic_viscosity * critical_flow_number) * speed
    t = math.tanh(x)
    return math.copysign(max_flow_coefficient * speed * (t + 0.5 * x * (1.0 - t * t)),
                         pressure_drop)


@numba.njit(cache=True)
def _bulk_modulus(absolute_pressure, p):
    """Effective bulk modulus [Pa] at an absolute pressure [Pa] (floored at PRESSURE_FLOOR)."""
    return effective_bulk_modulus_kernel(
        max(absolute_pressure, PRESSURE_FLOOR) - p[_ATMOSPHERIC], p[_LIQUID], p[_AIR],
        p[_ATMOSPHERIC], p[_INDEX])


@numba.njit(cache=True)
def _bulk_modulus_slope(absolute_pressure, p):
    """d beta / dp [-] by a central difference (0 for pure liquid, whose beta is constant)."""
    if p[_AIR] == 0.0 or absolute_pressure <= PRESSURE_FLOOR:
        return 0.0
    h = 1e-6 * absolute_pressure
    return (_bulk_modulus(absolute_pressure + h, p)
            - _bulk_modulus(absolute_pressure - h, p)) / (2.0 * h)


@numba.njit(cache=True)
def _air_ratio(absolute_pressure, p):
    """r = (p_a / p)^(1/n), the entrained air volume over its volume at p_a [-]."""
    return (p[_ATMOSPHERIC] / max(absolute_pressure, PRESSURE_FLOOR)) ** (1.0 / p[_INDEX])


@numba.njit(cache=True)
def log_density_ratio(high, low, p):
    """ln(rho(high) / rho(low)) = integral of dp / beta(p) from ``low`` to ``high`` (absolute
    pressures [Pa]) for the barotropic oil whose bulk modulus is ``_bulk_modulus`` [-].

    With r the air ratio and beta = E_l (1 + a r) / (1 - a E_l dr/dp) (the Simscape form),
    1 / beta = 1 / (E_l (1 + a r)) - a (dr/dp) / (1 + a r): the second term integrates to
    -ln(1 + a r) exactly, the first (bounded, smooth) by 8-point Gauss-Legendre.
    """
    if p[_AIR] == 0.0:
        return (high - low) / p[_LIQUID]
    half = 0.5 * (high - low)
    middle = 0.5 * (high + low)
    total = 0.0
    for i in range(_GAUSS_NODES.size):
        r = _air_ratio(middle + half * _GAUSS_NODES[i], p)
        total += _GAUSS_WEIGHTS[i] / (1.0 + p[_AIR] * r)
    return (half * total / p[_LIQUID] + math.log1p(p[_AIR] * _air_ratio(low, p))
            - math.log1p(p[_AIR] * _air_ratio(high, p)))


@numba.njit(cache=True)
def _valve(s, p):
    """Valve flow of the state: (Q12 [m^3/s], dQ12/d(p1 - p2) [m^3/(s Pa)], dQ12/dk [m^3/s],
    w1, w2) with w_i = rho_upstream / rho_i, the volume flow out of / into chamber i per unit
    Q12 (1 for the upstream chamber, the density ratio > 1 for the downstream one)."""
    fluid = (p[_RHO], p[_NU], p[_CQ], p[_CRITICAL])
    drop = s[_P1] - s[_P2]
    opening = s[_OPENING]
    clamped = min(max(opening, 0.0), 1.0)
    bypass = _bypass_diameter_at_kernel(p[_BYPASS], clamped, p[_LEAKAGE])
    flow = orifice_flow_kernel(drop, p[_VALVE], *fluid) + orifice_flow_kernel(drop, bypass,
                                                                            *fluid)
    conductance = (orifice_conductance_kernel(drop, p[_VALVE], *fluid)
                   + orifice_conductance_kernel(drop, bypass, *fluid))
    per_opening = 0.0
    if 0.0 <= opening <= 1.0:
        per_opening = (orifice_area_sensitivity_kernel(drop, bypass, *fluid)
                       * 0.25 * math.pi * p[_BYPASS] ** 2 * (1.0 - p[_LEAKAGE]))
    log_ratio = log_density_ratio(s[_P1], s[_P2], p)  # ln(rho_1 / rho_2)
    w1 = math.exp(max(-log_ratio, 0.0))
    w2 = math.exp(max(log_ratio, 0.0))
    return flow, conductance, per_opening, w1, w2


@numba.njit(cache=True)
def derivatives(s, road_displacement, road_velocity, commanded_opening, p):
    """Time derivative of the state s = [x, x', y, y', k, p1, p2] (see the module docstring).

    road_displacement, road_velocity : road at the tyre [m], [m/s]
    commanded_opening : bypass opening the controller commands [-]
    p : parameter vector (``_parameters``)
    """
    deflection = s[0] - s[2]
    velocity = s[1] - s[3]
    area = p[_AREA]
    volume_1 = p[_VOLUME] - area * deflection
    volume_2 = p[_VOLUME] + area * deflection
    flow, _, _, w1, w2 = _valve(s, p)
    suspension = p[_K1] * (s[2] - s[0]) - area * (s[_P1] - s[_P2])
    out = np.empty(_STATES)
    out[0] = s[1]
    out[1] = suspension / p[_M1]
    out[2] = s[3]
    out[3] = (p[_K2] * (road_displacement - s[2]) + p[_C2] * (road_velocity - s[3])
              - suspension) / p[_M2]
    out[_OPENING] = (commanded_opening - s[_OPENING]) / p[_TAU] if p[_TAU] > 0.0 else 0.0
    out[_P1] = _bulk_modulus(s[_P1], p) / volume_1 * (area * velocity - w1 * flow)
    out[_P2] = _bulk_modulus(s[_P2], p) / volume_2 * (w2 * flow - area * velocity)
    return out


@numba.njit(cache=True)
def jacobian(s, p):
    """Analytic Jacobian d(derivatives)/ds (7 x 7); arguments as in ``derivatives`` (the road
    and the command enter additively and drop out)."""
    area = p[_AREA]
    deflection = s[0] - s[2]
    velocity = s[1] - s[3]
    volume_1 = p[_VOLUME] - area * deflection
    volume_2 = p[_VOLUME] + area * deflection
    flow, conductance, per_opening, w1, w2 = _valve(s, p)
    beta_1 = _bulk_modulus(s[_P1], p)
    beta_2 = _bulk_modulus(s[_P2], p)
    forward = 1.0 if s[_P1] >= s[_P2] else 0.0  # chamber 1 upstream
    # F1 = w1 Q12 leaves chamber 1, F2 = w2 Q12 enters chamber 2 (d ln rho_i / dp_i = 1/beta_i)
    f1_p1 = w1 * (conductance - (1.0 - forward) * flow / beta_1)
    f1_p2 = w1 * (-conductance + (1.0 - forward) * flow / beta_2)
    f2_p1 = w2 * (conductance + forward * flow / beta_1)
    f2_p2 = w2 * (-conductance - forward * flow / beta_2)
    net_1 = area * velocity - w1 * flow  # volume rate compressing chamber 1
    net_2 = w2 * flow - area * velocity  # volume rate compressing chamber 2
    j = np.zeros((_STATES, _STATES))
    m1, m2, k1 = p[_M1], p[_M2], p[_K1]
    j[0, 1] = 1.0
    j[1, 0] = -k1 / m1
    j[1, 2] = k1 / m1
    j[1, _P1] = -area / m1
    j[1, _P2] = area / m1
    j[2, 3] = 1.0
    j[3, 0] = k1 / m2
    j[3, 2] = -(k1 + p[_K2]) / m2
    j[3, 3] = -p[_C2] / m2
    j[3, _P1] = area / m2
    j[3, _P2] = -area / m2
    if p[_TAU] > 0.0:
        j[_OPENING, _OPENING] = -1.0 / p[_TAU]
    # chamber 1: dp1/dt = beta_1 / V1 net_1, dV1/dx = -A, dV1/dy = +A
    a1 = beta_1 / volume_1
    j[_P1, 0] = a1 * net_1 * area / volume_1
    j[_P1, 2] = -a1 * net_1 * area / volume_1
    j[_P1, 1] = a1 * area
    j[_P1, 3] = -a1 * area
    j[_P1, _OPENING] = -a1 * w1 * per_opening
    j[_P1, _P1] = _bulk_modulus_slope(s[_P1], p) / volume_1 * net_1 - a1 * f1_p1
    j[_P1, _P2] = -a1 * f1_p2
    # chamber 2: dp2/dt = beta_2 / V2 net_2, dV2/dx = +A, dV2/dy = -A
    a2 = beta_2 / volume_2
    j[_P2, 0] = -a2 * net_2 * area / volume_2
    j[_P2, 2] = a2 * net_2 * area / volume_2
    j[_P2, 1] = -a2 * area
    j[_P2, 3] = a2 * area
    j[_P2, _OPENING] = a2 * w2 * per_opening
    j[_P2, _P1] = a2 * f2_p1
    j[_P2, _P2] = _bulk_modulus_slope(s[_P2], p) / volume_2 * net_2 + a2 * f2_p2
    return j


# ---------------------------------------------------------------- one case


@dataclass(frozen=True)
class ChamberRun:
    """Outcome of one compressible case.

    signals : ndarray - (len(SIGNAL_INDEX), n_samples), laid out as ``signals.SIGNAL_INDEX``
    pressures : ndarray - absolute pressures of chambers 1 and 2 at the samples (2, n) [Pa]
    lowest_pressure : float - lowest absolute chamber pressure over the run (solver steps and
        samples) [Pa]
    lowest_pressure_time : float - when it occurred [s]
    largest_split : float - largest drop of the low chamber below the mean pressure a
        pure-liquid actuator would see for the same pressure difference,
        max |p1 - p2| V_high / (V1 + V2) (V_high: volume of the high-pressure chamber) [Pa]
    messages : list of str - diagnostics (cavitation risk, non-physical pressure)
    """

    signals: np.ndarray
    pressures: np.ndarray
    lowest_pressure: float
    lowest_pressure_time: float
    largest_split: float
    messages: list


def _parameters(car, damper):
    chambers = damper.chambers
    return np.array([
        car.sprung_mass, car.unsprung_mass, car.spring_stiffness, car.tyre_stiffness,
        car.tyre_damping, damper.active_area, damper.damping_valve_diameter,
        damper.bypass_diameter, damper.leakage_fraction, damper.density,
        damper.kinematic_viscosity, damper.max_flow_coefficient, damper.critical_flow_number,
        chambers.chamber_volume, chambers.liquid_bulk_modulus, chambers.air_fraction,
        chambers.atmospheric_pressure, chambers.polytropic_index, damper.time_constant],
        dtype=float)


def run_case(plan: RunPlan, case: int) -> ChamberRun:
    """Integrate case ``case`` of a plan whose damper is a Hydraulic with ``chambers`` set;
    both chambers start at the precharge pressure and the opening at its commanded level."""
    car, damper, _, road = plan.case_components(case)
    chambers = damper.chambers
    p = _parameters(car, damper)
    area = float(damper.active_area)
    stroke = chambers.stroke(area)
    control = CaseControl(plan, case)
    road_at = _cached_road(road)

    def rhs(t, s, demand):
        return derivatives(s, *road_at(t), control.target(demand), p)

    def jac(t, s, demand):
        return jacobian(s, p)

    def end_of_stroke(sign):
        def event(t, s, demand):  # volume of chamber 1 (sign +1) or 2 (sign -1) over V0
            return 1.0 - sign * (s[0] - s[2]) / stroke - END_OF_STROKE_FRACTION
        event.terminal = True
        event.direction = -1.0
        return event

    initial = plan.initial_state[case]
    state = np.concatenate([initial, [0.0, chambers.precharge_pressure,
                                      chambers.precharge_pressure]])
    if abs(initial[0] - initial[2]) >= (1.0 - END_OF_STROKE_FRACTION) * stroke:
        _raise_end_of_stroke(damper, chambers, stroke, 0.0)
    extremes = [_pressure_extremes(np.zeros(1), state[:, None], chambers.chamber_volume, area)]

    def track(sol):
        extremes[0] = _merge(extremes[0], _pressure_extremes(sol.t, sol.y,
                                                             chambers.chamber_volume, area))

    segments = integrate(
        plan, road, control, rhs, state, method="Radau", rtol=RTOL,
        atol=np.array([ATOL_MECHANICS] * 5 + [ATOL_PRESSURE] * 2), jac=jac,
        extra_events=[end_of_stroke(1.0), end_of_stroke(-1.0)],
        on_extra_event=lambda sol, t: _raise_end_of_stroke(damper, chambers, stroke, t),
        on_segment=track)
    signals, pressures = _sample(plan, case, segments, damper, road)
    states = np.zeros((_STATES, plan.time.size))
    states[0] = signals[SIGNAL_INDEX["suspension_deflection"]]
    states[_P1:] = pressures
    lowest = _merge(extremes[0], _pressure_extremes(plan.time, states, chambers.chamber_volume,
                                                    area))
    return ChamberRun(signals, pressures, *lowest, pressure_messages(chambers, *lowest))


def run_single(car, damper, controller, road, time, initial_state=None) -> ChamberRun:
    """``run_case`` of one case given by its components (scalar fields) on the grid ``time``
    (uniform, from 0) [s]; ``initial_state`` as in ``simulate``."""
    from .batch import plan as make_plan

    one = make_plan(car, damper, controller, road, duration=float(time[-1]),
                    dt=float(time[1] - time[0]), signals=[], integrator="auto",
                    initial_state=initial_state, comfort_weighting=None)
    return run_case(one, 0)


def simulate_case(plan: RunPlan, case: int):
    """Integrate one case: its signals sampled at ``plan.time`` (n_signals, n_samples) and a
    list of diagnostic messages; see ``run_case``."""
    run = run_case(plan, case)
    return run.signals, run.messages


def _cached_road(road):
    """(displacement [m], velocity [m/s]) of the road at t [s], remembering the last few times:
    Radau's Newton iterations evaluate the same stage times repeatedly."""
    cache = {}

    def road_at(t):
        value = cache.get(t)
        if value is None:
            if len(cache) > 16:
                cache.clear()
            value = cache[t] = (float(road.displacement(t)), float(road.velocity(t)))
        return value
    return road_at


def _pressure_extremes(t, states, chamber_volume, area):
    """(lowest absolute pressure [Pa], its time [s], largest liquid split [Pa]) over states
    (7, m) at times t (m,); see ``ChamberRun``."""
    pressures = states[_P1:]
    i = int(np.argmin(pressures.min(axis=0)))
    deflection = states[0] - states[2]
    drop = pressures[0] - pressures[1]
    high_volume = chamber_volume + np.where(drop > 0.0, -area, area) * deflection
    split = np.abs(drop) * high_volume / (2.0 * chamber_volume)
    return float(pressures[:, i].min()), float(t[i]), float(np.max(split))


def _merge(a, b):
    lowest = a[:2] if a[0] <= b[0] else b[:2]
    return (*lowest, max(a[2], b[2]))


def _raise_end_of_stroke(damper, chambers, stroke, t):
    raise SimulationError(
        f"compressible chambers: the suspension deflection reached "
        f"{(1 - END_OF_STROKE_FRACTION) * stroke:.4g} m at t = {t:.4g} s, the end of the "
        f"actuator's stroke (chamber_volume / active_area = {chambers.chamber_volume:.4g} m^3 / "
        f"{float(damper.active_area):.4g} m^2 = {stroke:.4g} m each way): give "
        "ChamberModel(chamber_volume=...) above active_area x the largest deflection (a "
        "quasi-static run, chambers=None, shows it) or a gentler road")


def pressure_messages(chambers, lowest_pressure, lowest_time, largest_split):
    """Diagnostics of the lowest absolute chamber pressure [Pa], reached at ``lowest_time``
    [s]: a cavitation risk below ``chambers.minimum_pressure``, flagged non-physical below
    vacuum. ``largest_split`` [Pa] is ``ChamberRun.largest_split``.

    The precharge suggested adds a 10 % margin on the pressure drop it estimates. With pure
    liquid (air_fraction 0) the pressures shift one to one with the precharge, so precharge +
    (minimum - lowest) is exact. With entrained air the low chamber falls less than the liquid
    would while the air is soft, so the larger of that and minimum + largest_split (the drop of
    a stiff liquid, first order in dp / beta) is suggested.
    """
    if lowest_pressure >= chambers.minimum_pressure:
        return []
    shortfall = chambers.minimum_pressure - lowest_pressure
    needed = chambers.precharge_pressure + 1.1 * shortfall
    if chambers.air_fraction > 0.0:
        needed = max(needed, chambers.minimum_pressure + 1.1 * largest_split)
    message = (
        f"cavitation risk: the low chamber pressure fell to {lowest_pressure / 1e5:.3g} bar "
        f"(below {chambers.minimum_pressure / 1e5:.3g} bar) at t = {lowest_time:.4g} s")
    if lowest_pressure < 0.0:
        message += (" - below vacuum, non-physical: the oil would cavitate and the force from "
                    "there on is not trustworthy")
    return [message + f"; raise ChamberModel(precharge_pressure=...) above about "
                      f"{needed / 1e5:.3g} bar (now {chambers.precharge_pressure / 1e5:.3g} "
                      "bar absolute)"]


def _sample(plan, case, segments, damper, road):
    """Signals (n_signals, n) and chamber pressures (2, n) at the samples from the dense
    output."""
    states, demand = evaluate_segments(segments, plan.time, _STATES)
    x, vx, y, vy, opening, p1, p2 = states
    opening = np.clip(opening, 0.0, 1.0)  # the lag keeps it inside; clip integration noise only
    damper_force = -damper.active_area * (p1 - p2)
    coefficient = damper.equivalent_coefficient(vx - vy, opening)
    signals = sample_signals(plan, case, road, states, damper_force, coefficient, demand,
                             opening)
    return signals, np.vstack([p1, p2])
