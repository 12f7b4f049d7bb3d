"""`semiactive paper`: the seed study run, drawn and judged, written to a folder."""

from __future__ import annotations

import json
import pathlib
import time
from dataclasses import asdict

from .. import __version__, _workers, plotting
from ..progress import Progress
from ..studies import compare
from ..studies import goszczak2020 as study
from ..studies import hydraulic_seed
from ..studies.hydraulic_seed import HydraulicSettings
from ..studies.ride import RideSettings
from ..vehicle import gamt
from . import compare_section, html, hydraulic_section, ride_section
from . import seed_figures as figures
from .provenance import provenance_part

def _fmt(value, digits=3):
    return f"{value:.{digits}g}"


def _band_rows(rows):
    header = ["band", "peak a passive [m/s^2]", "peak a semi-active", "change",
              "RMS a passive", "RMS a semi-active", "change", "peak x passive [m]",
              "peak x semi-active", "change"]
    body, classes = [], []
    for r in rows:
        cells, css = [r["band"]], [""]
        for signal, stats in (("body_acceleration", ("peak", "rms")),
                              ("body_displacement", ("peak",))):
            for stat in stats:
                change = r[f"{signal}_{stat}_change_percent"]
                cells += [_fmt(r[f"{signal}_{stat}_passive"]),
                          _fmt(r[f"{signal}_{stat}_semi_active"]), f"{change:+.1f} %"]
                good = change < -100 * study.CLAIMED_REDUCTION if (
                    signal, stat) == ("body_acceleration", "peak") else change < 0
                css += ["", "", "good" if good else "bad"]
        body.append(cells)
        classes.append(css)
    return header, body, classes


def _verdict_text(verdict):
    whole = verdict["whole_record_change_percent"]
    holds = verdict["bands_where_it_holds"]
    fails = verdict["bands_where_it_fails"]
    overall = ("holds" if verdict["holds_for_whole_record"] else "does not hold")
    text = (f"The seed's claim (more than 20 % lower body acceleration amplitude than the passive "
            f"suspension) {overall} for the whole variable-sinusoid record in this model: the "
            f"peak body acceleration changes by {whole:+.1f} %. ")
    if holds:
        text += f"It holds in the bands {', '.join(holds)}. "
    else:
        text += "It holds in no band of the sweep. "
    if fails:
        text += f"It does not hold in {', '.join(fails)}."
    return text


def write_paper(out_dir, settings: study.SeedSettings | None = None,
                hydraulic: HydraulicSettings | None = None,
                ride: RideSettings | None = None,
                comparison: compare.CompareSettings | None = None,
                progress: Progress | None = None,
                title: str = "The seed study reproduced", scenario=None) -> dict:
    """Run the seed study and write figures, metrics.json and report.html into ``out_dir``.

    out_dir : str or Path - output folder (created if missing)
    settings : SeedSettings - the ideal-damper part (c_min, dt, step, bands)
    hydraulic : HydraulicSettings - the hydraulic part (valve switching time, ...)
    ride : RideSettings - the ride part (ISO road, speeds, GAMT sweep, measured profile)
    comparison : CompareSettings - Part 4, every law compared; None: the defaults of
        `semiactive compare` (about 20 s warm)
    progress : Progress - announces the four stages; None: silent
    title : str - the report's title (a scenario file's ``title``) [-]
    scenario : (str, str) or None - (file name, text) of the scenario file the study was run
        from, quoted in the report; None when it came from the command line's options [-]
    """
    settings = settings or study.SeedSettings()
    progress = progress or Progress.silent()
    out = pathlib.Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    start = time.perf_counter()
    # every part's kernels, in the order the parts need them, compiled by worker processes
    # (one per core, started first: they import the package while these plans are made) while
    # the parts run: a cold run's compilation then overlaps itself. The parts run in the order
    # that needs the fewest kernels first (the ride study and the hysteresis study use only
    # the first two), not in the report's order
    _workers.start()
    study.compile_ahead(settings)
    compare.compile_ahead(comparison)
    hydraulic_seed.compile_ahead(settings)
    # the figures are laid out and written by the worker processes while the parts compute
    with plotting.rendering_in_workers():
        with progress.stage("ideal dampers: chirp, step and sine"):
            cases, paths = _ideal_runs(settings, out)
            sensitivity = study.c_min_sensitivity(cases, settings)
        passive, semi, car = cases["passive_chirp"], cases["semi_chirp"], cases["car"]
        rows = study.band_table(passive, semi, cases["chirp"], settings.band_width)
        verdict = study.claim_verdict(rows)
        step = study.step_metrics(cases["passive_step"], cases["semi_step"])
        with progress.stage("ride on ISO 8608 roads"):
            ride_parts, ride_metrics = ride_section.build(out, ride)
        with progress.stage("every control law compared"):
            compare_parts, compare_metrics = compare_section.build(
                out, compare.run_study(comparison))
        with progress.stage("hydraulic damper"):
            hydraulic_parts, hydraulic_metrics = hydraulic_section.build(out, settings,
                                                                         hydraulic)
    elapsed = time.perf_counter() - start
    f_body, f_wheel = car.natural_frequencies()
    metrics = {
        "semiactive_version": __version__, "settings": asdict(settings),
        "car": {"name": "goszczak2020", "natural_frequencies_hz": [float(f_body),
                                                                    float(f_wheel)],
                "gamt_at_c_max": float(gamt(car, settings.c_max))},
        "claim": verdict, "bands": rows, "step": step,
        "firm_share_of_time": study.switching_share(semi), "c_min_sensitivity": sensitivity,
        "suspension_deflection_peak": {
            "passive": float(passive.summary["suspension_deflection_peak"][0]),
            "semi_active": float(semi.summary["suspension_deflection_peak"][0])},
        "tyre_lift_off_share": {
            "passive": float(passive.summary["tyre_lift_off_share"][0]),
            "semi_active": float(semi.summary["tyre_lift_off_share"][0])},
        "provenance": semi.provenance, "elapsed_seconds": elapsed,
        "hydraulic": hydraulic_metrics, "ride": ride_metrics, "compare": compare_metrics,
    }
    (out / "metrics.json").write_text(json.dumps(metrics, indent=2))
    page = html.page(title,
                     _ideal_parts(metrics, settings, paths) + hydraulic_parts + ride_parts
                     + compare_parts + _scenario_parts(scenario) + provenance_part({
                         "ideal dampers": metrics["settings"],
                         "hydraulic damper": hydraulic_metrics["hydraulic_settings"],
                         "ride": ride_metrics["settings"],
                         "law comparison": compare_metrics["settings"]}), out)
    (out / "report.html").write_text(page)
    return {"metrics": metrics, "files": {k: str(v) for k, v in paths.items()}}


def _scenario_parts(scenario) -> list[str]:
    """The scenario file (name, text) quoted, when the study was run from one."""
    if scenario is None:
        return []
    name, text = scenario
    return [html.section(f"The scenario file ({name})"), html.preformatted(text)]


def _ideal_runs(settings, out):
    """(the ideal-damper runs of ``study.run_cases``, the paths of their figures in ``out``)."""
    cases = study.run_cases(settings)
    passive, semi = cases["passive_chirp"], cases["semi_chirp"]
    paths = {
        "fig05": figures.fig05_switching_periods(cases["passive_sine"], settings.sine_frequency,
                                                 out / "fig05_switching_periods.png"),
        "fig06": figures.fig06_inputs(cases["chirp"], cases["step"], passive.time,
                                      cases["passive_step"].time, out / "fig06_inputs.png"),
        "fig09": figures.fig09_passive_response(passive, cases["passive_step"], settings.c_max,
                                                out / "fig09_passive_response.png"),
        "fig14": figures.fig14_body_response(passive, semi, settings.c_max,
                                             out / "fig14_body_response.png"),
        "fig15": figures.fig15_control_system(semi, (6.0, 8.0), out / "fig15_control_system.png"),
        "claim": figures.fig_claim_by_frequency(passive, semi, cases["chirp"], settings.c_max,
                                                out / "claim_by_frequency.png"),
    }
    return cases, paths


def _ideal_parts(metrics, settings, paths):
    """HTML parts of the ideal-damper part of the report."""
    rel = {k: pathlib.Path(v).name for k, v in paths.items()}
    verdict = metrics["claim"]
    f_body, f_wheel = metrics["car"]["natural_frequencies_hz"]
    header, body, classes = _band_rows(metrics["bands"])
    sens_rows = [[_fmt(r["c_min"]), f"{r['whole_record_peak_change_percent']:+.1f} %",
                  f"{r['whole_record_rms_change_percent']:+.1f} %",
                  f"{r['top_band_peak_change_percent']:+.1f} %"]
                 for r in metrics["c_min_sensitivity"]]
    step = metrics["step"]
    step_rows = [[label, _fmt(step[k]["body_acceleration_peak"]),
                  _fmt(step[k]["body_acceleration_rms"]), _fmt(step[k]["body_displacement_peak"]),
                  _fmt(step[k]["body_jerk_peak"])]
                 for label, k in (("passive", "passive"), ("semi-active", "semi_active"))]
    parts = [
        html.paragraph(
            "Goszczak et al., 'The study of damping control in semi-active car suspension', "
            "J. Vibroengineering 22(4), 2020, rebuilt with semiactive "
            f"{metrics['semiactive_version']}. Part 1 uses ideal dampers: a linear "
            f"{settings.c_max:g} N s/m damper (passive) and a two-state damper switched by the "
            "seed's law "
            "(semi-active). Part 2 replaces them by the seed's hydraulic actuator with its "
            "damping valve and controllable bypass valve. Part 3 judges comfort and road "
            "holding on ISO 8608 roads with ISO 2631-1 weighting (the seed's Figs. 1-2 and its "
            "planned validation on real roads). Part 4 compares every control law of the "
            "library on the same roads for two cars and settles the jump of the seed law's "
            "frequency response near 7.45-7.5 Hz."),
        html.section("Part 1: ideal dampers"),
        html.section("Verdict on the seed's claim"),
        html.verdict(_verdict_text(verdict), verdict["holds_for_whole_record"]),
        html.paragraph(
            f"The body mode of the Table 1 car is at {f_body:.2f} Hz and the wheel hop at "
            f"{f_wheel:.1f} Hz. The seed's law switches the damper soft whenever the "
            "deflection grows, so around the body resonance the body is under-damped for half "
            "of every cycle and its motion grows; above the resonance the law isolates the "
            "body better than the passive damper. The switching law is homogeneous (scaling the "
            "road scales the response), so these percentages do not depend on the 0.1 m "
            "amplitude. Nothing was tuned: the soft damping is the seed's 'almost zero', "
            f"here {settings.c_min:g} N s/m ({100 * settings.c_min / settings.c_max:.0f} % of "
            "c_max), and its effect is shown below."),
        html.paragraph(
            "The seed's input is severe: on the 0.1 m sweep the suspension deflects up to "
            f"{metrics['suspension_deflection_peak']['passive']:.2f} m (passive) and "
            f"{metrics['suspension_deflection_peak']['semi_active']:.2f} m (semi-active), more "
            "than a car damper's stroke, and the total tyre load would fall to zero for "
            f"{100 * metrics['tyre_lift_off_share']['passive']:.1f} % (passive) and "
            f"{100 * metrics['tyre_lift_off_share']['semi_active']:.1f} % (semi-active) of the "
            "time. The model is linear and keeps both in contact, as the seed's does; the "
            "percentages above are those of that linear model."),
        html.figure(rel["claim"], "Peak body acceleration per half cycle of the road against "
                    "the instantaneous frequency of the sweep; the lower panel shows the change "
                    "and the seed's -20 % line."),
        html.section("Passive vs semi-active, whole record and per band of the sweep"),
        html.table(header, body, classes),
        html.paragraph("Bands are windows of the record where the road's instantaneous "
                       "frequency lies in the band. Green: acceleration peak more than 20 % "
                       "lower (the claim) or, for the other columns, lower than passive."),
        html.section("Sensitivity to the soft damping c_min"),
        html.table(["c_min [N s/m]", "peak a, whole record", "RMS a, whole record",
                    f"peak a, {metrics['bands'][-1]['band']}"], sens_rows),
        html.section("Seed Fig. 5: when the damping is high"),
        html.figure(rel["fig05"], "Spring term and damping term of the seed's Eq. 2 for a "
                    f"{settings.sine_frequency:g} Hz road sine (passive car in steady state); "
                    "shaded where they have opposite signs: there the law sets high damping."),
        html.section("Seed Fig. 6: the inputs"),
        html.figure(rel["fig06"], "Variable sinusoid (0.1 m, 0.5 to 2.5 Hz at 0.2 Hz/s) and "
                    f"step ({settings.step_height:g} m; the seed gives no height, the chirp's "
                    "amplitude is used)."),
        html.section("Seed Fig. 9: passive response"),
        html.figure(rel["fig09"], "Body displacement of the passive car on the two inputs."),
        html.section("Seed Fig. 14: body response, passive vs semi-active"),
        html.figure(rel["fig14"], "Body displacement and acceleration on the variable "
                    "sinusoid."),
        html.section("Seed Fig. 15: the control system at work"),
        html.figure(rel["fig15"], "Relative displacement, relative velocity and damper state "
                    f"(firm {100 * metrics['firm_share_of_time']:.0f} % of the time)."),
        html.section("Step input"),
        html.table(["suspension", "peak a [m/s^2]", "RMS a [m/s^2]", "peak x [m]",
                    "peak jerk [m/s^3]"], step_rows),
        html.paragraph("With ideal switching the body jerk at a switch is limited only by the "
                       "step (the force jumps); the seed's 'jerk-free switching' needs a valve "
                       "with finite switching time."),
        html.section("How this was computed"),
        html.paragraph(
            f"Compiled fixed-step engine, step and control period {settings.dt:g} s "
            "(zero-order hold, the law reads the suspension deflection and velocity only), "
            "exact discretisation of the linear mechanics between switches. The engine agrees "
            "with a scipy solve_ivp reference with event location within 0.5 % on these cases "
            "(see the test suite). Reproduce with `semiactive paper --out DIR "
            f"--c-min {settings.c_min:g}`. Computed in {metrics['elapsed_seconds']:.1f} s."),
    ]
    return parts
