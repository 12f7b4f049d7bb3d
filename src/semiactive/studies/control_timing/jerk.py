"""Part 3 of the control-timing study, "jerk-free switching": hysteresis, a rate limit of the
demand and the valve's own lag (``MECHANISMS``), as the trade-off of peak body jerk against
comfort gain over passive, all at the one step ``settings.dt``."""

from __future__ import annotations

import time
from dataclasses import dataclass, replace

import numpy as np

from ... import dampers
from ...control.measurements import MEASUREMENT_NAMES
from .common import Finding, PassiveReference, _pooled, _ride, gain_percent
from .settings import LAW_CLASSES, TimingSettings

MECHANISMS = ("hysteresis", "rate_limit", "valve_lag")
"""Jerk-reduction mechanisms of ``JerkStudy``."""
MECHANISM_UNITS = {"hysteresis": "x RMS of the switching function", "rate_limit": "1/s",
                   "valve_lag": "s"}
"""Unit of each mechanism's parameter."""


@dataclass(frozen=True)
class MechanismSweep:
    """One jerk-reduction mechanism of one law over its parameter values, at the study's dt.

    law : str - law name [-]
    mechanism : str - "hysteresis", "rate_limit" or "valve_lag" [-]
    values : ndarray (K,) - the mechanism's parameter in ``MECHANISM_UNITS[mechanism]`` [-]
    settings : ndarray (K,) - the value given to the component: hysteresis in the unit of the
        law's switching function, the rate limit [1/s], the valve time constant [s]
    a_w : ndarray (K, S) - Wk-weighted RMS body acceleration, pooled over seeds [m/s^2]
    tyre_load_ratio : ndarray (K, S) - sigma(F_dyn) / F_stat, pooled [-]
    jerk_peak : ndarray (K, S) - peak |body jerk| over the seeds [m/s^3]
    jerk_rms : ndarray (K, S) - RMS body jerk, pooled [m/s^3]
    """

    law: str
    mechanism: str
    values: np.ndarray
    settings: np.ndarray
    a_w: np.ndarray
    tyre_load_ratio: np.ndarray
    jerk_peak: np.ndarray
    jerk_rms: np.ndarray


@dataclass(frozen=True)
class DtCheck:
    """Peak jerk at the study's step and at half of it: the free law's grows as 1 / dt, a
    blended or lagged switch's does not.

    law : str - law name [-]
    dt : ndarray (2,) - the two steps [s]
    rate_limit : float - rate limit of the blended run [1/s]
    time_constant : float - valve lag of the lagged run [s]
    jerk_peak : ndarray (3, 2, S) - free, rate-limited, lagged x step x speed [m/s^3]
    """

    law: str
    dt: np.ndarray
    rate_limit: float
    time_constant: float
    jerk_peak: np.ndarray

    def ratio(self) -> np.ndarray:
        """Peak jerk at dt / 2 over peak jerk at dt, (3, S) (free, rate-limited, lagged) [-]."""
        return self.jerk_peak[:, 1] / self.jerk_peak[:, 0]


@dataclass(frozen=True)
class JerkStudy:
    """Jerk against comfort for the jerk laws, each free (TwoState, instant switching) and
    with each mechanism, at one step ``dt``.

    laws : tuple of str (J,) - law names [-]
    dt : float - the step of every run (the jerk is a difference over it) [s]
    switching_rms : ndarray (J,) - RMS of each law's switching function in its free run
        (ideal sensing), the scale of the hysteresis bands [``switching_units``]
    switching_units : tuple of str (J,) - units of the switching functions [-]
    free : dict - "a_w", "tyre_load_ratio", "jerk_peak", "jerk_rms": (J, S) each, units as in
        ``MechanismSweep`` [-]
    sweeps : tuple of MechanismSweep - one per (law, mechanism) [-]
    passive : PassiveReference - the passive reference [-]
    dt_check : DtCheck - peak jerk at dt and dt / 2 [-]
    elapsed : float - wall time [s]
    """

    laws: tuple
    dt: float
    switching_rms: np.ndarray
    switching_units: tuple
    free: dict
    sweeps: tuple
    passive: PassiveReference
    dt_check: DtCheck
    elapsed: float

    def sweep(self, law: str, mechanism: str) -> MechanismSweep:
        """The sweep of one law and mechanism."""
        for sweep in self.sweeps:
            if (sweep.law, sweep.mechanism) == (law, mechanism):
                return sweep
        raise KeyError(f"no sweep {law!r}, {mechanism!r}")

    def gain_percent(self, a_w) -> np.ndarray:
        """Comfort gain over passive of a_w values (..., S) [%]."""
        return gain_percent(a_w, self.passive.a_w)


def switching_rms(law, car, result, levels, max_samples=20_000) -> float:
    """RMS of a law's switching function over the kept histories of ``result`` (ideal
    measurements from the model's signals), every case, evaluated with the law's own compiled
    function on at most ``max_samples`` evenly strided samples [its switching unit].

    law : Controller - an on-off law [-]
    car : QuarterCar - the car of the run (scalar fields) [-]
    result : Result - holds the histories ``measurement_signals(law)`` [-]
    levels : (float, float) - the damper's soft and firm levels [N s/m]
    """
    signals = measurement_signals(law)
    histories = {name: result[name] for name in signals}
    if "tyre_deflection" in law.reads:
        histories["tyre_deflection"] = (histories["wheel_displacement"]
                                        - histories["road_displacement"])
    cases, samples = result[signals[0]].shape
    stride = max(1, (cases * samples) // max_samples)
    m = np.zeros(len(MEASUREMENT_NAMES))
    m[MEASUREMENT_NAMES.index("soft_level")], m[MEASUREMENT_NAMES.index("firm_level")] = levels
    p = law.parameters(car)
    rule = type(law).switching
    used = [(MEASUREMENT_NAMES.index(name), histories[name].ravel()) for name in law.reads]
    values = []
    for k in range(0, cases * samples, stride):
        for index, history in used:
            m[index] = history[k]
        values.append(rule(m, p))
    return float(np.sqrt(np.mean(np.square(values))))


def measurement_signals(law) -> list[str]:
    """Signals of a run that give a law's measurements with ideal sensing [-]."""
    out = []
    for name in law.reads:
        out += (["wheel_displacement", "road_displacement"] if name == "tyre_deflection"
                else [name])
    return out


def _sweep(law, mechanism, values, given, pooled) -> MechanismSweep:
    """A MechanismSweep from one pooled dict per value, or one pooled dict of a batch whose
    first axis is the values."""
    if isinstance(pooled, dict):
        return MechanismSweep(law, mechanism, values, given, *(
            pooled[key] for key in ("a_w", "tyre_load_ratio", "jerk_peak", "jerk_rms")))
    return _sweep(law, mechanism, values, given,
                  {key: np.array([p[key] for p in pooled]) for key in pooled[0]})


def run_jerk(settings: TimingSettings, car, passive: PassiveReference) -> JerkStudy:
    """Free, hysteresis, rate-limited (Continuous damper) and lagged (one TwoState batch over
    the time constants) runs of each jerk law, plus the dt check of the first law
    [see ``JerkStudy``]."""
    start = time.perf_counter()
    two_state = dampers.TwoState(c_min=settings.c_min, c_max=settings.c_max)
    continuous = dampers.Continuous(c_min=settings.c_min, c_max=settings.c_max)
    taus = np.asarray(settings.valve_time_constants)
    rates = np.asarray(settings.rate_limits)
    fractions = np.asarray(settings.hysteresis_fractions)
    free, sweeps, scales = [], [], []
    for name in settings.jerk_laws:
        law = LAW_CLASSES[name]
        result = _ride(settings, car, two_state, law(), measurement_signals(law()))
        free.append(_pooled(result))
        scale = switching_rms(law(), car, result, (settings.c_min, settings.c_max))
        scales.append(scale)
        sweeps += [
            _sweep(name, "hysteresis", fractions, fractions * scale,
                   [_pooled(_ride(settings, car, two_state, law(hysteresis=h)))
                    for h in fractions * scale]),
            _sweep(name, "rate_limit", rates, rates,
                   [_pooled(_ride(settings, car, continuous, law(rate_limit=r)))
                    for r in rates]),
            _sweep(name, "valve_lag", taus, taus, _pooled(_ride(
                settings, car, replace(two_state, time_constant=taus[:, None, None]), law()))),
        ]
    first = LAW_CLASSES[settings.jerk_laws[0]]
    rate, tau = float(rates[rates.size // 2]), float(taus[taus.size // 2])
    steps = (settings.dt, settings.dt / 2)
    cases = ((two_state, first()), (continuous, first(rate_limit=rate)),
             (replace(two_state, time_constant=tau), first()))
    check = np.array([[_pooled(_ride(settings, car, damper, law, dt=dt))["jerk_peak"]
                       for dt in steps] for damper, law in cases])
    return JerkStudy(
        settings.jerk_laws, settings.dt, np.array(scales),
        tuple(LAW_CLASSES[name].switching_unit for name in settings.jerk_laws),
        {key: np.array([f[key] for f in free]) for key in free[0]}, tuple(sweeps), passive,
        DtCheck(first.__name__, np.array(steps), rate, tau, check),
        time.perf_counter() - start)


def jerk_findings(study: JerkStudy, kept_gain: float) -> list[Finding]:
    """The claims of the jerk study, judged on the runs: for each law and mechanism, the
    lowest peak jerk among the values that keep ``kept_gain`` of the free law's comfort gain
    at every speed; and the 1 / dt growth of the free law's peak jerk."""
    out = []
    for j, law in enumerate(study.laws):
        free_gain = study.gain_percent(study.free["a_w"][j])
        free_jerk = study.free["jerk_peak"][j]
        for mechanism in MECHANISMS:
            sweep = study.sweep(law, mechanism)
            kept = study.gain_percent(sweep.a_w) / free_gain  # (K, S)
            reduction = 1.0 - sweep.jerk_peak / free_jerk  # (K, S)
            keeps = np.all(kept >= kept_gain, axis=-1)
            unit = MECHANISM_UNITS[mechanism]
            if keeps.any():
                k = int(np.flatnonzero(keeps)[np.argmax(np.min(reduction[keeps], axis=-1))])
                holds = bool(np.min(reduction[k]) >= 0.5)
                evidence = (f"best value keeping {100 * kept_gain:.0f} %: {sweep.values[k]:g} "
                            f"{unit}, peak jerk {np.min(free_jerk):.0f}-{np.max(free_jerk):.0f}"
                            f" -> {np.min(sweep.jerk_peak[k]):.0f}-"
                            f"{np.max(sweep.jerk_peak[k]):.0f} m/s^3 "
                            f"({-100 * np.max(reduction[k]):+.0f} to "
                            f"{-100 * np.min(reduction[k]):+.0f} %), comfort gain "
                            f"{np.min(free_gain):.1f}-"
                            f"{np.max(free_gain):.1f} -> "
                            f"{np.min(study.gain_percent(sweep.a_w[k])):.1f}-"
                            f"{np.max(study.gain_percent(sweep.a_w[k])):.1f} %")
            else:
                k = int(np.argmax(np.min(kept, axis=-1)))
                holds = False
                evidence = (f"no value keeps {100 * kept_gain:.0f} % of the gain; the one that "
                            f"keeps most ({sweep.values[k]:g} {unit}) keeps "
                            f"{100 * np.min(kept[k]):.0f} % and changes the peak jerk by "
                            f"{-100 * np.max(reduction[k]):+.0f} to "
                            f"{-100 * np.min(reduction[k]):+.0f} %")
            passive = np.max(study.passive.jerk_peak)
            out.append(Finding(
                f"jerk_{law}_{mechanism}", "jerk",
                f"{mechanism.replace('_', ' ').capitalize()} halves the peak body jerk of "
                f"{law} while keeping {100 * kept_gain:.0f} % of its comfort gain over passive.",
                holds, evidence + f" (passive: up to {passive:.0f} m/s^3)."))
    ratio = study.dt_check.ratio()
    holds = bool(np.all(ratio[0] > 1.6) and np.all(np.abs(ratio[1:] - 1.0) < 0.1))
    out.append(Finding(
        "jerk_is_a_step_artefact", "jerk",
        "The peak jerk of an instantly switching damper is set by the step (it doubles when dt "
        "halves); a rate limit or a valve lag gives a peak jerk independent of the step.",
        holds,
        f"{study.dt_check.law}, dt {1e3 * study.dt_check.dt[0]:g} -> "
        f"{1e3 * study.dt_check.dt[1]:g} ms: peak jerk x{np.min(ratio[0]):.2f}-"
        f"{np.max(ratio[0]):.2f} free, x{np.min(ratio[1]):.2f}-{np.max(ratio[1]):.2f} with a "
        f"rate limit of {study.dt_check.rate_limit:g} 1/s, x{np.min(ratio[2]):.2f}-"
        f"{np.max(ratio[2]):.2f} with a {1e3 * study.dt_check.time_constant:g} ms valve lag."))
    return out
