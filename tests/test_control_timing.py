"""The control-timing study: sensing and timing, the neutral position, jerk-free switching.

One small study (two laws, one speed pair, short roads at dt = 1 ms) is run once per module;
the tests check what it must show and that its numbers are what its parts say they are.
"""

import dataclasses
import json
import math
import re

import numpy as np
import pytest

import semiactive as sa
from semiactive.exceptions import ParameterError
from semiactive.report import html, jsonable
from semiactive.report.timing_section import timing_section
from semiactive.studies import control_timing as ct
from semiactive.studies import ride

KMH = 1 / 3.6
SETTINGS = ct.TimingSettings(
    speeds=(50 * KMH, 90 * KMH), seeds=2, duration=12.0, dt=1e-3,
    laws=("SignSwitching", "Skyhook"), periods=(1e-3, 10e-3, 25e-3),
    neutral_time_constants=(0.3, 1.5), mismatch_window=1.0,
    hysteresis_fractions=(0.1, 1.0), rate_limits=(300.0, 30.0),
    valve_time_constants=(3e-3, 30e-3))


@pytest.fixture(scope="module")
def study():
    return ct.run_timing_study(SETTINGS)


def law_index(study, name):
    return study.sensing_timing.laws.index(name)


def test_results_are_relative_to_a_passive_run_on_the_same_roads(study):
    assert study.sensing_timing.passive is study.passive
    assert study.jerk.passive is study.passive
    road = ride.iso_road(SETTINGS, np.asarray(SETTINGS.speeds)[:, None],
                         SETTINGS.seed_values[None, :])
    passive = sa.simulate(study.car, sa.dampers.Linear(SETTINGS.c_max), sa.control.Passive(),
                          road, duration=SETTINGS.duration, dt=SETTINGS.dt, signals=[],
                          initial_state="road")
    a_w = passive.summary["weighted_body_acceleration_rms"].reshape(passive.batch_shape)
    np.testing.assert_allclose(study.passive.a_w, np.sqrt(np.mean(a_w**2, axis=-1)),
                               rtol=1e-12)
    st = study.sensing_timing
    np.testing.assert_allclose(st.vs_passive_percent(),
                               100 * (st.a_w / study.passive.a_w - 1), rtol=1e-12)
    np.testing.assert_array_equal(st.cost_percent()[:, 0, 0], 0.0)
    sky = law_index(study, "Skyhook")
    kept = st.gain_kept()[sky]
    assert kept[0, 0] == pytest.approx([1.0, 1.0])
    assert np.all(st.a_w[sky, 0, 0] < study.passive.a_w)  # skyhook has a gain to keep


def test_a_longer_controller_period_costs_skyhook_comfort(study):
    st = study.sensing_timing
    sky = law_index(study, "Skyhook")
    production = ct.SENSING_MODES.index("production")
    for mode in (0, production):
        a_w = st.a_w[sky, mode, 1:]  # (periods, speeds)
        assert np.all(a_w[-1] > a_w[0]), mode
    assert np.all(st.a_w[sky, 0, 1:] > st.a_w[sky, 0, 0])  # any period costs the ideal law
    assert study.finding("period_costs_comfort").holds == bool(
        np.all(st.cost_percent()[:, production, -1] > st.cost_percent()[:, production, 1]))


def test_production_sensing_differs_from_ideal_and_noise_from_estimation(study):
    st = study.sensing_timing
    ideal, noise_free, production = (ct.SENSING_MODES.index(m) for m in ct.SENSING_MODES)
    assert np.all(st.a_w[:, production] != st.a_w[:, ideal])
    assert np.all(st.a_w[:, production] != st.a_w[:, noise_free])
    assert not ct.sensing_of("noise_free", 3).ideal
    assert ct.sensing_of("noise_free", 3).deflection_noise == 0.0
    assert ct.sensing_of("production", 3).seed == 3
    np.testing.assert_array_equal(st.firm_share > 0.0, True)
    assert not np.any(st.same_as_passive)


def test_stale_calibration_changes_the_switching_and_a_stop_or_a_filter_recovers_it(study):
    n = study.neutral
    stale, stops = n.variants.index("stale"), n.variants.index("at_stops")
    slow = int(np.nanargmax(n.time_constants))
    assert n.offset == pytest.approx(
        (SETTINGS.calibrated_sprung_mass - SETTINGS.loaded_sprung_mass) * 9.80665
        / study.car.spring_stiffness)
    assert n.mismatch_share[stale] > 0.2
    assert n.mismatch_share[stops] == 0.0
    assert n.settled_mismatch_share[slow] < n.mismatch_share[stale]
    # after its settling time the filtered neutral switches wrongly less often than the stale
    settled = n.window_time > SETTINGS.settle_multiple * n.time_constants[slow]
    assert n.window_mismatch[slow, settled].mean() < 0.75 * n.window_mismatch[stale, settled].mean()
    assert np.all(n.comfort_cost_percent()[stale] > 0.0)
    np.testing.assert_allclose(n.comfort_cost_percent()[stops], 0.0, atol=1e-12)
    assert np.all(n.calibrated["a_w"] < n.passive["a_w"])
    # a filter faster than the body motion (0.3 s: corner 0.5 Hz) takes the motion for a
    # neutral drift and recovers nothing; the slow one gets half way within its settling time
    fast = int(np.nanargmin(n.time_constants))
    assert n.settled_mismatch_share[fast] > 0.75 * n.mismatch_share[stale]
    assert n.settled_mismatch_share[slow] < 0.6 * n.mismatch_share[stale]
    assert 0.0 < n.recovery_time[0, slow] <= SETTINGS.settle_multiple * n.time_constants[slow]
    assert n.recovery_time[0, stops] == 0.0 and math.isnan(n.recovery_time[0, stale])
    assert study.finding("calibration_at_stop_recovers").holds


def test_recovery_time_reads_the_first_window_past_the_threshold():
    t = np.arange(1.0, 11.0)
    shares = np.array([0.5, 0.45, 0.3, 0.2, 0.12, 0.1, 0.1, 0.11, 0.1, 0.1])
    stale = np.full(10, 0.5)
    # stale 0.5, settled 0.1: half way is 0.3 (third window), 90 % is 0.14 (fifth)
    assert ct.recovery_time(t, shares, stale, 0.1, 0.5) == 3.0
    assert ct.recovery_time(t, shares, stale, 0.1, 0.9) == 5.0
    # the threshold follows the stale share of the same window
    assert ct.recovery_time(t, shares, np.r_[0.3, 0.3, 0.3, stale[3:]], 0.1, 0.5) == 4.0
    assert ct.recovery_time(t, np.zeros(10), stale, 0.0, 0.9) == 0.0
    assert math.isnan(ct.recovery_time(t, stale, stale, 0.1, 0.5))  # never
    assert math.isnan(ct.recovery_time(t, shares, np.full(10, 0.05), 0.1, 0.5))  # no gap


def test_rate_limit_and_valve_lag_lower_the_jerk_hysteresis_barely(study):
    jerk = study.jerk
    for j, law in enumerate(jerk.laws):
        free = jerk.free["jerk_peak"][j]
        for mechanism in ("rate_limit", "valve_lag"):
            sweep = jerk.sweep(law, mechanism)
            assert np.all(sweep.jerk_peak < 0.5 * free), (law, mechanism)
            # the slowest blend or valve has the lowest jerk
            assert np.all(sweep.jerk_peak[-1] < sweep.jerk_peak[0]), (law, mechanism)
        hysteresis = jerk.sweep(law, "hysteresis")
        np.testing.assert_allclose(hysteresis.settings,
                                   hysteresis.values * jerk.switching_rms[j])
        assert np.all(hysteresis.jerk_peak[0] > 0.5 * free)  # a band still switches at once
    ratio = jerk.dt_check.ratio()
    assert np.all((ratio[0] > 1.6) & (ratio[0] < 2.4))  # the free peak is ~ 1 / dt
    assert np.all(np.abs(ratio[1:] - 1.0) < 0.1)


def test_switching_rms_is_the_rms_of_the_law_s_own_function(car):
    road = sa.roads.ISO8608(road_class="C", speed=20.0, length=60.0, seed=2)
    law = sa.control.SignSwitching()
    result = sa.simulate(car, sa.dampers.TwoState(22.0, 2200.0), law, road, duration=2.0,
                         dt=1e-3, signals=ct.measurement_signals(law), initial_state="road")
    direct = sa.control.sign_switching_function(result["suspension_deflection"],
                                                result["suspension_velocity"])
    assert ct.switching_rms(law, car, result, (22.0, 2200.0), max_samples=10**6) == \
        pytest.approx(np.sqrt(np.mean(direct**2)), rel=1e-12)


def test_findings_are_judged_and_unique(study):
    keys = [f.key for f in study.findings]
    assert len(keys) == len(set(keys))
    assert all(isinstance(f.holds, bool) and f.claim and f.evidence for f in study.findings)
    assert {"sensing_keeps_gain", "stale_neutral_changes_switching", "filtering_recovers",
            "jerk_is_a_step_artefact", "jerk_Skyhook_rate_limit"} <= set(keys)
    assert study.finding("stale_neutral_changes_switching").holds
    with pytest.raises(KeyError):
        study.finding("no such finding")
    exported = json.loads(json.dumps(jsonable(study.to_dict()), allow_nan=False))
    assert exported["neutral"]["offset"] == study.neutral.offset
    assert exported["settings"]["laws"] == list(SETTINGS.laws)
    assert len(exported["findings"]) == len(study.findings)


@pytest.mark.parametrize("options, message", [
    ({"periods": (1.5e-3,)}, "whole multiple"),
    ({"laws": ("Skyhok",)}, "Skyhook"),
    ({"laws": ("ActiveLQR",)}, "laws"),
    ({"jerk_laws": ("PowerDriven",)}, "on-off"),
    ({"neutral_time_constants": (5.0,)}, "duration"),
    ({"dt": 1e-2}, "Wk"),
    ({"seeds": 0}, "seeds"),
    ({"c_min": 3000.0}, "c_min"),
])
def test_settings_refuse_what_cannot_run(options, message):
    with pytest.raises(ParameterError, match=message):
        dataclasses.replace(SETTINGS, **options)


def test_the_section_draws_the_figures_and_quotes_the_results(study, tmp_path):
    fragment = timing_section(study, tmp_path)
    for name in ("timing_sensing.png", "timing_neutral.png", "timing_jerk.png"):
        assert (tmp_path / name).stat().st_size > 10_000
        assert f'src="{name}"' in fragment
    assert fragment.count("<h2>") == 3
    assert f"{1e3 * study.neutral.offset:+.1f} mm" in fragment
    assert all(html.escape(f.evidence) in fragment for f in study.findings)
    assert not re.search(r"\bnan\b", fragment, re.IGNORECASE)
