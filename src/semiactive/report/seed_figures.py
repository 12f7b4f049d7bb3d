"""Figures of the seed study (matplotlib, Agg). Each function draws one figure from computed
results and saves it; none computes physics."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from ..plotting import PASSIVE as _PASSIVE  # noqa: E402
from ..plotting import SEMI as _SEMI  # noqa: E402
from ..plotting import passive_label  # noqa: E402
from ..plotting import save_figure as _save  # noqa: E402
from ..studies.goszczak2020 import CLAIMED_REDUCTION, per_cycle_peaks  # noqa: E402

SEMI = {**_SEMI, "label": "semi-active (seed law)"}


def _passive(coefficient):
    """The passive style with its label, for a damper of ``coefficient`` [N s/m]."""
    return {**_PASSIVE, "label": passive_label(coefficient)}


def fig05_switching_periods(passive_sine, frequency, path):
    """Seed Fig. 5: spring and damping terms of Eq. 2 under a sine, high-damping periods
    shaded (where the terms have opposite signs)."""
    t = passive_sine.time
    last = t >= t[-1] - 2.0 / frequency
    spring = passive_sine["spring_force"][0, last]
    damping_term = passive_sine["damper_force"][0, last]
    fig, ax = plt.subplots(figsize=(8, 3.6))
    ax.plot(t[last], spring, label="spring term k1 (y - x) [N]", color="tab:blue")
    ax.plot(t[last], damping_term, label="damping term c1 (y' - x') [N]", color="tab:orange")
    ax.fill_between(t[last], 0, 1, where=spring * damping_term < 0, color="tab:red",
                    alpha=0.15, transform=ax.get_xaxis_transform(),
                    label="opposite signs: damping high")
    ax.axhline(0, color="k", lw=0.5)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("force on the body [N]")
    ax.set_title(f"Terms of Eq. 2 in steady state, {frequency:g} Hz road sine")
    ax.legend(fontsize="small", loc="upper right")
    return _save(fig, path)


def fig06_inputs(chirp, step, chirp_time, step_time, path):
    """Seed Fig. 6: the two inputs."""
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 3.4))
    a.plot(chirp_time, chirp.displacement(chirp_time), color="k", lw=0.8)
    a.set_title("a) variable sinusoid, 0.1 m, 0.5 -> 2.5 Hz at 0.2 Hz/s")
    b.plot(step_time, step.displacement(step_time), color="k")
    b.set_title(f"b) step, {step.height:g} m at t = {step.time:g} s")
    for ax in (a, b):
        ax.set_xlabel("time [s]")
        ax.set_ylabel("road displacement [m]")
        ax.grid(alpha=0.3)
    return _save(fig, path)


def fig09_passive_response(passive_chirp, passive_step, passive_coefficient, path):
    """Seed Fig. 9 (classical damper): body displacement on the two inputs; the damper's
    ``passive_coefficient`` [N s/m] labels it."""
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 3.4))
    for ax, result, title in ((a, passive_chirp, "a) variable sinusoid"),
                              (b, passive_step, "b) step")):
        ax.plot(result.time, result["road_displacement"][0], color="0.7", lw=0.8,
                label="road")
        ax.plot(result.time, result["body_displacement"][0], **_passive(passive_coefficient))
        ax.set_title(title)
        ax.set_xlabel("time [s]")
        ax.set_ylabel("body displacement [m]")
        ax.grid(alpha=0.3)
        ax.legend(fontsize="small")
    return _save(fig, path)


def fig14_body_response(passive, semi, passive_coefficient, path):
    """Seed Fig. 14: body displacement and acceleration, passive vs semi-active."""
    fig, (a, b) = plt.subplots(2, 1, figsize=(10, 6), sharex=True)
    for ax, signal, label in ((a, "body_displacement", "a) body displacement [m]"),
                              (b, "body_acceleration", "b) body acceleration [m/s^2]")):
        ax.plot(passive.time, passive[signal][0], **_passive(passive_coefficient))
        ax.plot(semi.time, semi[signal][0], **SEMI)
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    a.legend(fontsize="small", loc="upper left")
    b.set_xlabel("time [s]")
    return _save(fig, path)


def fig15_control_system(semi, window, path):
    """Seed Fig. 15: relative displacement, relative velocity and damper state."""
    t = semi.time
    m = (t >= window[0]) & (t <= window[1])
    fig, ax = plt.subplots(figsize=(10, 3.8))
    ax.plot(t[m], semi["suspension_deflection"][0, m], color="k",
            label="relative displacement x - y [m]")
    ax.plot(t[m], semi["suspension_velocity"][0, m] / 10, color="k", ls=":",
            label="relative velocity x' - y' [m/s] / 10")
    ax.plot(t[m], 0.1 * semi["damping_demand"][0, m], color="tab:red", ls="--",
            label="damper firm (0.1) / soft (0)")
    ax.set_xlabel("time [s]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize="small", loc="upper right")
    ax.set_title("Firm exactly when relative displacement and velocity have opposite signs")
    return _save(fig, path)


def fig_claim_by_frequency(passive, semi, chirp, passive_coefficient, path):
    """Per-half-cycle peak body acceleration vs frequency, and its change with the claim line."""
    f, p = per_cycle_peaks(passive, chirp)
    _, s = per_cycle_peaks(semi, chirp)
    fig, (a, b) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    a.plot(f, p, "o-", ms=3, **_passive(passive_coefficient))
    a.plot(f, s, "o-", ms=3, **SEMI)
    a.set_ylabel("peak body acceleration\nper half cycle [m/s^2]")
    a.legend(fontsize="small")
    a.grid(alpha=0.3)
    change = 100 * (s / p - 1)
    b.plot(f, change, "o-", ms=3, color="tab:red")
    b.axhline(-100 * CLAIMED_REDUCTION, color="k", ls="--", lw=1, label="seed's claim: -20 %")
    b.axhline(0, color="k", lw=0.5)
    b.fill_between(f, change, -100 * CLAIMED_REDUCTION, where=change < -100 * CLAIMED_REDUCTION,
                   color="tab:green", alpha=0.2, label="claim holds")
    b.set_xlabel("instantaneous road frequency [Hz]")
    b.set_ylabel("semi-active vs passive [%]")
    b.legend(fontsize="small")
    b.grid(alpha=0.3)
    return _save(fig, path)
