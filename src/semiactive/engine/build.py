"""One compiled kernel per (law family, damper) pair, generated from ``_kernel_template``.

A law family (``law_family``) is the set of the library's laws one kernel holds, each case
running its own by its index; a user's law is a family of one. The generated module binds the
pair's compiled functions to the names the template calls and
writes the signal and summary code from the tables of ``semiactive.signals``; it is written
into the package's keyed cache directory (``semiactive._compiled``), so that its numba cache
is keyed on the whole package source: an edit of a law, a damper, the hydraulics or a signal
definition can never run stale machine code. Generated once per source version, compiled once
(numba ``cache=True``), then loaded from disk.
"""

from __future__ import annotations

import concurrent.futures
import contextlib
import dataclasses
import functools
import hashlib
import importlib.util
import inspect
import os
import pathlib
import re
import sys
import tempfile
import uuid

import filelock
import llvmlite.binding as llvm
import numba
import numpy as np
from numba.core.caching import _CacheLocator
from numba.core.compiler_lock import global_compiler_lock
from numba.core.registry import cpu_target

from .. import _compiled, _workers
from . import vehicle_code
from .kernel import CACHE_LINE, EXACT
from ..control import LAWS
from ..dampers import Damper
from ..signals import SIGNAL_INDEX, SIGNALS, metric

_TEMPLATE = pathlib.Path(__file__).with_name("_kernel_template.py")
_VEHICLE_TEMPLATE = pathlib.Path(__file__).with_name("_vehicle_template.py")
_BLOCK = re.compile(r"^( *)# <(?P<name>\w+)>\n.*?^ *# </(?P=name)>\n", re.S | re.M)


def fingerprint(cls) -> str:
    """sha256 of the source file defining ``cls`` when it lies outside this package (the
    package's own source already keys the cache directory), so that a user's law or damper
    edited in their own file is recompiled; a class without a source file (typed into an
    interpreter) gets a fresh token, i.e. no reuse across processes."""
    module = sys.modules.get(cls.__module__)
    path = getattr(module, "__file__", None)
    if path and pathlib.Path(path).resolve().is_relative_to(_compiled.PACKAGE_ROOT):
        return "package"
    try:
        text = pathlib.Path(inspect.getsourcefile(cls)).read_bytes()
    except (TypeError, OSError):
        return uuid.uuid4().hex
    return hashlib.sha256(text).hexdigest()[:16]


REGISTRY: dict[str, type] = {}
"""Classes that cannot be imported by name (defined inside a function or by exec), by key."""


def _import_line(cls, alias, key):
    """The line binding ``alias`` to ``cls`` in a generated module."""
    module = sys.modules.get(cls.__module__)
    if module is not None and getattr(module, cls.__qualname__, None) is cls:
        return f"from {cls.__module__} import {cls.__qualname__} as {alias}"
    REGISTRY[key] = cls
    return f"from semiactive.engine.build import REGISTRY as _REGISTRY\n{alias} = _REGISTRY[{key!r}]"


def switching_rule(law_class):
    """The switching function an on-off kernel runs for ``law_class``: its own, or the
    constant one of a law whose demand never changes (``Controller.constant_switching``);
    None for a law that has neither."""
    if law_class.switching is not None:
        return law_class.switching
    return law_class.constant_switching


def kernel_on_off(law_class, on_off) -> bool:
    """Whether the kernel runs ``law_class`` (on-off when ``on_off``) as an on-off law: an
    on-off law, or a constant one, which then shares its damper's on-off family kernel."""
    return bool(on_off) or law_class.constant_switching is not None


def law_family(law_class, on_off) -> tuple:
    """The laws whose rules one kernel holds, ``law_class`` among them; a family of one for a
    law outside the library (``control.LAWS``) or one that does not declare its
    ``parameter_count``. Two kinds of family:

    - on-off laws: the library's on-off laws that declare their ``parameter_count`` and share
      the law's need of the accelerations (``reads_acceleration``) and its kind (semi-active or
      active). Each lane computes every member's switching function and keeps its own case's
      (branches the vectoriser turns into selects): a few multiplications each, nothing
      against the step's hundreds of operations.
    - clipped continuous laws: the library's laws with the same ``clipped_force`` function
      (``measurements.linear_clipped_force``: skyhook, groundhook, power-driven, clipped LQR),
      which differ only in their gains: one rule, no choice in the kernel.

    A constant law (``Controller.constant_switching``: Passive) is an on-off family member
    by that switching function (``kernel_on_off``).

    Why: every distinct kernel costs seconds of compilation, and `make paper` needed 13 of
    them, one per (law, damper) pair it runs. Continuous laws with different rules are not
    shared: with three or more demands, each with its branches and its division, LLVM left the
    lane loop scalar, 4.4x slower than the law's own kernel; with every clipped rule computed
    and one division, the lanes vectorised but ran at 0.72 of the law's own kernel
    (docs/engine.md)."""
    if law_class not in LAWS or law_class.parameter_count is None:
        return (law_class,)
    if not on_off:
        rule = law_class.clipped_force
        if rule is None:
            return (law_class,)
        return tuple(cls for cls in LAWS if cls.clipped_force is rule
                     and cls.parameter_count is not None)

    def kind(cls):
        return reads_acceleration(cls), cls.active

    return tuple(cls for cls in LAWS if switching_rule(cls) is not None
                 and cls.parameter_count is not None and kind(cls) == kind(law_class))


def _chooses(family, on_off) -> bool:
    """Whether ``family``'s kernel picks each case's rule by an index in its law vector (an
    on-off family of several laws) rather than running the one rule its laws share."""
    return on_off and len(family) > 1


def law_vector(law_class, on_off, parameters):
    """The law argument of ``law_class``'s kernel from the cases' law vectors ``parameters``
    (..., n_p): as they are for a family of one; for a family (``law_family``), padded with
    zeros to the family's longest vector and ended by the law's index in its family, which
    picks each case's law in the kernel."""
    family = law_family(law_class, on_off)
    if not _chooses(family, on_off):
        return parameters
    count = law_class.parameter_count
    if parameters.shape[-1] != max(count, 1):  # a library law breaking its own declaration
        raise RuntimeError(f"{law_class.__name__}.parameters gives {parameters.shape[-1]} "
                           f"values, its parameter_count says {count}")
    width = max(cls.parameter_count for cls in family)
    vector = np.zeros(parameters.shape[:-1] + (width + 1,))
    vector[..., :count] = parameters[..., :count]
    vector[..., width] = family.index(law_class)
    return vector


def _law_lines(family, on_off, key):
    """The lines binding ``law_switching`` and ``law_demand`` to the rule of the family's
    law: its first law's functions where every case runs the one rule (a family of one, a
    clipped family); for an on-off family, a switching function that computes the case's law
    by the index that ends its vector (``law_vector``)."""
    rule = "from semiactive.engine.build import switching_rule as _switching_rule"
    if not _chooses(family, on_off):
        return [*_import_line(family[0], "_Law", f"{key}:law").split("\n"), rule,
                "law_switching = (_switching_rule(_Law) if _switching_rule(_Law) is not None "
                "else _Law.demand)",
                "law_demand = _Law.demand if _Law.demand is not None else _Law.switching"]
    where = max(cls.parameter_count for cls in family)
    lines = [_import_line(cls, f"_Law{j}", "") for j, cls in enumerate(family)] + [rule]
    lines += [f"_rule_{j} = _switching_rule(_Law{j})" for j in range(len(family))]
    lines += ["", "", '@numba.njit(inline="always")', "def law_switching(m, p):",
              f"    which = p[{where}]  # the case's law: its index in the family"]
    for j in range(len(family) - 1):
        lines += [f"    if which == {j}.0:", f"        return _rule_{j}(m, p)"]
    lines += [f"    return _rule_{len(family) - 1}(m, p)", "", "", "law_demand = law_switching"]
    return lines


def _header(family, on_off, damper_class, key):
    laws = ", ".join(f"{cls.__module__}:{cls.__qualname__}" for cls in family)
    damper = f"{damper_class.__module__}:{damper_class.__qualname__}"
    lines = [
        f"# generated for the law{'s' if len(family) > 1 else ''} {laws} "
        f"({'on-off' if on_off else 'continuous'}) and the damper {damper}",
        f"# sources: law {', '.join(fingerprint(cls) for cls in family)}, "
        f"damper {fingerprint(damper_class)}",
        *_law_lines(family, on_off, key),
        *_import_line(damper_class, "_Damper", f"{key}:damper").split("\n"),
        f"LAW_ON_OFF = {bool(on_off)}",
        f"LAW_READS_ACCELERATION = {reads_acceleration(family[0])}",
        "damper_target = _Damper.target_law",
        "damper_force = _Damper.force_law",
        "damper_coefficient = _Damper.coefficient_law",
        "damper_out_of_range = _Damper.out_of_range_law",
        f"DAMPER_HAS_RANGE = {damper_class.out_of_range_law is not Damper.out_of_range_law}",
        f"ACTUATOR_IS_OPENING = {bool(getattr(damper_class, 'actuator_is_opening', False))}",
        f"FORCE_VECTORISES = {bool(damper_class.force_vectorises)}",
        f"IMPORTABLE = {all(map(importable, family)) and importable(damper_class)}",
    ]
    return lines


def _terms_lines(damper_class, cells):
    """The damper's actuator terms for the quarter car's kernel: whether it has terms of its
    own (``Damper.terms_law``; the template binds them, or the actuator state as the one term)
    and how many; the numbers of the table cells it gathers (``cell_width``) and the phased
    step's groups of lanes (``lane_groups``)."""
    return [f"N_TERMS = {term_count(damper_class)}",
            f"DAMPER_HAS_TERMS = {damper_class.terms_law is not None}",
            f"CELL_WIDTH = {cell_width(damper_class, cells)}",
            f"GROUPS = {lane_groups(damper_class, cells)}"]


def lane_groups(damper_class, cells=True) -> int:
    """The groups of lanes the phased Runge-Kutta step runs each lane loop over, one after the
    other: two where it gathers table cells (``cell_width``), so that one group's gather
    overlaps the other's vector code; one where its stage forces run in lane loops of their
    own, which have no wait to hide (the table's kernel on Zen 3 1.04-1.09x faster with one,
    the same bits; docs/speed_log.md). The block is a multiple of it (``source``)."""
    return 2 if cell_width(damper_class, cells) else 1


def _defining_class(damper_class, name):
    """The class of ``damper_class``'s method resolution order that defines ``name``."""
    return next(cls for cls in damper_class.__mro__ if name in vars(cls))


def reads_cells(damper_class) -> bool:
    """Whether the quarter car's Runge-Kutta kernel gathers the damper's table cells
    (``Damper.cell_width``): a force that does not vectorise, with terms and cell laws, and
    cell laws no older than its force: a subclass that gives a force law or terms of its own
    and inherits the cell laws runs its own force, the cells' place and blend being its
    parent's (the force then runs in a lane loop of its own, as a force without cells)."""
    if (damper_class.force_vectorises or damper_class.cell_width <= 0
            or damper_class.terms_law is None or damper_class.cell_place_law is None
            or damper_class.force_of_cell_law is None):
        return False
    cells = _defining_class(damper_class, "force_of_cell_law")
    return all(issubclass(cells, _defining_class(damper_class, name))
               for name in ("force_law", "terms_law", "force_of_terms_law", "cell_place_law"))


def cell_width(damper_class, cells=True) -> int:
    """The numbers per table cell the kernel gathers for the damper (0: none), where
    ``cells`` (``GATHERS_CELLS`` for the machine's kernels) lets it gather them: without,
    a damper that reads cells computes its stage forces from its terms in lane loops of their
    own, the same bits."""
    return int(damper_class.cell_width) if cells and reads_cells(damper_class) else 0


def _compiles_for_avx512() -> bool:
    """Whether numba compiles for a CPU with AVX-512F: the features ``NUMBA_CPU_FEATURES``
    names where it is set, none for a CPU ``NUMBA_CPU_NAME`` names (a portable cache's, such
    as ``generic``), else the host's."""
    if numba.config.CPU_FEATURES is not None:
        return "+avx512f" in numba.config.CPU_FEATURES.split(",")
    if numba.config.CPU_NAME not in (None, "host"):
        return False
    return bool(llvm.get_host_cpu_features().get("avx512f", False))


GATHERS_CELLS = _compiles_for_avx512()
"""Whether the phased Runge-Kutta step gathers the table cells of a damper that reads them
(``reads_cells``; ``cell_width``), or computes its stage forces in scalar lane loops of their
own: the faster of the two differs by the vector width. With AVX-512 (Zen 5) the gathered
cells in blocks of 64 ran the table's kernel 1.65x faster than the lookups' loops (twelfth
session); with AVX2 (Zen 3) the lookups' loops ran it 1.23-1.43x faster than the gathered
cells with the RMS only and 1.26-1.59x with the default summary (four pairs of alternating
processes, 2,000 cases; docs/speed_log.md, eighteenth session). The same bits either way
(``tests/test_engine_blocks.py``)."""


def term_count(damper_class) -> int:
    """How many actuator terms of the damper the kernel keeps per lane (``_terms_lines``)."""
    return int(damper_class.term_count) if damper_class.terms_law is not None else 1


def importable(cls) -> bool:
    """Whether a fresh process imports ``cls`` by its module and name (not a class of
    ``__main__``, of a function's body or of ``exec``), so that a worker can compile its
    kernel."""
    module = sys.modules.get(cls.__module__)
    return (cls.__module__ != "__main__" and module is not None
            and getattr(module, cls.__qualname__, None) is cls)


ACCELERATIONS = {"body_acceleration", "wheel_acceleration"}
"""Measurements the kernel computes at a control sample only for a law that reads them."""

BLOCK = 16
"""Cases advanced in lockstep by one kernel loop (a multiple of every vector width)."""
PHASED_BLOCKS = (64, 32)
"""Larger blocks for a Runge-Kutta step in phases, tried in this order (``fast.form_block``)."""
CHUNK = 32
"""Road samples per lane copied at a time into the block's L1-resident road buffer (a
multiple of four: ``kernel.copy_across`` fills it four samples at a time)."""


def workspace_lanes(block) -> int:
    """The numbers in each row of a kernel's workspace for a block of ``block`` lanes [-]:
    ``block`` rounded up to whole cache lines, and to an odd count of them, so that rows come
    back to the same place within 4096 bytes only every 64 rows, not every 32 (rows of 16
    numbers) or 8 (64). A load whose address agrees in its low 12 bits with that of a store
    still in flight may wait for that store as if it read it (4K aliasing); the rows a step
    stores (the state, the filter, the accumulators) then share their place with fewer of
    the rows it loads (the maps). Against rows of ``block`` numbers, in alternating processes,
    the seed's kernel ran 1.03-1.05x faster with the RMS only and 1.0-1.3x with the default
    summary (docs/speed_log.md, thirteenth session). A row is longer than ``block`` only as
    padding: no lane loop reads past ``block``. The workspace starts on a line
    (``kernel.zeros_on_lines``), so every row does."""
    lines = -(-block // CACHE_LINE)
    return CACHE_LINE * (lines if lines % 2 else lines + 1)


def reads_acceleration(law_class) -> bool:
    """Whether the kernel must give the law the accelerations at a control sample: when it
    says it reads one, or says nothing (an empty ``reads``), unless its demand is constant."""
    if law_class.constant_switching is not None:
        return False
    return not law_class.reads or bool(set(law_class.reads) & ACCELERATIONS)


def _words(text):
    return set(re.findall(r"[A-Za-z_]\w*", text))


def _substitute(expression, names):
    return re.sub(r"[A-Za-z_]\w*", lambda m: names.get(m.group(0), m.group(0)), expression)


def accumulators(metrics):
    """The distinct (term, reduction) pairs the metrics stream, and each metric's index."""
    pairs, index = [], []
    for key in metrics:
        _, _, term, reduction, _ = metric(key)
        if (term, reduction) not in pairs:
            pairs.append((term, reduction))
        index.append(pairs.index((term, reduction)))
    return pairs, index


def _metric_lines(metrics):
    """(header constants, accumulate lines, weighted accumulate lines, finish lines) of the
    streamed metrics. Every accumulator starts from 0 (a sum, or the running maximum of a term
    >= 0, kept with ``kernel.running_max``), which is also where the kernel resets it when the
    summary's window starts after the warm-up; a final expression's ``n`` is the window's
    samples, ``n_summary``. The terms that read ``weighted`` (the ISO 2631-1 weighted body
    acceleration) are the weighted lines, which the quarter car's kernel runs in the lane loop
    of its weighting filter; such a term reads no other signal."""
    pairs, index = accumulators(metrics)
    for term, _ in pairs:
        if "weighted" in _words(term) and _words(term) & {*SIGNALS, "static_load"}:
            raise ValueError(
                f"the summary term {term!r} reads `weighted` and another signal: a term that "
                "reads the weighted body acceleration may read nothing else, neither a signal "
                "nor `static_load` (it is summed in the weighting filter's own lane loop)")
    terms = " ".join(term for term, _ in pairs)
    used = [name for name in SIGNALS if name in _words(terms)]
    expressions = " ".join(SIGNALS[name][2] for name in used)
    local = {"static_load": "static_load_l", **{name: f"signal_{name}" for name in used}}
    accumulate = []
    if "c" in _words(expressions):
        accumulate.append("c = damper_coefficient(v, actuator, q, table)")
    if "opening" in _words(expressions):
        accumulate.append("opening = actuator if ACTUATOR_IS_OPENING else 0.0")
    accumulate += [f"signal_{name} = {SIGNALS[name][2]}" for name in used]
    weighted = []
    for j, (term, reduction) in enumerate(pairs):
        lines = weighted if "weighted" in _words(term) else accumulate
        term = _substitute(term, local)
        lines.append(f"WS[R_ACC + {j}, l] += {term}" if reduction == "sum"
                     else f"WS[R_ACC + {j}, l] = running_max(WS[R_ACC + {j}, l], {term})")
    finish = []
    for o, key in enumerate(metrics):
        final = metric(key)[4]
        names = {"total": f"WS[R_ACC + {index[o]}, l]", "n": "n_summary", "sqrt": "math.sqrt",
                 **local}
        finish.append(f"summary[i, {o}] = {_substitute(final, names)}")
    header = [f"N_ACCUMULATORS = {max(len(pairs), 1)}",
              f"TRACK_JERK = {'jerk' in _words(expressions)}",
              f"WEIGHTED = {'weighted' in _words(terms)}"]
    return header, accumulate, weighted, finish


def _signal_lines():
    lines = []
    for name, index in SIGNAL_INDEX.items():
        lines.append(f"{'if' if index == 0 else 'elif'} keep[j] == {index}:")
        lines.append(f"    histories[j, i, k] = {SIGNALS[name][2]}")
    return lines


def _tuple_lines(row, size):
    items = ", ".join(f"WS[{row} + {j}, l]" for j in range(max(size, 1)))
    return [f"return ({items},)"]


def source(family, on_off, damper_class, integrator, metrics, n_p, n_q, block=BLOCK,
           key="", cells=True, sensed=False) -> str:
    """Python source of the quarter car's kernel module for this combination (``family``: a
    ``law_family``; ``key`` names it in ``REGISTRY`` when a class cannot be imported by
    name; ``cells``: whether it gathers the damper's table cells, ``cell_width``;
    ``sensed``: whether its law reads through a sensing model, ``kernel``)."""
    groups = lane_groups(damper_class, cells)
    if integrator != EXACT and block % groups:
        raise ValueError(
            f"block: {block} lanes for {damper_class.__name__}, whose Runge-Kutta step runs "
            f"in phases over {groups} equal groups of lanes, gathering table cells; the block "
            f"must be a multiple of {groups} (give {block + groups - block % groups}, or None "
            "for the form's own block)")
    metric_header, accumulate, weighted, finish = _metric_lines(metrics)
    header = _common_header(family, on_off, damper_class, key, [
        f"INTEGRATOR = {int(integrator)}", f"SENSED = {bool(sensed)}",
        *_terms_lines(damper_class, cells),
        f"WS_LANES = {workspace_lanes(block)}", f"CACHE_LINE = {CACHE_LINE}"], block, n_p, n_q,
        metric_header)
    return _generate(_TEMPLATE, {
        "header": header, "law_tuple": _tuple_lines("R_P", n_p),
        "damper_tuple": _tuple_lines("R_Q", n_q),
        "terms_tuple": _tuple_lines("row", term_count(damper_class)),
        "cell_tuple": _tuple_lines("R_K_CELL", cell_width(damper_class, cells)),
        "signals": _signal_lines(),
        "accumulate": accumulate, "accumulate_weighted": weighted, "finish": finish})


def vehicle_source(family, on_off, damper_class, metrics, n_p, n_q, n_body, n_corners,
                   block=BLOCK, key="") -> str:
    """Python source of the kernel module of a car with ``n_corners`` corners and ``n_body``
    body coordinates (``_vehicle_template``): the quarter car's generated law, damper, signal
    and metric code run for every corner, in the lane loops ``vehicle_code`` writes out."""
    metric_header, accumulate, weighted, finish = _metric_lines(metrics)
    accumulate = accumulate + weighted  # the car's corners sum them with the rest
    header = _common_header(family, on_off, damper_class, key, [
        f"N_BODY = {int(n_body)}", f"N_CORNERS = {int(n_corners)}"], block, n_p, n_q,
        metric_header)
    finish = [line.replace("R_ACC", "cr + C_ACC").replace("summary[i, ", "summary[i, corner, ")
              for line in finish]
    return _generate(_VEHICLE_TEMPLATE, {
        "header": header, "law_tuple": _tuple_lines("cr + C_P", n_p),
        "damper_tuple": _tuple_lines("cr + C_Q", n_q),
        "constants": vehicle_code.constants(n_body, n_corners),
        "record": vehicle_code.record(n_body, n_corners, _signal_lines()),
        "control": vehicle_code.control(n_body, n_corners),
        "step": vehicle_code.step(n_body, n_corners, accumulate), "finish": finish})


def _common_header(family, on_off, damper_class, key, extra, block, n_p, n_q,
                   metric_header):
    """The header lines every kernel module starts with: the laws' and the damper's bindings,
    the kernel's own ``extra`` constants, the block, the vector lengths and the metrics'."""
    return _header(family, on_off, damper_class, key) + [
        *extra, f"BLOCK = {int(block)}", f"CHUNK = {CHUNK}", f"N_P = {max(n_p, 1)}",
        f"N_Q = {max(n_q, 1)}", *metric_header]


def _generate(template, blocks) -> str:
    """``template``'s text with each of its marked blocks replaced by the lines ``blocks``
    gives for its name, at the marker's indentation."""
    def replace(match):
        indent = match.group(1)
        return "".join(f"{indent}{line}\n" for line in blocks[match.group("name")])
    return _BLOCK.sub(replace, template.read_text())


def _identifier(cls):
    return _file_name_part(f"{cls.__module__}_{cls.__qualname__}")


def _family_identifier(family):
    return (_identifier(family[0]) if len(family) == 1
            else _file_name_part("family_" + "_".join(member.__name__ for member in family)))


def _file_name_part(text):
    name = re.sub(r"\W", "_", text)
    if len(name) > 80:  # keep file names short
        name = name[-60:] + hashlib.sha256(name.encode()).hexdigest()[:8]
    return name


@dataclasses.dataclass(frozen=True)
class BatchKernel:
    """A generated kernel module's compiled ``run_block`` (one block of ``block`` cases, the
    GIL released) run over every block of a batch: ``kernel(*arguments)`` takes
    ``run_block``'s arguments without the block index. ``numba.get_num_threads()`` threads
    (set by ``numba.set_num_threads`` or ``NUMBA_NUM_THREADS``) share the blocks
    (``share_among_threads``: each takes the next block no thread has taken, where a fixed
    share per thread left the other idle for up to a quarter of a run); each block writes
    only its own cases' outputs, so no result depends on the number of threads or on which
    thread ran a block.

    A thread pool instead of a ``prange`` loop: the parallel loop's own compilation cost
    about a third of each kernel's, and it ran no faster (docs/speed_log.md)."""

    run_block: numba.core.registry.CPUDispatcher
    block: int

    def __call__(self, *arguments):
        n_blocks = arguments[-2].shape[0] // self.block  # ``lane_case``, whole blocks
        share_among_threads(lambda b: self.run_block(b, *arguments), n_blocks)

    def signature(self, arguments):
        """The numba signature of ``run_block`` for the batch's ``arguments``."""
        return (numba.int64,) + tuple(numba.typeof(argument) for argument in arguments)

    @property
    def module(self):
        """The generated module of this kernel."""
        return sys.modules[self.run_block.py_func.__module__]


def share_among_threads(work, count):
    """Call ``work(i)`` for i = 0 .. count - 1 on ``numba.get_num_threads()`` threads (the
    calling one and the pool's), each taking the next ``i`` no thread has taken, so that a
    thread slowed by other load takes fewer; it returns when every call has, and raises the
    first error a call raised. ``work`` must release the GIL to run beside the others (a
    ``nogil`` numba function) and write only outputs of its own ``i``."""
    threads = max(1, min(numba.get_num_threads(), count))
    queue = iter(range(count))  # its ``next`` hands each ``i`` to one thread (the GIL)

    def run():
        for i in queue:
            work(i)
    others = [_thread_pool().submit(run) for _ in range(threads - 1)]
    try:
        run()
    finally:
        concurrent.futures.wait(others)  # no thread left writing into the outputs
    for future in others:
        future.result()  # raises a thread's error


@functools.lru_cache(maxsize=1)
def _thread_pool():
    """The threads that run a batch's blocks beside the calling thread (one fewer than numba's
    largest thread count), started at the first batch that uses them. A process forked from
    one that had them starts its own: a fork copies the pool but not its threads, and the
    copy would wait for ever on threads it thinks idle."""
    return concurrent.futures.ThreadPoolExecutor(
        max_workers=max(1, numba.config.NUMBA_NUM_THREADS - 1),
        thread_name_prefix="semiactive-blocks")


os.register_at_fork(after_in_child=_thread_pool.cache_clear)


@functools.lru_cache(maxsize=None)
def kernel(law_class, on_off, damper_class, integrator, metrics, n_p, n_q, block=BLOCK,
           cells=True, sensed=False):
    """The ``BatchKernel`` of this (law class, on-off form, damper class, integrator, streamed
    metrics (a tuple of summary keys), law and damper vector lengths, block size, whether it
    gathers table cells, whether the law reads through a sensing model): the one of the law's
    family (``law_family``), whose law vector is ``law_vector``'s.

    ``sensed`` (a controller whose sensing is not exact, ``sensing.is_exact``) gives the
    kernel that runs the sensing model at each control sample, its estimator and its noise in
    a scalar lane loop; without it the law reads the model's exact values, and the kernel has
    no sensing code to compile (about 1-3 s of each kernel's compilation, and the sensing
    model's own in each process that compiles one)."""
    return _family_kernel(law_family(law_class, on_off), on_off, damper_class, integrator,
                          metrics, n_p, n_q, block, cell_width(damper_class, cells) > 0,
                          bool(sensed))


@functools.lru_cache(maxsize=None)
def _family_kernel(family, on_off, damper_class, integrator, metrics, n_p, n_q, block, cells,
                   sensed):
    name = _module_name("kernel", family, on_off, damper_class,
                        (integrator, metrics, n_p, n_q, block, CHUNK, cells, sensed))
    text = source(family, on_off, damper_class, integrator, metrics, n_p, n_q, block, name,
                  cells, sensed)
    return BatchKernel(_load(name, text).run_block, block)


@functools.lru_cache(maxsize=None)
def vehicle_kernel(law_class, on_off, damper_class, metrics, n_p, n_q, n_body, n_corners,
                   block=BLOCK):
    """The ``BatchKernel`` of a car with several corners (``_vehicle_template``) for
    this (law class, on-off form, damper class, streamed metrics, vector lengths, body
    coordinates, corners, block size): the one of the law's family, as ``kernel``."""
    return _family_vehicle_kernel(law_family(law_class, on_off), on_off, damper_class,
                                  metrics, n_p, n_q, n_body, n_corners, block)


@functools.lru_cache(maxsize=None)
def _family_vehicle_kernel(family, on_off, damper_class, metrics, n_p, n_q, n_body, n_corners,
                           block):
    name = _module_name("vehicle", family, on_off, damper_class,
                        (metrics, n_p, n_q, n_body, n_corners, block, CHUNK))
    text = vehicle_source(family, on_off, damper_class, metrics, n_p, n_q, n_body,
                          n_corners, block, name)
    return BatchKernel(_load(name, text).run_block, block)


def _module_name(kind, family, on_off, damper_class, variant):
    """The generated module's name: its ``kind`` of kernel, law family, form and damper, and a
    digest of the ``variant`` tuple (what else its text depends on)."""
    digest = hashlib.sha256(repr(variant).encode()).hexdigest()[:12]
    return "_".join([kind, _family_identifier(family), "onoff" if on_off else "continuous",
                     _identifier(damper_class), digest])


def _load(name, text):
    """The generated module ``name`` of source ``text``, written into the keyed cache
    directory (atomically, unless it already holds that text) and imported there."""
    directory = _compiled.CACHE_DIR / "kernels"
    directory.mkdir(parents=True, exist_ok=True)
    path = directory / f"{name}.py"
    if not path.exists() or path.read_text() != text:
        handle, temporary = tempfile.mkstemp(dir=directory, suffix=".tmp")
        with os.fdopen(handle, "w") as stream:
            stream.write(text)
        os.replace(temporary, path)  # atomic: concurrent processes see a whole file
    return _import_generated(f"semiactive._generated.{name}", path, _compiled.CACHE_DIR)


def _import_generated(module_name, path, cache_directory):
    """Import the generated kernel module file ``path`` as ``module_name``, its compiled
    functions cached in ``cache_directory``."""
    spec = importlib.util.spec_from_file_location(module_name, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[module_name] = module
    with _compiled.keyed_numba_cache(cache_directory):
        spec.loader.exec_module(module)
    return module


COMPILE_IN_WORKER = True
"""False: compile every kernel in the process that runs it (for debugging numba's compilation,
and for the test that both ways give the same bits)."""
_AHEAD = {}
"""(module name, signature) -> the future of a compilation ``compile_ahead`` started."""


def compiled(kernel, arguments):
    """``kernel`` (a ``BatchKernel``) with its machine code for the types of ``arguments``
    loaded. A kernel not in the cache yet is compiled into the cache by a worker
    process (``semiactive._workers``) and then loaded from there; a compilation that
    ``compile_ahead`` started is waited for. A kernel whose law or damper a fresh process
    cannot import by name (``IMPORTABLE`` false), or that the worker fails to compile,
    compiles here (its error, if any, raised here). One process at a time compiles a kernel
    (a file lock beside it): another process that needs it meanwhile (a test worker, a
    sweep's) waits and loads it from the cache."""
    signature = kernel.signature(arguments)
    if signature in kernel.run_block.overloads:
        return kernel
    future = _AHEAD.pop((kernel.module.__name__, signature), None)
    if future is None and _worker_compiles(kernel):
        future = _submit(kernel, signature)
    if future is not None:
        try:
            future.result()
        except Exception:  # compiled below, where its error is raised
            pass
    with _lock(kernel.module.__file__), vectorising_optimisation():
        kernel.run_block.compile(signature)
    return kernel


def compile_ahead(kernel, arguments):
    """Start compiling ``kernel`` for the types of ``arguments`` in a worker process and return
    at once, unless it is loaded, cached, under way or compiled only here; ``compiled`` then
    waits for it. A study that knows its kernels before it runs them has them compiled in
    parallel, one per core, while it computes."""
    signature = kernel.signature(arguments)
    key = (kernel.module.__name__, signature)
    if (signature not in kernel.run_block.overloads and key not in _AHEAD
            and _worker_compiles(kernel)):
        future = _submit(kernel, signature)
        if future is not None:
            _AHEAD[key] = future
    return kernel


def compiling() -> bool:
    """Whether a compilation that ``compile_ahead`` started is still under way (the worker
    processes busy with a cold cache's kernels)."""
    return any(not future.done() for future in _AHEAD.values())


def _worker_compiles(kernel) -> bool:
    """Whether a worker process is to compile ``kernel``: allowed, importable by name there,
    and not in the cache (numba's index of its cache files, in the directory numba keeps them
    in for the generated module's path: named after that path, so that the index of a cache
    copied or moved from elsewhere, which numba does not load, does not count)."""
    module = kernel.module
    index = f"{pathlib.Path(module.__file__).stem}.run_block-*.nbi"
    files = _compiled.CACHE_DIR / _CacheLocator.get_suitable_cache_subpath(module.__file__)
    return COMPILE_IN_WORKER and module.IMPORTABLE and not any(files.glob(index))


def _submit(kernel, signature):
    """The future of ``kernel``'s compilation for ``signature`` in the worker pool, or None
    where no pool starts (a daemonic process, such as some cluster workers, may not start
    processes): the kernel then compiles in the running process."""
    module = kernel.module
    return _workers.submit(_compile_in_worker, module.__name__, module.__file__,
                           str(_compiled.CACHE_DIR), signature)


def _lock(module_path):
    """The inter-process lock of the generated kernel module at ``module_path``."""
    return filelock.FileLock(f"{module_path}.lock")


def _compile_in_worker(module_name, path, cache_directory, signature):
    """In a worker process: compile the generated module's ``run_block`` at ``path`` for
    ``signature`` into ``cache_directory`` (or load it, when another process compiled it
    while this one waited for the lock)."""
    with _lock(path), vectorising_optimisation():
        _import_generated(module_name, pathlib.Path(path), cache_directory).run_block.compile(
            signature)


@contextlib.contextmanager
def vectorising_optimisation():
    """numba's "max" optimisation (``NUMBA_OPT=max``: its first pass, which inlines, run at
    -O3 with loop vectorisation, before the full pass) for the compilations inside. That first
    pass is what turns a kernel's lane loops into vector code: at numba's default level the
    same ``run_block`` ran 2.4-2.7x slower, its lane loops scalar (docs/speed_log.md). numba reads
    ``NUMBA_OPT`` once per process, into two settings of its code generator, which this sets
    for the time of a kernel's compilation only (in a worker and in a process that compiles
    one itself alike, so that both give the same machine code), leaving the user's own numba
    functions at the level they chose. It holds numba's compiler lock throughout, so that a
    compilation in another thread neither gets these settings nor restores numba's default in
    the middle of a kernel's."""
    with global_compiler_lock:
        codegen = cpu_target.target_context.codegen()
        saved = codegen._loopvect, codegen._opt_level
        codegen._loopvect, codegen._opt_level = True, 3
        try:
            yield
        finally:
            codegen._loopvect, codegen._opt_level = saved
