"""Scenario files: a study described in TOML, run by `semiactive run FILE.toml --out DIR`.

A scenario is one of two studies, named by the top-level key ``study``:

- ``study = "comparison"`` (the default): a car, a passive reference, control laws on their
  dampers and roads; every law is compared with passive on every road
  (``studies.scenario``)::

      title = "The seed's law and skyhook on an ISO class C road"
      [car]                      # a parameter set (`semiactive list parameter-sets`), and/or
      parameter_set = "goszczak2020"   # QuarterCar fields: sprung_mass = 400.0, ...
      [passive]                  # the reference damper (Passive law); default: Linear at the
      type = "Linear"            # parameter set's nominal coefficient
      [damper]                   # the damper of every law that names none
      type = "TwoState"
      c_min = 22.0
      c_max = 2200.0
      [[laws]]                   # one table per law: type, optional label and damper
      type = "SignSwitching"
      [[laws]]
      type = "Skyhook"
      gain = 4400.0
      damper = { type = "Continuous", c_min = 550.0, c_max = 4400.0 }
      [[roads]]                  # one table per road: type, optional label and duration [s]
      type = "ISO8608"
      road_class = "C"
      speed = 25.0
      length = 2600.0
      seed = [1, 2, 3, 4]        # arrays make a batch, pooled (as seeds) in the metrics
      duration = 100.0
      [[roads]]                  # a measured profile, CSV or OpenCRG, beside the scenario
      type = "Measured"
      file = "road.csv"
      speed = 16.7
      [run]                      # studies.scenario.RunSettings
      dt = 0.001
      initial_state = "road"
      histories = ["body_acceleration", "tyre_force"]
      history_format = "netcdf"

- ``study = "seed"``: the seed study of `semiactive paper`, its settings in the tables
  ``[ideal]`` (``goszczak2020.SeedSettings``), ``[hydraulic]`` (``HydraulicSettings``),
  ``[ride]`` (``RideSettings``; a relative ``profile`` path is taken from the scenario's
  folder) and ``[compare]`` (``CompareSettings``, with ``[compare.hysteresis]``).

Every value is in the SI unit of its class's docstring (`semiactive list` prints them: speeds
in m/s, damping in N s/m). Components and settings are the library's own classes, built with
their own checks; every error names the file, the line and the key (``scenario_file``), and
nothing runs on a bad file.
"""

from __future__ import annotations

import dataclasses
import math
import pathlib
from dataclasses import dataclass

from .exceptions import IncompatibleComponentsError, ParameterError
from .scenario_file import ScenarioFile

STUDIES = ("comparison", "seed")
"""The studies a scenario can describe."""
COMPARISON_TABLES = ("study", "title", "car", "passive", "damper", "laws", "roads", "run")
"""Top-level keys of a comparison scenario."""
SEED_TABLES = ("study", "title", "ideal", "hydraulic", "ride", "compare")
"""Top-level keys of a seed scenario."""
RESERVED_LABELS = ("passive",)
"""Run labels a law cannot take (the reference's)."""


@dataclass(frozen=True)
class SeedScenario:
    """The seed study's settings, as `semiactive paper` runs them.

    title : str - the scenario's title [-]
    settings : SeedSettings - the ideal-damper part [-]
    hydraulic : HydraulicSettings - the hydraulic part [-]
    ride : RideSettings - the ride part [-]
    comparison : CompareSettings - the law comparison [-]
    """

    title: str
    settings: object
    hydraulic: object
    ride: object
    comparison: object


def load_scenario(path):
    """The study of the scenario file ``path``: a ``studies.scenario.ComparisonScenario`` or a
    ``SeedScenario``; ParameterError naming file, line and key when it is not a valid one."""
    file = ScenarioFile(path)
    study = file.data.get("study", "comparison")
    if not isinstance(study, str):
        raise file.error(("study",), f"={study!r} must be a string, one of {STUDIES}")
    file.choice(("study",), study, STUDIES)
    file.check_keys((), file.data, SEED_TABLES if study == "seed" else COMPARISON_TABLES)
    title = file.data.get("title", file.path.stem)
    if not isinstance(title, str):
        raise file.error(("title",), f"={title!r} must be a string")
    return _seed(file, title) if study == "seed" else _comparison(file, title)


# --- the seed study -----------------------------------------------------------------------------


def _seed(file: ScenarioFile, title: str) -> SeedScenario:
    from .studies.compare import CompareSettings
    from .studies.goszczak2020 import SeedSettings
    from .studies.hydraulic_seed import HydraulicSettings
    from .studies.ride import RideSettings

    ride_table = dict(file.table(("ride",)))
    profile = ride_table.get("profile")
    if isinstance(profile, str) and profile.strip():
        ride_table["profile"] = str(file.path.parent / profile)  # absolute stays absolute
        if not pathlib.Path(ride_table["profile"]).is_file():
            raise file.error(("ride", "profile"), f"={profile!r} is not a file (looked for "
                             f"{ride_table['profile']}); give a profile's path, relative to "
                             "the scenario's folder")
    return SeedScenario(
        title, file.build(SeedSettings, ("ideal",), file.table(("ideal",))),
        file.build(HydraulicSettings, ("hydraulic",), file.table(("hydraulic",))),
        file.build(RideSettings, ("ride",), ride_table),
        file.build(CompareSettings, ("compare",), file.table(("compare",))))


# --- the comparison study -----------------------------------------------------------------------


def _typed(file: ScenarioFile, kind: str, path: tuple, table: dict, skip=(), defaults=None):
    """The component of ``kind`` ("roads", "dampers", "laws") that ``table`` names by its
    ``type`` key, built from the table's other keys."""
    from .catalogue import classes

    known = classes(kind)
    if "type" not in table:
        raise file.error(path, f"has no `type`: name one of {', '.join(known)}")
    name = file.choice(path + ("type",), table["type"], known)
    return file.build(known[name], path, table, skip=("type", *skip), defaults=defaults)


MEASURED_KEYS = ("type", "label", "duration", "file", "speed", "distance_unit", "height_unit",
                 "delimiter", "distance_column", "height_column", "max_gap_ratio",
                 "lateral_offset")
"""Keys of a ``[[roads]]`` table that reads a measured profile from a ``file``: the reader's
options of ``Measured.from_csv`` (or, for a .crg file, ``from_crg``'s ``lateral_offset``)."""


def _measured(file: ScenarioFile, path: tuple, table: dict):
    """The measured road of a ``[[roads]]`` table with ``file`` (a CSV or OpenCRG .crg path,
    relative to the scenario's folder) and ``speed`` [m/s]."""
    from .roads import Measured

    file.check_keys(path, table, MEASURED_KEYS)
    name = table["file"]
    if not isinstance(name, str) or not name.strip():
        raise file.error(path + ("file",), f"={name!r} must be the path of a profile file")
    if "speed" not in table:
        raise file.error(path, "has no `speed`: give the travel speed in m/s, e.g. 16.7")
    profile = file.path.parent / name  # an absolute path stays absolute
    crg = profile.suffix.lower() == ".crg"
    options = {key: table[key] for key in MEASURED_KEYS[5:] if key in table}
    if crg and set(options) - {"lateral_offset"}:
        raise file.error(path + (sorted(set(options) - {"lateral_offset"})[0],),
                         "is an option of CSV profiles; a .crg file takes only lateral_offset")
    if not crg and "lateral_offset" in options:
        raise file.error(path + ("lateral_offset",), "is an option of .crg profiles only")
    try:
        if crg:
            return Measured.from_crg(profile, table["speed"], **options)
        return Measured.from_csv(profile, table["speed"], **options)
    except (ParameterError, OSError) as error:
        raise file.error(path + ("file",), f"={name!r} is not a road profile: {error}") from None


def _car(file: ScenarioFile):
    """(name, QuarterCar, source, nominal passive coefficient or None) of ``[car]``."""
    from .parameter_sets import load, parameter_sets
    from .vehicle import QuarterCar

    table = file.table(("car",), required=True)
    if "parameter_set" not in table:
        return "custom", file.build(QuarterCar, ("car",), table), "", None
    name = file.choice(("car", "parameter_set"), table["parameter_set"], parameter_sets())
    chosen = load(name)
    car = file.build(QuarterCar, ("car",), table, skip=("parameter_set",),
                     defaults=dataclasses.asdict(chosen.car))
    return name, car, chosen.reference, chosen.damping


def _labelled(file: ScenarioFile, key: str, kind: str, build):
    """The ``[[key]]`` tables, each built by ``build(path, table)``, with unique labels
    (default: the type's name, numbered when repeated)."""
    entries = file.data.get(key)
    if entries is None or entries == []:
        raise file.error((key,), f"is missing: add at least one [[{key}]] table with its "
                         "`type` (see examples/)")
    if not isinstance(entries, list) or not all(isinstance(e, dict) for e in entries):
        raise file.error((key,), f"must be tables: write each as [[{key}]]")
    out, labels = [], []
    for i, table in enumerate(entries):
        path = (key, i)
        label = table.get("label", str(table.get("type", kind)))
        if not isinstance(label, str) or not label.strip():
            raise file.error(path + ("label",), f"={label!r} must be a non-empty string")
        number, base = 2, label
        while "label" not in table and label in labels:
            label, number = f"{base} {number}", number + 1
        if label in labels or label in RESERVED_LABELS:
            raise file.error(path + ("label",), f"={label!r} is already taken; give each "
                             f"[[{key}]] its own `label`")
        labels.append(label)
        out.append(build(path, table, label))
    return tuple(out)


def _comparison(file: ScenarioFile, title: str):
    from .dampers import Linear
    from .engine.batch import check_types, time_grid
    from .studies.scenario import ComparisonScenario, LawRun, RoadRun, RunSettings

    car_name, car, source, nominal = _car(file)
    run = file.build(RunSettings, ("run",), file.table(("run",)))
    passive_table = file.table(("passive",))
    if passive_table:
        linear = passive_table.get("type", "Linear") == "Linear"
        if linear and nominal is None and "coefficient" not in passive_table:
            raise file.error(("passive",), "has no `coefficient`, and a custom car has no "
                             "nominal damper to take it from: add e.g. coefficient = 2200.0")
        passive = _typed(file, "dampers", ("passive",), {"type": "Linear", **passive_table},
                         defaults={"coefficient": nominal} if linear and nominal is not None
                         else None)
    elif nominal is not None:
        passive = Linear(nominal)
    else:
        raise file.error(("passive",), "is missing: a custom car has no nominal damper; add "
                         "[passive] with e.g. type = \"Linear\" and coefficient = 2200.0")
    shared = file.table(("damper",))

    def law(path, table, label):
        damper_table = table.get("damper", shared)
        damper_path = path + ("damper",) if "damper" in table else ("damper",)
        if not isinstance(damper_table, dict) or not damper_table:
            raise file.error(damper_path, "is missing: give the law a damper, as [damper] "
                             "for every law or `damper = { type = ... }` in its table")
        damper = _typed(file, "dampers", damper_path, damper_table)
        return LawRun(label, _typed(file, "laws", path, table, skip=("label", "damper")),
                      damper)

    def road(path, table, label):
        duration = table.get("duration")
        if duration is not None and (isinstance(duration, bool)
                                     or not isinstance(duration, (int, float))
                                     or not math.isfinite(duration) or duration <= 0):
            raise file.error(path + ("duration",), f"={duration!r} must be a time > 0 [s]")
        if table.get("type") == "Measured" and "file" in table:
            built = _measured(file, path, table)
        else:
            built = _typed(file, "roads", path, table, skip=("label", "duration"))
        return RoadRun(label, built, None if duration is None else float(duration))

    laws = _labelled(file, "laws", "law", law)
    roads = _labelled(file, "roads", "road", road)
    for i, entry in enumerate(laws):
        try:
            check_types(car, entry.damper, entry.law, roads[0].road)
        except (ParameterError, IncompatibleComponentsError) as error:
            raise file.error(("laws", i), f"({entry.label}) cannot run: "
                             f"{str(error).removeprefix('simulate: ')}") from None
    for i, entry in enumerate(roads):
        try:
            time_grid(entry.road, entry.duration, run.dt)
        except ParameterError as error:
            raise file.error(("roads", i), f"({entry.label}) with [run] dt = {run.dt:g} s: "
                             f"{str(error).removeprefix('simulate: ')}") from None
    return ComparisonScenario(title, car_name, car, source, passive, laws, roads, run)

