import os
import shutil
import subprocess
import types

import pytest
from hypothesis import HealthCheck, settings

import semiactive as sa

# Property-based tests: the same examples on every machine (a failure is reproducible), no
# example database written into the checkout, no per-example deadline (the first example of a
# test may compile a kernel), a bounded number of examples per test.
settings.register_profile("semiactive", derandomize=True, database=None, deadline=None,
                          max_examples=60, suppress_health_check=[HealthCheck.too_slow])
settings.load_profile("semiactive")


def pytest_addoption(parser):
    parser.addoption("--update-reference", action="store_true",
                     help="write the seed study's fresh metrics.json over its regression "
                          "reference, tests/data/paper_metrics.json (after a deliberate change "
                          "of a result; review the diff)")


@pytest.fixture
def car():
    return sa.parameter_set("goszczak2020")


@pytest.fixture
def two_state():
    return sa.dampers.TwoState(c_min=22.0, c_max=2200.0)


@pytest.fixture(scope="module")
def stubs():
    """The study runners replaced by stubs that record their settings and write ``files``."""
    import semiactive.report.compare_section as compare_section
    import semiactive.report.paper as paper
    import semiactive.studies.compare as compare
    import semiactive.studies.control_timing as control_timing

    record = {"calls": [], "files": ["fig.png", "report.html"]}

    def write(out):
        for name in record["files"]:
            (out / name).write_text("stub")

    def write_paper(out, settings, hydraulic, ride, comparison, progress, title, scenario):
        record["calls"].append(("paper", settings, hydraulic, ride))
        record["comparison"], record["title"] = comparison, title
        record["scenario"] = scenario
        record["progress"] = (progress.enabled, progress.stages)  # as the stub ran
        write(out)
        return {"metrics": {"claim": {"holds_for_whole_record": False,
                                      "whole_record_change_percent": -1.0,
                                      "bands_where_it_holds": []}}}

    def run_study(settings):
        record["calls"].append(("compare", settings))
        return types.SimpleNamespace(elapsed=0.0,
                                     table=types.SimpleNamespace(findings=lambda: []))

    def run_timing_study():
        record["calls"].append(("timing",))

    def write_report(out, study, timing):
        write(out)
        return {"hysteresis": {"continuous_time_range": None, "coexisting": False}}

    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(paper, "write_paper", write_paper)
        patch.setattr(compare, "run_study", run_study)
        patch.setattr(control_timing, "run_timing_study", run_timing_study)
        patch.setattr(compare_section, "write_report", write_report)
        yield record


CHROMIUM, CHROMEDRIVER = "/usr/bin/chromium", "/usr/bin/chromedriver"
"""Debian's Chromium and its WebDriver (packages chromium, chromium-driver)."""


def _browser_or_reason():
    """None when Chromium and its driver are there (installed now with apt-get where the tests
    run as root), else why a browser test cannot run."""
    if os.path.exists(CHROMIUM) and os.path.exists(CHROMEDRIVER):
        return None
    if shutil.which("apt-get") is None or os.geteuid() != 0:
        return "Chromium is not installed and apt-get cannot install it here (not root)"
    completed = subprocess.run(["apt-get", "install", "-y", "-q", "chromium", "chromium-driver"],
                               capture_output=True, text=True,
                               env={**os.environ, "DEBIAN_FRONTEND": "noninteractive"})
    if completed.returncode != 0 or not os.path.exists(CHROMEDRIVER):
        return f"apt-get could not install chromium: {completed.stderr.strip()[-300:]}"
    return None


@pytest.fixture(scope="module")
def browser():
    """Headless Chromium under WebDriver, its console log kept; skips, saying why, only where
    Chromium is missing and cannot be installed."""
    reason = _browser_or_reason()
    if reason:
        print(f"skipping the browser test: {reason}")
        pytest.skip(reason)
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    for argument in ("--headless=new", "--no-sandbox", "--disable-gpu",
                     "--disable-dev-shm-usage", "--window-size=1280,1600"):
        options.add_argument(argument)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver = webdriver.Chrome(service=Service(CHROMEDRIVER), options=options)
    yield driver
    driver.quit()
