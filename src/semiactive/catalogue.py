"""What the library holds, for `semiactive list`: the parameter sets, roads, dampers and
control laws, each with its parameters (default, unit, meaning) and where it comes from.

Everything is read from the components themselves: the parameters from the dataclass fields
and the ``name : type - meaning [unit]`` lines of the class docstrings (and of the base
classes, for inherited fields), the sources from the ``citation`` of a class and the ``source``
of a parameter set. A component whose docstring misses a field or its unit is a documentation
bug that ``tests/test_catalogue.py`` reports.
"""

from __future__ import annotations

import dataclasses
import inspect
import re

from . import control, dampers, roads
from ._validation import check_choice
from .cars import Corner
from .parameter_sets import (ParameterSet, VehicleParameterSet, load,
                             parameter_sets)

KINDS = ("parameter-sets", "roads", "dampers", "laws")
"""What `semiactive list` can list, in its order."""

_ENTRY = re.compile(r"^(?P<indent>\s*)(?P<names>\w+(?:\s*,\s*\w+)*)\s*:\s*[^\n]*?\s-\s"
                    r"(?P<text>.*)$")
_UNIT = re.compile(r"\s*\[(?P<unit>[^\]]*)\]\s*$")
_INNER_UNIT = re.compile(r"\[(?P<unit>[^\]]*)\]")


@dataclasses.dataclass(frozen=True)
class Parameter:
    """One parameter of a component: its name, default, unit ("" when the docstring gives
    none) and meaning."""

    name: str
    default: object
    unit: str
    meaning: str
    required: bool = False


@dataclasses.dataclass(frozen=True)
class Component:
    """One entry of the catalogue: its kind (one of ``KINDS``), name, one-line summary,
    parameters and source ("" when it has none)."""

    kind: str
    name: str
    summary: str
    parameters: tuple[Parameter, ...]
    source: str


def documented_fields(cls) -> dict[str, tuple[str, str]]:
    """{field: (unit, meaning)} from the ``name : type - meaning [unit]`` entries of the
    docstrings of ``cls`` and its bases (the first one found wins); continuation lines, more
    indented than their entry, belong to it."""
    found: dict[str, tuple[str, str]] = {}
    for klass in cls.__mro__:
        lines = inspect.cleandoc(klass.__doc__ or "").splitlines()
        for i, line in enumerate(lines):
            match = _ENTRY.match(line)
            if not match:
                continue
            text = [match["text"]]
            for following in lines[i + 1:]:
                if not following.strip() or len(following) - len(following.lstrip()) <= len(
                        match["indent"]):
                    break
                text.append(following.strip())
            meaning = " ".join(text)
            unit = _UNIT.search(meaning) or _INNER_UNIT.search(meaning)  # at the end, or first
            entry = (unit["unit"] if unit else "", _UNIT.sub("", meaning).strip())
            for name in re.split(r"\s*,\s*", match["names"]):
                found.setdefault(name, entry)
    return found


def _parameters(cls) -> tuple[Parameter, ...]:
    documented = documented_fields(cls)
    out = []
    for field in dataclasses.fields(cls):
        required = (field.default is dataclasses.MISSING
                    and field.default_factory is dataclasses.MISSING)
        default = (None if required else field.default
                   if field.default is not dataclasses.MISSING else field.default_factory())
        unit, meaning = documented.get(field.name, ("", ""))
        out.append(Parameter(field.name, default, unit, meaning, required))
    return tuple(out)


def _summary(cls) -> str:
    return inspect.cleandoc(cls.__doc__ or "").split("\n\n")[0].replace("\n", " ")


_MODULES = {"roads": (roads, roads.Road), "dampers": (dampers, dampers.Damper),
            "laws": (control, control.Controller)}
"""The module and base class of each component kind."""


def classes(kind: str) -> dict[str, type]:
    """The component classes of ``kind`` ("roads", "dampers" or "laws"), by name."""
    module, base = _MODULES[check_choice("classes", "kind", kind, _MODULES)]
    return {name: cls for name, cls in ((name, getattr(module, name)) for name in module.__all__)
            if isinstance(cls, type) and issubclass(cls, base) and cls is not base}


def components(kind: str | None = None) -> list[Component]:
    """The catalogue, or the components of one ``kind`` (one of ``KINDS``)."""
    if kind is not None:
        check_choice("list", "kind", kind, KINDS)
    out = []
    if kind in (None, "parameter-sets"):
        for name in parameter_sets("all"):
            chosen = load(name)
            parameters, source = (_vehicle_parameters(chosen)
                                  if isinstance(chosen, VehicleParameterSet)
                                  else _quarter_car_parameters(chosen))
            out.append(Component("parameter-sets", name, chosen.title, parameters, source))
    for each in _MODULES:
        if kind in (None, each):
            out += [Component(each, cls.__name__, _summary(cls), _parameters(cls),
                              cls.citation) for cls in classes(each).values()]
    return out


def _car_parameters(car, prefix="", owner="") -> list[Parameter]:
    """The fields of ``car`` (a quarter car, a half or full car's body or one of its corners)
    as parameters, named ``prefix + field``; ``owner`` ("front corner: ") leads each meaning;
    the corners of a half or full car are left out (their own fields are listed apart)."""
    documented = documented_fields(type(car))
    parameters = []
    for f in dataclasses.fields(car):
        if not isinstance(getattr(car, f.name), Corner):
            unit, meaning = documented.get(f.name, ("", ""))
            parameters.append(Parameter(prefix + f.name, getattr(car, f.name), unit,
                                        owner + meaning))
    return parameters


def _quarter_car_parameters(chosen: ParameterSet) -> tuple[tuple[Parameter, ...], str]:
    """(parameters, source) of a quarter car's parameter set: its car, its damping levels and
    its hydraulic damper, and the references of the car and of the hydraulic values."""
    parameters = _car_parameters(chosen.car)
    parameters.append(Parameter("damping", chosen.damping, "N s/m",
                                "nominal passive damper coefficient"))
    if chosen.soft_damping is not None:
        parameters.append(Parameter("soft_damping", chosen.soft_damping, "N s/m",
                                    "soft level of its two-state damper"))
    hydraulic = documented_fields(dampers.Hydraulic)
    for field, value in (chosen.hydraulic or {}).items():
        unit, meaning = hydraulic[field]
        parameters.append(Parameter(f"hydraulic.{field}", value, unit,
                                    f"its hydraulic damper's {meaning}"))
    source = chosen.reference + (f"; hydraulic damper: {chosen.hydraulic_source}"
                                 if chosen.hydraulic_source else "")
    return tuple(parameters), source


def _vehicle_parameters(chosen: VehicleParameterSet) -> tuple[tuple[Parameter, ...], str]:
    """(parameters, source) of a half or full car's parameter set: its body, each of its
    corner types (front, rear) and the nominal passive damping at each corner, and its
    reference."""
    car = chosen.car
    parameters = _car_parameters(car)
    for side in ("front", "rear"):
        at = [corner for corner in car.corner_names if corner.startswith(side)]
        parameters += _car_parameters(getattr(car, side), f"{side}.",
                                      f"{side} corner{'s' if len(at) > 1 else ''}: ")
    for corner, coefficient in zip(car.corner_names, chosen.damping):
        parameters.append(Parameter(f"damping.{corner}", coefficient, "N s/m",
                                    "nominal passive damper coefficient of the "
                                    f"{corner.replace('_', ' ')} corner"))
    return tuple(parameters), chosen.reference


def _shown(value) -> str:
    """A default as text: a component at its own defaults as ``Name()``."""
    if dataclasses.is_dataclass(value) and value == type(value)():
        return f"{type(value).__name__}()"
    return repr(value)


def listing(kind: str | None = None) -> str:
    """The catalogue as text, for `semiactive list [KIND]`."""
    lines, listed = [], components(kind)
    for each in KINDS:
        chosen = [c for c in listed if c.kind == each]
        if not chosen:
            continue
        lines.append(each.replace("-", " ").capitalize())
        for component in chosen:
            lines.append(f"  {component.name}: {component.summary}")
            if component.source:
                lines.append(f"    source: {component.source}")
            for p in component.parameters:
                default = "(required)" if p.required else _shown(p.default)
                lines.append(f"    {p.name} = {default} [{p.unit or '-'}]  {p.meaning}")
        lines.append("")
    return "\n".join(lines)
