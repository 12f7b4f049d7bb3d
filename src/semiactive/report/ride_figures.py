"""Figures of the ride section (the seed's Figs. 1-2 on ISO roads, frequency responses, the
ISO road comparison): each draws what ``studies.ride`` and ``studies.frequency`` computed into
one PNG (the convention of ``semiactive.plotting``) and computes no physics."""

from __future__ import annotations

import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from ..plotting import PASSIVE, SEMI, passive_label, save_figure  # noqa: E402
from ..studies import frequency as freq  # noqa: E402
from ..studies import ride  # noqa: E402
from ..studies.ride import KMH  # noqa: E402

SPEED_COLOURS = ("tab:blue", "tab:green", "tab:orange", "tab:red", "tab:purple", "tab:brown")
LABELLED_GAMT = (0.05, 0.1, 0.2, 0.3, 0.5, 1.0)


def _colour(i):
    return SPEED_COLOURS[i % len(SPEED_COLOURS)]


def fig_wp_vs_gamt(sweep, findings, gamt_c_max, c_max, path):
    """Seed Fig. 2: WP1 and WP2 against GAMT per speed, and the ranges where they agree; the
    passive damper ``c_max`` [N s/m] (GAMT ``gamt_c_max``) marked."""
    wp1, wp2 = sweep.wp()
    fig, (a, b, c) = plt.subplots(3, 1, figsize=(8, 8.2), sharex=True,
                                  gridspec_kw={"height_ratios": [3, 3, 1.6]})
    for s, speed in enumerate(sweep.speeds):
        label = f"{speed / KMH:.0f} km/h"
        a.plot(sweep.gamt, wp1[s], "o-", ms=2.5, color=_colour(s), label=label)
        b.plot(sweep.gamt, wp2[s], "o-", ms=2.5, color=_colour(s), label=label)
    a.set_ylabel("WP1 = 1 / a_w [s^2/m]\n(comfort)")
    b.set_ylabel("WP2 = F_stat / sigma(F_dyn) [-]\n(road holding)")
    for ax in (a, b):
        ax.axvline(gamt_c_max, color="k", ls="--", lw=0.8)
        ax.grid(alpha=0.3)
    a.text(gamt_c_max, a.get_ylim()[1], f" c = {c_max:g} N s/m", va="top", fontsize="small")
    a.legend(fontsize="small", title="speed", title_fontsize="small")
    rows = [("seed [5]", [ride.SEED_CONSISTENT_RISE], [ride.SEED_CONSISTENT_FALL], [])]
    rows += [(f"{r['speed_kmh']:.0f} km/h", r["rise_together"], r["fall_together"],
              r["conflict"]) for r in findings]
    for y, (name, rise, fall, conflict) in enumerate(reversed(rows)):
        for ranges, colour in ((rise, "tab:green"), (fall, "tab:red"), (conflict, "0.75")):
            for low, high in ranges:
                c.barh(y, high - low, left=low, height=0.6, color=colour,
                       hatch="//" if name.startswith("seed") else None, alpha=0.6)
    c.set_yticks(range(len(rows)), [r[0] for r in reversed(rows)], fontsize="small")
    c.set_xlabel("relative damping GAMT = c1 / (2 m1 w01) [-]")
    c.set_title("green: WP1 and WP2 rise together, red: fall together, grey: conflict "
                "(hatched: the seed's claim)", fontsize="small")
    return save_figure(fig, path)


def fig_tradeoff(sweep, tradeoff, c_max, path):
    """Seed Fig. 1: comfort vs road holding of the passive damper over GAMT, with the passive
    damper ``c_max`` [N s/m] and the seed's law as points, one panel per speed."""
    wp1, wp2 = sweep.wp()
    n = len(sweep.speeds)
    cols = 2 if n > 1 else 1
    rows = math.ceil(n / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(9, 3.6 * rows), squeeze=False)
    for s, row in enumerate(tradeoff):
        ax = axes.flat[s]
        ax.plot(wp1[s], wp2[s], "-", color=_colour(s), lw=1.2, label="passive, GAMT 0.05-1")
        for g in LABELLED_GAMT:
            i = int(np.argmin(np.abs(sweep.gamt - g)))
            ax.plot(wp1[s, i], wp2[s, i], "o", ms=3, color=_colour(s))
            ax.annotate(f"{sweep.gamt[i]:.2f}", (wp1[s, i], wp2[s, i]), fontsize=7,
                        textcoords="offset points", xytext=(3, 3))
        ax.plot(row["passive_c_max_wp1"], row["passive_c_max_wp2"], "s", color="0.3",
                label=passive_label(c_max))
        ax.plot(row["semi_active_wp1"], row["semi_active_wp2"], "*", ms=12, color="k",
                label="semi-active, seed law")
        ax.set_title(f"{row['speed_kmh']:.0f} km/h", fontsize="medium")
        ax.set_xlabel("WP1 = 1 / a_w [s^2/m] (comfort, better ->)")
        ax.set_ylabel("WP2 [-] (road holding, better ^)")
        ax.grid(alpha=0.3)
        if s == 0:
            ax.legend(fontsize="x-small", loc="lower left")
    for ax in axes.flat[n:]:
        ax.set_visible(False)
    return save_figure(fig, path)


def fig_frequency_response(responses, path):
    """Sine gains over frequency: passive simulated vs analytic, semi-active simulated, and
    the semi-active / passive ratio."""
    passive, semi = responses["passive"], responses["semi_active"]
    f = passive.frequency
    middle = passive.amplitude.size // 2
    fig, axes = plt.subplots(2, 2, figsize=(10, 7.2))
    for ax, name in zip(axes.flat, freq.OUTPUTS):
        ax.loglog(f, responses["analytic_firm"][name], "-", color="0.35",
                  label="|H|, linear c_max (analytic)")
        ax.loglog(f, responses["analytic_soft"][name], ":", color="0.55",
                  label="|H|, linear c_min (analytic)")
        ax.loglog(f, passive.gains[name][middle], "o", ms=3, mfc="none", color="0.2",
                  label="passive, simulated")
        ax.loglog(f, semi.gains[name][middle], "o-", ms=2.5, **SEMI,
                  label="semi-active, seed law")
        ax.set_title(f"{freq.OUTPUT_LABELS[name]} [{freq.GAIN_UNITS[name]}]",
                     fontsize="medium")
        ax.set_xlabel("road frequency [Hz]")
        ax.grid(alpha=0.3, which="both")
    axes.flat[0].legend(fontsize="x-small")
    ratio_ax = axes.flat[3]
    for name, colour in zip(freq.OUTPUTS, ("tab:blue", "tab:orange", "tab:green")):
        ratio_ax.semilogx(f, semi.gains[name][middle] / passive.gains[name][middle], "o-",
                          ms=2.5, color=colour, label=freq.OUTPUT_LABELS[name])
    ratio_ax.axhline(1.0, color="k", lw=0.8)
    ratio_ax.set_yscale("log")
    ratio_ax.set_title("semi-active / passive gain (< 1: the seed's law is better)",
                       fontsize="medium")
    ratio_ax.set_xlabel("road frequency [Hz]")
    ratio_ax.grid(alpha=0.3, which="both")
    ratio_ax.legend(fontsize="x-small")
    return save_figure(fig, path)


def fig_iso_road(comparison, settings, path):
    """The seed's law vs passive on the ISO road: change per metric and speed, and a window of
    the body acceleration and tyre load (seed 1, the second speed)."""
    change = comparison.change_percent()
    names = [n for n in ride.COMPARISON_KEYS if n != "lift_off_share"]
    fig = plt.figure(figsize=(10, 7.5))
    grid = fig.add_gridspec(3, 1, height_ratios=[2.2, 1.4, 1.4])
    bars = fig.add_subplot(grid[0])
    width = 0.8 / len(comparison.speeds)
    x = np.arange(len(names))
    for s, speed in enumerate(comparison.speeds):
        bars.bar(x + (s - (len(comparison.speeds) - 1) / 2) * width,
                 [change[n][s] for n in names], width, color=_colour(s),
                 label=f"{speed / KMH:.0f} km/h")
    bars.axhline(0, color="k", lw=0.8)
    bars.axhline(-20, color="k", ls="--", lw=0.8)
    bars.set_xticks(x, [n.replace("_", " ") for n in names], fontsize="small")
    bars.set_ylabel("semi-active vs passive [%]")
    bars.set_title(f"ISO 8608 class {settings.road_class} road ({settings.bound}), "
                   f"{settings.seeds} seeds x {settings.duration:g} s per speed; dashed: -20 %",
                   fontsize="medium")
    bars.legend(fontsize="x-small", ncol=len(comparison.speeds))
    bars.grid(alpha=0.3, axis="y")
    s = min(1, len(comparison.speeds) - 1)
    t = comparison.time
    t_window = t >= t[-1] - 2.0
    for row, (signal, label) in enumerate((("body_acceleration", "body acceleration [m/s^2]"),
                                           ("tyre_force", "dynamic tyre load [N]"))):
        ax = fig.add_subplot(grid[row + 1])
        ax.plot(t[t_window], comparison.window["passive"][signal][s][t_window], **PASSIVE,
                label=f"passive c = {settings.c_max:g} N s/m")
        ax.plot(t[t_window], comparison.window["semi_active"][signal][s][t_window], **SEMI,
                label="semi-active, seed law")
        ax.set_ylabel(label, fontsize="small")
        ax.grid(alpha=0.3)
        if row == 0:
            ax.set_title(f"last 2 s at {comparison.speeds[s] / KMH:.0f} km/h, seed 1",
                         fontsize="medium")
            ax.legend(fontsize="x-small", loc="upper right")
        else:
            ax.set_xlabel("time [s]")
    return save_figure(fig, path)
