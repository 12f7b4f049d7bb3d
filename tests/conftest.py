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
