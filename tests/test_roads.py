import dataclasses

import numpy as np
import pytest

import semiactive as sa


ROADS = [sa.roads.Chirp(), sa.roads.Sine(amplitude=0.02, frequency=3.0, phase=0.3),
         sa.roads.Step(height=0.05, time=0.5, rise_time=0.1),
         sa.roads.Bump(height=0.05, length=1.0, speed=12.5, start_time=0.5)]


@pytest.mark.parametrize("road", ROADS, ids=lambda r: type(r).__name__)
def test_velocity_is_the_exact_derivative(road):
    t = np.linspace(0.01, 9.9, 2001)
    h = 1e-6
    numeric = (road.displacement(t + h) - road.displacement(t - h)) / (2 * h)
    scale = np.max(np.abs(road.velocity(t)))
    np.testing.assert_allclose(road.velocity(t), numeric, atol=1e-6 * scale)


def test_chirp_is_the_seed_variable_sinusoid():
    chirp = sa.roads.Chirp()
    assert chirp.natural_duration == pytest.approx(10.0)
    np.testing.assert_allclose(chirp.frequency([0.0, 5.0, 10.0, 12.0]), [0.5, 1.5, 2.5, 2.5])
    t = np.linspace(0, 10, 200001)
    assert np.max(np.abs(chirp.displacement(t))) == pytest.approx(0.1, rel=1e-6)
    # zero crossings are spaced by half the instantaneous period
    crossings = t[1:][np.diff(np.sign(chirp.displacement(t))) != 0]
    mid = 0.5 * (crossings[1:] + crossings[:-1])
    np.testing.assert_allclose(1 / (2 * np.diff(crossings)), chirp.frequency(mid), rtol=1e-3)


def test_phase_is_continuous_after_the_sweep():
    chirp = sa.roads.Chirp(end_frequency=1.0, sweep_rate=0.5)
    t = np.array([1.0 - 1e-9, 1.0 + 1e-9])
    assert abs(np.diff(chirp.displacement(t))[0]) < 1e-8


def test_ideal_step_and_its_breakpoint():
    step = sa.roads.Step(height=0.05, time=0.5)
    np.testing.assert_array_equal(step.displacement([0.4, 0.5, 0.6]), [0.0, 0.05, 0.05])
    assert step.breakpoints() == (0.5,)


def test_bump_shape():
    bump = sa.roads.Bump(height=0.05, length=1.0, speed=10.0, start_time=0.5)
    np.testing.assert_allclose(bump.displacement([0.4, 0.55, 0.6, 0.7]), [0, 0.05, 0, 0],
                               atol=1e-15)


def test_bad_road_parameters_are_refused():
    with pytest.raises(sa.ParameterError, match="`end_frequency`.*below"):
        sa.roads.Chirp(start_frequency=3.0, end_frequency=1.0)
    with pytest.raises(sa.ParameterError, match="`sweep_rate`.*> 0"):
        sa.roads.Chirp(sweep_rate=0.0)
    with pytest.raises(sa.ParameterError, match="`speed`.*> 0"):
        sa.roads.Bump(speed=-1.0)
    with pytest.raises(sa.ParameterError, match="`rise_time`.*>= 0"):
        sa.roads.Step(rise_time=-0.1)
    with pytest.raises(sa.ParameterError, match="`amplitude`.*finite"):
        sa.roads.Sine(amplitude=np.nan)


def test_a_batch_of_roads_is_not_evaluated_directly():
    chirp = sa.roads.Chirp(amplitude=np.array([0.1, 0.2]))
    with pytest.raises(sa.ParameterError, match="`amplitude` is an array"):
        chirp.displacement([0.0, 1.0])
    with pytest.raises(sa.ParameterError, match="`amplitude` is an array"):  # found once, kept
        chirp.velocity(0.5)
    t = np.linspace(0.0, 10.0, 101)
    np.testing.assert_allclose(dataclasses.replace(chirp, amplitude=0.2).displacement(t),
                               2.0 * dataclasses.replace(chirp, amplitude=0.1).displacement(t),
                               rtol=1e-12, atol=1e-15)


def test_a_batch_of_control_periods_is_refused():
    with pytest.raises(sa.ParameterError, match="`period` is an array"):
        sa.control.SignSwitching(period=np.array([1e-3, 2e-3]))
