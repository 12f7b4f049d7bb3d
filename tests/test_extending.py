"""The worked examples of docs/engine.md, 'Extending', run as written: a new law and a new
damper in user code, each one class, run by the engine and the reference solver."""

import math
import pathlib
import re

import numba
import numpy as np
import pytest

import semiactive as sa
from semiactive.engine import build

ROOT = pathlib.Path(__file__).resolve().parents[1]


def _examples():
    text = (ROOT / "docs" / "engine.md").read_text()
    section = text.split("## Extending", 1)[1].split("\n## ", 1)[0]
    return re.findall(r"```python\n(.*?)```", section, re.S)


def test_the_page_has_the_law_and_the_damper_example():
    assert len(_examples()) == 2


def test_a_new_law_is_one_class(capsys):
    namespace = {"__name__": "extending_law"}
    exec(_examples()[0], namespace)
    result = namespace["result"]
    demand = result["damping_demand"]
    deflection = result["suspension_deflection"]
    thresholds = np.array([0.01, 0.02, 0.04])
    # the law reads the deflection at the start of each step: firm exactly beyond the threshold
    beyond = np.abs(deflection) > thresholds[:, None]
    assert np.array_equal(demand == 1.0, beyond)
    assert beyond[0].any() and not beyond[2].all()
    law = namespace["EndStop"](threshold=0.02)
    # a class made by exec: a worker process could not import it, so it compiles here
    assert not build.importable(type(law)) and build.importable(sa.control.SignSwitching)
    car, bump = namespace["car"], namespace["bump"]
    damper = sa.dampers.TwoState(c_min=300.0, c_max=3000.0)
    fast = sa.simulate(car, damper, law, bump, duration=2.0, signals=[])
    ref = sa.simulate(car, damper, law, bump, duration=2.0, signals=[], method="reference")
    assert fast.summary["body_acceleration_rms"][0] == pytest.approx(
        ref.summary["body_acceleration_rms"][0], rel=5e-3)


def test_a_new_damper_is_one_class():
    namespace = {"__name__": "extending_damper"}
    exec(_examples()[1], namespace)
    symmetric, linear = namespace["symmetric"], namespace["linear"]
    assert symmetric.summary["body_acceleration_rms"][0] == pytest.approx(
        linear.summary["body_acceleration_rms"][0], rel=1e-6)
    force = namespace["asymmetric"]["damper_force"][0]
    assert force.min() < 0.0 < force.max()
    # harder in rebound: the force resisting extension is larger on average
    assert abs(force[force < 0].mean()) > abs(force[force > 0].mean())


class _BranchingOnItsVector(sa.dampers.TwoState):
    target_law = staticmethod(numba.njit(lambda demand, q: q[1] if q[0] > 100.0 else q[0]))


class _WithAMathFunction(sa.dampers.TwoState):
    target_law = staticmethod(numba.njit(lambda demand, q: math.sqrt(q[0]) * (1.0 + demand)))


class _DividingByItsVector(sa.dampers.TwoState):
    target_law = staticmethod(numba.njit(lambda demand, q: q[1] / q[0] + demand))


def test_the_levels_of_many_vectors_are_each_vectors_levels():
    """``level_coefficients_of_rows`` runs a target law on the vectors' columns at once: the
    same floats as one vector at a time, for every damper of the package and for laws whose
    arithmetic takes no arrays (they run row by row); a row whose arithmetic fails on the
    columns (a division by zero) gets what it gets alone."""
    rows = np.random.default_rng(5).uniform(10.0, 3000.0, (50, 2))
    hydraulic = np.stack([sa.dampers.Hydraulic(max_speed=v).vector()
                          for v in np.linspace(3.0, 6.0, 5)])
    for damper, vectors in ((sa.dampers.Linear, rows), (sa.dampers.TwoState, rows),
                            (sa.dampers.Continuous, rows), (sa.dampers.Active, rows),
                            (sa.dampers.Hydraulic, hydraulic), (_BranchingOnItsVector, rows),
                            (_WithAMathFunction, rows), (_DividingByItsVector, rows)):
        expected = np.array([damper.level_coefficients(row) for row in vectors])
        got = damper.level_coefficients_of_rows(vectors)
        assert got.shape == (len(vectors), 2)
        np.testing.assert_array_equal(got, expected)
    with_a_zero = np.r_[rows, [[0.0, 1.0]]]  # alone, numpy's division gives inf
    with np.errstate(divide="ignore"):
        expected = np.array([_DividingByItsVector.level_coefficients(row) for row in with_a_zero])
        np.testing.assert_array_equal(_DividingByItsVector.level_coefficients_of_rows(with_a_zero),
                                      expected)
    assert np.isinf(expected[-1]).all()
