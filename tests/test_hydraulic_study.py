"""The hydraulic part of the seed study (studies.hydraulic_seed) and its report section."""

import json

import numpy as np
import pytest

import semiactive as sa
from semiactive.report import hydraulic_section
from semiactive.studies import goszczak2020 as seed
from semiactive.studies import hydraulic_seed as study

LINEAR_EQUIVALENT = 2194.7  # A^2 dp_c / Q_c of the seed's actuator and valve [N s/m]


@pytest.fixture(scope="module")
def result():
    return study.run()


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    out = tmp_path_factory.mktemp("hydraulic_section")
    parts, metrics = hydraulic_section.build(out, seed.SeedSettings())
    return out, parts, metrics


# ---------------------------------------------------------------- force curves


def test_linear_reference_is_the_seeds_coefficient():
    assert study.linear_equivalent_coefficient(study.seed_damper()) == pytest.approx(
        LINEAR_EQUIVALENT, abs=0.05)


@pytest.mark.parametrize("critical", [1e2, 1e3, 1e4, 1e5, 1e6])
def test_consistent_sizing_passes_through_the_characteristic_point(critical):
    damper = study.seed_damper(critical)
    point = study.characteristic_point(damper)
    assert point["speed"] == pytest.approx(1.144e-3 / damper.active_area)
    assert float(damper.force(point["speed"])) == pytest.approx(point["force"], rel=1e-9)
    assert point["force"] == pytest.approx(2195.6, abs=0.1)


def test_force_curves_pass_through_the_point_for_every_cfl(result):
    for row in result.curves["rows"]:
        if row["sizing"] == "consistent":
            # at 1 m/s, 0.04 % below the point's 1.0004 m/s
            assert row["ratio_at_1"] == pytest.approx(1.0, abs=1e-3)


def test_raised_cfl_with_consistent_sizing_is_linear_within_half_a_percent(result):
    row = study.curve_row(result.curves, "consistent", 1e6)
    assert row["max_deviation"] < 5e-3
    assert row["tanh_argument"] < 0.2  # the point is laminar


def test_default_cfl_is_a_quadratic_damper(result):
    row = study.curve_row(result.curves, "consistent", 1e3)
    # turbulent law F ~ v^2 through the point: F / F_lin = v / v_c
    assert row["tanh_argument"] > 10
    assert row["ratio_at_0.1"] == pytest.approx(0.1 / row["speed"], rel=0.01)
    assert row["ratio_at_2"] == pytest.approx(2.0 / row["speed"], rel=0.01)
    assert row["transition_speed"] < 0.05


def test_turbulent_sizing_at_raised_cfl_is_far_too_stiff(result):
    row = study.curve_row(result.curves, "turbulent", 1e6)
    # the 5.6 mm turbulent orifice at CFL 1e6 is laminar: c = A^2 / G with G ~ d^3 / (nu CFL)
    consistent = study.curve_row(result.curves, "consistent", 1e6)
    expected = (consistent["orifice_diameter"] / row["orifice_diameter"]) ** 3
    assert row["ratio_at_1"] == pytest.approx(expected, rel=0.02)
    assert row["ratio_at_0.1"] > 10
    ratios = [r for _, r in result.turbulent_stiffness]
    nus = [nu for nu, _ in result.turbulent_stiffness]
    assert np.allclose(np.array(ratios) / np.array(nus), ratios[0] / nus[0], rtol=1e-6)


# ---------------------------------------------------------------- passive runs (Figs. 9-10)


def test_default_cfl_passive_car_differs_from_the_linear_one(result):
    changes = result.passive["changes"]
    # on the step the body settles at speeds << 1 m/s, where the quadratic damper has a small
    # fraction of the linear damping: larger overshoot and much more residual oscillation
    assert changes["step"]["default"]["body_displacement_peak"] > 5.0
    assert changes["step"]["default"]["body_acceleration_rms"] > 20.0
    # the sweep runs at 0.5-2 m/s around the point, where the two dampers are closer
    assert changes["chirp"]["default"]["body_acceleration_rms"] > 2.0
    assert result.passive["diagnostics"] == []


def test_raised_cfl_passive_car_matches_the_linear_one(result):
    for road in ("chirp", "step"):
        for value in result.passive["changes"][road]["laminar"].values():
            assert abs(value) < 1.0


# ---------------------------------------------------------------- bypass (Fig. 12)


def _damping_ratio_from_decay(time, displacement, final, start):
    """Logarithmic decrement of the successive maxima of displacement - final after start."""
    x = displacement[time > start] - final
    peaks = np.flatnonzero((x[1:-1] > x[:-2]) & (x[1:-1] >= x[2:]) & (x[1:-1] > 0)) + 1
    delta = np.log(x[peaks[0]] / x[peaks[-1]]) / (len(peaks) - 1)
    return delta / np.sqrt(4 * np.pi**2 + delta**2)


def test_held_open_bypass_is_the_open_valve_and_leaves_almost_no_damping(result):
    bypass = result.bypass
    assert bypass["curve_difference"] < 1e-12
    assert bypass["command_difference"] < 1e-12
    assert bypass["coefficient_open"] < 0.02 * bypass["coefficient_closed"]
    for road in ("chirp", "step"):
        for value in bypass["open_vs_linear"][road].values():
            assert abs(value) < 1.0
    step = bypass["results"]["step"]
    settings = seed.SeedSettings()
    car = sa.parameter_set("goszczak2020")
    critical = bypass["coefficient_open"] / (2 * np.sqrt(car.spring_stiffness * car.sprung_mass))
    zeta_open = _damping_ratio_from_decay(step["open"].time, step["open"]["body_displacement"][0],
                                          settings.step_height, settings.step_time + 0.2)
    # the body mode rings with the damping ratio of the open coefficient alone (~0.3 %)
    assert zeta_open == pytest.approx(critical, rel=0.3)


# ---------------------------------------------------------------- valve switching time


def test_chirp_peak_jerk_falls_monotonically_with_the_valve_time_constant(result):
    rows = [r for r in result.valve["rows"] if 0.002 <= r["time_constant"] <= 0.02]
    assert len(rows) >= 5
    jerk = [r["chirp_jerk_peak"] for r in rows]
    assert study.monotonic(jerk)
    # roughly 1 / tau, and still far above the passive car even at 20 ms
    assert jerk[0] / jerk[-1] > 5
    assert jerk[-1] > 10 * result.valve["passive"]["chirp"]["jerk_peak"]


def test_step_peak_jerk_falls_overall_but_not_monotonically(result):
    rows = [r for r in result.valve["rows"] if 0.002 <= r["time_constant"] <= 0.02]
    jerk = [r["step_jerk_peak"] for r in rows]
    ideal = result.valve["rows"][0]
    assert ideal["time_constant"] == 0.0
    assert max(jerk) < ideal["step_jerk_peak"]
    assert jerk[-1] < 0.5 * jerk[0]
    # what the model gives: one switching event sets the peak, and it moves with the lag
    assert not study.monotonic(jerk)


def test_a_slower_valve_raises_the_body_acceleration_on_the_sweep(result):
    rows = [r for r in result.valve["rows"]]
    assert study.monotonic([r["chirp_acceleration_peak"] for r in rows], increasing=True)
    assert study.monotonic([r["chirp_acceleration_rms"] for r in rows], increasing=True)


def test_peak_jerk_is_on_openings_and_openings_are_much_faster():
    damper = study.seed_damper(1e6)
    times = study.coefficient_switching_times(damper, 0.005)
    assert times["opening_over_tau"] < 0.5
    assert times["closing_over_tau"] > 2.0


def test_peak_jerk_falls_on_an_opening(result):
    for row in result.valve["rows"]:
        assert row["chirp_jerk_peak_while_opening"]


def test_ideal_valve_jerk_grows_as_one_over_dt():
    car = sa.parameter_set("goszczak2020")
    damper = study.seed_damper(1e6, time_constant=np.array([0.0, 0.005]))
    jerks = [study.peak_jerk(sa.simulate(car, damper, sa.control.SignSwitching(),
                                         sa.roads.Chirp(), duration=8.0, dt=dt, signals=[]))
             for dt in (1e-4, 5e-5)]
    assert jerks[1][0] / jerks[0][0] == pytest.approx(2.0, rel=0.1)  # ideal: 1 / dt
    assert jerks[1][1] / jerks[0][1] == pytest.approx(1.0, abs=0.2)  # 5 ms: converging


def test_the_switching_time_runs_are_converged_in_acceleration(result):
    assert result.valve["coarse_fine_acceleration_difference"] < 0.02
    assert result.valve["diagnostics"] == []


# ---------------------------------------------------------------- the seed's claim


def test_ideal_hydraulic_valve_keeps_the_ideal_damper_result(result):
    valve = result.valve
    ideal_valve = valve["rows"][0]
    assert ideal_valve["time_constant"] == 0.0
    keeps = ideal_valve["keeps_ideal"]
    assert keeps["keeps"]
    assert keeps["hydraulic_whole_record_change_percent"] == pytest.approx(
        keeps["ideal_whole_record_change_percent"], abs=1.0)
    assert valve["ideal_verdict"]["holds_only_above_body_resonance"]
    assert not valve["ideal_verdict"]["holds_for_whole_record"]


def test_slow_valves_lose_the_ideal_result(result):
    slowest = result.valve["rows"][-1]
    assert slowest["time_constant"] == pytest.approx(0.02)
    assert not slowest["keeps_ideal"]["keeps"]
    verdict = slowest["claim"]
    assert len(verdict["bands_where_it_holds"]) < len(
        result.valve["ideal_verdict"]["bands_where_it_holds"])


def test_keeps_ideal_result_compares_bands_and_outcome():
    ideal = {"bands_where_it_holds": ["2.00-2.25 Hz"], "holds_for_whole_record": False,
             "whole_record_change_percent": 40.0, "holds_only_above_body_resonance": True}
    same = dict(ideal, whole_record_change_percent=45.0)
    other = dict(ideal, bands_where_it_holds=[], holds_only_above_body_resonance=False)
    assert study.keeps_ideal_result(ideal, same)["keeps"]
    assert not study.keeps_ideal_result(ideal, other)["keeps"]


# ---------------------------------------------------------------- settings


@pytest.mark.parametrize("field, value", [
    ("valve_time_constant", -0.001), ("time_constants", (0.002, -0.01)),
    ("critical_flow_numbers", (0.0,)), ("jerk_dt", 0.0), ("curve_points", 3),
    ("max_speed", np.array([1.0, 2.0]))])
def test_bad_hydraulic_settings_are_refused(field, value):
    with pytest.raises(sa.ParameterError, match=field):
        study.HydraulicSettings(**{field: value})


def test_study_time_constants_include_the_ideal_and_the_default_valve():
    taus = study.HydraulicSettings(valve_time_constant=0.006,
                                   time_constants=(0.01, 0.002)).study_time_constants()
    np.testing.assert_array_equal(taus, [0.0, 0.002, 0.006, 0.01])


# ---------------------------------------------------------------- the report section


def test_build_writes_its_figures(built):
    out, _, metrics = built
    names = sorted(p.name for p in out.glob("hyd_*.png"))
    assert names == sorted(metrics["figures"].values())
    assert len(names) == 6
    for name in names:
        assert (out / name).stat().st_size > 10_000


def test_build_metrics_are_json_and_complete(built):
    _, _, metrics = built
    text = json.dumps(metrics)
    again = json.loads(text)
    assert again["valve_time"]["chirp_jerk_decreases_monotonically"] is True
    assert again["linear_coefficient"] == pytest.approx(LINEAR_EQUIVALENT, abs=0.05)
    assert len(again["valve_time"]["rows"]) == 11


def test_build_parts_carry_the_key_numbers(built):
    _, parts, metrics = built
    page = "".join(parts)
    default = next(r for r in metrics["force_curves"]
                   if r["sizing"] == "consistent" and r["critical_flow_number"] == 1e3)
    laminar = next(r for r in metrics["force_curves"]
                   if r["sizing"] == "consistent" and r["critical_flow_number"] == 1e6)
    turbulent = next(r for r in metrics["force_curves"]
                     if r["sizing"] == "turbulent" and r["critical_flow_number"] == 1e6)
    chirp = metrics["passive"]["changes_percent"]["chirp"]["default"]
    assert f"{default['ratio_at_0.1']:.2f} times the linear force at 0.1 m/s" in page
    assert f"{default['ratio_at_2']:.2f} at 2 m/s" in page
    assert f"{chirp['body_acceleration_rms']:+.1f} %" in page
    assert f"linear within {100 * laminar['max_deviation']:.2f} %" in page
    assert f"{turbulent['ratio_at_1']:.0f} times too stiff" in page
    assert "inferred from the seed&#x27;s Fig. 10" in page
    rows = metrics["valve_time"]["rows"]
    two = next(r for r in rows if r["time_constant"] == 0.002)
    assert f"{two['chirp_jerk_peak']:.3g}" in page
    assert page.count("<table>") >= 5
    assert all(name in page for name in metrics["figures"].values())
