"""Optimal control: the clipped-optimal semi-active law and the active LQR upper reference.

The LQR model is the quarter car with an ideal force u between the masses (on the body +u, on
the wheel -u) in place of the damper, state x = [z_def, v_s, z_t, v_us] (suspension deflection
x - y, body velocity, tyre deflection y - z, wheel velocity) and the road velocity as
disturbance:

    z_def' = v_s - v_us,  m1 v_s' = -k1 z_def + u,  z_t' = v_us - v_r,
    m2 v_us' = k1 z_def - k2 z_t - c2 (v_us - v_r) - u.

It minimises J = integral of (rho_a a_s^2 + rho_d z_def^2 + rho_t z_t^2 + rho_u u^2) dt with
a_s = (-k1 z_def + u) / m1, i.e. Q = rho_a C'C + diag(rho_d, 0, rho_t, 0), cross term
N = rho_a C' / m1, R = rho_a / m1^2 + rho_u (C = [-k1 / m1, 0, 0, 0]); with the solution P of
the continuous algebraic Riccati equation A'P + PA - (PB + N) R^-1 (B'P + N') + Q = 0
(scipy.linalg.solve_continuous_are) the optimal force is u* = -K x, K = R^-1 (B'P + N').

- ClippedLQR (the clipped-optimal law, e.g. Tseng & Hedrick 1994): where u* v_def < 0 the
  damper realises u* with c = -u* / v_def, clipped to its range; the softest setting elsewhere.
- ActiveLQR: u* itself, from the ideal actuator ``dampers.Active`` (saturated at its
  max_force), the upper reference a semi-active damper is measured against; it injects power,
  reported as ``damper_power`` (peak up to 4 kW for active systems, as the seed quotes).
"""

from __future__ import annotations

import functools
import warnings
from dataclasses import dataclass
from typing import ClassVar

import numba
import numpy as np
import scipy.linalg
import threadpoolctl

from .._validation import check_number, check_shapes
from ..exceptions import ParameterError
from .base import Controller
from .measurements import (
    BODY_VELOCITY, DEFLECTION, TYRE_DEFLECTION, WHEEL_VELOCITY,
    coefficient_demand, linear_clipped_demand, linear_clipped_force,
)


@dataclass(frozen=True)
class LQRDesign:
    """The LQR problem of one car and its solution (SI units as in the module docstring)."""

    a: np.ndarray
    b: np.ndarray
    q: np.ndarray
    r: float
    n: np.ndarray
    p: np.ndarray
    gain: np.ndarray

    def riccati_residual(self) -> np.ndarray:
        """A'P + PA - (PB + N) R^-1 (B'P + N') + Q (zero for the solution), computed as R
        times the residual of the equation divided by R (the products of weights near the
        float range would overflow)."""
        p, n, q = self.p / self.r, self.n / self.r, self.q / self.r
        pb = p @ self.b + n
        return self.r * (self.a.T @ p + p @ self.a - np.outer(pb, pb) + q)


RICCATI_TOLERANCE = 1e-6
"""Largest residual of a Riccati solution, relative to the largest of its equation's four
terms, for its gains to be used (``_unsound_solution``) [-]."""


def _unsound_solution(design: LQRDesign) -> str | None:
    """Why ``design``'s solution is not the LQR solution, or None: its gains are not finite,
    it does not solve the Riccati equation to ``RICCATI_TOLERANCE`` (the solver lost it to
    the weights' conditioning), or the closed loop it gives is not stable."""
    with np.errstate(all="ignore"):
        if not (np.all(np.isfinite(design.p)) and np.all(np.isfinite(design.gain))):
            return "the solution is not finite"
        pb = design.p @ design.b + design.n
        terms = (design.a.T @ design.p, design.p @ design.a, np.outer(pb, pb) / design.r,
                 design.q)
        size = max(np.abs(term).max() for term in terms)
        residual = np.abs(design.riccati_residual()).max() / size if size > 0.0 else 0.0
        if not residual <= RICCATI_TOLERANCE:
            return f"the solver's solution leaves a relative residual of {residual:.1e}"
        closed_loop = design.a - np.outer(design.b, design.gain)
        if not np.all(np.linalg.eigvals(closed_loop).real < 0.0):
            return "its gains do not stabilise the car"
    return None


@functools.lru_cache(maxsize=1)
def _blas():
    """The BLAS libraries numpy and scipy loaded (``threadpoolctl``), found once: limiting them
    then takes about 0.02 ms, finding them at each solve 1.3 ms."""
    return threadpoolctl.ThreadpoolController()


def lqr_design(car, acceleration_weight, deflection_weight, tyre_weight, force_weight):
    """Solve the LQR problem of the module docstring for one car (scalar fields).

    acceleration_weight : rho_a [-]; deflection_weight, tyre_weight : rho_d, rho_t [1/s^4];
    force_weight : rho_u [1/kg^2]
    """
    m1, m2 = car.sprung_mass, car.unsprung_mass
    k1, k2, c2 = car.spring_stiffness, car.tyre_stiffness, car.tyre_damping
    a = np.array([[0.0, 1.0, 0.0, -1.0],
                  [-k1 / m1, 0.0, 0.0, 0.0],
                  [0.0, 0.0, 0.0, 1.0],
                  [k1 / m2, 0.0, -k2 / m2, -c2 / m2]])
    b = np.array([0.0, 1.0 / m1, 0.0, -1.0 / m2])
    c = np.array([-k1 / m1, 0.0, 0.0, 0.0])
    with np.errstate(all="ignore"):  # weights too large for a float are refused below
        q = (acceleration_weight * np.outer(c, c)
             + np.diag([deflection_weight, 0.0, tyre_weight, 0.0]))
        n = acceleration_weight * c / m1
        r = acceleration_weight / m1**2 + force_weight
        # the gains do not change when every weight is divided by R: the solver sees R = 1,
        # which kept it more accurate on the weights of a usual design (the worst relative
        # residual over 2,000 log-uniform ones 1.6e-12, 8.6e-11 unscaled) and keeps weights of
        # any magnitude (1e-300, 1e300) in its range; the solution is judged on that equation
        q_unit, n_unit = q / r, n / r
    try:
        with np.errstate(all="ignore"), warnings.catch_warnings():
            # a failure is reported below, in our own words, from the solution itself
            warnings.simplefilter("ignore", scipy.linalg.LinAlgWarning)
            # BLAS on one thread: the solver's few threaded calls on this 4 x 4 problem woke
            # an OpenBLAS worker, which then spins for about 0.1 s waiting for more work, and
            # the batch kernel that runs next shared the cores with it (1.3-1.4x slower)
            with _blas().limit(limits=1, user_api="blas"):
                p_unit = scipy.linalg.solve_continuous_are(a, b[:, None], q_unit,
                                                           np.ones((1, 1)), s=n_unit[:, None])
    except (ValueError, np.linalg.LinAlgError) as error:
        reason = str(error).split(";")[0]
    else:
        with np.errstate(all="ignore"):
            gain = b @ p_unit + n_unit
            p = r * p_unit
        reason = _unsound_solution(LQRDesign(a, b, q_unit, 1.0, n_unit, p_unit, gain))
        if reason is None and not np.all(np.isfinite(p)):
            reason = "the solution is not finite"
    if reason is not None:
        raise ParameterError(
            f"LQR: the weights `acceleration_weight`={acceleration_weight:g}, "
            f"`deflection_weight`={deflection_weight:g}, `tyre_weight`={tyre_weight:g}, "
            f"`force_weight`={force_weight:g} give no solution of the Riccati equation for "
            f"this car ({reason}); give weights that penalise every state, of the defaults' "
            "order (1, 1e4, 1e6, 0)")
    return LQRDesign(a, b, q, float(r), n, p, gain)


@numba.njit(inline="always")
def _optimal_force(m, p):
    return -(p[0] * m[DEFLECTION] + p[1] * m[BODY_VELOCITY] + p[2] * m[TYRE_DEFLECTION]
             + p[3] * m[WHEEL_VELOCITY])


@numba.njit(inline="always")
def _active_demand(m, p):
    return coefficient_demand(_optimal_force(m, p), m)  # levels: -max_force and +max_force


@dataclass(frozen=True)
class _LQR(Controller):
    """Weights of the LQR cost (module docstring).

    acceleration_weight : float - rho_a on the body acceleration squared [-]
    deflection_weight : float - rho_d on the suspension deflection squared [1/s^4]
    tyre_weight : float - rho_t on the tyre deflection squared [1/s^4]
    force_weight : float - rho_u on the force squared [1/kg^2]
    """

    parameter_count: ClassVar[int] = 4  # the state-feedback gains

    acceleration_weight: float = 1.0
    deflection_weight: float = 1.0e4
    tyre_weight: float = 1.0e6
    force_weight: float = 0.0

    reads: ClassVar[tuple[str, ...]] = ("suspension_deflection", "suspension_velocity",
                                        "body_velocity", "tyre_deflection", "wheel_velocity")
    batch_fields: ClassVar[tuple[str, ...]] = ("acceleration_weight", "deflection_weight",
                                               "tyre_weight", "force_weight")

    def __post_init__(self):
        name = type(self).__name__
        for field, unit in (("acceleration_weight", "-"), ("deflection_weight", "1/s^4"),
                            ("tyre_weight", "1/s^4"), ("force_weight", "1/kg^2")):
            object.__setattr__(self, field, check_number(name, field, getattr(self, field),
                                                         "non_negative", unit))
        check_shapes(name, self, self.batch_fields)
        if np.any(np.asarray(self.acceleration_weight) + np.asarray(self.force_weight) == 0.0):
            raise ParameterError(
                f"{name}: `acceleration_weight` and `force_weight` are both 0: the force would "
                "cost nothing and the gains be infinite; give either a positive value")
        super().__post_init__()

    def design(self, car) -> LQRDesign:
        """The LQR problem and its solution for one car (scalar fields)."""
        return lqr_design(car, self.acceleration_weight, self.deflection_weight,
                          self.tyre_weight, self.force_weight)

    def parameters(self, car):
        return np.array(self.design(car).gain, dtype=float)


@dataclass(frozen=True)
class ClippedLQR(_LQR):
    """Clipped-optimal semi-active law: the LQR force where the damper can realise it
    (u* v_def < 0), as a clipped coefficient; soft elsewhere. Weights as in ``_LQR``."""

    # the clipped force is minus the LQR force: F = K x with the gains K of ``design``
    clipped_force: ClassVar = staticmethod(linear_clipped_force)
    demand: ClassVar = staticmethod(linear_clipped_demand)
    citation: ClassVar[str] = "Tseng & Hedrick 1994, Veh. Syst. Dyn. 23(1)"


@dataclass(frozen=True)
class ActiveLQR(_LQR):
    """The active LQR force from an ideal actuator (``dampers.Active``): the upper reference.
    Weights as in ``_LQR``."""

    demand: ClassVar = staticmethod(_active_demand)
    active: ClassVar[bool] = True
    citation: ClassVar[str] = "Hrovat 1997, Automatica 33(10) (survey of optimal active suspensions)"
