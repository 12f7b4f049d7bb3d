"""The package's one pool of worker processes, shared by every use: the compilation of kernels
(``engine.build``), the parallel reference runs of studies and the rendering of a report's
figures (``plotting.rendering_in_workers``).

loky's reusable executor: its processes start fresh (not forked from a process with numba's
threads running), no ``if __name__ == "__main__"`` guard is needed in a user's script, and they
stay for the next use. It is sized to the cores this process may use unless a caller asks for
another size, so that the uses do not resize it between them (a resize restarts processes,
which then import the package again).
"""

from __future__ import annotations

import importlib
import os
import warnings

import loky


def cores() -> int:
    """The cores this process may use [-]."""
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (
        os.cpu_count() or 1)


# A process that compiled several kernels holds their machine code and numba's compilation
# state, and loky replaces it by a fresh one once it grew by 300 MB (seen in a cold
# ``make paper``), as it should; its warning that this "usually indicates a memory leak" is
# silenced, not the replacement.
warnings.filterwarnings("ignore", message="A worker was restarted while some jobs",
                        category=UserWarning)


def pool(processes: int | None = None):
    """The reusable pool of ``processes`` worker processes (None: ``cores()``), started on
    first use."""
    return loky.get_reusable_executor(max_workers=processes or cores())


def _submit(processes, function, args):
    """The future of ``function(*args)`` in the pool of ``processes`` workers (None:
    ``cores()``), or None where no pool starts (a daemonic process, such as some cluster
    workers, may not start processes): the caller then runs it itself."""
    try:
        return pool(processes).submit(function, *args)
    except Exception:
        return None


def submit(function, *args):
    """The future of ``function(*args)`` in the pool, or None where no pool starts
    (``_submit``): the caller then runs it itself."""
    return _submit(None, function, args)


def start() -> None:
    """Start the pool's processes now, each importing the package's engine, and return at
    once: the work submitted next (a cold run's first compilations) then finds them ready
    instead of waiting the seconds a fresh process takes to import numba and the package."""
    for _ in range(cores()):
        submit(_import_engine)


def _import_engine() -> None:
    """In a worker: import what compiling a kernel needs."""
    importlib.import_module("semiactive.engine.build")


def run_all(jobs: list, processes: int | None = None) -> list:
    """The results of ``jobs`` (function, positional arguments), in order, from the pool of
    ``processes`` workers (None: ``cores()``), this process taking its share: while it would
    wait it runs, from the last job back, each job no worker has started yet (a pool busy
    compiling a cold run's kernels leaves them queued). Where no pool starts, all run here."""
    futures = [_submit(processes, function, args) for function, args in jobs]
    results = [None] * len(jobs)
    for i in reversed(range(len(jobs))):
        future = futures[i]
        if future is None or future.cancel():  # not started by a worker: run it here
            function, args = jobs[i]
            results[i] = function(*args)
    for i, future in enumerate(futures):
        if future is not None and not future.cancelled():
            results[i] = future.result()
    return results
