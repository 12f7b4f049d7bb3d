"""The seed study (Goszczak et al. 2020) with ideal dampers: its inputs, its law, its claim.

Computes everything the report shows; figures live in ``report.seed_figures`` and the HTML in
``semiactive.report``. Nothing here is tuned to make the seed's claim come out true: the
verdict is computed from the runs.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from .. import control, dampers, roads
from .._validation import check_number
from ..exceptions import ParameterError
from ..parameter_sets import load
from ..simulate import compile_ahead as start_compiling
from ..simulate import simulate
from .change import percent

SEED = load("goszczak2020")
"""The seed's cited parameter set: its car, passive damper (the firm level) and the soft level
of its two-state damper."""
CLAIMED_REDUCTION = 0.20
"""The seed's conclusion: 'more than 20 % advancement' in body acceleration amplitude."""


@dataclass(frozen=True)
class SeedSettings:
    """Settings of the seed study.

    c_min : float - soft damping of the semi-active damper, the seed's "almost zero" [N s/m]
    c_max : float - firm damping, the seed's passive damper [N s/m]
    dt : float - simulation step and control period [s]
    step_height : float - height of the step input (the seed does not state it) [m]
    step_time : float - time of the step [s]
    step_duration : float - simulated time for the step input [s]
    band_width : float - width of the frequency bands of the sweep in the table [Hz]
    sine_frequency : float - frequency of the sine used for the Fig. 5 illustration [Hz]
    """

    c_min: float = SEED.soft_damping
    c_max: float = SEED.damping
    dt: float = 5e-4
    step_height: float = 0.1
    step_time: float = 1.0
    step_duration: float = 5.0
    band_width: float = 0.25
    sine_frequency: float = 1.0

    def __post_init__(self):
        for name, value in asdict(self).items():
            rule = "non_negative" if name in ("c_min", "step_time") else "positive"
            object.__setattr__(self, name, check_number("SeedSettings", name, value, rule))
        if self.c_min > self.c_max:
            raise ParameterError(
                f"SeedSettings: `c_min`={self.c_min} N s/m exceeds `c_max`={self.c_max} N s/m; "
                "the soft damping must be below the firm one")


def _dampers(settings: SeedSettings):
    """(passive, semi-active) dampers of the seed's cases."""
    return (dampers.Linear(settings.c_max),
            dampers.TwoState(c_min=settings.c_min, c_max=settings.c_max))


def compile_ahead(settings: SeedSettings) -> None:
    """Start compiling the kernels of ``run_cases`` in worker processes
    (``simulate.compile_ahead``)."""
    passive_damper, semi_damper = _dampers(settings)
    for damper, law in ((passive_damper, control.Passive()),
                        (semi_damper, control.SignSwitching())):
        start_compiling(SEED.car, damper, law, roads.Chirp(), dt=settings.dt)


def run_cases(settings: SeedSettings) -> dict:
    """Run the seed's cases: passive and semi-active on the variable sinusoid, passive on the
    step, passive on a steady sine (Fig. 5). Returns a dict of Results and the components."""
    parameter_set = SEED
    car = parameter_set.car
    chirp = roads.Chirp()  # the seed's defaults: 0.1 m, 0.5 -> 2.5 Hz at 0.2 Hz/s
    step = roads.Step(height=settings.step_height, time=settings.step_time)
    passive_damper, semi_damper = _dampers(settings)
    sine = roads.Sine(amplitude=chirp.amplitude, frequency=settings.sine_frequency)
    dt = settings.dt
    return {
        "car": car, "parameter_set": parameter_set, "chirp": chirp, "step": step,
        "sine": sine,
        "passive_chirp": simulate(car, passive_damper, control.Passive(), chirp, dt=dt),
        "semi_chirp": simulate(car, semi_damper, control.SignSwitching(), chirp, dt=dt),
        "passive_step": simulate(car, passive_damper, control.Passive(), step,
                                 duration=settings.step_duration, dt=dt),
        "semi_step": simulate(car, semi_damper, control.SignSwitching(), step,
                              duration=settings.step_duration, dt=dt),
        "passive_sine": simulate(car, passive_damper, control.Passive(), sine,
                                 duration=round(12.0 / settings.sine_frequency / dt) * dt,
                                 dt=dt),
    }


def _window_metrics(passive, semi, mask):
    row = {}
    for signal in ("body_acceleration", "body_displacement"):
        p = passive[signal][0, mask]
        s = semi[signal][0, mask]
        for stat, fn in (("peak", lambda a: float(np.max(np.abs(a)))),
                         ("rms", lambda a: float(np.sqrt(np.mean(a * a))))):
            row[f"{signal}_{stat}_passive"] = fn(p)
            row[f"{signal}_{stat}_semi_active"] = fn(s)
            row[f"{signal}_{stat}_change_percent"] = percent(fn(s), fn(p))
    return row


def band_table(passive, semi, chirp: roads.Chirp, band_width: float) -> list[dict]:
    """Peak and RMS body acceleration and displacement, passive vs semi-active, for the whole
    record and per band of the sweep's instantaneous frequency (bands of ``band_width`` [Hz])."""
    time = passive.time
    frequency = chirp.frequency(time)
    rows = [{"band": "whole record", "f_low": float(chirp.start_frequency),
             "f_high": float(chirp.end_frequency),
             **_window_metrics(passive, semi, np.ones(time.size, bool))}]
    edges = np.arange(chirp.start_frequency, chirp.end_frequency + 1e-9, band_width)
    for low, high in zip(edges[:-1], edges[1:]):
        mask = (frequency >= low) & (frequency < high if high < edges[-1] else frequency <= high)
        rows.append({"band": f"{low:.2f}-{high:.2f} Hz", "f_low": float(low),
                     "f_high": float(high), **_window_metrics(passive, semi, mask)})
    return rows


def claim_verdict(rows: list[dict]) -> dict:
    """Does 'more than 20 % lower body acceleration amplitude' hold, overall and per band?"""
    key = "body_acceleration_peak_change_percent"
    whole, bands = rows[0], rows[1:]
    holds = [r["band"] for r in bands if r[key] < -100 * CLAIMED_REDUCTION]
    fails = [r["band"] for r in bands if r[key] >= -100 * CLAIMED_REDUCTION]
    return {"claim": "semi-active body acceleration amplitude more than 20 % below passive",
            "holds_for_whole_record": bool(whole[key] < -100 * CLAIMED_REDUCTION),
            "whole_record_change_percent": whole[key],
            "bands_where_it_holds": holds, "bands_where_it_fails": fails}


def per_cycle_peaks(result, chirp: roads.Chirp, signal="body_acceleration"):
    """Peak |signal| over each half period of the road, at the half period's mid frequency.
    Returns (frequency [Hz], peak [signal unit])."""
    time = result.time
    road = chirp.displacement(time)
    crossings = np.flatnonzero(np.diff(np.signbit(road)))
    values = np.abs(result[signal][0])
    peaks = [values[a:b].max() for a, b in zip(crossings[:-1], crossings[1:])]
    mid = 0.5 * (time[crossings[:-1]] + time[crossings[1:]])
    return chirp.frequency(mid), np.array(peaks)


def switching_share(semi) -> float:
    """Share of time the semi-active damper is firm [-]."""
    return float(np.mean(semi["damping_demand"][0]))


SENSITIVITY_FRACTIONS = (0.0, 0.01, 0.05, 0.1, 0.25)
"""Soft damping as fractions of c_max for the c_min sensitivity table [-]."""


def c_min_sensitivity(cases: dict, settings: SeedSettings) -> list[dict]:
    """The whole-record and top-band change of the peak (and whole-record RMS) body
    acceleration from passive for each soft damping ``SENSITIVITY_FRACTIONS`` x c_max, in
    one batch; ``cases`` from ``run_cases`` [%]."""
    c_min = np.array(SENSITIVITY_FRACTIONS) * settings.c_max
    semi = simulate(cases["car"], dampers.TwoState(c_min=c_min, c_max=settings.c_max),
                    control.SignSwitching(), cases["chirp"], dt=settings.dt,
                    signals=["body_acceleration", "body_displacement"])
    passive = cases["passive_chirp"]
    rows = []
    for i, value in enumerate(c_min):
        one = semi.case(i)
        table = band_table(passive, one, cases["chirp"], settings.band_width)
        rows.append({"c_min": float(value),
                     "whole_record_peak_change_percent":
                         table[0]["body_acceleration_peak_change_percent"],
                     "whole_record_rms_change_percent":
                         table[0]["body_acceleration_rms_change_percent"],
                     "top_band_peak_change_percent":
                         table[-1]["body_acceleration_peak_change_percent"]})
    return rows


def step_metrics(passive, semi) -> dict:
    """Peak and RMS body acceleration [m/s^2], peak displacement [m] and peak jerk [m/s^3] of
    the passive and semi-active step runs."""
    out = {}
    for name, result in (("passive", passive), ("semi_active", semi)):
        out[name] = {"body_acceleration_peak": float(result.summary["body_acceleration_peak"][0]),
                     "body_acceleration_rms": float(result.summary["body_acceleration_rms"][0]),
                     "body_displacement_peak": float(result.summary["body_displacement_peak"][0]),
                     "body_jerk_peak": float(result.summary["body_jerk_peak"][0])}
    return out
