"""Benchmark: the overhead of a sweep over the engine's single-batch rate, in-process and on a
2-worker local dask cluster, and a sweep's peak memory against its number of cases.

The sweep is the issue's: GAMT (10) x speed (5) x road class (4) x road seed (50) = 10,000
passive cases of 100 s at dt = 1 ms on ISO 8608 roads, summary only (a_w, sigma(F_dyn)/F_stat,
suspension travel RMS), chunks of 1,000 cases. The single-batch rate is one ``simulate`` call
on the sweep's first chunk (1,000 of its cases, the same roads), so both rates count the same
work. Every figure is a ratio measured in this run; the first (compiling) run of each is left
out. Run this file to print the numbers. No assertions: read them.
"""

from __future__ import annotations

import json
import subprocess
import sys
import time

import numpy as np

import semiactive as sa
from semiactive.studies.sweep import plan_sweep, run_chunk, vary

DURATION = 100.0
DT = 1e-3
PARAMETERS = {"damper.gamt": np.linspace(0.15, 0.6, 10), "road.speed": [10.0, 15.0, 20.0, 25.0,
                                                                         30.0],
              "road.road_class": ["A", "B", "C", "D"], "road.seed": list(range(1, 51))}
METRICS = ["weighted_body_acceleration_rms", "dynamic_tyre_load_ratio",
           "suspension_deflection_rms"]
CHUNK = 1000


def scenario(duration: float = DURATION) -> sa.Scenario:
    """The passive seed car on an ISO 8608 road long enough for the fastest speed [-]."""
    road = sa.roads.ISO8608(road_class="C", speed=20.0, length=30.0 * duration + 10.0, seed=1)
    return sa.Scenario(sa.parameter_set("goszczak2020"), sa.dampers.Linear(2200.0),
                       sa.control.Passive(), road, duration=duration, dt=DT,
                       initial_state="road", warm_up=2.0)


def _single_batch(base: sa.Scenario) -> float:
    """Seconds of one ``simulate`` call on the sweep's first chunk (warm)."""
    plan = plan_sweep(base, PARAMETERS, METRICS, chunk_size=CHUNK)
    columns = plan.columns(plan.chunk_cases(0))
    classes = set(columns["road.road_class"])
    assert len(classes) == 1, "the first chunk is on one road class"
    given = {k: v for k, v in columns.items() if k != "road.road_class"}
    case = vary(base, {**given, "road.road_class": classes.pop()})
    case.simulate(METRICS)
    started = time.perf_counter()
    case.simulate(METRICS)
    return time.perf_counter() - started


def _sweep_seconds(base: sa.Scenario, **options) -> float:
    started = time.perf_counter()
    sa.sweep(base, PARAMETERS, METRICS, chunk_size=CHUNK, **options)
    return time.perf_counter() - started


def bench_overhead() -> dict:
    base = scenario()
    steps = round(DURATION / DT) + 1
    single = _single_batch(base)
    single_rate = CHUNK * steps / single
    cases = plan_sweep(base, PARAMETERS, METRICS, chunk_size=CHUNK).size
    in_process = _sweep_seconds(base)
    from distributed import Client, LocalCluster

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                      dashboard_address=None) as cluster, Client(cluster) as client:
        small = plan_sweep(scenario(duration=3.0), {"damper.gamt": [0.3]}, METRICS)
        client.run(run_chunk, small, 0)  # every worker compiles (or loads) the kernel
        on_cluster = _sweep_seconds(base, scheduler=cluster.scheduler_address)
    return {
        "name": f"sweep overhead: GAMT x speed x road class x seed = {cases:,} cases x "
                f"{DURATION:g} s at dt = {DT * 1e3:g} ms, chunks of {CHUNK}",
        "single_batch_case_steps_per_second": single_rate,
        "sweep_in_process_case_steps_per_second": cases * steps / in_process,
        "sweep_in_process_share_of_batch_rate": cases * steps / in_process / single_rate,
        "sweep_2_workers_case_steps_per_second": cases * steps / on_cluster,
        "sweep_2_workers_share_of_batch_rate": cases * steps / on_cluster / single_rate,
    }


MEMORY_SCRIPT = """
import json, resource, sys, tracemalloc
import numpy as np
sys.path.insert(0, {here!r})
from sweeps import METRICS, scenario
import semiactive as sa
seeds = int(sys.argv[1])
base = scenario(duration=3.0)
sa.sweep(base, {{"damper.gamt": [0.3], "road.speed": [20.0], "road.seed": [1]}}, METRICS)
before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
tracemalloc.start()
data = sa.sweep(base, {{"damper.gamt": np.linspace(0.15, 0.6, 10), "road.speed": [20.0],
                        "road.seed": list(range(1, seeds + 1))}}, METRICS, chunk_size=1000)
traced = tracemalloc.get_traced_memory()[1]
after = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
print(json.dumps({{"cases": int(data.attrs["cases"]), "peak_kib": after,
                   "warm_peak_kib": before, "traced_peak_bytes": traced,
                   "table_bytes": int(data.nbytes)}}))
"""


def bench_memory() -> dict:
    """Peak memory of a sweep of 1,000 and of 100,000 cases (3 s each), each in a fresh
    process: its resident set (after a small warm-up sweep that compiles the kernel, whose
    peak it may not exceed) and the peak of the Python and numpy allocations during the
    sweep (tracemalloc), against the size of its result table."""
    import pathlib

    here = str(pathlib.Path(__file__).parent)
    out = {"name": "sweep memory: 10 GAMT x N seeds, 3 s at dt = 1 ms, chunks of 1,000"}
    for seeds in (100, 10_000):
        run = subprocess.run([sys.executable, "-c", MEMORY_SCRIPT.format(here=here),
                              str(seeds)], capture_output=True, text=True, check=True)
        found = json.loads(run.stdout.strip().splitlines()[-1])
        label = f"{found['cases']}_cases"
        out[f"peak_rss_MiB_{label}"] = found["peak_kib"] / 1024
        out[f"peak_rss_over_warm_MiB_{label}"] = (found["peak_kib"] - found["warm_peak_kib"]) \
            / 1024
        out[f"sweep_allocations_peak_MiB_{label}"] = found["traced_peak_bytes"] / 2**20
        out[f"result_table_MiB_{label}"] = found["table_bytes"] / 2**20
    return out


def bench() -> list[dict]:
    return [bench_overhead(), bench_memory()]


if __name__ == "__main__":
    for result in bench():
        print(result["name"])
        for key, value in result.items():
            if key != "name":
                print(f"  {key:42s} {value:,.4g}")
