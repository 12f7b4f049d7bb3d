"""The seed's hydraulic damper (dampers.Hydraulic) in the engine."""

import numpy as np
import pytest

import semiactive as sa

LINEAR_EQUIVALENT = 2194.7  # A^2 dp_c / Q_c of the seed's actuator and valve [N s/m]


def test_raised_critical_flow_number_makes_the_damper_linear():
    damper = sa.dampers.Hydraulic(critical_flow_number=1e6)
    assert damper.active_area == pytest.approx(1143.54e-6, rel=1e-5)
    velocity = np.concatenate([np.linspace(-2.0, -1e-3, 400), np.linspace(1e-3, 2.0, 400)])
    ratio = damper.force(velocity) / (LINEAR_EQUIVALENT * velocity)
    assert np.max(np.abs(ratio - 1)) < 5e-3


def test_default_critical_flow_number_is_far_from_linear():
    damper = sa.dampers.Hydraulic()
    ratio = damper.force(np.array([0.1, 1.0, 2.0])) / (LINEAR_EQUIVALENT * np.array([0.1, 1, 2]))
    assert ratio[0] < 0.2 and ratio[2] > 1.8  # quadratic: weak when slow, stiff when fast
    assert ratio[1] == pytest.approx(1.0, abs=2e-3)  # both pass through the seed's point


def test_bypass_open_leaves_almost_no_damping():
    damper = sa.dampers.Hydraulic(critical_flow_number=1e6)
    assert damper.equivalent_coefficient(1.0, 1.0) < 0.02 * damper.equivalent_coefficient(1.0)


@pytest.fixture
def linear_hydraulic():
    return sa.dampers.Hydraulic(critical_flow_number=1e6, time_constant=0.0)


def test_open_loop_hydraulic_run_matches_the_linear_damper(car, linear_hydraulic):
    road = sa.roads.Chirp()
    linear = sa.simulate(car, sa.dampers.Linear(LINEAR_EQUIVALENT), sa.control.Passive(), road,
                         signals=[])
    hydraulic = sa.simulate(car, linear_hydraulic, sa.control.Passive(), road,
                            signals=["valve_opening"])
    assert np.all(hydraulic["valve_opening"] == 0.0)  # Passive keeps the bypass closed
    assert hydraulic.summary["body_acceleration_rms"][0] == pytest.approx(
        linear.summary["body_acceleration_rms"][0], rel=1e-2)
    assert hydraulic.diagnostics == []


def test_closed_loop_hydraulic_run_matches_the_two_state_damper(car, linear_hydraulic):
    road = sa.roads.Chirp()
    soft = float(linear_hydraulic.equivalent_coefficient(1.0, 1.0))
    two_state = sa.simulate(car, sa.dampers.TwoState(soft, LINEAR_EQUIVALENT),
                            sa.control.SignSwitching(), road, signals=[])
    hydraulic = sa.simulate(car, linear_hydraulic, sa.control.SignSwitching(), road,
                            signals=["valve_opening", "damping_demand"])
    np.testing.assert_array_equal(hydraulic["valve_opening"][0],
                                  1.0 - hydraulic["damping_demand"][0])
    assert hydraulic.summary["body_acceleration_rms"][0] == pytest.approx(
        two_state.summary["body_acceleration_rms"][0], rel=1e-2)


@pytest.mark.parametrize("critical", [1e3, 1e6])
def test_fast_hydraulic_engine_agrees_with_the_exact_valve_solve(car, critical):
    damper = sa.dampers.Hydraulic(critical_flow_number=critical, time_constant=0.005)
    road = sa.roads.Chirp()
    fast = sa.simulate(car, damper, sa.control.SignSwitching(), road, signals=[])
    ref = sa.simulate(car, damper, sa.control.SignSwitching(), road, signals=[],
                      method="reference")
    for key in ("body_acceleration_rms", "body_acceleration_peak", "tyre_force_rms"):
        assert fast.summary[key][0] == pytest.approx(ref.summary[key][0], rel=5e-3), key


def test_valve_opening_follows_its_first_order_lag(car):
    tau = 0.01
    damper = sa.dampers.Hydraulic(critical_flow_number=1e6, time_constant=tau, max_speed=10.0)
    result = sa.simulate(car, damper, sa.control.SignSwitching(), sa.roads.Chirp(),
                         signals=["valve_opening", "damping_demand"])
    demand = result["damping_demand"][0]
    opening = result["valve_opening"][0]
    dt = result.time[1]
    switches = np.flatnonzero(np.diff(demand)) + 1
    start = switches[2]
    length = min(switches[3] - start, int(3 * tau / dt))
    target = 1.0 - demand[start]
    expected = target + (opening[start] - target) * np.exp(-np.arange(length) * dt / tau)
    np.testing.assert_allclose(opening[start:start + length], expected, atol=1e-12)


def test_table_overrun_is_reported_and_strict_raises(car):
    damper = sa.dampers.Hydraulic(max_speed=0.5)
    with pytest.warns(sa.SemiactiveWarning, match="left the speed range of its force") as warned:
        result = sa.simulate(car, damper, sa.control.Passive(), sa.roads.Chirp(), signals=[])
    assert len(warned) == 1
    assert len(result.diagnostics) == 1
    assert "raise Hydraulic(max_speed=...)" in result.diagnostics[0]
    with pytest.raises(sa.SimulationError, match="left the speed range of its force"):
        sa.simulate(car, damper, sa.control.Passive(), sa.roads.Chirp(), signals=[],
                    strict=True)


@pytest.mark.parametrize("field, value, message", [
    ("rod_diameter", 0.04, "`rod_diameter`=0.04 m is not smaller than `piston_diameter`"),
    ("flow_rate", 0.0, "`flow_rate`.*> 0"),
    ("pressure_drop", -1.0, "`pressure_drop`.*> 0"),
    ("density", 0.0, "`density`.*> 0"),
    ("kinematic_viscosity", -2e-5, "`kinematic_viscosity`.*> 0"),
    ("critical_flow_number", 0.0, "`critical_flow_number`.*> 0"),
    ("time_constant", -0.005, "`time_constant`.*>= 0"),
    ("leakage_fraction", 1.5, "`leakage_fraction`.*\\[0, 1\\]"),
    ("sizing", "laminar", "`sizing`='laminar' is not one of"),
])
def test_bad_hydraulic_parameters_are_refused(field, value, message):
    with pytest.raises(sa.ParameterError, match=message):
        sa.dampers.Hydraulic(**{field: value})


def test_opening_outside_the_unit_interval_is_refused():
    with pytest.raises(sa.ParameterError, match="`opening`.*\\[0, 1\\]"):
        sa.dampers.Hydraulic().force(1.0, opening=1.2)


def test_exact_integrator_refuses_the_nonlinear_damper(car):
    with pytest.raises(sa.IncompatibleComponentsError, match="nonlinear"):
        sa.simulate(car, sa.dampers.Hydraulic(), sa.control.Passive(), sa.roads.Chirp(),
                    integrator="exact")


def test_batch_over_the_force_law_equals_single_runs(car):
    critical = np.array([1e3, 1e6])
    batch = sa.simulate(car, sa.dampers.Hydraulic(critical_flow_number=critical),
                        sa.control.SignSwitching(), sa.roads.Chirp(), signals=[])
    for i, value in enumerate(critical):
        single = sa.simulate(car, sa.dampers.Hydraulic(critical_flow_number=value),
                             sa.control.SignSwitching(), sa.roads.Chirp(), signals=[])
        assert batch.summary["body_acceleration_rms"][i] == \
            single.summary["body_acceleration_rms"][0]


def _forms(damper, car):
    from semiactive.engine import batch
    plan = batch.plan(car, damper, sa.control.SignSwitching(), sa.roads.Chirp(), duration=0.1,
                      dt=1e-3, signals=[], integrator="auto", initial_state=None,
                      comfort_weighting="Wk")
    return [form.__name__ for form in plan.damper_forms], plan


def test_engine_runs_a_near_laminar_damper_by_its_series_and_others_by_the_table(car):
    assert _forms(sa.dampers.Hydraulic(critical_flow_number=1e6), car)[0] == [
        "NearLaminarHydraulic"]
    assert _forms(sa.dampers.Hydraulic(), car)[0] == ["Hydraulic"]
    names, plan = _forms(sa.dampers.Hydraulic(critical_flow_number=np.array([1e6, 1e3, 1e6])),
                         car)
    assert [names[f] for f in plan.form_of_table[plan.table_of_case]] == [
        "NearLaminarHydraulic", "Hydraulic", "NearLaminarHydraulic"]

    class OwnHydraulic(sa.dampers.Hydraulic):
        """A user's hydraulic damper, whose laws may be its own: it keeps them."""

    class OwnLinear(sa.dampers.Linear):
        """A user's linear damper: it keeps its laws too."""

    assert OwnHydraulic(critical_flow_number=1e6).engine_form() is OwnHydraulic
    assert OwnLinear().engine_form() is OwnLinear
    assert sa.dampers.Linear().engine_form() is sa.dampers.TwoState


def test_the_kernels_force_is_the_exact_valve_solve_within_the_forms_error(car):
    """The damper force the kernel ran, at the speeds and openings it ran them, against the
    exact parallel-valve solve: within the series' 2e-8 for the seed's damper (near-laminar),
    within the table's 0.6 % (and visibly off it) at Amesim's default."""
    for number, bound, least in ((1e6, 1e-7, 0.0), (1e3, 6e-3, 1e-4)):
        damper = sa.dampers.Hydraulic(critical_flow_number=number, time_constant=0.005)
        run = sa.simulate(car, damper, sa.control.SignSwitching(), sa.roads.Chirp(),
                          signals=["damper_force", "suspension_velocity", "valve_opening"])
        velocity, opening = run["suspension_velocity"][0], run["valve_opening"][0]
        assert 0.05 < np.mean((opening > 0.01) & (opening < 0.99))  # the valve moves
        moving = np.abs(velocity) > 1e-3
        exact = -damper.force(velocity[moving], opening[moving])  # on the body
        error = np.abs(run["damper_force"][0][moving] / exact - 1.0)
        assert least <= error.max() < bound, (number, error.max())
