"""What every benchmark shares."""

import time


def timed(function, repeats=3):
    """(best wall-clock time of ``function()`` over ``repeats`` runs after one warm-up [s],
    the warm-up's time, compilation or cache load included [s])."""
    start = time.perf_counter()
    function()
    first = time.perf_counter() - start
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return min(times), first


def best_time(function, repeats=3):
    """Best wall-clock time of ``function()`` over ``repeats`` runs [s] (after one warm-up)."""
    return timed(function, repeats)[0]
