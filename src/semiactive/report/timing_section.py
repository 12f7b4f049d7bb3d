"""Report section "Control timing": sensing and timing, the neutral position, jerk-free switching.

``timing_section(study, out_dir)`` draws the figures of a ``studies.control_timing.TimingStudy``
(PNG files named ``timing_*.png`` in ``out_dir``) and returns the section as one HTML fragment
(``report.html`` snippets joined), to be placed in a page with ``report.html.page``. Formatting
only: every number in the prose comes from the study's results and every verdict from its
findings; nothing is simulated or judged here.
"""

from __future__ import annotations

import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from ..plotting import save_figure
from ..studies.control_timing import MECHANISM_UNITS, MECHANISMS, SENSING_MODES
from ..studies.ride import KMH
from . import html

__all__ = ["timing_section"]

LAW_COLOURS = ("tab:red", "tab:blue", "tab:green", "tab:orange", "tab:purple", "tab:brown",
               "tab:pink", "tab:olive", "tab:cyan", "0.4")
MECHANISM_STYLES = {"hysteresis": ("tab:purple", "o"), "rate_limit": ("tab:blue", "s"),
                    "valve_lag": ("tab:green", "^")}
IDEAL, PRODUCTION = SENSING_MODES.index("ideal"), SENSING_MODES.index("production")
SENSING_LABELS = {"ideal": "ideal", "noise_free": "production, no noise",
                  "production": "production"}
NEUTRAL_COLOURS = ("tab:red", "0.2", "tab:orange", "tab:blue", "tab:green", "tab:purple",
                   "tab:brown")


def _ms(seconds):
    return f"{1e3 * seconds:g} ms"


def _kmh(speeds):
    return ", ".join(f"{v / KMH:.0f}" for v in speeds)


def _pair(values, digits=1, signed=True):
    """Values over the speeds as 'a / b' (signed: changes in %)."""
    sign = "+" if signed else ""
    return " / ".join(f"{v:{sign}.{digits}f}" for v in np.atleast_1d(values))


def _unit(mechanism):
    return "ms" if mechanism == "valve_lag" else MECHANISM_UNITS[mechanism]


def _value(mechanism, value, unit=True):
    """A mechanism's parameter for reading: the valve lag in ms, others in their unit."""
    text = f"{1e3 * value:g}" if mechanism == "valve_lag" else f"{value:g}"
    return f"{text} {_unit(mechanism)}" if unit else text


def _timing_labels(sensing_timing):
    return ["every step"] + [_ms(p) for p in sensing_timing.periods]


def _finding(finding):
    word = "Holds" if finding.holds else "Does not hold"
    return html.verdict(f"{finding.claim} {word}: {finding.evidence}", holds=finding.holds)


def _findings(study, part):
    return [_finding(f) for f in study.findings if f.part == part]


# --- figures -------------------------------------------------------------------------------------


def fig_sensing_timing(study, path):
    """a_w and tyre load ratio against passive over the controller timing, per law (solid:
    production sensing, dashed: ideal), one column per speed."""
    st = study.sensing_timing
    labels = _timing_labels(st)
    x = np.arange(len(labels))
    speeds = study.passive.speeds
    fig, axes = plt.subplots(2, len(speeds), figsize=(5.2 * len(speeds), 7.4), squeeze=False,
                             sharex=True)
    for row, (name, label) in enumerate((("a_w", "a_w vs passive [%]"),
                                         ("tyre_load_ratio", "tyre load ratio vs passive [%]"))):
        change = st.vs_passive_percent(name)
        for s, speed in enumerate(speeds):
            ax = axes[row, s]
            for i, law in enumerate(st.laws):
                colour = LAW_COLOURS[i % len(LAW_COLOURS)]
                ax.plot(x, change[i, PRODUCTION, :, s], "o-", ms=3, color=colour, label=law)
                ax.plot(x, change[i, IDEAL, :, s], "o--", ms=2, lw=0.8, color=colour,
                        alpha=0.6)
            ax.axhline(0.0, color="k", lw=0.8)
            ax.grid(alpha=0.3)
            ax.set_ylabel(label)
            if row == 0:
                ax.set_title(f"{speed / KMH:.0f} km/h (solid: production sensing, dashed: "
                             "ideal)", fontsize="small")
            else:
                ax.set_xticks(x, labels, fontsize="small")
                ax.set_xlabel(f"controller period (delay {study.settings.delay_periods} "
                              "period)")
    axes[0, 0].legend(fontsize="x-small", ncol=2)
    return save_figure(fig, path)


def fig_neutral(neutral, speeds, path):
    """Switching mismatch over time per neutral variant, the demand of the calibrated and the
    stale law over one window, and the settled a_w of each variant against the calibrated
    law."""
    fig = plt.figure(figsize=(10, 7.6))
    grid = fig.add_gridspec(2, 2, height_ratios=[1.3, 1.0])
    ax = fig.add_subplot(grid[0, :])
    for i, name in enumerate(neutral.variants):
        ax.step(neutral.window_time, 100 * neutral.window_mismatch[i], where="post",
                color=NEUTRAL_COLOURS[i % len(NEUTRAL_COLOURS)], label=name)
    ax.set_ylabel("demand differs from the\ncalibrated law [% of samples]")
    ax.set_xlabel("time [s] (end of each window)")
    ax.set_title(f"neutral calibrated at {neutral.calibrated_sprung_mass:g} kg, car at "
                 f"{neutral.loaded_sprung_mass:g} kg: sensor error {1e3 * neutral.offset:+.1f} "
                 "mm", fontsize="medium")
    ax.grid(alpha=0.3)
    ax.legend(fontsize="x-small", ncol=3)
    window = neutral.demand_window
    ax = fig.add_subplot(grid[1, 0])
    ax.step(window["time"], window["calibrated"] + 0.04, where="post", color="0.2",
            label="calibrated (+0.04)")
    ax.step(window["time"], window["stale"] - 0.04, where="post", color="tab:red",
            label="stale (-0.04)")
    twin = ax.twinx()
    twin.plot(window["time"], 1e3 * window["deflection"], color="tab:blue", lw=0.8)
    twin.axhline(-1e3 * neutral.offset, color="tab:blue", ls=":", lw=0.8)
    twin.set_ylabel("deflection [mm] (dotted: the stale zero)", color="tab:blue",
                    fontsize="small")
    ax.set_ylabel("damping demand [-]")
    ax.set_xlabel("time [s]")
    ax.legend(fontsize="x-small", loc="upper left")
    ax = fig.add_subplot(grid[1, 1])
    cost = neutral.comfort_cost_percent()
    y = np.arange(len(neutral.variants))
    width = 0.8 / cost.shape[1]
    for s in range(cost.shape[1]):
        ax.barh(y + (s - (cost.shape[1] - 1) / 2) * width, cost[:, s], width,
                color=LAW_COLOURS[s % len(LAW_COLOURS)], label=f"{speeds[s] / KMH:.0f} km/h")
    ax.set_yticks(y, neutral.variants, fontsize="small")
    ax.axvline(0.0, color="k", lw=0.8)
    ax.set_xlabel(f"a_w after {neutral.comparison_start:g} s vs calibrated [%]")
    ax.grid(alpha=0.3, axis="x")
    ax.invert_yaxis()
    ax.legend(fontsize="x-small")
    return save_figure(fig, path)


def fig_jerk(jerk, path):
    """Peak body jerk against comfort gain over passive: one curve per mechanism, the free
    law (star) and passive (square), one panel per law and speed."""
    speeds = jerk.passive.speeds
    fig, axes = plt.subplots(len(jerk.laws), len(speeds), figsize=(5.2 * len(speeds),
                                                                    3.9 * len(jerk.laws)),
                             squeeze=False)
    for j, law in enumerate(jerk.laws):
        for s, speed in enumerate(speeds):
            ax = axes[j, s]
            for mechanism in MECHANISMS:
                sweep = jerk.sweep(law, mechanism)
                colour, marker = MECHANISM_STYLES[mechanism]
                gain = jerk.gain_percent(sweep.a_w)[:, s]
                ax.plot(sweep.jerk_peak[:, s], gain, marker + "-", ms=4, color=colour,
                        label=f"{mechanism.replace('_', ' ')} [{_unit(mechanism)}]")
                for value, xj, yg in zip(sweep.values, sweep.jerk_peak[:, s], gain):
                    ax.annotate(_value(mechanism, value, unit=False), (xj, yg), fontsize=6,
                                color=colour, textcoords="offset points", xytext=(3, 2))
            ax.plot(jerk.free["jerk_peak"][j, s], jerk.gain_percent(jerk.free["a_w"][j])[s],
                    "*", ms=12, color="k", label="free (instant switching)")
            ax.plot(jerk.passive.jerk_peak[s], 0.0, "s", color="0.4", label="passive")
            ax.set_xscale("log")
            ax.set_xlabel(f"peak body jerk [m/s^3] at dt = {_ms(jerk.dt)}")
            ax.set_ylabel("comfort gain over passive [%]")
            ax.set_title(f"{law}, {speed / KMH:.0f} km/h", fontsize="medium")
            ax.grid(alpha=0.3, which="both")
            if j == 0 and s == 0:
                ax.legend(fontsize="x-small", loc="lower right")
    return save_figure(fig, path)


# --- parts ---------------------------------------------------------------------------------------


def _sensing_table(st):
    labels = _timing_labels(st)
    header = ["law", "damper", "sensing"] + labels
    rows = []
    for name in ("a_w", "tyre_load_ratio"):
        change = st.vs_passive_percent(name)
        for i, law in enumerate(st.laws):
            for j, mode in enumerate(SENSING_MODES):
                rows.append([law if j == 0 else "", st.dampers[i] if j == 0 else "",
                             SENSING_LABELS[mode]]
                            + [_pair(change[i, j, k]) for k in range(len(labels))])
        if name == "a_w":
            rows.append(["tyre load ratio vs passive [%]"] + [""] * (len(header) - 1))
    return html.table(header, rows)


def _sensing_parts(study, rel):
    st, settings = study.sensing_timing, study.settings
    return [
        html.section("Control timing 1: the sensing and timing a car has"),
        html.paragraph(
            f"Each law runs on the seed's Table 1 car over an ISO 8608 class "
            f"{settings.road_class} road ({settings.bound} level) at {_kmh(st.passive.speeds)} "
            f"km/h, {settings.seeds} road seeds of {settings.duration:g} s each (indices pooled "
            f"over the seeds), step {_ms(settings.dt)}. The reference is the same law with "
            "ideal sensing (the model's exact values) run every step without delay. "
            "Production sensing is a ride-height sensor and body and wheel accelerometers with "
            "noise and the ECU's estimation (filtered derivative, leaky integration; "
            f"Sensing.production(seed={settings.sensor_seed})); 'production, no noise' is the "
            "same estimation from noise-free sensors, which separates what the noise costs from "
            "what the estimation costs. The controller runs every "
            f"{', '.join(_ms(p) for p in st.periods)} with a computation delay of "
            f"{settings.delay_periods} period (the demand computed at a sample acts one period "
            "later, held in between). On-off laws drive a TwoState damper, continuous laws a "
            f"Continuous one, both {settings.c_min:g}-{settings.c_max:g} N s/m; passive is the "
            f"linear {settings.c_max:g} N s/m damper on the same roads: a_w "
            f"{_pair(st.passive.a_w, 3, signed=False)} m/s^2, tyre load ratio "
            f"{_pair(st.passive.tyre_load_ratio, 3, signed=False)}. Runs took "
            f"{st.elapsed:.1f} s (with any first compilation of a law's kernel)."),
        *_findings(study, "sensing_timing"),
        html.figure(rel["sensing"], "a_w and dynamic tyre load ratio of each law against "
                    "passive, over the controller period; solid: production sensing, dashed: "
                    "ideal sensing; 'every step' has no delay."),
        html.paragraph("a_w against passive [%] (then the tyre load ratio), one value per "
                       f"speed ({_kmh(st.passive.speeds)} km/h); negative is better."),
        _sensing_table(st),
    ]


def _neutral_parts(study, rel):
    n = study.neutral
    cost_whole = n.comfort_cost_percent(settled=False)
    cost = n.comfort_cost_percent()
    kept = n.gain_kept()
    rows = []
    for i, name in enumerate(n.variants):
        rows.append([name, f"{100 * n.mismatch_share[i]:.1f}",
                     f"{100 * n.settled_mismatch_share[i]:.1f}",
                     _recovery(n.recovery_time[0, i]), _recovery(n.recovery_time[1, i]),
                     _pair(cost_whole[i]), _pair(cost[i]),
                     " / ".join(f"{100 * k:.0f}" for k in kept[i])])
    return [
        html.section("Control timing 2: the neutral position"),
        html.paragraph(
            f"The seed's law reads the suspension deflection from a ride-height sensor whose "
            f"zero is the static position at the calibration load. The car is loaded from "
            f"{n.calibrated_sprung_mass:g} to {n.loaded_sprung_mass:g} kg sprung mass; its "
            f"static position moves and a stale calibration reads {1e3 * n.offset:+.1f} mm "
            f"(stale_neutral_offset), against an RMS deflection of "
            f"{1e3 * n.deflection_rms:.1f} mm on this road. Sensors are otherwise ideal, so "
            "only the neutral differs from the correctly calibrated law. 'at_stops' takes the "
            "reading at the start of the run, with the car standing, as the neutral (the "
            "seed's traffic-light calibration); 'filtered' low-passes the reading with the "
            "given time constant, starting from the stale calibration. Mismatch: share of "
            "samples whose damping demand differs from the calibrated law's, whole run and "
            f"after the variant has settled ({study.settings.settle_multiple:g} time constants); "
            "recovery: first "
            f"{study.settings.mismatch_window:g} s window where the mismatch has come half "
            "way / 90 % of the way from the stale share to the settled one. Settled a_w: from "
            f"{n.comparison_start:g} s on. Passive on the loaded car: a_w "
            f"{_pair(n.passive['a_w'], 3, signed=False)} m/s^2, the calibrated law "
            f"{_pair(n.calibrated['a_w'], 3, signed=False)} m/s^2. Runs took "
            f"{n.elapsed:.1f} s."),
        *_findings(study, "neutral"),
        html.figure(rel["neutral"], "Share of samples whose demand differs from the "
                    "calibrated law, per window; the demand of the calibrated and the stale "
                    "law over the last window of one run with the deflection; settled a_w of "
                    "each variant against the calibrated law."),
        html.table(["variant", "mismatch [%]", "settled mismatch [%]", "half-way",
                    "90 % recovered", "a_w vs calibrated [%]", "settled a_w vs calibrated [%]",
                    "gain kept [%]"], rows),
    ]


def _recovery(value):
    return "never" if not np.isfinite(value) else f"{value:g} s"


def _jerk_parts(study, rel):
    jerk = study.jerk
    rows = []
    for j, law in enumerate(jerk.laws):
        rows.append([law, "free", "-", _pair(jerk.free["jerk_peak"][j], 0, False),
                     _pair(jerk.free["jerk_rms"][j], 0, False),
                     _pair(jerk.gain_percent(jerk.free["a_w"][j]))])
        for mechanism in MECHANISMS:
            sweep = jerk.sweep(law, mechanism)
            for k, value in enumerate(sweep.values):
                rows.append([law, mechanism.replace("_", " "),
                             _value(mechanism, value),
                             _pair(sweep.jerk_peak[k], 0, False),
                             _pair(sweep.jerk_rms[k], 0, False),
                             _pair(jerk.gain_percent(sweep.a_w[k]))])
    rows.append(["passive", "-", "-", _pair(jerk.passive.jerk_peak, 0, False),
                 _pair(jerk.passive.jerk_rms, 0, False), "0"])
    scales = ", ".join(f"{law} {rms:.3g} {unit}" for law, rms, unit
                       in zip(jerk.laws, jerk.switching_rms, jerk.switching_units))
    return [
        html.section("Control timing 3: jerk-free switching"),
        html.paragraph(
            "The seed leaves 'switching the damping coefficient to avoid any jerks' to further "
            "work. Three mechanisms: hysteresis (the switching function must cross a band "
            "before the demand changes; bands as multiples of the RMS of each law's switching "
            f"function in its free run: {scales}), a rate limit of the demand on a "
            "continuously variable damper (the coefficient blends between the levels) and "
            "the valve's own first-order lag on the TwoState damper. Same roads, speeds and "
            "seeds as above, ideal sensing, the law run every step. The jerk is the backward "
            "difference of the body acceleration between samples: an instant switch changes "
            "the acceleration within one step, so its peak jerk is set by the step "
            f"(see the last finding); every jerk here is at dt = {_ms(jerk.dt)}, and the peak "
            "is the largest over all seeds. Comfort gain: 100 (1 - a_w / a_w,passive). Runs "
            f"took {jerk.elapsed:.1f} s."),
        *_findings(study, "jerk"),
        html.figure(rel["jerk"], "Peak body jerk against comfort gain over passive: one curve "
                    "per mechanism (labels: its parameter), the free law (star) and passive "
                    f"(square); dt = {_ms(jerk.dt)}."),
        html.paragraph(f"Peak and RMS body jerk [m/s^3] and comfort gain [%], one value per "
                       f"speed ({_kmh(jerk.passive.speeds)} km/h)."),
        html.table(["law", "mechanism", "value", "peak jerk", "RMS jerk", "comfort gain"],
                   rows),
    ]


def timing_section(study, out_dir) -> str:
    """The control-timing section of a report as one HTML fragment; writes its figures
    ``timing_sensing.png``, ``timing_neutral.png`` and ``timing_jerk.png`` into ``out_dir``
    (created if missing) and refers to them by file name.

    study : TimingStudy - from ``studies.control_timing.run_timing_study`` [-]
    out_dir : str or PathLike - folder of the report page and its figures [-]
    """
    out = pathlib.Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    paths = {"sensing": fig_sensing_timing(study, out / "timing_sensing.png"),
             "neutral": fig_neutral(study.neutral, study.passive.speeds,
                                    out / "timing_neutral.png"),
             "jerk": fig_jerk(study.jerk, out / "timing_jerk.png")}
    rel = {key: pathlib.Path(path).name for key, path in paths.items()}
    parts = (_sensing_parts(study, rel) + _neutral_parts(study, rel)
             + _jerk_parts(study, rel))
    parts.append(html.paragraph(
        f"Control-timing study computed in {study.elapsed:.1f} s (with any first compilation "
        "of the kernels); every run was strict: none reported trouble."))
    return "".join(parts)
