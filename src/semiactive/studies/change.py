"""The one passive-vs-controlled comparison: a metric's change against the passive run of the
same car and road (``percent_change``, used by every study: ``compare``, ``control_timing``,
``ride``, ``hydraulic_seed``, ``scenario``), and a metric's verdict (``versus_passive``, the
scenario study's). The compare study's table judges a law by the sign of its change over a
group of roads (``compare.Finding``), a stricter rule for a different question."""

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


def percent(value: float, reference: float) -> float:
    """``percent_change`` of one value, as a float [%]."""
    return float(percent_change(value, reference))


@dataclass(frozen=True)
class MetricChange:
    """One metric of a controlled run against the passive run, lower being better.

    metric : str - the metric's name [-]
    unit : str - its unit [-]
    passive : float - the passive run's value [unit]
    controlled : float - the controlled run's value [unit]
    change : float - 100 (controlled / passive - 1); NaN where passive is 0 [%]
    verdict : str - "better" (change < -EQUAL_WITHIN), "worse" (> EQUAL_WITHIN) or "equal";
        where passive is 0 (no lift-off, say) the change is NaN and the verdict follows the
        sign of the controlled value ("equal" when it is 0 too); "undefined" where a value is
        not finite [-]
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
        if not (math.isfinite(controlled[name]) and math.isfinite(passive[name])):
            verdict = "undefined"
        elif passive[name] == 0:
            verdict = ("worse" if controlled[name] > 0 else "better" if controlled[name] < 0
                       else "equal")
        else:
            verdict = ("better" if change < -EQUAL_WITHIN else "worse" if change > EQUAL_WITHIN
                       else "equal")
        out.append(MetricChange(name, unit, float(passive[name]), float(controlled[name]),
                                change, verdict))
    return tuple(out)
