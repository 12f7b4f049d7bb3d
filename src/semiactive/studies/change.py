"""The one passive-vs-controlled comparison: a metric's change against the passive run of the
same car and road, and its verdict. Every study and report part that compares a law with
passive uses these (``compare``, ``control_timing``, ``ride``, ``scenario``)."""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

EQUAL_WITHIN = 0.05
"""A change smaller than this is "equal": it is below the rounding of the report's one-decimal
percentages [%]."""


def percent_change(value, reference):
    """100 (value / reference - 1) [%] (arrays broadcast); NaN where the reference is 0."""
    value, reference = np.asarray(value, dtype=float), np.asarray(reference, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(reference != 0, 100.0 * (value / reference - 1.0), np.nan)


@dataclass(frozen=True)
class MetricChange:
    """One metric of a controlled run against the passive run, lower being better.

    metric : str - the metric's name [-]
    unit : str - its unit [-]
    passive : float - the passive run's value [unit]
    controlled : float - the controlled run's value [unit]
    change : float - 100 (controlled / passive - 1); NaN where passive is 0 [%]
    verdict : str - "better" (change < -EQUAL_WITHIN), "worse" (> EQUAL_WITHIN), "equal", or
        "undefined" (no finite change) [-]
    """

    metric: str
    unit: str
    passive: float
    controlled: float
    change: float
    verdict: str


def versus_passive(passive: Mapping, controlled: Mapping,
                   units: Mapping) -> tuple[MetricChange, ...]:
    """Every metric of ``units`` (name -> unit) of ``controlled`` against ``passive`` (name ->
    value, lower is better), in the order of ``units``."""
    out = []
    for name, unit in units.items():
        change = float(percent_change(controlled[name], passive[name]))
        verdict = ("undefined" if not math.isfinite(change) else "better"
                   if change < -EQUAL_WITHIN else "worse" if change > EQUAL_WITHIN else "equal")
        out.append(MetricChange(name, unit, float(passive[name]), float(controlled[name]),
                                change, verdict))
    return tuple(out)
