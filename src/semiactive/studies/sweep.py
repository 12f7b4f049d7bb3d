"""Sweeps: one scenario run over a set of cases, as a labelled table of summary metrics.

``sweep(scenario, {parameter: values, ...}, metrics=[...])`` varies any parameter of the
scenario's components, named ``component.field`` (``car.sprung_mass``, ``damper.c_max``,
``controller.gain``, ``road.speed``, ``road.seed``, ``road.road_class``) or one of the derived
parameters of ``DERIVED`` (``car.payload``, ``damper.gamt``), over a full-factorial grid (every
combination; the Dataset has one dimension per parameter) or a listed set of cases (equal-length
lists, one ``case`` dimension). It returns an ``xarray.Dataset``: the parameters as
coordinates, one variable per metric, the provenance in ``attrs``.

How it runs. The cases are cut into chunks of ``chunk_size`` cases, each one compiled batch
(``simulate`` with arrays); a parameter the engine cannot batch (a string such as a road class)
splits a chunk into one batch per value. Cases are ordered so that a chunk's cases share as
few roads as possible: parameters that cannot be batched vary slowest, then the road's, then
the others (the Dataset keeps the order they were given in). A chunk's result depends on its
cases only, not on which chunk or which process ran it, so a sweep gives the same bits
in-process or on a cluster. Chunks run in this process by default (the compiled kernel already
uses every core), or on dask.distributed: ``workers=N`` starts a local cluster, ``scheduler``
connects to a running one.

Nothing is lost: with ``store`` (a folder), each chunk is written there as it finishes (one
NetCDF file per chunk, written atomically), and a sweep started again on the same store
computes only the chunks missing; the store remembers the sweep's fingerprint (scenario,
parameters, metrics, chunks, version) and refuses a different sweep.
"""

from __future__ import annotations

import dataclasses
import datetime
import hashlib
import itertools
import json
import math
import os
import pathlib
import time
from collections.abc import Callable, Mapping

import numpy as np

from .. import __version__
from .._validation import check_choice, check_number, closest_choice
from ..control.base import Controller
from ..dampers import Damper
from ..exceptions import ParameterError
from ..metrics import WEIGHTINGS
from ..roads.base import Road
from ..signals import WEIGHTED_METRICS, all_metric_keys, metric
from ..vehicle import QuarterCar, damping_for_gamt

COMPONENTS = ("car", "damper", "controller", "road")
"""The components of a scenario, in the order their parameters are applied."""
DESIGNS = ("factorial", "listed")
"""How the values of the parameters make cases: every combination, or the i-th of each."""
DEFAULT_METRICS = ("weighted_body_acceleration_rms", "dynamic_tyre_load_ratio",
                   "suspension_deflection_rms", "suspension_deflection_peak")
"""Comfort (ISO 2631-1 a_w), road holding (sigma(F_dyn) / F_stat) and working space."""
DEFAULT_CHUNK_SIZE = 1000
"""Cases per chunk: big enough that a chunk runs at the engine's batch rate [-]."""
FIRM_FIELDS = {"Linear": "coefficient", "TwoState": "c_max", "Continuous": "c_max"}
"""The firm (or only) damping coefficient of each ideal damper, which ``damper.gamt`` sets."""
DERIVED = {
    "car.payload": ("kg", "mass added to the sprung mass (occupants, luggage)"),
    "damper.gamt": ("-", "the seed's relative damping GAMT of the damper's firm coefficient, "
                         "c = GAMT 2 m1 w01 (vehicle.damping_for_gamt), for a Linear, "
                         "TwoState or Continuous damper"),
}
"""Parameters that are not a field: (unit, meaning)."""
INITIAL_STATES = ("rest", "road")
STORE_FILE = "sweep.json"
"""The store's record of its sweep (fingerprint, chunks)."""


@dataclasses.dataclass(frozen=True)
class Scenario:
    """One run that a sweep or an optimisation varies: the components and the run settings.

    car : QuarterCar - the vehicle
    damper : Damper - the damper
    controller : Controller - the control law
    road : Road - the road
    duration : float or None - simulated time, warm-up included; None takes the road's [s]
    dt : float - fixed step [s]
    initial_state : str - "rest" or "road" (riding rigidly on the road at t = 0) [-]
    warm_up : float - time at the start left out of the summary metrics [s]
    comfort_weighting : str or None - ISO 2631-1 weighting of a_w and VDV ("Wk", "Wd",
        "Wf"); None leaves those metrics out [-]
    """

    car: QuarterCar
    damper: Damper
    controller: Controller
    road: Road
    duration: float | None = None
    dt: float = 1e-3
    initial_state: str = "rest"
    warm_up: float = 0.0
    comfort_weighting: str = "Wk"

    def __post_init__(self):
        for name, kind in (("car", QuarterCar), ("damper", Damper),
                           ("controller", Controller), ("road", Road)):
            value = getattr(self, name)
            if not isinstance(value, kind):
                raise ParameterError(f"Scenario: `{name}`={value!r} is not a {kind.__name__}: "
                                     f"give one, e.g. from semiactive.{name}s"
                                     if name != "car" else
                                     f"Scenario: `car`={value!r} is not a QuarterCar: give "
                                     "one, e.g. semiactive.parameter_set('goszczak2020')")
        check_choice("Scenario", "initial_state", self.initial_state, INITIAL_STATES)
        if self.comfort_weighting is not None:
            check_choice("Scenario", "comfort_weighting", self.comfort_weighting, WEIGHTINGS)
        if self.duration is not None:
            object.__setattr__(self, "duration", check_number(
                "Scenario", "duration", self.duration, "positive", "s", kind="time"))
        object.__setattr__(self, "dt", check_number("Scenario", "dt", self.dt, "positive",
                                                    "s", kind="time"))
        object.__setattr__(self, "warm_up", check_number(
            "Scenario", "warm_up", self.warm_up, "non_negative", "s", kind="time"))

    def run_options(self) -> dict:
        """The keywords of ``simulate`` (and of ``engine.batch.plan``) the scenario sets: its
        run settings, and no history kept."""
        return {"duration": self.duration, "dt": self.dt, "signals": [],
                "initial_state": "road" if self.initial_state == "road" else None,
                "warm_up": self.warm_up, "comfort_weighting": self.comfort_weighting}

    def simulate(self, summary):
        """Run the scenario keeping no history; ``summary`` names the streamed metrics.
        Returns a ``Result``."""
        from ..simulate import simulate

        return simulate(self.car, self.damper, self.controller, self.road,
                        summary=list(summary), **self.run_options())

    def compile_ahead(self, summary) -> None:
        """Start compiling the kernel ``simulate(summary)`` runs (``simulate.compile_ahead``)."""
        from ..simulate import compile_ahead

        compile_ahead(self.car, self.damper, self.controller, self.road,
                      summary=list(summary), **self.run_options())


# --- parameters ---------------------------------------------------------------------------------


def _fields(component) -> list[str]:
    return [f.name for f in dataclasses.fields(component) if f.init]


def parameter_names(scenario: Scenario) -> tuple[str, ...]:
    """Every parameter of ``scenario`` a sweep or an optimisation can vary."""
    names = [f"{part}.{field}" for part in COMPONENTS
             for field in _fields(getattr(scenario, part))]
    return tuple(names) + tuple(name for name in DERIVED if _derived_applies(scenario, name))


def _derived_applies(scenario: Scenario, name: str) -> bool:
    return name != "damper.gamt" or type(scenario.damper).__name__ in FIRM_FIELDS


def check_parameter(owner: str, scenario: Scenario, name) -> tuple[str, str]:
    """(component, field) of parameter ``name``; ParameterError with a did-you-mean if the
    scenario has no such parameter."""
    names = parameter_names(scenario)
    if isinstance(name, str) and name in names:
        part, _, field = name.partition(".")
        return part, field
    if name in DERIVED:
        raise ParameterError(f"{owner}: `{name}` needs a damper with one firm coefficient "
                             f"({', '.join(FIRM_FIELDS)}), not "
                             f"{type(scenario.damper).__name__}: vary its own fields instead")
    close = closest_choice(name, list(names))
    hint = f"; did you mean {close!r}?" if close else ""
    raise ParameterError(f"{owner}: unknown parameter {name!r}{hint} (name one as "
                         f"component.field, component one of {', '.join(COMPONENTS)}; this "
                         f"scenario has {', '.join(names)})")


def batched(scenario: Scenario, name: str) -> bool:
    """Whether parameter ``name`` can take an array (one value per case) in one batch."""
    if name in DERIVED:
        return True
    part, _, field = name.partition(".")
    return field in getattr(getattr(scenario, part), "batch_fields", ())


def vary(scenario: Scenario, values: Mapping) -> Scenario:
    """``scenario`` with each parameter of ``values`` set: an array (n,) makes a batch of n
    cases, a scalar one value. Derived parameters apply after the fields: ``car.payload`` adds
    to the sprung mass, ``damper.gamt`` sets the firm coefficient for the varied car."""
    changes = {part: {} for part in COMPONENTS}
    for name, value in values.items():
        part, field = check_parameter("vary", scenario, name)
        changes[part][field] = value
    car_changes = dict(changes["car"])
    payload = car_changes.pop("payload", None)
    car = dataclasses.replace(scenario.car, **car_changes) if car_changes else scenario.car
    if payload is not None:
        payload = check_number("vary", "car.payload", payload, "non_negative", "kg",
                               kind="mass")
        car = dataclasses.replace(car, sprung_mass=np.asarray(car.sprung_mass) + payload)
    damper_changes = dict(changes["damper"])
    gamt = damper_changes.pop("gamt", None)
    if gamt is not None:
        firm = FIRM_FIELDS[type(scenario.damper).__name__]
        if firm in damper_changes:
            raise ParameterError(f"vary: `damper.gamt` and `damper.{firm}` both set the firm "
                                 "coefficient: vary one of them")
        damper_changes[firm] = damping_for_gamt(car, gamt)
    parts = {"car": car}
    for part in ("damper", "controller", "road"):
        own = damper_changes if part == "damper" else changes[part]
        component = getattr(scenario, part)
        parts[part] = dataclasses.replace(component, **own) if own else component
    return dataclasses.replace(scenario, **parts)


def _values(name: str, given) -> np.ndarray:
    """The values of one swept parameter as a 1-D array, checked: not empty, no repeats."""
    if isinstance(given, (str, bytes)) or np.ndim(given) == 0:
        raise ParameterError(f"sweep: `parameters[{name!r}]`={given!r} must be a list of "
                             f"values, e.g. [{given!r}] for one value")
    array = np.asarray(given)
    if array.ndim != 1 or array.size == 0:
        raise ParameterError(f"sweep: `parameters[{name!r}]` has shape {array.shape}: give a "
                             "non-empty flat list of values, e.g. np.linspace(0.1, 0.6, 11)")
    if array.dtype.kind not in "biufU":
        raise ParameterError(f"sweep: `parameters[{name!r}]` holds {array.dtype} values: give "
                             "numbers or strings")
    if array.dtype.kind in "iuf" and not np.all(np.isfinite(array)):
        raise ParameterError(f"sweep: `parameters[{name!r}]` holds a non-finite value: give "
                             "finite numbers")
    if array.dtype.kind == "b":
        array = array.astype(bool)
    return array


# --- the plan of a sweep ------------------------------------------------------------------------


@dataclasses.dataclass(frozen=True)
class SweepPlan:
    """The cases of a sweep and how they are cut into chunks.

    scenario : Scenario - the base case
    parameters : dict - parameter name -> (k,) values, in the order given
    design : str - "factorial" or "listed" [-]
    metrics : tuple of str - the summary metrics kept [-]
    chunk_size : int - cases per chunk [-]
    order : tuple of str - the parameters from slowest to fastest varying in the case order
    """

    scenario: Scenario
    parameters: dict
    design: str
    metrics: tuple
    chunk_size: int
    order: tuple

    @property
    def shape(self) -> tuple[int, ...]:
        """Shape of the result: one axis per parameter in ``order`` (factorial), or (n,)."""
        if self.design == "listed":
            return (next(iter(self.parameters.values())).size,)
        return tuple(self.parameters[name].size for name in self.order)

    @property
    def size(self) -> int:
        """Number of cases [-]."""
        return math.prod(self.shape)

    @property
    def n_chunks(self) -> int:
        return -(-self.size // self.chunk_size)

    def chunk_cases(self, chunk: int) -> range:
        """Indices of the cases of chunk ``chunk`` in the case order."""
        return range(chunk * self.chunk_size, min((chunk + 1) * self.chunk_size, self.size))

    def columns(self, cases: range) -> dict[str, np.ndarray]:
        """Each parameter's value in each of ``cases``: name -> (len(cases),) array."""
        index = np.arange(cases.start, cases.stop)
        if self.design == "listed":
            return {name: values[index] for name, values in self.parameters.items()}
        positions = np.unravel_index(index, self.shape)
        return {name: self.parameters[name][position]
                for name, position in zip(self.order, positions)}

    def fingerprint(self) -> str:
        """A digest of everything that decides the sweep's numbers and their layout: the
        scenario's every field (arrays by their bytes), the parameters' values, the design, the
        metrics, the chunks and the package version."""
        digest = hashlib.sha256()
        for part in (__version__, self.scenario, self.parameters, self.design, self.metrics,
                     self.chunk_size, self.order):
            _digest(digest, part)
        return digest.hexdigest()


def _digest(digest, value) -> None:
    """Feed ``value`` into ``digest`` unambiguously: a dataclass by its type and fields, an
    array by its dtype, shape and bytes, a mapping or sequence item by item, else its repr."""
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        digest.update(f"<{type(value).__module__}.{type(value).__qualname__}".encode())
        for field in dataclasses.fields(value):
            digest.update(f"{field.name}=".encode())
            _digest(digest, getattr(value, field.name))
        digest.update(b">")
    elif isinstance(value, np.ndarray):
        digest.update(f"array{value.dtype.str}{value.shape}".encode())
        digest.update(np.ascontiguousarray(value).tobytes())
    elif isinstance(value, Mapping):
        digest.update(b"{")
        for key, item in value.items():
            _digest(digest, key)
            _digest(digest, item)
        digest.update(b"}")
    elif isinstance(value, (list, tuple)):
        digest.update(b"(")
        for item in value:
            _digest(digest, item)
        digest.update(b")")
    else:
        digest.update(f"{type(value).__name__}:{value!r};".encode())


def plan_sweep(scenario: Scenario, parameters: Mapping, metrics=None, *,
               design: str = "factorial", chunk_size: int = DEFAULT_CHUNK_SIZE) -> SweepPlan:
    """Check a sweep and lay out its cases (``SweepPlan``); nothing runs. Every value of every
    parameter is given to its component (which refuses what it must) and every batch kind of the
    sweep is planned as the engine will run it, so bad input fails here."""
    if not isinstance(scenario, Scenario):
        raise ParameterError(f"sweep: `scenario`={scenario!r} is not a Scenario: build one, "
                             "e.g. sa.Scenario(car, damper, controller, road, duration=100.0)")
    design = check_choice("sweep", "design", design, DESIGNS)
    if not isinstance(parameters, Mapping) or not parameters:
        raise ParameterError(f"sweep: `parameters`={parameters!r} must be a non-empty mapping "
                             "of parameter name to values, e.g. {'damper.gamt': [0.2, 0.3]}")
    if isinstance(chunk_size, bool) or not isinstance(chunk_size, (int, np.integer)) \
            or chunk_size < 1:
        raise ParameterError(f"sweep: `chunk_size`={chunk_size!r} must be a whole number of "
                             f"cases >= 1, e.g. {DEFAULT_CHUNK_SIZE}")
    metrics = check_metrics("sweep", metrics, scenario)
    values = {}
    for name, given in parameters.items():
        check_parameter("sweep", scenario, name)
        values[name] = _values(name, given)
        if design == "factorial" and len(np.unique(values[name])) != values[name].size:
            raise ParameterError(f"sweep: `parameters[{name!r}]` repeats a value: give each "
                                 "value once (a factorial grid needs distinct coordinates)")
    if design == "listed":
        sizes = {name: v.size for name, v in values.items()}
        if len(set(sizes.values())) != 1:
            raise ParameterError(f"sweep: a listed design needs lists of one length, got "
                                 f"{sizes}: give each parameter one value per case, or use "
                                 "design='factorial'")
        order = tuple(values)
    else:
        def rank(name):
            return (0 if not batched(scenario, name) else 1 if name.startswith("road.") else 2)
        order = tuple(sorted(values, key=rank))  # sorted() is stable: given order within ranks
    plan = SweepPlan(scenario, values, design, metrics, int(chunk_size), order)
    _check_cases(plan)
    return plan


def check_metrics(owner: str, metrics, scenario: Scenario) -> tuple[str, ...]:
    """The summary metrics asked for, checked by name (``signals.all_metric_keys``)."""
    if metrics is None:
        return DEFAULT_METRICS
    if isinstance(metrics, str) or not metrics:
        raise ParameterError(f"{owner}: `metrics`={metrics!r} must be a non-empty list of "
                             f"metric names, e.g. {list(DEFAULT_METRICS[:2])}")
    known = all_metric_keys()
    for key in metrics:
        check_choice(owner, "metrics", key, known)
        if key in WEIGHTED_METRICS and scenario.comfort_weighting is None:
            raise ParameterError(f"{owner}: `metrics` asks for {key!r} but the scenario has no "
                                 "comfort_weighting: give one, e.g. 'Wk'")
    if len(set(metrics)) != len(metrics):
        raise ParameterError(f"{owner}: `metrics`={list(metrics)!r} names a metric twice")
    return tuple(metrics)


def _check_cases(plan: SweepPlan) -> None:
    """Give the components every value of the sweep at once, as its cases will (an open grid
    for a factorial design, the case-aligned lists for a listed one), once per combination of
    the parameters that cannot be batched, so that a value is refused where it is invalid with
    the others of its case (a c_min above that case's c_max) and accepted where it is valid;
    then plan the first case of each such combination as ``simulate`` will (steps, control
    timing, the damper's range, memory)."""
    from ..engine.batch import plan as engine_plan

    grouped = [name for name in plan.order if not batched(plan.scenario, name)]
    together = [name for name in plan.order if name not in grouped]
    if plan.design == "listed":
        grid = {name: plan.parameters[name] for name in together}
        kinds = dict.fromkeys(zip(*(plan.parameters[name].tolist() for name in grouped)))
    else:
        axes = len(together)
        grid = {name: plan.parameters[name].reshape([-1 if j == i else 1 for j in range(axes)])
                for i, name in enumerate(together)}
        kinds = itertools.product(*(plan.parameters[name].tolist() for name in grouped))
    for kind in kinds or [()]:
        fixed = dict(zip(grouped, kind))
        where = f" with {fixed}" if fixed else ""
        try:
            vary(plan.scenario, {**grid, **fixed})
        except (ParameterError, TypeError, ValueError) as error:
            raise ParameterError(f"sweep: the values of `parameters`{where} are refused: "
                                 f"{error}") from None
        first = vary(plan.scenario, {**{name: plan.parameters[name][:1] for name in together},
                                     **fixed})
        try:
            shape = engine_plan(first.car, first.damper, first.controller, first.road,
                                integrator="auto", summary=list(plan.metrics),
                                **first.run_options()).batch.shape
        except ParameterError as error:
            raise ParameterError(f"sweep: the cases{where} cannot run: {error}") from None
        if math.prod(shape) != 1:
            raise ParameterError(f"sweep: the scenario itself holds arrays (batch shape {shape}):"
                                 " give it scalar parameters and sweep the values instead")


# --- running ------------------------------------------------------------------------------------


def run_chunk(plan: SweepPlan, chunk: int, threads: int | None = None) -> dict:
    """The metrics of chunk ``chunk``: metric -> (cases,) float64, plus ``case`` (indices).
    ``threads`` sets the compiled kernel's thread count (a worker sharing its machine)."""
    if threads is not None:
        import numba

        numba.set_num_threads(max(1, min(int(threads), numba.config.NUMBA_NUM_THREADS)))
    cases = plan.chunk_cases(chunk)
    columns = plan.columns(cases)
    grouped = [name for name in plan.order if not batched(plan.scenario, name)]
    out = {key: np.empty(len(cases)) for key in plan.metrics}
    if grouped:
        keys = [tuple(columns[name][i].item() for name in grouped) for i in range(len(cases))]
        groups = {}
        for i, key in enumerate(keys):
            groups.setdefault(key, []).append(i)
    else:
        groups = {(): list(range(len(cases)))}
    runs = []
    for key, rows in groups.items():
        rows = np.asarray(rows)
        given = {name: columns[name][rows] for name in columns if name not in grouped}
        given.update(dict(zip(grouped, key)))
        runs.append((rows, vary(plan.scenario, given)))
    if len(runs) > 1:  # groups of other laws or dampers: their kernels compile side by side
        for _, case in runs:
            case.compile_ahead(plan.metrics)
    for rows, case in runs:
        result = case.simulate(plan.metrics)
        for metric_key in plan.metrics:
            out[metric_key][rows] = np.broadcast_to(result.summary[metric_key], rows.shape)
    out["case"] = np.arange(cases.start, cases.stop)
    return out


class Store:
    """A folder holding the finished chunks of one sweep, one NetCDF file each.

    folder : path - the store's folder (created when missing) [-]
    plan : SweepPlan - the sweep it holds; a folder holding another sweep is refused [-]
    """

    def __init__(self, folder, plan: SweepPlan):
        self.folder = pathlib.Path(folder)
        self.plan = plan
        fingerprint = plan.fingerprint()
        record = self.folder / STORE_FILE
        if record.exists():
            try:
                held = json.loads(record.read_text())["fingerprint"]
            except (OSError, ValueError, KeyError, TypeError):
                raise ParameterError(f"sweep: `store`={str(folder)!r} holds a damaged "
                                     f"{STORE_FILE}: give a new folder or remove it") from None
            if held != fingerprint:
                raise ParameterError(
                    f"sweep: `store`={str(folder)!r} holds the chunks of a different sweep "
                    "(another scenario, parameters, metrics, chunk size or version): nothing "
                    "is mixed; give a new folder, or remove that one to start again")
        else:
            if self.folder.exists() and any(self.folder.iterdir()):
                raise ParameterError(f"sweep: `store`={str(folder)!r} is a folder with other "
                                     f"files and no {STORE_FILE}: give a new or empty folder")
            self.folder.mkdir(parents=True, exist_ok=True)
            _atomic_write(record, json.dumps({"fingerprint": fingerprint,
                                              "chunks": plan.n_chunks,
                                              "cases": plan.size}, indent=2).encode())

    def path(self, chunk: int) -> pathlib.Path:
        return self.folder / f"chunk_{chunk:06d}.nc"

    def done(self) -> set[int]:
        """The chunks already written."""
        return {chunk for chunk in range(self.plan.n_chunks) if self.path(chunk).exists()}

    def write(self, chunk: int, values: dict) -> None:
        """Write one finished chunk (atomically: a killed write leaves no chunk file)."""
        import xarray as xr

        data = xr.Dataset({key: ("case", values[key]) for key in self.plan.metrics},
                          coords={"case": values["case"].astype(np.int32)})
        _atomic_write(self.path(chunk), data.to_netcdf(engine="scipy"))

    def read(self, chunk: int) -> dict:
        import xarray as xr

        with xr.open_dataset(self.path(chunk), engine="scipy") as data:
            values = {key: data[key].values.astype(np.float64) for key in self.plan.metrics}
            values["case"] = data["case"].values.astype(np.int64)
        return values


def _atomic_write(path: pathlib.Path, payload: bytes) -> None:
    temporary = path.with_name(path.name + f".{os.getpid()}.tmp")
    temporary.write_bytes(payload)
    os.replace(temporary, path)


def connect(workers, scheduler):
    """(dask Client or None, the local cluster it started or None, kernel threads per task)
    for ``workers`` (a local cluster of that many processes) or ``scheduler`` (an address);
    (None, None, None) for neither: run in this process."""
    if workers is not None and scheduler is not None:
        raise ParameterError("sweep: give `workers` (a local cluster) or `scheduler` (a "
                             "running one), not both")
    if workers is None and scheduler is None:
        return None, None, None
    try:
        from distributed import Client, LocalCluster
    except ImportError:
        raise ParameterError("sweep: `workers` and `scheduler` need dask.distributed: pip "
                             "install 'semiactive[scale]'") from None
    if scheduler is not None:
        if not isinstance(scheduler, str) or not scheduler.strip():
            raise ParameterError(f"sweep: `scheduler`={scheduler!r} must be an address, e.g. "
                                 "'tcp://10.0.0.5:8786'")
        try:
            return Client(scheduler, timeout=SCHEDULER_TIMEOUT), None, None
        except (OSError, TimeoutError) as error:
            raise ParameterError(
                f"sweep: `scheduler`={scheduler!r} does not answer within "
                f"{SCHEDULER_TIMEOUT} s ({type(error).__name__}: {error}): start it "
                "(dask scheduler), check the address and port, or run without it") from None
    if isinstance(workers, bool) or not isinstance(workers, (int, np.integer)) or workers < 1:
        raise ParameterError(f"sweep: `workers`={workers!r} must be a whole number >= 1, "
                             "e.g. 2")
    cluster = LocalCluster(n_workers=int(workers), threads_per_worker=1, processes=True,
                           host="127.0.0.1", dashboard_address=None)
    threads = max(1, (os.cpu_count() or 1) // int(workers))
    return Client(cluster), cluster, threads


SCHEDULER_TIMEOUT = 5
"""Seconds to wait for a scheduler to answer [s]."""


def _run_chunks(plan: SweepPlan, missing: list[int], client, threads, finished: Callable):
    """Run the ``missing`` chunks, calling ``finished(chunk, values)`` as each one ends."""
    if client is None:
        for chunk in missing:
            finished(chunk, run_chunk(plan, chunk))
        return
    from distributed import as_completed

    shared = client.scatter(plan, broadcast=True)
    key = plan.fingerprint()[:12]
    futures = {client.submit(run_chunk, shared, chunk, threads, key=f"sweep-{key}-{chunk}",
                             retries=2): chunk for chunk in missing}
    for future in as_completed(futures):
        finished(futures[future], future.result())


def sweep(scenario: Scenario, parameters: Mapping, metrics=None, *, design: str = "factorial",
          chunk_size: int = DEFAULT_CHUNK_SIZE, store=None, workers: int | None = None,
          scheduler: str | None = None, progress: Callable | None = None):
    """Run ``scenario`` over a set of cases and return their summary metrics as a Dataset.

    scenario : Scenario - the base case every case varies
    parameters : mapping - parameter name (``component.field`` or a ``DERIVED`` name, see
        ``parameter_names(scenario)``) -> list of values, in its unit
    metrics : list of str or None - summary metrics to keep (``signals.all_metric_keys()``);
        None keeps ``DEFAULT_METRICS`` [-]
    design : str - "factorial" (every combination) or "listed" (the i-th value of every list
        makes case i) [-]
    chunk_size : int - cases per compiled batch and per stored chunk [-]
    store : path or None - folder where each finished chunk is written; a sweep started again on
        it computes only the missing chunks [-]
    workers : int or None - run on a local dask.distributed cluster of this many worker
        processes (loopback only) [-]
    scheduler : str or None - address of a running dask scheduler to run on [-]
    progress : callable or None - called as ``progress(done, total, computed, elapsed)`` after
        each chunk: cases done and in all, cases computed by this call, seconds since it began
    returns : xarray.Dataset - one variable per metric (with its unit), the parameters as
        coordinates (dimensions in the order given; a ``case`` dimension for "listed"), the
        provenance in ``attrs``
    """
    plan = plan_sweep(scenario, parameters, metrics, design=design, chunk_size=chunk_size)
    return run_sweep(plan, store=store, workers=workers, scheduler=scheduler, progress=progress)


def run_sweep(plan: SweepPlan, *, store=None, workers: int | None = None,
              scheduler: str | None = None, progress: Callable | None = None):
    """Run a planned sweep (``plan_sweep``); the arguments and the result as ``sweep``."""
    held = Store(store, plan) if store is not None else None
    values = {chunk: held.read(chunk) for chunk in sorted(held.done())} if held else {}
    missing = [chunk for chunk in range(plan.n_chunks) if chunk not in values]
    client, cluster, threads = connect(workers, scheduler)
    started = time.perf_counter()
    computed = 0
    done = sum(len(plan.chunk_cases(chunk)) for chunk in values)

    def finished(chunk, result):
        nonlocal computed, done
        if held is not None:
            held.write(chunk, result)
        values[chunk] = result
        computed += len(plan.chunk_cases(chunk))
        done += len(plan.chunk_cases(chunk))
        if progress is not None:
            progress(done, plan.size, computed, time.perf_counter() - started)

    try:
        _run_chunks(plan, missing, client, threads, finished)
    finally:
        if client is not None:
            client.close()
        if cluster is not None:
            cluster.close()
    return _dataset(plan, values)


def _dataset(plan: SweepPlan, values: dict):
    """The Dataset of a finished sweep from its chunks' values."""
    import xarray as xr

    flat = {key: np.concatenate([values[c][key] for c in range(plan.n_chunks)])
            for key in plan.metrics}
    names = list(plan.parameters)
    units = {name: parameter_unit(plan.scenario, name) for name in names}
    if plan.design == "listed":
        dims = ("case",)
        coords = {name: ("case", plan.parameters[name], {"units": units[name]})
                  for name in names}
        data = {key: (dims, flat[key]) for key in plan.metrics}
    else:
        axes = [plan.order.index(name) for name in names]
        dims = tuple(names)
        coords = {name: (name, plan.parameters[name], {"units": units[name]}) for name in names}
        data = {key: (dims, flat[key].reshape(plan.shape).transpose(axes))
                for key in plan.metrics}
    dataset = xr.Dataset({key: (d, v, {"units": metric(key)[0], "long_name": metric(key)[1]})
                          for key, (d, v) in data.items()}, coords=coords)
    dataset.attrs = provenance(plan)
    return dataset


def parameter_unit(scenario: Scenario, name: str) -> str:
    """The unit of parameter ``name`` of ``scenario``, from its class's docstring [-]."""
    from ..catalogue import documented_fields

    if name in DERIVED:
        return DERIVED[name][0]
    part, _, field = name.partition(".")
    return documented_fields(type(getattr(scenario, part))).get(field, ("", ""))[0]


def provenance(plan: SweepPlan) -> dict:
    """The attributes a sweep's Dataset carries (NetCDF-safe: strings and numbers)."""
    seeds = sorted({int(getattr(plan.scenario.road, "seed"))}
                   if hasattr(plan.scenario.road, "seed") else set())
    if "road.seed" in plan.parameters:
        seeds = sorted(set(seeds) | {int(s) for s in plan.parameters["road.seed"]})
    return {
        "title": "semiactive sweep",
        "semiactive_version": __version__,
        "created": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
        "scenario": repr(plan.scenario),
        "parameters": json.dumps({k: v.tolist() for k, v in plan.parameters.items()}),
        "design": plan.design,
        "metrics": json.dumps(list(plan.metrics)),
        "road_seeds": json.dumps(seeds),
        "cases": plan.size,
        "chunk_size": plan.chunk_size,
        "fingerprint": plan.fingerprint(),
    }


def save(dataset, path) -> pathlib.Path:
    """Write a sweep's Dataset as NetCDF (netCDF3, readable without the netCDF4 library)."""
    path = pathlib.Path(path)
    _atomic_write(path, dataset.to_netcdf(engine="scipy"))
    return path
