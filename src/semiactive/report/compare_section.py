"""Report section "Every control law compared" (Part 4 of ``semiactive paper`` and the whole of
``semiactive compare``): formatting only.

``build(out_dir, study)`` draws the figures of a computed ``studies.compare.CompareStudy``
(PNG files named ``compare_*.png``) and returns (HTML parts, JSON-serialisable metrics);
``write_report(out_dir, study)`` writes them as ``report.html`` and ``metrics.json``. Nothing
here runs a simulation or decides a verdict: every number and every verdict comes from the
study's typed results.
"""

from __future__ import annotations

import json
import math
import pathlib

from .. import __version__, plotting
from ..studies import compare
from ..studies import frequency as freq
from ..studies.compare import KMH, TABLE_METRICS
from ..studies.compare_hysteresis import BRANCHES
from . import compare_figures as figures
from . import html, jsonable
from .provenance import provenance_part

METRIC_HEADERS = {"a_w": "a_w", "vdv": "VDV", "tyre_load_ratio": "tyre load",
                  "travel_rms": "travel RMS", "travel_peak": "travel peak",
                  "jerk_peak": "peak jerk"}
METRIC_UNITS = {"a_w": "m/s^2", "vdv": "m/s^1.75", "tyre_load_ratio": "sigma(F_dyn)/F_stat",
                "travel_rms": "mm", "travel_peak": "mm", "jerk_peak": "m/s^3"}
GROUP_LABELS = {"chirp": "seed chirp", "step": "step", "bump": "bump", "iso": "ISO roads"}


def _value(metric, value):
    return f"{1000 * value:.1f}" if metric.startswith("travel") else f"{value:.3g}"


def _pct(value, digits=1):
    return "-" if not math.isfinite(value) else f"{value:+.{digits}f} %"


def _span(pair, digits=1):
    low, high = pair
    if abs(high - low) < 0.5 * 10 ** -digits:
        return f"{low:+.{digits}f} %"
    return f"{low:+.{digits}f} to {high:+.{digits}f} %"


def _hz(ranges):
    return ", ".join(f"{a:.2f}-{b:.2f} Hz" if a != b else f"{a:.2f} Hz"
                     for a, b in ranges) or "none"


def _damper_text(entry):
    if entry.kind == "passive":
        return "Linear(passive)"
    if entry.kind == "active":
        return "Active(max_force)"
    if entry.key == "sign_switching_seed_range":
        return "TwoState(0.01 passive, passive)"
    return f"{type(entry.damper).__name__}(c_min, c_max)"


def _labels(table, car):
    return {e.key: e.label for e in table.laws[car]}


# --- the comparison table ------------------------------------------------------------------------


def _setup_parts(table):
    s = table.settings
    cars = "; ".join(
        f"{x.title} ({x.name}): passive {x.passive:g} N s/m (GAMT {x.gamt_passive:.2f}, body "
        f"damping ratio {x.damping_ratios[1]:.2f}), semi-active range {x.c_min:g}-{x.c_max:g} "
        f"N s/m (damping ratio {x.damping_ratios[0]:.2f}-{x.damping_ratios[2]:.2f}), active "
        f"actuator up to {x.max_force:.0f} N" for x in table.setups)
    first = table.setups[0]
    rows = [[e.label, e.kind, _damper_text(e), ", ".join(type(e.law).reads) or "-",
             e.citation or "-"] for e in table.laws[first.name]]
    return [
        html.section("Part 4: every control law of the library compared"),
        html.paragraph(
            f"Every law of sa.control.LAWS on the same roads for {len(table.setups)} cars. "
            f"{cars}. The passive damper is the parameter set's nominal one; the semi-active "
            f"range is {s.soft_ratio:g}-{s.firm_ratio:g} x passive for every law (a "
            f"{s.firm_ratio / s.soft_ratio:.0f}:1 range around the passive design, typical of a "
            "continuously variable damper), the same for every law and not tuned to favour "
            "any. On-off laws run on a TwoState damper (ideal, "
            "instantaneous switching), continuous laws on a Continuous damper of the same "
            "range, the active LQR on an ideal force actuator (the upper reference, it "
            "injects power); Skyhook appears on-off and clipped (gain = c_max), and the seed's "
            "law also on the seed's own range (1-100 % of passive, as in Parts 1-3). The LQR "
            "weights are the library's defaults, not tuned for either car. Every change is "
            "against the passive row of the same car and road in the same run; lower is "
            "better in every column."),
        html.table(["law", "kind", "damper", "reads", "source"], rows),
    ]


def _findings_parts(table):
    header = ["car", "roads"] + [f"best {METRIC_HEADERS[m]}" for m in TABLE_METRICS] + [
        "worse than passive in a_w", "better in a_w, tyre load and travel"]
    rows, classes = [], []
    for setup in table.setups:
        labels = _labels(table, setup.name)
        for group in table.groups:
            row, css = [setup.name, GROUP_LABELS[group]], ["", ""]
            for metric in TABLE_METRICS:
                f = table.finding(setup.name, group, metric)
                row.append(f"{labels[f.law]} ({_span(f.change)})")
                css.append("good" if f.beats_passive else "bad")
            worse = table.finding(setup.name, group, "a_w").worse_than_passive
            row.append(", ".join(labels[k] for k in worse) or "none")
            row.append(", ".join(labels[k] for k in table.dominating(setup.name, group))
                       or "none")
            rows.append(row)
            classes.append(css + ["", ""])
    return [html.section("Who wins where"),
            html.paragraph("Per car and road group, the semi-active law with the lowest mean "
                           "change against passive in each metric (the range covers the "
                           "group's roads: the four ISO speeds), the laws that lose to "
                           "passive in comfort, and those better in comfort, road holding "
                           "and travel at once. Red: even the best law loses to passive."),
            html.table(header, rows, classes)]


def _verdict_text(table, car):
    labels = _labels(table, car)
    iso_aw, iso_tyre = table.finding(car, "iso", "a_w"), table.finding(car, "iso",
                                                                        "tyre_load_ratio")
    seed = table.change_range(car, "iso", "sign_switching", "a_w")
    seed_tyre = table.change_range(car, "iso", "sign_switching", "tyre_load_ratio")
    text = (f"{car}, ISO roads: the best comfort comes from {labels[iso_aw.law]} (a_w "
            f"{_span(iso_aw.change)}, tyre load "
            f"{_span(table.change_range(car, 'iso', iso_aw.law, 'tyre_load_ratio'))}), the "
            f"best road holding from {labels[iso_tyre.law]} (tyre load "
            f"{_span(iso_tyre.change)}, a_w "
            f"{_span(table.change_range(car, 'iso', iso_tyre.law, 'a_w'))}); the active LQR "
            f"gives a_w {_span(iso_aw.active_change)} and tyre load "
            f"{_span(iso_tyre.active_change)}. The seed's law on the common range changes a_w "
            f"by {_span(seed)} and the tyre load by {_span(seed_tyre)}")
    if "sign_switching_seed_range" in labels:
        seed_range = {m: _span(table.change_range(car, "iso", "sign_switching_seed_range", m))
                      for m in ("a_w", "tyre_load_ratio")}
        text += (f"; on the seed's range a_w by {seed_range['a_w']} and the tyre load by "
                 f"{seed_range['tyre_load_ratio']}")
    dominating = table.dominating(car, "iso")
    text += (". Better than passive in comfort, road holding and travel at once on every ISO "
             f"road: {', '.join(labels[k] for k in dominating) or 'no semi-active law'}.")
    return text, bool(dominating)


def _table_parts(table, car):
    labels = _labels(table, car)
    header = ["road", "law"] + [f"{METRIC_HEADERS[m]}" for m in TABLE_METRICS]
    rows, classes = [], []
    for road in table.roads:
        passive = table.row(car, road.key, "passive")
        units = ", ".join(METRIC_UNITS[m] for m in TABLE_METRICS)
        rows.append([road.label, f"passive: values [{units}]"]
                    + [_value(m, passive.values[m]) for m in TABLE_METRICS])
        classes.append([""] * len(header))
        for e in table.laws[car]:
            if e.kind == "passive":
                continue
            row = table.row(car, road.key, e.key)
            rows.append(["", labels[e.key]] + [_pct(row.change[m]) for m in TABLE_METRICS])
            classes.append(["", ""] + ["" if not math.isfinite(row.change[m]) else
                                       ("good" if row.change[m] < 0 else "bad")
                                       for m in TABLE_METRICS])
    text, holds = _verdict_text(table, car)
    chirp = table.row(car, "chirp", "passive").values
    return [html.section(f"All laws against passive: {car}"), html.verdict(text, holds),
            html.table(header, rows, classes),
            html.paragraph(
                f"On the seed's chirp the passive car's RMS dynamic tyre load is "
                f"{chirp['tyre_load_ratio']:.2f} x the static load and the linear tyre would "
                f"lift off for {100 * chirp['lift_off_share']:.1f} % of the samples: as in "
                "Part 1, that input lies beyond the validity of a linear tyre, and its rows "
                "compare the laws on that severe input only.")]


def _power_parts(table):
    rows = []
    for setup in table.setups:
        for road in table.roads:
            row = table.row(setup.name, road.key, "active_lqr")
            rows.append([setup.name, road.label, f"{row.values['power_mean']:.0f}",
                         f"{row.values['power_peak']:.0f}",
                         f"{100 * row.values['lift_off_share']:.2f}"])
    return [html.section("The active reference: power"),
            html.paragraph("Power the ideal actuator of the active LQR puts into the masses "
                           "(negative mean: it dissipates on average; the peak is the largest "
                           "|power| in either direction) and the share of samples where the "
                           "linear tyre model would lift off."),
            html.table(["car", "road", "mean power [W]", "peak |power| [W]",
                        "lift-off share [%]"], rows)]


def _jerk_parts(table):
    parts = []
    for setup in table.setups:
        labels = _labels(table, setup.name)
        grid = table.grid_set_jerk(setup.name)
        ratios = ", ".join(f"{labels[k]} x{table.jerk_grid_ratio[setup.name][k]:.2f}"
                           for k in labels)
        offset, share = table.iso_offset[setup.name], table.iso_offset_share(setup.name)
        worst = max(offset, key=offset.get)
        parts.append(html.paragraph(
            f"{setup.name}: peak jerk on the chirp when the step is halved: {ratios}. For "
            f"{', '.join(labels[k] for k in grid) or 'no law'} it doubles with the step: the "
            "ideal on-off damper makes the force jump at a switch, so their peak jerk is set "
            "by the step, not by the law, and their jerk column is not a property of the "
            "car; judge it with a valve time constant or a rate limit. On the ISO roads the "
            "largest mean suspension deflection of any run is "
            f"{1000 * offset[worst]:.2f} mm ({labels[worst]}, {100 * share[worst]:.0f} % of "
            "its smallest RMS travel there; passive "
            f"{1000 * offset['passive']:.2f} mm); compare the offsets under road sines "
            "below."))
    return [html.section("Peak jerk and mean offsets")] + parts


# --- frequency-resolved gains --------------------------------------------------------------------


def _gain_parts(study, rel):
    parts = [html.section("Frequency-resolved gains"),
             html.paragraph(
                 f"Steady-state gains to road sines ({study.table.settings.frequency_count} "
                 f"log-spaced frequencies, {1000 * study.table.settings.sine_amplitude:g} mm, "
                 "every law from rest, studies.frequency.frequency_response), over the "
                 "passive gain. The table gives the geometric mean of that ratio over the "
                 "body-mode band, between the modes and the wheel-hop band. Offset: "
                 "frequencies where the response settles with its mean suspension deflection "
                 "away from neutral (more than "
                 f"{study.hysteresis.settings.offset_tolerance:g} road amplitudes); the travel "
                 "gain there includes that offset.")]
    bands = [f"{a:g}-{b:g} Hz" for a, b in compare.FREQUENCY_BANDS]
    for car, gains in study.gains.items():
        labels = _labels(study.table, car)
        header = ["law"] + [f"{freq.OUTPUT_LABELS[o]} {b}" for o in freq.OUTPUTS
                            for b in bands] + ["offset", "largest |mean| / amplitude"]
        ratios, offsets = gains.band_ratios(), gains.offsets()
        rows, classes = [], []
        for key, values in ratios.items():
            if key == "passive":
                continue
            cells = [f"{x:.2f}" for o in freq.OUTPUTS for x in values[o]]
            rows.append([labels[key]] + cells + [_hz(offsets[key]["ranges"]),
                                                 f"{offsets[key]['largest']:.2f}"])
            classes.append([""] + ["good" if float(c) < 1 else "bad" for c in cells] + ["", ""])
        parts += [html.figure(rel[f"gains_{car}"], f"{car}: sine gain of every law over the "
                              "passive gain (body acceleration, dynamic tyre load, suspension "
                              "travel)."), html.table(header, rows, classes)]
    return parts


# --- the 7.45-7.5 Hz question --------------------------------------------------------------------


def _hysteresis_verdict(h):
    s = h.settings
    span = h.continuous_time_range()
    text = ("Two periodic solutions: " + ("YES. " if h.coexisting else "no. "))
    if h.symmetric_end is not None and h.symmetric_end.bracket and h.offset_end.bracket:
        text += (f"With continuous-time switching (the event-located reference solver) the "
                 f"symmetric solution holds up to {h.symmetric_end.bracket[0]:.2f} Hz (at "
                 f"{h.symmetric_end.bracket[1]:.2f} Hz a small offset grows) and the offset "
                 f"one down to {h.offset_end.bracket[0]:.2f} Hz (at "
                 f"{h.offset_end.bracket[1]:.2f} Hz its offset dies away)")
        text += (f": both exist at {span[0]:.2f}-{span[1]:.2f} Hz" if span else "")
        text += (", the offset one as a mirror pair (compressed or extended on average). "
                 if h.mirror_pair_confirmed else ". ")
    if h.loops:
        text += (f"The continued sweeps of the compiled engine (step about {1e3 * s.dt:g} ms) "
                 f"differ at {_hz(h.loops)}: up, the symmetric solution is kept until it jumps "
                 f"at {_hz([j[:2] for j in h.up_jumps])}; down, the offset one until it jumps "
                 f"at {_hz([j[:2] for j in h.down_jumps])}, a hysteresis loop")
        text += (" (its upper end lies above the continuous-time one: the sampled switching "
                 "keeps the symmetric solution alive beyond it). " if h.sampling_widens_loop
                 else ". ")
    if h.rest_jump_inside():
        text += (f"The jump of the response from rest, at {_hz(h.rest_branch_changes())}, "
                 "lies inside the range where both exist: there the state at rest moves from "
                 "the basin of one solution into that of the other; no solution appears or "
                 "vanishes at that frequency.")
    elif h.rest_branch_changes():
        text += f"From rest the solution changes at {_hz(h.rest_branch_changes())}."
    return text


def _meaning_text(h):
    parts = []
    for probe in h.probes:
        ratios = h.branch_ratios(probe)
        gains = {o: probe.gains_by_branch(o) for o in freq.OUTPUTS}
        cells = []
        for branch in (b for b in BRANCHES if b in ratios and b != "offset up"):
            cells.append(f"{branch}: body acceleration {gains['body_acceleration'][branch]:.0f} "
                         f"(m/s^2)/m = x{ratios[branch]['body_acceleration']:.2f} passive, tyre "
                         f"load x{ratios[branch]['tyre_force']:.2f}, travel "
                         f"x{ratios[branch]['suspension_deflection']:.2f}")
        parts.append(f"at {probe.frequency:g} Hz " + "; ".join(cells))
    offsets = h.rest_offset_ranges()
    effect = h.offset_effect()
    if effect is None:
        compared = ""
    else:
        compared = (f"; against the symmetric one, the offset solution's body acceleration "
                    f"gain is {effect['body_acceleration']}, its tyre load gain "
                    f"{effect['tyre_force']} and its travel gain (mean offset included) "
                    f"{effect['suspension_deflection']} at every probe")
    return ("What it means for the gains: where both solutions exist the seed's law has no "
            "single frequency response; the gain depends on the car's history" + compared
            + ": " + " | ".join(parts) + ". A curve from rest, sweeping up or "
            "sweeping down each picks one solution and jumps where that one's basin or "
            "existence ends: such a jump belongs to the procedure, not to the car, and the "
            "ratio to passive there is one of two values. From rest, the seed's law settles "
            "offset at "
            f"{_hz(offsets)} of the 0.5-20 Hz grid (up to {h.rest_largest_offset:.1f} road "
            "amplitudes of mean deflection): there its travel gains include that "
            "mean offset. The law is homogeneous, so all of this holds at any amplitude "
            "(the solutions scale with it).")


def _hysteresis_parts(h, rel):
    s = h.settings
    rows = []
    for probe in h.probes:
        counts = probe.branch_counts()
        for branch in BRANCHES:
            if not counts[branch]:
                continue
            ref = probe.reference.get(branch)
            rows.append([f"{probe.frequency:g}", branch, str(counts[branch]),
                         "yes" if branch in probe.confirmed() else "no",
                         "-" if ref is None else f"{1000 * ref.mean_deflection:+.2f}",
                         "-" if ref is None else f"{ref.gains['body_acceleration']:.1f}",
                         "-" if ref is None else f"{ref.gains['tyre_force']:.0f}",
                         "-" if ref is None else f"{ref.gains['suspension_deflection']:.3f}",
                         "-" if ref is None else f"{ref.periodicity:.1e}"])
    end_rows = [[end.branch, f"{f:.2f}", "holds" if holds else "fails", f"{measure:.3g}"]
                for end in (h.symmetric_end, h.offset_end) if end is not None
                for f, holds, measure in end.tested]
    parts = [
        html.section("The seed's law at 7.45-7.5 Hz: one periodic solution or two?"),
        html.paragraph(
            f"The Table 1 car with the seed's law on TwoState({s.c_min:g}, {s.c_max:g}) and a "
            f"{1000 * s.amplitude:g} mm road sine, the set-up of the frequency response in "
            "Part 3, whose curve from rest jumps near 7.45-7.5 Hz. Sweeps from "
            f"{s.frequency_low:g} to {s.frequency_high:g} Hz in {s.frequency_step:g} Hz steps, "
            "up and then down, each run continuing the state [x, vx, y, vy] of the previous "
            f"one over {s.settle_periods} whole road periods (gains over the last "
            f"{s.measure_periods}); the step is an even fraction of each period near "
            f"{1e3 * s.dt:g} ms. At {', '.join(f'{p.frequency:g}' for p in h.probes)} Hz "
            f"{len(h.probes[0].starts) if h.probes else 0} starts each (rest, both sweep "
            "solutions, their mirror images -x(t + T/2), scaled copies and random states) ran "
            f"{s.probe_periods} periods; every solution reached was then continued with the "
            f"event-located reference solver for {s.reference_periods} periods."),
        html.verdict(_hysteresis_verdict(h), h.coexisting),
        html.figure(rel["hysteresis"], "Gains and mean suspension deflection of the seed's "
                    "law along the sweeps up (blue) and down (red dashed), from rest (dots), "
                    "the reference-confirmed solutions of the perturbed starts (diamonds) and "
                    "the passive damper; grey: the sweeps differ; green: both solutions hold "
                    "with continuous-time switching."),
        html.table(["frequency [Hz]", "solution", "starts ending there", "confirmed by the "
                    "reference", "mean deflection [mm]", "body acc. gain [(m/s^2)/m]",
                    "tyre load gain [N/m]", "travel gain [m/m]", "periodicity [-]"], rows),
        html.paragraph(_meaning_text(h)),
        html.section("Where each solution ends (reference solver)"),
        html.paragraph(
            "Bisection over the sweep grid with the reference solver. Symmetric solution: "
            f"its state plus a body offset of {s.perturbation:g} road amplitudes, run "
            f"{s.reference_periods} periods; the measure is the mean offset of the last tenth "
            "of the periods over that of the first tenth (< 1: the offset dies, the solution "
            "is stable). Offset solution: the final |mean deflection| over the starting one "
            "(>= 0.5: it persists)."),
        html.table(["solution", "frequency [Hz]", "verdict", "measure [-]"], end_rows),
    ]
    if h.probes:
        parts.append(html.figure(rel["solutions"], "One period of the suspension deflection "
                                 "of each confirmed solution (reference solver) at "
                                 f"{h.probes[len(h.probes) // 2].frequency:g} Hz."))
    return parts


# --- assembly -----------------------------------------------------------------------------------


def metrics_of(study) -> dict:
    """The study's results as a JSON-serialisable dict (``report.jsonable``)."""
    table, h = study.table, study.hysteresis
    return jsonable({
        "semiactive_version": __version__,
        "settings": {k: v for k, v in vars(table.settings).items() if k != "hysteresis"},
        "hysteresis_settings": vars(h.settings),
        "cars": [{"name": x.name, "passive": x.passive, "c_min": x.c_min, "c_max": x.c_max,
                  "max_force": x.max_force, "gamt_passive": x.gamt_passive,
                  "damping_ratios": x.damping_ratios} for x in table.setups],
        "laws": {car: [{"key": e.key, "label": e.label, "kind": e.kind, "damper": repr(e.damper),
                        "law": repr(e.law), "citation": e.citation} for e in entries]
                 for car, entries in table.laws.items()},
        "roads": [vars(r) for r in table.roads],
        "table": [vars(r) for r in table.rows],
        "findings": [vars(f) for f in table.findings()],
        "jerk_grid_ratio": table.jerk_grid_ratio, "iso_offset": table.iso_offset,
        "gains": {car: {"frequency": g.frequency, "ratio": {
            law: {o: g.ratio(law, o) for o in freq.OUTPUTS} for law in g.responses},
            "band_ratios": g.band_ratios(), "bands": compare.FREQUENCY_BANDS,
            "offsets": g.offsets()} for car, g in study.gains.items()},
        "hysteresis": {
            "coexisting": h.coexisting, "continuous_time_range": h.continuous_time_range(),
            "loops": h.loops, "up_jumps": h.up_jumps, "down_jumps": h.down_jumps,
            "rest_jumps": h.rest_jumps, "rest_branch_changes": h.rest_branch_changes(),
            "rest_jump_inside": h.rest_jump_inside(), "rest_offset_ranges":
                h.rest_offset_ranges(),
            "frequency": h.up.frequency, "up": h.up.all_gains(), "down": h.down.all_gains(),
            "up_mean_deflection": h.up.mean_deflection,
            "down_mean_deflection": h.down.mean_deflection, "passive": h.passive,
            "probes": [{"frequency": p.frequency, "branch_counts": p.branch_counts(),
                        "confirmed": p.confirmed(),
                        "gains": {o: p.gains_by_branch(o) for o in freq.OUTPUTS},
                        "ratio_to_passive": h.branch_ratios(p),
                        "starts": [{"label": x.label, "branch": x.solution.branch,
                                    "mean_deflection": x.solution.mean_deflection}
                                   for x in p.starts]} for p in h.probes],
            "branch_ends": [None if e is None else {"branch": e.branch, "tested": e.tested,
                                                    "bracket": e.bracket}
                            for e in (h.symmetric_end, h.offset_end)],
            "elapsed_seconds": h.elapsed},
        "elapsed_seconds": study.elapsed, "table_seconds": table.elapsed,
    })


def build(out_dir, study) -> tuple[list[str], dict]:
    """Draw the figures of a computed ``CompareStudy`` into ``out_dir`` (``compare_*.png``)
    and return (HTML parts, metrics dict).

    out_dir : str or Path - folder for the figures (created if missing) [-]
    study : studies.compare.CompareStudy - the computed study [-]
    """
    out = pathlib.Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    table, h = study.table, study.hysteresis
    paths = {}
    for setup in table.setups:
        paths[f"tradeoff_{setup.name}"] = figures.fig_tradeoff(
            table, setup.name, out / f"compare_tradeoff_{setup.name}.png")
        paths[f"gains_{setup.name}"] = figures.fig_gains(
            study.gains[setup.name], table.laws[setup.name],
            out / f"compare_gains_{setup.name}.png")
    paths["hysteresis"] = figures.fig_hysteresis(h, out / "compare_hysteresis.png")
    if h.probes:
        paths["solutions"] = figures.fig_solutions(h.probes[len(h.probes) // 2],
                                                   h.settings.amplitude,
                                                   out / "compare_solutions.png")
    rel = {k: pathlib.Path(p).name for k, p in paths.items()}
    parts = _setup_parts(table) + _findings_parts(table)
    for setup in table.setups:
        parts += _table_parts(table, setup.name)
        parts.append(html.figure(rel[f"tradeoff_{setup.name}"], f"{setup.name}: a_w against "
                                 "dynamic tyre load change for every law, ISO roads and the "
                                 "deterministic inputs."))
    parts += _power_parts(table) + _jerk_parts(table) + _gain_parts(study, rel)
    parts += _hysteresis_parts(h, rel)
    s = table.settings
    parts.append(html.paragraph(
        f"How this was computed: compiled engine, step {s.dt:g} s on the roads (Wk-weighted "
        f"a_w and VDV streamed), ISO 8608 class {s.road_class} (geometric mean) at "
        f"{', '.join(f'{v / KMH:.0f}' for v in s.speeds)} km/h, {s.seeds} seeds x "
        f"{s.duration:g} s per speed, starting on the road, pooled as in Part 3 (RMS, VDV by "
        f"its fourth power, peaks as maxima); the step and the bump over "
        f"{s.transient_duration:g} s, the chirp over its 10 s, from rest. Sine gains at step "
        f"{s.frequency_dt:g} s after {s.settle_time:g} s of settling, over {s.window:g} s. "
        f"Computed in {study.elapsed:.0f} s (table {table.elapsed:.0f} s, 7.45 Hz study "
        f"{h.elapsed:.0f} s), compilation of the kernels included. Reproduce with "
        "`semiactive compare --out DIR`."))
    metrics = metrics_of(study)
    metrics["figures"] = rel
    return parts, metrics


def write_report(out_dir, study, timing=None, cars=None) -> dict:
    """Write ``report.html``, ``metrics.json`` and the figures of a computed study into
    ``out_dir``; returns the metrics dict.

    study : CompareStudy or None - the quarter cars' study; None when only half and full cars
        were compared [-]
    timing : TimingStudy or None - the control-timing study (``studies.control_timing``),
        appended as its own section when given [-]
    cars : CarComparisonTable or None - the half and full cars' comparison
        (``studies.compare.run_car_comparison``), its sections after the quarter cars' and its
        metrics under "car_comparison" [-]
    """
    out = pathlib.Path(out_dir)
    if study is None and cars is None:
        raise ValueError("write_report: give a quarter-car study, a car comparison or both")
    with plotting.rendering_in_workers():  # the figures laid out and written two at a time
        parts, metrics = (build(out, study) if study is not None
                          else ([], {"semiactive_version": __version__}))
        if cars is not None:
            car_parts, metrics["car_comparison"] = build_cars(out, cars)
            parts += car_parts
        if timing is not None:
            from .timing_section import timing_section

            parts.append(timing_section(timing, out))
            metrics["timing"] = jsonable(timing.to_dict())
    (out / "metrics.json").write_text(json.dumps(metrics, indent=2))
    settings = {}
    if study is not None:
        settings = {"law comparison": metrics["settings"],
                    "7.45-7.5 Hz study": metrics["hysteresis_settings"]}
    if cars is not None:
        settings["car comparison"] = metrics["car_comparison"]["settings"]
    (out / "report.html").write_text(html.page("Every control law compared",
                                               parts + provenance_part(settings), out))
    return metrics


# --- half and full cars --------------------------------------------------------------------------

CAR_METRIC_HEADERS = {"a_w": "seat a_w", "vdv": "seat VDV", "pitch_a_w": "pitch a_w",
                      "roll_a_w": "roll a_w", "vtv": "total value",
                      "tyre_load_ratio": "tyre load (worst)", "travel_rms": "travel RMS (worst)",
                      "travel_peak": "travel peak (worst)"}
CAR_METRIC_UNITS = {"a_w": "m/s^2", "vdv": "m/s^1.75", "pitch_a_w": "rad/s^2",
                    "roll_a_w": "rad/s^2", "vtv": "m/s^2", "tyre_load_ratio": "-",
                    "travel_rms": "mm", "travel_peak": "mm"}
CAR_GROUP_LABELS = {"bump": "bump", "iso": "ISO roads"}


def _car_value(metric, value):
    return f"{1000 * value:.1f}" if metric.startswith("travel") else f"{value:.3g}"


def _car_setup_parts(table):
    s = table.settings
    cars = []
    for x in table.setups:
        corners = ", ".join(f"{c.name.split(' ', 1)[1]} {c.passive:g} N s/m "
                            f"(range {c.c_min:g}-{c.c_max:g}, actuator {c.max_force:.0f} N)"
                            for c in x.corners)
        tracks = ("one track" if x.coherence is None else
                  f"two ISO tracks of coherence {x.coherence!r}")
        cars.append(f"{x.title} ({x.name}, {x.model.replace('_', ' ')}, wheelbase "
                    f"{x.car.wheelbase:g} m, {tracks}): passive per corner {corners}")
    first = table.setups[0]
    rows = [[e.label, e.kind, _damper_text(e), ", ".join(type(e.law).reads) or "-",
             e.citation or "-"] for e in table.laws[first.name]]
    delays = "; ".join(f"{car}: " + ", ".join(f"{c} {d:.3f} s" for c, d in lag.items())
                       for car, lag in table.wheel_delays.items())
    return [
        html.section("Half and full cars: every law on every corner"),
        html.paragraph(
            f"The laws of the quarter-car comparison on {len(table.setups)} car(s) with "
            f"several corners. {'; '.join(cars)}. Every corner gets the law and the damper "
            "its equivalent quarter car (the sprung mass its static load carries) gets in the "
            "quarter-car comparison, from that corner's passive coefficient: semi-active range "
            f"{s.soft_ratio:g}-{s.firm_ratio:g} x passive, the active actuator up to "
            f"{s.active_force_ratio:g} x the corner's sprung load. Each corner's law reads "
            "only its own corner (the LQR laws use the gains of the corner's equivalent "
            "quarter car, not a design for the whole car). Roads: "
            f"a {100 * s.bump_height:g} cm x {s.bump_length:g} m haversine bump across both "
            f"tracks at {s.bump_speed / KMH:.0f} km/h, over {s.transient_duration:g} s from "
            f"rest (the wheels meet it after the front: {delays}); ISO 8608 class "
            f"{s.road_class} at {', '.join(f'{v / KMH:.0f}' for v in s.speeds)} km/h, "
            f"{s.seeds} seed(s) x {s.duration:g} s, from rest with a warm-up left out of "
            "every metric (it outlasts the rear axle's delay at the slowest speed: "
            + ", ".join(f"{x.name} {x.warm_up:g} s" for x in table.setups)
            + "), seeds pooled as for the quarter cars. Metrics: the "
            "body's (ISO 2631-1 a_w and VDV at the seat, pitch and roll a_w with We, the "
            "vibration total value) and, per corner, the RMS dynamic tyre load over the "
            "static load and the RMS and peak suspension travel; the table gives the worst "
            "corner's (the largest value over the corners, compared with passive's worst "
            "corner, which may be another one), the per-corner table each corner's. Every "
            "change is against the passive row of the same car and road in the same run; "
            "lower is better; '-' where passive does not excite the metric (roll on a bump "
            "across both tracks)."),
        html.table(["law", "kind", "damper (per corner)", "reads", "source"], rows),
    ]


def _car_findings_parts(table):
    header = ["car", "roads", "metric", "best semi-active law", "active LQR",
              "worse than passive"]
    rows, classes = [], []
    for f in table.findings():
        labels = _labels(table, f.car)
        rows.append([f.car, CAR_GROUP_LABELS[f.group], CAR_METRIC_HEADERS[f.metric],
                     f"{labels[f.law]} ({_span(f.change)})",
                     "-" if not math.isfinite(f.active_change[0]) else _span(f.active_change),
                     ", ".join(labels[k] for k in f.worse_than_passive) or "none"])
        classes.append(["", "", "", "good" if f.beats_passive else "bad", "", ""])
    dominating = "; ".join(
        f"{x.name}, {CAR_GROUP_LABELS[g]}: "
        + (", ".join(_labels(table, x.name)[k] for k in table.dominating(x.name, g)) or "none")
        for x in table.setups for g in table.groups)
    return [html.section("Half and full cars: who wins where"),
            html.paragraph("Per car, road group and metric, the semi-active law with the "
                           "lowest mean change against passive (the range covers the group's "
                           "roads) and every semi-active law that loses to passive on one of "
                           "them. Red: even the best law loses to passive. Better than passive "
                           "in seat a_w, tyre load and travel RMS (worst corners) at once: "
                           f"{dominating}."),
            html.table(header, rows, classes)]


def _car_table_parts(table, car, rel):
    setup = table.setup(car)
    metrics = setup.metrics()
    labels = _labels(table, car)
    header = ["road", "law"] + [CAR_METRIC_HEADERS[m] for m in metrics]
    rows, classes = [], []
    units = ", ".join(CAR_METRIC_UNITS[m] for m in metrics)

    def cells(values):
        return ["" if not math.isfinite(v) else ("good" if v < 0 else "bad") for v in values]
    for road in table.roads:
        passive = table.row(car, road.key, "passive")
        rows.append([road.label, f"passive: values [{units}]"]
                    + [_car_value(m, passive.values[m]) for m in metrics])
        classes.append([""] * len(header))
        for e in table.laws[car]:
            if e.kind == "passive":
                continue
            row = table.row(car, road.key, e.key)
            rows.append(["", labels[e.key]] + [_pct(row.change[m]) for m in metrics])
            classes.append(["", ""] + cells([row.change[m] for m in metrics]))
    corner_metrics = compare.CAR_CORNER_TABLE_METRICS
    corner_header = ["road", "law"] + [f"{CAR_METRIC_HEADERS[m].split(' (')[0]} {c}"
                                       for m in corner_metrics for c in setup.corner_names]
    corner_rows, corner_classes = [], []
    for road in table.roads:
        passive = table.row(car, road.key, "passive")
        corner_rows.append([road.label, "passive: values [-, mm]"]
                           + [_car_value(m, passive.corners[m][c]) for m in corner_metrics
                              for c in setup.corner_names])
        corner_classes.append([""] * len(corner_header))
        for e in table.laws[car]:
            if e.kind == "passive":
                continue
            row = table.row(car, road.key, e.key)
            changes = [row.corner_change[m][c] for m in corner_metrics
                       for c in setup.corner_names]
            corner_rows.append(["", labels[e.key]] + [_pct(v) for v in changes])
            corner_classes.append(["", ""] + cells(changes))
    bump = table.row(car, "bump", "passive")
    return [html.section(f"All laws against passive: {car}"),
            html.table(header, rows, classes),
            html.paragraph(
                f"Per corner ({car}): the change of each corner's RMS dynamic tyre load and "
                "RMS suspension travel against the same corner of the passive car. On the "
                "bump the passive car's worst corner would lift its linear tyre off for "
                f"{100 * bump.values['lift_off_share']:.1f} % of the samples."),
            html.table(corner_header, corner_rows, corner_classes),
            html.figure(rel[f"car_tradeoff_{car}"], f"{car}: seat a_w against the worst "
                        "corner's dynamic tyre load change for every law, ISO roads and the "
                        "bump.")]


def car_metrics_of(table) -> dict:
    """The car comparison as a JSON-serialisable dict (``report.jsonable``)."""
    s = table.settings
    settings = {k: v for k, v in vars(s).items()}
    settings["cars"] = [x.name for x in table.setups]
    settings["coherence"] = s.coherence if isinstance(s.coherence, (str, float)) else repr(
        s.coherence)
    return jsonable({
        "settings": settings,
        "cars": [{"name": x.name, "title": x.title, "model": x.model,
                  "corners": list(x.corner_names), "wheelbase": x.car.wheelbase,
                  "coherence": None if x.coherence is None else repr(x.coherence),
                  "passive": list(x.passive), "c_min": [c.c_min for c in x.corners],
                  "c_max": [c.c_max for c in x.corners],
                  "max_force": [c.max_force for c in x.corners], "warm_up": x.warm_up,
                  "metrics": list(x.metrics())} for x in table.setups],
        "laws": {car: [{"key": e.key, "label": e.label, "kind": e.kind,
                        "dampers": {c: repr(d) for c, d in e.dampers.items()},
                        "law": repr(e.law), "citation": e.citation} for e in entries]
                 for car, entries in table.laws.items()},
        "roads": [vars(r) for r in table.roads],
        "table": [vars(r) for r in table.rows],
        "findings": [vars(f) for f in table.findings()],
        "wheel_delays": table.wheel_delays,
        "elapsed_seconds": table.elapsed,
    })


def build_cars(out_dir, table) -> tuple[list[str], dict]:
    """Draw the figures of a computed ``CarComparisonTable`` into ``out_dir``
    (``compare_car_*.png``) and return (HTML parts, metrics dict)."""
    out = pathlib.Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    rel = {f"car_tradeoff_{x.name}": pathlib.Path(figures.fig_car_tradeoff(
        table, x.name, out / f"compare_car_tradeoff_{x.name}.png")).name
        for x in table.setups}
    parts = _car_setup_parts(table) + _car_findings_parts(table)
    for setup in table.setups:
        parts += _car_table_parts(table, setup.name, rel)
    parts.append(html.paragraph(
        f"How the car comparison was computed: compiled engine, RK4 at {table.settings.dt:g} "
        f"s, in {table.elapsed:.0f} s (compilation of the kernels included). Reproduce with "
        f"`semiactive compare --cars {','.join(x.name for x in table.setups)} --out DIR`."))
    metrics = car_metrics_of(table)
    metrics["figures"] = rel
    return parts, metrics
