"""The package's pool of worker processes (``semiactive._workers``)."""

import os
import time

from semiactive import _workers


def _pid_after(seconds):
    time.sleep(seconds)
    return os.getpid()


def test_run_all_gives_every_result_in_order_and_runs_queued_jobs_here():
    """With every worker busy, the jobs no worker has started run in this process, from the
    last one back; every result comes back in the order of the jobs."""
    busy = [_workers.pool().submit(_pid_after, 1.5) for _ in range(_workers.cores())]
    jobs = [(pow, (2, k)) for k in range(6)] + [(_pid_after, (0.0,))]
    results = _workers.run_all(jobs)
    assert results[:6] == [2 ** k for k in range(6)]
    assert results[6] == os.getpid()  # the last job, taken by this process
    assert all(future.result() != os.getpid() for future in busy)

