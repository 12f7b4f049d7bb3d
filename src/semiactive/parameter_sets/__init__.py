"""Cited parameter sets of quarter cars, one TOML file each (values with units and source)."""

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


@dataclass(frozen=True)
class ParameterSet:
    """A cited parameter set: the car, its nominal passive damping and where they come from.

    name : str - file stem, e.g. "goszczak2020"
    title : str - one-line description
    source : str - bibliographic source of the values
    doi : str - DOI of the source ("" when it has none)
    car : QuarterCar - the vehicle
    damping : float - nominal passive damper coefficient [N s/m]
    """

    name: str
    title: str
    source: str
    doi: str
    car: QuarterCar
    damping: float

    @property
    def reference(self) -> str:
        """The source with its DOI, as reports and listings cite it."""
        return self.source + (f", doi:{self.doi}" if self.doi else "")


def _names() -> list[str]:
    folder = resources.files(__package__)
    return sorted(p.name[:-5] for p in folder.iterdir() if p.name.endswith(".toml"))


def _values(section: dict, units: dict, where: str) -> dict:
    check_keys(where, section, units)
    values = {}
    for key, entry in section.items():
        if not isinstance(entry, dict) or set(entry) != {"value", "unit"}:
            raise ParameterError(f"{where}: `{key}` must be {{ value = ..., unit = ... }}")
        if entry["unit"] != units[key]:
            raise ParameterError(
                f"{where}: `{key}` is given in {entry['unit']!r}; write it in {units[key]!r}")
        values[key] = entry["value"]
    return values


def load(name: str) -> ParameterSet:
    """Read the parameter set ``name`` (see ``parameter_sets()`` for the names)."""
    check_choice("parameter_set", "name", name, _names())
    where = f"parameter set {name!r}"
    data = tomllib.loads(resources.files(__package__).joinpath(f"{name}.toml").read_text())
    check_keys(where, data, ["title", "source", "doi", "car", "damper"])
    for section in ("title", "source", "car", "damper"):
        if section not in data:
            raise ParameterError(f"{where}: the file has no `{section}`; add it (see "
                                 "goszczak2020.toml for the layout)")
    car = QuarterCar(**_values(data["car"], _CAR_UNITS, where + " [car]"))
    damping = _values(data["damper"], _DAMPER_UNITS, where + " [damper]")["coefficient"]
    return ParameterSet(name, data["title"], data["source"], data.get("doi", ""), car,
                        float(damping))


def parameter_set(name: str) -> QuarterCar:
    """The quarter car of the cited parameter set ``name`` (e.g. "goszczak2020")."""
    return load(name).car


def parameter_sets() -> dict[str, str]:
    """Names of the available parameter sets, each with its title and source."""
    return {name: f"{chosen.title}. Source: {chosen.source}"
            for name, chosen in ((name, load(name)) for name in _names())}
