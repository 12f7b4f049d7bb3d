"""Cited parameter sets of quarter cars, one TOML file each (values with units and source).

A file holds ``title``, ``source``, ``doi``, the car (``[car]``), its nominal passive damper
(``[damper]``) and, where the source gives them, the soft level of its two-state damper
(``[semi_active]``) and its hydraulic damper (``[hydraulic]``, the geometry and valve of
``dampers.Hydraulic``, with its own ``source``). Every value is ``{ value = ..., unit = ... }``
in the unit listed here, so a value in another unit is refused, not converted.
"""

from __future__ import annotations

import tomllib
from dataclasses import dataclass
from importlib import resources

from .._validation import check_choice, check_keys
from ..exceptions import ParameterError
from ..vehicle import QuarterCar

_CAR_UNITS = {"sprung_mass": "kg", "unsprung_mass": "kg", "spring_stiffness": "N/m",
              "tyre_stiffness": "N/m", "tyre_damping": "N s/m"}
_DAMPER_UNITS = {"coefficient": "N s/m"}
_SEMI_ACTIVE_UNITS = {"soft_damping": "N s/m"}
HYDRAULIC_UNITS = {"piston_diameter": "m", "rod_diameter": "m", "flow_rate": "m^3/s",
                   "pressure_drop": "Pa"}
"""The fields of ``dampers.Hydraulic`` a parameter set's ``[hydraulic]`` gives, with units."""


@dataclass(frozen=True)
class ParameterSet:
    """A cited parameter set: the car, its nominal passive damping and where they come from.

    name : str - file stem, e.g. "goszczak2020"
    title : str - one-line description
    source : str - bibliographic source of the values
    doi : str - DOI of the source ("" when it has none)
    car : QuarterCar - the vehicle
    damping : float - nominal passive damper coefficient, the firm level of its semi-active
        damper [N s/m]
    soft_damping : float or None - soft level of its two-state damper; None when the source
        gives none [N s/m]
    hydraulic : dict or None - its hydraulic damper, ``dampers.Hydraulic`` field -> value
        (``HYDRAULIC_UNITS``); None when the source gives none [SI]
    hydraulic_source : str - where the hydraulic values come from [-]
    """

    name: str
    title: str
    source: str
    doi: str
    car: QuarterCar
    damping: float
    soft_damping: float | None = None
    hydraulic: dict | None = None
    hydraulic_source: str = ""

    @property
    def reference(self) -> str:
        """The source with its DOI, as reports and listings cite it."""
        return self.source + (f", doi:{self.doi}" if self.doi else "")


def _names() -> list[str]:
    folder = resources.files(__package__)
    return sorted(p.name[:-5] for p in folder.iterdir() if p.name.endswith(".toml"))


def _values(section: dict, units: dict, where: str, keep=()) -> dict:
    """The values of ``section``, every key of ``units`` given in its unit (``keep``: other
    keys allowed, not values)."""
    check_keys(where, section, [*units, *keep])
    missing = [key for key in units if key not in section]
    if missing:
        raise ParameterError(f"{where}: `{missing[0]}` is missing; give it as "
                             f"{{ value = ..., unit = {units[missing[0]]!r} }}")
    values = {}
    for key, entry in section.items():
        if key in keep:
            continue
        if not isinstance(entry, dict) or set(entry) != {"value", "unit"}:
            raise ParameterError(f"{where}: `{key}` must be {{ value = ..., unit = ... }}")
        if entry["unit"] != units[key]:
            raise ParameterError(
                f"{where}: `{key}` is given in {entry['unit']!r}; write it in {units[key]!r}")
        values[key] = entry["value"]
    return values


def _read(name: str) -> dict:
    """The TOML tables of the parameter set ``name``, checked against the layout."""
    check_choice("parameter_set", "name", name, _names())
    where = f"parameter set {name!r}"
    data = tomllib.loads(resources.files(__package__).joinpath(f"{name}.toml").read_text())
    check_keys(where, data, ["title", "source", "doi", "car", "damper", "semi_active",
                             "hydraulic"])
    for section in ("title", "source", "car", "damper"):
        if section not in data:
            raise ParameterError(f"{where}: the file has no `{section}`; add it (see "
                                 "goszczak2020.toml for the layout)")
    return data


def hydraulic_values(name: str, data: dict | None = None) -> dict:
    """The ``[hydraulic]`` values of the parameter set ``name`` (``HYDRAULIC_UNITS``; from its
    tables ``data`` when read already), without building its car: what ``dampers.Hydraulic``
    takes its defaults from [SI]."""
    section = (_read(name) if data is None else data).get("hydraulic")
    if section is None:
        raise ParameterError(f"parameter set {name!r} has no [hydraulic] damper; choose one "
                             "that has (goszczak2020)")
    return _values(section, HYDRAULIC_UNITS, f"parameter set {name!r} [hydraulic]",
                   keep=("source",))


def load(name: str) -> ParameterSet:
    """Read the parameter set ``name`` (see ``parameter_sets()`` for the names)."""
    data = _read(name)
    where = f"parameter set {name!r}"
    car = QuarterCar(**_values(data["car"], _CAR_UNITS, where + " [car]"))
    damping = _values(data["damper"], _DAMPER_UNITS, where + " [damper]")["coefficient"]
    soft = (_values(data["semi_active"], _SEMI_ACTIVE_UNITS, where + " [semi_active]")
            ["soft_damping"] if "semi_active" in data else None)
    hydraulic = hydraulic_values(name, data) if "hydraulic" in data else None
    return ParameterSet(name, data["title"], data["source"], data.get("doi", ""), car,
                        float(damping), None if soft is None else float(soft), hydraulic,
                        data.get("hydraulic", {}).get("source", ""))


def parameter_set(name: str) -> QuarterCar:
    """The quarter car of the cited parameter set ``name`` (e.g. "goszczak2020")."""
    return load(name).car


def parameter_sets() -> dict[str, str]:
    """Names of the available parameter sets, each with its title and source."""
    return {name: f"{chosen.title}. Source: {chosen.source}"
            for name, chosen in ((name, load(name)) for name in _names())}
