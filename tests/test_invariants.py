"""Physics invariants every run must satisfy."""

import numpy as np
import pytest

import semiactive as sa
from semiactive.vehicle import STANDARD_GRAVITY


def _cumulative(values, time):
    """Cumulative trapezoid integral of ``values`` over ``time``, starting at 0."""
    return np.concatenate([[0.0], np.cumsum(0.5 * (values[1:] + values[:-1]) * np.diff(time))])


def _energy_terms(car, result):
    """(stored energy, road work, tyre dissipation) of case 0 over time [J], from the states
    and the road alone (no damper signal): the damper's dissipation is road work - tyre
    dissipation - (stored - stored at 0)."""
    t = result.time
    x, vx, y, vy = (result[n][0] for n in ("body_displacement", "body_velocity",
                                           "wheel_displacement", "wheel_velocity"))
    z, vz = result["road_displacement"][0], result["road_velocity"][0]
    stored = (0.5 * car.sprung_mass * vx**2 + 0.5 * car.unsprung_mass * vy**2
              + 0.5 * car.spring_stiffness * (x - y)**2 + 0.5 * car.tyre_stiffness * (z - y)**2)
    return (stored, _cumulative(result["tyre_force"][0] * vz, t),
            _cumulative(car.tyre_damping * (vz - vy)**2, t))


def test_released_from_the_unloaded_position_both_masses_fall_at_g(car):
    """Coordinates are measured from static equilibrium: at the unloaded position (springs
    relaxed) the dynamic forces are minus the static loads, so both masses start in free fall,
    and the total tyre load is zero."""
    spring, tyre = car.static_deflections()
    result = sa.simulate(car, sa.dampers.Linear(2200.0), sa.control.Passive(),
                         sa.roads.Sine(amplitude=0.0), duration=10.0,
                         initial_state=[spring + tyre, 0.0, tyre, 0.0])
    assert result["body_acceleration"][0, 0] == pytest.approx(-STANDARD_GRAVITY, rel=1e-12)
    assert result["spring_force"][0, 0] == pytest.approx(-car.sprung_mass * STANDARD_GRAVITY)
    assert result["tyre_force"][0, 0] + car.static_tyre_load == pytest.approx(0.0, abs=1e-9)
    # and it settles at the static equilibrium
    assert abs(result["body_displacement"][0, -1]) < 1e-6 * (spring + tyre)


@pytest.mark.parametrize("damper, controller", [
    (sa.dampers.TwoState(22.0, 2200.0), sa.control.Passive()),
    (sa.dampers.TwoState(22.0, 2200.0), sa.control.SignSwitching()),
    (sa.dampers.TwoState(22.0, 2200.0, time_constant=0.01), sa.control.SignSwitching()),
    (sa.dampers.Hydraulic(time_constant=0.005), sa.control.SignSwitching()),
], ids=["passive", "semi-active", "lagged", "hydraulic"])
def test_energy_balance(car, damper, controller):
    """Work done by the road = energy stored + dissipated in the damper and the tyre, with the
    damper's dissipation taken from the recorded damper force."""
    result = sa.simulate(car, damper, controller, sa.roads.Chirp(), dt=1e-4)
    stored, road_work, tyre_loss = _energy_terms(car, result)
    damper_loss = -_cumulative(result["damper_force"][0] * result["suspension_velocity"][0],
                               result.time)[-1]
    balance = road_work[-1] - damper_loss - tyre_loss[-1] - (stored[-1] - stored[0])
    road_power = np.abs(result["tyre_force"][0] * result["road_velocity"][0])
    assert abs(balance) < 2e-3 * _cumulative(road_power, result.time)[-1]
    assert damper_loss > 0.1 * road_work[-1]


WINDOW = 0.005
"""Window over which the damper's dissipation is checked to grow [s]."""


def _window_dissipation(car, result):
    """Energy the damper took out in each ``WINDOW`` of the run [J], from the balance of the
    states and the road (``_energy_terms``), not from the damper's force."""
    stored, road_work, tyre_loss = _energy_terms(car, result)
    dissipated = road_work - tyre_loss - (stored - stored[0])
    step = round(WINDOW / (result.time[1] - result.time[0]))
    return dissipated[step::step] - dissipated[:-step:step]


@pytest.mark.parametrize("damper", [sa.dampers.TwoState(22.0, 2200.0),
                                    sa.dampers.TwoState(0.0, 3000.0, time_constant=0.01),
                                    sa.dampers.Hydraulic(max_speed=1.0)],
                         ids=["ideal", "lagged", "hydraulic beyond its table"])
@pytest.mark.filterwarnings("ignore::semiactive.exceptions.SemiactiveWarning")  # the overrun
def test_semi_active_damper_never_injects_energy(car, damper):
    """The energy the damper takes out, inferred from the energy balance of the run, grows in
    every 5 ms window (to the integration error of the balance, 1e-4 of a mean window's); an
    active actuator under the same check is caught injecting energy."""
    result = sa.simulate(car, damper, sa.control.SignSwitching(), sa.roads.Chirp(), dt=1e-4,
                         signals=["body_displacement", "body_velocity", "wheel_displacement",
                                  "wheel_velocity", "road_displacement", "road_velocity",
                                  "tyre_force", "damping_coefficient"])
    windows = _window_dissipation(car, result)
    assert windows.min() > -1e-4 * windows.mean()
    c_min, c_max = damper.coefficient_range()
    assert np.all(result["damping_coefficient"][0] >= c_min - 1e-9)
    assert np.all(result["damping_coefficient"][0] <= c_max + 1e-9)
    active = sa.simulate(car, sa.dampers.Active(max_force=2000.0), sa.control.ActiveLQR(),
                         sa.roads.Chirp(), dt=1e-4)
    assert _window_dissipation(car, active).min() < -1e-2 * windows.mean()


def test_two_state_held_firm_equals_the_linear_damper(car):
    road = sa.roads.Chirp()
    linear = sa.simulate(car, sa.dampers.Linear(2200.0), sa.control.Passive(), road)
    held = sa.simulate(car, sa.dampers.TwoState(c_min=22.0, c_max=2200.0),
                       sa.control.Passive(), road)
    for name in ("body_acceleration", "wheel_displacement", "tyre_force"):
        np.testing.assert_array_equal(held[name], linear[name])


def test_switching_between_equal_levels_equals_the_linear_damper(car):
    road = sa.roads.Bump()
    linear = sa.simulate(car, sa.dampers.Linear(1500.0), sa.control.Passive(), road,
                         duration=2.0)
    switching = sa.simulate(car, sa.dampers.TwoState(c_min=1500.0, c_max=1500.0),
                            sa.control.SignSwitching(), road, duration=2.0)
    np.testing.assert_allclose(switching["body_acceleration"], linear["body_acceleration"],
                               rtol=0, atol=1e-12)
    assert set(np.unique(switching["damping_demand"])) == {0.0, 1.0}


def test_seed_law_is_firm_exactly_when_the_eq2_terms_oppose(car, two_state):
    result = sa.simulate(car, two_state, sa.control.SignSwitching(), sa.roads.Chirp())
    spring, damper_term = (result["spring_force"][0],
                           -2200.0 * result["suspension_velocity"][0])
    firm = result["damping_demand"][0] == 1.0
    opposed = spring * damper_term < 0
    np.testing.assert_array_equal(firm, opposed)
    assert 0.2 < firm.mean() < 0.8
