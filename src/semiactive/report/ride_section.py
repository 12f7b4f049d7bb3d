"""Report section "Ride comfort and road holding on roads" (the seed's Figs. 1-2, its law on
random and measured roads, frequency responses): ``build(out_dir, settings)`` runs the studies,
draws the figures (PNG, names prefixed ``ride_``) and returns (HTML parts, metrics).

The figure functions draw computed results and never compute physics; the studies live in
``semiactive.studies.ride`` and ``semiactive.studies.frequency``.
"""

from __future__ import annotations

import math
import pathlib
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from .. import indicators
from ..plotting import save_figure
from ..studies import frequency as freq
from ..studies import ride
from ..studies.ride import KMH, RideSettings
from ..vehicle import undamped_natural_frequencies
from . import html, jsonable

__all__ = ["RideSettings", "build"]

SPEED_COLOURS = ("tab:blue", "tab:green", "tab:orange", "tab:red", "tab:purple", "tab:brown")
PASSIVE = {"color": "0.35", "lw": 1.0}
SEMI = {"color": "tab:red", "lw": 1.0}
LABELLED_GAMT = (0.05, 0.1, 0.2, 0.3, 0.5, 1.0)


def _colour(i):
    return SPEED_COLOURS[i % len(SPEED_COLOURS)]


# --- figures -------------------------------------------------------------------------------------


def fig_wp_vs_gamt(sweep, findings, gamt_c_max, path):
    """Seed Fig. 2: WP1 and WP2 against GAMT per speed, and the ranges where they agree."""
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
    a.text(gamt_c_max, a.get_ylim()[1], " c = 2200 N s/m", va="top", fontsize="small")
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


def fig_tradeoff(sweep, tradeoff, path):
    """Seed Fig. 1: comfort vs road holding of the passive damper over GAMT, with the seed's
    law as a point, one panel per speed."""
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
                label="passive c = 2200 N s/m")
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


# --- text helpers --------------------------------------------------------------------------------


def _g(value, digits=3):
    return f"{value:.{digits}g}"


def _ranges(ranges, digits=2):
    if not ranges:
        return "none"
    return ", ".join(f"{a:.{digits}f}-{b:.{digits}f}" for a, b in ranges)


def _hz(ranges):
    if not ranges:
        return "nowhere"
    return ", ".join(f"{a:.2g}-{b:.3g} Hz" if a != b else f"{a:.3g} Hz" for a, b in ranges)


def _frequency_findings(responses, settings):
    passive, semi = responses["passive"], responses["semi_active"]
    middle = passive.amplitude.size // 2
    f = passive.frequency
    out = {"frequency": f, "amplitudes": passive.amplitude,
           "passive_vs_analytic_max_deviation": {
               name: float(np.max(np.abs(passive.gains[name] / responses["analytic_firm"][name]
                                         - 1.0))) for name in freq.OUTPUTS},
           "semi_active_amplitude_spread": semi.amplitude_spread(),
           "passive_amplitude_spread": passive.amplitude_spread(),
           "periods_averaged_min": int(passive.periods.min())}
    for name in freq.OUTPUTS:
        ratio = semi.gains[name][middle] / passive.gains[name][middle]
        out[name] = {"gain_passive": passive.gains[name][middle],
                     "gain_semi_active": semi.gains[name][middle], "ratio": ratio,
                     "semi_active_better": freq.intervals(f, ratio < 1.0),
                     "semi_active_worse": freq.intervals(f, ratio > 1.0),
                     "best_ratio": float(ratio.min()),
                     "best_ratio_frequency": float(f[int(np.argmin(ratio))]),
                     "worst_ratio": float(ratio.max()),
                     "worst_ratio_frequency": float(f[int(np.argmax(ratio))])}
    return out


def _claim_text(noun, verb, claim, findings, spacing):
    """Verdict sentence on one of the seed's Fig. 2 ranges (a ``ride.seed_range_verdicts``
    entry)."""
    claimed, covered, word = claim["claimed"], claim["covered"], claim["verdict"]
    speeds = ", ".join(f"{r['speed_kmh']:.0f}" for r in findings)
    return (f"The seed's consistent {noun} of WP1 and WP2 for GAMT {claimed[0]:g}-{claimed[1]:g}"
            f" is {word.upper() if word != 'confirmed' else word}: they {verb} together for "
            f"GAMT {'; '.join(_ranges(r) for r in claim['together'])} at {speeds} km/h, "
            f"covering {100 * min(covered):.0f}" + (f"-{100 * max(covered):.0f}" if max(covered)
                                                    - min(covered) > 0.005 else "")
            + f" % of the claimed range (range ends are grid points, spacing {spacing:.3f}).")


def _sweep_parts(sweep, findings, claims, settings, car, gamt_c_max, rel, band):
    f_body = undamped_natural_frequencies(car.sprung_mass, car.unsprung_mass,
                                          car.spring_stiffness, car.tyre_stiffness)[0] / (2
                                                                                          * np.pi)
    spacing = float(settings.gamt[1] - settings.gamt[0])
    rise_text = _claim_text("growth", "rise", claims["rise"], findings, spacing)
    rise_text += (" Beyond it comfort falls while road holding still improves: the two "
                  f"conflict for GAMT {', '.join(_ranges(r['conflict']) for r in findings)}.")
    fall_text = _claim_text("fall", "fall", claims["fall"], findings, spacing)
    table_rows = [[f"{r['speed_kmh']:.0f}", f"{r['gamt_best_comfort']:.3f}",
                   f"{r['gamt_best_road_holding']:.3f}",
                   f"{r['gamt_best_unweighted_acceleration']:.3f}",
                   _ranges(r["rise_together"]), _ranges(r["fall_together"]),
                   _ranges(r["conflict"]), f"{_g(r['wp1_max'])} / {_g(r['wp2_max'])}",
                   (f"{100 * r['max_seed_spread_a_w']:.1f} / "
                   f"{100 * r['max_seed_spread_tyre']:.1f} %")] for r in findings]
    alt = [r["rise_together_unweighted"] for r in findings]
    speeds = ", ".join(f"{r['speed_kmh']:.0f}" for r in findings)
    short_of_claim = (", which still does not reach 0.25"
                      if all(a and a[0][1] < ride.SEED_CONSISTENT_RISE[1] for a in alt) else "")
    return [
        html.section("Seed Fig. 2 on an ISO 8608 road: WP1 and WP2 against GAMT"),
        html.paragraph(
            f"{indicators.REFERENCE_NOTE} Both are 'higher is better', as in the seed. GAMT is "
            "the seed's Eq. 1, c1 / (2 m1 w01) with w01 the lower natural frequency of the "
            f"UNDAMPED two-mass system (f01 = {f_body:.3f} Hz for the Table 1 car; not the "
            f"body damping ratio); the passive 2200 N s/m damper has GAMT {gamt_c_max:.3f}. "
            f"Road: ISO 8608 class {settings.road_class}, "
            f"{'geometric mean' if settings.bound == 'mean' else settings.bound + ' limit'} "
            f"level Gd(n0) = {settings.gd_n0 * 1e6:g}e-6 m^3 (n0 = 0.1 cycles/m, w = 2, "
            "spatial band 0.011-2.83 cycles/m), the seed's 'road of average quality'; "
            f"{settings.gamt_values} GAMT values from {settings.gamt_min:g} to "
            f"{settings.gamt_max:g}, speeds {', '.join(f'{v / KMH:.0f}' for v in sweep.speeds)}"
            f" km/h, {settings.seeds} road seeds of {settings.duration:g} s each, all "
            f"{sweep.a_w.size} cases in one batch ({sweep.elapsed:.1f} s). Indices are pooled "
            "over the seeds (RMS of the joined rides); the same seeds at every GAMT and speed "
            "make the curves smooth."),
        html.verdict(rise_text, holds=claims["rise"]["verdict"] == "confirmed"),
        html.verdict(fall_text, holds=claims["fall"]["verdict"] == "confirmed"),
        html.figure(rel["fig2"], "WP1 (comfort) and WP2 (road holding) of the passive Table 1 "
                    "car against GAMT, and the ranges where they rise together, fall together "
                    "or conflict, with the seed's claimed ranges (hatched)."),
        html.table(["speed [km/h]", "best GAMT, comfort (WP1)", ("best GAMT, road holding "
                    "(WP2)"), "best GAMT, unweighted RMS acc.", "rise together", "fall together",
                    "conflict", "max WP1 / max WP2", "seed spread a_w / tyre (max)"],
                   table_rows),
        html.paragraph(
            "The best comfort (a_w, Wk-weighted) needs about a third of the damping the best "
            "road holding needs, at every speed: the optimum GAMT hardly moves with speed because "
            "the road velocity input is white and only its level changes (sqrt(Gd v)). How wide "
            "the 'rise together' range is depends on the comfort index: with the unweighted RMS "
            "body acceleration instead of a_w (the seed does not say which [5] used), WP1 and "
            f"WP2 rise together for GAMT {'; '.join(_ranges(a) for a in alt)} at "
            f"{speeds} km/h{short_of_claim}. The seed spread column is the largest "
            "standard deviation over the seeds / mean of one case, over GAMT."),
        html.paragraph(
            "The road stops at 2.83 cycles/m (wavelengths down to 0.35 m), the usual band; "
            "ISO 8608:2016 suggests going up to 10 cycles/m. The tyre load sees those short "
            "waves directly: for the passive 2200 N s/m car the spectral integrals give a "
            "tyre-load RMS "
            + ", ".join(f"{100 * (1 - b['tyre_load_ratio_ratio']):.0f} %" for b in band)
            + " lower with the usual band than with 10 cycles/m at "
            + ", ".join(f"{b['speed_kmh']:.0f}" for b in band)
            + " km/h (a_w: " + ", ".join(f"{100 * (1 - b['a_w_ratio']):.1f} %" for b in band)
            + "), so WP2 is optimistic at low speed; a point-contact tyre on 10 cycles/m "
            "would overstate the tyre load instead (real tyres envelope short waves)."),
    ]


def _tradeoff_parts(tradeoff, rel):
    rows = []
    for r in tradeoff:
        dominates = _ranges(r["dominates"])
        dominated = _ranges(r["dominated_by"])
        rows.append([f"{r['speed_kmh']:.0f}", _g(r["passive_c_max_wp1"]),
                     _g(r["passive_c_max_wp2"]), _g(r["semi_active_wp1"]),
                     _g(r["semi_active_wp2"]),
                     (f"{100 * (r['semi_active_wp1'] / r['passive_c_max_wp1'] - 1):+.1f} % / "
                     f"{100 * (r['semi_active_wp2'] / r['passive_c_max_wp2'] - 1):+.1f} %"),
                     dominates, dominated])
    beyond = all(not r["dominated_by"] for r in tradeoff)
    best_comfort = all(r["wp2_of_passive_at_same_wp1"] is None for r in tradeoff)
    text = ("On the passive curve, comfort and road holding are in conflict only on the "
            "segment between the two optima (the Pareto front); below and above it, changing "
            "the damping improves or worsens both, so the seed's Fig. 1 holds for the front "
            "only. ")
    if beyond and best_comfort:
        text += ("The seed's law lies outside the passive curve at every speed: it is more "
                 "comfortable than ANY passive damping (higher WP1 than the passive comfort "
                 "optimum), and no passive GAMT beats it in both indicators; it pays in road "
                 "holding against the 2200 N s/m passive damper.")
    elif beyond:
        text += "No passive GAMT beats the seed's law in both indicators."
    else:
        text += "Some passive GAMT values beat the seed's law in both indicators (see table)."
    return [
        html.section("Seed Fig. 1: the comfort / road-holding trade-off"),
        html.verdict(text, holds=beyond),
        html.figure(rel["fig1"], "WP2 against WP1: the passive car over GAMT (labels), the "
                    "passive 2200 N s/m damper (square) and the seed's law on a TwoState damper "
                    "(star), per speed, on the same roads."),
        html.table(["speed [km/h]", "passive WP1 [s^2/m]", "passive WP2 [-]",
                    "semi-active WP1", "semi-active WP2", "change WP1 / WP2",
                    "passive GAMT it beats in both", "passive GAMT beating it in both"],
                   rows),
    ]


METRIC_LABELS = {"a_w": "a_w [m/s^2]", "vdv": "VDV [m/s^1.75]",
                 "body_acceleration_peak": "peak body acc. [m/s^2]",
                 "tyre_load_ratio": "sigma(F_dyn)/F_stat [-]",
                 "lift_off_share": "lift-off share [%]", "travel_rms": "travel RMS [mm]",
                 "travel_peak": "travel peak [mm]"}


def _metric_cell(name, value):
    if name == "lift_off_share":
        return f"{100 * value:.3f}"
    if name.startswith("travel"):
        return f"{1000 * value:.1f}"
    return _g(value)


def _comparison_parts(comparison, settings, rel):
    change = comparison.change_percent()
    header = ["speed [km/h]"]
    for name in ride.COMPARISON_KEYS:
        header += [f"{METRIC_LABELS[name]} passive", "semi-active", "change"]
    rows, classes = [], []
    for s, speed in enumerate(comparison.speeds):
        row, css = [f"{speed / KMH:.0f}"], [""]
        for name in ride.COMPARISON_KEYS:
            p, q, c = comparison.passive[name][s], comparison.semi_active[name][s], change[name][s]
            row += [_metric_cell(name, p), _metric_cell(name, q),
                    "-" if not math.isfinite(c) else f"{c:+.1f} %"]
            css += ["", "", "" if not math.isfinite(c) else ("good" if c < 0 else "bad")]
        rows.append(row)
        classes.append(css)
    a_w = change["a_w"]
    peak = change["body_acceleration_peak"]
    tyre = change["tyre_load_ratio"]
    travel = change["travel_rms"]
    holds = bool(np.all(a_w < -20.0))
    text = (f"On the ISO class {settings.road_class} road the seed's law lowers a_w by "
            f"{-a_w.max():.1f}-{-a_w.min():.1f} % and VDV by {-change['vdv'].max():.1f}-"
            f"{-change['vdv'].min():.1f} % at the four speeds, so its '>20 % comfort advance' "
            f"{'holds' if holds else 'does not hold'} for a_w on this synthetic road; the peak "
            f"body acceleration (the seed's measure) drops only {-peak.max():.1f}-"
            f"{-peak.min():.1f} %. The price: the dynamic tyre load rises by {tyre.min():.0f}-"
            f"{tyre.max():.0f} % and the RMS suspension travel by {travel.min():.0f}-"
            f"{travel.max():.0f} %. This is a synthetic ISO road, not the scanned real road of "
            "the seed's further work.")
    return [
        html.section("The seed's law on an ISO 8608 road"),
        html.verdict(text, holds=holds),
        html.figure(rel["iso"], "Semi-active vs passive change per metric and speed, and the "
                    "body acceleration and tyre load over the last 2 s of one run."),
        html.table(header, rows, classes),
        html.paragraph(
            f"Passive: linear {settings.c_max:g} N s/m. Semi-active: TwoState damper, "
            f"c_min = {settings.c_min:g} N s/m ({100 * settings.c_min / settings.c_max:.0f} % "
            f"of c_max), switched every step by the seed's law (firm when z_def dz_def/dt < 0). "
            "Same roads, speeds and seeds as the GAMT sweep. Pooled over seeds: a_w, tyre-load "
            "ratio and travel RMS as RMS, VDV as the fourth-power mean, peaks as maxima, lift-off "
            "share as the mean. The tyre model is linear and keeps contact: the lift-off share "
            "counts samples where the total tyre load would be <= 0 (the linear model is no "
            "longer valid there)."),
    ]


def _frequency_parts(found, responses, settings, rel, car):
    f_body, f_wheel = np.asarray(car.natural_frequencies(), dtype=float)
    acc, tyre, travel = (found[name] for name in freq.OUTPUTS)
    deviation = max(found["passive_vs_analytic_max_deviation"].values())
    spread = max(found["semi_active_amplitude_spread"].values())
    amplitudes = ", ".join(f"{1000 * a:g}" for a in found["amplitudes"])
    text = ("At the grid frequencies, the seed's law lowers the body acceleration gain "
            f"{_hz(acc['semi_active_better'])}"
            f" (best x{acc['best_ratio']:.2f} at {acc['best_ratio_frequency']:.2g} Hz) and "
            f"raises it {_hz(acc['semi_active_worse'])} (worst x{acc['worst_ratio']:.2f} at "
            f"{acc['worst_ratio_frequency']:.2g} Hz; the undamped modes are at "
            f"{f_body:.2f} and {f_wheel:.1f} Hz). The dynamic tyre "
            f"load is lower {_hz(tyre['semi_active_better'])} and higher "
            f"{_hz(tyre['semi_active_worse'])} (worst x{tyre['worst_ratio']:.2f} at "
            f"{tyre['worst_ratio_frequency']:.3g} Hz); the suspension travel is lower only "
            f"{_hz(travel['semi_active_better'])}.")
    return [
        html.section("Frequency response of the seed's law"),
        html.paragraph(
            f"Road sines of {settings.frequency_count} log-spaced frequencies from "
            f"{settings.frequency_min:g} to {settings.frequency_max:g} Hz and amplitudes "
            f"{amplitudes} mm, one batch per law; the car starts at rest and runs "
            f"{settings.settle_time:g} s to settle, then the gain is the RMS of the output over "
            f"the last whole road periods within {settings.window:g} s (at least "
            f"{found['periods_averaged_min']}) over the RMS of the road there, step "
            f"{settings.frequency_dt:g} s. The simulated passive gains match the analytic |H| "
            f"within {100 * deviation:.4f} % at every frequency. The semi-active gains differ "
            f"by at most {spread:.1e} (relative) between the amplitudes: the seed's on-off "
            "law is homogeneous (scaling the road leaves every switching instant unchanged), "
            "so one amplitude describes it, as for a linear system, but its 'gain' is not a "
            "transfer function (the response of a switching law is not a pure sine)."),
        html.verdict(text, holds=bool(acc["semi_active_better"])),
        html.figure(rel["freq"], "Steady-state gains to road sines: passive (simulated, "
                    "circles, on the analytic |H| line), the linear car at c_min (dotted) and the "
                    "seed's law (red); the last panel is the semi-active / passive ratio."),
    ]


def _measured_parts(measured, settings):
    if measured is None:
        return [
            html.section("The seed's law on a measured road profile"),
            html.paragraph(
                "No measured profile was given, so this section has no results: no scanned "
                "road ships with the project and none is synthesised in its place (the ISO "
                "road above is synthetic). To add one, run `semiactive paper --profile FILE` "
                "(or RideSettings(profile=FILE) in Python) with FILE a two-column CSV, "
                "header 'distance [m], height [mm]' (mm, cm, m or km; lines starting with # "
                "are comments), or an OpenCRG .crg file (needs pycrg); the profile is driven "
                f"over at {settings.profile_speed / KMH:.0f} km/h (profile_speed) with the "
                "passive and the semi-active damper, and the same metrics are reported."),
        ]
    change = measured.change_percent()
    rows = [[METRIC_LABELS[name], _metric_cell(name, measured.passive[name]),
             _metric_cell(name, measured.semi_active[name]),
             "-" if not math.isfinite(change[name]) else f"{change[name]:+.1f} %"]
            for name in ride.COMPARISON_KEYS]
    estimate = measured.class_estimate
    level = (f"its fitted ISO 8608 level is Gd(n0) = {estimate['gd_n0'] * 1e6:.3g}e-6 m^3 "
             f"(class {estimate['road_class']})" if estimate["road_class"]
             else f"no ISO 8608 class was fitted ({estimate['note']})")
    return [
        html.section("The seed's law on a measured road profile"),
        html.paragraph(
            f"Measured profile from the file {measured.path}: {measured.length:.1f} m driven "
            f"at {measured.speed / KMH:.0f} km/h ({measured.duration:.1f} s); {level}. "
            "Passive vs semi-active as on the ISO road."),
        html.table(["metric", "passive", "semi-active", "change"], rows),
    ]


def build(out_dir: pathlib.Path, settings: RideSettings | None = None) -> tuple[list[str], dict]:
    """Run the ride studies, write the ``ride_*.png`` figures into ``out_dir`` and return the
    HTML parts (for ``report.html.page``) and a JSON-serialisable metrics dict.

    out_dir : pathlib.Path - folder for the figures (created if missing) [-]
    settings : RideSettings or None - the study settings; None takes the defaults [-]
    """
    settings = settings or RideSettings()
    out = pathlib.Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    start = time.perf_counter()
    car = ride.seed_car()
    gamt_c_max = ride.gamt_of_passive(car, settings.c_max)
    sweep = ride.run_gamt_sweep(settings, car)
    findings = ride.sweep_findings(sweep)
    claims = ride.seed_range_verdicts(findings)
    comparison = ride.run_iso_comparison(settings, car)
    tradeoff = ride.tradeoff(sweep, comparison)
    frequency_start = time.perf_counter()
    responses = freq.seed_law_responses(
        car, settings.c_min, settings.c_max,
        freq.sine_frequencies(settings.frequency_min, settings.frequency_max,
                              settings.frequency_count),
        settings.sine_amplitudes, settle_time=settings.settle_time, window=settings.window,
        dt=settings.frequency_dt)
    frequency_seconds = time.perf_counter() - frequency_start
    found = _frequency_findings(responses, settings)
    measured = ride.run_measured(settings, car)
    compute_seconds = time.perf_counter() - start
    paths = {"fig2": fig_wp_vs_gamt(sweep, findings, gamt_c_max, out / "ride_fig2_wp_vs_gamt.png"),
             "fig1": fig_tradeoff(sweep, tradeoff, out / "ride_fig1_tradeoff.png"),
             "freq": fig_frequency_response(responses, out / "ride_frequency_response.png"),
             "iso": fig_iso_road(comparison, settings, out / "ride_iso_road.png")}
    rel = {key: pathlib.Path(path).name for key, path in paths.items()}
    elapsed = time.perf_counter() - start
    band = ride.band_sensitivity(settings, car)
    parts = (_sweep_parts(sweep, findings, claims, settings, car, gamt_c_max, rel, band)
             + _tradeoff_parts(tradeoff, rel)
             + _comparison_parts(comparison, settings, rel)
             + _frequency_parts(found, responses, settings, rel, car)
             + _measured_parts(measured, settings))
    parts.append(html.paragraph(
        f"Road runs: compiled engine, exact discretisation, step {settings.dt:g} s (the Wk "
        "weighting needs <= 5 ms; with the on-off law a_w at 1 ms is within 1 % of 0.25 ms, "
        "the sampled switching converging at first order). Ride section computed in "
        f"{compute_seconds:.1f} s (GAMT sweep {sweep.elapsed:.1f} s, "
        f"{sweep.case_steps / sweep.elapsed / 1e6:.0f} million case-steps/s; frequency "
        f"responses {frequency_seconds:.1f} s), figures included {elapsed:.1f} s."))
    change = comparison.change_percent()
    metrics = jsonable({
        "settings": settings.to_dict(),
        "definitions": {"wp1": "1 / a_w [s^2/m], a_w = ISO 2631-1 Wk-weighted RMS body "
                               "acceleration", "wp2": "1 / (sigma(F_dyn) / F_stat) [-]",
                        "note": indicators.REFERENCE_NOTE,
                        "gamt": "c1 / (2 m1 w01), w01 = lower natural frequency of the "
                                "undamped two-mass system"},
        "road": {"road_class": settings.road_class, "bound": settings.bound,
                 "gd_n0": settings.gd_n0},
        "gamt_of_c_max": gamt_c_max,
        "gamt_sweep": {"gamt": sweep.gamt, "speeds": sweep.speeds,
                       "wp1": sweep.wp().wp1, "wp2": sweep.wp().wp2,
                       "a_w": sweep.pooled("a_w"),
                       "tyre_load_ratio": sweep.pooled("tyre_load_ratio"),
                       "travel_rms": sweep.pooled("travel_rms"),
                       "elapsed_seconds": sweep.elapsed,
                       "case_steps_per_second": sweep.case_steps / sweep.elapsed,
                       "findings": findings,
                       "seed_ranges": claims},
        "band_sensitivity": band,
        "tradeoff": tradeoff,
        "iso_road": {"speeds": comparison.speeds, "passive": comparison.passive,
                     "semi_active": comparison.semi_active, "change_percent": change},
        "frequency_response": found,
        "measured_profile": None if measured is None else {
            "path": measured.path, "speed": measured.speed, "length": measured.length,
            "duration": measured.duration, "passive": measured.passive,
            "semi_active": measured.semi_active, "change_percent": measured.change_percent(),
            "class_estimate": measured.class_estimate},
        "files": {key: str(path) for key, path in paths.items()},
        "compute_seconds": compute_seconds, "elapsed_seconds": elapsed,
    })
    return parts, metrics
