"""Optimisation: a known optimum, the front (non-dominated, feasible, reproducible bit for bit),
the front against passive, one batch per generation, the file, the command line, bad input."""

import io
import json
import pathlib
import re

import numpy as np
import pytest
import xarray as xr

import semiactive as sa
from semiactive import cli
from semiactive.exceptions import ParameterError
from semiactive.optimize_file import load_optimization
from semiactive.progress import Progress
from semiactive.report.optimize_figures import FILES
from semiactive.studies import optimize as opt
from semiactive.studies.optimize import OptimizationProblem

EXAMPLE = pathlib.Path(__file__).parent.parent / "examples" / "optimize_skyhook.toml"
CASES = {"road.speed": [15.0, 30.0], "road.seed": [1, 2]}
A_W, RATIO = opt.DEFAULT_OBJECTIVES
SKYHOOK = {"damper.c_min": (100.0, 1500.0), "damper.c_max": (1500.0, 6000.0),
           "controller.gain": (500.0, 8000.0)}
LIMIT = 0.05


def _scenario(damper, law):
    road = sa.roads.ISO8608(road_class="C", speed=20.0, length=400.0, seed=1)
    return sa.Scenario(sa.parameter_set("goszczak2020"), damper, law, road, duration=12.0,
                       dt=2e-3, initial_state="road", warm_up=1.0)


@pytest.fixture(scope="module")
def linear():
    return _scenario(sa.dampers.Linear(2200.0), sa.control.Passive())


@pytest.fixture(scope="module")
def skyhook():
    return _scenario(sa.dampers.Continuous(550.0, 4400.0), sa.control.Skyhook(gain=4400.0))


@pytest.fixture(scope="module")
def front_run(skyhook):
    return sa.optimize(skyhook, SKYHOOK, cases=CASES, travel_limit=LIMIT, population=12,
                       generations=5, seed=3, laws=("skyhook_clipped",))


def _objectives(data, keys=(A_W, RATIO)):
    return np.column_stack([data[key].values for key in keys])


# --- a known optimum ----------------------------------------------------------------------------


def test_single_objective_finds_the_minimum_of_a_gamt_sweep(linear):
    result = sa.optimize(linear, {"damper.gamt": (0.05, 1.0)}, cases=CASES, objectives=[A_W],
                         population=8, generations=8, seed=2, laws=())
    grid = np.round(np.arange(0.05, 1.0 + 1e-9, 0.01), 10)
    swept = sa.sweep(opt.passive_scenario(linear), {"damper.gamt": grid, **CASES},
                     list(result.problem.metrics))  # the optimiser's metrics: its kernel
    curve = swept[A_W].mean(dim=list(CASES)).values
    best = grid[np.argmin(curve)]
    assert result.problem.algorithm == "GA"
    found = result.front["damper.gamt"].values
    assert found.size == 1
    assert abs(found[0] - best) <= 0.01  # within the grid step
    assert result.front[A_W].values[0] <= curve.min() * (1 + 1e-3)
    assert 0.08 < best < 0.2  # the passive comfort optimum is soft (the seed's Fig. 2)


# --- the front ----------------------------------------------------------------------------------


def test_the_front_is_non_dominated_and_feasible(front_run):
    front, candidates = front_run.front, front_run.candidates
    f = _objectives(front)
    assert len(f) >= 3
    assert not opt._dominates(f[:, None, :], f[None, :, :]).any()
    feasible = candidates["feasible"].values
    everyone = _objectives(candidates)[feasible]
    assert not opt._dominates(everyone[:, None, :], f[None, :, :]).any()
    assert np.all(front[opt.TRAVEL_WORST].values <= LIMIT)
    per_case = front[f"{opt.TRAVEL_METRIC}_per_case"].values
    np.testing.assert_array_equal(front[opt.TRAVEL_WORST].values, per_case.max(axis=1))
    np.testing.assert_allclose(front[A_W].values, front[f"{A_W}_per_case"].values.mean(axis=1),
                               rtol=1e-15)
    assert set(front["candidate"].values) == set(
        candidates["candidate"].values[candidates["on_front"].values])
    assert candidates.sizes["candidate"] >= 12 * 5 - 5  # a few duplicates may be dropped
    assert front["damper.c_min"].attrs["units"] == "N s/m"
    assert front[A_W].attrs["units"] == "m/s^2"
    assert front_run.batches == 5


def test_the_same_seed_gives_the_same_front_bit_for_bit(skyhook, front_run):
    again = sa.optimize(skyhook, SKYHOOK, cases=CASES, travel_limit=LIMIT, population=12,
                        generations=5, seed=3, laws=())
    for name in front_run.front.variables:
        np.testing.assert_array_equal(front_run.front[name].values, again.front[name].values)
    for name in front_run.candidates.variables:
        np.testing.assert_array_equal(front_run.candidates[name].values,
                                      again.candidates[name].values)
    other = sa.optimize(skyhook, SKYHOOK, cases=CASES, travel_limit=LIMIT, population=12,
                        generations=1, seed=4, laws=())
    assert not np.array_equal(other.candidates["damper.c_min"].values,
                              front_run.candidates["damper.c_min"].values[:12])


def test_the_skyhook_front_dominates_the_passive_comfort_optimum(front_run):
    """Clipped skyhook isolates the body: its front reaches lower a_w at no worse tyre load
    than the passive damper at its best-comfort GAMT (and everywhere softer or much firmer)."""
    passive = front_run.passive
    dominance = front_run.passive_dominance()
    comfort_optimum = passive["gamt"].values[np.argmin(passive[A_W].values)]
    assert any(a <= comfort_optimum <= b for a, b in dominance["any"])
    # and where the passive damper itself meets the travel limit: at least its firm end
    assert dominance["any_feasible"][-1][1] == passive["gamt"].values[-1]
    # interpolated or not, the computed passive points dominated agree
    computed = front_run.passive_dominance(refine=1)
    np.testing.assert_array_equal(computed["gamt"], passive["gamt"].values)
    direct = opt._dominates(_objectives(front_run.front)[:, None, :],
                            _objectives(passive)[None, :, :])
    np.testing.assert_array_equal(computed["dominates"], direct)
    assert len(dominance["ranges"]) == front_run.front.sizes["candidate"]
    assert json.loads(json.dumps(front_run.to_dict()))["front_dominates_passive"]["gamt_ranges"]


def test_the_references_run_on_the_same_cases(front_run):
    passive, laws = front_run.passive, front_run.laws
    np.testing.assert_allclose(passive["damping"].values,
                               sa.damping_for_gamt(front_run.problem.scenario.car,
                                                   passive["gamt"].values))
    assert passive[f"{A_W}_per_case"].shape == (len(opt.DEFAULT_PASSIVE_GAMT), 4)
    assert list(laws["law"].values) == ["skyhook_clipped"]
    assert "Continuous(c_min=550.0, c_max=4400.0" in str(laws["damper"].values[0])
    for name in CASES:
        np.testing.assert_array_equal(laws[name].values, front_run.front[name].values)
    # passive is worse in a_w as it gets firmer beyond its optimum (the seed's Fig. 2)
    assert passive[A_W].values[-1] > passive[A_W].values.min()


def test_refused_candidates_do_not_run_and_are_infeasible(skyhook):
    crossing = {"damper.c_min": (100.0, 3000.0), "damper.c_max": (1500.0, 6000.0)}
    result = sa.optimize(skyhook, crossing, cases={"road.speed": [20.0]}, population=10,
                         generations=2, seed=1, laws=())
    candidates = result.candidates
    refused = ~candidates["accepted"].values
    assert refused.any()
    c_min, c_max = candidates["damper.c_min"].values, candidates["damper.c_max"].values
    np.testing.assert_array_equal(refused, c_min > c_max)
    assert np.isnan(candidates[A_W].values[refused]).all()
    assert not candidates["feasible"].values[refused].any()
    assert np.all(result.front["damper.c_min"].values <= result.front["damper.c_max"].values)


def test_a_generation_is_one_batch(linear, monkeypatch):
    calls = []
    real = opt.sweep

    def counted(scenario, parameters, metrics, **options):
        calls.append((type(scenario.damper).__name__, {k: len(v) for k, v in
                                                       parameters.items()}, options))
        return real(scenario, parameters, metrics, **options)

    monkeypatch.setattr(opt, "sweep", counted)
    result = sa.optimize(linear, {"damper.gamt": (0.1, 0.8)}, cases=CASES, population=5,
                         generations=3, seed=1, laws=())
    assert len(calls) == 3 + 1 and result.batches == 3  # three generations, then passive
    for _, sizes, options in calls:
        assert options["design"] == "listed"
        assert options["chunk_size"] == next(iter(sizes.values()))  # one chunk
    assert calls[0][1] == {"damper.gamt": 5 * 4, "road.speed": 5 * 4, "road.seed": 5 * 4}
    assert calls[-1][1]["damper.gamt"] == 4 * len(opt.DEFAULT_PASSIVE_GAMT)


def test_the_generations_are_announced(linear):
    class Terminal(io.StringIO):
        def isatty(self):
            return True

    stream = Terminal()
    problem = OptimizationProblem(linear, {"damper.gamt": (0.1, 0.8)},
                                  cases={"road.speed": [20.0]}, population=3, generations=2,
                                  laws=(), passive_gamt=(0.2, 0.4))
    opt.solve(problem, progress=Progress(opt.stages(problem), stream=stream))
    text = stream.getvalue()
    assert "[1/3] generation 1/2: 3 candidates x 1 cases" in text
    assert "[3/3] passive reference at 2 GAMT values" in text


def test_dask_workers_give_the_same_front(linear):
    pytest.importorskip("distributed")
    problem = dict(cases={"road.speed": [20.0]}, population=4, generations=2, seed=5, laws=(),
                   passive_gamt=(0.2, 0.4))
    here = sa.optimize(linear, {"damper.gamt": (0.1, 0.8)}, **problem)
    there = sa.optimize(linear, {"damper.gamt": (0.1, 0.8)}, workers=1, **problem)
    for name in here.candidates.variables:
        np.testing.assert_array_equal(here.candidates[name].values,
                                      there.candidates[name].values)


# --- the file and the command line --------------------------------------------------------------


def test_the_example_file_loads_as_described():
    spec = load_optimization(EXAMPLE)
    problem = spec.problem
    assert problem.variables == SKYHOOK
    assert problem.cases == {"road.speed": (15.0, 30.0), "road.seed": (1, 2)}
    assert problem.travel_limit == 0.05 and problem.algorithm == "NSGA2"
    assert isinstance(problem.scenario.damper, sa.dampers.Continuous)
    assert problem.laws == ("skyhook_clipped", "sign_switching")


def test_the_command_line_runs_the_example(tmp_path, capsys):
    out = tmp_path / "out"
    assert cli.main(["optimize", str(EXAMPLE), "--out", str(out), "--quiet"]) == 0
    printed = capsys.readouterr()
    assert printed.err == ""
    assert "on the front" in printed.out and "dominates the passive curve" in printed.out
    written = json.loads((out / ".semiactive-run.json").read_text())["files"]
    assert sorted(written) == sorted(FILES)
    metrics = json.loads((out / "metrics.json").read_text())
    front = xr.open_dataset(out / "front.nc", engine="scipy")
    assert front.sizes["candidate"] == len(metrics["front"]) > 0
    assert metrics["batches"] == 8 and metrics["problem"]["travel_limit"] == 0.05
    assert np.all(front[opt.TRAVEL_WORST].values <= 0.05)
    candidates = xr.open_dataset(out / "candidates.nc", engine="scipy")
    assert candidates["on_front"].values.sum() == front.sizes["candidate"]
    csv = (out / "front.csv").read_text().splitlines()
    assert csv[0].startswith("candidate,damper.c_min,damper.c_max,controller.gain")
    assert len(csv) == front.sizes["candidate"] + 1
    assert {law["key"] for law in metrics["laws"]} == {"skyhook_clipped", "sign_switching"}
    report = (out / "report.html").read_text()
    assert "data:image/png;base64," in report and "[optimize]" in report
    assert (out / "front.png").stat().st_size > 10_000


# --- bad input ----------------------------------------------------------------------------------


@pytest.mark.parametrize("variables, cases, match", [
    ({"damper.cmin": (1.0, 2.0)}, None, r"unknown parameter 'damper.cmin'; did you mean "
                                        r"'damper.c_min'"),
    ({"damper.c_min": (2000.0, 100.0)}, None, r"`variables\['damper.c_min'\]`=\(2000.0, 100.0\)"
                                              r" must be \[lower, upper\].*lower < upper"),
    ({"damper.c_min": (100.0, float("inf"))}, None, "two finite numbers"),
    ({"damper.c_min": (100.0, float("nan"))}, None, "two finite numbers"),
    ({"damper.c_min": "100, 200"}, None, r"\[N s/m\]: give e.g. \[275, 1100\]"),
    ({"damper.c_min": (100.0, 200.0, 300.0)}, None, "must be \\[lower, upper\\]"),
    ({"damper.c_min": (True, 200.0)}, None, "two finite numbers"),
    ({"road.road_class": ("A", "C")}, None, r"of type str in ISO8608.*put it in `cases`"),
    ({"road.seed": (1, 5)}, None, "of type int in ISO8608.*put it in `cases`"),
    ({"controller.period": (0.002, 0.01)}, None, r"which Skyhook cannot take as one value "
                                                 r"per case of a batch, so"),
    ({"damper.c_min": (-10.0, 200.0)}, None, "are refused: Continuous: `c_min`"),
    ({}, None, "`variables`=\\{\\} must be a non-empty mapping"),
    ({"damper.c_min": (100.0, 200.0)}, {"road.sped": [10.0]},
     r"`cases`: unknown parameter 'road.sped'; did you mean 'road.speed'"),
    ({"damper.c_min": (100.0, 200.0)}, {"road.speed": [-10.0]},
     r"optimize: the values of `cases` are refused: ISO8608: `speed`"),
    ({"damper.c_min": (100.0, 200.0)}, {"road.speed": 10.0}, r"`cases\['road.speed'\]`=10.0 "
                                                             "must be a non-empty list"),
    ({"damper.c_min": (100.0, 200.0)}, {"damper.c_min": [10.0]},
     "`cases` names 'damper.c_min', which `variables` names too"),
])
def test_bad_variables_and_cases_are_refused(skyhook, variables, cases, match):
    with pytest.raises(ParameterError, match=match):
        OptimizationProblem(skyhook, variables, cases)


@pytest.mark.parametrize("options, match", [
    ({"objectives": ["a_w"]}, r"`objectives` names 'a_w', not a summary metric.*e\.g\. "
                              r"\['weighted_body_acceleration_rms'"),
    ({"objectives": ["dynamic_tyre_load_rati"]}, "did you mean 'dynamic_tyre_load_ratio'"),
    ({"objectives": []}, "`objectives`=\\[\\] must be a non-empty list"),
    ({"objectives": [A_W, A_W]}, "names a metric twice"),
    ({"travel_limit": 0.0}, r"`travel_limit`=0.0 m must be > 0.*e\.g\. 0\.08"),
    ({"travel_limit": -0.05}, "`travel_limit`=-0.05 m must be > 0"),
    ({"travel_limit": float("nan")}, "`travel_limit`=nan contains nan: values must be finite"),
    ({"population": 0}, r"`population`=0 must be a whole number >= 1: give e\.g\. 24"),
    ({"population": 2.5}, "`population`=2.5 must be a whole number"),
    ({"generations": 0}, "`generations`=0 must be a whole number >= 1"),
    ({"generations": True}, "`generations`=True must be a whole number"),
    ({"seed": -1}, "`seed`=-1 must be a whole number >= 0"),
    ({"laws": ["skyhok"]}, "`laws` names 'skyhok'.*did you mean 'skyhook'"),
    ({"laws": "some"}, "`laws`='some' must be a list of law keys"),
    ({"passive_gamt": (0.3, 0.2)}, "`passive_gamt` must be at least two increasing"),
])
def test_bad_options_are_refused(skyhook, options, match):
    with pytest.raises(ParameterError, match=match):
        OptimizationProblem(skyhook, {"damper.c_min": (100.0, 500.0)}, **options)


def test_bad_input_is_refused_before_anything_runs(skyhook, monkeypatch):
    def never(*args, **kwargs):
        raise AssertionError("ran")

    monkeypatch.setattr(opt, "sweep", never)
    monkeypatch.setattr(opt, "solve", never)
    with pytest.raises(ParameterError, match="population"):
        sa.optimize(skyhook, {"damper.c_min": (100.0, 500.0)}, population=0)


def test_special_cases_name_their_fix(skyhook):
    on_off = _scenario(sa.dampers.TwoState(550.0, 4400.0), sa.control.Skyhook())
    with pytest.raises(ParameterError, match="it is None in this scenario: give it a value"):
        OptimizationProblem(on_off, {"controller.gain": (500.0, 8000.0)})
    hydraulic = _scenario(sa.dampers.Hydraulic(), sa.control.SignSwitching())
    with pytest.raises(ParameterError, match="Hydraulic has none.*give laws = \\[\\]"):
        OptimizationProblem(hydraulic, {"car.payload": (0.0, 100.0)})
    with pytest.raises(ParameterError, match="is not a Scenario"):
        OptimizationProblem("car", {"damper.c_min": (1.0, 2.0)})


def _file(tmp_path, optimize_table):
    text = EXAMPLE.read_text()
    text = text[:text.index("[optimize]")] + optimize_table
    path = tmp_path / "bad.toml"
    path.write_text(text)
    return path, text


@pytest.mark.parametrize("table, key, match", [
    ('[optimize]\ntravel_limit = -0.1\n[optimize.variables]\ndamper.c_min = [100.0, 500.0]\n',
     "optimize.travel_limit", "must be > 0"),
    ('[optimize]\npopulaton = 4\nvariables = { "damper.c_min" = [100.0, 500.0] }\n',
     "optimize.populaton", "did you mean 'population'"),
    ('[optimize]\n[optimize.variables]\ndamper.c_min = [100.0, 500.0]\ndamper.cmax = [1.0, 2.0]\n',
     "optimize.variables.damper.cmax", "did you mean 'damper.c_max'"),
    ('[optimize]\n[optimize.variables]\ndamper.c_min = [500.0, 100.0]\n',
     "optimize.variables.damper.c_min", "lower < upper"),
    ('[optimize]\nvariables = { "damper.c_min" = [100.0, 500.0] }\n[optimize.cases]\n'
     'road.speed = [10.0]\nroad.seed = { start = 1, stop = 2 }\n',
     "optimize.cases.road.seed", "has no `num`"),
    ('[optimize]\nobjectives = ["a_w"]\nvariables = { "damper.c_min" = [100.0, 500.0] }\n',
     "optimize.objectives", "not a summary metric"),
    ('[optimize]\npopulation = 4\n', "optimize", "has no `variables`"),
])
def test_file_errors_name_the_line_and_the_key(tmp_path, table, key, match):
    path, text = _file(tmp_path, table)
    with pytest.raises(ParameterError) as error:
        load_optimization(path)
    message = str(error.value)
    line = int(re.match(rf"{re.escape(str(path))}:(\d+): `{re.escape(key)}`", message)[1])
    assert re.search(match, message), message
    written = text.splitlines()[line - 1]
    assert key.split(".")[-1] in written or written.startswith("[optimize")


def test_the_command_line_refuses_a_bad_file_before_claiming_the_folder(tmp_path, capsys):
    path, _ = _file(tmp_path, '[optimize]\ngenerations = 0\n'
                              'variables = { "damper.c_min" = [100.0, 500.0] }\n')
    out = tmp_path / "out"
    assert cli.main(["optimize", str(path), "--out", str(out)]) == 2
    assert "`optimize.generations`" in capsys.readouterr().err
    assert not out.exists()
    assert cli.main(["optimize", str(path), "--out", str(out), "--workers", "1",
                     "--scheduler", "tcp://127.0.0.1:1"]) == 2
    assert "not both" in capsys.readouterr().err
