"""The law comparison (`semiactive compare`, Part 4 of the paper): the law list, the table
relative to passive, the findings, the frequency-resolved gains, the seed law's two periodic
solutions near 7.45-7.5 Hz and the command line. Reduced settings throughout."""

import json
import shutil
import subprocess
import sys
import time

import numpy as np
import pytest

import semiactive as sa
from semiactive import _workers
from semiactive.exceptions import ParameterError
from semiactive.studies import compare
from semiactive.studies import compare_hysteresis as hy
from semiactive.studies import frequency as fr
from page_checks import page_state

KMH = 1 / 3.6


def small_settings(**changes):
    options = dict(cars=("goszczak2020",), speeds=(60 * KMH,), seeds=1, duration=8.0,
                   transient_duration=1.5, frequency_count=5, settle_time=3.0, window=2.0)
    options.update(changes)
    return compare.CompareSettings(**options)


@pytest.fixture(scope="module")
def table():
    return compare.run_comparison(small_settings())


@pytest.fixture(scope="module")
def setup():
    return compare.car_setup("goszczak2020", compare.CompareSettings())


# --- laws, cars, settings -------------------------------------------------------------------------


def test_every_law_class_runs_on_the_damper_it_needs(setup):
    entries = compare.law_entries(setup)
    assert {type(e.law) for e in entries} == set(sa.control.LAWS)
    assert len({e.key for e in entries}) == len(entries)
    for e in entries:
        if e.kind == "passive":
            assert isinstance(e.damper, sa.dampers.Linear) and e.damper.coefficient == 2200.0
        elif e.kind == "active":
            assert isinstance(e.damper, sa.dampers.Active)
        elif e.law.on_off:
            assert type(e.damper) is sa.dampers.TwoState
        else:
            assert type(e.damper) is sa.dampers.Continuous
        if e.kind in ("on-off", "continuous") and e.key != "sign_switching_seed_range":
            assert (e.damper.c_min, e.damper.c_max) == (setup.c_min, setup.c_max)
        assert e.citation == type(e.law).citation
    seed_range = next(e for e in entries if e.key == "sign_switching_seed_range")
    assert (seed_range.damper.c_min, seed_range.damper.c_max) == (22.0, 2200.0)
    assert not any(e.key == "sign_switching_seed_range"
                   for e in compare.law_entries(setup, seed_range_row=False))


def test_the_damper_range_is_set_per_car_from_its_cited_passive_value():
    settings = compare.CompareSettings(soft_ratio=0.2, firm_ratio=3.0, active_force_ratio=0.5)
    megane = compare.car_setup("megane", settings)
    assert megane.passive == 1500.0
    assert (megane.c_min, megane.c_max) == pytest.approx((300.0, 4500.0))
    assert megane.max_force == pytest.approx(0.5 * 315.0 * 9.80665)
    critical = 2 * np.sqrt(29500.0 * 315.0)
    assert megane.damping_ratios == pytest.approx((300 / critical, 1500 / critical,
                                                   4500 / critical))


@pytest.mark.parametrize("changes, name", [
    ({"soft_ratio": 1.2}, "soft_ratio"), ({"firm_ratio": 0.9}, "firm_ratio"),
    ({"cars": ("goszczak2020", "nocar")}, "cars"), ({"dt": 0.01}, "dt"),
    ({"seeds": 0}, "seeds"), ({"speeds": (10.0, -1.0)}, "speeds"),
    ({"transient_duration": 0.2}, "transient_duration"), ({"seed_range_row": 1}, "seed_range_row")])
def test_bad_settings_are_refused_naming_the_field(changes, name):
    with pytest.raises(ParameterError, match=f"`{name}`"):
        compare.CompareSettings(**changes)


@pytest.mark.parametrize("changes, name", [
    ({"frequency_high": 6.0}, "frequency_high"), ({"c_min": 3000.0}, "c_min"),
    ({"measure_periods": 500}, "measure_periods"), ({"reference": "yes"}, "reference"),
    ({"probe_frequencies": (7.5, -1.0)}, "probe_frequencies")])
def test_bad_hysteresis_settings_are_refused_naming_the_field(changes, name):
    with pytest.raises(ParameterError, match=f"`{name}`"):
        hy.HysteresisSettings(**changes)


# --- the table ------------------------------------------------------------------------------------


def test_the_table_has_every_law_on_every_road(table):
    roads = [r.key for r in table.roads]
    assert roads == ["chirp", "step", "bump", "iso_60"]
    laws = [e.key for e in table.laws["goszczak2020"]]
    assert {(r.road, r.law) for r in table.rows} == {(a, b) for a in roads for b in laws}
    assert len(table.rows) == len(roads) * len(laws)
    for row in table.rows:
        assert set(compare.TABLE_METRICS) <= set(row.values)
        assert all(np.isfinite(row.values[m]) and row.values[m] > 0
                   for m in compare.TABLE_METRICS)


def test_changes_are_relative_to_the_passive_row_of_the_same_run(table):
    for row in table.rows:
        passive = table.row(row.car, row.road, "passive")
        for metric in compare.TABLE_METRICS:
            assert row.change[metric] == pytest.approx(
                100 * (row.values[metric] / passive.values[metric] - 1), rel=1e-12, abs=1e-12)
    assert all(v == 0 for v in table.row("goszczak2020", "iso_60", "passive").change.values()
               if np.isfinite(v))


def test_the_passive_row_is_the_passive_car_on_that_road(table):
    """An independent run of the passive damper on the same ISO road gives the row's a_w."""
    settings = table.settings
    road = sa.roads.ISO8608("C", speed=60 * KMH, seed=1,
                            length=60 * KMH * settings.duration + 10.0)
    passive = sa.simulate(sa.parameter_set("goszczak2020"), sa.dampers.Linear(2200.0),
                          sa.control.Passive(), road, duration=settings.duration,
                          dt=settings.dt, signals=[], initial_state="road")
    row = table.row("goszczak2020", "iso_60", "passive")
    assert row.values["a_w"] == pytest.approx(
        passive.summary["weighted_body_acceleration_rms"][0], rel=1e-12)
    assert row.values["travel_peak"] == pytest.approx(
        passive.summary["suspension_deflection_peak"][0], rel=1e-12)


def test_findings_name_the_best_law_and_every_law_that_loses(table):
    semi = table.semi_active("goszczak2020")
    assert "passive" not in semi and "active_lqr" not in semi
    for f in table.findings():
        means = {k: np.mean(table.changes(f.car, f.group, k, f.metric)) for k in semi}
        assert means[f.law] == min(means.values())
        losers = {k for k in semi if np.any(table.changes(f.car, f.group, k, f.metric) > 0)}
        assert set(f.worse_than_passive) == losers
        assert f.beats_passive == bool(np.all(table.changes(f.car, f.group, f.law,
                                                            f.metric) < 0))
    # the table is honest: laws that lose to passive are shown as such
    assert any(f.worse_than_passive for f in table.findings() if f.metric == "a_w")


def test_on_off_jerk_is_set_by_the_step_and_continuous_jerk_is_not(table):
    ratio = table.jerk_grid_ratio["goszczak2020"]
    grid_set = table.grid_set_jerk("goszczak2020")
    for key in ("sign_switching", "skyhook", "groundhook"):
        assert ratio[key] == pytest.approx(2.0, rel=0.15) and key in grid_set
    for key in ("passive", "clipped_lqr", "skyhook_clipped"):
        assert ratio[key] < compare.JERK_GRID_LIMIT and key not in grid_set


# --- frequency-resolved gains ---------------------------------------------------------------------


def test_gain_ratios_are_against_passive_and_band_means_are_geometric(setup):
    settings = small_settings(frequency_count=6)
    entries = [e for e in compare.law_entries(setup) if e.key in ("passive", "skyhook_clipped")]
    gains = compare.run_gains(setup, settings, entries)
    np.testing.assert_allclose(gains.ratio("passive", "tyre_force"), 1.0)
    direct = fr.frequency_response(setup.car, entries[1].damper, entries[1].law,
                                   gains.frequency, (settings.sine_amplitude,),
                                   settle_time=settings.settle_time, window=settings.window,
                                   dt=settings.frequency_dt)
    passive = fr.analytic_gains(setup.car, 2200.0, gains.frequency)["body_acceleration"]
    np.testing.assert_allclose(gains.ratio("skyhook_clipped", "body_acceleration"),
                               direct.gains["body_acceleration"][0] / passive, rtol=1e-3)
    ratio = gains.ratio("skyhook_clipped", "body_acceleration")
    low, high = compare.FREQUENCY_BANDS[0]
    inside = (gains.frequency >= low) & (gains.frequency <= high)
    assert gains.band_ratios()["skyhook_clipped"]["body_acceleration"][0] == pytest.approx(
        np.exp(np.mean(np.log(ratio[inside]))))
    assert gains.offsets()["passive"] == {"ranges": [], "largest": pytest.approx(0, abs=1e-3)}


def test_frequency_response_reports_no_offset_for_a_linear_car(car):
    response = fr.frequency_response(car, sa.dampers.Linear(2200.0), sa.control.Passive(),
                                     [1.0, 7.5], (0.01,), settle_time=5.0, window=2.0)
    assert np.all(np.abs(response.mean_deflection) < 1e-3)


# --- the seed's law near 7.45-7.5 Hz --------------------------------------------------------------


def test_loops_and_jumps_are_found_on_a_constructed_case():
    f = np.round(np.arange(7.0, 8.01, 0.1), 6)
    up = np.where(f < 7.75, 230.0 + f, 190.0 + f)      # jumps down between 7.7 and 7.8
    down = np.where(f < 7.35, 230.0 + f, 190.0 + f)    # jumps up between 7.3 and 7.4
    loops = hy.hysteresis_loops(f, {"a": up}, {"a": down}, 0.02)
    assert loops == [(pytest.approx(7.4), pytest.approx(7.7))]
    assert [(a, b) for a, b, _ in hy.jumps(f, up, 0.05)] == [(pytest.approx(7.7),
                                                               pytest.approx(7.8))]
    assert hy.hysteresis_loops(f, {"a": up}, {"a": up * (1 + 1e-3)}, 0.02) == []
    assert hy.jumps(f, 230.0 + f, 0.05) == []


def test_the_end_search_from_the_last_candidate_finds_where_a_monotone_test_stops_holding():
    for end in (38, 37, 30, 13, 0):
        calls = []

        def holds(i):
            calls.append(i)
            return i <= end
        assert hy.bracket_from_end(40, holds) == (end, end + 1)
        # 1, 2, 4, ... steps from the top, then bisection: few runs near the top, and never
        # more than twice a bisection's
        assert len(calls) <= 2 + 2 * (39 - end).bit_length()
        assert calls[0] == 39 and len(set(calls)) == len(calls)
    assert hy.bracket_from_end(5, lambda i: True) is None
    assert hy.bracket_from_end(5, lambda i: False) is None
    assert hy.bracket_from_end(1, lambda i: False) is None


def test_branches_are_classified_by_the_mean_deflection():
    assert hy.branch_of(0.001, 0.01, 0.2) == "symmetric"
    assert hy.branch_of(-0.005, 0.01, 0.2) == "offset down"
    assert hy.branch_of(0.005, 0.01, 0.2) == "offset up"
    assert hy.steps_per_period(7.45, 5e-4) % 2 == 0


SEED = dict(damper=sa.dampers.TwoState(22.0, 2200.0), law=sa.control.SignSwitching())


def _run(car, frequency, state, periods, **options):
    return hy.periodic_run(car, SEED["damper"], SEED["law"], frequency, 0.01, state, periods,
                           10, 2.5e-4, **options)


def test_the_offset_solution_and_its_mirror_image(car):
    """At 7.5 Hz the seed's law settles from rest with the suspension compressed on average;
    the mirror state -x(t - T/2) gives the extended twin with the same gains, and continuing a
    converged solution for whole periods reproduces its end state (phase 0)."""
    offset = _run(car, 7.5, None, 300)
    assert offset.branch == "offset down" and offset.periodicity < 1e-6
    assert offset.mean_deflection == pytest.approx(-0.0107, abs=5e-4)
    mirror = _run(car, 7.5, offset.mirror_state(), 40)
    assert mirror.branch == "offset up"
    assert mirror.mean_deflection == pytest.approx(-offset.mean_deflection, rel=1e-6)
    for name in fr.OUTPUTS:
        assert mirror.gains[name] == pytest.approx(offset.gains[name], rel=1e-6)
    again = _run(car, 7.5, offset.end_state, 20)
    np.testing.assert_allclose(again.end_state, offset.end_state, atol=1e-9)


def test_sweeps_up_and_down_end_on_different_solutions_between_7_4_and_7_5_hz(car):
    common = dict(first_periods=300, periods=120, measure_periods=10, dt=2.5e-4)
    grid = np.array([7.3, 7.4, 7.5])
    up = hy.continue_sweep(car, SEED["damper"], SEED["law"], grid, 0.01, None, **common)
    start = _run(car, 7.6, None, 300)
    down = hy.continue_sweep(car, SEED["damper"], SEED["law"], grid[::-1], 0.01,
                             start.end_state, direction="down", **common)
    assert up.branches == ["symmetric"] * 3
    assert down.branches[1:] == ["offset down"] * 2
    loops = hy.hysteresis_loops(grid, up.all_gains(), down.all_gains(), 0.02)
    assert loops and loops[0][0] <= 7.4 and loops[0][1] >= 7.5
    # the offset solution is the more comfortable one at 7.5 Hz, with more travel
    assert down.at(7.5).gains["body_acceleration"] < 0.9 * up.at(7.5).gains["body_acceleration"]
    assert down.at(7.5).gains["suspension_deflection"] > up.at(7.5).gains["suspension_deflection"]


def test_both_solutions_hold_with_continuous_time_switching_at_7_5_hz(car):
    """The event-located reference solver keeps the offset solution and damps an offset added
    to the symmetric one: two stable periodic solutions, not an artefact of sampling."""
    symmetric = hy.continue_sweep(car, SEED["damper"], SEED["law"], [7.3, 7.4, 7.5], 0.01,
                                  None, first_periods=300, periods=120, measure_periods=10,
                                  dt=2.5e-4).at(7.5)
    state = symmetric.end_state + np.array([2e-4, 0.0, 0.0, 0.0])
    ref_symmetric = _run(car, 7.5, state, 40, method="reference")
    assert ref_symmetric.offset_growth() < 0.5
    offset = _run(car, 7.5, None, 300)
    ref_offset = _run(car, 7.5, offset.end_state, 25, method="reference")
    assert ref_offset.branch == "offset down"
    assert ref_offset.mean_deflection == pytest.approx(offset.mean_deflection, rel=0.02)


def test_a_probe_runs_its_starts_as_one_batch_each_with_the_bits_of_its_own_run(car):
    settings = hy.HysteresisSettings(dt=5e-4, measure_periods=5, probe_periods=40,
                                     random_starts=1, reference=False)
    up, down = _run(car, 7.5, None, 60), _run(car, 7.4, None, 60)
    probe = hy.probe_starts(car, SEED["damper"], SEED["law"], 7.5, up, down, settings)
    assert len(probe.starts) == 8
    for start in probe.starts:
        alone = hy.periodic_run(car, SEED["damper"], SEED["law"], 7.5, settings.amplitude,
                                start.initial_state, settings.probe_periods,
                                settings.measure_periods, settings.dt, settings.offset_tolerance)
        assert alone.gains == start.solution.gains and alone.branch == start.solution.branch
        assert alone.mean_deflection == start.solution.mean_deflection
        for field in ("end_state", "half_period_state", "deflection", "period_means"):
            np.testing.assert_array_equal(getattr(alone, field), getattr(start.solution, field))


def test_hysteresis_study_verdicts_follow_its_runs():
    settings = hy.HysteresisSettings(
        frequency_low=7.3, frequency_high=7.7, frequency_step=0.1, dt=5e-4, first_periods=300,
        settle_periods=100, measure_periods=10, probe_frequencies=(7.5,), random_starts=1,
        probe_periods=100, reference=False)
    study = hy.run_hysteresis(settings)
    assert study.loops == hy.hysteresis_loops(study.up.frequency, study.up.all_gains(),
                                              study.down.all_gains(), 0.02)
    probe = study.probes[0]
    assert sum(probe.branch_counts().values()) == len(probe.starts) == 8
    assert study.coexisting == (len(probe.confirmed()) > 1)
    assert study.coexisting
    assert study.symmetric_end is None and study.continuous_time_range() is None
    effect = study.offset_effect()  # the offset solution: softer on the body, more travel
    assert effect["body_acceleration"] == "lower" and effect["suspension_deflection"] == "higher"
    ratios = study.branch_ratios(probe)
    for branch, values in ratios.items():
        assert values["body_acceleration"] == pytest.approx(
            probe.gains_by_branch("body_acceleration")[branch]
            / study.passive_at(7.5, "body_acceleration"))


def test_the_reference_jobs_run_in_processes_from_a_script_without_a_main_guard(tmp_path):
    """A study called at a script's top level (no ``if __name__ == "__main__"``) must not
    start itself again in the worker processes."""
    script = tmp_path / "study.py"
    script.write_text("import math, os\n"
                      "from semiactive import _workers\n"
                      "from semiactive.studies import compare_hysteresis as hy\n"
                      "print('started', flush=True)\n"
                      "worker = _workers.pool(2).submit(os.getpid).result()\n"
                      "jobs = [(math.sqrt, (9.0,)), (math.sqrt, (16.0,)), (abs, (-2,))]\n"
                      "print(*hy.run_jobs(jobs, 2), worker != os.getpid())\n")
    done = subprocess.run([sys.executable, str(script)], capture_output=True, text=True,
                          timeout=300)
    assert done.returncode == 0, done.stderr
    # "started" once: no worker ran the script again; the jobs' results in their order
    assert done.stdout.split() == ["started", "3.0", "4.0", "2", "True"]


def test_the_reference_runs_give_the_same_results_in_one_process_or_several():
    common = dict(frequency_low=7.3, frequency_high=7.7, frequency_step=0.1, dt=5e-4,
                  first_periods=300, settle_periods=100, measure_periods=5,
                  probe_frequencies=(7.5,), random_starts=0, probe_periods=100,
                  reference_periods=12)
    alone = hy.run_hysteresis(hy.HysteresisSettings(workers=1, **common))
    pooled = hy.run_hysteresis(hy.HysteresisSettings(workers=2, **common))
    for end in ("symmetric_end", "offset_end"):
        assert getattr(alone, end).tested  # reference runs were made
        assert getattr(pooled, end) == getattr(alone, end)
    assert alone.probes[0].reference  # each branch reached was continued
    for branch, solution in alone.probes[0].reference.items():
        other = pooled.probes[0].reference[branch]
        assert other.gains == solution.gains and other.method == "reference"
        np.testing.assert_array_equal(other.end_state, solution.end_state)


def test_the_study_in_a_worker_process_gives_the_bits_of_this_one():
    """``compare.run_study`` hands the hysteresis study to a worker of the pool, where its
    reference runs run one after the other: the same results as here, bit for bit."""
    settings = hy.HysteresisSettings(
        frequency_low=7.3, frequency_high=7.7, frequency_step=0.1, dt=5e-4, first_periods=300,
        settle_periods=100, measure_periods=5, probe_frequencies=(7.5,), random_starts=0,
        probe_periods=100, reference_periods=12)
    here = hy.run_hysteresis(settings)
    job = _workers.Job(hy.run_hysteresis, (settings,))
    deadline = time.monotonic() + 120.0
    while not (job.future.running() or job.future.done()):  # an idle worker takes it
        assert time.monotonic() < deadline
        time.sleep(0.01)
    there = job.result()
    for sweep in ("up", "down"):
        for output, gains in getattr(here, sweep).all_gains().items():
            np.testing.assert_array_equal(getattr(there, sweep).all_gains()[output], gains)
    assert there.symmetric_end == here.symmetric_end and there.offset_end == here.offset_end
    for branch, solution in here.probes[0].reference.items():
        assert there.probes[0].reference[branch].gains == solution.gains


# --- the command line -----------------------------------------------------------------------------


def _cli(*args):
    return subprocess.run([sys.executable, "-m", "semiactive.cli", "compare", *args],
                          capture_output=True, text=True)


@pytest.fixture(scope="module")
def cli_report(tmp_path_factory):
    """(the folder, the completed `semiactive compare` of one car, speed and short road)."""
    out = tmp_path_factory.mktemp("compare") / "out"
    return out, _cli("--out", str(out), "--cars", "megane", "--speeds", "90", "--seeds", "1",
                     "--duration", "6", "--no-reference", "--no-timing")


def test_the_report_renders_alone_in_a_browser(cli_report, browser, tmp_path):
    """report.html copied away from its folder: every figure renders (embedded), the console
    shows no error, no table value wraps over two lines, and a screenshot is taken."""
    out, completed = cli_report
    assert completed.returncode == 0, completed.stderr
    alone = tmp_path / "report.html"
    shutil.copy(out / "report.html", alone)
    images, errors, wrapped = page_state(browser, alone.as_uri())
    assert len(images) >= 4 and all(loaded and width > 100 for loaded, width in images), images
    assert errors == [] and wrapped == []
    shot = tmp_path / "report.png"
    assert browser.save_screenshot(str(shot)) and shot.stat().st_size > 20_000


def test_cli_writes_the_report_and_the_metrics(cli_report):
    tmp_path, completed = cli_report
    assert completed.returncode == 0, completed.stderr
    assert (tmp_path / "report.html").stat().st_size > 10_000
    for name in ("compare_tradeoff_megane.png", "compare_gains_megane.png",
                 "compare_hysteresis.png", "compare_solutions.png"):
        assert (tmp_path / name).stat().st_size > 10_000, name
    metrics = json.loads((tmp_path / "metrics.json").read_text())
    assert metrics["settings"]["cars"] == ["megane"]
    laws = {e["key"] for e in metrics["laws"]["megane"]}
    assert {(r["road"], r["law"]) for r in metrics["table"]} == {
        (road, law) for road in ("chirp", "step", "bump", "iso_90") for law in laws}
    assert metrics["hysteresis"]["branch_ends"] == [None, None]
    html = (tmp_path / "report.html").read_text()
    assert "Part 4" in html and "7.45-7.5 Hz" in html and "Who wins where" in html
    assert html.count('<img src="data:image/png;base64,') == html.count("<img ") >= 4
    assert "Provenance and references" in html and f"<td>{np.__version__}</td>" in html
    assert "law comparison: seeds</td><td>1</td>" in html and "Karnopp" in html
    assert "two periodic solutions" in completed.stdout


@pytest.mark.parametrize("args, option", [
    (["--cars", "goszczak2020,nocar"], "--cars"), (["--speeds", "30,-60"], "--speeds"),
    (["--speeds", "fast"], "--speeds"), (["--soft-ratio", "1.5"], "--soft-ratio"),
    (["--seeds", "0"], "--seeds"), (["--dt", "0.02"], "--dt")])
def test_cli_refuses_bad_input_naming_the_option(tmp_path, args, option):
    completed = _cli("--out", str(tmp_path), *args)
    assert completed.returncode == 2
    assert option in completed.stderr
    assert not (tmp_path / "report.html").exists()
