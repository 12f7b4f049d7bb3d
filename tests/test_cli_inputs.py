"""The command line checks every input before any work and overwrites nothing it did not write;
importing it (and the package) loads nothing heavy. The studies are stubs here: nothing runs."""

import contextlib
import io
import itertools
import json
import math
import os
import subprocess
import sys

import numpy as np
import pytest
from hypothesis import event, given
from hypothesis import strategies as st

from semiactive import _output, cli
from semiactive._validation import check_whole_steps
from semiactive._output import MANIFEST

# --------------------------------------------------------------------------- stubbed studies


def run(argv):
    """(exit code, stdout, stderr) of ``semiactive argv``, in this process."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            code = cli.main(argv)
        except SystemExit as stop:  # argparse
            code = stop.code
    return code, out.getvalue(), err.getvalue()


def write_profile(path, spacing=0.05, length=400.0):
    """A made-up measured profile, CSV [m, mm]."""
    distance = np.arange(0.0, length, spacing)
    height = 5.0 * np.sin(2 * np.pi * distance / 7.0)
    path.write_text("distance [m], height [mm]\n"
                    + "".join(f"{d:.3f}, {h:.4f}\n" for d, h in zip(distance, height)))
    return path


# --------------------------------------------------------------------------- property test


@pytest.fixture(scope="module")
def places(tmp_path_factory):
    """Makes output folders and profile files of each kind, fresh for every example."""
    base = tmp_path_factory.mktemp("inputs")
    good_profile = write_profile(base / "profile.csv")
    (base / "malformed.csv").write_text("distance [m], height [mm]\n0, 1\n1, x\n")
    (base / "binary.csv").write_bytes(bytes(range(256)))
    (base / "a-file").write_text("not a folder")
    counter = itertools.count()

    def out(kind):
        path = base / f"out{next(counter)}"
        if kind == "empty":
            path.mkdir()
        elif kind == "own":  # an earlier run's folder, with a stale file
            path.mkdir()
            (path / "old.png").write_text("stale")
            _output.write_manifest(path, ["semiactive", "paper"], "0", ["old.png"])
        elif kind == "foreign":
            path.mkdir()
            (path / "notes.txt").write_text("mine")
        elif kind == "file":
            return str(base / "a-file")
        elif kind == "under-file":
            return str(base / "a-file" / "out")
        return str(path)

    profiles = {"good": str(good_profile), "malformed": str(base / "malformed.csv"),
                "binary": str(base / "binary.csv"), "missing": str(base / "missing.csv"),
                "folder": str(base), "empty": ""}
    return out, profiles


GOOD_OUT = ("new", "empty", "own")
OUT_KINDS = GOOD_OUT + ("foreign", "file", "under-file")
BAD_NUMBERS = ["nan", "inf", "-inf", "-1", "0", "1e-300", "1e300", "abc", "", "1,5", "-1e-3"]


def numbers(*good):
    """Values of a numeric option: bad ones, the given good ones, any float's repr."""
    return st.sampled_from(BAD_NUMBERS + list(good)) | st.floats().map(repr)


PAPER_OPTIONS = {
    "--c-min": numbers("22", "0", "220", "5000"),
    "--dt": numbers("0.0005", "0.00025", "0.001", "1e-05", "0.0003", "0.002"),
    "--valve-time": numbers("0", "0.005", "0.02"),
    "--profile-speed": numbers("50", "60", "1", "300"),
    "--profile": st.sampled_from(["good", "malformed", "binary", "missing", "folder", "empty"]),
    "--out": st.sampled_from(OUT_KINDS),
}
COMPARE_OPTIONS = {
    "--cars": st.sampled_from(["goszczak2020", "megane", "goszczak2020,megane", "", ",",
                               "nope", "megane,nope"]),
    "--speeds": st.sampled_from(["30,60,90,120", "50", "30,60", "", ",", "abc", "0", "-30",
                                 "30,30.2", "nan", "1e300", "30,inf", "400"]),
    "--seeds": st.sampled_from(["1", "4", "0", "-1", "1.5", "abc", "", "100000"]),
    "--duration": numbers("100", "10", "1", "100.0005"),
    "--dt": numbers("0.001", "0.0005", "0.002", "0.005", "0.0003"),
    "--soft-ratio": numbers("0.25", "0.5", "1"),
    "--firm-ratio": numbers("2", "3", "1"),
    "--no-reference": st.booleans(),
    "--no-timing": st.booleans(),
    "--out": st.sampled_from(OUT_KINDS),
}


def command_lines(command, options):
    """(argv, the options given with their drawn values); each option may be left out."""
    return st.fixed_dictionaries({name: st.none() | values
                                  for name, values in options.items()}).map(
        lambda drawn: (command, {k: v for k, v in drawn.items() if v is not None}))


def argv_of(command, given, places):
    out, profiles = places
    argv = [command]
    for option, value in given.items():
        if value is True:
            argv.append(option)
        elif option == "--out":
            argv += [option, out(value)]
        elif option == "--profile":
            argv += [option, profiles[value]]
        elif value is not False:
            argv += [option, value]
    if "--out" not in given:
        argv += ["--out", out("new")]
    return argv


def check_refusal(code, stderr, stubs, given):
    assert code == 2
    lines = stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in stderr, stderr
    assert lines[0].startswith("semiactive"), stderr
    assert any(option in lines[0] for option in given), stderr  # names a given option
    assert stubs["calls"] == []  # refused before any work


def accepted(stubs, places, drawn):
    """Run the drawn command line: its options when it ran (exit 0, into a good folder), None
    after checking its refusal (see ``check_refusal``)."""
    command, given = drawn
    stubs["calls"].clear()
    code, _, stderr = run(argv_of(command, given, places))
    event(f"exit code {code}")
    if code != 0:
        check_refusal(code, stderr, stubs, given)
        return None
    assert given.get("--out", "new") in GOOD_OUT
    return given


def whole_steps(duration, dt):
    steps = duration / dt
    return abs(steps - round(steps)) <= 1e-9 * steps


@given(command_lines("paper", PAPER_OPTIONS))
def test_every_paper_command_line_runs_on_checked_settings_or_is_refused_in_one_line(
        stubs, places, drawn):
    given = accepted(stubs, places, drawn)
    if given is None:
        return
    assert given.get("--profile", "good") == "good"
    [(_, settings, hydraulic, ride)] = stubs["calls"]
    assert settings.dt == float(given.get("--dt", 5e-4)) and 1e-5 <= settings.dt <= 1e-3
    assert whole_steps(5.0, settings.dt) and whole_steps(10.0, settings.dt)
    assert settings.c_min == float(given.get("--c-min", 22.0))
    assert 0.0 <= settings.c_min <= settings.c_max
    assert hydraulic.valve_time_constant == float(given.get("--valve-time", 0.005))
    assert 0.0 <= hydraulic.valve_time_constant <= 1.0
    assert ride.profile_speed * 3.6 == pytest.approx(float(given.get("--profile-speed", 60.0)))
    assert 1.0 <= ride.profile_speed * 3.6 <= 300.0 + 1e-9


@given(command_lines("compare", COMPARE_OPTIONS))
def test_every_compare_command_line_runs_on_checked_settings_or_is_refused_in_one_line(
        stubs, places, drawn):
    given = accepted(stubs, places, drawn)
    if given is None:
        return
    settings = stubs["calls"][0][1]
    assert [call[0] for call in stubs["calls"]] == (
        ["compare"] if given.get("--no-timing") else ["compare", "timing"])
    assert ",".join(settings.cars) == given.get("--cars", "goszczak2020,megane").strip(",")
    speeds = [float(v) for v in given.get("--speeds", "30,60,90,120").split(",")]
    assert np.allclose(np.array(settings.speeds) * 3.6, speeds)
    assert all(1.0 <= v <= 300.0 for v in speeds)
    assert settings.seeds == int(given.get("--seeds", 4)) >= 1
    assert settings.dt == float(given.get("--dt", 1e-3)) and 1e-5 <= settings.dt <= 5e-3
    assert settings.duration == float(given.get("--duration", 100.0)) >= 1.0
    assert whole_steps(settings.duration, settings.dt)
    assert 0.0 < settings.soft_ratio < 1.0 < settings.firm_ratio <= 100.0
    assert settings.hysteresis.reference is not given.get("--no-reference", False)


def test_the_defaults_run(stubs, tmp_path):
    for command in ("paper", "compare"):
        stubs["calls"].clear()
        assert run([command, "--out", str(tmp_path / command)])[0] == 0
        assert stubs["calls"]


# --------------------------------------------------------------------------- output folders


def manifest_of(folder):
    return json.loads((folder / MANIFEST).read_text())


def test_a_new_folder_is_created_and_gets_a_manifest_of_the_files_written(stubs, tmp_path):
    out = tmp_path / "a" / "b"
    code, stdout, _ = run(["paper", "--out", str(out)])
    assert code == 0 and "and 1 figures" in stdout and "replaced" not in stdout
    manifest = manifest_of(out)
    assert manifest["files"] == ["fig.png", "report.html"]
    assert manifest["command"] == ["semiactive", "paper", "--out", str(out)]
    assert manifest["version"] == cli.__version__


def test_an_empty_folder_is_written(stubs, tmp_path):
    assert run(["compare", "--out", str(tmp_path)])[0] == 0
    assert manifest_of(tmp_path)["files"] == ["fig.png", "report.html"]


def test_an_earlier_run_is_replaced_and_its_stale_files_removed(stubs, tmp_path):
    stubs["files"] = ["fig.png", "old.png", "report.html"]
    try:
        assert run(["paper", "--out", str(tmp_path)])[0] == 0
        stubs["files"] = ["fig.png", "report.html"]
        code, stdout, _ = run(["paper", "--out", str(tmp_path)])
    finally:
        stubs["files"] = ["fig.png", "report.html"]
    assert code == 0
    assert "replaced the earlier run (removed its 3 stale files)" in stdout
    assert "and 1 figures" in stdout  # the stale old.png is not counted
    assert not (tmp_path / "old.png").exists()
    assert manifest_of(tmp_path)["files"] == ["fig.png", "report.html"]
    assert run(["compare", "--out", str(tmp_path)])[0] == 0  # either command replaces


def test_an_interrupted_run_is_refused_and_its_files_left_alone(stubs, tmp_path):
    (tmp_path / "half.png").write_text("half")
    _output.write_manifest(tmp_path, ["semiactive", "paper"], "0", None)
    code, _, stderr = run(["paper", "--out", str(tmp_path)])
    assert code == 2 and "did not finish" in stderr and "'half.png'" in stderr
    assert (tmp_path / "half.png").read_text() == "half"
    (tmp_path / "half.png").unlink()  # an interrupted run's folder, emptied: usable again
    assert run(["paper", "--out", str(tmp_path)])[0] == 0


@pytest.mark.parametrize("manifest", [None, ["fig.png"]])
def test_a_folder_with_foreign_files_is_refused_and_left_alone(stubs, tmp_path, manifest):
    (tmp_path / "notes.txt").write_text("mine")
    if manifest is not None:
        _output.write_manifest(tmp_path, ["semiactive", "paper"], "0", manifest)
    before = {p.name: p.read_text() for p in tmp_path.iterdir()}
    stubs["calls"].clear()
    code, _, stderr = run(["paper", "--out", str(tmp_path)])
    assert code == 2 and stubs["calls"] == []
    assert f"`--out`={str(tmp_path)!r}" in stderr and "'notes.txt'" in stderr
    assert "new or empty folder" in stderr
    assert {p.name: p.read_text() for p in tmp_path.iterdir()} == before


def test_a_malformed_manifest_is_refused(stubs, tmp_path):
    (tmp_path / MANIFEST).write_text("{not json")
    code, _, stderr = run(["paper", "--out", str(tmp_path)])
    assert code == 2 and "not a semiactive manifest" in stderr


def test_a_file_as_out_is_refused(stubs, tmp_path):
    path = tmp_path / "results"
    path.write_text("a file")
    for out in (path, path / "paper"):
        code, _, stderr = run(["paper", "--out", str(out)])
        assert code == 2 and "`--out`" in stderr and len(stderr.splitlines()) == 1
    assert path.read_text() == "a file"


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes through any permission")
def test_an_unwritable_out_is_refused(stubs, tmp_path):
    locked = tmp_path / "locked"
    locked.mkdir()
    locked.chmod(0o500)
    try:
        for out, problem in ((locked, "is not writable"), (locked / "new", "cannot be created")):
            code, _, stderr = run(["paper", "--out", str(out)])
            assert code == 2 and problem in stderr and "`--out`" in stderr
    finally:
        locked.chmod(0o700)


def test_stale_files_rule():
    where = "paper: `--out`"
    assert _output.stale_files(where, "d", [], None) == []
    assert _output.stale_files(where, "d", [MANIFEST, "a", "b"], {"files": ["a", "b", "c"]}) \
        == ["a", "b"]
    assert _output.stale_files(where, "d", [MANIFEST], {"files": None}) == []
    for entries, manifest in ((["x"], None), ([MANIFEST, "a", "x"], {"files": ["a"]}),
                              ([MANIFEST, "x"], {"files": None})):
        with pytest.raises(cli.ParameterError, match="'x'"):
            _output.stale_files(where, "d", entries, manifest)


# --------------------------------------------------------------------------- profile up front


@pytest.mark.parametrize("content, message", [
    ("distance [m], height [mm]\n0, 1\n1, x\n", "line 3"),
    ("distance [m], height [mm]\n0, 0\n0.05, 1\n0.1, 0\n0.15, 1\n", "steps"),
])
def test_a_bad_profile_is_refused_before_any_work(stubs, tmp_path, content, message):
    profile = tmp_path / "profile.csv"
    profile.write_text(content)
    stubs["calls"].clear()
    code, _, stderr = run(["paper", "--out", str(tmp_path / "out"), "--profile", str(profile)])
    assert code == 2 and "`--profile`" in stderr and message in stderr
    assert stubs["calls"] == [] and not (tmp_path / "out").exists()


def test_a_profile_too_finely_sampled_for_its_speed_is_refused(stubs, tmp_path):
    profile = write_profile(tmp_path / "profile.csv", spacing=0.01)
    code, _, stderr = run(["paper", "--out", str(tmp_path / "out"), "--profile", str(profile),
                           "--profile-speed", "100"])
    assert code == 2 and "lower `--profile-speed`" in stderr


# --------------------------------------------------------------------------- light imports


def python(code):
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)


def test_a_bad_option_fails_with_exit_code_2_and_one_line():
    completed = subprocess.run([sys.executable, "-m", "semiactive.cli", "--bogus"],
                               capture_output=True, text=True)
    assert completed.returncode == 2
    assert len(completed.stderr.splitlines()) == 1 and "Traceback" not in completed.stderr


def test_the_command_line_and_a_range_error_load_no_numba():
    completed = python("import sys\n"
                       "import semiactive.cli\n"
                       "assert 'numba' not in sys.modules, 'import'\n"
                       "assert semiactive.cli.main(['paper', '--dt', '-1']) == 2\n"
                       "assert 'numba' not in sys.modules, 'range check'\n")
    assert completed.returncode == 0, completed.stderr


def test_a_submodule_imported_directly_compiles_into_the_keyed_cache(tmp_path):
    completed = subprocess.run([sys.executable, "-c", (
        "import numba, semiactive.dampers, semiactive._compiled as c, sys\n"
        "cached = [f for name, m in list(sys.modules.items()) if name.startswith('semiactive')"
        " for f in vars(m).values() if hasattr(getattr(f, '_cache', None), '_cache_path')]\n"
        "assert cached and all(f._cache._cache_path.startswith(str(c.CACHE_DIR))"
        " for f in cached)\n"
        f"assert numba.config.CACHE_DIR == {str(tmp_path)!r}, numba.config.CACHE_DIR\n")],
        capture_output=True, text=True, env={**os.environ, "NUMBA_CACHE_DIR": str(tmp_path)})
    assert completed.returncode == 0, completed.stderr  # and the user's own setting is kept


def test_the_package_names_resolve_lazily_and_dir_does_not_change():
    completed = python(
        "import sys, types\n"
        "import semiactive as sa\n"
        "before = dir(sa)\n"
        "assert 'numba' not in sys.modules\n"
        "assert set(sa.__all__) <= set(before)\n"
        "import semiactive.simulate, semiactive.parameter_sets\n"
        "assert isinstance(sa.simulate, types.FunctionType), sa.simulate\n"
        "assert isinstance(sa.parameter_sets, types.FunctionType), sa.parameter_sets\n"
        "for name in before: getattr(sa, name)\n"
        "assert dir(sa) == before, set(dir(sa)) ^ set(before)\n"
        "assert isinstance(sa.dampers.TwoState(22.0, 2200.0), sa.dampers.Damper)\n")
    assert completed.returncode == 0, completed.stderr


def test_the_range_messages_name_the_option_value_rule_and_fix():
    with pytest.raises(cli.ParameterError) as error:
        cli.check_range("paper", "--dt", 1e-300, cli.PAPER_RANGES["--dt"])
    assert str(error.value).startswith("paper: `--dt`=1e-300 s must be in [1e-05, 0.001] s")
    assert str(error.value).endswith("give e.g. --dt 0.0005")
    with pytest.raises(cli.ParameterError, match="not a finite number"):
        cli.check_range("compare", "--duration", math.inf, cli.COMPARE_RANGES["--duration"])
    with pytest.raises(cli.ParameterError, match="e.g. --dt 0.000299994"):
        check_whole_steps("paper", "--dt", 3e-4, {"the sweep": 10.0})
