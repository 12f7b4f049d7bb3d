"""The hydraulic part of the seed study (Goszczak et al. 2020, section 3, Figs. 7-15).

The seed replaced its linear damper by a hydraulic actuator with a damping valve sized from a
characteristic point (Eqs. 6-8: Q_c = 68.64 L/min at dp_c = 1.92 MPa), then added a bypass
valve switched by its law. Its hydraulic runs matched the linear damper only after raising
Amesim's critical flow number from the default 1000 to 1e6 (Figs. 9-10). This module computes,
from ``sa.dampers.Hydraulic`` runs, what that trap is, how big it is, and what a real valve's
switching time does to the seed's result; it returns plain numbers, arrays and Results.
Figures and HTML live in ``semiactive.report.hydraulic_section``. Nothing is tuned: every
verdict is computed from the runs.

Conventions: SI units; "linear" is the damper c = A^2 dp_c / Q_c (2194.7 N s/m for the seed's
actuator, the seed rounds to 2200) that the valve was meant to reproduce; percentages are
100 (hydraulic / linear - 1).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

import semiactive as sa
from semiactive import hydraulics
from semiactive._validation import check_choice, check_number
from semiactive.exceptions import ParameterError
from semiactive.simulate import compile_ahead as start_compiling

from . import goszczak2020 as seed
from .change import percent

CURVE_SPEEDS = (0.1, 1.0, 2.0)
"""Speeds at which force ratios to the linear damper are reported [m/s]."""
PASSIVE_METRICS = ("body_acceleration_rms", "body_acceleration_peak", "body_displacement_rms",
                   "body_displacement_peak", "suspension_velocity_peak")
"""Summary metrics compared between the linear and the hydraulic passive runs."""
STEP_EXCLUSION = 1e-3
"""Window after an ideal road step left out of the peak jerk [s]: the road jumps there, so the
sampled jerk grows as 1/dt and says nothing about the damper."""


@dataclass(frozen=True)
class HydraulicSettings:
    """Settings of the hydraulic part of the seed study (the car, inputs and dt of the ideal
    part come from ``goszczak2020.SeedSettings``).

    valve_time_constant : float - bypass valve time constant of the seed's hydraulic
        semi-active run (Figs. 14-15) [s]
    time_constants : tuple of float - valve time constants of the switching-time study; the
        ideal valve (0) and ``valve_time_constant`` are always added [s]
    critical_flow_numbers : tuple of float - critical flow numbers of the force curves [-]
    default_critical_flow_number : float - Amesim's default critical flow number [-]
    laminar_critical_flow_number : float - the seed's raised critical flow number [-]
    curve_max_speed : float - last speed of the force-velocity curves [m/s]
    curve_points : int - number of speeds of the force-velocity curves [-]
    jerk_dt : float - step of the switching-time runs; finer than the study's dt because the
        jerk of a valve switching in a few ms needs it (peak jerk converged within ~2 %) [s]
    max_speed : float - speed range of the hydraulic force table (the soft damper on the
        step reaches ~8.4 m/s) [m/s]
    """

    valve_time_constant: float = 0.005
    time_constants: tuple = (0.002, 0.003, 0.004, 0.005, 0.0075, 0.01, 0.0125, 0.015, 0.0175,
                             0.02)
    critical_flow_numbers: tuple = (1e2, 1e3, 1e4, 1e5, 1e6)
    default_critical_flow_number: float = hydraulics.CRITICAL_FLOW_NUMBER
    laminar_critical_flow_number: float = 1e6
    curve_max_speed: float = 2.0
    curve_points: int = 400
    jerk_dt: float = 2.5e-5
    max_speed: float = 12.0

    def __post_init__(self):
        owner = "HydraulicSettings"
        for name, unit in (("valve_time_constant", "s"), ("default_critical_flow_number", "-"),
                           ("laminar_critical_flow_number", "-"), ("curve_max_speed", "m/s"),
                           ("jerk_dt", "s"), ("max_speed", "m/s")):
            rule = "non_negative" if name == "valve_time_constant" else "positive"
            value = check_number(owner, name, getattr(self, name), rule, unit)
            if np.ndim(value):
                raise ParameterError(f"{owner}: `{name}` must be a scalar, not an array")
            object.__setattr__(self, name, value)
        for name, rule, unit in (("time_constants", "non_negative", "s"),
                                 ("critical_flow_numbers", "positive", "-")):
            values = np.atleast_1d(check_number(owner, name, getattr(self, name), rule, unit))
            if values.ndim != 1:
                raise ParameterError(f"{owner}: `{name}` must be a flat sequence of numbers")
            object.__setattr__(self, name, tuple(float(v) for v in values))
        if not isinstance(self.curve_points, (int, np.integer)) or self.curve_points < 10:
            raise ParameterError(f"{owner}: `curve_points`={self.curve_points!r} must be an "
                                 "integer >= 10, e.g. 400")

    def study_time_constants(self) -> np.ndarray:
        """Time constants of the switching-time batch: the ideal valve 0, the study's values
        and ``valve_time_constant``, sorted and unique [s]."""
        return np.unique(np.array((0.0, self.valve_time_constant, *self.time_constants)))


# ---------------------------------------------------------------- damper and force curves


def seed_damper(critical_flow_number=1e6, sizing="consistent", *, max_speed=12.0,
                **changes) -> sa.dampers.Hydraulic:
    """The seed's hydraulic damper (the goszczak2020 parameter set's ``[hydraulic]``).

    critical_flow_number : float - critical flow number of both valves [-]
    sizing : str - "consistent" or "turbulent" sizing of the damping orifice [-]
    max_speed : float - speed range of its force law in the engine [m/s]
    changes : further ``Hydraulic`` fields (time_constant [s], leakage_fraction [-], ...)
    """
    return sa.dampers.Hydraulic(critical_flow_number=critical_flow_number, sizing=sizing,
                                max_speed=max_speed, **changes)


def linear_equivalent_coefficient(damper: sa.dampers.Hydraulic) -> float:
    """Coefficient of the linear damper the valve is sized to reproduce, A^2 dp_c / Q_c
    (2194.7 for the seed) [N s/m]."""
    return float(damper.active_area ** 2 * damper.pressure_drop / damper.flow_rate)


def characteristic_point(damper: sa.dampers.Hydraulic) -> dict:
    """Where the seed's characteristic point lies on the damping orifice's law.

    Returns speed Q_c / A [m/s], force A dp_c [N], orifice diameter [m], flow number lambda at
    dp_c [-], 2 lambda / lambda_crit [-] (tanh argument: >> 1 turbulent, << 1 laminar), the
    flow coefficient there over Cq_max [-], the damper's laminar (v -> 0) coefficient [N s/m]
    and ``transition_speed``, the speed at which 2 lambda / lambda_crit = 1 (bypass closed):
    the law is laminar well below it, turbulent well above it [m/s].
    """
    diameter = float(damper.damping_valve_diameter)
    rho, nu = damper.density, damper.kinematic_viscosity
    number = float(hydraulics.flow_number(damper.pressure_drop, diameter, rho, nu))
    argument = 2.0 * number / float(damper.critical_flow_number)
    # 2 lambda / lambda_crit = 1 at dp = rho / 2 (lambda_crit nu / (2 d))^2
    transition_drop = 0.5 * rho * (damper.critical_flow_number * nu / (2.0 * diameter)) ** 2
    transition_flow = hydraulics.orifice_flow(transition_drop, diameter, rho, nu,
                                              damper.max_flow_coefficient,
                                              damper.critical_flow_number)
    return {"speed": float(damper.flow_rate / damper.active_area),
            "transition_speed": float(transition_flow / damper.active_area),
            "force": float(damper.active_area * damper.pressure_drop),
            "orifice_diameter": diameter, "flow_number": number,
            "tanh_argument": argument, "flow_coefficient_ratio": float(np.tanh(argument)),
            "laminar_coefficient": float(damper.equivalent_coefficient(0.0))}


def force_curves(settings: HydraulicSettings | None = None) -> dict:
    """Force-velocity curves of the seed's damper (bypass closed) for every critical flow
    number and both sizing rules, against the linear damper.

    Returns ``velocity`` (n_v,) [m/s], ``linear_force`` (n_v,) [N], ``linear_coefficient``
    [N s/m], ``critical_flow_numbers`` (n_cfl,) [-], ``force[sizing]`` (n_cfl, n_v) [N] and
    ``rows``: one dict per (sizing, critical flow number) with the force ratios to linear at
    ``CURVE_SPEEDS``, the largest |ratio - 1| over (0, curve_max_speed] and the characteristic
    point (see ``characteristic_point``).
    """
    settings = settings or HydraulicSettings()
    velocity = np.linspace(0.0, settings.curve_max_speed, settings.curve_points + 1)[1:]
    numbers = np.array(settings.critical_flow_numbers)
    linear = linear_equivalent_coefficient(seed_damper())
    out = {"velocity": velocity, "linear_force": linear * velocity, "linear_coefficient": linear,
           "critical_flow_numbers": numbers, "force": {}, "rows": []}
    for sizing in sa.dampers.SIZING_RULES:
        forces = []
        for number in numbers:
            damper = seed_damper(number, sizing)
            force = damper.force(velocity)
            forces.append(force)
            ratio = force / (linear * velocity)
            out["rows"].append({
                "sizing": sizing, "critical_flow_number": float(number),
                **{f"ratio_at_{v:g}": float(damper.force(v) / (linear * v)) for v in CURVE_SPEEDS},
                "max_deviation": float(np.max(np.abs(ratio - 1.0))),
                **characteristic_point(damper)})
        out["force"][sizing] = np.array(forces)
    return out


def curve_row(curves: dict, sizing: str, critical_flow_number: float) -> dict:
    """The row of ``force_curves(...)["rows"]`` for one sizing and critical flow number."""
    check_choice("curve_row", "sizing", sizing, sa.dampers.SIZING_RULES)
    for row in curves["rows"]:
        if row["sizing"] == sizing and row["critical_flow_number"] == critical_flow_number:
            return row
    computed = sorted({r["critical_flow_number"] for r in curves["rows"]})
    raise ParameterError(f"curve_row: no curve for critical_flow_number="
                         f"{critical_flow_number!r}; computed: {computed}")


def turbulent_sizing_stiffness(critical_flow_number=1e6, viscosities=(1e-5, 2e-5, 6e-5)):
    """How much too stiff turbulent sizing makes the closed damper at low speed: laminar
    coefficient over the linear one, for oil kinematic viscosities [m^2/s] -> list of
    (viscosity [m^2/s], ratio [-]). The ratio grows linearly with the viscosity."""
    rows = []
    for nu in viscosities:
        damper = seed_damper(critical_flow_number, "turbulent", kinematic_viscosity=nu)
        rows.append((float(nu), float(damper.equivalent_coefficient(0.0)
                                      / linear_equivalent_coefficient(damper))))
    return rows


# ---------------------------------------------------------------- runs


def _inputs(settings: seed.SeedSettings):
    car = sa.parameter_set("goszczak2020")
    chirp = sa.roads.Chirp()  # the seed's 0.1 m, 0.5 -> 2.5 Hz at 0.2 Hz/s
    step = sa.roads.Step(height=settings.step_height, time=settings.step_time)
    return car, chirp, step


def compile_ahead(settings: seed.SeedSettings) -> None:
    """Start compiling the kernels of the hydraulic runs in worker processes: the seed's
    hydraulic damper passive and switched (near-laminar: one kernel, Passive joins the on-off
    laws' kernel) and at Amesim's default critical flow number (the table's kernel); its linear
    and ideal references are the seed study's kernels."""
    car, chirp, _ = _inputs(settings)
    start_compiling(car, seed_damper(), sa.control.SignSwitching(), chirp, dt=settings.dt)
    start_compiling(car, seed_damper(hydraulics.CRITICAL_FLOW_NUMBER), sa.control.Passive(),
                    chirp, dt=settings.dt)


def _run(car, damper, controller, road, settings, dt=None, signals=None):
    duration = None if isinstance(road, sa.roads.Chirp) else settings.step_duration
    return sa.simulate(car, damper, controller, road, duration=duration,
                       dt=settings.dt if dt is None else dt, signals=signals)


def _summary(result, case=0) -> dict:
    return {key: float(result.summary[key][case]) for key in PASSIVE_METRICS}


def passive_comparison(settings: seed.SeedSettings | None = None,
                       hydraulic: HydraulicSettings | None = None) -> dict:
    """Seed Figs. 9-10: passive runs (the Passive controller keeps the bypass closed) of the
    linear damper and of the hydraulic damper at the default and at the raised critical flow
    number (consistent sizing), plus turbulent sizing at the raised one, on the chirp and on the
    step.

    Returns ``results[road][variant]`` (Results; variants "linear", "default", "laminar",
    "laminar_turbulent_sizing"), ``metrics[road][variant]`` (see ``PASSIVE_METRICS``) and
    ``changes[road][variant]``: % difference of each metric from the linear run.
    """
    settings = settings or seed.SeedSettings()
    hydraulic = hydraulic or HydraulicSettings()
    car, chirp, step = _inputs(settings)
    linear = linear_equivalent_coefficient(seed_damper())
    variants = {
        "linear": sa.dampers.Linear(linear),
        "default": seed_damper(hydraulic.default_critical_flow_number,
                               max_speed=hydraulic.max_speed),
        "laminar": seed_damper(hydraulic.laminar_critical_flow_number,
                               max_speed=hydraulic.max_speed),
        "laminar_turbulent_sizing": seed_damper(hydraulic.laminar_critical_flow_number,
                                                "turbulent", max_speed=hydraulic.max_speed),
    }
    keep = ["body_acceleration", "body_displacement", "road_displacement"]
    out = {"linear_coefficient": linear, "results": {}, "metrics": {}, "changes": {},
           "diagnostics": []}
    for name, road in (("chirp", chirp), ("step", step)):
        # one run per damper: they differ in fields that change the force law, and batching
        # Hydraulic over such fields is refused by dampers.Hydraulic.coefficient_range today
        runs = {k: _run(car, d, sa.control.Passive(), road, settings, signals=keep)
                for k, d in variants.items()}
        out["results"][name] = runs
        out["metrics"][name] = {k: _summary(r) for k, r in runs.items()}
        base = out["metrics"][name]["linear"]
        out["changes"][name] = {k: {m: percent(v[m], base[m]) for m in PASSIVE_METRICS}
                                for k, v in out["metrics"][name].items()}
        out["diagnostics"] += [f"{name}/{k}: {d}" for k, r in runs.items() for d in r.diagnostics]
    return out


def bypass_comparison(settings: seed.SeedSettings | None = None,
                      hydraulic: HydraulicSettings | None = None) -> dict:
    """Seed Fig. 12: bypass closed (k = 0) vs fully open (k = 1), CFL raised, consistent sizing.

    No controller holds the bypass open (``Passive`` closes it, ``SignSwitching`` switches it),
    so "open" is a damper with ``leakage_fraction`` = 1: its bypass area is the full area at
    every command, i.e. permanently open. This returns the evidence that it is equivalent:
    ``curve_difference`` = max |F(leak 1, k = 0) / F(leak 0, k = 1) - 1| over the speeds [-],
    ``command_difference`` = the largest relative difference of the body acceleration between
    the held-open damper driven by Passive and by SignSwitching [-] (0: the command does nothing),
    and ``open_vs_linear``: % difference of the open run from a linear damper with the open
    damper's coefficient at 1 m/s.

    Also ``velocity`` [m/s], ``force_closed``, ``force_open`` [N], ``coefficient_closed``,
    ``coefficient_open`` (at 1 m/s) [N s/m], ``results[road]["closed"|"open"]`` and
    ``metrics``/``changes`` as in ``passive_comparison`` (changes of open from closed).
    """
    settings = settings or seed.SeedSettings()
    hydraulic = hydraulic or HydraulicSettings()
    car, chirp, step = _inputs(settings)
    number = hydraulic.laminar_critical_flow_number
    closed = seed_damper(number, max_speed=hydraulic.max_speed)
    held_open = seed_damper(number, max_speed=hydraulic.max_speed, leakage_fraction=1.0)
    velocity = np.linspace(0.0, hydraulic.curve_max_speed, hydraulic.curve_points + 1)[1:]
    force_open = closed.force(velocity, 1.0)
    out = {"velocity": velocity, "force_closed": closed.force(velocity, 0.0),
           "force_open": force_open,
           "curve_difference": float(np.max(np.abs(held_open.force(velocity, 0.0) / force_open
                                                   - 1.0))),
           "coefficient_closed": float(closed.equivalent_coefficient(1.0, 0.0)),
           "coefficient_open": float(closed.equivalent_coefficient(1.0, 1.0)),
           "results": {}, "metrics": {}, "changes": {}, "open_vs_linear": {}}
    open_linear = sa.dampers.Linear(out["coefficient_open"])
    keep = ["body_acceleration", "body_displacement", "road_displacement"]
    for name, road in (("chirp", chirp), ("step", step)):
        runs = {"closed": _run(car, closed, sa.control.Passive(), road, settings, signals=keep),
                "open": _run(car, held_open, sa.control.Passive(), road, settings, signals=keep)}
        out["results"][name] = runs
        out["metrics"][name] = {k: _summary(r) for k, r in runs.items()}
        out["changes"][name] = {m: percent(out["metrics"][name]["open"][m],
                                           out["metrics"][name]["closed"][m])
                                for m in PASSIVE_METRICS}
        reference = _summary(_run(car, open_linear, sa.control.Passive(), road, settings,
                                  signals=[]))
        out["open_vs_linear"][name] = {m: percent(out["metrics"][name]["open"][m], reference[m])
                                       for m in PASSIVE_METRICS}
        if name == "chirp":
            switched = _run(car, held_open, sa.control.SignSwitching(), road, settings,
                            signals=["body_acceleration"])
            a_open = runs["open"]["body_acceleration"][0]
            out["command_difference"] = float(
                np.max(np.abs(switched["body_acceleration"][0] - a_open))
                / np.max(np.abs(a_open)))
    return out


def peak_jerk(result, exclude=None) -> np.ndarray:
    """Peak |body jerk| of every case [m/s^3]; ``exclude`` = (start, end) [s] leaves a window
    out (the instant of an ideal road step) and needs the ``body_jerk`` history kept."""
    if exclude is None:
        return np.asarray(result.summary["body_jerk_peak"], dtype=float)
    keep = ~((result.time >= exclude[0]) & (result.time < exclude[1]))
    return np.max(np.abs(result["body_jerk"][:, keep]), axis=1)


def jerk_peak_while_opening(result, case: int, exclude=None) -> bool:
    """Whether the peak |body jerk| of ``case`` falls while the bypass is commanded open
    (damping demand 0, soft), i.e. on an opening rather than a closing; needs the
    ``body_jerk`` and ``damping_demand`` histories; ``exclude`` as in ``peak_jerk`` [s]."""
    jerk = np.abs(result["body_jerk"][case])
    if exclude is not None:
        jerk = np.where((result.time >= exclude[0]) & (result.time < exclude[1]), 0.0, jerk)
    return bool(result["damping_demand"][case, int(np.argmax(jerk))] == 0.0)


def coefficient_switching_times(damper: sa.dampers.Hydraulic, time_constant: float,
                                speed: float = 1.0, points: int = 2001) -> dict:
    """How fast the damping coefficient follows a first-order valve, from the force law alone.

    The valve's AREA follows tau dk/dt = k_cmd - k; c_eq(k) = F(v, k) / v is very nonlinear in k
    (the open bypass passes ~100 times the closed valve's flow), so the coefficient does not
    follow k. Returns ``time`` [s], ``closing`` and ``opening``: c_eq / c_eq(closed) after a
    close command (k = exp(-t / tau)) and after an open command (k = 1 - exp(-t / tau)) [-], and
    the 10-90 % transition times ``closing_time``, ``opening_time`` [s] and their ratios to tau.

    time_constant : float - valve time constant, > 0 [s]; speed : float - damper speed [m/s]
    """
    tau = check_number("coefficient_switching_times", "time_constant", time_constant,
                       "positive", "s")
    time = np.linspace(0.0, 6.0 * tau, points)
    closed = float(damper.equivalent_coefficient(speed, 0.0))
    soft = float(damper.equivalent_coefficient(speed, 1.0))
    closing = damper.equivalent_coefficient(speed, np.exp(-time / tau)) / closed
    opening = damper.equivalent_coefficient(speed, 1.0 - np.exp(-time / tau)) / closed
    low = (soft + 0.1 * (closed - soft)) / closed
    high = (soft + 0.9 * (closed - soft)) / closed
    closing_time = float(np.interp(high, closing, time) - np.interp(low, closing, time))
    opening_time = float(np.interp(-low, -opening, time) - np.interp(-high, -opening, time))
    return {"time": time, "closing": closing, "opening": opening, "closing_time": closing_time,
            "opening_time": opening_time, "closing_over_tau": closing_time / tau,
            "opening_over_tau": opening_time / tau}


def claim_summary(passive, semi, chirp, band_width: float, body_frequency: float) -> dict:
    """The seed's claim judged on one passive / semi-active pair: ``goszczak2020.band_table``
    rows and ``claim_verdict``, plus whether the claim holds only in bands above the body
    resonance (``holds_only_above_body_resonance``) [band_width, body_frequency in Hz]."""
    rows = seed.band_table(passive, semi, chirp, band_width)
    verdict = seed.claim_verdict(rows)
    holds = [r for r in rows[1:] if r["band"] in verdict["bands_where_it_holds"]]
    verdict["holds_only_above_body_resonance"] = bool(holds) and all(
        r["f_low"] >= body_frequency for r in holds)
    return {"rows": rows, "verdict": verdict}


def keeps_ideal_result(ideal: dict, hydraulic: dict) -> dict:
    """Does a hydraulic verdict (``claim_summary(...)["verdict"]``) keep the ideal-damper one?
    Same bands where the claim holds, same whole-record outcome; the whole-record changes [%]."""
    same_bands = ideal["bands_where_it_holds"] == hydraulic["bands_where_it_holds"]
    same_whole = ideal["holds_for_whole_record"] == hydraulic["holds_for_whole_record"]
    return {"same_bands": bool(same_bands), "same_whole_record_outcome": bool(same_whole),
            "keeps": bool(same_bands and same_whole and
                          ideal["holds_only_above_body_resonance"]
                          == hydraulic["holds_only_above_body_resonance"]),
            "ideal_whole_record_change_percent": ideal["whole_record_change_percent"],
            "hydraulic_whole_record_change_percent": hydraulic["whole_record_change_percent"],
            "ideal_bands": list(ideal["bands_where_it_holds"]),
            "hydraulic_bands": list(hydraulic["bands_where_it_holds"])}


def valve_time_study(settings: seed.SeedSettings | None = None,
                     hydraulic: HydraulicSettings | None = None) -> dict:
    """Seed Figs. 14-15 with the hydraulic damper (raised CFL, consistent sizing) switched by
    the seed's law, and the valve switching-time study, each road ONE batch over the time
    constants ``hydraulic.study_time_constants()`` (0 = ideal valve).

    Runs:
    - at the study's dt: the semi-active batch on the chirp (histories for Figs. 14-15 and the
      claim per band), the linear passive car, and the ideal two-state damper of the ideal part
      (for ``keeps_ideal_result``);
    - at ``hydraulic.jerk_dt``: the batch and the linear passive car on the chirp (summaries)
      and on the step (jerk histories; the peak jerk leaves out ``STEP_EXCLUSION`` after the
      road step).

    Returns ``time_constants`` (n,) [s], ``semi_chirp`` (batch Result at dt), ``passive_chirp``,
    ``ideal_chirp`` and ``ideal_passive_chirp`` (the ideal part's pair), ``rows`` (one per
    time constant: peak jerk [m/s^3], peak and RMS body
    acceleration [m/s^2], peak body displacement [m] on the chirp and the step, their % changes
    from passive, whether the peak jerk falls on an opening, the claim verdict, whether it
    keeps the ideal result and the firm share of time), ``passive`` (the same metrics of the
    passive car), ``ideal_verdict`` and ``ideal_rows`` (the ideal pair's band table),
    ``claims`` (time constant -> claim_summary), ``claim`` (that of ``valve_time_constant``)
    and ``diagnostics``.
    """
    settings = settings or seed.SeedSettings()
    hydraulic = hydraulic or HydraulicSettings()
    car, chirp, step = _inputs(settings)
    taus = hydraulic.study_time_constants()
    number = hydraulic.laminar_critical_flow_number
    linear = sa.dampers.Linear(linear_equivalent_coefficient(seed_damper()))
    batch_damper = seed_damper(number, max_speed=hydraulic.max_speed, time_constant=taus)
    law, passive_law = sa.control.SignSwitching(), sa.control.Passive()
    f_body = float(car.natural_frequencies()[0])
    keep = ["body_acceleration", "body_displacement", "suspension_deflection",
            "suspension_velocity", "damping_demand", "valve_opening", "damper_force"]
    semi = _run(car, batch_damper, law, chirp, settings, signals=keep)
    passive = _run(car, linear, passive_law, chirp, settings, signals=keep)
    ideal_damper = sa.dampers.TwoState(c_min=settings.c_min, c_max=settings.c_max)
    ideal = _run(car, ideal_damper, law, chirp, settings,
                 signals=["body_acceleration", "body_displacement"])
    ideal_passive = _run(car, sa.dampers.Linear(settings.c_max), passive_law, chirp, settings,
                         signals=["body_acceleration", "body_displacement"])
    ideal_claim = claim_summary(ideal_passive, ideal, chirp, settings.band_width, f_body)
    ideal_verdict = ideal_claim["verdict"]

    fine = hydraulic.jerk_dt
    jerk_signals = ["body_jerk", "damping_demand"]
    semi_fine = _run(car, batch_damper, law, chirp, settings, dt=fine, signals=jerk_signals)
    passive_fine = _run(car, linear, passive_law, chirp, settings, dt=fine, signals=[])
    window = (float(step.time), float(step.time) + STEP_EXCLUSION)
    semi_step = _run(car, batch_damper, law, step, settings, dt=fine, signals=jerk_signals)
    passive_step = _run(car, linear, passive_law, step, settings, dt=fine, signals=["body_jerk"])

    def metrics(result, case, jerk):
        return {"jerk_peak": float(jerk[case]),
                "acceleration_peak": float(result.summary["body_acceleration_peak"][case]),
                "acceleration_rms": float(result.summary["body_acceleration_rms"][case]),
                "displacement_peak": float(result.summary["body_displacement_peak"][case])}

    base = {"chirp": metrics(passive_fine, 0, peak_jerk(passive_fine)),
            "step": metrics(passive_step, 0, peak_jerk(passive_step, window))}
    semi_jerk = {"chirp": peak_jerk(semi_fine), "step": peak_jerk(semi_step, window)}
    rows, claims = [], {}
    for i, tau in enumerate(taus):
        row = {"time_constant": float(tau)}
        for name, result in (("chirp", semi_fine), ("step", semi_step)):
            values = metrics(result, i, semi_jerk[name])
            for key, value in values.items():
                row[f"{name}_{key}"] = value
                row[f"{name}_{key}_change_percent"] = percent(value, base[name][key])
        claim = claim_summary(passive, semi.case(i), chirp, settings.band_width, f_body)
        claims[float(tau)] = claim
        row["claim"] = claim["verdict"]
        row["keeps_ideal"] = keeps_ideal_result(ideal_verdict, claim["verdict"])
        row["firm_share"] = float(np.mean(semi["damping_demand"][i]))
        for name, result in (("chirp", semi_fine), ("step", semi_step)):
            row[f"{name}_jerk_peak_while_opening"] = jerk_peak_while_opening(
                result, i, window if name == "step" else None)
        rows.append(row)
    # the same accelerations at both steps: the coarse batch is converged for them
    coarse_fine_difference = float(np.max(np.abs(
        semi.summary["body_acceleration_peak"] / semi_fine.summary["body_acceleration_peak"]
        - 1.0)))
    results = (semi, passive, semi_fine, passive_fine, semi_step, passive_step)
    return {"time_constants": taus, "semi_chirp": semi, "passive_chirp": passive,
            "ideal_chirp": ideal, "ideal_passive_chirp": ideal_passive, "chirp": chirp,
            "body_frequency": f_body, "rows": rows, "passive": base,
            "ideal_verdict": ideal_verdict, "ideal_rows": ideal_claim["rows"], "claims": claims,
            "claim": claims[float(hydraulic.valve_time_constant)],
            "ideal_valve_jerk_dt": {"dt": fine, "chirp_jerk_peak": float(semi_jerk["chirp"][0])},
            "coarse_fine_acceleration_difference": coarse_fine_difference,
            "diagnostics": [d for r in results for d in r.diagnostics]}


def monotonic(values, increasing=False) -> bool:
    """Whether ``values`` strictly decrease (or increase) [-]."""
    steps = np.diff(np.asarray(values, dtype=float))
    return bool(np.all(steps > 0) if increasing else np.all(steps < 0))


@dataclass(frozen=True)
class HydraulicStudy:
    """The whole hydraulic part of the seed study.

    settings : dict - the ideal part's ``SeedSettings`` as a dict [-]
    hydraulic_settings : dict - the ``HydraulicSettings`` as a dict [-]
    curves : dict - ``force_curves`` [-]
    turbulent_stiffness : list - ``turbulent_sizing_stiffness``: (viscosity [m^2/s], factor
        [-]) pairs [-]
    passive : dict - ``passive_comparison`` (Figs. 9-10) [-]
    bypass : dict - ``bypass_comparison`` (Fig. 12) [-]
    valve : dict - ``valve_time_study`` (Figs. 14-15, the switching time) [-]
    switching : dict - ``coefficient_switching_times`` of the seed's valve, with its
        ``time_constant`` [s]
    """

    settings: dict
    hydraulic_settings: dict
    curves: dict
    turbulent_stiffness: list
    passive: dict
    bypass: dict
    valve: dict
    switching: dict


def run(settings: seed.SeedSettings | None = None,
        hydraulic: HydraulicSettings | None = None) -> HydraulicStudy:
    """The whole hydraulic part: force curves, passive comparison (Figs. 9-10), bypass closed vs
    open (Fig. 12), Figs. 14-15 and the switching-time study, the stiffness of turbulent
    sizing against the viscosity and the switching of the seed's valve."""
    settings = settings or seed.SeedSettings()
    hydraulic = hydraulic or HydraulicSettings()
    # c_eq(t / tau) does not depend on tau: an ideal valve (0) is shown with the slowest one
    tau = hydraulic.valve_time_constant or max(hydraulic.time_constants)
    switching = {"time_constant": float(tau), **coefficient_switching_times(
        seed_damper(hydraulic.laminar_critical_flow_number), tau)}
    return HydraulicStudy(
        asdict(settings), asdict(hydraulic), force_curves(hydraulic),
        turbulent_sizing_stiffness(hydraulic.laminar_critical_flow_number),
        passive_comparison(settings, hydraulic), bypass_comparison(settings, hydraulic),
        valve_time_study(settings, hydraulic), switching)
