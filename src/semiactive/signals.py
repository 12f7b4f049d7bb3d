"""Names, units, meanings and definitions of every signal a quarter-car result can hold, and
the summary metrics streamed from them: one table that the compiled kernel's code, the
reference solvers' signal assembly and the summary keys are all generated from.

Sign convention: displacements positive up, measured from static equilibrium; forces on the
body positive up; ``suspension_deflection = body_displacement - wheel_displacement``
(positive = extension); ``tyre_force`` is the dynamic part of the tyre load, positive in
compression.

Each signal's definition is an arithmetic expression of the quantities every solver has at a
sample: road z [m], vz [m/s]; body x [m], vx [m/s], ax [m/s^2]; wheel y [m], vy [m/s],
ay [m/s^2]; the car's k1, k2 [N/m], c2 [N s/m]; the damper force on the body fd [N], its
realised coefficient c [N s/m], the demand [-], the valve opening [-] and the body jerk
(``metrics.jerk``, the backward difference) [m/s^3]. The kernel compiles the expression, the
per-case solvers evaluate it on arrays. A new signal is one entry here.
"""

SIGNALS: dict[str, tuple[str, str, str]] = {
    "road_displacement": ("m", "road height under the tyre, z", "z"),
    "road_velocity": ("m/s", "time derivative of the road height, z'", "vz"),
    "body_displacement": ("m", "sprung-mass displacement from static equilibrium, x", "x"),
    "body_velocity": ("m/s", "sprung-mass velocity, x'", "vx"),
    "body_acceleration": ("m/s^2", "sprung-mass acceleration, x'' (seed Eq. 4)", "ax"),
    "wheel_displacement": ("m", "unsprung-mass displacement from static equilibrium, y", "y"),
    "wheel_velocity": ("m/s", "unsprung-mass velocity, y'", "vy"),
    "wheel_acceleration": ("m/s^2", "unsprung-mass acceleration, y'' (seed Eq. 5)", "ay"),
    "suspension_deflection": ("m", "body minus wheel displacement, x - y (positive = "
                                   "extension)", "x - y"),
    "suspension_velocity": ("m/s", "time derivative of the suspension deflection, x' - y'",
                            "vx - vy"),
    "spring_force": ("N", "suspension spring force on the body, k1 (y - x) (seed Eq. 2)",
                     "k1 * (y - x)"),
    "damper_force": ("N", "damper force on the body, c (y' - x') (seed Eq. 2); the actuator "
                          "force for dampers.Active", "fd"),
    "tyre_force": ("N", "dynamic tyre load k2 (z - y) + c2 (z' - y'), positive in compression "
                        "(seed Eq. 3)", "k2 * (z - y) + c2 * (vz - vy)"),
    "damping_coefficient": ("N s/m", "damping coefficient actually realised, c", "c"),
    "damping_demand": ("-", "damping demand of the controller, 0 = soft, 1 = firm, as it "
                            "acts on the damper (after the delay)", "demand"),
    "body_jerk": ("m/s^3", "backward difference of the body acceleration between samples, 0 "
                           "at the first (metrics.jerk)", "jerk"),
    "valve_opening": ("-", "bypass opening k of a Hydraulic damper, 0 = closed (damping), "
                           "1 = open; 0 for dampers without a bypass", "opening"),
    "damper_power": ("W", "power the damper puts into the masses, fd (x' - y'); <= 0 for a "
                          "semi-active damper, > 0 where an active actuator injects energy",
                     "fd * (vx - vy)"),
}

SIGNAL_NAMES: tuple[str, ...] = tuple(SIGNALS)
SIGNAL_INDEX: dict[str, int] = {name: i for i, name in enumerate(SIGNAL_NAMES)}

SUMMARY: dict[str, tuple[str, ...]] = {
    "body_acceleration": ("rms", "peak"),
    "body_displacement": ("rms", "peak"),
    "body_jerk": ("rms", "peak"),
    "wheel_displacement": ("rms", "peak"),
    "suspension_deflection": ("rms", "peak"),
    "suspension_velocity": ("rms", "peak"),
    "damper_force": ("rms", "peak"),
    "tyre_force": ("rms", "peak"),
    "damper_power": ("mean", "peak"),
}
"""Signal statistics of the default summary (``<signal>_<statistic>``). Any statistic of any
signal may be asked for by name (``simulate(summary=[...])``)."""

STREAMED: dict[str, tuple[str, str, str, str, str]] = {
    "dynamic_tyre_load_ratio": (
        "-", "RMS dynamic tyre load over the static load (m1 + m2) g, sigma(F_dyn) / F_stat",
        "tyre_force * tyre_force", "sum", "sqrt(total / n) / static_load"),
    "tyre_lift_off_share": (
        "-", "share of samples with no tyre load, F_stat + F_dyn <= 0",
        "(tyre_force <= -static_load) * 1.0", "sum", "total / n"),
    "weighted_body_acceleration_rms": (
        "m/s^2", "ISO 2631-1 a_w: RMS of the frequency-weighted body acceleration",
        "weighted * weighted", "sum", "sqrt(total / n)"),
    "weighted_body_acceleration_vdv": (
        "m/s^1.75", "ISO 2631-1 vibration dose value of the weighted body acceleration",
        "weighted * weighted * weighted * weighted", "sum", "(total * dt) ** 0.25"),
}
"""Metrics beyond the signal statistics: unit, meaning, the per-sample term, its reduction
("sum", or "max" for a term >= 0: it starts from 0) and the final expression of the reduced
``total``. Terms read the signals by name, ``weighted`` (the body acceleration through the
ISO 2631-1 weighting of the run) and ``static_load`` [N]; final expressions read ``total``,
``n`` (the samples of the summary's window, after the warm-up), ``dt`` [s] and
``static_load``. The kernel compiles both, ``metrics_of_histories`` evaluates them on
arrays."""

STATISTIC_TERMS: dict[str, tuple[str, str, str]] = {
    "mean": ("{signal}", "sum", "total / n"),
    "rms": ("{signal} * {signal}", "sum", "sqrt(total / n)"),
    "peak": ("abs({signal})", "max", "total"),
}
"""How each statistic of a signal is streamed: (term, reduction, final), as ``STREAMED``."""

WEIGHTED_METRICS = ("weighted_body_acceleration_rms", "weighted_body_acceleration_vdv")


def summary_keys(weighting: bool = True) -> tuple[str, ...]:
    """The default summary: every statistic of ``SUMMARY``, then the ``STREAMED`` metrics
    (the weighted ones only with a comfort weighting)."""
    keys = [f"{signal}_{statistic}" for signal, statistics in SUMMARY.items()
            for statistic in statistics]
    keys += [key for key in STREAMED if weighting or key not in WEIGHTED_METRICS]
    return tuple(keys)


def metric(key: str) -> tuple[str, str, str, str, str]:
    """(unit, meaning, term, reduction, final) of a summary metric; KeyError if unknown."""
    if key in STREAMED:
        return STREAMED[key]
    signal, _, statistic = key.rpartition("_")
    if signal not in SIGNALS or statistic not in STATISTIC_TERMS:
        raise KeyError(key)
    term, reduction, final = STATISTIC_TERMS[statistic]
    return (SIGNALS[signal][0], f"{statistic} of {SIGNALS[signal][1]}",
            term.format(signal=signal), reduction, final)


def all_metric_keys() -> tuple[str, ...]:
    """Every metric a summary can hold."""
    return tuple(f"{s}_{statistic}" for s in SIGNALS for statistic in STATISTIC_TERMS) + tuple(
        STREAMED)


def metrics_of_histories(values, keys, sos, static_load, dt, warm_steps=0):
    """The summary metrics ``keys`` of one case from its histories, evaluated from the same
    terms the kernel streams, as every per-case solver computes its summary: (len(keys),).

    values : (len(SIGNALS), n_samples) the case's signals over the whole run [their units]
    keys : the metric keys (``all_metric_keys``) [-]
    sos : (n_sections, 6) the comfort weighting at 1/dt (``batch.comfort_filter``; no rows
        for none), applied to the whole record of the body acceleration [-]
    static_load : the case's static tyre load (m1 + m2) g [N]
    dt : the step [s]
    warm_steps : the first samples left out (the warm-up over dt): every term, the weighting
        and the jerk included, is evaluated over the whole record and then windowed to the
        samples k >= warm_steps, as the kernel accumulates them [-]
    """
    import numpy as np
    import scipy.signal

    names = {name: values[i] for i, name in enumerate(SIGNALS)}
    weighted = (scipy.signal.sosfilt(sos, values[SIGNAL_INDEX["body_acceleration"]])
                if sos.shape[0] else None)
    names.update(weighted=weighted, static_load=static_load, abs=np.abs)
    out = np.empty(len(keys))
    for j, key in enumerate(keys):
        _, _, term, reduction, final = metric(key)
        samples = eval(term, {"__builtins__": {}}, names)[warm_steps:]  # table expressions only
        total = np.sum(samples) if reduction == "sum" else np.max(samples)
        out[j] = eval(final, {"__builtins__": {}}, {"total": total, "n": samples.size,
                                                    "dt": dt, "static_load": static_load,
                                                    "sqrt": np.sqrt})
    return out


def evaluate(quantities: dict):
    """Every signal from the per-sample quantities of the module docstring (numpy arrays),
    laid out as SIGNALS: (len(SIGNALS), n_samples)."""
    import numpy as np

    n = np.shape(quantities["x"])[-1]
    out = np.empty((len(SIGNALS), n))
    for i, (_, _, expression) in enumerate(SIGNALS.values()):
        out[i] = eval(expression, {"__builtins__": {}}, quantities)  # table expressions only
    return out
