"""The reference solver's closed-form segments (``engine.piecewise``) against independent
solutions: DOP853 with event location on the same switching car, and the linear car's
frequency response."""

import numpy as np
import pytest
from scipy.linalg import expm
from scipy.optimize import brentq

import semiactive as sa
from semiactive.engine import piecewise, reference
from semiactive.studies import frequency as freq
from semiactive.studies.compare_hysteresis import HysteresisSettings, periodic_run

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


def _switching_event(law, road, demand, hysteresis=0.0):
    """The law's switching event on ``road`` leaving ``demand``, as the reference builds it."""
    plan = sa.engine.batch.plan(CAR, sa.dampers.TwoState(22.0, 2200.0), law, road,
                                duration=1.0, dt=1e-3, signals=[], integrator="auto",
                                initial_state=None, comfort_weighting=None)
    control = sa.engine.segments.CaseControl(plan, 0)
    control.hysteresis = hysteresis
    return control.switching_event(demand, road)


@pytest.mark.parametrize("demand, hysteresis", [(0.0, 0.0), (1.0, 0.0), (0.0, 1e-5),
                                                (1.0, 1e-5)])
def test_the_compiled_event_search_finds_the_root_brentq_finds_on_the_closed_form(
        demand, hysteresis):
    """``piecewise._first_switch`` (the checks and Brent's method in one compiled call)
    against scipy's ``brentq`` on the same closed form and the Python switching event: the
    same first bracket, the same root to the tolerance; no crossing before the end: none."""
    road = sa.roads.Sine(0.01, 7.5, 0.3)
    law = sa.control.SignSwitching(hysteresis=hysteresis)
    event = _switching_event(law, road, demand, hysteresis)
    coefficient = 2200.0 if demand else 22.0
    solver = piecewise.SineSegments({coefficient: piecewise.Mode(CAR_VALUES, coefficient,
                                                                 road)})
    mode = solver.modes[coefficient]
    rng = np.random.default_rng(int(demand) + 2)
    located = 0
    for start in rng.uniform([-0.01, -0.3, -0.005, -0.5], [0.01, 0.3, 0.005, 0.5], (8, 4)):
        t0, t1 = 0.13, 0.13 + 0.1
        sol = solver(None, (t0, t1), np.append(start, coefficient), events=[event])
        modal = mode.modal(t0, start)

        def value(t):
            return event(t, mode.states(t0, modal, t))
        checks = np.minimum(t0 + mode.check_step * np.arange(1, 200), t1)
        values = np.array([event(t0, start)] + [value(t) for t in checks])
        before, after = values[:-1], values[1:]
        up, down = (before <= 0) & (after >= 0), (before >= 0) & (after <= 0)
        crossing = np.flatnonzero((up if event.direction > 0 else down) & (before != after))
        if crossing.size == 0:
            assert sol.status == 0 and sol.t[-1] == t1 and sol.t_events[0].size == 0
            continue
        k = crossing[0]
        a = t0 if k == 0 else checks[k - 1]
        expected = brentq(value, a, checks[k], xtol=piecewise.ROOT_TOLERANCE,
                          rtol=piecewise.ROOT_TOLERANCE)
        assert sol.status == 1 and sol.t_events[0][0] == sol.t[-1]
        assert sol.t[-1] == pytest.approx(expected, rel=0, abs=8 * piecewise.ROOT_TOLERANCE)
        np.testing.assert_allclose(sol.y[:4, -1], mode.states(t0, modal, sol.t[-1]),
                                   rtol=1e-13, atol=1e-16)
        located += 1
    assert located >= 4  # most starts switch within a tenth of a second


def test_the_closed_form_sine_run_switches_from_any_start():
    """A hysteresis-study run from a start off the switching surface: the scan's checks and
    Brent's method read the same values of the switching function (scipy's brentq, reading the
    closed form again at the bracket's ends, found them of one sign there and raised)."""
    settings = HysteresisSettings()
    damper = sa.dampers.TwoState(settings.c_min, settings.c_max)
    run = periodic_run(CAR, damper, sa.control.SignSwitching(), 7.5, settings.amplitude,
                       [0.002, 0.0, 0.0, 0.0], 12, 2, settings.dt, method="reference")
    fast = periodic_run(CAR, damper, sa.control.SignSwitching(), 7.5, settings.amplitude,
                        [0.002, 0.0, 0.0, 0.0], 12, 2, settings.dt)
    for name, gain in run.gains.items():
        assert gain == pytest.approx(fast.gains[name], rel=2e-2), name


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
