"""The README's commands and the seed study's command line."""

import json
import math
import pathlib
import re
import subprocess
import sys

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]
REFERENCE = ROOT / "tests" / "data" / "paper_metrics.json"
"""The seed study's metrics.json as `semiactive paper --profile` of the ``paper`` fixture
wrote it: the regression reference."""
RELATIVE_TOLERANCE = 1e-6
"""Largest relative change of a result against the reference; the runs are deterministic, so
what differs between machines is rounding in the last bits (numpy's vector sin and exp differ
between AVX2 and AVX-512)."""
ABSOLUTE_TOLERANCE = 1e-12
"""Change allowed on a result that is zero in the reference."""
TIMINGS = {"elapsed_seconds", "compute_seconds", "table_seconds", "case_steps_per_second"}
"""Keys of metrics.json that time the run, not results."""


def test_readme_shows_the_two_setup_commands_and_ci_runs_the_test_one():
    readme = (ROOT / "README.md").read_text()
    assert "make paper" in readme and "make test" in readme
    assert "make test" in (ROOT / ".ci" / "run").read_text()
    makefile = (ROOT / "Makefile").read_text()
    assert "semiactive paper --out results/paper" in makefile


def test_readme_example_runs():
    readme = (ROOT / "README.md").read_text()
    code = readme.split("```python", 1)[1].split("```", 1)[0]
    subprocess.run([sys.executable, "-c", code], check=True, capture_output=True)


@pytest.fixture(scope="module")
def paper(tmp_path_factory):
    """The seed study run whole, as examples/seed.toml describes it (tests/test_scenario.py
    shows that this is what `semiactive paper` runs) with a measured profile added."""
    base = tmp_path_factory.mktemp("paper")
    out = base / "out"  # a new folder: the command refuses to write among foreign files
    profile = base / "profile.csv"  # a made-up profile file: exercises the --profile path only
    distance = np.arange(0.0, 400.0, 0.05)
    height = 5.0 * np.sin(2 * np.pi * distance / 7.0) + 2.0 * np.sin(2 * np.pi * distance / 1.3)
    profile.write_text("distance [m], height [mm]\n"
                       + "".join(f"{d:.3f}, {h:.4f}\n" for d, h in zip(distance, height)))
    seed = (ROOT / "examples" / "seed.toml").read_text()
    assert "\n[ride]" in seed
    scenario = base / "seed_with_profile.toml"  # as `semiactive paper --profile-speed 50`
    scenario.write_text(seed.replace("\n[ride]", f"\n[ride]\nprofile = {profile.name!r}\n"
                                     f"profile_speed = {50 / 3.6!r}", 1))
    completed = subprocess.run([sys.executable, "-m", "semiactive.cli", "run", str(scenario),
                                "--out", str(out)], capture_output=True, text=True, check=True)
    return out, completed.stdout


def test_paper_writes_figures_metrics_and_report(paper):
    out, stdout = paper
    for name in ("fig05_switching_periods.png", "fig06_inputs.png",
                 "fig09_passive_response.png", "fig14_body_response.png",
                 "fig15_control_system.png", "claim_by_frequency.png", "report.html"):
        assert (out / name).stat().st_size > 1000, name
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["settings"]["c_min"] == 22.0
    assert len(metrics["bands"]) == 1 + 8
    html = (out / "report.html").read_text()
    assert "Verdict on the seed" in html and "<table>" in html
    # it stands alone: every figure embedded, nothing loaded from its folder or a network
    assert html.count('<img src="data:image/png;base64,') == html.count("<img ") > 10
    assert not re.search(r"""(src|href)=["'](?!data:|#)""", html)
    assert "Provenance and references" in html and "ride: seeds</td>" in html
    assert "The scenario file (seed_with_profile.toml)" in html  # run from a scenario
    assert "doi:10.21595/jve.2020.20578" in html and "ISO 2631-1:1997" in html
    # in our model the seed's law raises the peak body acceleration of the whole chirp (its
    # low-frequency bands; the claim holds only in the bands above the body resonance: README)
    claim = metrics["claim"]
    assert claim["holds_for_whole_record"] is False
    assert claim["whole_record_change_percent"] > 0.0
    assert (f"holds for the whole record: False ({claim['whole_record_change_percent']:+.1f} %)"
            in stdout)


def _changes(fresh, reference, where="metrics"):
    """Where ``fresh`` differs from ``reference`` (JSON trees): a key added or missing, a list
    of another length, a string or flag changed, a number beyond the tolerances; timings are
    skipped, absolute paths compared by file name."""
    if isinstance(reference, dict):
        if not isinstance(fresh, dict):
            return [f"{where}: {fresh!r}, reference a table"]
        if set(fresh) != set(reference):
            return [f"{where}: keys {sorted(set(fresh) ^ set(reference))}"]
        return [change for key in reference if key not in TIMINGS
                for change in _changes(fresh[key], reference[key], f"{where}.{key}")]
    if isinstance(reference, list):
        if not isinstance(fresh, list) or len(fresh) != len(reference):
            return [f"{where}: {len(fresh) if isinstance(fresh, list) else fresh!r} items, "
                    f"reference {len(reference)}"]
        return [change for i, (a, b) in enumerate(zip(fresh, reference))
                for change in _changes(a, b, f"{where}[{i}]")]
    if isinstance(reference, str) and reference.startswith("/"):
        fresh, reference = pathlib.PurePath(fresh).name, pathlib.PurePath(reference).name
    numbers = (int, float)
    if (isinstance(reference, numbers) and not isinstance(reference, bool)
            and isinstance(fresh, numbers) and not isinstance(fresh, bool)):
        if (math.isclose(fresh, reference, rel_tol=RELATIVE_TOLERANCE,
                         abs_tol=ABSOLUTE_TOLERANCE)
                or (math.isnan(fresh) and math.isnan(reference))):
            return []
    elif fresh == reference:
        return []
    return [f"{where}: {fresh!r}, reference {reference!r}"]


def test_the_seed_study_reproduces_its_reference(paper, request):
    """Every result of the seed study (metrics.json) against tests/data/paper_metrics.json,
    within RELATIVE_TOLERANCE: a change of any result is seen here. After a deliberate change,
    run `pytest tests/test_cli.py --update-reference` and review the diff of the reference."""
    out, _ = paper
    fresh = json.loads((out / "metrics.json").read_text())
    if request.config.getoption("--update-reference"):
        REFERENCE.write_text(json.dumps(fresh, indent=1) + "\n")
    changes = _changes(fresh, json.loads(REFERENCE.read_text()))
    assert not changes, (f"{len(changes)} results changed against {REFERENCE.name}:\n"
                         + "\n".join(changes[:40]))


def test_the_reference_comparison_sees_a_change():
    reference = {"a": [1.0, 2.0, {"b": 0.0, "elapsed_seconds": 3.0}], "path": "/x/f.png",
                 "verdict": "holds"}
    same = {"a": [1.0 + 1e-9, 2.0, {"b": 1e-13, "elapsed_seconds": 9.0}], "path": "/y/f.png",
            "verdict": "holds"}
    assert _changes(same, reference) == []
    assert _changes({**same, "verdict": "fails"}, reference) == [
        "metrics.verdict: 'fails', reference 'holds'"]
    assert _changes({**same, "a": [1.0 + 1e-5, 2.0, {"b": 0.0, "elapsed_seconds": 0.0}]},
                    reference) == ["metrics.a[0]: 1.00001, reference 1.0"]
    assert _changes({**same, "new": 1}, reference) == ["metrics: keys ['new']"]
    assert _changes({**same, "a": [1.0]}, reference) == ["metrics.a: 1 items, reference 3"]


def test_paper_lists_what_it_wrote_and_counts_only_those_figures(paper):
    out, stdout = paper
    manifest = json.loads((out / ".semiactive-run.json").read_text())
    assert manifest["files"] == sorted(p.name for p in out.iterdir()
                                       if p.name != ".semiactive-run.json")
    figures = sum(name.endswith(".png") for name in manifest["files"])
    assert f"metrics.json and {figures} figures" in stdout


def test_paper_verdict_is_computed_from_the_runs(paper):
    out, _ = paper
    metrics = json.loads((out / "metrics.json").read_text())
    key = "body_acceleration_peak_change_percent"
    holds = [r["band"] for r in metrics["bands"][1:] if r[key] < -20.0]
    assert metrics["claim"]["bands_where_it_holds"] == holds
    assert metrics["claim"]["holds_for_whole_record"] == (metrics["bands"][0][key] < -20.0)


def test_paper_option_c_min_changes_the_run(tmp_path):
    subprocess.run([sys.executable, "-m", "semiactive.cli", "paper", "--out", str(tmp_path),
                    "--c-min", "220"], check=True, capture_output=True)
    metrics = json.loads((tmp_path / "metrics.json").read_text())
    assert metrics["settings"]["c_min"] == 220.0


def test_paper_has_the_hydraulic_part(paper):
    out, _ = paper
    metrics = json.loads((out / "metrics.json").read_text())
    assert "hydraulic" in metrics
    for name in metrics["hydraulic"]["figures"].values():
        assert (out / name).stat().st_size > 1000, name
    assert "Part 2" in (out / "report.html").read_text()


def test_paper_has_the_ride_part_with_the_given_profile(paper):
    out, _ = paper
    metrics = json.loads((out / "metrics.json").read_text())
    ride = metrics["ride"]
    assert ride["measured_profile"] is not None
    assert ride["settings"]["profile_speed"] == pytest.approx(50 / 3.6)
    for name in ride["files"].values():
        assert (out / name).stat().st_size > 1000, name
    assert "Part 3" in (out / "report.html").read_text()


def test_paper_bad_option_gets_a_clear_error(tmp_path):
    completed = subprocess.run([sys.executable, "-m", "semiactive.cli", "paper", "--out",
                                str(tmp_path), "--c-min", "5000"], capture_output=True,
                               text=True)
    assert completed.returncode == 2
    assert "`--c-min`=5000.0 N s/m exceeds `c_max`" in completed.stderr
    completed = subprocess.run([sys.executable, "-m", "semiactive.cli", "paper", "--out",
                                str(tmp_path), "--valve-time", "-1"], capture_output=True,
                               text=True)
    assert completed.returncode == 2 and "`--valve-time`=-1.0 s" in completed.stderr


def test_glossary_names_every_signal_and_summary_key():
    import semiactive as sa
    from semiactive.signals import SIGNALS

    glossary = (ROOT / "docs" / "glossary.md").read_text()
    missing = [name for name in SIGNALS if f"`{name}`" not in glossary]
    car = sa.parameter_set("goszczak2020")
    result = sa.simulate(car, sa.dampers.Linear(2200.0), sa.control.Passive(),
                         sa.roads.Chirp(), signals=[])
    extra = [key for key in result.summary if not key.endswith(("_rms", "_peak"))
             and f"`{key}`" not in glossary]
    assert missing == [] and extra == []


def test_readme_states_the_computed_verdict(paper):
    """The README says the claim holds in the 2.0-2.5 Hz bands only: keep it true."""
    out, _ = paper
    metrics = json.loads((out / "metrics.json").read_text())
    assert "in the 2.0-2.5 Hz bands of the sweep" in (ROOT / "README.md").read_text()
    assert metrics["claim"]["bands_where_it_holds"] == ["2.00-2.25 Hz", "2.25-2.50 Hz"]
    assert metrics["claim"]["holds_for_whole_record"] is False
