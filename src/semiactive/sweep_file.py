"""Sweep files: a scenario and the parameters to vary, in TOML (``semiactive sweep FILE``).

A sweep file describes one base scenario and the sweep::

    title = "GAMT x speed x road class x seed"
    [car]                      # a parameter set and/or QuarterCar values
    parameter_set = "goszczak2020"
    [damper]                   # default: Linear at the set's nominal coefficient
    type = "Linear"
    [law]                      # default: Passive
    type = "Passive"
    [road]                     # any road of the library (a measured one with `file`)
    type = "ISO8608"
    road_class = "C"
    speed = 25.0
    length = 3100.0
    [run]                      # Scenario's run settings
    dt = 1e-3
    duration = 100.0
    initial_state = "road"
    warm_up = 2.0
    [sweep]
    design = "factorial"       # or "listed"
    metrics = ["weighted_body_acceleration_rms", "dynamic_tyre_load_ratio"]
    chunk_size = 1000
    [sweep.parameters]         # component.field = a list, or { start, stop, num }
    damper.gamt = { start = 0.1, stop = 0.6, num = 11 }
    road.speed = [10.0, 20.0, 30.0]
    road.road_class = ["A", "B", "C"]
    road.seed = { start = 1, stop = 20, num = 20 }

``scenario_of(file)`` reads the [car], [damper], [law], [road] and [run] tables, which the
optimisation files share. Every error names the file, the line and the key.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .exceptions import ParameterError
from .scenario_file import ScenarioFile

SCENARIO_TABLES = ("title", "car", "damper", "law", "road", "run")
"""Top-level keys of the base scenario."""
RUN_KEYS = ("dt", "duration", "initial_state", "warm_up", "comfort_weighting")
"""Keys of [run]: the run settings of ``studies.sweep.Scenario``."""
SWEEP_KEYS = ("design", "metrics", "chunk_size", "parameters")
"""Keys of [sweep]."""
RANGE_KEYS = ("start", "stop", "num")
"""Keys of a range of values: ``num`` evenly spaced values from ``start`` to ``stop``."""


@dataclass(frozen=True)
class SweepSpec:
    """A sweep as a file describes it.

    title : str - the file's title [-]
    plan : SweepPlan - the sweep, checked and laid out (``studies.sweep.plan_sweep``) [-]
    text : str - the file as it was read [-]
    """

    title: str
    plan: object
    text: str


def scenario_of(file: ScenarioFile):
    """The ``studies.sweep.Scenario`` of the [car], [damper], [law], [road] and [run] tables."""
    from .control import Passive
    from .scenario import _car, _damper, _measured, _typed
    from .studies.sweep import Scenario

    _, car, _, nominal = _car(file)
    damper_table = file.table(("damper",)) or {"type": "Linear"}
    damper = _damper(file, ("damper",), damper_table, nominal)
    law_table = file.table(("law",))
    law = _typed(file, "laws", ("law",), law_table) if law_table else Passive()
    road_table = file.table(("road",), required=True)
    if road_table.get("type") == "Measured" and "file" in road_table:
        road = _measured(file, ("road",), road_table)
    else:
        road = _typed(file, "roads", ("road",), road_table)
    run = file.table(("run",))
    file.check_keys(("run",), run, RUN_KEYS)
    return file.build(Scenario, ("run",), run,
                      defaults={"car": car, "damper": damper, "controller": law, "road": road})


def parameter_values(file: ScenarioFile, path: tuple, value):
    """The values of one swept parameter: a list, or ``{start, stop, num}`` (evenly spaced;
    integers when start and stop are and the spacing is whole)."""
    if isinstance(value, list):
        return value
    if not isinstance(value, dict):
        raise file.error(path, f"={value!r} must be a list of values or a range "
                         "{ start = ..., stop = ..., num = ... }")
    file.check_keys(path, value, RANGE_KEYS)
    missing = [key for key in RANGE_KEYS if key not in value]
    if missing:
        raise file.error(path, f"has no `{missing[0]}`: a range needs start, stop and num, "
                         "e.g. { start = 0.1, stop = 0.6, num = 11 }")
    start, stop, num = value["start"], value["stop"], value["num"]
    for key, item in (("start", start), ("stop", stop)):
        if isinstance(item, bool) or not isinstance(item, (int, float)) \
                or not np.isfinite(item):
            raise file.error(path + (key,), f"={item!r} must be a finite number")
    if isinstance(num, bool) or not isinstance(num, int) or num < 1:
        raise file.error(path + ("num",), f"={num!r} must be a whole number of values >= 1")
    values = np.linspace(start, stop, num)
    whole = isinstance(start, int) and isinstance(stop, int) and np.all(values == np.round(
        values))
    return values.astype(np.int64).tolist() if whole else values.tolist()


def _parameters(file: ScenarioFile, scenario) -> dict:
    """The [sweep.parameters] table as name -> values; dotted keys (damper.gamt) and quoted
    ones ("damper.gamt") both name a parameter."""
    from .studies.sweep import COMPONENTS, check_parameter

    table = file.table(("sweep", "parameters"), required=True)
    if not table:
        raise file.error(("sweep", "parameters"), "is empty: name at least one parameter, "
                         "e.g. damper.gamt = [0.2, 0.3, 0.4]")
    found = {}
    for key, value in table.items():
        entries = ([((key, field), f"{key}.{field}", v) for field, v in value.items()]
                   if key in COMPONENTS and isinstance(value, dict) else [((key,), key, value)])
        for parts, name, given in entries:
            path = ("sweep", "parameters", *parts)
            try:
                check_parameter("sweep", scenario, name)
            except ParameterError as error:
                raise file.error(path, f"is not a parameter of this scenario: "
                                 f"{str(error).removeprefix('sweep: ')}") from None
            found[name] = (path, parameter_values(file, path, given))
    return found


def load_sweep(path) -> SweepSpec:
    """The sweep of the file ``path``, checked as ``sweep`` will run it (every value given to
    its component, every kind of batch planned): ParameterError naming the file, the line and
    the key when it is not a valid one."""
    from .studies.sweep import DEFAULT_CHUNK_SIZE, plan_sweep

    file = ScenarioFile(path)
    file.check_keys((), file.data, (*SCENARIO_TABLES, "sweep"))
    title = file.data.get("title", file.path.stem)
    if not isinstance(title, str):
        raise file.error(("title",), f"={title!r} must be a string")
    scenario = scenario_of(file)
    options = file.table(("sweep",), required=True)
    file.check_keys(("sweep",), options, SWEEP_KEYS)
    found = _parameters(file, scenario)
    metrics = options.get("metrics")
    design = options.get("design", "factorial")
    chunk_size = options.get("chunk_size", DEFAULT_CHUNK_SIZE)
    parameters = {name: values for name, (_, values) in found.items()}
    try:
        plan = plan_sweep(scenario, parameters, metrics, design=design, chunk_size=chunk_size)
    except ParameterError as error:
        message = str(error).removeprefix("sweep: ")
        named = next((p for name, (p, _) in found.items() if f"[{name!r}]" in message
                      or f"`{name.partition('.')[2]}`" in message), None)
        key = next((k for k in ("metrics", "design", "chunk_size") if f"`{k}`" in message),
                   None)
        where = named or (("sweep", key) if key else ("sweep",))
        raise file.error(where, f"cannot run: {message}") from None
    return SweepSpec(title, plan, file.text)

