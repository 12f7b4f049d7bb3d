"""The warm-up (``simulate(warm_up=...)``): the first seconds of a run are simulated but left out
of every summary metric. The compiled summary is the window of the run's own histories (the
weighting filtered over the whole record), the reference agrees with it as closely as without
a warm-up, no warm-up changes no bit, a few seconds of warm-up remove the start's kick, every
bad warm-up is refused naming it, and a scenario's ``[run] warm_up`` reaches its runs."""

import warnings

import numpy as np
import pytest
import scipy.signal

import semiactive as sa
from semiactive import metrics
from semiactive.engine import batch
from semiactive.exceptions import ParameterError, SemiactiveWarning
from semiactive.scenario import load_scenario
from semiactive.studies.scenario import RunSettings, run_scenario
from semiactive.vehicle import STANDARD_GRAVITY

CAR = sa.parameter_set("goszczak2020")
TWO_STATE = sa.dampers.TwoState(c_min=22.0, c_max=2200.0)  # the seed's (test_accuracy.py)
SEED_LAW = sa.control.SignSwitching()
DT = 1e-3  # [s]
STATIC_LOAD = (CAR.sprung_mass + CAR.unsprung_mass) * STANDARD_GRAVITY  # [N]


def _rough_road(seeds, duration):
    """An ISO 8608 class D road at 30 m/s (rough and fast: the tyre lifts off), long enough for
    ``duration`` [s]."""
    return sa.roads.ISO8608("D", speed=30.0, length=30.0 * (duration + 1.0), seed=seeds)


def _quiet(**options):
    """``sa.simulate`` of the seed's law and damper on ``options``, its warnings silenced."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", SemiactiveWarning)
        return sa.simulate(CAR, TWO_STATE, SEED_LAW, **options)


def test_the_summary_is_the_window_of_the_runs_own_histories():
    warm_up, duration = 1.5, 4.0
    road = _rough_road(np.array([1, 2, 3]), duration)
    result = _quiet(road=road, duration=duration, dt=DT, initial_state="road",
                    warm_up=warm_up)
    whole = _quiet(road=road, duration=duration, dt=DT, initial_state="road", signals=[])
    start = round(warm_up / DT)
    window = {name: result[name][:, start:] for name in result.signal_names}
    weighted = scipy.signal.sosfilt(metrics.weighting_sos("Wk", 1.0 / DT),
                                    result["body_acceleration"], axis=-1)[:, start:]
    tyre = window["tyre_force"]
    expected = {"dynamic_tyre_load_ratio": np.sqrt(np.mean(tyre**2, axis=-1)) / STATIC_LOAD,
                "tyre_lift_off_share": np.mean(tyre <= -STATIC_LOAD, axis=-1),
                "weighted_body_acceleration_rms": np.sqrt(np.mean(weighted**2, axis=-1)),
                "weighted_body_acceleration_vdv": (np.sum(weighted**4, axis=-1) * DT) ** 0.25}
    statistics = {"rms": lambda x: np.sqrt(np.mean(x**2, axis=-1)),
                  "peak": lambda x: np.abs(x).max(axis=-1), "mean": lambda x: x.mean(axis=-1)}
    for key in result.summary:
        signal, _, statistic = key.rpartition("_")
        if signal in window:
            expected[key] = statistics[statistic](window[signal])
    assert set(expected) == set(result.summary)  # every streamed metric, sums and peaks
    samples = result.time.size - start
    for key, values in expected.items():
        # a lift-off share may count one sample on the other side of the threshold
        count = 1.0 / samples if key == "tyre_lift_off_share" else 0.0
        np.testing.assert_allclose(result.summary[key], values, rtol=1e-9, atol=count,
                                   err_msg=key)
    assert np.all(result.summary["tyre_lift_off_share"] > 0.0)
    for key in ("dynamic_tyre_load_ratio", "tyre_lift_off_share", "body_acceleration_rms",
                "weighted_body_acceleration_vdv"):
        assert not np.allclose(result.summary[key], whole.summary[key], rtol=1e-6), key
    assert (result.provenance["warm_up"], whole.provenance["warm_up"]) == (warm_up, 0.0)
    assert result.provenance["duration"] == duration  # the whole simulated time
    assert result.time[-1] == duration and result["tyre_force"].shape[-1] == result.time.size


@pytest.mark.parametrize("law, tolerance", [(sa.control.SignSwitching(), 5e-3),
                                            (sa.control.SignSwitching(period=0.02), 2e-4)],
                         ids=["event-located", "sampled"])
def test_fast_and_reference_agree_with_a_warm_up_as_without(law, tolerance):
    """The seed's chirp with the tolerances of tests/test_accuracy.py (5e-3 against the
    event-located reference, 2e-4 where both sample the control), over the window."""
    road = sa.roads.Chirp()
    fast = sa.simulate(CAR, TWO_STATE, law, road, signals=[], warm_up=2.0)
    ref = sa.simulate(CAR, TWO_STATE, law, road, signals=[], warm_up=2.0, method="reference")
    whole = sa.simulate(CAR, TWO_STATE, law, road, signals=[])
    for key in ("body_acceleration_rms", "body_acceleration_peak"):
        assert fast.summary[key][0] == pytest.approx(ref.summary[key][0], rel=tolerance), key
    # the window moves the RMS by far more than the two solvers differ
    change = fast.summary["body_acceleration_rms"][0] / whole.summary["body_acceleration_rms"][0]
    assert abs(change - 1.0) > 10 * tolerance
    assert ref.provenance["warm_up"] == fast.provenance["warm_up"] == 2.0


def test_no_warm_up_changes_no_bit():
    road = _rough_road(np.array([1, 2]), 2.0)
    for method, duration in (("fast", 2.0), ("reference", 0.5)):
        options = dict(road=road, duration=duration, dt=DT, initial_state="road",
                       signals=["tyre_force"], method=method)
        given, omitted = _quiet(warm_up=0.0, **options), _quiet(**options)
        assert list(given.summary) == list(omitted.summary)
        for key in omitted.summary:
            assert np.array_equal(given.summary[key], omitted.summary[key]), (method, key)
        assert np.array_equal(given["tyre_force"], omitted["tyre_force"])


def _pooled(values):
    return float(np.sqrt(np.mean(np.square(values))))  # RMS values pooled over seeds


def test_a_warm_up_removes_the_kick_of_starting_on_the_road():
    """initial_state="road" gives the body the road's velocity at t = 0. Pooled over 32
    realisations (one realisation's window also samples the random road differently, which
    moves its value either way), two seconds of warm-up lower the tyre-load ratio and leave
    almost no trace of how the run started."""
    road = _rough_road(np.arange(1, 33), 6.0)
    ratio = {}
    for start in ("road", None):
        for warm_up in (0.0, 2.0):
            result = _quiet(road=road, duration=6.0, dt=DT, initial_state=start,
                            warm_up=warm_up, signals=[])
            ratio[start, warm_up] = _pooled(result.summary["dynamic_tyre_load_ratio"])
    assert ratio["road", 2.0] < ratio["road", 0.0]
    kick = {w: abs(ratio["road", w] / ratio[None, w] - 1.0) for w in (0.0, 2.0)}
    assert kick[2.0] < kick[0.0] / 4


@pytest.mark.parametrize("warm_up, message", [
    (-1.0, r"`warm_up`=-1.0 s must be >= 0"),
    (float("nan"), r"`warm_up`=nan contains nan: values must be finite"),
    (float("inf"), r"`warm_up`=inf contains inf: values must be finite"),
    (True, r"`warm_up`=True is a boolean, not a number"),
    ("two", r"`warm_up`='two' is not a number"),
    (None, r"`warm_up` is None: give a number in s"),
    (np.array([0.5, 1.0]), r"`warm_up` is an array of shape \(2,\): it must be one time"),
    (0.0105, r"`dt`=0.001 s is not a whole number of steps in the warm-up `warm_up` "
             r"\(0.0105 s / 0.001 s = 10.5\).*; or keep the step and give "
             r"warm_up=0.01 s"),
    (2.0, r"`warm_up`=2.0 s is not shorter than the run \(`duration`=2 s\): the summary must "
          r"keep at least 2 samples; give a warm-up of at most 1.999 s"),
    (5.0, r"`warm_up`=5.0 s is not shorter than the run"),
], ids=["negative", "nan", "inf", "boolean", "string", "None", "array", "not-whole-steps",
        "the-whole-run", "longer-than-the-run"])
def test_a_bad_warm_up_is_refused_naming_it(warm_up, message):
    with pytest.raises(ParameterError, match=message) as error:
        sa.simulate(CAR, TWO_STATE, SEED_LAW, sa.roads.Chirp(), duration=2.0, dt=DT,
                    warm_up=warm_up)
    assert str(error.value).startswith("simulate: ") and "`warm_up`" in str(error.value)
    with pytest.raises(ParameterError, match=message):  # every caller of plan: the same check
        batch.plan(CAR, TWO_STATE, SEED_LAW, sa.roads.Chirp(), duration=2.0, dt=DT, signals=[],
                   integrator="auto", initial_state=None, comfort_weighting="Wk",
                   warm_up=warm_up)


def test_the_last_step_before_the_end_is_the_longest_warm_up():
    result = _quiet(road=sa.roads.Chirp(), duration=0.1, dt=DT, warm_up=0.099, signals=[])
    for key, values in result.summary.items():
        assert np.all(np.isfinite(values)), key  # two samples in the summary


@pytest.mark.parametrize("warm_up, message", [
    (-0.5, r"RunSettings: `warm_up`=-0.5 s must be >= 0"),
    ([1.0, 2.0], r"RunSettings: `warm_up` must be one time \[s\], not an array"),
])
def test_run_settings_refuse_a_bad_warm_up(warm_up, message):
    with pytest.raises(ParameterError, match=message):
        RunSettings(warm_up=warm_up)


SCENARIO = """\
[car]
parameter_set = "goszczak2020"
[damper]
type = "TwoState"
c_min = 22.0
c_max = 2200.0
[[laws]]
type = "SignSwitching"
[[roads]]
type = "ISO8608"
road_class = "D"
speed = 30.0
length = 120.0
seed = [1, 2]
duration = 3.0
[run]
initial_state = "road"
warm_up = {warm_up}
metrics = ["tyre_load_ratio", "a_w"]
"""


def test_a_scenarios_warm_up_reaches_its_runs(tmp_path):
    path = tmp_path / "warm.toml"
    path.write_text(SCENARIO.format(warm_up=1.0))
    scenario = load_scenario(path)
    assert scenario.run.warm_up == 1.0
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", SemiactiveWarning)
        outcome = run_scenario(scenario).roads[0]
    road = scenario.roads[0]
    for label, damper, law in (("passive", scenario.passive, sa.control.Passive()),
                               ("SignSwitching", TWO_STATE, SEED_LAW)):
        got = outcome.results[label]
        assert got.provenance["warm_up"] == 1.0, label
        direct = sa.simulate(CAR, damper, law, road.road, duration=3.0, dt=1e-3,
                             initial_state="road", signals=["body_acceleration"],
                             warm_up=1.0)
        ratio = direct.summary["dynamic_tyre_load_ratio"]
        assert np.array_equal(got.summary["dynamic_tyre_load_ratio"], ratio), label
    assert outcome.passive["tyre_load_ratio"] == pytest.approx(
        _pooled(outcome.results["passive"].summary["dynamic_tyre_load_ratio"]), rel=1e-12)


def test_a_scenarios_warm_up_longer_than_a_road_is_refused_as_the_file_is_read(tmp_path):
    path = tmp_path / "long.toml"
    path.write_text(SCENARIO.format(warm_up=3.0))
    with pytest.raises(ParameterError, match=r"long.toml:18: `run.warm_up`=3 s cannot be the "
                                             r"warm-up of roads\[1\] \(ISO8608\): `warm_up`"
                                             r"=3.0 s is not shorter than the run"):
        load_scenario(path)
    path.write_text(SCENARIO.format(warm_up=0.0005))
    with pytest.raises(ParameterError, match=r"`run.warm_up`=0.0005 s .*not a whole number of "
                                             r"steps in the warm-up `warm_up`.*keep the step "
                                             r"and give warm_up=0.001 s"):
        load_scenario(path)
