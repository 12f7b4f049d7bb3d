"""Ride study: sqrt(Gd v) scaling on ISO roads, the GAMT sweep (Fig. 2), the comparison and
trade-off helpers, the measured-profile path and the report section."""

import json
import pathlib

import numpy as np
import pytest

import semiactive as sa
from semiactive import indicators, iso8608
from semiactive.report import ride_section
from semiactive.studies import frequency as fr
from semiactive.studies import ride

WIDE_BAND = (0.011, 10.0)


def _pooled(result, key):
    return indicators.pooled_rms(np.asarray(result.summary[key]))


def _passive_on_iso(car, road_class, speed, seeds, duration, dt, band=iso8608.DEFAULT_BAND):
    # one whole profile per run: length = speed x duration (a generated profile is one period)
    road = sa.roads.ISO8608(road_class, speed=speed, length=speed * duration, seed=seeds,
                            band=band)
    return sa.simulate(car, sa.dampers.Linear(2200.0), sa.control.Passive(), road,
                       duration=duration, dt=dt, signals=[], initial_state="road")


# --- sqrt(Gd(n0) v) scaling of a linear car -------------------------------------------------------


def test_one_road_class_up_doubles_the_linear_responses(car):
    """Class D has 4 x the Gd(n0) of class C; with the same seeds the profile is exactly twice
    as high, so a linear car's responses double to rounding (1e-9)."""
    seeds = np.arange(1, 5)
    c_road = _passive_on_iso(car, "C", 20.0, seeds, 50.0, 1e-3)
    d_road = _passive_on_iso(car, "D", 20.0, seeds, 50.0, 1e-3)
    for key in ("weighted_body_acceleration_rms", "dynamic_tyre_load_ratio",
                "suspension_deflection_rms"):
        np.testing.assert_allclose(np.asarray(d_road.summary[key]) / c_road.summary[key], 2.0,
                                   rtol=1e-9, err_msg=key)


def test_four_times_the_speed_doubles_the_linear_responses(car):
    """Four times the speed doubles a_w and the tyre-load RMS (road velocity PSD ~ Gd v).

    Set-up: speeds 10 and 40 m/s, 6 seeds, 200 s each on whole profiles, the spatial band
    widened to ISO 8608:2016's 10 cycles/m so that the road covers the car's response at both
    speeds. Tolerance from the seed-to-seed spread: the per-seed ratio spreads by 0.14 % (std /
    mean, measured with 8 seeds), so the pooled ratio of 6 seeds has a standard error of
    ~0.06 %; 0.3 % is 5 standard errors, and the test first checks that the spread is below
    0.3 % (else that tolerance would not be justified).

    The law is exact for white road velocity; a finite band bends it: the tyre sees the short
    waves directly, and the part of its load above the band's top does not grow with v. The
    spectral integral gives that bias (a_w -0.01 %, tyre load +1.8 % here); the tyre-load ratio
    is compared with 2 x (1 + bias), and the bias itself must stay below 2 %.
    """
    seeds = np.arange(1, 7)
    slow = _passive_on_iso(car, "C", 10.0, seeds, 200.0, 5e-4, WIDE_BAND)
    fast = _passive_on_iso(car, "C", 40.0, seeds, 200.0, 5e-4, WIDE_BAND)
    for key, oracle_key, bias_limit in (
            ("weighted_body_acceleration_rms", "weighted_body_acceleration_rms", 0.001),
            ("dynamic_tyre_load_ratio", "dynamic_tyre_load_ratio", 0.02)):
        per_seed = np.asarray(fast.summary[key]) / np.asarray(slow.summary[key])
        assert per_seed.std() / per_seed.mean() < 0.003, (key, per_seed)
        ratio = _pooled(fast, key) / _pooled(slow, key)
        spectral = (fr.spectral_rms(car, 2200.0, 256e-6, 40.0, WIDE_BAND)[oracle_key]
                    / fr.spectral_rms(car, 2200.0, 256e-6, 10.0, WIDE_BAND)[oracle_key])
        assert abs(spectral / 2.0 - 1.0) < bias_limit, (key, spectral)
        assert ratio == pytest.approx(spectral, rel=0.003), key
        assert ratio == pytest.approx(2.0, rel=bias_limit + 0.003), key


# --- settings -------------------------------------------------------------------------------------


def test_default_settings_are_the_seed_study():
    settings = ride.RideSettings()
    assert settings.gd_n0 == pytest.approx(256e-6)  # class C, geometric mean
    np.testing.assert_allclose(np.array(settings.speeds) * 3.6, [30, 60, 90, 120])
    assert settings.gamt.size == 40 and settings.gamt[0] == 0.05 and settings.gamt[-1] == 1.0
    assert settings.seeds >= 4 and settings.duration == 100.0
    assert settings.c_min == pytest.approx(0.01 * settings.c_max) and settings.c_max == 2200.0
    assert settings.profile is None
    json.dumps(settings.to_dict())


@pytest.mark.parametrize("change, match", [
    ({"dt": 0.01}, "Wk"), ({"c_min": 2200.0}, "c_min"), ({"seeds": 0}, "seeds"),
    ({"gamt_max": 0.01}, "gamt_max"), ({"road_class": "Z"}, "road_class|class"),
    ({"speeds": (10.0, -5.0)}, "speeds"), ({"gamt_values": 2.5}, "gamt_values")])
def test_bad_settings_are_refused(change, match):
    with pytest.raises(sa.ParameterError, match=match):
        ride.RideSettings(**change)


# --- the GAMT sweep (seed Fig. 2) -----------------------------------------------------------------


@pytest.fixture(scope="module")
def sweep():
    return ride.run_gamt_sweep(ride.RideSettings())


def test_gamt_sweep_shapes_and_values(sweep):
    shape = (4, 40, 4)
    for name in ("a_w", "tyre_load_ratio", "travel_rms", "travel_peak", "acceleration_rms"):
        values = getattr(sweep, name)
        assert values.shape == shape, name
        assert np.all(np.isfinite(values)) and np.all(values > 0), name
    car = sa.parameter_set("goszczak2020")
    np.testing.assert_allclose(sa.gamt(car, sweep.damping), sweep.gamt, rtol=1e-12)
    assert sweep.case_steps == 640 * 100_000


def test_passive_wp_curves_are_smooth_and_single_peaked(sweep):
    wp1, wp2 = sweep.wp()
    assert wp1.shape == wp2.shape == (4, 40)
    assert np.all(np.isfinite(wp1)) and np.all(np.isfinite(wp2))
    for curve in (*wp1, *wp2):
        steps = np.sign(np.diff(curve))
        assert np.count_nonzero(steps[1:] != steps[:-1]) == 1  # rises, then falls: one peak
        # smooth: every point within 3 % of the mean of its neighbours (10 % at the three
        # lowest GAMT values, where the curves bend sharply); found: 1.3 % and 6.1 %. The
        # shared seeds make the curves smooth; independent seeds would add ~2-5 % noise.
        kink = np.abs(np.diff(curve, 2)) / curve[1:-1]
        assert kink.max() < 0.10 and kink[3:].max() < 0.03
    # higher speed, rougher ride: every indicator falls with speed at every GAMT
    assert np.all(np.diff(wp1, axis=0) < 0) and np.all(np.diff(wp2, axis=0) < 0)


def test_comfort_needs_less_damping_than_road_holding(sweep):
    for row in ride.sweep_findings(sweep):
        assert row["gamt_best_comfort"] < row["gamt_best_road_holding"]
        rise = row["rise_together"]
        assert rise and rise[0][0] == pytest.approx(0.05)
        assert rise[0][1] <= row["gamt_best_comfort"] + 0.025  # ends at the comfort optimum


def test_consistency_on_hand_made_curves():
    x = np.linspace(0.0, 1.0, 11)
    wp1 = -(x - 0.2) ** 2  # peaks at 0.2
    wp2 = -(x - 0.6) ** 2  # peaks at 0.6
    found = ride.consistency(x, wp1, wp2)
    assert found["rise_together"] == [(0.0, pytest.approx(0.2))]
    assert found["conflict"] == [(pytest.approx(0.2), pytest.approx(0.6))]
    assert found["fall_together"] == [(pytest.approx(0.6), 1.0)]
    assert ride.covered_share(found["fall_together"], (0.4, 0.6)) == 0.0
    assert ride.covered_share(found["fall_together"], (0.5, 0.9)) == pytest.approx(0.75)


def test_optimum_refines_a_sampled_parabola():
    x = np.linspace(0.0, 1.0, 9)
    assert ride.optimum(x, -(x - 0.33) ** 2) == pytest.approx(0.33, abs=1e-12)
    assert ride.optimum(x, x) == 1.0  # maximum at the grid end stays there


def test_pareto_position_on_hand_made_points():
    g = np.array([0.1, 0.2, 0.3, 0.4])
    wp1 = np.array([1.0, 2.0, 1.5, 1.0])
    wp2 = np.array([1.0, 2.0, 3.0, 2.5])
    found = ride.pareto_position(wp1, wp2, g, (1.8, 2.2))
    assert found["dominated_by"] == []
    assert found["dominates"] == [(0.1, 0.1)]
    assert found["wp2_of_passive_at_same_wp1"] == 2.0
    assert ride.pareto_position(wp1, wp2, g, (0.5, 0.5))["dominated_by"] == [(0.1, 0.4)]


# --- passive vs semi-active on ISO roads ----------------------------------------------------------

SMALL = {"speeds": (10.0, 25.0), "seeds": 2, "duration": 20.0, "gamt_values": 8,
             "frequency_count": 6, "settle_time": 4.0, "window": 3.0}


def test_two_state_held_equal_is_the_passive_car():
    """With c_min = c_max the seed's law cannot change anything: the paired comparison must
    show no change at all (same roads, same start)."""
    settings = ride.RideSettings(**SMALL, c_min=2199.999999, c_max=2200.0)
    comparison = ride.run_iso_comparison(settings)
    for name, change in comparison.change_percent().items():
        if name != "lift_off_share":
            np.testing.assert_allclose(change, 0.0, atol=1e-5, err_msg=name)


def test_comparison_runs_on_the_sweep_roads():
    """The passive c_max runs of the comparison are the sweep's runs at GAMT(c_max): same
    roads, same start (the report calls the runs paired)."""
    car = sa.parameter_set("goszczak2020")
    settings = ride.RideSettings(**{**SMALL, "gamt_values": 3},
                                 gamt_min=ride.gamt_of_passive(car, 2200.0), gamt_max=1.0)
    sweep = ride.run_gamt_sweep(settings)
    comparison = ride.run_iso_comparison(settings)
    np.testing.assert_allclose(sweep.a_w[:, 0, :], comparison.passive_per_seed["a_w"],
                               rtol=1e-9)
    np.testing.assert_allclose(sweep.tyre_load_ratio[:, 0, :],
                               comparison.passive_per_seed["tyre_load_ratio"], rtol=1e-9)


def test_comparison_pools_seeds_like_joined_rides():
    settings = ride.RideSettings(**SMALL)
    comparison = ride.run_iso_comparison(settings)
    per_seed = comparison.semi_active_per_seed["a_w"]
    assert per_seed.shape == (2, 2)
    np.testing.assert_allclose(comparison.semi_active["a_w"],
                               np.sqrt(np.mean(per_seed**2, axis=-1)), rtol=1e-12)
    assert comparison.window["passive"]["body_acceleration"].shape[0] == 2


def test_on_off_law_a_w_at_one_millisecond_is_within_one_percent(car):
    """The report runs the on-off law at dt = 1 ms; the sampled switching converges at first
    order, and a_w must be within 1 % of dt = 0.25 ms."""
    road = sa.roads.ISO8608("C", speed=np.array([30.0, 120.0]) / 3.6, length=3400.0, seed=1)
    damper = sa.dampers.TwoState(c_min=22.0, c_max=2200.0)
    a_w = [np.asarray(sa.simulate(car, damper, sa.control.SignSwitching(), road,
                                  duration=100.0, dt=dt, signals=[], initial_state="road")
                      .summary["weighted_body_acceleration_rms"]) for dt in (1e-3, 2.5e-4)]
    np.testing.assert_allclose(a_w[0], a_w[1], rtol=0.01)


# --- measured profile -----------------------------------------------------------------------------


def _write_profile(path: pathlib.Path, length=300.0, spacing=0.05):
    """A small test profile (a few sines, written by the test: NOT a measured road)."""
    x = np.arange(0.0, length + spacing / 2, spacing)
    height_mm = (8.0 * np.sin(2 * np.pi * x / 23.0) + 3.0 * np.sin(2 * np.pi * x / 4.1 + 1.0)
                 + 1.0 * np.sin(2 * np.pi * x / 0.9 + 2.0))
    lines = ["# test profile written by tests/test_ride_study.py", "distance [m], height [mm]"]
    lines += [f"{a:.4f}, {b:.5f}" for a, b in zip(x, height_mm)]
    path.write_text("\n".join(lines) + "\n")
    return x, height_mm * 1e-3


def test_no_profile_gives_no_measured_result():
    assert ride.run_measured(ride.RideSettings()) is None


def test_measured_profile_path_with_a_small_csv(tmp_path, car):
    path = tmp_path / "profile.csv"
    x, height = _write_profile(path)
    settings = ride.RideSettings(profile=path, profile_speed=15.0)
    measured = ride.run_measured(settings)
    assert measured.path == str(path)
    assert measured.length == pytest.approx(300.0)
    assert measured.duration == pytest.approx(20.0)
    # the same run by hand, from the same file
    road = sa.roads.Measured(x, height, speed=15.0)
    direct = sa.simulate(car, sa.dampers.TwoState(c_min=22.0, c_max=2200.0),
                         sa.control.SignSwitching(), road, duration=20.0, dt=1e-3, signals=[],
                         initial_state="road")
    assert measured.semi_active["a_w"] == pytest.approx(
        float(direct.summary["weighted_body_acceleration_rms"][0]), rel=1e-6)
    assert measured.semi_active["travel_peak"] == pytest.approx(
        float(direct.summary["suspension_deflection_peak"][0]), rel=1e-6)
    assert all(np.isfinite(v) for v in measured.passive.values())


def test_missing_profile_file_is_a_clear_error(tmp_path):
    settings = ride.RideSettings(profile=tmp_path / "nowhere.csv")
    with pytest.raises(sa.ParameterError, match="does not exist"):
        ride.run_measured(settings)


# --- the report section ---------------------------------------------------------------------------


def test_build_writes_figures_and_returns_parts_with_the_numbers(tmp_path):
    path = tmp_path / "road.csv"
    _write_profile(path)
    settings = ride.RideSettings(**SMALL, profile=path, profile_speed=15.0)
    out = tmp_path / "report"
    parts, metrics = ride_section.build(out, settings)
    pngs = sorted(p.name for p in out.glob("*.png"))
    assert pngs == ["ride_fig1_tradeoff.png", "ride_fig2_wp_vs_gamt.png",
                    "ride_frequency_response.png", "ride_iso_road.png"]
    assert all((out / name).stat().st_size > 10_000 for name in pngs)
    text = "".join(parts)
    json.loads(json.dumps(metrics))
    for name in pngs:
        assert f'src="{name}"' in text
    for row in metrics["gamt_sweep"]["findings"]:
        assert f"{row['gamt_best_comfort']:.3f}" in text
        assert f"{row['gamt_best_road_holding']:.3f}" in text
    change = metrics["iso_road"]["change_percent"]["a_w"]
    assert f"{-max(change):.1f}-{-min(change):.1f} %" in text
    assert "reference [5], which is not available" in text
    claims = metrics["gamt_sweep"]["seed_ranges"]
    for name, claimed, key in (("rise", ride.SEED_CONSISTENT_RISE, "rise_together"),
                               ("fall", ride.SEED_CONSISTENT_FALL, "fall_together")):
        claim = claims[name]
        covered = [ride.covered_share(r[key], claimed) for r in metrics["gamt_sweep"]["findings"]]
        assert claim["claimed"] == list(claimed) and claim["covered"] == covered
        expected = ("confirmed" if min(covered) >= 1.0 - 1e-9 else
                    "partly confirmed" if max(covered) > 0.0 else "not confirmed")
        assert claim["verdict"] == expected
        word = expected if expected == "confirmed" else expected.upper()
        assert (f"GAMT {claimed[0]:g}-{claimed[1]:g} is {word}:" in text
                and f"covering {100 * min(covered):.0f}" in text), name
    assert str(path) in text and metrics["measured_profile"]["path"] == str(path)
    assert "No measured profile was given" not in text
    found = metrics["frequency_response"]
    assert max(found["passive_vs_analytic_max_deviation"].values()) < 0.01


def test_build_without_a_profile_says_so(tmp_path):
    parts, metrics = ride_section.build(tmp_path, ride.RideSettings(**SMALL))
    text = "".join(parts)
    assert metrics["measured_profile"] is None
    assert "No measured profile was given" in text and "--profile FILE" in text
    assert "synthetic ISO road, not the scanned real road" in text
