"""Scenario files (`semiactive run FILE.toml`): the seed scenario is the `paper` command, a
comparison scenario runs what it says and reports what the runs give, every example runs, and
every mistake in a file is named by file, line and key before anything runs."""

import contextlib
import io
import json
import pathlib
import re

import numpy as np
import pytest
import xarray as xr

import semiactive as sa
from semiactive import cli
from semiactive.scenario import SeedScenario, load_scenario
from semiactive.scenario_file import key_lines
from semiactive.studies.scenario import ComparisonScenario

ROOT = pathlib.Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples"


def run(argv):
    """(exit code, stdout, stderr) of the command line ``argv``."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = cli.main(argv)
    return code, out.getvalue(), err.getvalue()


# --------------------------------------------------------------------------- the seed scenario


def test_the_seed_scenario_is_what_the_paper_command_runs(stubs, tmp_path):
    stubs["calls"].clear()
    assert run(["paper", "--out", str(tmp_path / "paper")])[0] == 0
    paper = (stubs["calls"][-1], stubs["comparison"], stubs["title"])
    assert run(["run", str(EXAMPLES / "seed.toml"), "--out", str(tmp_path / "run")])[0] == 0
    scenario = (stubs["calls"][-1], stubs["comparison"], stubs["title"])
    assert scenario == paper  # the same settings objects, field by field, into write_paper
    name, text = stubs["scenario"]  # quoted in its report, as it was read
    assert name == "seed.toml" and text == (EXAMPLES / "seed.toml").read_text()
    assert isinstance(load_scenario(EXAMPLES / "seed.toml"), SeedScenario)


def test_a_seed_scenario_setting_reaches_its_study(stubs, tmp_path):
    scenario = tmp_path / "s.toml"
    scenario.write_text('study = "seed"\n[ideal]\nc_min = 44.0\n[hydraulic]\n'
                        'valve_time_constant = 0.01\n[compare]\nseeds = 2\n'
                        '[compare.hysteresis]\nreference = false\n')
    assert run(["run", str(scenario), "--out", str(tmp_path / "out")])[0] == 0
    _, settings, hydraulic, _ = stubs["calls"][-1]
    assert settings.c_min == 44.0 and hydraulic.valve_time_constant == 0.01
    assert stubs["comparison"].seeds == 2 and stubs["comparison"].hysteresis.reference is False
    assert stubs["title"] == "s"  # no title: the file's name


def test_a_seed_scenario_profile_is_read_from_its_folder(stubs, tmp_path):
    distance = np.arange(0.0, 400.0, 0.05)
    (tmp_path / "road.csv").write_text("distance [m], height [mm]\n" + "".join(
        f"{d:.3f}, {2 * np.sin(d):.4f}\n" for d in distance))
    scenario = tmp_path / "s.toml"
    scenario.write_text('study = "seed"\n[ride]\nprofile = "road.csv"\nprofile_speed = 14.0\n')
    assert run(["run", str(scenario), "--out", str(tmp_path / "out")])[0] == 0
    assert pathlib.Path(stubs["calls"][-1][3].profile) == tmp_path / "road.csv"


# --------------------------------------------------------------------- a comparison scenario

SMALL = """title = "two laws on a step and two ISO seeds"
[car]
parameter_set = "goszczak2020"
sprung_mass = 400.0
[damper]
type = "TwoState"
c_min = 220.0
c_max = 4400.0
[[laws]]
type = "SignSwitching"
[[laws]]
type = "Skyhook"
gain = 4400.0
damper = { type = "Continuous", c_min = 220.0, c_max = 4400.0 }
[[roads]]
type = "Step"
height = 0.03
duration = 2.0
[[roads]]
type = "ISO8608"
label = "iso"
speed = 20.0
length = 120.0
seed = [1, 2]
duration = 5.0
[run]
dt = 0.001
initial_state = "road"
histories = ["tyre_force", "body_acceleration"]
history_format = "{format}"
"""


@pytest.fixture(scope="module")
def small(tmp_path_factory):
    base = tmp_path_factory.mktemp("scenario")
    outputs = {}
    for format in ("netcdf", "csv"):
        path = base / f"small_{format}.toml"
        path.write_text(SMALL.replace("{format}", format))
        code, stdout, stderr = run(["run", str(path), "--out", str(base / format)])
        assert code == 0, stderr
        outputs[format] = (path, base / format, stdout)
    return outputs


def _direct(scenario: ComparisonScenario, road, law, damper):
    return sa.simulate(scenario.car, damper, law, road.road, duration=road.duration, dt=1e-3,
                       initial_state="road", signals=["tyre_force", "body_acceleration"])


def test_a_comparison_scenario_builds_what_the_file_says():
    scenario = load_scenario(ROOT / "examples" / "iso_road_laws.toml")
    assert isinstance(scenario, ComparisonScenario)
    assert scenario.car == sa.parameter_set("goszczak2020")
    assert scenario.passive == sa.dampers.Linear(2200.0)  # the set's nominal damper
    assert [law.label for law in scenario.laws] == [
        "seed law", "skyhook on-off", "groundhook on-off", "skyhook clipped"]
    assert scenario.laws[0].damper == sa.dampers.TwoState(c_min=550.0, c_max=4400.0)
    assert scenario.laws[3].law == sa.control.Skyhook(gain=4400.0)
    assert scenario.laws[3].damper == sa.dampers.Continuous(c_min=550.0, c_max=4400.0)
    iso = scenario.roads[0].road
    assert (iso.road_class, iso.speed, iso.length) == ("C", 25.0, 2600.0)
    np.testing.assert_array_equal(iso.seed, [1, 2, 3, 4])  # a batch of four realisations
    assert scenario.roads[1].duration == 3.0


def test_the_scenario_metrics_are_those_of_the_runs(small):
    path, out, stdout = small["netcdf"]
    scenario = load_scenario(path)
    assert scenario.car.sprung_mass == 400.0  # the set's car, one value overridden
    assert scenario.car.spring_stiffness == sa.parameter_set("goszczak2020").spring_stiffness
    metrics = json.loads((out / "metrics.json").read_text())
    assert [road["label"] for road in metrics["roads"]] == ["Step", "iso"]
    for road, written in zip(scenario.roads, metrics["roads"]):
        runs = [("passive", sa.control.Passive(), scenario.passive)] + [
            (r.label, r.law, r.damper) for r in scenario.laws]
        values = {}
        for label, law, damper in runs:
            result = _direct(scenario, road, law, damper)
            a_w = np.asarray(result.summary["weighted_body_acceleration_rms"])
            values[label] = {"a_w": float(np.sqrt(np.mean(a_w**2))),  # pooled over the seeds
                             "jerk_peak": float(np.max(result.summary["body_jerk_peak"]))}
        assert written["cases"] == (2 if road.label == "iso" else 1)
        assert written["passive"]["a_w"] == pytest.approx(values["passive"]["a_w"], rel=1e-12)
        for law in written["laws"]:
            for name in ("a_w", "jerk_peak"):
                mine, passive = values[law["label"]][name], values["passive"][name]
                assert law["metrics"][name] == pytest.approx(mine, rel=1e-12)
                change = 100 * (mine / passive - 1)
                assert law["change_percent"][name] == pytest.approx(change, rel=1e-9)
                assert law["verdict"][name] == ("better" if change < -0.05 else "worse"
                                                if change > 0.05 else "equal")
            assert set(law["better"]) == {m for m, v in law["verdict"].items() if v == "better"}
        lowest = min(written["laws"], key=lambda law: law["metrics"]["a_w"])["label"]
        assert written["best"]["a_w"] == lowest
        # the command says what the metrics say
        for law in written["laws"]:
            assert (f"{road.label}, {law['label']}: better than passive in "
                    f"{', '.join(law['better']) or 'no metric'}") in stdout


def test_the_histories_are_the_runs_signals(small):
    path, out, _ = small["netcdf"]
    scenario = load_scenario(path)
    road, law = scenario.roads[1], scenario.laws[1]
    direct = _direct(scenario, road, law.law, law.damper)
    written = xr.open_dataset(out / "histories" / "iso__skyhook.nc", engine="scipy")
    assert set(written.data_vars) >= {"tyre_force", "body_acceleration"}
    assert "suspension_deflection" not in written  # only what was asked for
    np.testing.assert_array_equal(written["tyre_force"].values, direct["tyre_force"])
    np.testing.assert_array_equal(written["time"].values, direct.time)
    assert written.attrs["road"] == "iso" and written.attrs["run"] == "Skyhook"
    _, csv_out, _ = small["csv"]
    frame = np.genfromtxt(csv_out / "histories" / "step__signswitching.csv", delimiter=",",
                          names=True)
    first = scenario.roads[0]
    direct = _direct(scenario, first, scenario.laws[0].law, scenario.laws[0].damper)
    assert set(frame.dtype.names) == {"case", "time", "tyre_force", "body_acceleration"}
    np.testing.assert_allclose(frame["body_acceleration"], direct["body_acceleration"][0],
                               rtol=1e-12, atol=1e-12)


def test_the_scenario_report_stands_alone(small):
    path, out, _ = small["netcdf"]
    page = (out / "report.html").read_text()
    assert "<title>two laws on a step and two ISO seeds</title>" in page
    assert page.count('<img src="data:image/png;base64,') == page.count("<img ") == 4
    assert not re.search(r"""(src|href)=["'](?!data:|#)""", page)
    assert "Provenance and references" in page and "doi:10.21595/jve.2020.20578" in page
    assert "history_format = &quot;netcdf&quot;" in page  # the scenario file, quoted
    metrics = json.loads((out / "metrics.json").read_text())
    for law in metrics["roads"][0]["laws"]:
        change = law["change_percent"]["a_w"]
        assert f"{change:+.1f} %" in page


@pytest.mark.parametrize("name", sorted(p.name for p in EXAMPLES.glob("*.toml")
                                        if p.name != "seed.toml"
                                        and not p.name.startswith(("sweep_", "optimize_"))))
def test_every_example_runs(name, tmp_path):
    """(seed.toml is run whole by tests/test_cli.py against the reference metrics; the sweep
    and optimisation files by tests/test_sweep.py and tests/test_optimize.py)"""
    code, stdout, stderr = run(["run", str(EXAMPLES / name), "--out", str(tmp_path / "out"),
                                "--quiet"])
    assert code == 0, stderr
    metrics = json.loads((tmp_path / "out" / "metrics.json").read_text())
    scenario = load_scenario(EXAMPLES / name)
    assert len(metrics["roads"]) == len(scenario.roads)
    assert all(len(road["laws"]) == len(scenario.laws) for road in metrics["roads"])
    for history in metrics["files"]["histories"]:
        assert (tmp_path / "out" / history).stat().st_size > 0
    assert len(metrics["files"]["histories"]) == (len(scenario.roads) * (len(scenario.laws) + 1)
                                                  if scenario.run.histories else 0)


# ---------------------------------------------------------------------------------- bad files


def test_key_lines_follow_tables_and_arrays_of_tables():
    text = ('title = "x"\n[car]\nparameter_set = "a"\n[[laws]]\ntype = "A"\n[[laws]]\n'
            'type = "B"\n[laws.damper]\ntype = "C"\n[run]\ndt = 0.1\n')
    lines = key_lines(text)
    assert lines[("title",)] == 1 and lines[("car", "parameter_set")] == 3
    assert lines[("laws", 0, "type")] == 5 and lines[("laws", 1, "type")] == 7
    assert lines[("laws", 1, "damper", "type")] == 9 and lines[("run", "dt")] == 11


GOOD = SMALL.replace("{format}", "netcdf")


@pytest.mark.parametrize("edit, message", [
    (('initial_state = "road"', 'inital_state = "road"'),
     r":\d+: `run.inital_state` is not a key here: did you mean 'initial_state'\?"),
    (('type = "Skyhook"', 'type = "Skyhok"'),
     r":12: `laws\[2\].type`='Skyhok' is not one of .*; did you mean 'Skyhook'\?"),
    (("gain = 4400.0", "gain = -4400.0"), r":13: `laws\[2\].gain` is refused by Skyhook"),
    (("c_min = 220.0\nc_max", "c_min = 'soft'\nc_max"),
     r":7: `damper.c_min` is refused by TwoState"),
    (('parameter_set = "goszczak2020"', 'parameter_set = "goszczak"'),
     r":3: `car.parameter_set`='goszczak' is not one of .*; did you mean 'goszczak2020'\?"),
    (("sprung_mass = 400.0", "sprung_mas = 400.0"),
     r":4: `car.sprung_mas` is not a key here: did you mean 'sprung_mass'\?"),
    (('label = "iso"', 'label = "passive"'), r":21: `roads\[2\].label`='passive' is already"),
    (("duration = 5.0", "duration = 5.0005"), r"`roads\[2\]` \(iso\) with \[run\] dt = 0.001 s"),
    (("dt = 0.001", "dt = [0.001]"), r"`run.dt` is refused by RunSettings"),
    (('histories = ["tyre_force", "body_acceleration"]', 'histories = ["tyre_forces"]'),
     r"`run.histories` is refused by RunSettings: .*did you mean 'tyre_force'"),
    (('[damper]\ntype = "TwoState"', '[damper]\ntype = "Linear"\ncoefficient = 1.0\n'
      '[unused]\ntype = "TwoState"'), r"`unused` is not a key here"),
    (('title = "two', 'title = two'), r"is not valid TOML: .*line 1"),
    (('[damper]\ntype = "TwoState"\nc_min = 220.0\nc_max = 4400.0\n', ''),
     r"`damper` is missing: give the law a damper"),
])
def test_a_bad_scenario_is_refused_naming_file_line_and_key(tmp_path, edit, message):
    old, new = edit
    assert old in GOOD
    path = tmp_path / "bad.toml"
    path.write_text(GOOD.replace(old, new, 1))
    out = tmp_path / "out"
    code, _, stderr = run(["run", str(path), "--out", str(out)])
    assert code == 2, stderr
    assert re.search(message, stderr), stderr
    assert str(path) in stderr
    assert not out.exists()  # nothing ran, nothing was written


def test_a_law_its_damper_cannot_serve_is_refused_before_the_run(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text(GOOD.replace('[damper]\ntype = "TwoState"\nc_min = 220.0\nc_max = 4400.0',
                                 '[damper]\ntype = "Linear"\ncoefficient = 2200.0'))
    code, _, stderr = run(["run", str(path), "--out", str(tmp_path / "out")])
    assert code == 2
    assert re.search(r"bad.toml:8: `laws\[1\]` \(SignSwitching\) cannot run on roads\[1\] "
                     r"\(Step\) .*: the SignSwitching law cannot drive a Linear damper", stderr), \
        stderr


def test_a_custom_car_needs_its_passive_coefficient(tmp_path):
    custom = GOOD.replace('parameter_set = "goszczak2020"\nsprung_mass = 400.0',
                          "sprung_mass = 400.0\nunsprung_mass = 40.0\nspring_stiffness = 3e4\n"
                          "tyre_stiffness = 2e5")
    path = tmp_path / "custom.toml"
    for passive, message in (("", r"`passive` is missing: a custom car has no nominal damper"),
                             ('[passive]\ntype = "Linear"\n', r"`passive` has no `coefficient`")):
        path.write_text(custom + passive)
        code, _, stderr = run(["run", str(path), "--out", str(tmp_path / "out")])
        assert code == 2 and re.search(message, stderr), stderr
    path.write_text(custom + '[passive]\ncoefficient = 1800.0\n')
    scenario = load_scenario(path)
    assert scenario.passive == sa.dampers.Linear(1800.0) and scenario.car_name == "custom"
    assert scenario.car == sa.QuarterCar(400.0, 40.0, 3e4, 2e5)


def test_a_measured_road_is_read_from_a_file_beside_the_scenario(tmp_path):
    distance = np.arange(0.0, 200.0, 0.05)
    (tmp_path / "road.csv").write_text("Distance (m); Elevation (mm)\n" + "".join(
        f"{d:.2f}; {3 * np.sin(d):.4f}\n" for d in distance))
    measured = ('[[roads]]\ntype = "Measured"\nlabel = "scan"\nfile = "road.csv"\n'
                "speed = 10.0\n")
    text = GOOD.replace("[run]", measured + "[run]")
    path = tmp_path / "m.toml"
    path.write_text(text)
    road = load_scenario(path).roads[2]
    expected = sa.roads.Measured.from_csv(tmp_path / "road.csv", 10.0)
    np.testing.assert_array_equal(road.road.height, expected.height)
    assert road.label == "scan" and road.road.speed == 10.0
    for edit, message in ((("speed = 10.0\n", ""), "`roads[3]` has no `speed`"),
                          (('"road.csv"', '"none.csv"'),
                           "`roads[3].file`='none.csv' is not a file"),
                          (("speed = 10.0\n", "speed = -10.0\n"),
                           "`roads[3].speed` is refused by the profile reader"),
                          (("speed = 10.0\n", "speed = 10.0\nlateral_offset = 0.5\n"),
                           "`roads[3].lateral_offset` is not a key here")):
        path.write_text(text.replace(*edit))
        code, _, stderr = run(["run", str(path), "--out", str(tmp_path / "out")])
        assert code == 2 and message in stderr, stderr


def test_a_missing_or_unreadable_scenario_is_named(tmp_path):
    code, _, stderr = run(["run", str(tmp_path / "none.toml"), "--out", str(tmp_path / "o")])
    assert code == 2 and "`FILE`" in stderr and "does not exist" in stderr
    path = tmp_path / "s.toml"
    path.write_text('study = "sead"\n')
    code, _, stderr = run(["run", str(path), "--out", str(tmp_path / "o")])
    assert code == 2 and re.search(r"s.toml:1: `study`='sead' is not one of comparison, seed; "
                                   r"did you mean 'seed'\?", stderr)
    path.write_text('study = "seed"\n[ideal]\ndt = 0.0007\n')
    code, _, stderr = run(["run", str(path), "--out", str(tmp_path / "o")])
    assert code == 2 and "s.toml:3: `ideal.dt`=0.0007 s is not a whole number of steps" in stderr



@pytest.mark.parametrize("edit, message", [
    (("gain = 4400.0", "gain = 4400.0\nperiod = 0.0015"),
     r":11: `laws\[2\]` \(Skyhook\) cannot run on roads\[1\] \(Step\) .*`period`=0.0015 s"),
    (("gain = 4400.0", "gain = [1000.0, 4400.0]"),
     r":11: `laws\[2\]` \(Skyhook\) makes 2 cases on roads\[1\], which has 1: give arrays only"),
    (('type = "SignSwitching"', 'type = "SignSwitching"\nlabel = "Passive"'),
     r"`laws\[1\].label`='Passive' names its files as 'passive' does"),
    (('damper = { type = "Continuous", c_min = 220.0, c_max = 4400.0 }',
      'damper = "Continuous"'), r":14: `laws\[2\].damper`='Continuous' must be a table"),
])
def test_what_the_engine_would_refuse_is_refused_as_the_file_is_read(tmp_path, edit, message):
    path = tmp_path / "bad.toml"
    path.write_text(GOOD.replace(*edit, 1))
    code, _, stderr = run(["run", str(path), "--out", str(tmp_path / "out")])
    assert code == 2 and re.search(message, stderr), stderr
    assert not (tmp_path / "out").exists()


def test_a_damper_firm_level_defaults_to_the_cars_nominal_damper(tmp_path):
    path = tmp_path / "megane.toml"
    path.write_text(GOOD.replace('parameter_set = "goszczak2020"\nsprung_mass = 400.0',
                                 'parameter_set = "megane"').replace("c_max = 4400.0\n", ""))
    scenario = load_scenario(path)
    assert scenario.passive == sa.dampers.Linear(1500.0)
    assert scenario.laws[0].damper == sa.dampers.TwoState(c_min=220.0, c_max=1500.0)


def test_a_law_worse_where_passive_is_zero_is_worse():
    from semiactive.studies.change import versus_passive

    changes = versus_passive({"lift_off_share": 0.0, "a_w": 1.0},
                             {"lift_off_share": 0.12, "a_w": 1.0}, {"lift_off_share": "-",
                                                                    "a_w": "m/s^2"})
    assert [c.verdict for c in changes] == ["worse", "equal"]
    assert np.isnan(changes[0].change)
