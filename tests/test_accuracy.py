"""The compiled engine against independent references: closed forms, the matrix exponential,
scipy's solve_ivp with event location."""

import math

import numpy as np
import pytest
from scipy.linalg import expm

import semiactive as sa
from semiactive.engine.linear import exact_step_matrices, hermite_input_weights, state_matrices
from semiactive.vehicle import transmissibility

DEFAULT_DT = 5e-4


def _scipy_maps(m1, m2, k1, k2, c2, c, dt):
    """(Phi, G) of one car (scalar values) from scipy's expm of the whole Van Loan block."""
    a, b = state_matrices(m1, m2, k1, k2, c2, c)
    block = np.zeros((8, 8))
    block[:4, :4] = a
    block[:4, 4] = b
    for j in range(4, 7):
        block[j, j + 1] = 1.0
    expected = expm(block * dt)
    # the block's top rows are Phi and the moments that make G
    moments = np.stack([expected[:4, 4 + j] * math.factorial(j) for j in range(4)], axis=-1)
    return expected[:4, :4], moments @ hermite_input_weights(k2, c2, dt)


def test_compiled_matrix_exponential_matches_scipy():
    car, coefficients = (350.0, 30.0, 35373.0, 250000.0, 50.0), np.array([0.0, 2200.0, 3e4])
    for dt in (1e-5, 5e-4, 5e-3):
        phi, gain = exact_step_matrices(*car, coefficients, dt)
        for i, c in enumerate(coefficients):
            expected_phi, expected_gain = _scipy_maps(*car, c, dt)
            np.testing.assert_allclose(phi[i], expected_phi, rtol=1e-12,
                                       atol=1e-13 * np.abs(expected_phi).max())
            np.testing.assert_allclose(gain[i], expected_gain, rtol=1e-12,
                                       atol=1e-13 * np.abs(expected_gain).max())


def test_exact_maps_match_scipy_where_damping_dominates_the_natural_rates():
    """A light car on a huge damper: the car's scales would raise the block's norm here (30
    squarings to 39), so the maps are taken without them; with them G was 5e-4 off."""
    values, dt = (0.382, 0.0418, 9.14, 2.08e8, 6.85e4, 8.72e7), 0.0234
    expected_phi, expected_gain = _scipy_maps(*values, dt)
    phi, gain = exact_step_matrices(*values, dt)
    assert np.abs(phi - expected_phi).max() <= 1e-9 * np.abs(expected_phi).max()
    assert np.abs(gain - expected_gain).max() <= 1e-6 * np.abs(expected_gain).max()


@pytest.mark.parametrize("controller", [sa.control.Passive(), sa.control.SignSwitching()],
                         ids=["passive", "semi-active"])
def test_seed_chirp_within_half_a_percent_of_the_reference(car, two_state, controller):
    road = sa.roads.Chirp()
    fast = sa.simulate(car, two_state, controller, road, signals=[])
    ref = sa.simulate(car, two_state, controller, road, signals=[], method="reference")
    assert fast.provenance["dt"] == DEFAULT_DT
    for key in ("body_acceleration_rms", "body_acceleration_peak"):
        assert fast.summary[key][0] == pytest.approx(ref.summary[key][0], rel=5e-3), key


def test_fast_engine_converges_to_the_reference(car, two_state):
    road = sa.roads.Chirp()
    controller = sa.control.SignSwitching()
    errors = []
    for dt in (2e-3, 1e-3, 5e-4, 2.5e-4):
        fast = sa.simulate(car, two_state, controller, road, dt=dt, signals=[])
        ref = sa.simulate(car, two_state, controller, road, dt=dt, signals=[],
                          method="reference")
        errors.append(abs(fast.summary["body_acceleration_rms"][0]
                          / ref.summary["body_acceleration_rms"][0] - 1))
    assert all(later < earlier for earlier, later in zip(errors, errors[1:]))
    order = np.log(errors[0] / errors[-1]) / np.log(8.0)
    assert order > 0.9  # first order: the sampled switching lags the surface by up to dt


def test_passive_sine_matches_the_analytic_transmissibility(car):
    damper = sa.dampers.Linear(2200.0)
    for frequency in (0.8, 1.5, 4.0, 12.0):
        road = sa.roads.Sine(amplitude=0.01, frequency=frequency)
        periods = max(20, int(np.ceil(20 * frequency)))
        result = sa.simulate(car, damper, sa.control.Passive(), road,
                             duration=round(periods / frequency, 6), dt=2e-4,
                             signals=["body_acceleration", "tyre_force"])
        t = result.time
        last = t > t[-1] - 5.0 / frequency  # steady state: transients died out
        basis = np.column_stack([np.sin(2 * np.pi * frequency * t[last]),
                                 np.cos(2 * np.pi * frequency * t[last])])
        expected = transmissibility(car, 2200.0, [frequency])
        for name in ("body_acceleration", "tyre_force"):
            (s, c), *_ = np.linalg.lstsq(basis, result[name][0, last], rcond=None)
            measured = (c - 1j * s) * 1j  # response to a sine: Im(H e^{jwt}) = Re(-jH e^{jwt})
            assert measured == pytest.approx(0.01 * expected[name][0], rel=1e-4), (name,
                                                                                 frequency)


def test_step_response_matches_the_matrix_exponential(car):
    """Ideal step of height h at t0: s(t) = s_inf + e^{A (t - t0)} (s(t0+) - s_inf), with
    s_inf = [h, 0, h, 0] and s(t0+) the rest state plus the tyre-damping impulse c2 h / m2."""
    h, t0 = 0.05, 0.5
    a, _ = state_matrices(car.sprung_mass, car.unsprung_mass, car.spring_stiffness,
                          car.tyre_stiffness, car.tyre_damping, 2200.0)
    s_inf = np.array([h, 0.0, h, 0.0])
    s_plus = np.array([0.0, 0.0, 0.0, car.tyre_damping * h / car.unsprung_mass])
    errors = []
    for dt in (1e-3, 5e-4, 2.5e-4):
        result = sa.simulate(car, sa.dampers.Linear(2200.0), sa.control.Passive(),
                             sa.roads.Step(height=h, time=t0), duration=2.0, dt=dt,
                             signals=["body_displacement", "wheel_displacement"])
        t = result.time
        after = t >= t0 + 0.1
        exact = np.array([s_inf + expm(a * (ti - t0)) @ (s_plus - s_inf) for ti in t[after]])
        assert np.all(result["body_displacement"][0, t < t0] == 0.0)
        errors.append(max(np.abs(result["body_displacement"][0, after] - exact[:, 0]).max(),
                          np.abs(result["wheel_displacement"][0, after] - exact[:, 2]).max()))
    # the sampled step is a one-step ramp ending at t0: an O(dt) shift of the response
    assert errors[0] < 1.5 * h * 1e-2
    assert errors[1] < 0.6 * errors[0] and errors[2] < 0.6 * errors[1]


def test_reference_solver_matches_the_matrix_exponential_step(car):
    h, t0 = 0.05, 0.5
    a, _ = state_matrices(car.sprung_mass, car.unsprung_mass, car.spring_stiffness,
                          car.tyre_stiffness, car.tyre_damping, 2200.0)
    s_inf = np.array([h, 0.0, h, 0.0])
    s_plus = np.array([0.0, 0.0, 0.0, car.tyre_damping * h / car.unsprung_mass])
    result = sa.simulate(car, sa.dampers.Linear(2200.0), sa.control.Passive(),
                         sa.roads.Step(height=h, time=t0), duration=2.0, dt=1e-3,
                         method="reference")
    t = result.time
    after = t >= t0
    exact = np.array([s_inf + expm(a * (ti - t0)) @ (s_plus - s_inf) for ti in t[after]])
    np.testing.assert_allclose(result["body_displacement"][0, after], exact[:, 0], atol=1e-9)
    np.testing.assert_allclose(result["wheel_velocity"][0, after], exact[:, 3], atol=1e-8)


def _order(errors, ratio=2.0):
    return np.log(errors[:-1] / errors[1:]) / np.log(ratio)


@pytest.mark.parametrize("integrator", ["exact", "rk4"])
def test_convergence_order_of_each_integrator(car, integrator):
    """Smooth road, passive linear damper: both integrators are fourth order (exact mechanics
    with a cubic-Hermite road for 'exact'; RK4 on the same road model for 'rk4')."""
    road = sa.roads.Chirp(start_frequency=2.0, end_frequency=6.0, sweep_rate=2.0)
    kwargs = dict(duration=2.0, signals=["body_acceleration", "wheel_displacement"],
                  integrator=integrator)
    damper = sa.dampers.Linear(2200.0)
    finest = sa.simulate(car, damper, sa.control.Passive(), road, dt=2.5e-5, **kwargs)
    errors = []
    for dt in (2e-3, 1e-3, 5e-4):
        result = sa.simulate(car, damper, sa.control.Passive(), road, dt=dt, **kwargs)
        stride = round(dt / 2.5e-5)
        errors.append(np.abs(result["wheel_displacement"][0]
                             - finest["wheel_displacement"][0, ::stride]).max())
    order = _order(np.array(errors))
    assert np.all(order > 3.5) and np.all(order < 4.6), order


def test_lagged_two_state_damper_converges_to_the_reference(car):
    damper = sa.dampers.TwoState(c_min=22.0, c_max=2200.0, time_constant=0.01)
    road = sa.roads.Chirp()
    ref = sa.simulate(car, damper, sa.control.SignSwitching(), road, dt=1e-3, signals=[],
                      method="reference")
    errors = []
    for dt in (1e-3, 5e-4, 2.5e-4):
        fast = sa.simulate(car, damper, sa.control.SignSwitching(), road, dt=dt, signals=[])
        assert fast.provenance["integrator"] == "rk4"
        errors.append(abs(fast.summary["body_acceleration_rms"][0]
                          / ref.summary["body_acceleration_rms"][0] - 1))
    assert errors[-1] < 2e-3
    assert errors[2] < errors[1] < errors[0]


def test_sampled_control_matches_the_reference_with_the_same_sampling(car, two_state):
    """With a control period the reference samples and holds the demand like the engine:
    what remains is integration error only."""
    controller = sa.control.SignSwitching(period=0.02)
    fast = sa.simulate(car, two_state, controller, sa.roads.Chirp(), signals=[])
    ref = sa.simulate(car, two_state, controller, sa.roads.Chirp(), signals=[],
                      method="reference")
    assert ref.provenance["control"] == "sampled every 0.02 s"
    for key in ("body_acceleration_rms", "body_acceleration_peak"):
        assert fast.summary[key][0] == pytest.approx(ref.summary[key][0], rel=2e-4), key
    continuous = sa.simulate(car, two_state, sa.control.SignSwitching(), sa.roads.Chirp(),
                             signals=[], method="reference")
    assert abs(continuous.summary["body_acceleration_rms"][0]
               / ref.summary["body_acceleration_rms"][0] - 1) > 5e-3


@pytest.mark.parametrize("road", [sa.roads.Step(height=0.05, time=0.5),
                                  sa.roads.Bump(height=0.05, length=1.0, speed=10.0)],
                         ids=["step", "bump"])
def test_reference_solver_handles_a_car_at_rest_before_the_input(car, two_state, road):
    """At rest the switching function is identically zero: the event must not fire forever."""
    ref = sa.simulate(car, two_state, sa.control.SignSwitching(), road, duration=3.0,
                      signals=[], method="reference")
    fast = sa.simulate(car, two_state, sa.control.SignSwitching(), road, duration=3.0,
                       signals=[])
    assert fast.summary["body_acceleration_rms"][0] == pytest.approx(
        ref.summary["body_acceleration_rms"][0], rel=5e-3)
