"""The compiled batch back-end: one generated kernel call for the whole batch."""

from __future__ import annotations

import dataclasses
import hashlib
import numbers
from collections import OrderedDict

import numpy as np

from . import build
from ..control.sensing import is_exact
from ..signals import summary_keys
from .batch import RunPlan, keep_indices, unique_rows
from .kernel import EXACT, N_FLAGS, FLAG_OUT_OF_RANGE, RK4, pad_sections
from .linear import exact_step_matrices

def _exact_maps(plan: RunPlan):
    """(n, 2, 32) exact maps Phi | G for each case's actuator at target(0) and target(1)."""
    n = plan.n_cases
    if plan.integrator != EXACT:
        return np.zeros((n, 2, 32))
    rows, row_of_case = unique_rows([plan.damper_parameters[:, j]
                                     for j in range(plan.damper_parameters.shape[1])])
    levels = type(plan.damper).level_coefficients_of_rows(rows)
    coefficients = levels[row_of_case].reshape(-1)
    combos, combo_of_level = unique_rows([np.repeat(plan.car_values[:, j], 2)
                                          for j in range(5)] + [coefficients])
    phi, gain = exact_step_matrices(*combos.T, plan.dt)
    packed = np.concatenate([phi, gain], axis=-1).reshape(len(combos), 32)
    return np.ascontiguousarray(packed[combo_of_level].reshape(n, 2, 32))


KEPT_SAMPLING_BYTES = 128 * 2 ** 20
"""Memory ``road_samples`` may hold in road samplings, the least recently used dropped first:
a study running every law over the same roads (a law comparison: 19 roads of 100,000
samples, 30 MB) evaluates each road once [bytes]."""
LARGEST_KEPT_SAMPLING = 2 ** 20
"""Samples of the longest sampling kept (8 MB per array; longer ones are evaluated each
time) [-]."""
_KEPT_SAMPLINGS: OrderedDict = OrderedDict()


def road_samples(road, time):
    """(displacement [m], velocity [m/s]) of the scalar ``road`` at ``time`` [s], the grid
    ``np.arange(n) dt`` of every run (``batch.time_grid``); kept read-only within
    KEPT_SAMPLING_BYTES, roads of one class with equal fields sharing one (``_field_key``),
    except a grid longer than LARGEST_KEPT_SAMPLING."""
    key = _sampling_key(road, time)
    if key is None:
        return road.displacement(time), road.velocity(time)
    if key not in _KEPT_SAMPLINGS:
        samples = (np.array(road.displacement(time), dtype=float),
                   np.array(road.velocity(time), dtype=float))  # copies, never the road's own
        for array in samples:
            array.flags.writeable = False
        _KEPT_SAMPLINGS[key] = samples
        while sum(z.nbytes + v.nbytes for z, v in _KEPT_SAMPLINGS.values()) > \
                KEPT_SAMPLING_BYTES:
            _KEPT_SAMPLINGS.popitem(last=False)
        return samples
    _KEPT_SAMPLINGS.move_to_end(key)
    return _KEPT_SAMPLINGS[key]


def _sampling_key(road, time):
    """(class, a key per field, samples, step) of a road whose every field has a
    ``_field_key`` on a grid of at most LARGEST_KEPT_SAMPLING samples, else None. A road is a
    function of its fields (the contract of ``roads.base``); a subclass that is not a
    dataclass of its own may hold more, and is not kept."""
    if not 1 < time.size <= LARGEST_KEPT_SAMPLING or \
            "__dataclass_fields__" not in vars(type(road)):
        return None
    keys = tuple(_field_key(getattr(road, field.name)) for field in dataclasses.fields(road))
    if any(key is _NO_KEY for key in keys):
        return None
    return type(road), keys, time.size, float(time[1])


_NO_KEY = object()
"""``_field_key`` of a value that has none."""


def _field_key(value):
    """A key equal for equal values: the value itself for None, a string or one number, a
    tuple of keys for a tuple, (shape, dtype, BLAKE2 digest of the bytes) for an array (a
    measured profile); _NO_KEY for anything else (the road is then not kept)."""
    if value is None or isinstance(value, str) or (isinstance(value, numbers.Number)
                                                   and np.ndim(value) == 0):
        return value
    if isinstance(value, tuple):
        keys = tuple(map(_field_key, value))
        return _NO_KEY if any(key is _NO_KEY for key in keys) else keys
    if isinstance(value, np.ndarray) and value.dtype.kind in "biuf":
        data = np.ascontiguousarray(value)
        return data.shape, data.dtype.str, hashlib.blake2b(data.tobytes()).hexdigest()
    return _NO_KEY


def road_table(plan: RunPlan):
    """Samples of the distinct roads of the batch on the time grid, and each case's road."""
    variants, road_of_case = plan.batch.distinct({"road": plan.road})
    z, vz = zip(*(road_samples(road, plan.time) for (road,) in variants))
    return np.ascontiguousarray(z), np.ascontiguousarray(vz), road_of_case


def lane_cases(table_of_case, block, tables=None):
    """(lane_case, lane_writes) of the kernel: the cases in order, in blocks of ``block``
    lanes whose cases share one table; a block that a table's cases do not fill repeats that
    table's last case in lanes that do not write (int64 and bool arrays). ``tables`` (the
    indices of some tables) keeps the cases of those only."""
    order = np.argsort(table_of_case, kind="stable")  # each table's cases, in their order
    ordered = table_of_case[order]
    kept = np.unique(table_of_case) if tables is None else np.asarray(tables)
    lanes, writes = [], []
    for start, end in zip(np.searchsorted(ordered, kept, side="left"),
                          np.searchsorted(ordered, kept, side="right")):
        cases = order[start:end]
        fill = -cases.size % block
        lanes += [cases, np.full(fill, cases[-1])]
        writes += [np.ones(cases.size, bool), np.zeros(fill, bool)]
    return np.concatenate(lanes).astype(np.int64), np.concatenate(writes)


def streamed_metrics(metrics):
    """The metrics the kernel streams for the asked-for ``metrics``: the default set without a
    comfort weighting streams the default set with it (through pass-through filter sections,
    the weighted columns then dropped), so that a run with ``comfort_weighting=None`` reuses
    the compiled kernel of the default run instead of compiling one of its own."""
    return summary_keys(True) if tuple(metrics) == summary_keys(False) else tuple(metrics)


def prepare(plan: RunPlan, block: int | None = None, load=build.compiled, maps: bool = True):
    """(the compiled kernel, its arguments, (histories, summary, flags) outputs) of the batch:
    everything but the call itself; the summary has a column per ``streamed_metrics``.
    ``block``: the lanes of every form's blocks (no result depends on it), or None for each
    form's own (``form_block``). Its kernels gather the table cells of a damper that reads
    them where ``build.GATHERS_CELLS`` (the machine's faster form; the same bits).
    ``maps`` False gives zeros for the exact maps, of their shape: the arguments' types, all a
    compilation needs (``simulate.compile_ahead``), without the matrix exponentials, whose
    own compilation would hold a cold run's first kernels back by seconds."""
    n = plan.n_cases
    samples = plan.time.size
    road_z, road_v, road_of_case = road_table(plan)
    metrics = streamed_metrics(plan.metrics)
    outputs = (np.empty((len(plan.keep), n, samples)), np.empty((n, len(metrics))),
               np.zeros((n, N_FLAGS), dtype=np.int64))
    histories, summary, flags = outputs
    on_off = build.kernel_on_off(type(plan.controller), plan.on_off)
    laws = build.law_vector(type(plan.controller), on_off, plan.law_parameters)
    arguments = (plan.car_values, laws, plan.control,
                 np.array([plan.period_steps, plan.delay_steps], dtype=np.int64), plan.sensing,
                 plan.damper_parameters, plan.tables, plan.table_of_case, plan.levels,
                 plan.time_constant,
                 _exact_maps(plan) if maps else np.zeros((n, 2, 32)), road_z, road_v,
                 road_of_case,
                 plan.initial_state, keep_indices(plan.keep), histories, summary, flags,
                 pad_sections(plan.sos), plan.static_load, plan.dt, plan.warm_steps)
    kernels = []
    for f, form in enumerate(plan.damper_forms):
        lanes_per_block, lanes = (_form_lanes(plan, f) if block is None
                                  else (block, _lanes(plan, f, block)))
        kernel = build.kernel(type(plan.controller), on_off, form, plan.integrator, metrics,
                              laws.shape[1], plan.damper_parameters.shape[1], lanes_per_block,
                              build.GATHERS_CELLS, not is_exact(plan.sensing))
        kernels.append((load(kernel, arguments + lanes), lanes))
    if len(kernels) == 1:
        return kernels[0][0], arguments + kernels[0][1], outputs
    return _EachForm(kernels), arguments + kernels[0][1], outputs


def form_block(plan: RunPlan, form: int) -> int:
    """The lanes per block of the damper form ``form`` (its index in ``plan.damper_forms``):
    ``build.BLOCK``, but for a form whose Runge-Kutta step gathers table cells between its
    lane loops (``build.cell_width`` with ``build.GATHERS_CELLS``: the hydraulic table's on a
    machine with AVX-512) the first of
    ``build.PHASED_BLOCKS`` (largest first) whose blocks add at most a quarter to the lanes
    (idle ones included) of blocks of ``build.BLOCK``. That step waits between its lane loops
    for the lanes' cells; with more lanes per block the wait overlaps more work (the table's
    kernel, 2,000 cases of one damper: 1.2-1.5x faster with 64 lanes than with 16), where a
    one-loop step gains nothing from more; a batch whose tables hold few cases each keeps
    small blocks, which it fills."""
    return _form_lanes(plan, form)[0]


def _form_lanes(plan: RunPlan, form: int):
    """(``form_block``, the form's ``_lanes`` in blocks of that size)."""
    lanes = _lanes(plan, form, build.BLOCK)
    if plan.integrator != RK4 or not build.cell_width(plan.damper_forms[form],
                                                      build.GATHERS_CELLS):
        return build.BLOCK, lanes
    for block in build.PHASED_BLOCKS:
        larger = _lanes(plan, form, block)
        if larger[0].size <= 1.25 * lanes[0].size:
            return block, larger
    return build.BLOCK, lanes


def _lanes(plan: RunPlan, form: int, block: int):
    """``lane_cases`` of the cases of the damper form ``form`` (its index in
    ``plan.damper_forms``): blocks of one table each where the form's laws read it
    (``Damper.reads_table``), else the form's cases in full blocks whatever their tables (a
    batch of 2,000 distinct near-laminar dampers, one per table, had run a case per block of 16
    lanes: 15.5x the time of 2,000 cases of one damper)."""
    of_form = plan.form_of_table == form
    if plan.damper_forms[form].reads_table:
        return lane_cases(plan.table_of_case, block,
                          np.flatnonzero(of_form) if len(plan.damper_forms) > 1 else None)
    group = np.where(of_form[plan.table_of_case], 0, 1)  # the form's cases, one group
    return lane_cases(group, block, np.array([0]))


class _EachForm:
    """The kernels of a batch whose dampers differ in their engine form (``RunPlan``): a call
    runs each on its own cases' lanes, into the same outputs (the given lane arrays, the first
    form's, are replaced by each kernel's own)."""

    def __init__(self, kernels):
        self.kernels = kernels

    def __call__(self, *arguments):
        for kernel, lanes in self.kernels:
            kernel(*arguments[:-2], *lanes)


def run(plan: RunPlan, block: int | None = None):
    """(histories (n_keep, n, n_samples), summary (n, len(plan.metrics)) over the samples from
    ``plan.warm_steps`` on, flags (n, N_FLAGS) over the whole run) of the batch; ``block``
    cases advance in lockstep (None: each form's own, ``form_block``; no result depends on
    it)."""
    kernel, arguments, (histories, summary, flags) = prepare(plan, block)
    kernel(*arguments)
    columns = [streamed_metrics(plan.metrics).index(key) for key in plan.metrics]
    return histories, np.ascontiguousarray(summary[:, columns]), flags


def out_of_range_messages(flags, plan: RunPlan):
    """Diagnostics of the damper leaving the range of its model (the Hydraulic table)."""
    counts = flags[:, FLAG_OUT_OF_RANGE]
    if not np.any(counts > 0):
        return []
    worst = int(np.argmax(counts))
    return [plan.damper.out_of_range_message(plan.damper_parameters[worst],
                                             int(np.sum(counts > 0)), worst,
                                             counts[worst] / plan.time.size)]
