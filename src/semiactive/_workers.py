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


_IN_WORKER = False
"""True in a worker process of the pool (``_mark_worker``): it never starts a pool of its own,
so work that would go to workers runs in it."""


def _mark_worker() -> None:
    """The pool's initializer: mark this process as one of its workers."""
    global _IN_WORKER
    _IN_WORKER = True


def pool(processes: int | None = None):
    """The reusable pool of ``processes`` worker processes (None: ``cores()``), started on
    first use."""
    return loky.get_reusable_executor(max_workers=processes or cores(),
                                      initializer=_mark_worker)


def _submit(processes, function, args):
    """The future of ``function(*args)`` in the pool of ``processes`` workers (None:
    ``cores()``), or None where no pool starts (in one of the pool's own workers, or in a
    daemonic process, such as some cluster workers, which may not start processes): the
    caller then runs it itself."""
    if _IN_WORKER:
        return None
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


class Job:
    """``function(*args)`` handed to the pool of ``processes`` workers (None: ``cores()``) when
    made; ``take_back`` runs it in this process instead while no worker has started it (or
    where no pool starts), and ``result`` gives its value from wherever it ran."""

    def __init__(self, function, args=(), processes: int | None = None):
        self.function, self.args = function, tuple(args)
        self.future = _submit(processes, function, self.args)
        self.done, self.value = False, None

    def take_back(self) -> None:
        """Run the job here if no worker has started it (a pool busy with other work leaves it
        queued)."""
        if not self.done and (self.future is None or self.future.cancel()):
            self.done, self.value = True, self.function(*self.args)

    def result(self):
        """The job's value: computed here if no worker had started it, else the worker's."""
        self.take_back()
        if not self.done:
            self.done, self.value = True, self.future.result()
        return self.value


def run_all(jobs: list, processes: int | None = None) -> list:
    """The results of ``jobs`` (function, positional arguments), in order, from the pool of
    ``processes`` workers (None: ``cores()``), this process taking its share: while it would
    wait it runs, from the last job back, each job no worker has started yet (a pool busy
    compiling a cold run's kernels leaves them queued). Where no pool starts, all run here."""
    handed = [Job(function, args, processes) for function, args in jobs]
    for job in reversed(handed):
        job.take_back()
    return [job.result() for job in handed]
