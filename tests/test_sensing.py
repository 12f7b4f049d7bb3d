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


def test_noise_free_production_sensing_tracks_the_true_body_velocity(car):
    sensing = sa.control.Sensing(mode="production", integration_cutoff=0.05)
    ideal = run(car, sa.control.Skyhook())
    sensed = run(car, sa.control.Skyhook(sensing=sensing))
    # the leaky integral of the accelerometer misses only the slow drift of the body
    assert sensed.summary["body_acceleration_rms"][0] == pytest.approx(
        ideal.summary["body_acceleration_rms"][0], rel=0.03)
    agreement = np.mean(sensed["damping_demand"] == ideal["damping_demand"])
    assert agreement > 0.9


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
