"""The hydraulic part of the seed study as a report section: figures, tables and plain words.

``build(out_dir, settings)`` runs ``studies.hydraulic_seed``, draws its figures (PNG files named
``hyd_*.png`` in ``out_dir``) and returns the HTML parts (``report.html`` snippets, to append to
a page) and a JSON-serialisable metrics dict. The figure functions only draw computed results.
"""

from __future__ import annotations

import pathlib
import time

import numpy as np

from ..studies import goszczak2020 as seed
from ..studies import hydraulic_seed as study
from . import html, jsonable
from .hydraulic_figures import (
    cfl_label,
    fig_bypass,
    fig_control_system,
    fig_force_velocity,
    fig_passive_response,
    fig_semi_active,
    fig_valve_time,
)


def _percent(value, digits=1):
    return f"{value:+.{digits}f} %"


def _g(value, digits=3):
    return f"{value:.{digits}g}"


def _metrics(out, hydraulic, elapsed):
    curves, passive, bypass, valve = out.curves, out.passive, out.bypass, out.valve
    chirp_jerk = [r["chirp_jerk_peak"] for r in valve["rows"] if r["time_constant"] > 0]
    step_jerk = [r["step_jerk_peak"] for r in valve["rows"] if r["time_constant"] > 0]
    rows = []
    for r in valve["rows"]:
        rows.append({k: v for k, v in r.items() if k not in ("claim", "keeps_ideal")}
                    | {"claim_bands_where_it_holds": r["claim"]["bands_where_it_holds"],
                       "claim_whole_record_change_percent":
                           r["claim"]["whole_record_change_percent"],
                       "keeps_ideal_result": r["keeps_ideal"]["keeps"]})
    keeps = [r["time_constant"] for r in valve["rows"] if r["keeps_ideal"]["keeps"]]
    return jsonable({
        "hydraulic_settings": out.hydraulic_settings,
        "linear_coefficient": curves["linear_coefficient"],
        "force_curves": curves["rows"],
        "turbulent_sizing_stiffness_vs_viscosity": [
            {"kinematic_viscosity": nu, "stiffness_ratio": ratio}
            for nu, ratio in out.turbulent_stiffness],
        "passive": {"metrics": passive["metrics"], "changes_percent": passive["changes"],
                    "diagnostics": passive["diagnostics"]},
        "bypass": {k: bypass[k] for k in ("curve_difference", "coefficient_closed",
                                          "coefficient_open", "command_difference", "metrics",
                                          "changes", "open_vs_linear")},
        "valve_time": {
            "rows": rows, "passive": valve["passive"],
            "ideal_damper_verdict": valve["ideal_verdict"],
            "claim_at_valve_time_constant": valve["claim"]["verdict"],
            "chirp_jerk_decreases_monotonically": study.monotonic(chirp_jerk),
            "step_jerk_decreases_monotonically": study.monotonic(step_jerk),
            "time_constants_keeping_ideal_result": keeps,
            "ideal_valve_jerk": valve["ideal_valve_jerk_dt"],
            "coarse_fine_acceleration_difference": valve["coarse_fine_acceleration_difference"],
            "diagnostics": valve["diagnostics"]},
        "switching": {m: v for m, v in out.switching.items()
                      if not isinstance(v, np.ndarray)},
        "elapsed_seconds": elapsed,
    })


def _trap_text(out):
    curves, passive = out.curves, out.passive
    hyd = out.hydraulic_settings
    default = study.curve_row(curves, "consistent", hyd["default_critical_flow_number"])
    laminar = study.curve_row(curves, "consistent", hyd["laminar_critical_flow_number"])
    turbulent = study.curve_row(curves, "turbulent", hyd["laminar_critical_flow_number"])
    ch, st = passive["changes"]["chirp"], passive["changes"]["step"]
    stiff = out.turbulent_stiffness
    cfl_1e4 = study.curve_row(curves, "consistent", 1e4)
    cfl_1e5 = study.curve_row(curves, "consistent", 1e5)

    def worst(metric):
        return max(abs(ch["laminar"][metric]), abs(st["laminar"][metric]))

    return [
        html.paragraph(
            "The seed sized its damping valve from a characteristic point, Q_c = 68.64 L/min at "
            "dp_c = 1.92 MPa (Eqs. 6-8), i.e. 1.0 m/s and 2196 N: the linear damper it meant "
            f"to reproduce is c = A^2 dp_c / Q_c = {curves['linear_coefficient']:.1f} N s/m. The "
            "valve's flow law (the flow-number law of Amesim's orifices) is laminar, flow "
            "proportional to pressure drop, while the flow number is small compared with the "
            "critical flow number (CFL), and turbulent, flow proportional to the square root "
            "of the pressure drop, above it."),
        html.paragraph(
            f"With the default CFL 1000 the characteristic point has a flow number of "
            f"{default['flow_number']:,.0f}, {default['tanh_argument']:.0f} times the laminar "
            "limit: it is deep in the turbulent range, and the law is laminar only below "
            f"{100 * default['transition_speed']:.1f} cm/s. A valve sized there is a "
            "quadratic damper that matches the linear one only at 1 m/s: its force is "
            f"{default['ratio_at_0.1']:.2f} times the linear force at 0.1 m/s, "
            f"{default['ratio_at_1']:.3f} at 1 m/s and {default['ratio_at_2']:.2f} at 2 m/s "
            f"(its coefficient at rest is {default['laminar_coefficient']:.0f} N s/m). The "
            "passive car responds differently: on the variable sinusoid the RMS body "
            f"acceleration changes by {_percent(ch['default']['body_acceleration_rms'])} and "
            f"its peak by {_percent(ch['default']['body_acceleration_peak'])}; on the step, "
            "where the suspension first moves fast and then slowly, by "
            f"{_percent(st['default']['body_acceleration_rms'])} (RMS) and "
            f"{_percent(st['default']['body_acceleration_peak'])} (peak), with "
            f"{_percent(st['default']['body_displacement_peak'])} overshoot of the body. This "
            "is the seed's Fig. 9 mismatch."),
        html.paragraph(
            "Raising the CFL to 1e6 moves the point into the laminar range (flow number "
            f"{laminar['flow_number']:,.0f}, {laminar['tanh_argument']:.2f} of the limit; the "
            f"sized orifice grows from {1e3 * default['orifice_diameter']:.1f} mm to "
            f"{1e3 * laminar['orifice_diameter']:.1f} mm) and the damper is linear within "
            f"{100 * laminar['max_deviation']:.2f} % up to 2 m/s. The passive runs then agree "
            f"with the linear damper within {worst('body_acceleration_rms'):.2f} % (RMS body "
            f"acceleration) and {worst('body_acceleration_peak'):.2f} % (peak), the seed's "
            "Fig. 10. Intermediate values do not help: at CFL 1e4 the damper is still "
            f"quadratic ({cfl_1e4['ratio_at_0.1']:.2f} at 0.1 m/s), at CFL 1e5 within "
            f"{100 * cfl_1e5['max_deviation']:.0f} %."),
        html.paragraph(
            "This works only if the orifice is re-sized with the full law at the new CFL "
            "('consistent' sizing). Sizing it with the turbulent formula A_o = Q_c / (Cq_max "
            f"sqrt(2 dp_c / rho)) keeps the {1e3 * turbulent['orifice_diameter']:.1f} mm "
            "orifice, which at CFL 1e6 is laminar and "
            f"{turbulent['ratio_at_1']:.0f} times too stiff ({turbulent['ratio_at_0.1']:.1f} "
            f"at 0.1 m/s, {turbulent['ratio_at_2']:.1f} at 2 m/s, with 20 cSt oil; the factor "
            f"is proportional to the viscosity: {stiff[0][1]:.0f} at 10 cSt, "
            f"{stiff[-1][1]:.0f} at 60 cSt). The passive car would then show "
            f"{_percent(ch['laminar_turbulent_sizing']['body_acceleration_peak'], 0)} peak "
            "body acceleration on the sinusoid and "
            f"{_percent(st['laminar_turbulent_sizing']['body_acceleration_rms'], 0)} RMS on the "
            "step, nothing like the coinciding curves of the seed's Fig. 10. Which sizing "
            "Amesim applies is not documented in the seed or here: that it re-sizes "
            "consistently is inferred from the seed's Fig. 10."),
    ]


def _curve_table(curves):
    header = ["CFL", "sizing", "orifice [mm]", "flow number at the point",
              "2 lambda / CFL", "F / F_lin at 0.1 m/s", "at 1 m/s", "at 2 m/s",
              "max |F / F_lin - 1| to 2 m/s"]
    rows, classes = [], []
    for r in curves["rows"]:
        rows.append([cfl_label(r["critical_flow_number"]), r["sizing"],
                     f"{1e3 * r['orifice_diameter']:.2f}", f"{r['flow_number']:,.0f}",
                     _g(r["tanh_argument"]), f"{r['ratio_at_0.1']:.3f}",
                     f"{r['ratio_at_1']:.3f}", f"{r['ratio_at_2']:.3f}",
                     f"{100 * r['max_deviation']:.2f} %"])
        classes.append([""] * 8 + ["good" if r["max_deviation"] < 0.01 else "bad"])
    return html.table(header, rows, classes)


def _passive_table(passive):
    names = {"linear": f"linear {passive['linear_coefficient']:.1f} N s/m",
             "default": "hydraulic CFL 1000",
             "laminar": "hydraulic CFL 1e6", "laminar_turbulent_sizing":
             "hydraulic CFL 1e6, turbulent sizing"}
    header = ["input", "damper", "RMS a [m/s^2]", "change", "peak a [m/s^2]", "change",
              "RMS x [m]", "change", "peak x [m]", "change"]
    rows, classes = [], []
    for road in ("chirp", "step"):
        for key, label in names.items():
            m, c = passive["metrics"][road][key], passive["changes"][road][key]
            cells, css = [("variable sinusoid" if road == "chirp" else "step"), label], ["", ""]
            for metric in ("body_acceleration_rms", "body_acceleration_peak",
                           "body_displacement_rms", "body_displacement_peak"):
                cells += [_g(m[metric]), "" if key == "linear" else _percent(c[metric], 2)]
                css += ["", "" if key == "linear" else
                        ("good" if abs(c[metric]) < 1.0 else "bad")]
            rows.append(cells)
            classes.append(css)
    return html.table(header, rows, classes)


def _bypass_parts(bypass, rel):
    m = bypass["metrics"]
    rows = []
    for road, label in (("chirp", "variable sinusoid"), ("step", "step")):
        for state in ("closed", "open"):
            rows.append([label, f"{state}, k = {0 if state == 'closed' else 1}",
                         _g(m[road][state]["body_acceleration_rms"]),
                         _g(m[road][state]["body_acceleration_peak"]),
                         _g(m[road][state]["body_displacement_peak"]),
                         _g(m[road][state]["suspension_velocity_peak"])])
    ratio = bypass["coefficient_open"] / bypass["coefficient_closed"]
    open_vs_linear = max(abs(v) for d in bypass["open_vs_linear"].values() for v in d.values())
    return [
        html.section("Seed Fig. 12: bypass closed (k = 0) and open (k = 1)"),
        html.paragraph(
            "The open bypass passes the characteristic flow at 1 % of the characteristic "
            f"pressure drop: at 1 m/s the damper's coefficient falls from "
            f"{bypass['coefficient_closed']:.0f} N s/m (closed) to "
            f"{bypass['coefficient_open']:.1f} N s/m (open), {100 * ratio:.1f} % of it: almost "
            "no damping, as the seed says. No control law holds the bypass open (Passive "
            "closes it), so the open runs use a damper whose bypass is fully open at every "
            "command (leakage fraction 1). That this is the same thing was checked, not "
            "assumed: its force law at k = 0 equals the normal damper's at k = 1 "
            + ("exactly" if bypass["curve_difference"] == 0.0 else
               f"to {bypass['curve_difference']:.1g} (relative)")
            + ", driving it with the seed's switching law instead of Passive changes the "
            f"body acceleration by {bypass['command_difference']:.1g} of its peak (the "
            "command has nothing left to change), and its runs agree with a linear damper of "
            f"the open coefficient within {open_vs_linear:.2f} %."),
        html.figure(rel, "Bypass closed vs open: force-velocity curves (log scale) and the body "
                    "displacement of the passive car on both inputs. With the bypass open the "
                    "body resonance is almost undamped (no bump stops are modelled)."),
        html.table(["input", "bypass", "RMS a [m/s^2]", "peak a [m/s^2]", "peak x [m]",
                    "peak suspension speed [m/s]"], rows),
    ]


def _band_comparison(valve):
    """Per-band change of the peak body acceleration: ideal damper vs hydraulic valves."""
    keep = [r for r in valve["rows"] if r["time_constant"] in (0.0, 0.005, 0.01, 0.02)]
    ideal_bands = valve["ideal_rows"]
    header = ["band", "ideal two-state"] + [
        f"hydraulic, valve {1e3 * r['time_constant']:g} ms" for r in keep]
    tables = [valve["claims"][r["time_constant"]]["rows"] for r in keep]
    rows, classes = [], []
    key = "body_acceleration_peak_change_percent"
    for j, band in enumerate(ideal_bands):
        values = [band[key]] + [t[j][key] for t in tables]
        rows.append([band["band"]] + [_percent(v) for v in values])
        classes.append([""] + ["good" if v < -100 * seed.CLAIMED_REDUCTION else "bad"
                               for v in values])
    return html.table(header, rows, classes)


def _valve_table(valve):
    header = ["valve time constant [ms]", "peak jerk, sinusoid [m/s^3]", "peak a", "RMS a",
              "peak jerk, step [m/s^3]", "peak a", "RMS a", "claim holds in"]
    p = valve["passive"]
    rows = [["passive (linear)", _g(p["chirp"]["jerk_peak"]),
             _g(p["chirp"]["acceleration_peak"]), _g(p["chirp"]["acceleration_rms"]),
             _g(p["step"]["jerk_peak"]), _g(p["step"]["acceleration_peak"]),
             _g(p["step"]["acceleration_rms"]), ""]]
    classes = [[""] * 8]
    for r in valve["rows"]:
        ideal = r["time_constant"] == 0.0
        cells = [("0 (ideal valve)" if ideal else f"{1e3 * r['time_constant']:g}"),
                 (f"{_g(r['chirp_jerk_peak'])} (grows as 1/dt)" if ideal
                  else _g(r["chirp_jerk_peak"])),
                 _percent(r["chirp_acceleration_peak_change_percent"]),
                 _percent(r["chirp_acceleration_rms_change_percent"]),
                 (f"{_g(r['step_jerk_peak'])} (grows as 1/dt)" if ideal
                  else _g(r["step_jerk_peak"])),
                 _percent(r["step_acceleration_peak_change_percent"]),
                 _percent(r["step_acceleration_rms_change_percent"]),
                 ", ".join(r["claim"]["bands_where_it_holds"]) or "no band"]
        rows.append(cells)
        classes.append(["", "", "good" if r["chirp_acceleration_peak_change_percent"] < 0
                        else "bad", "good" if r["chirp_acceleration_rms_change_percent"] < 0
                        else "bad", "", "good" if r["step_acceleration_peak_change_percent"] < 0
                        else "bad", "good" if r["step_acceleration_rms_change_percent"] < 0
                        else "bad", "good" if r["keeps_ideal"]["keeps"] else "bad"])
    return html.table(header, rows, classes)


def _valve_text(valve, switching, hydraulic):
    rows = {round(1e3 * r["time_constant"], 6): r for r in valve["rows"]}
    taus = sorted(t for t in rows if t > 0)
    first, last = rows[taus[0]], rows[taus[-1]]
    p = valve["passive"]
    chirp_jerk = [rows[t]["chirp_jerk_peak"] for t in taus]
    step_jerk = [rows[t]["step_jerk_peak"] for t in taus]
    chirp_mono = study.monotonic(chirp_jerk)
    step_mono = study.monotonic(step_jerk)
    s = switching
    keeps = [t for t in sorted(rows) if rows[t]["keeps_ideal"]["keeps"]]
    lost = [t for t in sorted(rows) if not rows[t]["keeps_ideal"]["keeps"]]
    openings = sum(r["chirp_jerk_peak_while_opening"] for r in rows.values())
    step_openings = sum(r["step_jerk_peak_while_opening"] for r in rows.values())
    step_peaks = [rows[t]["step_acceleration_peak_change_percent"] for t in taus]
    worst_step = taus[int(np.argmax(step_jerk[1:])) + 1] if len(taus) > 1 else taus[0]
    text = [
        html.paragraph(
            f"A real bypass valve opens and closes in milliseconds. Its area is modelled as a "
            "first-order lag behind the command (time constant tau, the ideal valve is 0) and "
            f"tau was swept from {taus[0]:g} to {taus[-1]:g} ms in one batch per input. With "
            f"the ideal valve the body jerk at a switch is limited only by the time step (it "
            f"reached {_g(valve['ideal_valve_jerk_dt']['chirp_jerk_peak'])} m/s^3 at dt = "
            f"{valve['ideal_valve_jerk_dt']['dt']:g} s and grows as 1/dt). With a finite "
            "valve it converges: on the variable sinusoid the peak body jerk falls "
            f"{'monotonically' if chirp_mono else 'but not monotonically'} from "
            f"{_g(first['chirp_jerk_peak'])} m/s^3 at {taus[0]:g} ms to "
            f"{_g(rows.get(5.0, first)['chirp_jerk_peak'])} at 5 ms and "
            f"{_g(last['chirp_jerk_peak'])} at {taus[-1]:g} ms, roughly as 1/tau, against "
            f"{_g(p['chirp']['jerk_peak'])} m/s^3 for the passive car: even a {taus[-1]:g} ms "
            f"valve leaves {last['chirp_jerk_peak'] / p['chirp']['jerk_peak']:.0f} times the "
            "passive jerk. The price is the acceleration: the lagging valve damps in the wrong "
            "part of the cycle, so the peak body acceleration rises from "
            f"{_percent(first['chirp_acceleration_peak_change_percent'])} to "
            f"{_percent(last['chirp_acceleration_peak_change_percent'])} of passive and the "
            f"RMS from {_percent(first['chirp_acceleration_rms_change_percent'])} to "
            f"{_percent(last['chirp_acceleration_rms_change_percent'])}."),
        html.paragraph(
            "Why the jerk stays high: the damping coefficient does not follow the valve "
            "evenly. The open bypass passes about a hundred times the flow of the closed "
            "damping valve, so a few per cent of opening already removes most of the damping. "
            f"After an open command c_eq drops from 90 % to 10 % in {s['opening_over_tau']:.2f} "
            f"tau, after a close command it rises in {s['closing_over_tau']:.1f} tau. The peak "
            f"jerk falls on an opening in {openings} of the {len(rows)} runs on the "
            f"sinusoid and {step_openings} of {len(rows)} on the step: the seed's law opens the "
            "bypass when the relative displacement crosses zero, where the relative speed, "
            "and hence the damping force that vanishes, is largest."),
        html.paragraph(
            f"On the step the peak jerk "
            f"{'decreases monotonically' if step_mono else 'does not fall monotonically'} "
            f"with tau ({_g(first['step_jerk_peak'])} m/s^3 at {taus[0]:g} ms, "
            f"{_g(rows[worst_step]['step_jerk_peak'])} at {worst_step:g} ms, "
            f"{_g(last['step_jerk_peak'])} at {taus[-1]:g} ms; passive "
            f"{_g(p['step']['jerk_peak'])}): after a single input the peak is one switching "
            "event, and where in the rebound it falls depends on the lag. (The jerk of the "
            f"ideal road step itself, which is unbounded, is left out: the first "
            f"{1e3 * study.STEP_EXCLUSION:g} ms after the step.) The seed's law keeps the "
            "bypass open while the wheel is pushed up, so the peak body acceleration on the "
            f"step is {_percent(max(step_peaks), 0)} to {_percent(min(step_peaks), 0)} from "
            "passive for every valve, but the RMS over the 5 s goes from "
            f"{_percent(first['step_acceleration_rms_change_percent'])} at {taus[0]:g} ms to "
            f"{_percent(last['step_acceleration_rms_change_percent'])} at {taus[-1]:g} ms: a "
            "slow valve leaves the body ringing."),
    ]
    keep_text = (", ".join(f"{t:g}" for t in keeps) + " ms") if keeps else "no valve"
    lost_text = (", ".join(f"{t:g}" for t in lost) + " ms") if lost else "none"
    return text, keep_text, lost_text


def build(out_dir: pathlib.Path, settings: seed.SeedSettings | None = None,
          hydraulic: study.HydraulicSettings | None = None) -> tuple[list[str], dict]:
    """Run the hydraulic part of the seed study and draw it.

    out_dir : pathlib.Path - folder for the figures (created if missing)
    settings : goszczak2020.SeedSettings - the seed study's settings (dt, step, bands, c_min)
    hydraulic : hydraulic_seed.HydraulicSettings - the hydraulic settings (valve time
        constant 0.005 s by default)
    Returns (HTML parts from ``report.html``, JSON-serialisable metrics dict).
    """
    settings = settings or seed.SeedSettings()
    hydraulic = hydraulic or study.HydraulicSettings()
    out = pathlib.Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    start = time.perf_counter()
    result = study.run(settings, hydraulic)
    valve = result.valve
    tau = hydraulic.valve_time_constant
    paths = {
        "curves": fig_force_velocity(result.curves, out / "hyd_force_velocity.png"),
        "passive": fig_passive_response(result.passive, out / "hyd_fig09_fig10_passive.png"),
        "bypass": fig_bypass(result.bypass, out / "hyd_fig12_bypass.png"),
        "fig14": fig_semi_active(valve, tau, result.curves["linear_coefficient"],
                                 out / "hyd_fig14_body_response.png"),
        "fig15": fig_control_system(valve, tau, (6.0, 8.0), out / "hyd_fig15_control.png"),
        "valve": fig_valve_time(valve, result.switching, out / "hyd_valve_time.png"),
    }
    elapsed = time.perf_counter() - start
    metrics = _metrics(result, hydraulic, elapsed)
    metrics["figures"] = {k: p.name for k, p in paths.items()}
    parts = _parts(result, hydraulic, {k: p.name for k, p in paths.items()}, elapsed)
    return parts, metrics


def _parts(result, hydraulic, rel, elapsed):
    valve, hyd = result.valve, result.hydraulic_settings
    linear = result.curves["linear_coefficient"]
    tau = hydraulic.valve_time_constant
    claim = valve["claim"]["verdict"]
    ideal = valve["ideal_verdict"]
    valve_text, keep_text, lost_text = _valve_text(valve, result.switching, hydraulic)
    row = next(r for r in valve["rows"] if r["time_constant"] == tau)
    linear_row = study.curve_row(result.curves, "consistent",
                                 hyd["laminar_critical_flow_number"])
    verdict_text = (
        f"With the hydraulic damper (CFL 1e6, consistent sizing) and a {1e3 * tau:g} ms bypass "
        "valve the seed's claim "
        f"{'holds' if claim['holds_for_whole_record'] else 'does not hold'} "
        "for the whole variable-sinusoid record: the peak body acceleration changes by "
        f"{_percent(claim['whole_record_change_percent'])} (ideal two-state damper: "
        f"{_percent(ideal['whole_record_change_percent'])}). It holds in "
        f"{', '.join(claim['bands_where_it_holds']) or 'no band'} (ideal damper: "
        f"{', '.join(ideal['bands_where_it_holds']) or 'no band'}). The ideal-damper result, a "
        "reduction only above the body resonance, survives valves of "
        f"{keep_text}; with {lost_text} it is lost.")
    parts = [
        html.section("Hydraulic damper: the default-parameter trap (seed Figs. 7-10)"),
        html.verdict(
            "The seed's diagnosis holds in this model: Amesim's default critical flow number "
            "makes its valve a quadratic damper, "
            f"not the {linear:.1f} N s/m one it was sized to be; raising it to 1e6 makes it "
            "linear "
            f"within {100 * linear_row['max_deviation']:.2f} % "
            "up to 2 m/s, provided the orifice is re-sized with the full law.", True),
        *_trap_text(result),
        html.figure(rel["curves"], "Force-velocity curves of the seed's damper (bypass closed) "
                    f"for critical flow numbers 1e2 to 1e6 against the linear {linear:.1f} N s/m "
                    "damper, and their ratio to it for both sizing rules (log scale)."),
        _curve_table(result.curves),
        html.figure(rel["passive"], "Seed Figs. 9 and 10: the passive car with the linear "
                    "damper and with the hydraulic damper at CFL 1000 and 1e6 (the 1e6 curve "
                    "lies on the linear one). The step is shown from 0.5 s to 4 s."),
        _passive_table(result.passive),
        *_bypass_parts(result.bypass, rel["bypass"]),
        html.section("Seed Figs. 14-15 with the hydraulic damper and a real valve"),
        html.verdict(verdict_text, claim["holds_for_whole_record"]),
        html.figure(rel["fig14"], f"Body displacement and acceleration on the variable "
                    f"sinusoid: linear passive damper vs the hydraulic damper whose bypass the "
                    f"seed's law switches through a {1e3 * tau:g} ms valve (peak acceleration "
                    f"{_percent(row['chirp_acceleration_peak_change_percent'])}, RMS "
                    f"{_percent(row['chirp_acceleration_rms_change_percent'])})."),
        html.figure(rel["fig15"], "The control system at work: the valve's opening lags its "
                    f"command ({1e3 * tau:g} ms), firm {100 * row['firm_share']:.0f} % of "
                    "the time."),
        html.paragraph("Change of the peak body acceleration from passive per band of the "
                       "sweep (green: more than 20 % lower, the seed's claim)."),
        _band_comparison(valve),
        html.section("Valve switching time: body jerk and acceleration"),
        *valve_text,
        html.figure(rel["valve"], "a) Peak body jerk and b) change of peak and RMS body "
                    "acceleration from passive against the valve time constant, on the "
                    "variable sinusoid and the step; c) equivalent damping coefficient at "
                    "1 m/s after an open and a close command, time in units of tau."),
        _valve_table(valve),
        html.paragraph(
            f"How this was computed: compiled fixed-step engine (RK4, the valve opening "
            f"integrated exactly between steps, the hydraulic force from a c_eq table up to "
            f"{hyd['max_speed']:g} m/s), the seed's car, inputs and dt "
            f"{result.settings['dt']:g} s; the switching-time runs at dt "
            f"{hyd['jerk_dt']:g} s, where the peak jerk is converged within about 2 % (the "
            "accelerations at the two steps agree within "
            f"{100 * valve['coarse_fine_acceleration_difference']:.1f} %). The linear "
            f"reference is {linear:.1f} N s/m, A^2 dp_c / Q_c, which the seed rounds to "
            f"{result.settings['c_max']:g}. "
            f"Computed in {elapsed:.1f} s."),
    ]
    return parts
