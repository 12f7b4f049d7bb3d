"""Validation of numeric parameters shared by every component class.

A parameter may be a scalar or an array (a batch of cases). Scalars are stored as ``float``,
arrays as read-only ``float64`` ``ndarray``; every element must satisfy the rule, and, for a
physical quantity, lie in its sensible range (``SENSIBLE``): values far outside it are typing
mistakes that would otherwise overflow deep inside a run and be blamed on the step.
"""

from __future__ import annotations

import difflib
import math
from collections.abc import Iterable

import numpy as np

from .exceptions import ParameterError, UnknownKeyError

_RULES = {
    "positive": (lambda a: a > 0, "must be > 0"),
    "non_negative": (lambda a: a >= 0, "must be >= 0"),
    # true of every number: NaN and infinity are refused before any rule is tested
    "finite": (lambda a: a == a, "must be finite"),
    "fraction": (lambda a: (a >= 0) & (a <= 1), "must lie in [0, 1]"),
}


SENSIBLE = {
    "mass": (1e-3, 1e5, "kg", "a car's quarter body is 200-600 kg, its wheel 20-60 kg"),
    "stiffness": (1.0, 1e10, "N/m", "car springs are 1e4-1e5 N/m, tyres 1e5-1e6 N/m"),
    "damping": (0.0, 1e8, "N s/m", "car dampers are 1e2-1e4 N s/m"),
    "force": (0.0, 1e8, "N", "a car's damper or actuator gives up to about 1e4 N"),
    "time_constant": (0.0, 1e3, "s", "valves and actuators switch in 1-50 ms"),
    "displacement": (0.0, 10.0, "m", "road heights, suspension travel and sensor offsets are "
                     "below 0.5 m"),
    "state": (0.0, 100.0, "m or m/s", "a car's displacements stay below 0.5 m, its velocities "
              "below 5 m/s"),
    "relative_damping": (0.0, 100.0, "-", "cars ride at GAMT 0.2-0.5"),
    "length": (1e-4, 1e5, "m", "from a pothole to a 100 km road"),
    "diameter": (1e-4, 1.0, "m", "damper pistons are 20-60 mm across"),
    "flow_rate": (1e-9, 1.0, "m^3/s", "damper valves pass 1e-4 to 1e-2 m^3/s"),
    "pressure": (1.0, 1e9, "Pa", "damper valves work at 1e5 to 1e7 Pa"),
    "density": (1.0, 2e4, "kg/m^3", "damper oils are 850-900 kg/m^3"),
    "kinematic_viscosity": (1e-8, 1.0, "m^2/s", "damper oils are 1e-5 to 1e-4 m^2/s"),
    "flow_number": (1e-3, 1e12, "-", "Amesim's default is 1000, the seed's 1e6"),
    "pressure_fraction": (1e-6, 1e3, "-", "the seed's open bypass: 0.01"),
    "suspension_speed": (1e-3, 100.0, "m/s", "suspension speeds stay below about 3 m/s"),
    "speed": (1e-3, 1e3, "m/s", "cars drive at 1-70 m/s"),
    "sweep_rate": (1e-9, 1e6, "Hz/s", "the seed sweeps at 0.2 Hz/s"),
    "frequency": (1e-6, 1e4, "Hz", "ride and handling lie below 100 Hz"),
    "time": (1e-9, 1e8, "s", "a run lasts seconds to hours"),
}
"""Sensible magnitude range of each physical quantity: (smallest nonzero |value|, largest
|value|, SI unit, what is usual). The ranges are wide (lab rigs, scale models and trucks fit);
they only refuse values that mean a typing or unit mistake."""


def _describe(value) -> str:
    array = np.asarray(value)
    if array.ndim == 0:
        return repr(array.item())
    return f"an array of shape {array.shape}"


def check_number(owner: str, name: str, value, rule: str = "finite", unit: str = "",
                 fix: str = "", kind: str | None = None):
    """Validate one numeric parameter and return it as float or read-only float64 array.

    owner : str - class or function the parameter belongs to, for the message
    name : str - parameter name [-]
    value : float or array_like - the value given [unit]
    rule : str - one of "positive", "non_negative", "finite", "fraction"
    unit : str - unit shown in the message (default: the unit of ``kind``)
    fix : str - a hint appended to the message
    kind : str or None - the physical quantity (a key of ``SENSIBLE``) whose range every
        element's magnitude must lie in; None checks no range
    """
    plain = _plain_scalar(value, rule, kind)
    if plain is not None:
        return plain
    where = f"{owner}: `{name}`"
    unit = unit or (SENSIBLE[kind][2] if kind else "")
    array = _as_float_array(where, value, unit)
    if array.size == 0:
        raise ParameterError(f"{where} is an empty array: give at least one value")
    bad_finite = ~np.isfinite(array)
    if bad_finite.any():
        first = array.flat[int(np.flatnonzero(bad_finite)[0])].item()
        raise ParameterError(
            f"{where}={_describe(value)} contains {first!r}: values must be finite; "
            f"replace NaN/inf by a real value{' in ' + unit if unit else ''}")
    test, text = _RULES[rule]
    ok = test(array)
    if not np.all(ok):
        first = array.flat[int(np.flatnonzero(~ok)[0])].item()
        hint = f" ({fix})" if fix else ""
        raise ParameterError(
            f"{where}={_describe(value)}{' ' + unit if unit and array.ndim == 0 else ''} "
            f"{text}; the value {first!r} breaks it{hint}")
    if kind is not None:
        _check_range(where, value, array, kind)
    if array.ndim == 0:
        return float(array)
    array = np.array(array, dtype=float)
    array.setflags(write=False)
    return array


def _plain_scalar(value, rule, kind):
    """``value`` as the float ``check_number`` returns for it when it is a Python float or int
    (not a bool) that is finite, keeps ``rule`` and lies in the sensible range of ``kind``;
    None otherwise, and the array path then says what is wrong. The same tests in plain Python
    arithmetic: a batch builds one scalar copy of a component per distinct case, and each
    copy's fields are checked in about a microsecond each instead of tens."""
    if isinstance(value, bool) or not isinstance(value, (float, int)):
        return None
    try:
        number = float(value)
    except (OverflowError, TypeError, ValueError):  # a subclass may refuse or misbehave
        return None
    if not (math.isfinite(number) and _RULES[rule][0](number)):
        return None
    if kind is not None and _outside_range(abs(number), kind):
        return None
    return number


def _outside_range(magnitude, kind):
    """Where the ``magnitude`` (a float or an array) lies outside the sensible range of
    ``kind`` (``SENSIBLE``): above its largest value, or nonzero below its smallest."""
    low, high = SENSIBLE[kind][:2]
    return (magnitude > high) | ((magnitude > 0) & (magnitude < low))


def _as_float_array(where, value, unit):
    """``value`` as a float64 array, refusing booleans, complex numbers and non-numbers."""
    in_unit = f" in {unit}" if unit else ""
    if value is None:
        raise ParameterError(f"{where} is None: give a number{in_unit}")
    try:
        kind = np.asarray(value).dtype.kind
    except (TypeError, ValueError, OverflowError):
        kind = "O"
    if kind == "b":
        raise ParameterError(f"{where}={value!r} is a boolean, not a number: give a float"
                             f"{in_unit}")
    if kind == "c":
        raise ParameterError(f"{where}={_describe(value)} is complex: a physical parameter is "
                             f"real; give its real value{in_unit} (e.g. abs(z) or z.real)")
    try:
        return np.asarray(value, dtype=float)
    except (TypeError, ValueError, OverflowError):
        raise ParameterError(
            f"{where}={value!r} is not a number: give a float{in_unit} or an array of floats "
            "within float range") from None


def _check_range(where, value, array, kind):
    """Refuse magnitudes outside the sensible range of ``kind`` (``SENSIBLE``)."""
    low, high, unit, usual = SENSIBLE[kind]
    bad = _outside_range(np.abs(array), kind)
    if np.any(bad):
        first = array.flat[int(np.flatnonzero(bad)[0])].item()
        allowed = f"{low:g} to {high:g}" if low > 0 else f"at most {high:g}"
        given = (f"{first!r} {unit} is" if array.ndim == 0
                 else f"{_describe(value)} holds {first!r} {unit},")
        raise ParameterError(
            f"{where}={given} outside the sensible range of a {kind.replace('_', ' ')} "
            f"({allowed} {unit} in magnitude; {usual}): check the value and its unit ({unit})")


def broadcast_shape(owner: str, what: str, shapes: dict) -> tuple[int, ...]:
    """The broadcast shape of ``shapes`` ({name: shape}), refusing shapes that do not
    broadcast together; ``what`` names them in the message (e.g. "the array fields")."""
    if not any(shapes.values()):  # every one a scalar
        return ()
    try:
        return np.broadcast_shapes(*shapes.values())
    except ValueError:
        listed = ", ".join(f"`{k}` {v}" for k, v in shapes.items() if v)
        raise ParameterError(
            f"{owner}: {what} do not broadcast together ({listed}); give them equal shapes, or "
            "shapes like (n, 1) and (1, m) for a grid of cases") from None


def check_shapes(owner: str, component, names) -> tuple[int, ...]:
    """The broadcast shape of the fields ``names`` of ``component`` (its batch shape),
    refusing shapes that do not broadcast together, as ``simulate`` would."""
    return broadcast_shape(owner, "the array fields",
                           {name: _shape(getattr(component, name)) for name in names})


def _shape(value) -> tuple[int, ...]:
    """The shape of a field's value: () for a float without asking numpy (a batch checks one
    scalar copy of a component per distinct case)."""
    return () if type(value) is float else np.shape(value)


def check_fields(component, rules) -> None:
    """Validate the fields of ``component`` named in ``rules`` ({name: (rule, kind)}, see
    ``check_number``) in place, and that its ``batch_fields`` broadcast together."""
    owner = type(component).__name__
    for name, (rule, kind) in rules.items():
        object.__setattr__(component, name, check_number(owner, name, getattr(component, name),
                                                         rule, kind=kind))
    check_shapes(owner, component, component.batch_fields)


def closest_choice(value, choices: list) -> str | None:
    """The choice closest to ``value`` (one differing only in case first), or None."""
    close = [c for c in choices if c.lower() == str(value).lower()] or \
        difflib.get_close_matches(str(value), choices, n=1)
    return close[0] if close else None


def _closest(value, choices: list) -> str:
    """"; did you mean X?" for the choice closest to ``value`` (``closest_choice``), or ""."""
    close = closest_choice(value, choices)
    return f"; did you mean {close!r}?" if close else ""


def check_choice(owner: str, name: str, value, choices: Iterable[str]) -> str:
    """Validate a string option against its allowed values, suggesting the closest one."""
    choices = list(choices)
    if isinstance(value, str) and value in choices:
        return value
    raise ParameterError(
        f"{owner}: `{name}`={value!r} is not one of {choices}{_closest(value, choices)}")


def unknown_key(owner: str, what: str, key, known: Iterable[str], hint: str = ""):
    """The ``UnknownKeyError`` for a name ``key`` that is not among ``known`` (a signal, a
    metric), with the closest known name and the list (to raise)."""
    known = list(known)
    return UnknownKeyError(f"{owner}: no {what} {key!r}{_closest(key, known)}{hint} (known: "
                           f"{', '.join(known)})")


def check_keys(owner: str, given: Iterable[str], allowed: Iterable[str]) -> None:
    """Reject unknown keys (config files, keyword dictionaries) with a did-you-mean hint."""
    allowed = list(allowed)
    for key in given:
        if key not in allowed:
            raise ParameterError(f"{owner}: unknown key {key!r}{_closest(key, allowed)} "
                                 f"(allowed: {', '.join(allowed)})")


def check_whole_steps(owner: str, name: str, dt: float, durations: dict) -> None:
    """Refuse a step ``dt`` [s] that is not a whole number of steps in each of ``durations``
    (description -> duration [s]), as ``simulate`` would, but naming ``owner`` and the
    setting ``name`` (an option, a key of a file)."""
    for what, duration in durations.items():
        steps = duration / dt
        if abs(steps - round(steps)) > 1e-9 * steps:
            raise ParameterError(
                f"{owner}: `{name}`={dt!r} s is not a whole number of steps in {what} "
                f"({duration!r} s / {dt!r} s = {steps:.10g}): give a step that divides it, "
                f"e.g. {name} {duration / math.ceil(steps):.6g}")
