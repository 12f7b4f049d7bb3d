"""Part 1 of the control-timing study, "the sensing and timing a car has": every law with
each sensing of ``SENSING_MODES``, run every step and at each controller period with its
computation delay, against the same law with ideal sensing every step."""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from ... import control
from ..._validation import check_choice
from .common import Finding, PassiveReference, _pooled, _ride, law_damper, percent_change
from .settings import LAW_CLASSES, TimingSettings

SENSING_MODES = ("ideal", "noise_free", "production")
"""Sensing axis of ``SensingTiming``: the model's exact values; the production sensors'
estimation without their noise; the production sensors (``sensing``)."""
MIN_GAIN = 0.01
"""Smallest relative a_w reduction over passive that counts as a comfort gain to keep [-]."""
SAME_AS_PASSIVE = 1e-6
"""Relative difference from passive below which a law's run counts as the passive one [-]."""


@dataclass(frozen=True)
class SensingTiming:
    """Each law with each sensing of ``SENSING_MODES``, every step and at each controller
    period.

    Axes: law (L) x sensing (3: ``SENSING_MODES``) x timing (P + 1: index 0 runs the law every
    step without delay, index i > 0 at ``periods[i - 1]`` with delay ``delays[i - 1]``) x speed.

    laws : tuple of str (L,) - law names [-]
    dampers : tuple of str (L,) - the damper each law drives, "TwoState" or "Continuous" [-]
    periods : ndarray (P,) - controller periods [s]
    delays : ndarray (P,) - computation delays [s]
    a_w : ndarray (L, 3, P + 1, S) - Wk-weighted RMS body acceleration, pooled over seeds
        [m/s^2]
    tyre_load_ratio : ndarray (L, 3, P + 1, S) - sigma(F_dyn) / F_stat, pooled [-]
    firm_share : ndarray (L,) - mean damping demand of the ideal run every step, all cases
        (1: always firm, the passive damper) [-]
    passive : PassiveReference - the passive reference on the same roads [-]
    elapsed : float - wall time of the runs [s]
    """

    laws: tuple
    dampers: tuple
    periods: np.ndarray
    delays: np.ndarray
    a_w: np.ndarray
    tyre_load_ratio: np.ndarray
    firm_share: np.ndarray
    passive: PassiveReference
    elapsed: float

    def cost_percent(self, name: str = "a_w") -> np.ndarray:
        """Change against the same law with ideal sensing every step, (L, 3, P + 1, S) [%]."""
        values = getattr(self, name)
        return percent_change(values, values[:, :1, :1])

    def vs_passive_percent(self, name: str = "a_w") -> np.ndarray:
        """Change against passive on the same roads, (L, 3, P + 1, S) [%]."""
        return percent_change(getattr(self, name), getattr(self.passive, name))

    @property
    def comfort_laws(self) -> np.ndarray:
        """(L,) True for the laws whose ideal run every step lowers a_w below passive by at
        least ``MIN_GAIN`` at every speed: those with a comfort gain to keep [-]."""
        return np.all(self.a_w[:, 0, 0] <= (1.0 - MIN_GAIN) * self.passive.a_w, axis=-1)

    @property
    def same_as_passive(self) -> np.ndarray:
        """(L,) True for the laws whose ideal run every step gives the passive a_w and tyre
        load ratio within ``SAME_AS_PASSIVE`` at every speed: with exact measurements they do
        not switch (in effect) [-]."""
        return np.all([np.all(np.abs(self.vs_passive_percent(name)[:, 0, 0]) < 100
                              * SAME_AS_PASSIVE, axis=-1)
                       for name in ("a_w", "tyre_load_ratio")], axis=0)

    def gain_kept(self) -> np.ndarray:
        """Share of the law's ideal comfort gain over passive kept, (a_w_passive - a_w) /
        (a_w_passive - a_w_ideal), (L, 3, P + 1, S); NaN for the laws that are not
        ``comfort_laws`` [-]."""
        gain = self.passive.a_w - self.a_w
        return gain / np.where(self.comfort_laws[:, None, None, None], gain[:, :1, :1], np.nan)


def sensing_of(mode: str, seed: int) -> control.Sensing:
    """The sensing of a ``SENSING_MODES`` entry; ``seed`` seeds the production noise [-]."""
    mode = check_choice("sensing_of", "mode", mode, SENSING_MODES)
    if mode == "ideal":
        return control.Sensing()
    if mode == "noise_free":
        return control.Sensing.production(deflection_noise=0.0, body_acceleration_noise=0.0,
                                          wheel_acceleration_noise=0.0)
    return control.Sensing.production(seed=seed)


def run_sensing_timing(settings: TimingSettings, car,
                       passive: PassiveReference) -> SensingTiming:
    """Every law of ``settings.laws`` with each sensing of ``SENSING_MODES``, every step and at
    each period with its delay, one batch (speeds x seeds) per run; the reference is ideal
    sensing every step [see ``SensingTiming``]."""
    start = time.perf_counter()
    timings = [{}] + [{"period": p, "delay": settings.delay(p)} for p in settings.periods]
    shape = (len(settings.laws), len(SENSING_MODES), len(timings), len(settings.speeds))
    a_w, tyre = np.empty(shape), np.empty(shape)
    kinds, firm = [], []
    for i, name in enumerate(settings.laws):
        for j, mode in enumerate(SENSING_MODES):
            sensing = sensing_of(mode, settings.sensor_seed)
            for k, timing in enumerate(timings):
                law = LAW_CLASSES[name](sensing=sensing, **timing)
                damper = law_damper(law, settings)
                reference = j == 0 and k == 0
                result = _ride(settings, car, damper, law,
                               ("damping_demand",) if reference else ())
                if reference:
                    firm.append(float(np.mean(result["damping_demand"])))
                pooled = _pooled(result)
                a_w[i, j, k], tyre[i, j, k] = pooled["a_w"], pooled["tyre_load_ratio"]
        kinds.append(type(damper).__name__)
    return SensingTiming(settings.laws, tuple(kinds), np.asarray(settings.periods),
                         np.asarray([settings.delay(p) for p in settings.periods]), a_w, tyre,
                         np.array(firm), passive, time.perf_counter() - start)


def _laws(names, mask):
    return ", ".join(n for n, m in zip(names, mask) if m) or "none"


def sensing_timing_findings(study: SensingTiming, kept_gain: float) -> list[Finding]:
    """The claims of the sensing and timing study, judged on the runs. Claims about keeping a
    comfort gain are judged on the ``comfort_laws`` only, claims about the period on the laws
    that are not ``same_as_passive``."""
    production = SENSING_MODES.index("production")
    noise_free = SENSING_MODES.index("noise_free")
    laws = np.array(study.laws)
    comfort = study.comfort_laws
    switching = ~study.same_as_passive
    kept = study.gain_kept()
    cost = study.cost_percent()
    vs_passive = study.vs_passive_percent()
    ms = ", ".join(f"{1e3 * p:g}" for p in study.periods)
    longest = f"{1e3 * study.periods[-1]:g} ms"
    out = [Finding(
        "laws_differ_from_passive", "sensing_timing",
        "Every law of the study switches, i.e. differs from the passive damper with ideal "
        "sensing.",
        bool(np.all(switching)),
        "firm share of the samples with ideal sensing every step: " + ", ".join(
            f"{law} {100 * f:.1f} %" for law, f in zip(laws, study.firm_share))
        + (f"; {_laws(laws, ~switching)} gives the passive a_w and tyre load within "
           f"{100 * SAME_AS_PASSIVE:g} %: with exact measurements it (almost) never asks for "
           "the soft setting, so it is the passive damper until the production estimates "
           "(whose suspension velocity is not exactly body minus wheel velocity) let it "
           "switch" if not np.all(switching) else "")
        + f". Laws without a comfort gain of at least {100 * MIN_GAIN:g} % over passive "
        f"(left out of the gain claims below): {_laws(laws, ~comfort)}.")]
    sensing_kept = np.min(kept[:, production, 0], axis=-1)
    out.append(Finding(
        "sensing_keeps_gain", "sensing_timing",
        f"Production sensing alone (law run every step) keeps at least {100 * kept_gain:.0f} % "
        "of each law's ideal comfort gain over passive.",
        bool(np.all(sensing_kept[comfort] >= kept_gain)),
        "; ".join(f"{law} keeps {100 * k:.0f} % (a_w {np.max(c):+.1f} % vs ideal)"
                  for law, k, c in zip(laws[comfort], sensing_kept[comfort],
                                       cost[comfort, production, 0])) + "."))
    total = study.a_w[:, production, 0] - study.a_w[:, 0, 0]  # (L, S)
    noise = study.a_w[:, production, 0] - study.a_w[:, noise_free, 0]
    material = comfort & np.all(total >= MIN_GAIN * study.a_w[:, 0, 0], axis=-1)
    share = np.max(noise / np.where(total > 0, total, np.nan), axis=-1)
    out.append(Finding(
        "noise_is_the_smaller_part", "sensing_timing",
        "Sensor noise is the smaller part of what production sensing costs (run every step); "
        "the larger part is the ECU's estimation (filtered derivative and leaky integration), "
        f"judged on the laws it costs at least {100 * MIN_GAIN:g} % of a_w.",
        bool(np.all(share[material] < 0.5)),
        (("noise share of the a_w cost: " + "; ".join(
            f"{law} {100 * q:.0f} % of {np.max(c):+.1f} %" for law, q, c in zip(
                laws[material], share[material], cost[material, production, 0])))
         if material.any() else "production sensing costs no law that much")
        + "; a_w vs ideal with noise-free estimation: " + ", ".join(
            f"{law} {np.max(c):+.1f} %" for law, c in zip(laws[comfort],
                                                          cost[comfort, noise_free, 0]))
        + " (highest over the speeds)."))
    first, last = cost[:, production, 1], cost[:, production, -1]
    rises = np.all(last > first, axis=-1)
    out.append(Finding(
        "period_costs_comfort", "sensing_timing",
        f"A longer controller period costs comfort: with production sensing, a_w at {longest} "
        f"is higher than at {1e3 * study.periods[0]:g} ms for every switching law at every "
        "speed.",
        bool(np.all(rises[switching])),
        "; ".join(f"{law} {np.min(a):+.1f}/{np.max(a):+.1f} % -> "
                  f"{np.min(b):+.1f}/{np.max(b):+.1f} %"
                  for law, a, b in zip(laws[switching], first[switching], last[switching]))
        + " (a_w vs the ideal law every step, lowest/highest over the speeds)"
        + (f"; it does not rise for {_laws(laws, switching & ~rises)}"
           if not np.all(rises[switching]) else "") + "."))
    tyre = study.cost_percent("tyre_load_ratio")[:, production, -1]
    worse = np.all(tyre > 0.0, axis=-1)
    out.append(Finding(
        "period_costs_road_holding", "sensing_timing",
        f"The sensing and timing a car has cost road holding too: with production sensing at "
        f"{longest} the dynamic tyre load ratio is higher than with ideal sensing every step, "
        "for every switching law.",
        bool(np.all(worse[switching])),
        "; ".join(f"{law} {np.min(t):+.1f}/{np.max(t):+.1f} %"
                  for law, t in zip(laws[switching], tyre[switching])) + "."))
    beats = np.all(vs_passive[:, production, 1:] < 0.0, axis=-1)  # (L, P)
    lost = [f"{law} from {1e3 * study.periods[int(np.argmin(b))]:g} ms"
            for law, b in zip(laws[comfort], beats[comfort]) if not b.all()]
    out.append(Finding(
        "beats_passive_with_car_timing", "sensing_timing",
        "Every law with a comfort gain stays more comfortable than passive (lower a_w at every "
        f"speed) with production sensing at every controller period ({ms} ms).",
        bool(np.all(beats[comfort])),
        ("all do" if not lost else "it loses that advantage: " + "; ".join(lost))
        + f". a_w vs passive at {longest}, production sensing: "
        + ", ".join(f"{law} {np.max(v):+.1f} %" for law, v
                    in zip(laws[comfort], vs_passive[comfort, production, -1]))
        + "; ideal sensing: " + ", ".join(f"{law} {np.max(v):+.1f} %" for law, v
                                          in zip(laws[comfort], vs_passive[comfort, 0, -1]))
        + " (highest over the speeds)."))
    budget = []
    for law, row in zip(laws[comfort], kept[comfort, production, 1:]):
        fits = np.all(row >= kept_gain, axis=-1)  # (P,)
        count = fits.size if fits.all() else int(np.argmin(fits))  # periods kept in a row
        budget.append((law, study.periods[count - 1] if count else None))
    out.append(Finding(
        "period_budget", "sensing_timing",
        f"Every law with a comfort gain keeps {100 * kept_gain:.0f} % of it with production "
        f"sensing up to the longest period of the study ({longest}).",
        all(b == study.periods[-1] for _, b in budget),
        "longest period keeping it at every speed (and at every shorter period): " + "; ".join(
            f"{law} {'none' if b is None else f'{1e3 * b:g} ms'}" for law, b in budget) + "."))
    return out
