"""Part 2 of the control-timing study, "the neutral position": the seed's law on a loaded car
with a stale ride-height neutral, a calibration at a stop and a filtered neutral, against the
correctly calibrated law."""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, replace

import numpy as np

from ... import control, dampers, indicators, metrics
from .common import Finding, _pooled, _ride, percent_change
from .settings import TimingSettings


@dataclass(frozen=True)
class NeutralStudy:
    """The seed's law on the loaded car: a stale ride-height neutral, a calibration at a stop,
    and a filtered neutral for several time constants, against the correctly calibrated law.

    Variants (V): "stale" (``neutral_estimation="none"``), "at_stops", then one "filtered"
    per time constant.

    calibrated_sprung_mass : float - mass of the calibration [kg]
    loaded_sprung_mass : float - mass driven [kg]
    offset : float - neutral error of the stale calibration, ``stale_neutral_offset`` [m]
    deflection_rms : float - RMS suspension deflection of the calibrated run, pooled [m]
    variants : tuple of str (V,) - variant names [-]
    time_constants : ndarray (V,) - filter time constant, NaN for stale and at_stops [s]
    mismatch_share : ndarray (V,) - share of samples whose demand differs from the calibrated
        law's, whole runs, all cases [-]
    settled_mismatch_share : ndarray (V,) - the same from settle_multiple time constants on
        (the whole run for stale and at_stops) [-]
    window_time : ndarray (W,) - end of each mismatch window [s]
    window_mismatch : ndarray (V, W) - mismatch share per window, all cases [-]
    recovery_time : ndarray (2, V) - first window end where the mismatch has come 50 % (row
        0) and 90 % (row 1) of the way from the stale share (same window) to the variant's
        settled share (``recovery_time``); 0 where it never differs, NaN for stale and where
        there is nothing to recover or it never does [s]
    comparison_start : float - start of the settled comfort window [s]
    a_w : ndarray (V, S) - whole-run a_w, pooled over seeds [m/s^2]
    settled_a_w : ndarray (V, S) - a_w from comparison_start on [m/s^2]
    tyre_load_ratio : ndarray (V, S) - whole-run sigma(F_dyn) / F_stat [-]
    calibrated : dict - "a_w", "settled_a_w", "tyre_load_ratio" of the calibrated law, (S,)
    passive : dict - the same of the passive loaded car, (S,)
    demand_window : dict - "time" (n,) [s], "calibrated", "stale" (n,) demands [-] and
        "deflection" (n,) [m] of the first case over one mismatch window (for a figure)
    elapsed : float - wall time [s]
    """

    calibrated_sprung_mass: float
    loaded_sprung_mass: float
    offset: float
    deflection_rms: float
    variants: tuple
    time_constants: np.ndarray
    mismatch_share: np.ndarray
    settled_mismatch_share: np.ndarray
    window_time: np.ndarray
    window_mismatch: np.ndarray
    recovery_time: np.ndarray
    comparison_start: float
    a_w: np.ndarray
    settled_a_w: np.ndarray
    tyre_load_ratio: np.ndarray
    calibrated: dict
    passive: dict
    demand_window: dict
    elapsed: float

    def comfort_cost_percent(self, settled: bool = True) -> np.ndarray:
        """a_w of each variant against the calibrated law, (V, S) [%]."""
        key = "settled_a_w" if settled else "a_w"
        return percent_change(getattr(self, key), self.calibrated[key])

    def gain_kept(self, settled: bool = True) -> np.ndarray:
        """Share of the calibrated law's comfort gain over passive each variant keeps, (V, S)
        [-]."""
        key = "settled_a_w" if settled else "a_w"
        return ((self.passive[key] - getattr(self, key))
                / (self.passive[key] - self.calibrated[key]))


def _settled_a_w(result, start, shape):
    """Wk-weighted RMS body acceleration from ``start`` on (the filter runs from t = 0),
    pooled over the seeds, shape[:-1] [m/s^2]; needs the body_acceleration history."""
    weighted = metrics.weight(result["body_acceleration"], 1.0 / (result.time[1]
                                                                 - result.time[0]))
    values = np.sqrt(np.mean(weighted[:, result.time >= start] ** 2, axis=-1))
    return indicators.pooled_rms(values.reshape(shape), axis=-1)


def _windows(mask, time_, window):
    """Mean of a (cases, samples) boolean over consecutive windows of ``window`` seconds after
    the first sample, all cases: (end times (W,), shares (W,))."""
    dt = time_[1] - time_[0]
    n = int(round(window / dt))
    count = (mask.shape[1] - 1) // n
    shares = mask[:, 1:1 + count * n].reshape(mask.shape[0], count, n).mean(axis=(0, 2))
    return time_[n * np.arange(1, count + 1)], shares


def recovery_time(window_time, shares, stale_shares, settled, fraction):
    """End of the first window where the mismatch share has come ``fraction`` of the way from
    the stale calibration's share in the same window down to ``settled`` [s]; 0 if the share is
    0 in every window; NaN if it never does, or if the settled share is no lower than the
    stale one (nothing to recover).

    window_time : ndarray (W,) - end of each window [s]
    shares : ndarray (W,) - the variant's mismatch share per window [-]
    stale_shares : ndarray (W,) - the stale calibration's, same windows [-]
    settled : float - the variant's settled share [-]
    fraction : float - how far the recovery must have come, e.g. 0.9 [-]
    """
    if not np.any(shares > 0):
        return 0.0
    if settled >= np.mean(stale_shares):
        return math.nan
    threshold = settled + (1.0 - fraction) * (np.asarray(stale_shares) - settled)
    below = np.flatnonzero(shares <= threshold)
    return float(window_time[below[0]]) if below.size else math.nan


def run_neutral(settings: TimingSettings, car) -> NeutralStudy:
    """The seed's law (TwoState c_min/c_max, ideal sensors apart from the neutral) on the car
    loaded to ``loaded_sprung_mass`` with its neutral calibrated at ``calibrated_sprung_mass``
    [see ``NeutralStudy``]."""
    start = time.perf_counter()
    loaded = replace(car, sprung_mass=settings.loaded_sprung_mass)
    offset = control.stale_neutral_offset(loaded, settings.calibrated_sprung_mass)
    damper = dampers.TwoState(c_min=settings.c_min, c_max=settings.c_max)
    keep = ("damping_demand", "body_acceleration", "suspension_deflection")
    reference = _ride(settings, loaded, damper, control.SignSwitching(), keep)
    passive = _ride(settings, loaded, dampers.Linear(settings.c_max), control.Passive(),
                    ("body_acceleration",))
    shape = reference.batch_shape
    comparison_start = settings.settle_multiple * max(settings.neutral_time_constants)
    variants = [("stale", control.Sensing(neutral_offset=offset), math.nan),
                ("at_stops", control.Sensing(neutral_offset=offset,
                                             neutral_estimation="at_stops"), math.nan)]
    variants += [(f"filtered {tau:g} s", control.Sensing(
        neutral_offset=offset, neutral_estimation="filtered", neutral_time_constant=tau), tau)
        for tau in settings.neutral_time_constants]
    t = reference.time
    shares, settled_shares, windows, a_w, settled, tyre = [], [], [], [], [], []
    for name, sensing, tau in variants:
        result = _ride(settings, loaded, damper, control.SignSwitching(sensing=sensing),
                       keep[:2])
        mismatch = result["damping_demand"] != reference["damping_demand"]
        shares.append(mismatch.mean())
        since = 0.0 if math.isnan(tau) else settings.settle_multiple * tau
        settled_shares.append(mismatch[:, t >= since].mean())
        window_time, window = _windows(mismatch, t, settings.mismatch_window)
        windows.append(window)
        pooled = _pooled(result)
        a_w.append(pooled["a_w"])
        tyre.append(pooled["tyre_load_ratio"])
        settled.append(_settled_a_w(result, comparison_start, shape))
        if name == "stale":
            stale_demand = result["damping_demand"][0]
    recovery = np.array([[math.nan if name == "stale" else
                          recovery_time(window_time, w, windows[0], s, fraction)
                          for (name, _, _), w, s in zip(variants, windows, settled_shares)]
                         for fraction in (0.5, 0.9)])
    n = int(round(settings.mismatch_window / settings.dt))
    window_slice = slice(t.size - n, t.size)
    return NeutralStudy(
        settings.calibrated_sprung_mass, settings.loaded_sprung_mass, float(offset),
        float(np.sqrt(np.mean(reference["suspension_deflection"] ** 2))),
        tuple(v[0] for v in variants), np.array([v[2] for v in variants]), np.array(shares),
        np.array(settled_shares), window_time, np.array(windows), recovery, comparison_start,
        np.array(a_w), np.array(settled), np.array(tyre),
        *({"a_w": pooled["a_w"], "tyre_load_ratio": pooled["tyre_load_ratio"],
           "settled_a_w": _settled_a_w(result, comparison_start, shape)}
          for pooled, result in ((_pooled(reference), reference), (_pooled(passive), passive))),
        {"time": t[window_slice], "calibrated": reference["damping_demand"][0, window_slice],
         "stale": stale_demand[window_slice],
         "deflection": reference["suspension_deflection"][0, window_slice]},
        time.perf_counter() - start)


def neutral_findings(study: NeutralStudy, kept_gain: float) -> list[Finding]:
    """The claims of the neutral-position study, judged on the runs."""
    names = list(study.variants)
    stale, stops = names.index("stale"), names.index("at_stops")
    filtered = [i for i, tau in enumerate(study.time_constants) if np.isfinite(tau)]
    cost = study.comfort_cost_percent()
    kept = study.gain_kept()
    mm = 1e3 * study.offset
    out = [Finding(
        "stale_neutral_changes_switching", "neutral",
        f"A neutral calibrated at {study.calibrated_sprung_mass:g} kg and driven at "
        f"{study.loaded_sprung_mass:g} kg changes the seed law's switching (more than 5 % of "
        "the samples) and costs comfort.",
        bool(study.mismatch_share[stale] > 0.05 and np.all(cost[stale] > 0.0)),
        f"The sensor error is {mm:+.1f} mm ({abs(study.offset) / study.deflection_rms:.1f} x "
        f"the RMS deflection of {1e3 * study.deflection_rms:.1f} mm); "
        f"{100 * study.mismatch_share[stale]:.1f} % of the samples get the other damping; "
        f"a_w {np.min(cost[stale]):+.1f} to {np.max(cost[stale]):+.1f} % against the calibrated "
        f"law, which keeps {100 * np.min(kept[stale]):.0f}-{100 * np.max(kept[stale]):.0f} % "
        "of its gain over passive.")]
    out.append(Finding(
        "calibration_at_stop_recovers", "neutral",
        "A calibration at a stop (the seed's proposal) gives back the calibrated law exactly.",
        bool(study.mismatch_share[stops] == 0.0),
        f"{100 * study.mismatch_share[stops]:.3g} % of the samples differ; a_w "
        f"{np.max(np.abs(cost[stops])):.2g} % from the calibrated law. In the model the car "
        "stands exactly at its static position at the stop; a real calibration carries the "
        "sensor's noise and any unsettled motion."))
    if filtered:
        best = min(filtered, key=lambda i: float(np.max(cost[i])))
        slow = [i for i in filtered if study.settled_mismatch_share[i]
                < 0.5 * study.mismatch_share[stale]]
        out.append(Finding(
            "filtering_recovers", "neutral",
            f"A slowly filtered neutral recovers the switching (settled mismatch below half the "
            f"stale one) and at least {100 * kept_gain:.0f} % of the calibrated comfort gain.",
            bool(slow) and bool(np.all(kept[best] >= kept_gain)),
            "; ".join(
                f"tau {study.time_constants[i]:g} s: settled mismatch "
                f"{100 * study.settled_mismatch_share[i]:.1f} %, half-way after "
                f"{_seconds(study.recovery_time[0, i])}, 90 % after "
                f"{_seconds(study.recovery_time[1, i])}, settled a_w "
                f"{np.max(cost[i]):+.1f} % (gain kept {100 * np.min(kept[i]):.0f} %)"
                for i in filtered)
            + f" (stale: {100 * study.mismatch_share[stale]:.1f} %, a_w "
            f"{np.max(cost[stale]):+.1f} %; settled = after "
            f"{study.comparison_start:g} s for a_w)."))
    return out


def _seconds(value):
    return "never" if not np.isfinite(value) else f"{value:g} s"
