"""The ride study of the seed: its Figs. 1-2 on an ISO 8608 road (the GAMT sweep, its
findings and verdicts on the seed's claimed ranges, the trade-off), its law against passive on
the ISO road and on a measured profile, its frequency response and the sensitivity to the
road's spatial band, all computed by one call, ``run_ride_study``, for the report to format
(``report.ride_section``)."""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from ..vehicle import QuarterCar
from . import frequency as freq
from . import ride
from .goszczak2020 import CLAIMED_REDUCTION
from .ride import RideSettings


@dataclass(frozen=True)
class RideStudy:
    """Everything the ride study computed.

    settings : RideSettings - what it ran with [-]
    car : QuarterCar - the seed's Table 1 car [-]
    gamt_c_max : float - GAMT of the passive damper [-]
    sweep : ride.GamtSweep - the passive car over GAMT and speed [-]
    findings : list of dict - per speed, the ranges and optima of WP1 and WP2 [-]
    claims : dict - verdicts on the seed's Fig. 2 ranges (``ride.seed_range_verdicts``) [-]
    comparison : ride.Comparison - passive vs the seed's law on the ISO road [-]
    tradeoff : list of dict - the seed's law against the passive curve, per speed [-]
    responses : dict - sine gains of passive, the seed's law and the analytic |H| [-]
    frequency : dict - ``frequency.seed_law_findings`` of the responses [-]
    measured : ride.MeasuredComparison or None - on the measured profile, if one is given [-]
    band : list of dict - the spatial band's effect on a_w and the tyre load [-]
    compute_seconds : float - wall time of the study [s]
    frequency_seconds : float - of which the frequency responses [s]
    """

    settings: RideSettings
    car: QuarterCar
    gamt_c_max: float
    sweep: object
    findings: list
    claims: dict
    comparison: object
    tradeoff: list
    responses: dict
    frequency: dict
    measured: object
    band: list
    compute_seconds: float
    frequency_seconds: float

    @property
    def iso_comfort_claim_holds(self) -> bool:
        """The seed's "more than 20 % lower" holds for a_w on the ISO road at every speed."""
        change = self.comparison.change_percent()["a_w"]
        return bool(np.all(change < -100.0 * CLAIMED_REDUCTION))

    @property
    def beyond_passive(self) -> bool:
        """No passive GAMT beats the seed's law in both WP1 and WP2, at any speed."""
        return all(not row["dominated_by"] for row in self.tradeoff)

    @property
    def more_comfortable_than_any_passive(self) -> bool:
        """The seed's law has a higher WP1 than every passive GAMT, at every speed."""
        return all(row["wp2_of_passive_at_same_wp1"] is None for row in self.tradeoff)


def run_ride_study(settings: RideSettings | None = None) -> RideStudy:
    """Run the ride study with ``settings`` (None: the defaults)."""
    settings = settings or RideSettings()
    start = time.perf_counter()
    car = ride.seed_car()
    sweep = ride.run_gamt_sweep(settings, car)
    findings = ride.sweep_findings(sweep)
    comparison = ride.run_iso_comparison(settings, car)
    frequency_start = time.perf_counter()
    responses = freq.seed_law_responses(
        car, settings.c_min, settings.c_max,
        freq.sine_frequencies(settings.frequency_min, settings.frequency_max,
                              settings.frequency_count),
        settings.sine_amplitudes, settle_time=settings.settle_time, window=settings.window,
        dt=settings.frequency_dt)
    frequency_seconds = time.perf_counter() - frequency_start
    measured = ride.run_measured(settings, car)
    band = ride.band_sensitivity(settings, car)
    return RideStudy(settings, car, ride.gamt_of_passive(car, settings.c_max), sweep, findings,
                     ride.seed_range_verdicts(findings), comparison,
                     ride.tradeoff(sweep, comparison), responses,
                     freq.seed_law_findings(responses), measured, band,
                     time.perf_counter() - start, frequency_seconds)
