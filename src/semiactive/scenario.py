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
from dataclasses import dataclass

import numpy as np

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
    text : str - the scenario file as it was read ("" when built from options) [-]
    """

    title: str
    settings: object
    hydraulic: object
    ride: object
    comparison: object
    text: str = ""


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
    if ride_table.get("profile") is not None:
        ride_table["profile"] = str(file.relative_file(("ride", "profile"),
                                                       ride_table["profile"]))
    scenario = SeedScenario(
        title, file.build(SeedSettings, ("ideal",), file.table(("ideal",))),
        file.build(HydraulicSettings, ("hydraulic",), file.table(("hydraulic",))),
        file.build(RideSettings, ("ride",), ride_table),
        file.build(CompareSettings, ("compare",), file.table(("compare",))), file.text)

    def name(table, key):
        return f"{file.path}:{file.line((table, key))}", f"{table}.{key}"

    check_seed(scenario, {"dt": name("ideal", "dt"), "ride_dt": name("ride", "dt"),
                          "compare_dt": name("compare", "dt"),
                          "profile": name("ride", "profile"),
                          "profile_speed": ("`ride.profile_speed`", None)})
    return scenario


def check_seed(scenario, names: dict) -> None:
    """The checks of a seed study that need its settings: a step that divides the sweep and
    the step run (and the law comparison's runs), a measured profile that loads and suits its
    speed and step. ``names`` says how messages name the settings: "dt", "ride_dt",
    "compare_dt" and "profile" -> (owner, name), "profile_speed" -> (name, value with unit)."""
    from ._validation import check_whole_steps
    from .roads import Chirp
    from .studies.ride import check_profile

    settings = scenario.settings
    check_whole_steps(*names["dt"], settings.dt,
                      {"the seed's sweep": Chirp().natural_duration,
                       "the step run": settings.step_duration})
    check_whole_steps(*names["ride_dt"], scenario.ride.dt,
                      {"the ISO road runs": scenario.ride.duration})
    comparison = scenario.comparison
    check_whole_steps(*names["compare_dt"], comparison.dt,
                      {"the ISO road runs": comparison.duration,
                       "the step and bump runs": comparison.transient_duration})
    if scenario.ride.profile is not None:
        owner, option = names["profile"]
        check_profile(scenario.ride, f"{owner}: `{option}`", *names["profile_speed"])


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


CSV_OPTIONS = ("distance_unit", "height_unit", "delimiter", "distance_column",
               "height_column", "max_gap_ratio", "encoding")
"""The options of ``Measured.from_csv`` a ``[[roads]]`` table with a CSV ``file`` may give."""
CRG_OPTIONS = ("lateral_offset",)
"""The options of ``Measured.from_crg`` a ``[[roads]]`` table with a .crg ``file`` may give."""


def _measured(file: ScenarioFile, path: tuple, table: dict):
    """The measured road of a ``[[roads]]`` table with ``file`` (a CSV or OpenCRG .crg path,
    relative to the scenario's folder) and ``speed`` [m/s]."""
    from .roads import Measured
    from .scenario_file import named_key

    profile = file.relative_file(path + ("file",), table["file"])
    crg = profile.suffix.lower() == ".crg"
    options = CRG_OPTIONS if crg else CSV_OPTIONS
    file.check_keys(path, table, ("type", "label", "duration", "file", "speed", *options))
    if "speed" not in table:
        raise file.error(path, "has no `speed`: give the travel speed in m/s, e.g. 16.7")
    given = {key: table[key] for key in options if key in table}
    try:
        if crg:
            return Measured.from_crg(profile, table["speed"], **given)
        return Measured.from_csv(profile, table["speed"], **given)
    except (ParameterError, OSError, TypeError) as error:
        key = named_key(str(error), {"speed": None, **given}) or "file"
        raise file.error(path + (key,), f"is refused by the profile reader of "
                         f"{table['file']!r}: {error}") from None


def _car(file: ScenarioFile):
    """(name, QuarterCar, source, nominal passive coefficient or None) of ``[car]``."""
    from .parameter_sets import load, parameter_sets
    from .vehicle import QuarterCar

    table = file.table(("car",), required=True)
    file.check_keys(("car",), table, ["parameter_set", *(f.name for f in
                                                       dataclasses.fields(QuarterCar))])
    if "parameter_set" not in table:
        return "custom", file.build(QuarterCar, ("car",), table), "", None
    name = file.choice(("car", "parameter_set"), table["parameter_set"], parameter_sets())
    chosen = load(name)
    car = file.build(QuarterCar, ("car",), table, skip=("parameter_set",),
                     defaults=dataclasses.asdict(chosen.car))
    return name, car, chosen.reference, chosen.damping


def _labelled(file: ScenarioFile, key: str, kind: str, build):
    """The ``[[key]]`` tables, each built by ``build(path, table)``, with unique labels
    (default: the type's name, numbered when repeated) whose file names (``slug``) differ."""
    from .studies.scenario import slug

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
        taken = {slug(x): x for x in (*labels, *RESERVED_LABELS)}
        if slug(label) in taken:
            raise file.error(path + ("label",), f"={label!r} names its files as "
                             f"{taken[slug(label)]!r} does ({slug(label)!r}): give a label that "
                             "differs in its letters or digits")
        labels.append(label)
        out.append(build(path, table, label))
    return tuple(out)


FIRM_FIELDS = {"Linear": "coefficient", "TwoState": "c_max", "Continuous": "c_max"}
"""The firm level of each ideal damper, which defaults to the car's nominal coefficient."""


def _damper(file: ScenarioFile, path: tuple, table, nominal):
    """The damper of ``table`` (at ``path``); its firm level (``FIRM_FIELDS``) defaults to the
    car's nominal coefficient ``nominal`` [N s/m], and must be given for a custom car."""
    from .catalogue import classes

    if not isinstance(table, dict):
        raise file.error(path, f"={table!r} must be a table, e.g. "
                         "damper = { type = \"TwoState\", c_min = 550.0, c_max = 4400.0 }")
    kind = table.get("type")
    known = classes("dampers")
    if kind in known:
        file.check_keys(path, table, ["type", *(f.name for f in dataclasses.fields(known[kind])
                                                if f.init)])
    firm = FIRM_FIELDS.get(kind)
    defaults = None
    if firm and firm not in table:
        if nominal is None:
            raise file.error(path, f"has no `{firm}`, and a custom car has no nominal damper "
                             f"to take it from: add e.g. {firm} = 2200.0")
        defaults = {firm: nominal}
    return _typed(file, "dampers", path, table, defaults=defaults)


def _check_runs(file: ScenarioFile, scenario) -> None:
    """Plan every run (passive and each law) on every road as ``simulate`` will, so that what
    the engine refuses (a control period that is not a whole number of steps, a step too large
    for the car, a batch too large) is refused now, naming the key; and refuse arrays outside
    the roads, whose cases would be pooled as if they were seeds."""
    from .control import Passive
    from .engine.batch import broadcast, plan, time_grid, warm_up_steps
    from .studies.scenario import FIGURE_SIGNAL

    settings = scenario.run
    runs = [(("passive",), "passive", Passive(), scenario.passive)]
    runs += [(("laws", i), entry.label, entry.law, entry.damper)
             for i, entry in enumerate(scenario.laws)]
    for j, road in enumerate(scenario.roads):
        try:
            dt, time = time_grid(road.road, road.duration, settings.dt)
        except ParameterError as error:
            raise file.error(("roads", j), f"({road.label}) with [run] dt = {settings.dt:g} s: "
                             f"{str(error).removeprefix('simulate: ')}") from None
        try:
            warm_up_steps(settings.warm_up, dt, time)
        except ParameterError as error:
            raise file.error(("run", "warm_up"), f"={settings.warm_up:g} s cannot be the "
                             f"warm-up of roads[{j + 1}] ({road.label}): "
                             f"{str(error).removeprefix('simulate: ')}") from None
        cases = broadcast({"road": road.road}).shape
        for path, label, law, damper in runs:
            try:
                shape = plan(scenario.car, damper, law, road.road, duration=road.duration,
                             dt=settings.dt, signals=[FIGURE_SIGNAL, *settings.histories],
                             integrator="auto",
                             initial_state="road" if settings.initial_state == "road"
                             else None, comfort_weighting=settings.comfort_weighting,
                             warm_up=settings.warm_up).batch.shape
            except (ParameterError, IncompatibleComponentsError) as error:
                raise file.error(path, f"({label}) cannot run on roads[{j + 1}] ({road.label})"
                                 f" with [run] dt = {settings.dt:g} s: "
                                 f"{str(error).removeprefix('simulate: ')}") from None
            if shape != cases:
                raise file.error(path, f"({label}) makes {int(np.prod(shape))} cases on "
                                 f"roads[{j + 1}], which has {int(np.prod(cases))}: give arrays "
                                 "only in [[roads]] (their cases are pooled as seeds), and one "
                                 "[[laws]] table per value of a car, damper or law parameter")


def _comparison(file: ScenarioFile, title: str):
    from .studies.scenario import ComparisonScenario, LawRun, RoadRun, RunSettings

    car_name, car, source, nominal = _car(file)
    run = file.build(RunSettings, ("run",), file.table(("run",)))
    if "passive" in file.data:
        passive = _damper(file, ("passive",), {"type": "Linear", **file.table(("passive",))},
                          nominal)
    elif nominal is not None:
        passive = _damper(file, ("passive",), {"type": "Linear"}, nominal)
    else:
        raise file.error(("passive",), "is missing: a custom car has no nominal damper; add "
                         "[passive] with e.g. type = \"Linear\" and coefficient = 2200.0")
    shared = file.data.get("damper")

    def law(path, table, label):
        damper_table = table.get("damper", shared)
        damper_path = path + ("damper",) if "damper" in table else ("damper",)
        if damper_table is None or damper_table == {}:
            raise file.error(damper_path, "is missing: give the law a damper, as [damper] "
                             "for every law or `damper = { type = ... }` in its table")
        return LawRun(label, _typed(file, "laws", path, table, skip=("label", "damper")),
                      _damper(file, damper_path, damper_table, nominal))

    def road(path, table, label):
        duration = table.get("duration")
        if duration is not None and (isinstance(duration, bool)
                                     or not isinstance(duration, (int, float))
                                     or not math.isfinite(duration) or duration <= 0):
            raise file.error(path + ("duration",), f"={duration!r} must be a time > 0 [s]")
        if table.get("type") == "Measured" and "file" in table:
            built = _measured(file, path, table)
        elif table.get("type") == "Measured":  # arrays in the file, or a misspelt `file`
            from .roads import Measured

            file.check_keys(path, table, ["type", "label", "duration", "file",
                                          *(f.name for f in dataclasses.fields(Measured))])
            built = _typed(file, "roads", path, table, skip=("label", "duration"))
        else:
            built = _typed(file, "roads", path, table, skip=("label", "duration"))
        return RoadRun(label, built, None if duration is None else float(duration))

    scenario = ComparisonScenario(title, car_name, car, source, passive,
                                  _labelled(file, "laws", "law", law),
                                  _labelled(file, "roads", "road", road), run,
                                  text=file.text)
    _check_runs(file, scenario)
    return scenario
