"""The reference solver's closed-form segments (``engine.piecewise``) against independent
solutions: DOP853 with event location on the same switching car, and the linear car's
frequency response."""

import numpy as np
import pytest
from scipy.linalg import expm

import semiactive as sa
from semiactive.engine import piecewise, reference
from semiactive.studies import frequency as freq

CAR = sa.parameter_set("goszczak2020")
CAR_VALUES = np.array([CAR.sprung_mass, CAR.unsprung_mass, CAR.spring_stiffness,
                       CAR.tyre_stiffness, CAR.tyre_damping])
STATES = ["body_displacement", "body_velocity", "wheel_displacement", "wheel_velocity"]
SIGNALS = STATES + ["body_acceleration", "damper_force", "damping_coefficient", "damping_demand"]


def _sine_run(damper, controller, frequency=7.5, periods=12, steps=160, start=(0.002, 0, 0, 0)):
    dt = 1.0 / (frequency * steps)
    return sa.simulate(CAR, damper, controller, sa.roads.Sine(0.01, frequency, 0.3),
                       duration=periods * steps * dt, dt=dt, signals=SIGNALS,
                       comfort_weighting=None, method="reference", initial_state=list(start))


def test_a_segment_is_the_matrix_exponential_solution_plus_the_steady_response():
    mode = piecewise.Mode(CAR_VALUES, 1500.0, sa.roads.Sine(0.01, 3.0, 0.4))
    a = piecewise.system_matrix(CAR_VALUES, 1500.0)
    start = np.array([0.01, -0.2, 0.003, 0.5])
    t0, t = 0.37, np.array([0.37, 0.41, 0.9, 1.6])
    modal = mode.modal(t0, start)
    got = mode.states(t0, modal, t)
    for k, time in enumerate(t):  # free response by expm, forced one by the steady state
        p0, p = mode.steady_state(np.array([t0, time])).T
        expected = expm(a * (time - t0)) @ (start - p0) + p
        np.testing.assert_allclose(got[:, k], expected, rtol=1e-12, atol=1e-14)
        np.testing.assert_allclose(mode.states(t0, modal, time), expected, rtol=1e-12,
                                   atol=1e-14)
    # the steady response solves s' = A s + B u
    omega = 2 * np.pi * 3.0
    tau = np.linspace(0.0, 1.0, 7)
    u = np.array([0.01 * np.sin(omega * tau + 0.4), 0.01 * omega * np.cos(omega * tau + 0.4)])
    derivative = np.real(1j * omega * mode.steady[:, None] * np.exp(1j * omega * tau))
    np.testing.assert_allclose(derivative, a @ mode.steady_state(tau)
                               + piecewise.input_matrix(CAR_VALUES) @ u, rtol=1e-10, atol=1e-12)


@pytest.mark.parametrize("law, periods, control", [
    (sa.control.SignSwitching(), 12, "continuous (event location)"),
    (sa.control.Skyhook(), 3, "sampled every"),  # on-off: a demand held per grid step
])
def test_the_switching_car_matches_dop853(monkeypatch, law, periods, control):
    damper = sa.dampers.TwoState(22.0, 2200.0)
    closed = _sine_run(damper, law, periods=periods)
    assert closed.provenance["integrator"] == reference.CLOSED_FORM_NAME
    assert closed.provenance["control"].startswith(control)
    monkeypatch.setattr(piecewise, "segment_solver", lambda plan, case: None)
    dop = _sine_run(damper, law, periods=periods)
    assert dop.provenance["integrator"] == reference.SOLVER_NAME
    switches = np.count_nonzero(np.diff(dop["damping_demand"][0]))
    assert switches > 3 * periods  # the run switches about 4 times a period
    # the same switching instants: the demand agrees on every sample but those next to a
    # switch, where the two event times may fall on either side of a sample
    assert np.count_nonzero(closed["damping_demand"][0] != dop["damping_demand"][0]) <= 2
    for name in SIGNALS[:6]:
        a, b = closed[name][0], dop[name][0]
        assert np.max(np.abs(a - b)) <= 1e-7 * np.max(np.abs(b)), name


def test_the_linear_car_settles_on_its_frequency_response():
    frequency = 4.0
    run = _sine_run(sa.dampers.Linear(1800.0), sa.control.Passive(), frequency=frequency,
                    periods=50, steps=100)
    assert run.provenance["integrator"] == reference.CLOSED_FORM_NAME
    last = slice(-100, None)  # the last period, the start's transient long gone
    gain = np.sqrt(np.mean(run["body_acceleration"][0][last] ** 2)) / (0.01 / np.sqrt(2))
    expected = freq.analytic_gains(CAR, 1800.0, [frequency])["body_acceleration"][0]
    assert gain == pytest.approx(expected, rel=1e-9)


@pytest.mark.parametrize("damper, road", [
    (sa.dampers.TwoState(22.0, 2200.0, time_constant=0.004), sa.roads.Sine(0.01, 2.0)),
    (sa.dampers.TwoState(22.0, 2200.0), sa.roads.Chirp()),
])
def test_dop853_solves_what_has_no_closed_form(damper, road):
    result = sa.simulate(CAR, damper, sa.control.SignSwitching(), road, duration=0.2, dt=1e-3,
                         signals=["body_acceleration"], method="reference")
    assert result.provenance["integrator"] == reference.SOLVER_NAME


def test_checking_the_switching_event_at_many_times_at_once_gives_the_bits_of_one_by_one(
        monkeypatch):
    """The closed form checks the law's switching event at CHECKS_AT_ONCE times in one
    compiled call (``at_samples``); without it, call by call: the same switches, the same
    bits; and the damper force over all samples at once is the law's, call by call."""
    damper = sa.dampers.TwoState(22.0, 2200.0)
    at_once = _sine_run(damper, sa.control.SignSwitching(), periods=6)
    original = sa.engine.segments.CaseControl.switching_event

    def one_by_one(self, demand, road):
        event = original(self, demand, road)
        del event.at_samples
        return event
    monkeypatch.setattr(sa.engine.segments.CaseControl, "switching_event", one_by_one)
    singly = _sine_run(damper, sa.control.SignSwitching(), periods=6)
    for name in SIGNALS:
        np.testing.assert_array_equal(at_once[name], singly[name], err_msg=name)
    velocity = at_once["body_velocity"][0] - at_once["wheel_velocity"][0]
    actuator = at_once["damping_coefficient"][0]  # a two-state damper's state is its c
    q, table = damper.vector(), damper.lookup_table()
    assert np.array_equal(at_once["damper_force"][0], np.array(
        [type(damper).force_law(v, a, q, table) for v, a in zip(velocity, actuator)]))


@pytest.mark.parametrize("damper", [sa.dampers.Hydraulic(), sa.dampers.Active(),
                                    sa.dampers.Continuous(22.0, 2200.0)],
                         ids=["hydraulic", "active", "continuous"])
def test_a_law_over_all_samples_at_once_gives_the_bits_of_its_calls_one_by_one(damper):
    """``segments.law_over_samples`` (one compiled loop, the law a function argument) against
    the law called sample by sample, for every law of a damper the reference reads, and a
    plain Python callable, which it calls sample by sample."""
    rng = np.random.default_rng(3)
    velocity = rng.uniform(-2.0, 2.0, 500)
    velocity[:3] = (0.0, -0.0, 1e-12)
    levels = type(damper).level_coefficients(damper.vector())
    actuator = rng.uniform(min(levels), max(levels), 500)
    q, table = damper.vector(), damper.lookup_table()
    cls = type(damper)
    laws = [cls.force_law, cls.coefficient_law, reference.force_law(cls),
            lambda v, a, q, table: 2.0 * v - a]
    for law in laws:
        expected = np.array([law(v, a, q, table) for v, a in zip(velocity, actuator)])
        got = sa.engine.segments.law_over_samples(law, velocity, actuator, q, table)
        assert np.array_equal(got, expected, equal_nan=True)
