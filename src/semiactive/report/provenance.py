"""The provenance and references part of every report: the software and machine the run used,
every setting it ran with (seeds included), and the works its models and laws come from."""

from __future__ import annotations

import json
import platform
from importlib import metadata

from .. import control
from ..parameter_sets import load, parameter_sets
from . import html

STANDARDS = ("ISO 8608:2016, Mechanical vibration - Road surface profiles - Reporting of "
             "measured data",
             "ISO 2631-1:1997, Mechanical vibration and shock - Evaluation of human exposure to "
             "whole-body vibration - Part 1: General requirements")
"""The standards behind the roads and the comfort metrics of every report."""
PACKAGES = ("semiactive", "numpy", "scipy", "numba", "matplotlib")
"""Packages whose versions a report states."""


def _cpu() -> str:
    try:
        with open("/proc/cpuinfo") as info:
            return next(line.split(":", 1)[1].strip() for line in info
                        if line.startswith("model name"))
    except (OSError, StopIteration):
        return platform.processor() or platform.machine()


def _value(value) -> str:
    """A setting as text: JSON, a long list shortened to its ends and its length."""
    if isinstance(value, (list, tuple)) and len(value) > 6:
        ends = [json.dumps(v) for v in (value[0], value[1], value[-1])]
        return f"{ends[0]}, {ends[1]}, ..., {ends[2]} ({len(value)} values)"
    return json.dumps(value)


def references() -> list[str]:
    """The sources of every parameter set (the seed paper first), the standards, and the
    citation of every control law of the library."""
    works = [load(name).reference for name in parameter_sets()]
    works += list(STANDARDS)
    laws = [getattr(control, name) for name in control.__all__]
    works += [f"{law.__name__}: {law.citation}" for law in laws
              if isinstance(law, type) and issubclass(law, control.Controller) and law.citation]
    return works


def provenance_part(settings: dict) -> list[str]:
    """HTML parts: the software and machine, the settings (``{part: {name: value}}``, values
    as the metrics write them) and the references."""
    software = [[package, metadata.version(package)] for package in PACKAGES]
    software += [["Python", platform.python_version()], ["CPU", _cpu()]]
    rows = [[f"{part}: {name}", _value(value)]
            for part, values in settings.items() for name, value in values.items()]
    return [html.section("Provenance and references"),
            html.paragraph("The run used this software on this machine, with these settings "
                           "(every number of the report follows from them; the random roads "
                           "from the seeds given)."),
            html.table(["software", "version"], software),
            html.table(["setting", "value"], rows),
            html.numbered_list(references())]
