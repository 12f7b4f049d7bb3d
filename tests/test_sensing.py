"""Sensing and timing a car has: production sensors with the ECU's estimation, seeded noise,
computation delay, rate limits and hysteresis, the neutral position of the ride-height sensor."""

import dataclasses

import numpy as np
import pytest

import semiactive as sa

ROAD = sa.roads.ISO8608(road_class="C", speed=20.0, length=100.0, seed=5)
DAMPER = sa.dampers.TwoState(100.0, 3000.0)


def run(car, law, damper=DAMPER, **options):
    options.setdefault("dt", 1e-3)
    options.setdefault("signals", ["damping_demand", "body_velocity"])
    return sa.simulate(car, damper, law, ROAD, **options)


def test_the_estimator_recovers_the_velocities_of_a_harmonic_motion():
    """Body at 1.5 Hz, wheel at 11 Hz: the ECU's estimates from a noise-free ride-height
    sensor and accelerometers follow the true velocities after the filters settle."""
    from semiactive.control.measurements import (
        BODY_VELOCITY, DEFLECTION_VELOCITY, TYRE_DEFLECTION, WHEEL_VELOCITY)
    from semiactive.control.sensing import N_ESTIMATOR, measure

    period = 1e-3
    sensing = sa.control.Sensing(mode="production", integration_cutoff=0.05,
                                 derivative_cutoff=100.0).vector(period)
    car = np.array([350.0, 30.0, 35373.0, 250000.0, 50.0])
    t = np.arange(40000) * period
    wb, ww = 2 * np.pi * 1.5, 2 * np.pi * 11.0
    x, vx, ax = 0.02 * np.sin(wb * t), 0.02 * wb * np.cos(wb * t), -0.02 * wb**2 * np.sin(wb * t)
    y, vy, ay = 0.005 * np.sin(ww * t), 0.005 * ww * np.cos(ww * t), -0.005 * ww**2 * np.sin(ww * t)
    estimator = np.zeros(N_ESTIMATOR)
    estimates = np.empty((t.size, 3))
    for k in range(t.size):
        m = measure(estimator, sensing, x[k], vx[k], y[k], vy[k], 0.0, ax[k], ay[k],
                    *car[[0, 1, 3]], 0.0, 1.0, 0, k)
        estimates[k] = m[BODY_VELOCITY], m[WHEEL_VELOCITY], m[DEFLECTION_VELOCITY]
    settled = t > 30.0  # the leaky integral forgets its start in 1 / (2 pi f_i) = 3.2 s
    # the steady-state response of each discrete filter (its z-transform at e^{j w T})
    # predicts the estimation error of each harmonic exactly
    lag = lambda w: np.exp(-1j * w * period)  # noqa: E731
    d, g = sensing[6], sensing[7]
    b = sensing[5]
    integral = lambda w: g / (1 - d * lag(w)) * (1j * w)  # noqa: E731
    derivative = lambda w: (1 - b) * (1 - lag(w)) / period / (1 - b * lag(w)) / (1j * w)  # noqa
    cases = ((vx, [(0.02 * wb, wb, integral)]), (vy, [(0.005 * ww, ww, integral)]),
             (vx - vy, [(0.02 * wb, wb, derivative), (-0.005 * ww, ww, derivative)]))
    for j, (true, harmonics) in enumerate(cases):
        error = estimates[settled, j] - true[settled]
        predicted = np.sqrt(sum(abs(a * (h(w) - 1)) ** 2 / 2 for a, w, h in harmonics))
        assert np.sqrt(np.mean(error**2)) == pytest.approx(predicted, rel=0.05), j
        assert predicted < 0.15 * np.sqrt(np.mean(true[settled] ** 2))
    tyre = -(350.0 * ax + 30.0 * ay) / 250000.0
    m = measure(estimator, sensing, x[-1], vx[-1], y[-1], vy[-1], 0.0, ax[-1], ay[-1],
                *car[[0, 1, 3]], 0.0, 1.0, 0, t.size)
    assert m[TYRE_DEFLECTION] == pytest.approx(tyre[-1])


def test_better_estimation_filters_bring_production_sensing_towards_ideal(car):
    ideal = run(car, sa.control.Skyhook()).summary["body_acceleration_rms"][0]
    gaps = []
    for derivative, integration in ((30.0, 0.2), (300.0, 0.02)):
        sensing = sa.control.Sensing(mode="production", derivative_cutoff=derivative,
                                     integration_cutoff=integration)
        sensed = run(car, sa.control.Skyhook(sensing=sensing))
        gaps.append(abs(sensed.summary["body_acceleration_rms"][0] / ideal - 1.0))
    assert gaps[1] < gaps[0] and gaps[1] < 0.02


def test_sensor_noise_is_seeded_and_identical_in_the_engine_and_the_reference(car):
    law = sa.control.Skyhook(period=2e-3, sensing=sa.control.Sensing.production(seed=7))
    a = run(car, law)
    b = run(car, law)
    np.testing.assert_array_equal(a["damping_demand"], b["damping_demand"])
    other = run(car, dataclasses.replace(law, sensing=sa.control.Sensing.production(seed=8)))
    assert not np.array_equal(a["damping_demand"], other["damping_demand"])
    road = sa.roads.ISO8608(road_class="C", speed=20.0, length=40.0, seed=5)
    fast = sa.simulate(car, DAMPER, law, road, dt=5e-4, signals=[])
    ref = sa.simulate(car, DAMPER, law, road, dt=5e-4, signals=[], method="reference")
    assert fast.summary["body_acceleration_rms"][0] == pytest.approx(
        ref.summary["body_acceleration_rms"][0], rel=5e-3)


def test_noise_changes_each_case_of_a_batch_differently(car):
    law = sa.control.Skyhook(sensing=sa.control.Sensing.production(seed=1))
    batch = sa.simulate(car, sa.dampers.TwoState(100.0, np.array([3000.0, 3000.0])), law, ROAD,
                        dt=1e-3, signals=["damping_demand"])
    assert not np.array_equal(batch["damping_demand"][0], batch["damping_demand"][1])


def test_delay_shifts_when_the_demand_acts(car):
    law = sa.control.SignSwitching(period=5e-3)
    delayed = dataclasses.replace(law, delay=10e-3)
    a = run(car, law, signals=["damping_demand"])
    b = run(car, delayed, signals=["damping_demand"])
    assert not np.array_equal(a["damping_demand"], b["damping_demand"])
    fast = sa.simulate(car, DAMPER, delayed, sa.roads.Chirp(), dt=5e-4, signals=[])
    ref = sa.simulate(car, DAMPER, delayed, sa.roads.Chirp(), dt=5e-4, signals=[],
                      method="reference")
    assert fast.summary["body_acceleration_rms"][0] == pytest.approx(
        ref.summary["body_acceleration_rms"][0], rel=5e-3)


def test_rate_limit_bounds_the_demand_change_per_sample(car):
    law = sa.control.Skyhook(gain=3000.0, period=2e-3, rate_limit=25.0)
    result = run(car, law, damper=sa.dampers.Continuous(100.0, 3000.0),
                 signals=["damping_demand", "body_jerk"])
    steps = np.abs(np.diff(result["damping_demand"][0]))
    assert steps.max() <= 25.0 * 2e-3 + 1e-12
    free = run(car, dataclasses.replace(law, rate_limit=None),
               damper=sa.dampers.Continuous(100.0, 3000.0), signals=["body_jerk"])
    assert result.summary["body_jerk_peak"][0] < free.summary["body_jerk_peak"][0]


def test_hysteresis_switches_less_often(car):
    plain = run(car, sa.control.SignSwitching(), signals=["damping_demand"])
    banded = run(car, sa.control.SignSwitching(hysteresis=2e-4), signals=["damping_demand"])
    switches = [np.count_nonzero(np.diff(r["damping_demand"][0])) for r in (plain, banded)]
    assert 0 < switches[1] < switches[0]


def test_stale_neutral_moves_the_switching_and_a_calibration_at_a_stop_removes_it(car):
    loaded = dataclasses.replace(car, sprung_mass=450.0)
    offset = sa.control.stale_neutral_offset(loaded, 350.0)
    assert offset == pytest.approx(-100.0 * 9.80665 / car.spring_stiffness)  # reads compression
    ideal = run(loaded, sa.control.SignSwitching(), signals=["damping_demand"])
    stale = run(loaded, sa.control.SignSwitching(
        sensing=sa.control.Sensing(neutral_offset=offset)), signals=["damping_demand"])
    calibrated = run(loaded, sa.control.SignSwitching(
        sensing=sa.control.Sensing(neutral_offset=offset, neutral_estimation="at_stops")),
        signals=["damping_demand"])
    filtered = run(loaded, sa.control.SignSwitching(
        sensing=sa.control.Sensing(neutral_offset=offset, neutral_estimation="filtered",
                                   neutral_time_constant=0.5)), signals=["damping_demand"])
    np.testing.assert_array_equal(calibrated["damping_demand"], ideal["damping_demand"])
    wrong = [np.mean(r["damping_demand"] != ideal["damping_demand"]) for r in (stale, filtered)]
    assert wrong[0] > 0.05 and wrong[1] < wrong[0]


@pytest.mark.parametrize("sensing, sensed", [
    (sa.control.Sensing(), False),
    (sa.control.Sensing.production(seed=3), True),
    (sa.control.Sensing(neutral_offset=-2e-3), True),
    (sa.control.Sensing(neutral_estimation="at_stops"), True),
])
def test_only_a_law_that_reads_through_the_sensing_model_gets_its_kernel(car, sensing, sensed):
    """The engine's kernel holds the sensing model's code exactly where the sensing is not
    exact (``sensing.is_exact``); the exact-sensing kernel reads the model's values."""
    from semiactive.engine import batch, fast

    law = sa.control.Skyhook(sensing=sensing)
    plan = batch.plan(car, DAMPER, law, ROAD, duration=1.0, dt=1e-3, signals=[],
                      integrator="auto", initial_state=None, comfort_weighting="Wk")
    kernel, _, _ = fast.prepare(plan, load=lambda kernel, arguments: kernel, maps=False)
    assert kernel.module.SENSED is sensed


@pytest.mark.parametrize("estimation", ["at_stops", "filtered"])
def test_a_neutral_estimation_without_an_error_runs_in_the_reference_as_in_the_engine(
        car, estimation):
    """A neutral estimation changes what the law reads even with no neutral error (the
    deflection is taken from the estimated neutral): the reference solver samples such a law
    with its estimator, as the engine does, instead of locating its switching events as if
    the sensing were exact (which gave 4x the engine's body acceleration RMS on the chirp)."""
    sensing = sa.control.Sensing(neutral_estimation=estimation, neutral_time_constant=0.5)
    assert not sensing.ideal
    law = sa.control.SignSwitching(sensing=sensing)
    loaded = dataclasses.replace(car, sprung_mass=450.0)
    start = np.array([0.01, 0.0, 0.002, 0.0])  # the neutral read at the start is off zero
    fast, ref = (sa.simulate(loaded, DAMPER, law, sa.roads.Chirp(), duration=3.0,
                             dt=5e-4, signals=[], initial_state=start, method=method)
                 for method in ("fast", "reference"))
    assert fast.summary["body_acceleration_rms"][0] == pytest.approx(
        ref.summary["body_acceleration_rms"][0], rel=1e-6)
