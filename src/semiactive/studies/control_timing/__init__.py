"""Control timing: what the sensing, the timing and the switching a car has cost each law.

Three studies on an ISO 8608 road (class C by default) with the seed's Table 1 car, each
relative to the passive car (linear c_max damper) driven over the same roads in the same study:

1. ``run_sensing_timing`` - "the sensing and timing a car has": every law with production
   sensing (``control.Sensing.production``: a ride-height sensor and two accelerometers with
   noise and the ECU's estimation) and a controller running every 1, 5, 10, 25 ms with a
   computation delay of one period, against the same law with ideal sensing every step;
   comfort a_w (ISO 2631-1 Wk) and the dynamic tyre load ratio.
2. ``run_neutral`` - "the neutral position" (the seed's proposal): a payload change moves the
   static deflection the seed's law is referenced to; how a stale calibration changes the
   switching (share of samples whose damping demand differs from the correctly calibrated
   law) and comfort, and how a calibration at a stop or a slow low-pass of the ride-height
   reading recovers it, and how fast.
3. ``run_jerk`` - "jerk-free switching" (the seed's further work): hysteresis, a rate limit of
   the demand (on a continuously variable damper, so that the demand can blend) and the valve's
   own lag, as the trade-off of peak body jerk against comfort gain over passive, for the seed's
   law and skyhook. The jerk is the backward difference of the body acceleration between
   samples: with an ideal damper the coefficient jumps within one step and the peak grows as
   1 / dt, so every jerk here is at the one step ``settings.dt`` (``JerkStudy.dt_check``
   measures the 1 / dt growth).

``run_timing_study(settings)`` runs all three and computes the findings (``Finding``: a claim,
whether it holds, the evidence). Compute only: the figures and HTML are in
``semiactive.report.timing_section``. Nothing is tuned to make a claim come out true.

Layout: ``settings`` (``TimingSettings``, ``LAW_CLASSES``), ``common`` (the shared runs, the
passive reference, ``Finding``), one module per part (``sensing_timing``, ``neutral``,
``jerk``) and ``study`` (``TimingStudy``, ``run_timing_study``); every public name is
importable from this package.
"""

from .common import (POOLED_KEYS, Finding, PassiveReference, gain_percent, law_damper,
                     percent_change, run_passive)
from .jerk import (MECHANISM_UNITS, MECHANISMS, DtCheck, JerkStudy, MechanismSweep,
                   jerk_findings, measurement_signals, run_jerk, switching_rms)
from .neutral import NeutralStudy, neutral_findings, recovery_time, run_neutral
from .sensing_timing import (MIN_GAIN, SAME_AS_PASSIVE, SENSING_MODES, SensingTiming,
                             run_sensing_timing, sensing_of, sensing_timing_findings)
from .settings import LAW_CLASSES, TimingSettings
from .study import TimingStudy, run_timing_study

__all__ = ["LAW_CLASSES", "TimingSettings", "Finding", "POOLED_KEYS", "PassiveReference",
           "run_passive", "law_damper", "percent_change", "gain_percent", "SENSING_MODES",
           "MIN_GAIN", "SAME_AS_PASSIVE", "SensingTiming", "sensing_of", "run_sensing_timing",
           "sensing_timing_findings", "NeutralStudy", "recovery_time", "run_neutral",
           "neutral_findings", "MECHANISMS", "MECHANISM_UNITS", "MechanismSweep", "DtCheck",
           "JerkStudy", "switching_rms", "measurement_signals", "run_jerk", "jerk_findings",
           "TimingStudy", "run_timing_study"]
