"""Optimisation files: a scenario and the optimisation of its parameters, in TOML
(``semiactive optimize FILE --out DIR``).

The [car], [damper], [law], [road] and [run] tables describe the base scenario as a sweep file's
do (``sweep_file.scenario_of``); the [optimize] table the optimisation
(``studies.optimize.OptimizationProblem``)::

    title = "Clipped skyhook on a Continuous damper, class C road"
    [car]
    parameter_set = "goszczak2020"
    [damper]
    type = "Continuous"
    c_min = 550.0
    c_max = 4400.0
    [law]
    type = "Skyhook"
    gain = 4400.0
    [road]
    type = "ISO8608"
    road_class = "C"
    length = 700.0             # covers the fastest case speed for the whole duration [m]
    [run]
    dt = 2e-3
    duration = 20.0
    initial_state = "road"
    warm_up = 1.0
    [optimize]
    variables = { "damper.c_min" = [100.0, 1500.0], "controller.gain" = [500.0, 8000.0] }
    cases = { "road.speed" = [15.0, 30.0], "road.seed" = [1, 2] }
    objectives = ["weighted_body_acceleration_rms", "dynamic_tyre_load_ratio"]
    travel_limit = 0.08        # largest peak suspension deflection over the cases [m]
    population = 16
    generations = 8
    seed = 1
    laws = ["skyhook_clipped", "sign_switching"]

``variables`` (name -> [lower, upper]) and ``cases`` (name -> a list of values, or a range
``{ start, stop, num }``) may also be tables, ``[optimize.variables]`` with one
``damper.c_min = [100.0, 1500.0]`` per line; ``passive_gamt`` is a list or a range. Values are
SI, as everywhere. Every error names the file, the line and the key, and nothing runs on a bad
file.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

from .exceptions import ParameterError
from .scenario_file import ScenarioFile
from .sweep_file import SCENARIO_TABLES, parameter_values, scenario_of

TABLE = "optimize"
"""The table of the optimisation."""


@dataclass(frozen=True)
class OptimizationSpec:
    """An optimisation as a file describes it.

    title : str - the file's title [-]
    problem : OptimizationProblem - the checked optimisation (its scenario included) [-]
    text : str - the file as it was read [-]
    """

    title: str
    problem: object
    text: str


def _entries(file: ScenarioFile, path: tuple, table) -> list[tuple[tuple, str, object]]:
    """(key path, parameter name, value) of a name -> value table: quoted keys
    ("damper.c_min") and dotted ones (damper.c_min, a nested table) both name a parameter."""
    from .studies.sweep import COMPONENTS

    if not isinstance(table, dict):
        raise file.error(path, f"={table!r} must be a table of parameter names, e.g. "
                         '{ "damper.c_min" = [100.0, 1500.0] }')
    return [(path + (key, field), f"{key}.{field}", value)
            for key, fields in table.items() if key in COMPONENTS and isinstance(fields, dict)
            for field, value in fields.items()] + \
        [(path + (key,), key, value) for key, value in table.items()
         if not (key in COMPONENTS and isinstance(value, dict))]


def _checked(file: ScenarioFile, path: tuple, check, *args):
    """``check(*args)``, its ParameterError naming the file, the line and ``path``."""
    try:
        return check(*args)
    except ParameterError as error:
        raise file.error(path, f"is refused: {str(error).removeprefix('optimize: ')}") \
            from None


def load_optimization(path) -> OptimizationSpec:
    """The optimisation of the file ``path``, checked as ``optimize`` will run it:
    ParameterError naming the file, the line and the key when it is not a valid one."""
    from .studies.optimize import OptimizationProblem, check_case, check_variable

    file = ScenarioFile(path)
    file.check_keys((), file.data, (*SCENARIO_TABLES, TABLE))
    title = file.data.get("title", file.path.stem)
    if not isinstance(title, str):
        raise file.error(("title",), f"={title!r} must be a string")
    scenario = scenario_of(file)
    table = file.table((TABLE,), required=True)
    fields = [f.name for f in dataclasses.fields(OptimizationProblem) if f.name != "scenario"]
    file.check_keys((TABLE,), table, fields)
    if "variables" not in table:
        raise file.error((TABLE,), "has no `variables`: name the parameters to optimise with "
                         'their bounds, e.g. variables = { "damper.c_min" = [100.0, 1500.0] }')
    given = dict(table)
    given["variables"] = {name: _checked(file, where, check_variable, scenario, name, bounds)
                          for where, name, bounds in _entries(file, (TABLE, "variables"),
                                                              table["variables"])}
    if "cases" in table:
        given["cases"] = {name: _checked(file, where, check_case, scenario, name,
                                         parameter_values(file, where, values))
                          for where, name, values in _entries(file, (TABLE, "cases"),
                                                              table["cases"])}
    if "passive_gamt" in table:
        given["passive_gamt"] = parameter_values(file, (TABLE, "passive_gamt"),
                                                  table["passive_gamt"])
    problem = file.build(OptimizationProblem, (TABLE,), given, defaults={"scenario": scenario})
    return OptimizationSpec(title, problem, file.text)
