"""The law library on the one contract: invariants every law must keep, the engine against the
reference solver for each law, the LQR design against an independent Lyapunov solution, and
clear errors for bad law parameters."""

import dataclasses
import itertools
import warnings

import numpy as np
import pytest
import scipy.linalg
import threadpoolctl

import semiactive as sa
from semiactive.control import lqr_design
from semiactive.exceptions import IncompatibleComponentsError, ParameterError

C_MIN, C_MAX = 100.0, 3000.0
SEMI_ACTIVE = {
    "passive": sa.control.Passive(),
    "seed": sa.control.SignSwitching(),
    "power_driven": sa.control.PowerDriven(),
    "skyhook": sa.control.Skyhook(),
    "skyhook_clipped": sa.control.Skyhook(gain=2500.0),
    "groundhook": sa.control.Groundhook(),
    "groundhook_clipped": sa.control.Groundhook(gain=2500.0),
    "hybrid": sa.control.HybridHook(alpha=0.7),
    "hybrid_clipped": sa.control.HybridHook(alpha=0.7, gain=2500.0),
    "add": sa.control.ADD(),
    "sh_add": sa.control.SkyhookADD(),
    "clipped_lqr": sa.control.ClippedLQR(),
}
LARGE_GAIN = {  # continuous form with its gain made large -> its on-off form
    "skyhook": (sa.control.Skyhook(gain=1e12), sa.control.Skyhook()),
    "groundhook": (sa.control.Groundhook(gain=1e12), sa.control.Groundhook()),
    "hybrid_sky": (sa.control.HybridHook(alpha=1.0, gain=1e12), sa.control.Skyhook()),
    "hybrid_ground": (sa.control.HybridHook(alpha=0.0, gain=1e12), sa.control.Groundhook()),
    "power_driven": (sa.control.PowerDriven(stiffness=1e12), sa.control.SignSwitching()),
}


def iso_road():
    return sa.roads.ISO8608(road_class="C", speed=20.0, length=100.0, seed=3)


@pytest.mark.parametrize("damper", [sa.dampers.TwoState(C_MIN, C_MAX),
                                    sa.dampers.Continuous(C_MIN, C_MAX)],
                         ids=["two_state", "continuous"])
@pytest.mark.parametrize("name", SEMI_ACTIVE)
def test_coefficient_stays_in_range_and_the_damper_never_injects_energy(car, damper, name):
    result = sa.simulate(car, damper, SEMI_ACTIVE[name], iso_road(), dt=1e-3,
                         signals=["damping_coefficient", "damper_power", "damping_demand"])
    c = result["damping_coefficient"]
    assert np.all(c >= C_MIN) and np.all(c <= C_MAX)
    assert np.all(result["damper_power"] <= 0.0)
    demand = result["damping_demand"]
    assert np.all((demand >= 0.0) & (demand <= 1.0))
    if name != "passive":  # a law that never switches would pass the rest trivially
        assert 0.0 < np.mean(demand) < 1.0


@pytest.mark.parametrize("name", SEMI_ACTIVE)
def test_any_law_on_equal_levels_equals_the_passive_damper(car, name):
    road = sa.roads.Chirp()
    law = SEMI_ACTIVE[name]
    passive = sa.simulate(car, sa.dampers.Linear(1800.0), sa.control.Passive(), road, dt=1e-3,
                          integrator="rk4", signals=["body_acceleration"])
    for damper in (sa.dampers.TwoState(1800.0, 1800.0), sa.dampers.Continuous(1800.0, 1800.0)):
        same = sa.simulate(car, damper, law, road, dt=1e-3, integrator="rk4",
                           signals=["body_acceleration"])
        np.testing.assert_allclose(same["body_acceleration"], passive["body_acceleration"],
                                   rtol=0, atol=1e-12)


@pytest.mark.parametrize("name", LARGE_GAIN)
def test_continuous_law_with_a_large_gain_is_its_on_off_form(car, name):
    continuous, on_off = LARGE_GAIN[name]
    damper = sa.dampers.Continuous(C_MIN, C_MAX)
    road = iso_road()
    a = sa.simulate(car, damper, continuous, road, dt=1e-3, signals=["damping_demand"])
    b = sa.simulate(car, damper, on_off, road, dt=1e-3, signals=["damping_demand"])
    assert np.mean(a["damping_demand"] == b["damping_demand"]) > 0.999
    assert a.summary["body_acceleration_rms"][0] == pytest.approx(
        b.summary["body_acceleration_rms"][0], rel=1e-4)


def test_hybrid_hook_has_no_on_off_form(car):
    """v_def^2 = v_s v_def - v_us v_def: one of the two terms is always dissipative, so
    "firm wherever the hybrid force is dissipative" would be the firm passive damper."""
    assert not sa.control.HybridHook().on_off
    with pytest.raises(ParameterError, match="`hysteresis`"):
        sa.control.HybridHook(hysteresis=0.1)


def test_clipped_lqr_gains_solve_the_riccati_equation_and_give_the_optimal_cost(car):
    design = sa.control.ClippedLQR(deflection_weight=2e4, tyre_weight=5e5).design(car)
    scale = np.abs(design.q).max()
    assert np.abs(design.riccati_residual()).max() < 1e-8 * scale
    # independent check: the closed loop's cost from x0 is x0' P x0 (a Lyapunov solution)
    k = design.gain
    closed = design.a - np.outer(design.b, k)
    assert np.all(np.linalg.eigvals(closed).real < 0.0)
    weight = design.q - np.outer(design.n, k) - np.outer(k, design.n) + design.r * np.outer(k, k)
    cost = scipy.linalg.solve_continuous_lyapunov(closed.T, -weight)
    np.testing.assert_allclose(cost, design.p, rtol=1e-7, atol=1e-9 * np.abs(design.p).max())
    np.testing.assert_allclose(sa.control.ClippedLQR(deflection_weight=2e4, tyre_weight=5e5)
                               .parameters(car), k)


def test_the_riccati_solve_runs_blas_on_one_thread(car, monkeypatch):
    """The solver's threaded BLAS calls on the 4 x 4 problem woke an OpenBLAS worker, which
    spun for about 0.1 s after the design, beside the batch kernel that ran next (1.3-1.4x
    slower): the solve runs with every BLAS library numpy and scipy loaded on one thread."""
    solve, threads = scipy.linalg.solve_continuous_are, []

    def watched(*arguments, **keywords):
        threads.append([library["num_threads"] for library in threadpoolctl.threadpool_info()
                        if library["user_api"] == "blas"])
        return solve(*arguments, **keywords)
    monkeypatch.setattr(scipy.linalg, "solve_continuous_are", watched)
    lqr_design(car, 1.0, 1e4, 1e6, 0.0)
    assert len(threads) == 1 and threads[0] and set(threads[0]) == {1}


@pytest.mark.parametrize("weights", [(1.0, 1e4, 1e6, 0.0), (1.0, 1.0, 0.0, 0.0),
                                     (0.0, 1e4, 1e6, 1e-6)], ids=["defaults", "light", "force"])
def test_lqr_gains_do_not_change_when_every_weight_is_multiplied_by_one_factor(car, weights):
    """J and c J have the same minimiser: weights of any magnitude give the same gains (the
    solver once lost the solution below 1e-100 and gave gains that did not stabilise)."""
    gain = lqr_design(car, *weights).gain
    for factor in (1e-300, 1e-100, 1e100, 1e300):
        np.testing.assert_allclose(lqr_design(car, *(factor * w for w in weights)).gain, gain,
                                   rtol=0.0, atol=1e-12 * np.abs(gain).max())


def test_lqr_weights_the_solver_cannot_solve_are_refused_by_name_without_its_warnings(car):
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # scipy's LinAlgWarning, an overflow: none may escape
        for weights in ((0.0, 0.0, 1e-12, 1.0), (1e-12, 0.0, 0.0, 0.0),
                        (0.0, 0.0, 1.7e308, 1.7e308), (1e-12, 1e300, 0.0, 1e-300)):
            with pytest.raises(ParameterError, match="`acceleration_weight`=.*`force_weight`="):
                lqr_design(car, *weights)
    # what is accepted solves the Riccati equation and stabilises the car (checked here anew)
    values = (0.0, 1e-200, 1.0, 1e200)
    accepted = 0
    for weights in itertools.product(values, repeat=4):
        if weights[0] + weights[3] == 0.0:
            continue
        try:
            design = lqr_design(car, *weights)
        except ParameterError:
            continue
        accepted += 1
        closed = design.a - np.outer(design.b, design.gain)
        assert np.all(np.linalg.eigvals(closed).real < 0.0), weights
        unit = dataclasses.replace(design, q=design.q / design.r, n=design.n / design.r,
                                   r=1.0, p=design.p / design.r)
        terms = (unit.a.T @ unit.p, np.outer(unit.p @ unit.b + unit.n, unit.p @ unit.b + unit.n),
                 unit.q)
        size = max(np.abs(term).max() for term in terms)
        assert np.abs(unit.riccati_residual()).max() <= 1e-6 * size, weights
    assert accepted > 0


def _engine_and_reference(car, damper, law, road, dt, duration=None):
    fast = sa.simulate(car, damper, law, road, dt=dt, duration=duration, signals=[])
    ref = sa.simulate(car, damper, law, road, dt=dt, duration=duration, signals=[],
                      method="reference")
    return fast.summary["body_acceleration_rms"][0], ref.summary["body_acceleration_rms"][0]


@pytest.mark.parametrize("road_name", ["chirp", "iso"])
@pytest.mark.parametrize("name", [n for n in SEMI_ACTIVE if n != "passive"] + ["active_lqr"])
def test_engine_agrees_with_the_reference_solver(car, name, road_name):
    if name == "active_lqr":
        law, damper = sa.control.ActiveLQR(), sa.dampers.Active(max_force=3000.0)
    else:
        law, damper = SEMI_ACTIVE[name], sa.dampers.Continuous(C_MIN, C_MAX)
    if not type(law).locatable:
        law = dataclasses.replace(law, period=2e-3)  # sampled: the reference samples alike
    road = sa.roads.Chirp() if road_name == "chirp" else iso_road()
    duration = 6.0 if road_name == "chirp" else None  # 0.5 -> 1.7 Hz: through the body mode
    fast, ref = _engine_and_reference(car, damper, law, road, 5e-4, duration)
    assert fast == pytest.approx(ref, rel=5e-3)


def test_active_lqr_needs_the_force_actuator_and_reports_its_power(car):
    road = iso_road()
    with pytest.raises(IncompatibleComponentsError, match="Active"):
        sa.simulate(car, sa.dampers.Continuous(C_MIN, C_MAX), sa.control.ActiveLQR(), road)
    with pytest.raises(IncompatibleComponentsError, match="ActiveLQR"):
        sa.simulate(car, sa.dampers.Active(), sa.control.Skyhook(), road)
    result = sa.simulate(car, sa.dampers.Active(max_force=5000.0), sa.control.ActiveLQR(), road,
                         dt=1e-3, signals=["damper_force", "damper_power"])
    assert np.all(np.abs(result["damper_force"]) <= 5000.0 + 1e-9)
    assert np.max(result["damper_power"]) > 0.0  # an active actuator injects energy somewhere
    assert result.summary["damper_power_peak"][0] == pytest.approx(
        np.max(np.abs(result["damper_power"])))


@pytest.mark.parametrize("build, message", [
    (lambda: sa.control.Skyhook(gain=-1.0), "`gain`"),
    (lambda: sa.control.Groundhook(gain=float("nan")), "`gain`"),
    (lambda: sa.control.HybridHook(alpha=1.5), "`alpha`"),
    (lambda: sa.control.HybridHook(alpha=-0.1), "`alpha`"),
    (lambda: sa.control.SkyhookADD(crossover_frequency=0.0), "`crossover_frequency`"),
    (lambda: sa.control.PowerDriven(stiffness=-5.0), "`stiffness`"),
    (lambda: sa.control.ClippedLQR(tyre_weight=-1.0), "`tyre_weight`"),
    (lambda: sa.control.ClippedLQR(acceleration_weight=0.0, force_weight=0.0), "force_weight"),
    (lambda: sa.control.Skyhook(delay=-1e-3), "`delay`"),
    (lambda: sa.control.Skyhook(rate_limit=0.0), "`rate_limit`"),
    (lambda: sa.control.Skyhook(gain=2000.0, hysteresis=0.1), "`hysteresis`"),
    (lambda: sa.control.Sensing.production(), "`seed`"),
    (lambda: sa.control.Sensing(deflection_noise=1e-3, seed=1), "mode='production'"),
    (lambda: sa.dampers.Continuous(c_min=3000.0, c_max=100.0), "`c_min`"),
    (lambda: sa.dampers.Active(max_force=0.0), "`max_force`"),
])
def test_bad_law_parameters_are_refused_naming_the_argument(build, message):
    with pytest.raises(ParameterError, match=message):
        build()


def test_delay_or_period_longer_than_the_run_is_refused(car):
    road = sa.roads.Chirp()
    with pytest.raises(ParameterError, match="`delay`"):
        sa.simulate(car, sa.dampers.TwoState(), sa.control.Skyhook(delay=20.0), road)
    with pytest.raises(ParameterError, match="`period`"):
        sa.simulate(car, sa.dampers.TwoState(), sa.control.Skyhook(period=20.0), road)
    with pytest.raises(ParameterError, match="whole multiple"):
        sa.simulate(car, sa.dampers.TwoState(), sa.control.Skyhook(delay=1.5e-3), road, dt=1e-3)


def test_gains_may_be_swept_in_one_batch(car):
    gains = np.array([500.0, 2000.0, 8000.0])
    damper = sa.dampers.Continuous(C_MIN, C_MAX)
    batch = sa.simulate(car, damper, sa.control.Skyhook(gain=gains), iso_road(), dt=1e-3,
                        signals=[])
    for i, gain in enumerate(gains):
        one = sa.simulate(car, damper, sa.control.Skyhook(gain=gain), iso_road(), dt=1e-3,
                          signals=[])
        assert batch.summary["body_acceleration_rms"][i] == one.summary[
            "body_acceleration_rms"][0]
    assert batch.coords["controller.gain"].tolist() == gains.tolist()
