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


def submit(function, *args):
    """The future of ``function(*args)`` in the pool, or None where no pool starts (a daemonic
    process, such as some cluster workers, may not start processes): the caller then runs it
    itself."""
    try:
        return pool().submit(function, *args)
    except Exception:
        return None
