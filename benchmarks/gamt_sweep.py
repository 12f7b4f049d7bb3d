"""Benchmark: the seed's Fig. 2 GAMT sweep as one batch (passive Table 1 car, ISO 8608 class C,
4 speeds x 40 damping values x 4 seeds, 100 s each at dt = 1 ms, summary only).

``bench()`` returns a dict in the style of ``benchmarks/run.py`` (``bench_seed_batch``); run
this file to print it. No assertions: read the numbers.
"""

from __future__ import annotations

from common import timed
from semiactive.studies import ride


def bench(settings: ride.RideSettings | None = None, repeats: int = 3) -> dict:
    """Time the GAMT sweep of the ride study.

    settings : RideSettings or None - the sweep; None takes the report's defaults [-]
    repeats : int - timed runs after the warm-up [-]
    """
    settings = settings or ride.RideSettings()
    sweeps = []

    def run():
        sweeps.append(ride.run_gamt_sweep(settings))

    wall, first = timed(run, repeats)
    sweep = sweeps[-1]
    cases = sweep.a_w.size
    steps = round(settings.duration / settings.dt)
    return {
        "name": f"GAMT sweep (seed Fig. 2): {len(settings.speeds)} speeds x "
                f"{settings.gamt_values} damping values x {settings.seeds} seeds = {cases} "
                f"cases x {settings.duration:g} s at dt = {settings.dt:g} s, ISO 8608 class "
                f"{settings.road_class}, Passive + Linear, summary only",
        "engine_seconds": wall,
        "case_steps_per_second": cases * steps / wall,
        "first_call_seconds": first,
        "simulate_seconds": min(s.elapsed for s in sweeps),
        "cases": cases,
    }


if __name__ == "__main__":
    result = bench()
    print(result["name"])
    for key, value in result.items():
        if key != "name":
            print(f"  {key:38s} {value:,.4g}")
