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

STATISTICS: tuple[str, ...] = ("mean", "rms", "peak")
"""Streamed statistics: the mean, the root mean square and the peak max |x| over the samples."""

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
"""Signals whose statistics every result holds in ``result.summary`` as
``<signal>_<statistic>``, accumulated in the engine's loop so that no history is needed. A new
summary metric is one entry here."""

SUMMARY_SIGNALS: tuple[str, ...] = tuple(SUMMARY)


def summary_keys():
    """(key, signal index in SUMMARY_SIGNALS, statistic index in STATISTICS) of every summary
    metric, in order."""
    return [(f"{signal}_{statistic}", i, STATISTICS.index(statistic))
            for i, (signal, statistics) in enumerate(SUMMARY.items())
            for statistic in statistics]


def summary_of_histories(values):
    """(len(SUMMARY_SIGNALS), len(STATISTICS)) statistics of one case from its histories
    ``values`` (len(SIGNALS), n_samples), as the kernel streams them."""
    import numpy as np

    rows = [values[SIGNAL_INDEX[name]] for name in SUMMARY_SIGNALS]
    return np.array([[np.mean(r), np.sqrt(np.mean(r * r)), np.max(np.abs(r))] for r in rows])


def evaluate(quantities: dict):
    """Every signal from the per-sample quantities of the module docstring (numpy arrays),
    laid out as SIGNALS: (len(SIGNALS), n_samples)."""
    import numpy as np

    n = np.shape(quantities["x"])[-1]
    out = np.empty((len(SIGNALS), n))
    for i, (_, _, expression) in enumerate(SIGNALS.values()):
        out[i] = eval(expression, {"__builtins__": {}}, quantities)  # table expressions only
    return out
