"""Dampers: turn the controller's damping demand into a force.

The damping demand u is dimensionless, 0 = softest setting, 1 = firmest. A damper knows nothing
of control laws. Its contract, written once per class and called by every solver:

- ``target_law(u, q)``: the actuator state the demand asks for (a coefficient [N s/m], a bypass
  opening [-], a force [N]); the damper owns the demand-to-level mapping;
- actuator dynamics: a first-order lag ``time_constant`` tau of the state behind its target,
  tau da/dt = target - a (0: the state jumps to its target);
- ``force_law(v, a, q, table)``: the force on the body [N] at suspension velocity v [m/s] and
  actuator state a; ``reference_force_law`` is the same law without the engine's table
  approximation (the reference solver's); ``coefficient_law(v, a, q, table)`` the realised
  coefficient [N s/m];
- ``vector()``: the flat parameter vector q of one damper (scalar fields), ``lookup_table()``
  its 2-D table (a placeholder when it has none), ``levels()`` what it realises at demand 0
  and 1 in the unit a law commands (``control.measurements``);
- ``engine_form()``: the class whose compiled laws the engine runs for a damper (itself by
  default; ``Linear`` runs as ``TwoState``, a near-laminar ``Hydraulic`` as
  ``NearLaminarHydraulic``), so that equal physics shares one kernel and a damper gets the
  cheapest law that holds for it.

These are plain numba functions; the engine compiles one kernel per (law, damper) pair
(``engine.build``). A semi-active damper resists the motion, F v <= 0: it only dissipates.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import ClassVar

import numba
import numpy as np

from . import hydraulics
from .chambers import ChamberModel
from .parameter_sets import hydraulic_values, load
from ._validation import check_choice, check_fields
from .exceptions import ParameterError

__all__ = ["Damper", "Linear", "TwoState", "Continuous", "Active", "Hydraulic"]

_NO_TABLE = np.zeros((2, 2))
SEED_DAMPING = load("goszczak2020").damping
"""The seed's passive damper coefficient, the default of the firm levels (parameter set
goszczak2020, ``[damper]``) [N s/m]."""
SEED_HYDRAULIC = hydraulic_values("goszczak2020")
"""The seed's hydraulic damper, the defaults of ``Hydraulic`` (parameter set goszczak2020,
``[hydraulic]``) [SI]."""


@numba.njit(inline="always")
def _viscous_force(velocity, actuator, q, table):
    return -actuator * velocity


@numba.njit(inline="always")
def _viscous_coefficient(velocity, actuator, q, table):
    return actuator


@numba.njit(inline="always")
def _always_in_range(velocity, q):
    return False


@dataclass(frozen=True)
class Damper:
    """Base class of dampers; ``batch_fields`` name the numeric fields that may be arrays.

    Subclasses set the compiled ``target_law``, ``force_law``, ``coefficient_law`` (and, where
    it differs, ``reference_force_law`` and ``out_of_range_law``) and implement ``vector`` and
    ``levels``.
    """

    batch_fields: ClassVar[tuple[str, ...]] = ()
    citation: ClassVar[str] = ""
    """Where the damper model comes from ("" when it is generic)."""
    controllable: ClassVar[bool] = False
    active: ClassVar[bool] = False
    linear_in_velocity: ClassVar[bool] = True
    two_levels: ClassVar[bool] = False
    target_law: ClassVar = None
    force_law: ClassVar = staticmethod(_viscous_force)
    reference_force_law: ClassVar = None
    coefficient_law: ClassVar = staticmethod(_viscous_coefficient)
    out_of_range_law: ClassVar = staticmethod(_always_in_range)
    force_vectorises: ClassVar[bool] = True
    """Whether ``force_law`` compiles to vector code across cases (arithmetic only): the
    Runge-Kutta kernel then runs each step in one lane loop; False (the hydraulic table's
    lookup, whose gathers LLVM leaves scalar) gives the stages lane loops of their own, with
    the lanes' table cells gathered between them (``cell_width``, on a machine whose kernels
    gather them: ``engine.build.GATHERS_CELLS``) or, without cells, the force in a lane loop
    of its own."""
    range_fields: ClassVar[tuple[str, ...]] = ()
    """The fields that set ``coefficient_range`` most directly (named when the firmest
    coefficient makes the step too large)."""
    terms_law: ClassVar = None
    """Optional: the part of ``force_law`` that depends on the actuator state alone,
    ``terms_law(actuator, q, table)`` -> a tuple of ``term_count`` floats, with
    ``force_of_terms_law(velocity, terms, q, table)`` the force from them:
    ``force_law(v, a, q, table) == force_of_terms_law(v, terms_law(a, q, table), q, table)``
    to the bit (define ``force_law`` as that composition). The Runge-Kutta kernel then
    computes the terms once per actuator state of a step (at the sample, mid-step and the end,
    not once per stage; in vector code where ``force_vectorises`` is False) and, in the one
    lane loop of a vectorising force, in a block whose every case lags (``time_constant`` > 0),
    takes the sample's terms from the end of the step before. None: the actuator state is the
    one term (``force_law`` itself)."""
    force_of_terms_law: ClassVar = None
    term_count: ClassVar[int] = 0
    cell_width: ClassVar[int] = 0
    """Optional, for a force that reads its table at a place that depends on the velocity (a
    lookup): how many neighbouring numbers of ``lookup_table()`` it reads there (a cell), with
    ``cell_place_law(velocity, terms, q, table)`` the flat index (C order, a whole number as a
    float) of the cell's first number and ``force_of_cell_law(velocity, cell, terms, q,
    table)`` the force from the cell (a tuple of ``cell_width`` floats):
    ``force_of_terms_law(v, terms, q, table) == force_of_cell_law(v, cell, terms, q, table)``
    to the bit, the cell read at ``cell_place_law(v, terms, q, table)``. Both are arithmetic,
    so that the Runge-Kutta kernel runs them in vector code and gathers the lanes' cells in
    between (``engine.kernel.gather_cells``). Needs ``terms_law``; 0: no cells."""
    cell_place_law: ClassVar = None
    force_of_cell_law: ClassVar = None
    reads_table: ClassVar[bool] = True
    """Whether the compiled laws read ``lookup_table()``: the kernel runs each table's cases in
    blocks of their own (one table per block); a class whose laws read none (the near-laminar
    series) runs all its cases in full blocks, whatever their tables."""

    def coefficient_range(self):
        """Softest and firmest damping coefficients (c_min, c_max) [N s/m], used to check the
        step against the fastest mode of the car."""
        raise NotImplementedError

    def levels(self):
        """Realised value at demand 0 and at demand 1, in the unit a law commands (float or
        arrays over the batch): the coefficient range [N s/m] by default."""
        return self.coefficient_range()

    vector_fields: ClassVar[tuple[str, ...] | None] = None
    """The fields that make up ``vector()`` in order, when it is just those (the engine then
    builds the vectors of a whole batch at once); None when ``vector`` derives its values."""

    def vector(self) -> np.ndarray:
        """Flat parameter vector q of this damper (scalar fields)."""
        if self.vector_fields is None:
            raise NotImplementedError(
                f"{type(self).__name__}: give `vector_fields` or a `vector()` method")
        return np.array([float(getattr(self, f)) for f in self.vector_fields], dtype=float)

    def lookup_table(self) -> np.ndarray:
        """The 2-D table the compiled force reads (a placeholder for dampers without one)."""
        return _NO_TABLE

    def engine_form(self) -> type:
        """The damper class whose compiled laws the engine runs for this damper (scalar
        fields): its own, or a subclass whose laws are cheaper where they hold for it
        (``Hydraulic``). A batch whose distinct dampers differ in it runs one kernel per
        form, each on its own cases, so that no case's result depends on the others'."""
        return type(self)

    def out_of_range_message(self, q, n_cases, worst, share):
        """Diagnostic when ``out_of_range_law`` flagged samples: in ``n_cases`` cases, worst
        case ``worst`` (its vector ``q``) for the fraction ``share`` of its samples [-]."""
        return (f"{type(self).__name__} damper: left the range of its model in {n_cases} "
                f"case(s), worst case {worst} for {100 * share:.2f} % of its samples")

    @classmethod
    def level_coefficients(cls, q) -> tuple[float, float]:
        """(soft, firm): the actuator state [N s/m, for a damper with ``exact_levels``] at
        demand 0 and at demand 1 for the damper vector ``q``, from the compiled ``target_law``
        run as Python (the same arithmetic, and nothing compiled in the process that asks)."""
        target = cls.target_law.py_func
        return float(target(0.0, q)), float(target(1.0, q))

    @classmethod
    def level_coefficients_of_rows(cls, rows) -> np.ndarray:
        """(n, 2) ``level_coefficients`` of the damper vectors ``rows`` (n, n_q), in their
        units: the target law run as Python on the rows' columns at once, where numpy does each
        row's arithmetic in the same floats (10,000 rows in under 1 ms instead of about 7 ms),
        or row by row for a law whose arithmetic takes no arrays (a branch on its vector, a
        ``math`` function) or fails on the columns (a division by zero, which then gives each
        row what it gives alone)."""
        rows = np.asarray(rows, dtype=float)
        target = cls.target_law.py_func
        columns = tuple(rows.T)  # a kernel's damper vector is a tuple too
        try:
            with np.errstate(all="raise"):
                return np.stack([np.broadcast_to(np.asarray(target(demand, columns), float),
                                                 rows.shape[:1]) for demand in (0.0, 1.0)],
                                axis=1)
        except (TypeError, ValueError, FloatingPointError):
            return np.array([cls.level_coefficients(row) for row in rows], dtype=float)

    @property
    def exact_levels(self) -> bool:
        """True when the exact integrator applies: a force -a v with the actuator at one of
        two levels and no lag."""
        return (self.linear_in_velocity and self.two_levels
                and not np.any(np.asarray(getattr(self, "time_constant", 0.0)) > 0.0))


def _check_range(owner, damper):
    c_min, c_max = np.broadcast_arrays(damper.c_min, damper.c_max)
    if np.any(c_min > c_max):
        i = int(np.flatnonzero(c_min > c_max)[0])
        raise ParameterError(
            f"{owner}: `c_min`={c_min.flat[i].item()!r} N s/m is larger than `c_max`="
            f"{c_max.flat[i].item()!r} N s/m: the soft setting must not exceed the firm one; "
            "swap them")


@numba.njit(inline="always")
def _linear_target(demand, q):
    return q[0]


@dataclass(frozen=True)
class Linear(Damper):
    """Passive linear viscous damper.

    coefficient : float - damping coefficient c1; default the seed's passive damper [N s/m]
    """

    coefficient: float = SEED_DAMPING

    batch_fields: ClassVar[tuple[str, ...]] = ("coefficient",)
    range_fields: ClassVar[tuple[str, ...]] = ("coefficient",)
    two_levels: ClassVar[bool] = True
    target_law: ClassVar = staticmethod(_linear_target)

    def __post_init__(self):
        check_fields(self, {"coefficient": ("non_negative", "damping")})

    vector_fields: ClassVar[tuple[str, ...]] = ("coefficient", "coefficient")
    """The coefficient at both levels: ``TwoState``'s layout, whose kernel runs it."""

    def coefficient_range(self):
        return self.coefficient, self.coefficient

    def engine_form(self) -> type:
        """``TwoState``: a linear damper is a two-state one with equal levels (the same maps,
        the same bits), so it shares that damper's kernels instead of compiling its own (a
        subclass, with laws of its own, keeps them)."""
        return TwoState if type(self) is Linear else type(self)


@numba.njit(inline="always")
def _two_state_target(demand, q):
    return q[1] if demand > 0.5 else q[0]


@dataclass(frozen=True)
class TwoState(Damper):
    """On-off semi-active damper switching between a soft and a firm coefficient: a demand
    above 0.5 selects the firm one.

    c_min : float - coefficient when the demand is 0 (soft) [N s/m]
    c_max : float - coefficient when the demand is 1 (firm); default the seed's passive damper
        [N s/m]
    time_constant : float - first-order lag of the realised coefficient behind the demanded one,
        tau dc/dt = c_demanded - c; 0 switches instantly [s]
    """

    c_min: float = 0.0
    c_max: float = SEED_DAMPING
    time_constant: float = 0.0

    citation: ClassVar[str] = ("Goszczak et al. 2020, doi:10.21595/jve.2020.20578 (its ideal "
                               "semi-active damper)")
    batch_fields: ClassVar[tuple[str, ...]] = ("c_min", "c_max", "time_constant")
    range_fields: ClassVar[tuple[str, ...]] = ("c_max",)
    controllable: ClassVar[bool] = True
    two_levels: ClassVar[bool] = True
    target_law: ClassVar = staticmethod(_two_state_target)

    def __post_init__(self):
        check_fields(self, {"c_min": ("non_negative", "damping"),
                                                  "c_max": ("non_negative", "damping"),
                                                  "time_constant": ("non_negative",
                                                                    "time_constant")})
        _check_range(type(self).__name__, self)

    vector_fields: ClassVar[tuple[str, ...]] = ("c_min", "c_max")

    def coefficient_range(self):
        return self.c_min, self.c_max


@numba.njit(inline="always")
def _continuous_target(demand, q):
    return q[0] + demand * (q[1] - q[0])


@dataclass(frozen=True)
class Continuous(TwoState):
    """Continuously variable damper: the coefficient c_min + u (c_max - c_min) follows the
    demand u linearly (an ideal CDC or MR damper); fields as ``TwoState``."""

    two_levels: ClassVar[bool] = False
    citation: ClassVar[str] = ""
    target_law: ClassVar = staticmethod(_continuous_target)


@numba.njit(inline="always")
def _active_target(demand, q):
    return (2.0 * demand - 1.0) * q[0]


@numba.njit(inline="always")
def _active_force(velocity, actuator, q, table):
    return actuator


@numba.njit(inline="always")
def _active_coefficient(velocity, actuator, q, table):
    return -actuator / velocity if velocity != 0.0 else 0.0


@dataclass(frozen=True)
class Active(Damper):
    """Ideal force actuator in place of the damper (the upper reference of active suspension):
    demand u gives the force (2u - 1) max_force on the body; it can inject energy.

    max_force : float - largest force of the actuator, either way [N]
    time_constant : float - first-order lag of the force behind its command [s]
    """

    max_force: float = 10_000.0
    time_constant: float = 0.0

    batch_fields: ClassVar[tuple[str, ...]] = ("max_force", "time_constant")
    controllable: ClassVar[bool] = True
    active: ClassVar[bool] = True
    linear_in_velocity: ClassVar[bool] = False
    target_law: ClassVar = staticmethod(_active_target)
    force_law: ClassVar = staticmethod(_active_force)
    coefficient_law: ClassVar = staticmethod(_active_coefficient)

    def __post_init__(self):
        check_fields(self, {"max_force": ("positive", "force"),
                                       "time_constant": ("non_negative", "time_constant")})

    def coefficient_range(self):
        return 0.0, 0.0

    vector_fields: ClassVar[tuple[str, ...]] = ("max_force",)

    def levels(self):
        return -np.asarray(self.max_force), self.max_force


SIZING_RULES = ("consistent", "turbulent")

# layout of Hydraulic.vector(), the near-laminar series' eight sums last
(_MAX_SPEED, _AREA, _VALVE, _BYPASS, _LEAKAGE, _DENSITY, _VISCOSITY, _CQ_MAX,
 _CRITICAL, _SPEED_SCALE, _SERIES) = range(11)


@numba.njit(inline="always")
def _hydraulic_target(demand, q):
    return 1.0 - demand  # firm (1) closes the bypass (opening 0)


@numba.njit(inline="always")
def _hydraulic_table_terms(opening, q, table):
    return hydraulics.table_opening_terms(table, opening)


@numba.njit(inline="always")
def _table_force(velocity, coefficient):
    """The force -c v [N] on the body, the product rounded on its own (a multiply-add of +0,
    which a kernel's ``contract`` cannot fuse into the sum it enters): the same bits whether
    the kernel computes it in the lane loop that adds it to the spring's force or in a lane
    loop of its own (a zero force is +0)."""
    return hydraulics._fused_multiply_add(-velocity, coefficient, 0.0)


@numba.njit(inline="always")
def _hydraulic_table_force_of_terms(velocity, terms, q, table):
    column, weight = terms
    return _table_force(velocity, hydraulics.table_coefficient_of_terms(
        table, q[_SPEED_SCALE], velocity, column, weight))


@numba.njit(inline="always")
def _hydraulic_table_cell_place(velocity, terms, q, table):
    return hydraulics.table_cell_place(table, q[_SPEED_SCALE], velocity, terms[0])


@numba.njit(inline="always")
def _hydraulic_table_force_of_cell(velocity, cell, terms, q, table):
    return _table_force(velocity, hydraulics.table_coefficient_of_cell(
        table, q[_SPEED_SCALE], velocity, terms[1], cell))


@numba.njit(inline="always")
def _hydraulic_table_force(velocity, opening, q, table):
    return _hydraulic_table_force_of_terms(velocity, _hydraulic_table_terms(opening, q, table),
                                           q, table)


@numba.njit(inline="always")
def _hydraulic_exact_force(velocity, opening, q, table):
    return -hydraulics.hydraulic_damper_force_kernel(
        velocity, q[_AREA], q[_VALVE], q[_BYPASS], opening, q[_LEAKAGE], q[_DENSITY],
        q[_VISCOSITY], q[_CQ_MAX], q[_CRITICAL])


@numba.njit(inline="always")
def _hydraulic_coefficient(velocity, opening, q, table):
    return hydraulics.scaled_table_coefficient(table, q[_SPEED_SCALE], velocity, opening)


@numba.njit(inline="always")
def _hydraulic_out_of_range(velocity, q):
    return abs(velocity) > q[_MAX_SPEED]


@numba.njit(inline="always")
def _near_laminar_terms(opening, q, table):
    # the opening clamped as the table clamps it
    return hydraulics.near_laminar_opening_terms(
        min(max(opening, 0.0), 1.0), q[_AREA], q[_DENSITY], q[_LEAKAGE],
        q[_SERIES], q[_SERIES + 1], q[_SERIES + 2], q[_SERIES + 3], q[_SERIES + 4],
        q[_SERIES + 5], q[_SERIES + 6], q[_SERIES + 7])


@numba.njit(inline="always")
def _near_laminar_coefficient_of_terms(velocity, terms, q):
    # beyond max_speed c_eq is held, as the table holds its last row (the range rule)
    q0, q1, q2, q3 = terms
    return hydraulics.near_laminar_cubic(min(abs(velocity), q[_MAX_SPEED]), q0, q1, q2, q3)


@numba.njit(inline="always")
def _near_laminar_force_of_terms(velocity, terms, q, table):
    return -velocity * _near_laminar_coefficient_of_terms(velocity, terms, q)


@numba.njit(inline="always")
def _near_laminar_coefficient(velocity, opening, q, table):
    return _near_laminar_coefficient_of_terms(velocity, _near_laminar_terms(opening, q, table),
                                              q)


@numba.njit(inline="always")
def _near_laminar_force(velocity, opening, q, table):
    return _near_laminar_force_of_terms(velocity, _near_laminar_terms(opening, q, table), q,
                                        table)



@dataclass(frozen=True)
class Hydraulic(Damper):
    """The seed's hydraulic damper: an actuator pushing its swept flow through a damping valve
    with a controllable bypass valve in parallel (Goszczak et al. 2020, Figs. 7-8 and 11). The
    geometry and valve default to the seed's, from the goszczak2020 parameter set's
    ``[hydraulic]`` (``SEED_HYDRAULIC``).

    piston_diameter : float - piston diameter D [m]
    rod_diameter : float - rod diameter d, smaller than D; active area pi/4 (D^2 - d^2) [m]
    flow_rate : float - damping valve's characteristic flow rate Q_c (the seed's CHFR) [m^3/s]
    pressure_drop : float - damping valve's characteristic pressure drop dp_c (CPD) [Pa]
    density : float - oil density [kg/m^3]
    kinematic_viscosity : float - oil kinematic viscosity (20 cSt default) [m^2/s]
    max_flow_coefficient : float - turbulent flow coefficient Cq_max [-]
    critical_flow_number : float - flow number of the laminar/turbulent transition; Amesim's
        default is 1000, the seed raises it to 1e6 to make the damper linear [-]
    sizing : str - "consistent": the damping orifice is sized so the full flow-number law passes
        through (Q_c, dp_c); "turbulent": A_o = Q_c / (Cq_max sqrt(2 dp_c / rho)) [-]
    bypass_pressure_fraction : float - the fully open bypass alone passes Q_c at this fraction
        of dp_c (0.01: "almost no damping" when open) [-]
    leakage_fraction : float - bypass area fraction left open when closed [-]
    time_constant : float - first-order lag of the bypass opening behind its command,
        tau dk/dt = k_cmd - k; 0 is an ideal valve [s]
    max_speed : float - largest suspension speed of the force law the engine runs (its table,
        or the near-laminar series where that holds); runs that exceed it are flagged in the
        result [m/s]
    chambers : ChamberModel or None - compressible chambers (bulk modulus, volumes, precharge);
        None uses the quasi-static force law (the default, and what the seed's model does) [-]

    The opening k (the seed's k) is 0 with the bypass closed (full damping) and 1 fully open;
    it scales the bypass AREA linearly. A damping demand of 1 (firm) commands k = 0, a demand of
    0 (soft) commands k = 1; ``Passive`` keeps the bypass closed (the classical damper).
    """

    piston_diameter: float = SEED_HYDRAULIC["piston_diameter"]
    rod_diameter: float = SEED_HYDRAULIC["rod_diameter"]
    flow_rate: float = SEED_HYDRAULIC["flow_rate"]
    pressure_drop: float = SEED_HYDRAULIC["pressure_drop"]
    density: float = hydraulics.DAMPER_OIL_DENSITY
    kinematic_viscosity: float = hydraulics.DAMPER_OIL_KINEMATIC_VISCOSITY
    max_flow_coefficient: float = hydraulics.MAX_FLOW_COEFFICIENT
    critical_flow_number: float = hydraulics.CRITICAL_FLOW_NUMBER
    sizing: str = "consistent"
    bypass_pressure_fraction: float = hydraulics.BYPASS_PRESSURE_FRACTION
    leakage_fraction: float = 0.0
    time_constant: float = 0.005
    max_speed: float = 5.0
    chambers: ChamberModel | None = None

    citation: ClassVar[str] = ("Goszczak et al. 2020, doi:10.21595/jve.2020.20578 (Figs. 7-8 "
                               "and 11, its Amesim model, with Amesim's flow-number orifice law)")
    batch_fields: ClassVar[tuple[str, ...]] = (
        "piston_diameter", "rod_diameter", "flow_rate", "pressure_drop", "density",
        "kinematic_viscosity", "max_flow_coefficient", "critical_flow_number",
        "bypass_pressure_fraction", "leakage_fraction", "time_constant", "max_speed")
    range_fields: ClassVar[tuple[str, ...]] = ("max_speed", "pressure_drop", "flow_rate")
    controllable: ClassVar[bool] = True
    linear_in_velocity: ClassVar[bool] = False
    actuator_is_opening: ClassVar[bool] = True
    target_law: ClassVar = staticmethod(_hydraulic_target)
    force_law: ClassVar = staticmethod(_hydraulic_table_force)
    reference_force_law: ClassVar = staticmethod(_hydraulic_exact_force)
    coefficient_law: ClassVar = staticmethod(_hydraulic_coefficient)
    out_of_range_law: ClassVar = staticmethod(_hydraulic_out_of_range)
    force_vectorises: ClassVar[bool] = False
    terms_law: ClassVar = staticmethod(_hydraulic_table_terms)
    force_of_terms_law: ClassVar = staticmethod(_hydraulic_table_force_of_terms)
    term_count: ClassVar[int] = 2
    cell_width: ClassVar[int] = hydraulics.CELL_WIDTH
    cell_place_law: ClassVar = staticmethod(_hydraulic_table_cell_place)
    force_of_cell_law: ClassVar = staticmethod(_hydraulic_table_force_of_cell)

    def __post_init__(self):
        check_fields(self, {
            "piston_diameter": ("positive", "diameter"),
            "rod_diameter": ("non_negative", "diameter"),
            "flow_rate": ("positive", "flow_rate"), "pressure_drop": ("positive", "pressure"),
            "density": ("positive", "density"),
            "kinematic_viscosity": ("positive", "kinematic_viscosity"),
            "max_flow_coefficient": ("fraction", None),
            "critical_flow_number": ("positive", "flow_number"),
            "bypass_pressure_fraction": ("positive", "pressure_fraction"),
            "leakage_fraction": ("fraction", None),
            "time_constant": ("non_negative", "time_constant"),
            "max_speed": ("positive", "suspension_speed")})
        check_choice("Hydraulic", "sizing", self.sizing, SIZING_RULES)
        if np.any(np.asarray(self.max_flow_coefficient) == 0.0):
            raise ParameterError("Hydraulic: `max_flow_coefficient`=0 passes no flow; give a "
                                 "discharge coefficient in (0, 1], typically 0.6-0.8")
        if self.chambers is not None and not isinstance(self.chambers, ChamberModel):
            raise ParameterError(
                f"Hydraulic: `chambers`={self.chambers!r} is not a ChamberModel; give "
                "sa.chambers.ChamberModel(...) or None for the quasi-static damper")
        piston, rod = np.broadcast_arrays(self.piston_diameter, self.rod_diameter)
        if np.any(rod >= piston):
            i = int(np.flatnonzero(rod >= piston)[0])
            raise ParameterError(
                f"Hydraulic: `rod_diameter`={rod.flat[i].item()!r} m is not smaller than "
                f"`piston_diameter`={piston.flat[i].item()!r} m: the annulus would be empty; "
                "give a rod thinner than the piston (the seed: "
                f"{SEED_HYDRAULIC['rod_diameter']:g} m in "
                f"{SEED_HYDRAULIC['piston_diameter']:g} m)")

    def _fluid(self):
        return (self.density, self.kinematic_viscosity, self.max_flow_coefficient,
                self.critical_flow_number)

    @property
    def active_area(self):
        """Annulus area pi/4 (D^2 - d^2) [m^2]."""
        return hydraulics.annulus_area(self.piston_diameter, self.rod_diameter)

    @property
    def damping_valve_diameter(self):
        """Diameter of the damping orifice from the chosen sizing rule [m]."""
        return hydraulics.size_orifice(self.flow_rate, self.pressure_drop, *self._fluid(),
                                       rule=self.sizing)

    @property
    def bypass_diameter(self):
        """Diameter of the fully open bypass orifice [m]."""
        return hydraulics.size_bypass(self.flow_rate, self.pressure_drop, *self._fluid(),
                                      pressure_fraction=self.bypass_pressure_fraction)

    def _geometry(self):
        return (self.active_area, self.damping_valve_diameter, self.bypass_diameter)

    def force(self, velocity, opening=0.0):
        """Quasi-static force resisting the motion [N], with the sign of ``velocity`` (on the
        body it acts as minus this force).

        velocity : array_like - suspension velocity, positive in extension [m/s]
        opening : array_like - bypass opening k in [0, 1], 0 = closed [-]
        """
        area, valve, bypass = self._geometry()
        return hydraulics.hydraulic_damper_force(velocity, area, valve, bypass, opening,
                                                 *self._fluid(),
                                                 leakage_fraction=self.leakage_fraction)

    def equivalent_coefficient(self, velocity, opening=0.0):
        """Equivalent linear coefficient F(v) / v [N s/m] (its laminar limit at v = 0).

        velocity : array_like [m/s]; opening : array_like, bypass opening from 0 to 1 [-]
        """
        area, valve, bypass = self._geometry()
        return hydraulics.equivalent_damping_coefficient(
            velocity, area, valve, bypass, opening, *self._fluid(),
            leakage_fraction=self.leakage_fraction)

    def table(self) -> np.ndarray:
        """c_eq on the engine's (speed, opening) grid up to ``max_speed`` (one damper, scalar
        fields) [N s/m]; see ``hydraulics.damping_table``."""
        area, valve, bypass = self._geometry()
        return hydraulics.damping_table(self.max_speed, area, valve, bypass, *self._fluid(),
                                        leakage_fraction=self.leakage_fraction)

    def coefficient_range(self):
        """Smallest and largest equivalent coefficient over |v| <= max_speed, open and closed
        [N s/m] (used to check the step against the fastest mode)."""
        shape = np.broadcast_shapes(*(np.shape(getattr(self, f)) for f in self.batch_fields))
        # every field gets a trailing axis for the speed grid
        expanded = dataclasses.replace(self, **{
            f: np.broadcast_to(getattr(self, f), shape)[..., None] for f in self.batch_fields})
        grid = np.linspace(0.0, 1.0, 41) * expanded.max_speed
        soft = np.min(expanded.equivalent_coefficient(grid, 1.0), axis=-1)
        firm = np.max(expanded.equivalent_coefficient(grid, 0.0), axis=-1)
        return (soft, firm) if shape else (float(soft[()]), float(firm[()]))

    def vector(self):
        area, valve, bypass = self._geometry()
        return np.array([self.max_speed, area, valve, bypass, self.leakage_fraction,
                         self.density, self.kinematic_viscosity, self.max_flow_coefficient,
                         self.critical_flow_number,
                         (hydraulics.TABLE_SPEED_POINTS - 1) / self.max_speed,
                         *hydraulics.near_laminar_sums(valve, bypass, self.kinematic_viscosity,
                                                       self.max_flow_coefficient,
                                                       self.critical_flow_number)],
                        dtype=float)

    def lookup_table(self):
        """The ``hydraulics.table_cells`` of ``table()``: what the compiled force reads."""
        return hydraulics.table_cells(self.table())

    def near_laminar(self) -> bool:
        """Whether the near-laminar series gives this damper's force within
        ``hydraulics.NEAR_LAMINAR_TOLERANCE`` of the exact valve solve up to ``max_speed``,
        open and closed (scalar fields; ``hydraulics.near_laminar_error``)."""
        area, valve, bypass = self._geometry()
        return hydraulics.near_laminar_error(
            self.max_speed, area, valve, bypass, *self._fluid(),
            leakage_fraction=self.leakage_fraction) <= hydraulics.NEAR_LAMINAR_TOLERANCE

    def engine_form(self) -> type:
        """``NearLaminarHydraulic`` where the series holds (``near_laminar``), else the table's
        ``Hydraulic`` (the chambers' solver does not read either); a subclass, with laws of
        its own, keeps them."""
        if type(self) is Hydraulic and self.near_laminar():
            return NearLaminarHydraulic
        return type(self)

    def out_of_range_message(self, q, n_cases, worst, share):
        return (f"hydraulic damper: the suspension speed left the speed range of its force "
                f"law (the force table or the near-laminar series, |v| > {q[_MAX_SPEED]:g} "
                f"m/s) in {n_cases} case(s), worst case {worst} for {100 * share:.2f} % of "
                "its samples, where the force was extrapolated linearly; raise "
                "Hydraulic(max_speed=...)")


@dataclass(frozen=True)
class NearLaminarHydraulic(Hydraulic):
    """A ``Hydraulic`` damper computed by the tanh law's series about the laminar limit
    (``hydraulics.near_laminar_coefficient_kernel``) instead of its table: what the engine runs
    for a batch of dampers whose valves stay near-laminar over |v| <= max_speed (within
    ``hydraulics.NEAR_LAMINAR_TOLERANCE`` of the exact solve; ``Hydraulic.engine_form``), as
    the seed's with its critical flow number 1e6. Its force is arithmetic only, so the
    Runge-Kutta step runs in one vector lane loop; the table's error (up to 0.6 %) is gone.
    Beyond ``max_speed`` it holds c_eq as the table does (and the run flags it)."""

    force_law: ClassVar = staticmethod(_near_laminar_force)
    coefficient_law: ClassVar = staticmethod(_near_laminar_coefficient)
    force_vectorises: ClassVar[bool] = True
    terms_law: ClassVar = staticmethod(_near_laminar_terms)
    force_of_terms_law: ClassVar = staticmethod(_near_laminar_force_of_terms)
    term_count: ClassVar[int] = 4
    cell_width: ClassVar[int] = 0
    cell_place_law: ClassVar = None
    force_of_cell_law: ClassVar = None
    reads_table: ClassVar[bool] = False
