"""What the three parts of the control-timing study share: the runs on the study's roads, the
metrics every run keeps, the passive reference, the changes relative to a reference, and the
``Finding`` each part's claims are judged into."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ... import control, dampers
from ...simulate import simulate
from .. import ride
from ..change import percent_change
from .settings import TimingSettings


@dataclass(frozen=True)
class Finding:
    """One claim of the study, judged from its runs.

    key : str - identifier, e.g. "sensing_keeps_gain" [-]
    part : str - the study it belongs to: "sensing_timing", "neutral" or "jerk" [-]
    claim : str - the statement tested [-]
    holds : bool - whether the runs support it [-]
    evidence : str - the numbers behind the verdict, from the study's results [-]
    """

    key: str
    part: str
    claim: str
    holds: bool
    evidence: str


def _ride(settings, car, damper, law, signals=(), dt=None):
    """One batch (damper batch axes..., speeds, seeds) on the study's roads, starting on the
    road; ``dt`` defaults to the study's step. Strict: a run that reports trouble raises."""
    speeds = np.asarray(settings.speeds)
    road = ride.iso_road(settings, speeds[:, None], settings.seed_values[None, :])
    return simulate(car, damper, law, road, duration=settings.duration,
                    dt=settings.dt if dt is None else dt, signals=list(signals),
                    initial_state="road", strict=True)


POOLED_KEYS = {"a_w": ride.COMPARISON_KEYS["a_w"],
               "tyre_load_ratio": ride.COMPARISON_KEYS["tyre_load_ratio"],
               "jerk_peak": ("body_jerk_peak", "m/s^3"), "jerk_rms": ("body_jerk_rms", "m/s^3")}
"""Metrics every run of the study keeps, pooled over the seeds by ``ride.pool_metrics``: name
-> (summary key, unit)."""


def _pooled(result) -> dict[str, np.ndarray]:
    """``POOLED_KEYS`` of a run pooled over its seeds (RMS values as RMS, the peak as the
    maximum), each of shape batch_shape[:-1] [their units]."""
    return ride.pool_metrics(result.summary, result.batch_shape, POOLED_KEYS)


def law_damper(law, settings: TimingSettings):
    """The damper a law drives in this study: TwoState for an on-off law, Continuous for a
    continuous one, both from c_min to c_max [N s/m]."""
    kind = dampers.TwoState if law.on_off else dampers.Continuous
    return kind(c_min=settings.c_min, c_max=settings.c_max)


def gain_percent(a_w, passive_a_w):
    """Comfort gain over passive, 100 (1 - a_w / a_w_passive) [%]; positive = better."""
    return -percent_change(a_w, passive_a_w)


@dataclass(frozen=True)
class PassiveReference:
    """The passive reference on the study's roads: linear c_max damper.

    speeds : ndarray (S,) - speeds [m/s]
    a_w : ndarray (S,) - Wk-weighted RMS body acceleration, pooled over seeds [m/s^2]
    tyre_load_ratio : ndarray (S,) - sigma(F_dyn) / F_stat, pooled [-]
    jerk_peak : ndarray (S,) - peak |body jerk| over the seeds [m/s^3]
    jerk_rms : ndarray (S,) - RMS body jerk, pooled [m/s^3]
    """

    speeds: np.ndarray
    a_w: np.ndarray
    tyre_load_ratio: np.ndarray
    jerk_peak: np.ndarray
    jerk_rms: np.ndarray


def run_passive(settings: TimingSettings, car) -> PassiveReference:
    """The passive Linear(c_max) car on the study's roads [see ``PassiveReference``]."""
    result = _ride(settings, car, dampers.Linear(settings.c_max), control.Passive())
    return PassiveReference(np.asarray(settings.speeds), **_pooled(result))
