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



def _pids_of_nested_jobs():
    """In a worker: (this process, the processes that ran the jobs it hands on)."""
    return os.getpid(), _workers.run_all([(_pid_after, (0.0,)) for _ in range(3)])


def _started(job):
    """``job`` once an idle worker has taken it (within a minute)."""
    deadline = time.monotonic() + 60.0
    while not (job.future.running() or job.future.done()):
        assert time.monotonic() < deadline
        time.sleep(0.01)
    return job


def test_a_worker_runs_the_jobs_it_hands_on_itself():
    """A job that hands out jobs of its own, run by a worker of the pool: they run in that
    worker (a worker never starts a pool inside the pool), and their results come back."""
    worker, nested = _started(_workers.Job(_pids_of_nested_jobs)).result()
    assert worker != os.getpid()
    assert nested == [worker] * 3


def test_a_job_no_worker_started_runs_here_and_one_a_worker_started_there():
    # more busy jobs than workers, so that the pool's call queue (a job beyond its workers)
    # is full and the job behind them waits, not started
    busy = [_workers.pool().submit(_pid_after, 1.0) for _ in range(_workers.cores() + 2)]
    queued = _workers.Job(_pid_after, (0.0,))
    assert queued.result() == os.getpid()  # every worker busy: taken back
    assert all(future.result() != os.getpid() for future in busy)
    assert _started(_workers.Job(_pid_after, (0.5,))).result() != os.getpid()
