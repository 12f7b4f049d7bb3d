"""Report section "Ride comfort and road holding on roads" (the seed's Figs. 1-2, its law on
random and measured roads, frequency responses): ``build(out_dir, settings)`` runs
``studies.ride_study.run_ride_study``, draws its figures (``report.ride_figures``, PNG, names
prefixed ``ride_``) and returns (HTML parts, metrics); it formats what the study returned.
"""

from __future__ import annotations

import math
import pathlib
import time

import numpy as np

from .. import indicators
from ..studies import frequency as freq
from ..studies import ride
from ..studies.ride import KMH, RideSettings
from ..studies.ride_study import run_ride_study
from ..vehicle import undamped_natural_frequencies
from . import html, jsonable
from . import ride_figures as figures

__all__ = ["RideSettings", "build"]

# --- text helpers --------------------------------------------------------------------------------


def _g(value, digits=3):
    return f"{value:.{digits}g}"


def _ranges(ranges, digits=2):
    if not ranges:
        return "none"
    return ", ".join(f"{a:.{digits}f}-{b:.{digits}f}" for a, b in ranges)


def _span(values):
    """"low-high" of ``values`` to 2 decimals, or the one value."""
    low, high = f"{min(values):.2f}", f"{max(values):.2f}"
    return low if low == high else f"{low}-{high}"


def _share(ratios):
    """A range of ratios as "0.31-0.36 times", or "0.33 times"."""
    return f"{_span(ratios)} times"


def _hz(ranges):
    if not ranges:
        return "nowhere"
    return ", ".join(f"{a:.2g}-{b:.3g} Hz" if a != b else f"{a:.3g} Hz" for a, b in ranges)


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
    best_comfort = [r["gamt_best_comfort"] for r in findings]
    best_holding = [r["gamt_best_road_holding"] for r in findings]
    comfort_share = [c / h for c, h in zip(best_comfort, best_holding)]
    short_of_claim = (", which still does not reach 0.25"
                      if all(a and a[0][1] < ride.SEED_CONSISTENT_RISE[1] for a in alt) else "")
    return [
        html.section("Seed Fig. 2 on an ISO 8608 road: WP1 and WP2 against GAMT"),
        html.paragraph(
            f"{indicators.REFERENCE_NOTE} Both are 'higher is better', as in the seed. GAMT is "
            "the seed's Eq. 1, c1 / (2 m1 w01) with w01 the lower natural frequency of the "
            f"UNDAMPED two-mass system (f01 = {f_body:.3f} Hz for the Table 1 car; not the "
            f"body damping ratio); the passive {settings.c_max:g} N s/m damper has GAMT "
            f"{gamt_c_max:.3f}. "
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
            f"The best comfort (a_w, Wk-weighted) needs {_share(comfort_share)} of the damping "
            f"the best road holding needs (GAMT {_span(best_comfort)} against "
            f"{_span(best_holding)} over the speeds): the optimum GAMT hardly moves with speed "
            "because the road velocity input is white and only its level changes (sqrt(Gd v)). "
            "How wide "
            "the 'rise together' range is depends on the comfort index: with the unweighted RMS "
            "body acceleration instead of a_w (the seed does not say which [5] used), WP1 and "
            f"WP2 rise together for GAMT {'; '.join(_ranges(a) for a in alt)} at "
            f"{speeds} km/h{short_of_claim}. The seed spread column is the largest "
            "standard deviation over the seeds / mean of one case, over GAMT."),
        html.paragraph(
            "The road stops at 2.83 cycles/m (wavelengths down to 0.35 m), the usual band; "
            "ISO 8608:2016 suggests going up to 10 cycles/m. The tyre load sees those short "
            f"waves directly: for the passive {settings.c_max:g} N s/m car the spectral "
            "integrals give a "
            "tyre-load RMS "
            + ", ".join(f"{100 * (1 - b['tyre_load_ratio_ratio']):.0f} %" for b in band)
            + " lower with the usual band than with 10 cycles/m at "
            + ", ".join(f"{b['speed_kmh']:.0f}" for b in band)
            + " km/h (a_w: " + ", ".join(f"{100 * (1 - b['a_w_ratio']):.1f} %" for b in band)
            + "), so WP2 is optimistic at low speed; a point-contact tyre on 10 cycles/m "
            "would overstate the tyre load instead (real tyres envelope short waves)."),
    ]


def _tradeoff_parts(tradeoff, settings, rel, beyond, best_comfort):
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
    text = ("On the passive curve, comfort and road holding are in conflict only on the "
            "segment between the two optima (the Pareto front); below and above it, changing "
            "the damping improves or worsens both, so the seed's Fig. 1 holds for the front "
            "only. ")
    if beyond and best_comfort:
        text += ("The seed's law lies outside the passive curve at every speed: it is more "
                 "comfortable than ANY passive damping (higher WP1 than the passive comfort "
                 "optimum), and no passive GAMT beats it in both indicators; it pays in road "
                 f"holding against the {settings.c_max:g} N s/m passive damper.")
    elif beyond:
        text += "No passive GAMT beats the seed's law in both indicators."
    else:
        text += "Some passive GAMT values beat the seed's law in both indicators (see table)."
    return [
        html.section("Seed Fig. 1: the comfort / road-holding trade-off"),
        html.verdict(text, holds=beyond),
        html.figure(rel["fig1"], "WP2 against WP1: the passive car over GAMT (labels), the "
                    f"passive {settings.c_max:g} N s/m damper (square) and the seed's law on a "
                    "TwoState damper "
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


def _comparison_parts(comparison, settings, rel, holds):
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
    text = (f"On the ISO class {settings.road_class} road the seed's law lowers a_w by "
            f"{-a_w.max():.1f}-{-a_w.min():.1f} % and VDV by {-change['vdv'].max():.1f}-"
            f"{-change['vdv'].min():.1f} % at the {len(comparison.speeds)} speeds, so its "
            "'>20 % comfort advance' "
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
    study = run_ride_study(settings)
    paths = {"fig2": figures.fig_wp_vs_gamt(study.sweep, study.findings, study.gamt_c_max,
                                            settings.c_max, out / "ride_fig2_wp_vs_gamt.png"),
             "fig1": figures.fig_tradeoff(study.sweep, study.tradeoff, settings.c_max,
                                          out / "ride_fig1_tradeoff.png"),
             "freq": figures.fig_frequency_response(study.responses,
                                                    out / "ride_frequency_response.png"),
             "iso": figures.fig_iso_road(study.comparison, settings, out / "ride_iso_road.png")}
    rel = {key: pathlib.Path(path).name for key, path in paths.items()}
    elapsed = time.perf_counter() - start
    sweep, findings, claims = study.sweep, study.findings, study.claims
    comparison, tradeoff, measured = study.comparison, study.tradeoff, study.measured
    car, gamt_c_max, band, found = study.car, study.gamt_c_max, study.band, study.frequency
    responses, compute_seconds = study.responses, study.compute_seconds
    frequency_seconds = study.frequency_seconds
    parts = (_sweep_parts(sweep, findings, claims, settings, car, gamt_c_max, rel, band)
             + _tradeoff_parts(tradeoff, settings, rel, study.beyond_passive,
                               study.more_comfortable_than_any_passive)
             + _comparison_parts(comparison, settings, rel, study.iso_comfort_claim_holds)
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
        "files": rel,  # names in the output folder, which may move
        "compute_seconds": compute_seconds, "elapsed_seconds": elapsed,
    })
    return parts, metrics
