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

    def write_paper(out, settings, hydraulic, ride, progress):
        record["calls"].append(("paper", settings, hydraulic, ride))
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
