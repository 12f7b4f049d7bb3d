"""What every benchmark shares."""

import time

import numpy as np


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


def paired(baseline_call, candidate_call, pairs=7):
    """(median of time(baseline) / time(candidate) over interleaved pairs, median baseline
    time [s], median candidate time [s]): robust to other load, which hits both alike."""
    baseline_call()
    candidate_call()
    ratios, base, cand = [], [], []
    for _ in range(pairs):
        start = time.perf_counter()
        baseline_call()
        middle = time.perf_counter()
        candidate_call()
        end = time.perf_counter()
        ratios.append((middle - start) / (end - middle))
        base.append(middle - start)
        cand.append(end - middle)
    return float(np.median(ratios)), float(np.median(base)), float(np.median(cand))
