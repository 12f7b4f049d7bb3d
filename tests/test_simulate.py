"""simulate(): batches, kept signals, results and refusing bad input."""

import numpy as np
import pytest

import semiactive as sa


def test_batch_equals_single_runs(car):
    c_max = np.array([1500.0, 2200.0, 3000.0])
    batch = sa.simulate(car, sa.dampers.TwoState(c_min=22.0, c_max=c_max),
                        sa.control.SignSwitching(), sa.roads.Chirp(),
                        signals=["body_acceleration"])
    assert batch["body_acceleration"].shape == (3, batch.time.size)
    assert batch.batch_shape == (3,)
    np.testing.assert_array_equal(batch.coords["damper.c_max"], c_max)
    for i, value in enumerate(c_max):
        single = sa.simulate(car, sa.dampers.TwoState(c_min=22.0, c_max=value),
                             sa.control.SignSwitching(), sa.roads.Chirp(),
                             signals=["body_acceleration"])
        np.testing.assert_array_equal(batch["body_acceleration"][i],
                                      single["body_acceleration"][0])
        assert batch.summary["body_acceleration_rms"][i] == \
            single.summary["body_acceleration_rms"][0]


def test_grid_of_cases_over_car_and_road(two_state):
    car = sa.QuarterCar(sprung_mass=np.array([300.0, 400.0])[:, None], unsprung_mass=30.0,
                        spring_stiffness=35373.0, tyre_stiffness=250000.0)
    road = sa.roads.Chirp(amplitude=np.array([0.05, 0.1, 0.2]))
    result = sa.simulate(car, two_state, sa.control.Passive(), road, signals=[])
    assert result.batch_shape == (2, 3)
    assert result.n_cases == 6
    rms = result.summary["body_acceleration_rms"].reshape(2, 3)
    np.testing.assert_allclose(rms[:, 1] / rms[:, 0], 2.0, rtol=1e-9)  # linear in amplitude
    np.testing.assert_allclose(rms[:, 2] / rms[:, 0], 4.0, rtol=1e-9)


def test_summary_matches_the_kept_histories(car, two_state):
    result = sa.simulate(car, two_state, sa.control.SignSwitching(), sa.roads.Chirp())
    for name in ("body_acceleration", "tyre_force", "body_jerk", "suspension_deflection"):
        values = result[name][0]
        assert result.summary[f"{name}_rms"][0] == pytest.approx(np.sqrt(np.mean(values**2)),
                                                                 rel=1e-12)
        assert result.summary[f"{name}_peak"][0] == np.abs(values).max()


def test_empty_signal_list_keeps_only_the_summary(car, two_state):
    result = sa.simulate(car, two_state, sa.control.SignSwitching(), sa.roads.Chirp(),
                         signals=[])
    assert result.signal_names == ()
    assert result.summary["body_acceleration_peak"][0] > 0
    with pytest.raises(KeyError, match="was not kept"):
        result["body_acceleration"]


def test_result_exports(car, two_state):
    result = sa.simulate(car, sa.dampers.TwoState(c_min=22.0, c_max=[2000.0, 2400.0]),
                         sa.control.SignSwitching(), sa.roads.Chirp(),
                         signals=["body_acceleration", "damping_demand"])
    data = result.to_xarray()
    assert data["body_acceleration"].dims == ("case", "time")
    assert data["body_acceleration"].attrs["units"] == "m/s^2"
    np.testing.assert_array_equal(data["damper.c_max"].values, [2000.0, 2400.0])
    assert "body_acceleration_rms" in data
    frame = result.to_dataframe()
    assert frame.shape == (2 * result.time.size, 2)
    assert list(result.summary_frame()["damper.c_max"]) == [2000.0, 2400.0]
    assert result.units["tyre_force"] == "N"
    assert result.provenance["components"]["controller"].startswith("SignSwitching")


def test_control_period_holds_the_demand(car, two_state):
    result = sa.simulate(car, two_state, sa.control.SignSwitching(period=5e-3),
                         sa.roads.Chirp(), dt=5e-4, signals=["damping_demand"])
    demand = result["damping_demand"][0]
    changes = np.flatnonzero(np.diff(demand)) + 1
    assert changes.size > 10
    assert np.all(changes % 10 == 0)


# --- bad input: a clear error naming the argument, and nothing runs ---------------------


def test_min_above_max_is_refused():
    with pytest.raises(sa.ParameterError, match="`c_min`=3000.0 .*larger than `c_max`"):
        sa.dampers.TwoState(c_min=3000.0, c_max=2200.0)
    with pytest.raises(sa.ParameterError, match="`c_min`"):
        sa.dampers.TwoState(c_min=[0.0, 3000.0], c_max=2200.0)


@pytest.mark.parametrize("dt", [0.0, -1e-3])
def test_non_positive_step_is_refused(car, two_state, dt):
    with pytest.raises(sa.ParameterError, match="`dt`.*> 0"):
        sa.simulate(car, two_state, sa.control.Passive(), sa.roads.Chirp(), dt=dt)


def test_step_not_smaller_than_duration_is_refused(car, two_state):
    with pytest.raises(sa.ParameterError, match="`dt`=1.0 s is not smaller than `duration`"):
        sa.simulate(car, two_state, sa.control.Passive(), sa.roads.Chirp(), duration=1.0,
                    dt=1.0)


def test_duration_not_a_whole_number_of_steps_is_refused(car, two_state):
    with pytest.raises(sa.ParameterError, match="not a whole number of steps"):
        sa.simulate(car, two_state, sa.control.Passive(), sa.roads.Chirp(), duration=1.00025,
                    dt=5e-4)


def test_control_period_not_a_multiple_of_the_step_is_refused(car, two_state):
    with pytest.raises(sa.ParameterError, match="`period`=0.0015 s is not a whole multiple"):
        sa.simulate(car, two_state, sa.control.SignSwitching(period=1.5e-3), sa.roads.Chirp(),
                    dt=1e-3)


def test_step_too_large_for_the_wheel_hop_is_refused(car, two_state):
    with pytest.raises(sa.ParameterError, match=r"too large .* 15.\d Hz .*use dt <= 0.00"):
        sa.simulate(car, two_state, sa.control.Passive(), sa.roads.Chirp(), dt=0.01)


def test_step_too_large_for_rk4_stability_is_refused(car):
    stiff = sa.dampers.TwoState(c_min=0.0, c_max=2e5, time_constant=0.01)
    with pytest.raises(sa.ParameterError, match=r"RK4 integrator: use dt <= "):
        sa.simulate(car, stiff, sa.control.SignSwitching(), sa.roads.Chirp(), dt=1e-3)


def _random_combos(rng, n):
    """(n, 6) m1, m2, k1, k2, c2, c over orders of magnitude around a car's values."""
    return np.column_stack([rng.uniform(50.0, 2000.0, n), rng.uniform(5.0, 200.0, n),
                            10 ** rng.uniform(3.0, 6.0, n), 10 ** rng.uniform(4.0, 7.0, n),
                            rng.uniform(0.0, 500.0, n), 10 ** rng.uniform(0.0, 5.5, n)])


def test_the_eigenvalue_bound_bounds_every_eigenvalue_and_spares_a_usual_car_the_solve(car):
    from semiactive.engine.linear import eigenvalue_bound, eigenvalues
    combos = _random_combos(np.random.default_rng(3), 20_000)
    largest = np.abs(eigenvalues(*combos.T)).max(axis=-1)
    assert np.all(eigenvalue_bound(*combos.T) >= largest * (1 - 1e-12))
    values = [car.sprung_mass, car.unsprung_mass, car.spring_stiffness, car.tyre_stiffness,
              car.tyre_damping, 3000.0]
    # below the oscillation check's limit at dt = 1 ms: the seed's batches skip the solve
    assert eigenvalue_bound(*values) < 2 * np.pi / (8 * 1e-3)


@pytest.mark.parametrize("integrator", ["exact", "rk4"])
def test_the_step_check_decides_and_words_as_with_every_eigenvalue(integrator, monkeypatch):
    """The check computes eigenvalues only where the bound could fail; its verdicts and its
    messages are those of the check on every combination's eigenvalues."""
    from semiactive.engine import batch
    damper = sa.dampers.TwoState(c_min=10.0, c_max=3000.0)
    code = batch.RK4 if integrator == "rk4" else batch.EXACT
    rng = np.random.default_rng(5)

    def outcome(combos, dt):
        try:
            batch.check_step(combos, dt, code, damper)
        except sa.ParameterError as error:
            return str(error)
        return None

    for dt in (5e-4, 2e-3, 5e-3, 2e-2):
        combos = _random_combos(rng, 300)
        fast = outcome(combos, dt)
        with monkeypatch.context() as patch:  # every combination's eigenvalues
            patch.setattr(batch, "eigenvalue_bound", lambda *p: np.full(len(p[0]), np.inf))
            full = outcome(combos, dt)
        assert fast == full


def test_step_too_large_for_a_stiff_exact_run_is_accepted(car):
    """The exact integrator has no stability limit: a very stiff firm setting is fine."""
    stiff = sa.dampers.TwoState(c_min=0.0, c_max=2e5)
    result = sa.simulate(car, stiff, sa.control.SignSwitching(), sa.roads.Chirp(), dt=1e-3,
                         signals=[])
    assert np.isfinite(result.summary["body_acceleration_rms"][0])


def test_law_on_a_fixed_damper_is_refused(car):
    with pytest.raises(sa.IncompatibleComponentsError, match="TwoState"):
        sa.simulate(car, sa.dampers.Linear(2200.0), sa.control.SignSwitching(),
                    sa.roads.Chirp())


def test_exact_integrator_with_a_lagged_damper_is_refused(car):
    with pytest.raises(sa.IncompatibleComponentsError, match="rk4"):
        sa.simulate(car, sa.dampers.TwoState(0.0, 2200.0, time_constant=0.005),
                    sa.control.SignSwitching(), sa.roads.Chirp(), integrator="exact")


def test_unknown_names_are_refused_with_a_suggestion(car, two_state):
    with pytest.raises(sa.ParameterError, match="did you mean 'body_acceleration'"):
        sa.simulate(car, two_state, sa.control.Passive(), sa.roads.Chirp(),
                    signals=["body_acceleraton"])
    with pytest.raises(sa.ParameterError, match="did you mean 'reference'"):
        sa.simulate(car, two_state, sa.control.Passive(), sa.roads.Chirp(), method="referenc")
    with pytest.raises(TypeError):
        sa.simulate(car, two_state, sa.control.Passive(), sa.roads.Chirp(), dtt=1e-3)


def test_arrays_that_do_not_broadcast_are_refused(two_state):
    car = sa.QuarterCar(sprung_mass=[300.0, 350.0], unsprung_mass=30.0,
                        spring_stiffness=35373.0, tyre_stiffness=250000.0)
    with pytest.raises(sa.ParameterError, match=r"do not broadcast.*\(n, 1\)"):
        sa.simulate(car, sa.dampers.TwoState(0.0, [1e3, 2e3, 3e3]), sa.control.Passive(),
                    sa.roads.Chirp())


def test_road_without_duration_needs_one(car, two_state):
    with pytest.raises(sa.ParameterError, match="`duration` is required"):
        sa.simulate(car, two_state, sa.control.Passive(), sa.roads.Step())


def test_wrong_component_type_is_refused(car, two_state):
    with pytest.raises(sa.ParameterError, match="`road`="):
        sa.simulate(car, two_state, sa.control.Passive(), "chirp")


def test_non_positive_control_period_is_refused():
    with pytest.raises(sa.ParameterError, match="`period`.*> 0"):
        sa.control.SignSwitching(period=0.0)


def test_streamed_comfort_metrics_equal_the_offline_ones(car, two_state):
    from semiactive import metrics

    result = sa.simulate(car, two_state, sa.control.SignSwitching(), sa.roads.Chirp(),
                         signals=["body_acceleration", "tyre_force"])
    rate = 1.0 / result.provenance["dt"]
    acceleration = result["body_acceleration"][0]
    assert result.summary["weighted_body_acceleration_rms"][0] == pytest.approx(
        metrics.weighted_rms(acceleration, rate, "Wk"), rel=1e-10)
    assert result.summary["weighted_body_acceleration_vdv"][0] == pytest.approx(
        metrics.vdv(acceleration, rate, "Wk"), rel=1e-10)
    share = metrics.lift_off_share(result["tyre_force"][0], car.static_tyre_load)
    assert result.summary["tyre_lift_off_share"][0] == share
    assert 0.0 < share < 0.5  # the seed's 0.1 m sweep lifts the wheel near the body resonance
    assert result.summary["dynamic_tyre_load_ratio"][0] == pytest.approx(
        result.summary["tyre_force_rms"][0] / car.static_tyre_load)
    reference = sa.simulate(car, two_state, sa.control.SignSwitching(), sa.roads.Chirp(),
                            signals=[], method="reference")
    assert reference.summary["weighted_body_acceleration_rms"][0] == pytest.approx(
        result.summary["weighted_body_acceleration_rms"][0], rel=5e-3)


def test_comfort_weighting_can_be_left_out_or_changed(car, two_state):
    bare = sa.simulate(car, two_state, sa.control.Passive(), sa.roads.Chirp(), signals=[],
                       comfort_weighting=None)
    assert "weighted_body_acceleration_rms" not in bare.summary
    wd = sa.simulate(car, two_state, sa.control.Passive(), sa.roads.Chirp(), signals=[],
                     comfort_weighting="Wd")
    wk = sa.simulate(car, two_state, sa.control.Passive(), sa.roads.Chirp(), signals=[])
    assert wd.summary["weighted_body_acceleration_rms"][0] != \
        wk.summary["weighted_body_acceleration_rms"][0]
    with pytest.raises(sa.ParameterError, match="did you mean 'Wk'"):
        sa.simulate(car, two_state, sa.control.Passive(), sa.roads.Chirp(),
                    comfort_weighting="wk")


def test_step_too_coarse_for_the_comfort_weighting_is_refused(car, two_state):
    with pytest.raises(sa.ParameterError, match="too coarse for the Wk comfort weighting"):
        sa.simulate(car, two_state, sa.control.Passive(), sa.roads.Chirp(), dt=6.25e-3)


def test_starting_on_the_road_has_no_start_up_force(car):
    road = sa.roads.ISO8608(road_class="C", speed=20.0, length=300.0, seed=np.array([1, 2]))
    result = sa.simulate(car, sa.dampers.Linear(2200.0), sa.control.Passive(), road,
                         duration=5.0, initial_state="road",
                         signals=["tyre_force", "spring_force", "road_displacement",
                                  "body_displacement"])
    assert np.all(result["road_displacement"][:, 0] != 0.0)
    np.testing.assert_array_equal(result["body_displacement"][:, 0],
                                  result["road_displacement"][:, 0])
    np.testing.assert_allclose(result["tyre_force"][:, 0], 0.0, atol=1e-9)
    np.testing.assert_allclose(result["spring_force"][:, 0], 0.0, atol=1e-9)
    with pytest.raises(sa.ParameterError, match='or "road"'):
        sa.simulate(car, sa.dampers.Linear(2200.0), sa.control.Passive(), road, duration=5.0,
                    initial_state="rest")


STARTS = np.array([[0.01, 0.0, 0.0, 0.0], [0.0, 0.1, 0.002, 0.0], [0.0, 0.0, 0.0, -0.2]])


@pytest.mark.parametrize("method", ["fast", "reference"])
def test_an_array_of_initial_states_is_a_batch_of_cases(car, method):
    """Three starts and two firm levels as a (2, 3) grid in one run: each case has the bits of
    its own run, and the starts are its coordinates."""
    c_max = np.array([[2000.0], [2400.0]])
    options = dict(duration=0.3 if method == "reference" else 2.0, method=method,
                   signals=["body_displacement", "wheel_velocity"])
    grid = sa.simulate(car, sa.dampers.TwoState(c_min=22.0, c_max=c_max),
                       sa.control.SignSwitching(), sa.roads.Chirp(), initial_state=STARTS,
                       **options)
    assert grid.batch_shape == (2, 3)
    np.testing.assert_array_equal(grid.coords["initial_state.body_velocity"],
                                  np.tile(STARTS[:, 1], 2))
    np.testing.assert_array_equal(grid.coords["damper.c_max"], np.repeat(c_max[:, 0], 3))
    for i in range(2):
        for j, start in enumerate(STARTS):
            one = sa.simulate(car, sa.dampers.TwoState(c_min=22.0, c_max=c_max[i, 0]),
                              sa.control.SignSwitching(), sa.roads.Chirp(),
                              initial_state=start, **options)
            case = 3 * i + j
            assert grid["body_displacement"][case, 0] == start[0]
            np.testing.assert_array_equal(grid["wheel_velocity"][case], one["wheel_velocity"][0])
            for key, values in one.summary.items():
                assert grid.summary[key][case] == values[0], key


def test_initial_states_of_a_wrong_shape_are_refused(car):
    run = dict(car=car, damper=sa.dampers.TwoState(c_min=22.0, c_max=[2000.0, 2400.0, 2800.0]),
               controller=sa.control.SignSwitching(), road=sa.roads.Chirp(), duration=0.1)
    with pytest.raises(sa.ParameterError,
                       match=r"`initial_state`=an array of shape \(3, 5\) must .*\(\.\.\., 4\)"):
        sa.simulate(**run, initial_state=np.zeros((3, 5)))
    with pytest.raises(sa.ParameterError, match="`initial_state.body_displacement` \\(2,\\)"):
        sa.simulate(**run, initial_state=np.zeros((2, 4)))
    with pytest.raises(sa.ParameterError, match="`initial_state`.*must be finite"):
        sa.simulate(**run, initial_state=np.full((3, 4), np.nan))


def test_one_case_of_a_batch_is_a_result_of_its_own(car):
    batch = sa.simulate(car, sa.dampers.TwoState(c_min=22.0, c_max=[2000.0, 2400.0]),
                        sa.control.SignSwitching(), sa.roads.Chirp(),
                        signals=["body_acceleration"])
    second = batch.case(1)
    assert second["body_acceleration"].shape == (1, batch.time.size)
    np.testing.assert_array_equal(second["body_acceleration"][0], batch["body_acceleration"][1])
    assert second.summary["body_acceleration_rms"][0] == batch.summary[
        "body_acceleration_rms"][1]
    assert second.provenance["case_parameters"] == {"damper.c_max": 2400.0}
    with pytest.raises(sa.ParameterError, match="outside the batch of 2"):
        batch.case(2)


def test_step_too_coarse_for_the_road_is_refused(car, two_state):
    with pytest.raises(sa.ParameterError, match=r"Sine road, which excites up to 900 Hz"):
        sa.simulate(car, two_state, sa.control.Passive(), sa.roads.Sine(frequency=900.0),
                    duration=1.0)
    fast_road = sa.roads.ISO8608(road_class="C", speed=40.0, length=500.0, seed=1,
                                 band=(0.011, 10.0))
    with pytest.raises(sa.ParameterError, match=r"ISO8608 road.*use dt <= 0.000625"):
        sa.simulate(car, two_state, sa.control.Passive(), fast_road, duration=5.0, dt=1e-3)


def test_a_law_the_engine_does_not_know_is_refused(car, two_state):
    from dataclasses import dataclass
    from typing import ClassVar

    @dataclass(frozen=True)
    class Unknown(sa.control.Controller):
        kind: ClassVar[int] = 99

    with pytest.raises(sa.IncompatibleComponentsError, match="Unknown law defines no compiled rule"):
        sa.simulate(car, two_state, Unknown(), sa.roads.Chirp())


def test_bad_signal_lists_and_batch_durations_get_clear_errors(car, two_state):
    with pytest.raises(sa.ParameterError, match="`signals`=5 must be a list"):
        sa.simulate(car, two_state, sa.control.Passive(), sa.roads.Chirp(), signals=5)
    road = sa.roads.ISO8608(road_class="C", speed=np.array([20.0, 30.0]), length=300.0, seed=1)
    with pytest.raises(sa.ParameterError, match="roads of the batch last 10 to 15 s"):
        sa.simulate(car, two_state, sa.control.Passive(), road)


def test_result_plot_draws_the_named_signals(car, two_state):
    import matplotlib

    matplotlib.use("Agg")
    result = sa.simulate(car, two_state, sa.control.SignSwitching(), sa.roads.Chirp(),
                         signals=["body_acceleration", "damper_force"])
    ax = result.plot("body_acceleration", case=0)
    assert ax.get_lines()[0].get_label() == "body_acceleration [m/s^2]"
    np.testing.assert_array_equal(ax.get_lines()[0].get_ydata(), result["body_acceleration"][0])
    with pytest.raises(KeyError, match="was not kept"):
        result.plot("tyre_force")


def test_a_random_road_is_generated_once_per_run(car, monkeypatch):
    """Every stage of a run (the initial state, the road samples) shares one copy of each
    distinct road, and the roads are evaluated grouped by realisation, so a batch over seeds
    and speeds synthesises each seed's profile once, not once per stage or per speed."""
    from semiactive import iso8608
    from semiactive.roads import random

    calls = []
    original = iso8608.generate_profile
    monkeypatch.setattr(iso8608, "generate_profile",
                        lambda *a, **k: calls.append(a[3]) or original(*a, **k))
    random._profile_spline.cache_clear()
    seeds = np.arange(901, 921)  # more than the profile cache holds
    road = sa.roads.ISO8608(road_class="C", speed=np.array([[10.0], [20.0], [30.0]]),
                            length=90.0, seed=seeds)
    sa.simulate(car, sa.dampers.Linear(1500.0), sa.control.Passive(), road, duration=2.0,
                dt=1e-3, initial_state="road", signals=[], summary=["body_acceleration_rms"])
    assert sorted(calls) == seeds.tolist()
