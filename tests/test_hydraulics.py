"""Tests of semiactive.hydraulics: orifice law limits, sizing, parallel bypass, the seed's
acceptance numbers (linear with critical flow number 1e6, quadratic with 1000), bulk modulus,
table interpolation, kernels against the vectorised API, and input errors."""

import math

import numba
import numpy as np
import pytest
from scipy.optimize import brentq

from semiactive import hydraulics as h
from semiactive.exceptions import ParameterError

RHO, NU, CQ = 850.0, 2.0e-5, 0.7
AREA = h.annulus_area(0.040, 0.012)
FLOW_C, DROP_C = 1.144e-3, 1.92e6  # seed Eqs. 7-8
C_LINEAR = AREA**2 * DROP_C / FLOW_C


def seed_damper(critical_flow_number, rule="consistent"):
    """(valve diameter, bypass diameter, keyword arguments) of the seed damper."""
    fluid = dict(density=RHO, kinematic_viscosity=NU, max_flow_coefficient=CQ,
                 critical_flow_number=critical_flow_number)
    return (h.size_orifice(FLOW_C, DROP_C, rule=rule, **fluid),
            h.size_bypass(FLOW_C, DROP_C, **fluid), fluid)


def coefficient(velocity, critical_flow_number, opening=0.0, rule="consistent"):
    valve, bypass, fluid = seed_damper(critical_flow_number, rule)
    return h.equivalent_damping_coefficient(velocity, AREA, valve, bypass, opening, **fluid)


def test_seed_geometry():
    assert AREA == pytest.approx(1143.54e-6, rel=1e-5)
    assert C_LINEAR == pytest.approx(2194.7, abs=0.1)


def test_flow_number_and_coefficient_closed_forms():
    assert h.flow_number(2.0e5, 0.003, RHO, NU) == pytest.approx(
        0.003 / NU * math.sqrt(2 * 2.0e5 / RHO), rel=1e-14)
    assert h.flow_coefficient(500.0, CQ, 1000.0) == pytest.approx(CQ * math.tanh(1.0), rel=1e-14)
    assert h.flow_coefficient(0.0) == 0.0


@pytest.mark.parametrize("critical", [1e2, 1e3, 1e6])
def test_orifice_laminar_limit(critical):
    diameter = 0.004
    # dp small enough that 2 lambda / lambda_crit ~ 1e-4: tanh(x) = x (1 - x^2/3)
    jet = 0.5e-4 * critical * NU / diameter
    drop = 0.5 * RHO * jet**2
    slope = CQ * 2 / critical * (diameter / NU) * (2 / RHO) * math.pi * diameter**2 / 4
    flow = h.orifice_flow(drop, diameter, RHO, NU, CQ, critical)
    assert flow / drop == pytest.approx(slope, rel=1e-8)
    assert h.laminar_conductance(diameter, RHO, NU, CQ, critical) == pytest.approx(slope,
                                                                                   rel=1e-14)


def test_orifice_turbulent_limit():
    diameter, drop = 0.004, 4.0e6
    assert 2 * h.flow_number(drop, diameter, RHO, NU) / 1000.0 > 38  # tanh = 1 to 1e-33
    expected = CQ * math.pi * diameter**2 / 4 * math.sqrt(2 * drop / RHO)
    assert h.orifice_flow(drop, diameter, RHO, NU, CQ, 1000.0) == pytest.approx(expected,
                                                                                rel=1e-14)


def test_orifice_odd_and_smooth_through_zero():
    drops = np.linspace(-1e5, 1e5, 201)
    flow = h.orifice_flow(drops, 0.004, RHO, NU)
    np.testing.assert_array_equal(flow, -flow[::-1])
    assert h.orifice_flow(0.0, 0.004, RHO, NU) == 0.0
    slope = h.laminar_conductance(0.004, RHO, NU)
    for side in (1.0, -1.0):
        tiny = side * 1e-6
        assert h.orifice_flow(tiny, 0.004, RHO, NU) / tiny == pytest.approx(slope, rel=1e-9)


@pytest.mark.parametrize("viscosity", [1e-5, 2e-5, 6e-5])
def test_consistent_sizing_passes_through_the_point(viscosity):
    critical = np.logspace(2, 7, 51)
    diameter = h.size_orifice(FLOW_C, DROP_C, RHO, viscosity, CQ, critical)
    assert np.all(np.diff(diameter) >= 0)  # a more laminar law needs a larger orifice
    assert diameter[-1] > 4 * diameter[0]
    flow = h.orifice_flow(DROP_C, diameter, RHO, viscosity, CQ, critical)
    np.testing.assert_allclose(flow, FLOW_C, rtol=1e-12)


def test_sizing_rules_coincide_only_deep_turbulent():
    consistent, turbulent = (h.size_orifice(FLOW_C, DROP_C, RHO, NU, CQ, 1000.0, rule=rule)
                             for rule in ("consistent", "turbulent"))
    assert 2 * h.flow_number(DROP_C, turbulent, RHO, NU) / 1000.0 > 30
    assert consistent == pytest.approx(turbulent, rel=1e-12)
    assert turbulent == pytest.approx(math.sqrt(4 / math.pi * FLOW_C / (CQ * math.sqrt(
        2 * DROP_C / RHO))), rel=1e-14)
    laminar = h.size_orifice(FLOW_C, DROP_C, RHO, NU, CQ, 1e6)
    assert laminar > 2.5 * turbulent


@pytest.mark.parametrize("critical", [1e3, 1e6])
def test_bypass_closed_and_open_limits(critical):
    valve, bypass, fluid = seed_damper(critical)
    flows = np.array([-2.3e-3, -1e-4, 1e-6, 5e-4, FLOW_C, 2.3e-3])
    closed = h.parallel_valve_pressure_drop(flows, valve, bypass, 0.0, **fluid)
    np.testing.assert_allclose(h.orifice_flow(closed, valve, **fluid), flows, rtol=1e-12)
    opened = h.parallel_valve_pressure_drop(flows, valve, bypass, 1.0, **fluid)
    total = h.orifice_flow(opened, valve, **fluid) + h.orifice_flow(opened, bypass, **fluid)
    np.testing.assert_allclose(total, flows, rtol=1e-12)
    fast = np.abs(flows) >= FLOW_C
    assert np.all(np.abs(opened[fast]) < 0.01 * np.abs(closed[fast]))


def test_parallel_solve_against_brentq_with_leakage():
    rng = np.random.default_rng(7)
    for _ in range(30):
        flow = rng.uniform(-3e-3, 3e-3)
        valve, bypass = rng.uniform(1e-3, 2e-2), rng.uniform(0.0, 5e-2)
        opening, leakage = rng.uniform(0, 1), rng.uniform(0, 0.2)
        critical = 10 ** rng.uniform(2, 7)
        fluid = dict(density=RHO, kinematic_viscosity=NU, max_flow_coefficient=CQ,
                     critical_flow_number=critical)
        open_diameter = bypass * math.sqrt(leakage + (1 - leakage) * opening)

        def residual(drop):
            return (h.orifice_flow(drop, valve, **fluid)
                    + (h.orifice_flow(drop, open_diameter, **fluid) if open_diameter else 0.0)
                    - flow)

        expected = brentq(residual, -1e10, 1e10, xtol=1e-300, rtol=1e-15)
        assert h.parallel_valve_pressure_drop(flow, valve, bypass, opening, **fluid,
                                              leakage_fraction=leakage) == pytest.approx(
            expected, rel=1e-12)


def test_opening_scales_laminar_conductance_as_k_to_1_5():
    valve, bypass, fluid = seed_damper(1e6)
    openings = np.array([0.0, 0.1, 0.25, 0.5, 1.0])
    conductance = (h.laminar_conductance(valve, **fluid)
                   + openings**1.5 * h.laminar_conductance(bypass, **fluid))
    for velocity in (0.0, 1e-7):
        np.testing.assert_allclose(
            h.equivalent_damping_coefficient(velocity, AREA, valve, bypass, openings, **fluid),
            AREA**2 / conductance, rtol=1e-9)


def test_turbulent_parallel_closed_form_scales_with_k():
    fluid = dict(density=RHO, kinematic_viscosity=NU, max_flow_coefficient=CQ,
                 critical_flow_number=1e-3)  # every flow here is deep turbulent
    valve, bypass, openings = 0.005, 0.012, np.array([0.0, 0.3, 1.0])
    k_valve, k_bypass = (CQ * math.pi * d**2 / 4 * math.sqrt(2 / RHO) for d in (valve, bypass))
    velocity = 1.2
    expected = AREA * (AREA * velocity / (k_valve + openings * k_bypass)) ** 2
    np.testing.assert_allclose(
        h.hydraulic_damper_force(velocity, AREA, valve, bypass, openings, **fluid), expected,
        rtol=1e-12)


def test_force_resists_the_motion_and_is_odd():
    valve, bypass, fluid = seed_damper(1000.0)
    speed = np.linspace(0.0, 2.0, 41)
    velocity = np.concatenate([-speed[:0:-1], speed])
    force = h.hydraulic_damper_force(velocity, AREA, valve, bypass, 0.4, **fluid)
    assert np.all(np.sign(force) == np.sign(velocity))
    np.testing.assert_array_equal(force, -force[::-1])
    assert np.all(np.diff(force) > 0)


def test_consistent_sizing_with_critical_flow_number_1e6_is_linear():
    velocity = np.linspace(-2.0, 2.0, 4001)  # includes v = 0 (the laminar limit)
    deviation = np.abs(coefficient(velocity, 1e6) / C_LINEAR - 1)
    assert deviation.max() < 0.005  # measured 0.42 % at |v| = 2 m/s and 0.42 % at v -> 0
    assert deviation.max() > 0.003  # the tanh law is not exactly linear: an honest margin


def test_default_critical_flow_number_is_far_from_linear():
    ratio = coefficient(np.array([0.0, 0.1, 1.0, 2.0, -0.1, -2.0]), 1000.0) / C_LINEAR
    assert ratio[0] < 0.03  # laminar slope at rest: 2.7 % of linear
    assert ratio[1] == pytest.approx(0.100, abs=0.002)  # roughly quadratic: F ~ v^2
    assert ratio[2] == pytest.approx(1.0, abs=0.001)  # passes through the seed's point
    assert ratio[3] == pytest.approx(2.0, abs=0.002)
    np.testing.assert_array_equal(ratio[4:], ratio[[1, 3]])


def test_turbulent_sizing_with_1e6_is_too_stiff_by_one_and_a_half_decades():
    valve, _, _ = seed_damper(1e6, rule="turbulent")
    ratio = coefficient(np.array([0.1, 1.0, 2.0]), 1e6, rule="turbulent") / C_LINEAR
    # laminar estimate: the orifice passes only 2 lambda / lambda_crit of Q_c at dp_c
    estimate = 1e6 / (2 * h.flow_number(DROP_C, valve, RHO, NU))
    assert estimate == pytest.approx(26.7, abs=0.1)
    np.testing.assert_allclose(ratio, estimate, rtol=0.03)
    assert np.all((10 < ratio) & (ratio < 100))  # ~27x at 20 cSt, not 100x (ratio ~ viscosity)


@pytest.mark.parametrize("critical", [1e3, 1e6])
def test_open_bypass_leaves_almost_no_damping(critical):
    speeds = np.array([FLOW_C / AREA, 1.0, 2.0, 0.0])
    ratio = coefficient(speeds, critical, 1.0) / coefficient(speeds, critical, 0.0)
    assert np.all(ratio[:3] < 0.01)  # measured 0.83 % (1e3) and 0.99 % (1e6)
    valve, bypass, _ = seed_damper(critical)
    assert ratio[3] == pytest.approx(1 / (1 + (bypass / valve) ** 3), rel=1e-12)  # laminar


def test_effective_bulk_modulus():
    liquid, atmospheric, index = 1.5e9, 101325.0, 1.4
    assert h.effective_bulk_modulus(np.array([0.0, 1e6, 1e7]), liquid, 0.0) == pytest.approx(
        liquid, rel=1e-15)
    at_rest = h.effective_bulk_modulus(0.0, liquid, 0.01)
    assert at_rest == pytest.approx(liquid * 1.01 / (1 + 0.01 * liquid / (index * atmospheric)),
                                    rel=1e-14)
    by_air = h.effective_bulk_modulus(2e6, liquid, np.array([0.0, 0.001, 0.01, 0.05]))
    assert np.all(np.diff(by_air) < 0)
    by_pressure = h.effective_bulk_modulus(np.array([-5e4, 0.0, 1e6, 1e7, 1e8]), liquid, 0.01)
    assert np.all(np.diff(by_pressure) > 0)
    assert by_pressure[-1] > 0.99 * liquid


@numba.njit
def _table_forces(table, max_speed, velocities, openings):
    out = np.empty(velocities.size)
    for i in range(velocities.size):
        out[i] = h.table_force(table, max_speed, velocities[i], openings[i])
    return out


@pytest.mark.parametrize("critical", [1e3, 1e6])
def test_table_interpolation_error_on_the_seed_damper(critical):
    valve, bypass, fluid = seed_damper(critical)
    table = h.damping_table(5.0, AREA, valve, bypass, **fluid)  # 401 speeds x 81 openings
    assert table.shape == (401, 81)
    rng = np.random.default_rng(3)
    velocity, opening = rng.uniform(-5.0, 5.0, 20000), rng.uniform(0, 1, 20000) ** 2
    exact = h.hydraulic_damper_force(velocity, AREA, valve, bypass, opening, **fluid)
    cells = h.table_cells(table)
    assert cells.shape == (400, 4 * 80)
    error = np.abs(_table_forces(cells, 5.0, velocity, opening) / exact - 1)
    assert error.max() < 0.006  # measured 0.51 % (1e3, near v = 0) and 0.11 % (1e6)
    assert np.quantile(error, 0.99) < 0.0015
    speeds, openings = h.damping_table_grid(5.0)
    on_grid = _table_forces(cells, 5.0, np.repeat(speeds, 81), np.tile(openings, 401))
    exact = h.hydraulic_damper_force(np.repeat(speeds, 81), AREA, valve, bypass,
                                     np.tile(openings, 401), **fluid)
    np.testing.assert_allclose(on_grid, exact, rtol=1e-12, atol=1e-300)


def test_table_out_of_range_holds_the_coefficient():
    valve, bypass, fluid = seed_damper(1000.0)
    table = h.table_cells(h.damping_table(2.0, AREA, valve, bypass, **fluid, speed_points=11,
                                          opening_points=5))
    edge = h.table_force(table, 2.0, 2.0, 0.3)
    assert h.table_force(table, 2.0, 3.0, 0.3) == pytest.approx(1.5 * edge, rel=1e-14)
    assert h.table_force(table, 2.0, -3.0, 0.3) == pytest.approx(-1.5 * edge, rel=1e-14)
    assert h.table_force(table, 2.0, 1.0, 1.7) == h.table_force(table, 2.0, 1.0, 1.0)
    assert h.table_force(table, 2.0, 1.0, -0.2) == h.table_force(table, 2.0, 1.0, 0.0)


def test_table_cells_interpolate_as_the_corners_do():
    """The cells' three multiply-adds give the bilinear interpolant of the table's four corners
    (written out here from the corners), to rounding, inside the grid and at its edges."""
    rng = np.random.default_rng(11)
    table = rng.uniform(1e2, 1e4, (7, 5))
    cells = h.table_cells(table)
    assert cells.shape == (6, 16)
    max_speed = 3.0
    speeds, openings = h.damping_table_grid(max_speed, 7, 5)
    grid_v, grid_k = np.meshgrid(np.concatenate([speeds, -speeds]), openings)
    velocity = np.concatenate([rng.uniform(-3.0, 3.0, 500), grid_v.ravel()])
    opening = np.concatenate([rng.uniform(0.0, 1.0, 500), grid_k.ravel()])
    u = np.abs(velocity) / max_speed * 6
    w = np.sqrt(opening) * 4
    i, j = np.minimum(u.astype(int), 5), np.minimum(w.astype(int), 3)
    s, t = u - i, w - j
    corners = ((1 - s) * ((1 - t) * table[i, j] + t * table[i, j + 1])
               + s * ((1 - t) * table[i + 1, j] + t * table[i + 1, j + 1]))
    looked_up = np.array([h.table_coefficient(cells, max_speed, v, k)
                          for v, k in zip(velocity, opening)])
    np.testing.assert_allclose(looked_up, corners, rtol=1e-14)
    for shape in ((5,), (1, 5), (5, 1), (2, 2, 2)):
        with pytest.raises(ParameterError, match="table_cells: `table` has shape"):
            h.table_cells(np.ones(shape))


@numba.njit
def _lookups_and_cell_lookups(cells, speed_scale, velocity, opening):
    """c_eq by the whole lookup and by its two halves around the cell's loads (the kernel's
    place in vector code, the gather, the blend in vector code)."""
    whole, halves = np.empty(velocity.size), np.empty(velocity.size)
    for n in range(velocity.size):
        column, weight = h.table_opening_terms(cells, opening[n])
        whole[n] = h.table_coefficient_of_terms(cells, speed_scale, velocity[n], column, weight)
        place = int(h.table_cell_place(cells, speed_scale, velocity[n], column))
        if not (0 <= place <= cells.size - 4 and place % 4 == 0):
            raise IndexError("a cell's place outside the table")
        flat = cells.ravel()
        cell = (flat[place], flat[place + 1], flat[place + 2], flat[place + 3])
        halves[n] = h.table_coefficient_of_cell(cells, speed_scale, velocity[n], weight, cell)
    return whole, halves


def test_a_lookup_split_at_its_cell_gives_the_lookups_bits():
    """The place of the cell, its numbers read there and the blend give the lookup's bits,
    inside the table, beyond its last speed, at its grid points and at both signs."""
    rng = np.random.default_rng(12)
    cells = h.table_cells(rng.uniform(1e2, 1e4, (9, 6)))
    max_speed = 2.0
    speeds, openings = h.damping_table_grid(max_speed, 9, 6)
    grid_v, grid_k = np.meshgrid(np.concatenate([speeds, -speeds]), openings)
    velocity = np.concatenate([rng.uniform(-2.5, 2.5, 800), grid_v.ravel(), [0.0, -0.0]])
    opening = np.concatenate([rng.uniform(-0.1, 1.1, 800), grid_k.ravel(), [0.0, 1.0]])
    whole, halves = _lookups_and_cell_lookups(cells, cells.shape[0] / max_speed, velocity,
                                              opening)
    np.testing.assert_array_equal(halves, whole)
    assert np.ptp(whole) > 0
    # a diverged run's NaN or infinite speed and NaN opening still read a cell of the table
    bad = np.array([np.nan, np.inf, -np.inf, 0.5])
    whole, halves = _lookups_and_cell_lookups(cells, cells.shape[0] / max_speed, bad,
                                              np.array([0.5, np.nan, 0.5, np.nan]))
    np.testing.assert_array_equal(halves, whole)


def _series_forces(velocity, opening, critical, leakage=0.0):
    valve, bypass, fluid = seed_damper(critical)
    sums = h.near_laminar_sums(valve, bypass, NU, CQ, critical)
    return np.array([v * h.near_laminar_coefficient_kernel(v, k, AREA, RHO, leakage, *sums)
                     for v, k in zip(velocity, opening)])


@pytest.mark.parametrize("critical, bound", [(1e6, 1e-7), (3e5, 2e-5)])
def test_near_laminar_series_against_the_exact_valve_solve(critical, bound):
    valve, bypass, fluid = seed_damper(critical)
    rng = np.random.default_rng(5)
    velocity, opening = rng.uniform(-5.0, 5.0, 4000), rng.uniform(0, 1, 4000) ** 2
    for leakage in (0.0, 0.05):
        exact = h.hydraulic_damper_force(velocity, AREA, valve, bypass, opening, **fluid,
                                         leakage_fraction=leakage)
        series = _series_forces(velocity, opening, critical, leakage)
        # measured 4.9e-9 (1e6) and 3.5e-6 (3e5); the table's bound is 6e-3
        assert np.max(np.abs(series / exact - 1)) < bound
    # at v = 0 the series is the laminar limit A^2 / (G_d + G_b(k)) exactly
    laminar = h.equivalent_damping_coefficient(0.0, AREA, valve, bypass, opening[:50], **fluid)
    sums = h.near_laminar_sums(valve, bypass, NU, CQ, critical)
    at_rest = [h.near_laminar_coefficient_kernel(0.0, k, AREA, RHO, 0.0, *sums)
               for k in opening[:50]]
    np.testing.assert_allclose(at_rest, laminar, rtol=1e-13)


def test_the_series_is_inlined_into_kernels_and_never_cached_on_its_own():
    # a kernel compiled after the series had been cached on its own ran 3.8x slower
    # (measured; docs/engine.md, "Caching")
    series = h.near_laminar_coefficient_kernel
    assert series.targetoptions.get("inline") == "always"
    assert type(series._cache).__name__ == "NullCache"


def test_the_compiled_series_is_the_python_series_with_its_products_fused():
    valve, bypass, fluid = seed_damper(1e6)
    sums = h.near_laminar_sums(valve, bypass, NU, CQ, 1e6)
    rng = np.random.default_rng(11)
    speed, opening = rng.uniform(-12.0, 12.0, 500), rng.uniform(0, 1, 500)
    python = h._near_laminar_coefficient(speed, opening, AREA, RHO, 0.05, *sums)  # arrays
    compiled = [h.near_laminar_coefficient_kernel(v, k, AREA, RHO, 0.05, *sums)
                for v, k in zip(speed, opening)]
    # one definition: the fused multiply-adds round once where Python rounds twice
    np.testing.assert_allclose(compiled, python, rtol=1e-14)
    assert not np.array_equal(compiled, python)  # the kernel does fuse them


@pytest.mark.parametrize("critical, near", [(1e6, True), (3e5, True), (1e5, False),
                                            (1e4, False), (1e3, False)])
def test_near_laminar_error_decides_and_bounds_random_points(critical, near):
    valve, bypass, fluid = seed_damper(critical)
    error = h.near_laminar_error(5.0, AREA, valve, bypass, **fluid)
    assert (error <= h.NEAR_LAMINAR_TOLERANCE) == near
    rng = np.random.default_rng(7)
    velocity, opening = rng.uniform(-5.0, 5.0, 3000), rng.uniform(0, 1, 3000)
    exact = h.hydraulic_damper_force(velocity, AREA, valve, bypass, opening, **fluid)
    worst = np.max(np.abs(_series_forces(velocity, opening, critical) / exact - 1))
    assert worst <= 1.01 * error  # the grid's speeds and openings bound every point


def test_kernels_match_the_vectorised_api():
    valve, bypass, fluid = seed_damper(1000.0)
    args = (RHO, NU, CQ, 1000.0)
    for velocity, opening in [(-1.7, 0.0), (0.03, 0.5), (1.2, 1.0)]:
        assert h.hydraulic_damper_force_kernel(velocity, AREA, valve, bypass, opening, 0.05,
                                               *args) == h.hydraulic_damper_force(
            velocity, AREA, valve, bypass, opening, **fluid, leakage_fraction=0.05)
        flow = AREA * velocity
        assert h.parallel_valve_pressure_drop_kernel(
            flow, valve, bypass, opening, 0.0, *args) == h.parallel_valve_pressure_drop(
            flow, valve, bypass, opening, **fluid)
    assert h.orifice_flow_kernel(-3e5, valve, *args) == h.orifice_flow(-3e5, valve, **fluid)
    assert h.size_orifice_kernel(FLOW_C, DROP_C, *args) == valve
    assert h.effective_bulk_modulus_kernel(1e6, 1.5e9, 0.01, 101325.0, 1.4) == \
        h.effective_bulk_modulus(1e6, 1.5e9, 0.01)


VALID = dict(velocity=0.5, active_area=AREA, damping_valve_diameter=0.005, bypass_diameter=0.02,
             opening=0.5, density=RHO, kinematic_viscosity=NU, critical_flow_number=1000.0)


@pytest.mark.parametrize("function, arguments, name", [
    (h.annulus_area, dict(piston_diameter=0.04, rod_diameter=0.04), "rod_diameter"),
    (h.annulus_area, dict(piston_diameter=0.012, rod_diameter=0.04), "rod_diameter"),
    (h.size_orifice, dict(flow_rate=0.0, pressure_drop=DROP_C), "flow_rate"),
    (h.size_orifice, dict(flow_rate=-FLOW_C, pressure_drop=DROP_C), "flow_rate"),
    (h.size_orifice, dict(flow_rate=FLOW_C, pressure_drop=0.0), "pressure_drop"),
    (h.size_orifice, dict(flow_rate=FLOW_C, pressure_drop=DROP_C, density=0.0), "density"),
    (h.size_orifice, dict(flow_rate=FLOW_C, pressure_drop=DROP_C, kinematic_viscosity=-1e-5),
     "kinematic_viscosity"),
    (h.size_orifice, dict(flow_rate=FLOW_C, pressure_drop=DROP_C, critical_flow_number=0.0),
     "critical_flow_number"),
    (h.size_orifice, dict(flow_rate=FLOW_C, pressure_drop=DROP_C, rule="turbulant"), "rule"),
    (h.orifice_flow, dict(pressure_drop=np.nan, diameter=0.004), "pressure_drop"),
    (h.orifice_flow, dict(pressure_drop=1e5, diameter=0.0), "diameter"),
    (h.hydraulic_damper_force, {**VALID, "opening": 1.2}, "opening"),
    (h.hydraulic_damper_force, {**VALID, "opening": -0.1}, "opening"),
    (h.hydraulic_damper_force, {**VALID, "density": -850.0}, "density"),
    (h.hydraulic_damper_force, {**VALID, "kinematic_viscosity": 0.0}, "kinematic_viscosity"),
    (h.hydraulic_damper_force, {**VALID, "critical_flow_number": -1.0}, "critical_flow_number"),
    (h.hydraulic_damper_force, {**VALID, "leakage_fraction": 2.0}, "leakage_fraction"),
    (h.damping_table, {**{k: v for k, v in VALID.items() if k not in ("velocity",
                                                                          "opening")},
                           "max_speed": 0.0}, "max_speed"),
    (h.damping_table_grid, dict(max_speed=2.5, opening_points=1), "opening_points"),
    (h.effective_bulk_modulus, dict(pressure=-2e5, liquid_bulk_modulus=1.5e9, air_fraction=0.01),
     "pressure"),
    (h.effective_bulk_modulus, dict(pressure=0.0, liquid_bulk_modulus=1.5e9, air_fraction=1.5),
     "air_fraction"),
])
def test_bad_input_names_the_argument(function, arguments, name):
    with pytest.raises(ParameterError, match=f"`{name}`"):
        function(**arguments)
