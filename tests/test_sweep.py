"""Sweeps: the cases they run, their store, resuming, dask, the file and the command line."""

import dataclasses
import os
import pathlib
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
import xarray as xr

import semiactive as sa
from semiactive import cli
from semiactive.exceptions import ParameterError
from semiactive.progress import progress_line
from semiactive.studies.sweep import Store, plan_sweep, run_chunk, save
from semiactive.sweep_file import load_sweep

EXAMPLE = pathlib.Path(__file__).parent.parent / "examples" / "sweep_gamt.toml"
METRICS = ["weighted_body_acceleration_rms", "dynamic_tyre_load_ratio",
           "suspension_deflection_peak"]


@pytest.fixture(scope="module")
def scenario():
    car = sa.parameter_set("goszczak2020")
    road = sa.roads.ISO8608(road_class="C", speed=20.0, length=200.0, seed=1)
    return sa.Scenario(car, sa.dampers.Linear(2200.0), sa.control.Passive(), road,
                       duration=5.0, dt=1e-3, initial_state="road", warm_up=0.5)


GRID = {"damper.gamt": [0.15, 0.3, 0.45], "road.speed": [10.0, 20.0],
        "road.seed": [1, 2, 3, 4]}


@pytest.fixture(scope="module")
def grid(scenario):
    return sa.sweep(scenario, GRID, METRICS, chunk_size=7)


def test_factorial_sweep_equals_the_cases_run_one_batch_each(scenario, grid):
    assert grid[METRICS[0]].dims == tuple(GRID)
    assert grid[METRICS[0]].shape == (3, 2, 4)
    car = scenario.car
    for i, g in enumerate(GRID["damper.gamt"]):
        for j, speed in enumerate(GRID["road.speed"]):
            road = sa.roads.ISO8608(road_class="C", speed=speed, length=200.0,
                                    seed=np.array(GRID["road.seed"]))
            damper = sa.dampers.Linear(float(sa.damping_for_gamt(car, g)))
            one = sa.simulate(car, damper, sa.control.Passive(), road, duration=5.0, dt=1e-3,
                              initial_state="road", warm_up=0.5, signals=[], summary=METRICS)
            for key in METRICS:
                np.testing.assert_array_equal(grid[key].values[i, j], one.summary[key])


def test_chunk_size_changes_no_bit(scenario, grid):
    other = sa.sweep(scenario, GRID, METRICS, chunk_size=1000)
    for key in METRICS:
        np.testing.assert_array_equal(other[key].values, grid[key].values)


def test_dataset_carries_units_coordinates_and_provenance(grid, tmp_path):
    assert grid["weighted_body_acceleration_rms"].attrs["units"] == "m/s^2"
    assert grid["road.speed"].attrs["units"] == "m/s"
    assert grid["damper.gamt"].attrs["units"] == "-"
    assert grid.attrs["semiactive_version"] == sa.__version__
    assert grid.attrs["road_seeds"] == "[1, 2, 3, 4]"
    assert grid.attrs["cases"] == 24
    path = save(grid, tmp_path / "sweep.nc")
    with xr.open_dataset(path, engine="scipy") as back:
        for key in METRICS:
            np.testing.assert_array_equal(back[key].values, grid[key].values)
        assert back.attrs["fingerprint"] == grid.attrs["fingerprint"]


def test_a_grouped_parameter_runs_one_batch_per_value(scenario):
    data = sa.sweep(scenario, {"road.road_class": ["A", "C"], "damper.gamt": [0.2, 0.4]},
                    METRICS[:1], chunk_size=3)
    assert list(data["road.road_class"].values) == ["A", "C"]
    a_w = data[METRICS[0]].values
    assert np.all(a_w[1] > a_w[0])  # class C is 4^2 times rougher than A (PSD): more a_w
    road = sa.roads.ISO8608(road_class="A", speed=20.0, length=200.0, seed=1)
    one = sa.simulate(scenario.car, sa.dampers.Linear(float(sa.damping_for_gamt(
        scenario.car, 0.4))), sa.control.Passive(), road, duration=5.0, dt=1e-3,
        initial_state="road", warm_up=0.5, signals=[], summary=METRICS[:1])
    assert a_w[0, 1] == one.summary[METRICS[0]]


def test_listed_design_and_derived_payload(scenario):
    cases = {"car.payload": [0.0, 100.0, 100.0], "damper.coefficient": [1500.0, 1500.0, 2500.0]}
    data = sa.sweep(scenario, cases, METRICS, design="listed")
    assert data[METRICS[0]].dims == ("case",)
    car = scenario.car
    heavy = dataclasses.replace(car, sprung_mass=car.sprung_mass + 100.0)
    one = sa.simulate(heavy, sa.dampers.Linear(2500.0), sa.control.Passive(), scenario.road,
                      duration=5.0, dt=1e-3, initial_state="road", warm_up=0.5, signals=[],
                      summary=METRICS)
    for key in METRICS:
        assert data[key].values[2] == one.summary[key]


def test_store_resumes_computing_only_the_missing_chunks(scenario, grid, tmp_path):
    store = tmp_path / "store"
    seen = []
    sa.sweep(scenario, GRID, METRICS, chunk_size=7, store=store,
             progress=lambda *a: seen.append(a))
    assert [s[0] for s in seen] == [7, 14, 21, 24] and seen[-1][1] == 24
    (store / "chunk_000001.nc").unlink()
    seen.clear()
    again = sa.sweep(scenario, GRID, METRICS, chunk_size=7, store=store,
                     progress=lambda *a: seen.append(a))
    assert [(s[0], s[2]) for s in seen] == [(24, 7)]  # 17 cases read, 7 computed
    for key in METRICS:
        np.testing.assert_array_equal(again[key].values, grid[key].values)


def test_a_store_of_another_sweep_is_refused(scenario, tmp_path):
    store = tmp_path / "store"
    sa.sweep(scenario, {"damper.gamt": [0.2, 0.3]}, METRICS, store=store)
    with pytest.raises(ParameterError, match="different sweep.*nothing is mixed"):
        sa.sweep(scenario, {"damper.gamt": [0.2, 0.35]}, METRICS, store=store)
    with pytest.raises(ParameterError, match="different sweep"):
        sa.sweep(scenario, {"damper.gamt": [0.2, 0.3]}, METRICS[:1], store=store)
    other = tmp_path / "other"
    other.mkdir()
    (other / "notes.txt").write_text("mine")
    with pytest.raises(ParameterError, match="other files"):
        sa.sweep(scenario, {"damper.gamt": [0.2, 0.3]}, METRICS, store=other)


@pytest.mark.parametrize("parameters, message", [
    ({"damper.gamma": [0.2]}, "unknown parameter 'damper.gamma'; did you mean 'damper.gamt'"),
    ({"road.sped": [10.0]}, "did you mean 'road.speed'"),
    ({"damper.gamt": []}, "non-empty"),
    ({"damper.gamt": 0.3}, r"must be a list of values, e.g. \[0.3\]"),
    ({"damper.gamt": [0.2, 0.2]}, "repeats a value"),
    ({"damper.gamt": [0.2, np.nan]}, "non-finite"),
    ({"damper.gamt": [-0.2]}, "refused"),
    ({"road.road_class": ["C", "Z"]}, "refused"),
    ({}, "non-empty mapping"),
])
def test_bad_parameters_are_refused_before_any_run(scenario, parameters, message):
    with pytest.raises(ParameterError, match=message):
        sa.sweep(scenario, parameters, METRICS)


def test_other_bad_input(scenario):
    with pytest.raises(ParameterError, match="listed design needs lists of one length"):
        sa.sweep(scenario, {"damper.gamt": [0.2, 0.3], "road.speed": [10.0]}, METRICS,
                 design="listed")
    with pytest.raises(ParameterError, match="`metrics`='a_w' is not one of"):
        sa.sweep(scenario, {"damper.gamt": [0.2]}, ["a_w"])
    with pytest.raises(ParameterError, match="`chunk_size`=0"):
        sa.sweep(scenario, {"damper.gamt": [0.2]}, METRICS, chunk_size=0)
    with pytest.raises(ParameterError, match="`design`='grid'"):
        sa.sweep(scenario, {"damper.gamt": [0.2]}, METRICS, design="grid")
    with pytest.raises(ParameterError, match="not a Scenario"):
        sa.sweep("scenario", {"damper.gamt": [0.2]}, METRICS)
    with pytest.raises(ParameterError, match="`workers`=0"):
        sa.sweep(scenario, {"damper.gamt": [0.2]}, METRICS, workers=0)
    with pytest.raises(ParameterError, match="not both"):
        sa.sweep(scenario, {"damper.gamt": [0.2]}, METRICS, workers=2, scheduler="tcp://x:1")
    with pytest.raises(ParameterError, match="`damper.gamt` needs a damper"):
        sa.sweep(sa.Scenario(scenario.car, sa.dampers.Hydraulic(), sa.control.Passive(),
                             scenario.road, duration=5.0), {"damper.gamt": [0.2]}, METRICS)
    with pytest.raises(ParameterError, match="`warm_up`"):
        sa.sweep(sa.Scenario(scenario.car, scenario.damper, scenario.controller,
                             scenario.road, duration=5.0, warm_up=5.0),
                 {"damper.gamt": [0.2]}, METRICS)


def test_a_scheduler_that_does_not_answer_fails_within_seconds(scenario):
    started = time.perf_counter()
    with pytest.raises(ParameterError, match="`scheduler`='tcp://127.0.0.1:9' does not "
                                             "answer"):
        sa.sweep(scenario, {"damper.gamt": [0.2]}, METRICS, scheduler="tcp://127.0.0.1:9")
    assert time.perf_counter() - started < 30


def test_a_local_cluster_gives_the_same_bits_even_when_a_worker_dies(scenario, grid):
    distributed = pytest.importorskip("distributed")
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                       host="127.0.0.1", dashboard_address=None)
    try:
        on_two = sa.sweep(scenario, GRID, METRICS, chunk_size=7,
                          scheduler=cluster.scheduler_address)
        for key in METRICS:
            np.testing.assert_array_equal(on_two[key].values, grid[key].values)
        killed = []
        watcher = distributed.Client(cluster)

        def kill_one(done, total, computed, elapsed):
            if not killed:
                pids = watcher.run(os.getpid)
                victim = sorted(pids.values())[0]
                os.kill(victim, signal.SIGKILL)
                killed.append(victim)

        again = sa.sweep(scenario, GRID, METRICS, chunk_size=2,
                         scheduler=cluster.scheduler_address, progress=kill_one)
        watcher.close()
        assert killed
        for key in METRICS:
            np.testing.assert_array_equal(again[key].values, grid[key].values)
    finally:
        cluster.close()


def test_workers_option_starts_a_local_cluster(scenario, grid):
    pytest.importorskip("distributed")
    local = sa.sweep(scenario, GRID, METRICS, chunk_size=7, workers=2)
    for key in METRICS:
        np.testing.assert_array_equal(local[key].values, grid[key].values)


def test_run_chunk_depends_on_its_cases_only(scenario, tmp_path):
    plan = plan_sweep(scenario, GRID, METRICS, chunk_size=5)
    whole = plan_sweep(scenario, GRID, METRICS, chunk_size=24)
    part = run_chunk(plan, 2)
    full = run_chunk(whole, 0)
    for key in METRICS:
        np.testing.assert_array_equal(part[key], full[key][10:15])
    store = Store(tmp_path / "store", plan)
    store.write(2, part)
    back = store.read(2)
    for key in METRICS:
        np.testing.assert_array_equal(back[key], part[key])
    np.testing.assert_array_equal(back["case"], np.arange(10, 15))


def test_progress_line():
    assert progress_line(4000, 10000, 4000, 12.0) == (
        "[##########--------------]  40 % 4,000/10,000 cases, 12 s, about 18 s left")
    assert progress_line(10, 10, 0, 1.0).endswith("10/10 cases, 1 s")


# --- the file and the command line --------------------------------------------------------------


def _sweep_file(tmp_path, body=None, parameters=None):
    text = EXAMPLE.read_text()
    text = text.replace("duration = 30.0", "duration = 4.0").replace("length = 1000.0",
                                                                     "length = 200.0")
    if parameters is not None:
        text = text.split("[sweep.parameters]")[0] + "[sweep.parameters]\n" + parameters
    if body is not None:
        text = body
    path = tmp_path / "sweep.toml"
    path.write_text(text)
    return path


def test_the_example_runs_from_the_command_line_and_resumes(tmp_path, capsys):
    out = tmp_path / "out"
    path = _sweep_file(tmp_path, parameters="damper.gamt = { start = 0.2, stop = 0.4, num = 3 }"
                       "\nroad.road_class = [\"B\", \"C\"]\nroad.seed = { start = 1, stop = 2, "
                       "num = 2 }\n")
    assert cli.main(["sweep", str(path), "--out", str(out), "--quiet"]) == 0
    printed = capsys.readouterr().out
    assert "12 cases x 3 metrics" in printed and "lowest weighted_body_acceleration_rms" in printed
    with xr.open_dataset(out / "sweep.nc", engine="scipy") as data:
        first = data.load()
    np.testing.assert_allclose(first["damper.gamt"].values, [0.2, 0.3, 0.4], rtol=1e-15)
    assert first["road.seed"].values.tolist() == [1, 2]
    assert "damper.gamt = { start" in first.attrs["sweep_file"]
    assert (out / "sweep.csv").read_text().splitlines()[0].startswith("damper.gamt,")
    assert (out / "sweep.png").stat().st_size > 10_000
    chunks = sorted((out / "store").glob("chunk_*.nc"))
    chunks[0].unlink()
    assert cli.main(["sweep", str(path), "--out", str(out), "--quiet"]) == 0
    with xr.open_dataset(out / "sweep.nc", engine="scipy") as data:
        for key in first.data_vars:
            np.testing.assert_array_equal(data[key].values, first[key].values)


def test_a_killed_sweep_resumes_to_the_uninterrupted_result(tmp_path):
    out = tmp_path / "out"
    path = _sweep_file(tmp_path, parameters="damper.gamt = { start = 0.1, stop = 0.6, num = 6 }"
                       "\nroad.speed = [10.0, 20.0]\nroad.seed = { start = 1, stop = 8, num = 8 }"
                       "\n")
    text = path.read_text().replace("chunk_size = 200", "chunk_size = 6")
    path.write_text(text)
    command = [sys.executable, "-m", "semiactive.cli", "sweep", str(path), "--out", str(out),
               "--quiet"]
    process = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    store = out / "store"
    deadline = time.time() + 600
    while time.time() < deadline and len(list(store.glob("chunk_*.nc"))) < 3:
        if process.poll() is not None:
            pytest.fail(f"the sweep ended before it was killed: {process.stderr.read()}")
        time.sleep(0.05)
    process.send_signal(signal.SIGKILL)
    process.wait()
    written = len(list(store.glob("chunk_*.nc")))
    assert 3 <= written < 16, "killed mid-way"
    assert not (out / "sweep.nc").exists()
    finished = subprocess.run(command, capture_output=True, text=True)
    assert finished.returncode == 0, finished.stderr
    plan = load_sweep(path).plan
    whole = sa.sweep(plan.scenario, plan.parameters, plan.metrics, chunk_size=96)
    with xr.open_dataset(out / "sweep.nc", engine="scipy") as data:
        for key in whole.data_vars:
            np.testing.assert_array_equal(data[key].values, whole[key].values)


@pytest.mark.parametrize("edit, message", [
    (("damper.gamt = {", "damper.gamma = {"), r"sweep.toml:\d+: `sweep.parameters.damper.gamma`"
                                              r" is not a parameter.*did you mean 'damper.gamt'"),
    (("num = 11", "num = 0"), r"`sweep.parameters.damper.gamt.num`=0 must be a whole number"),
    (('"A", "B", "C"', '"A", "Q"'), r"`sweep.parameters.road.road_class` cannot run"),
    (("chunk_size = 200", "chunk_size = -1"), r"`sweep.chunk_size` cannot run"),
    (("warm_up = 2.0", "warm_up = 40.0"), r"warm_up"),
    (("design = \"factorial\"", "design = \"grid\""), r"`sweep.design` cannot run"),
    (("[sweep]", "[sweeps]"), r"`sweeps` is not a key here: did you mean 'sweep'"),
])
def test_sweep_file_errors_name_file_line_and_key(tmp_path, edit, message):
    text = _sweep_file(tmp_path).read_text().replace(*edit)
    path = _sweep_file(tmp_path, body=text)
    with pytest.raises(ParameterError, match=message):
        load_sweep(path)


def test_the_command_line_refuses_a_store_of_another_sweep(tmp_path, capsys):
    out = tmp_path / "out"
    path = _sweep_file(tmp_path, parameters="damper.gamt = [0.2, 0.3]\n")
    assert cli.main(["sweep", str(path), "--out", str(out), "--quiet"]) == 0
    path.write_text(path.read_text().replace("[0.2, 0.3]", "[0.2, 0.4]"))
    assert cli.main(["sweep", str(path), "--out", str(out), "--quiet"]) == 2
    assert "different sweep" in capsys.readouterr().err
    assert cli.main(["sweep", str(path), "--out", str(tmp_path / "o2"), "--workers", "0"]) == 2
    assert "`--workers`=0" in capsys.readouterr().err


def test_the_example_as_written(tmp_path):
    """examples/sweep_gamt.toml whole: comfort worsens with the road's roughness and speed
    for every damping (the road velocity's PSD grows with both), and the file's provenance."""
    assert cli.main(["sweep", str(EXAMPLE), "--out", str(tmp_path / "out"), "--quiet"]) == 0
    with xr.open_dataset(tmp_path / "out" / "sweep.nc", engine="scipy") as data:
        a_w = data["weighted_body_acceleration_rms"].mean("road.seed").load()
        assert data.attrs["cases"] == 11 * 3 * 3 * 4
        assert data.attrs["title"].startswith("Passive damping over GAMT")
    rough = a_w.sel({"road.road_class": ["A", "B", "C"]}).values
    assert np.all(np.diff(rough, axis=a_w.dims.index("road.road_class")) > 0)
    assert np.all(np.diff(a_w.values, axis=a_w.dims.index("road.speed")) > 0)


def test_values_are_checked_with_the_others_of_their_case(scenario):
    """A c_min above the base case's c_max is valid with the swept c_max of its cases; a
    combination with c_min above c_max is refused, whichever design."""
    base = dataclasses.replace(scenario, damper=sa.dampers.TwoState(c_min=22.0, c_max=400.0),
                               controller=sa.control.SignSwitching())
    data = sa.sweep(base, {"damper.c_min": [100.0, 500.0], "damper.c_max": [1000.0, 2000.0]},
                    METRICS[:1])
    assert data[METRICS[0]].shape == (2, 2)
    with pytest.raises(ParameterError, match="refused: TwoState: `c_min`=1500.0"):
        sa.sweep(base, {"damper.c_min": [100.0, 1500.0], "damper.c_max": [1000.0, 2000.0]},
                 METRICS[:1])
    listed = sa.sweep(base, {"damper.c_min": [100.0, 1500.0], "damper.c_max": [1000.0, 2000.0]},
                      METRICS[:1], design="listed")
    assert listed[METRICS[0]].shape == (2,)
