"""The whole control-timing study: the three parts on one car and one passive reference, and
their findings."""

from __future__ import annotations

import time
from dataclasses import asdict, dataclass

from .. import ride
from .common import Finding, PassiveReference, run_passive
from .jerk import JerkStudy, jerk_findings, run_jerk
from .neutral import NeutralStudy, neutral_findings, run_neutral
from .sensing_timing import SensingTiming, run_sensing_timing, sensing_timing_findings
from .settings import TimingSettings


@dataclass(frozen=True)
class TimingStudy:
    """The three control-timing studies and their findings.

    settings : TimingSettings - the settings [-]
    car : QuarterCar - the car (the seed's Table 1; the neutral study loads it) [-]
    passive : PassiveReference - the passive car on the study's roads [-]
    sensing_timing : SensingTiming - item 1 [-]
    neutral : NeutralStudy - item 2 [-]
    jerk : JerkStudy - item 3 [-]
    findings : tuple of Finding - the judged claims of all three [-]
    elapsed : float - wall time of the whole study, compilation included [s]
    """

    settings: TimingSettings
    car: object
    passive: PassiveReference
    sensing_timing: SensingTiming
    neutral: NeutralStudy
    jerk: JerkStudy
    findings: tuple
    elapsed: float

    def to_dict(self) -> dict:
        """The whole study as nested dicts and numpy arrays, settings included
        (``report.jsonable`` turns it into plain JSON) [-]."""
        return asdict(self) | {"settings": self.settings.to_dict()}

    def finding(self, key: str) -> Finding:
        """The finding with this key."""
        for finding in self.findings:
            if finding.key == key:
                return finding
        raise KeyError(f"no finding {key!r}; available: "
                       f"{', '.join(f.key for f in self.findings)}")


def run_timing_study(settings: TimingSettings | None = None) -> TimingStudy:
    """Run the sensing and timing, neutral-position and jerk studies on the seed's Table 1 car
    and judge their claims.

    settings : TimingSettings or None - the study settings; None takes the defaults (about a
        minute of runs on two cores, plus the first compilation of each law's kernel) [-]
    """
    settings = settings or TimingSettings()
    start = time.perf_counter()
    car = ride.seed_car()
    passive = run_passive(settings, car)
    sensing = run_sensing_timing(settings, car, passive)
    neutral = run_neutral(settings, car)
    jerk = run_jerk(settings, car, passive)
    findings = (sensing_timing_findings(sensing, settings.kept_gain)
                + neutral_findings(neutral, settings.kept_gain)
                + jerk_findings(jerk, settings.kept_gain))
    return TimingStudy(settings, car, passive, sensing, neutral, jerk, tuple(findings),
                       time.perf_counter() - start)
