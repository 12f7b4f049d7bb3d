"""The README's commands and the seed study's command line."""

import json
import pathlib
import subprocess
import sys

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]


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
    base = tmp_path_factory.mktemp("paper")
    out = base / "out"  # a new folder: the command refuses to write among foreign files
    profile = base / "profile.csv"  # a made-up profile file: exercises the --profile path only
    distance = np.arange(0.0, 400.0, 0.05)
    height = 5.0 * np.sin(2 * np.pi * distance / 7.0) + 2.0 * np.sin(2 * np.pi * distance / 1.3)
    profile.write_text("distance [m], height [mm]\n"
                       + "".join(f"{d:.3f}, {h:.4f}\n" for d, h in zip(distance, height)))
    completed = subprocess.run([sys.executable, "-m", "semiactive.cli", "paper", "--out",
                                str(out), "--profile", str(profile), "--profile-speed", "50"],
                               capture_output=True, text=True, check=True)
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
    assert any(f"holds for the whole record: {answer}" in stdout for answer in (True, False))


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
