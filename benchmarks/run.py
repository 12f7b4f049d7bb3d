"""Benchmarks (`make bench`): throughput of the compiled engine against baselines measured in the
same run on the same machine. Prints a table and writes results/bench.json. No assertions:
these machines are noisy; read the ratios."""

from __future__ import annotations

import json
import pathlib
import platform

import numpy as np
from scipy.integrate import solve_ivp

import semiactive as sa
from cars import bench as bench_cars
from common import best_time, paired
from gamt_sweep import bench as bench_gamt_sweep
from engine import bench_engine, bench_roads_and_dampers
from laws import bench_contract, bench_laws
from profile_file import bench as bench_profile_file
from sweeps import bench as bench_sweeps

DT = 1e-3
DURATION = 10.0
N_CASES = 10_000


def typical_script_case(car, c_min, c_max, road):
    """What a hand-written study does: solve_ivp (RK45, default tolerances, max_step = dt),
    the seed's law evaluated inside the right-hand side, output on the dt grid."""
    m1, m2 = car.sprung_mass, car.unsprung_mass
    k1, k2, c2 = car.spring_stiffness, car.tyre_stiffness, car.tyre_damping

    def rhs(t, s):
        x, vx, y, vy = s
        c = c_max if (x - y) * (vx - vy) < 0 else c_min
        z, vz = road.displacement(t), road.velocity(t)
        suspension = k1 * (y - x) + c * (vy - vx)
        return [vx, suspension / m1, vy, (k2 * (z - y) + c2 * (vz - vy) - suspension) / m2]

    t = np.arange(round(DURATION / DT) + 1) * DT
    solve_ivp(rhs, (0.0, DURATION), [0.0, 0.0, 0.0, 0.0], t_eval=t, max_step=DT)


def bench_seed_batch():
    car = sa.parameter_set("goszczak2020")
    road = sa.roads.Chirp()
    controller = sa.control.SignSwitching()
    c_max = np.linspace(1500.0, 3000.0, N_CASES)
    damper = sa.dampers.TwoState(c_min=22.0, c_max=c_max)
    steps = round(DURATION / DT)

    def engine():
        sa.simulate(car, damper, controller, road, duration=DURATION, dt=DT, signals=[])

    def engine_rms_only():
        sa.simulate(car, damper, controller, road, duration=DURATION, dt=DT, signals=[],
                    summary=["body_acceleration_rms"])

    def script():
        typical_script_case(car, 22.0, 2200.0, road)

    # paired, as the engine's other ratios (benchmarks/engine.py): this machine's speed moves
    # by tens of % within minutes, and timing the two sides minutes apart moved this ratio by
    # as much (22,000x and 32,000x in two runs of one day)
    ratio, script_time, engine_time = paired(script, engine, pairs=3)
    rms_only_ratio = paired(script, engine_rms_only, pairs=3)[0]
    single = sa.dampers.TwoState(c_min=22.0, c_max=2200.0)
    reference_time = best_time(lambda: sa.simulate(car, single, controller, road, dt=DT,
                                                   signals=[], method="reference"), repeats=1)
    per_case = engine_time / N_CASES
    return {
        "name": "seed chirp, SignSwitching + TwoState, 10,000 cases x 10 s at dt = 1 ms, "
                "summary only",
        "engine_seconds": engine_time,
        "case_steps_per_second": N_CASES * steps / engine_time,
        "solve_ivp_script_seconds_per_case": script_time,
        "ratio_to_solve_ivp_script": ratio * N_CASES,
        "ratio_to_solve_ivp_script_rms_only": rms_only_ratio * N_CASES,
        "reference_seconds_per_case": reference_time,
        "ratio_to_reference_path": reference_time / per_case,
    }


def bench_hydraulic_batch():
    """The seed's hydraulic damper (quasi-static, bypass with a 5 ms valve) in a batch."""
    road = sa.roads.Chirp()
    cars = sa.QuarterCar(sprung_mass=np.linspace(300.0, 400.0, N_CASES), unsprung_mass=30.0,
                         spring_stiffness=35373.0, tyre_stiffness=250000.0, tyre_damping=50.0)
    damper = sa.dampers.Hydraulic(critical_flow_number=1e6)
    steps = round(DURATION / DT)

    def engine():
        sa.simulate(cars, damper, sa.control.SignSwitching(), road, duration=DURATION, dt=DT,
                    signals=[])

    engine_time = best_time(engine)
    car = sa.parameter_set("goszczak2020")
    reference_time = best_time(lambda: sa.simulate(car, damper, sa.control.SignSwitching(),
                                                   road, dt=DT, signals=[],
                                                   method="reference"), repeats=1)
    return {
        "name": "seed chirp, SignSwitching + Hydraulic (CFL 1e6, 5 ms valve), 10,000 cases x "
                "10 s at dt = 1 ms, summary only",
        "engine_seconds": engine_time,
        "case_steps_per_second": N_CASES * steps / engine_time,
        "reference_seconds_per_case": reference_time,
        "ratio_to_reference_path": reference_time / (engine_time / N_CASES),
    }


def _cpu_name():
    try:
        for line in pathlib.Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def main():
    results = [bench_engine(), bench_roads_and_dampers(), bench_contract(), bench_laws(),
               bench_seed_batch(), bench_hydraulic_batch(), bench_gamt_sweep(),
               bench_profile_file(), *bench_sweeps(), *bench_cars()]
    print(f"CPU: {_cpu_name()}")
    for r in results:
        print(r["name"])
        for key, value in r.items():
            if key != "name":
                print(f"  {key:38s} {value:,.4g}")
    out = pathlib.Path("results")
    out.mkdir(exist_ok=True)
    meta = {"machine": _cpu_name(), "python":
            platform.python_version(), "semiactive": sa.__version__}
    (out / "bench.json").write_text(json.dumps({"meta": meta, "results": results}, indent=2))


if __name__ == "__main__":
    main()
