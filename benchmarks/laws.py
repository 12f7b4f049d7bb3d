"""Speed of the control-law contract (`make bench`): the seed's law on the generated kernel
against the pre-contract kernel (`legacy_kernel.py`) on the same cases, and every law of the
library against the seed's law on the same damper, all in the same run."""

from __future__ import annotations

import numpy as np

import legacy_kernel
from common import best_time, paired
import semiactive as sa
from semiactive.engine import batch, fast
from semiactive.engine.kernel import pad_sections
from semiactive.engine.linear import exact_step_matrices
from semiactive.metrics import weighting_sos

DT = 1e-3
DURATION = 10.0
N_CASES = 10_000
N_LAW_CASES = 2_000


def _legacy_inputs(car, c_max):
    n = c_max.size
    c = np.column_stack([np.full(n, 22.0), c_max])
    phi, gain = exact_step_matrices(car.sprung_mass, car.unsprung_mass, car.spring_stiffness,
                                    car.tyre_stiffness, car.tyre_damping, c, DT)
    time = np.arange(round(DURATION / DT) + 1) * DT
    road = sa.roads.Chirp()
    static = np.full(n, (car.sprung_mass + car.unsprung_mass) * 9.80665)
    cars = np.tile([car.sprung_mass, car.unsprung_mass, car.spring_stiffness,
                    car.tyre_stiffness, car.tyre_damping], (n, 1))
    return dict(
        integrator=legacy_kernel.EXACT, damper_kind=legacy_kernel.COEFFICIENT_DAMPER,
        phi=np.ascontiguousarray(phi), gain=np.ascontiguousarray(gain), levels=c,
        time_constant=np.zeros(n), tables=np.zeros((1, 2, 2)),
        table_of_case=np.zeros(n, dtype=np.int64), table_max_speed=np.zeros(1), car=cars,
        road_z=road.displacement(time)[None], road_v=road.velocity(time)[None],
        road_of_case=np.zeros(n, dtype=np.int64), controller_kind=legacy_kernel.SIGN_SWITCHING,
        period_steps=1, initial_state=np.zeros((n, 4)), keep=np.zeros(0, dtype=np.int64),
        histories=np.empty((0, n, time.size)), summary=np.empty((n, 8, 2)),
        flags=np.zeros((n, 1), dtype=np.int64), sos=pad_sections(weighting_sos("Wk", 1 / DT)),
        static_load=static, comfort=np.empty((n, 3)), dt=DT)


def bench_contract():
    """The seed's case on the contract's kernel and on the pre-contract kernel, same inputs:
    the kernel calls alone (paired), and the whole simulate() call."""
    car = sa.parameter_set("goszczak2020")
    c_max = np.linspace(1500.0, 3000.0, N_CASES)
    inputs = _legacy_inputs(car, c_max)
    damper = sa.dampers.TwoState(c_min=22.0, c_max=c_max)
    plan = batch.plan(car, damper, sa.control.SignSwitching(), sa.roads.Chirp(),
                      duration=DURATION, dt=DT, signals=[], integrator="auto",
                      initial_state=None, comfort_weighting="Wk")
    kernel, arguments, outputs = fast.prepare(plan)
    ratio = paired(lambda: legacy_kernel.run_batch(**inputs), lambda: kernel(*arguments))[0]
    legacy = best_time(lambda: legacy_kernel.run_batch(**inputs))
    engine = best_time(lambda: kernel(*arguments))
    whole = best_time(lambda: sa.simulate(car, damper, sa.control.SignSwitching(),
                                          sa.roads.Chirp(), duration=DURATION, dt=DT,
                                          signals=[]))
    steps = N_CASES * round(DURATION / DT)
    rms = outputs[1][:, 0]  # the default summary starts with the RMS body acceleration
    return {
        "name": "seed chirp, SignSwitching + TwoState, 10,000 cases x 10 s at 1 ms: the law "
                "contract's kernel against the pre-contract kernel (same inputs, same run)",
        "pre_contract_kernel_case_steps_per_second": steps / legacy,
        "contract_kernel_case_steps_per_second": steps / engine,
        "contract_kernel_speed_ratio_paired": ratio,
        "simulate_case_steps_per_second": steps / whole,
        "simulate_overhead_seconds": whole - engine,
        "largest_rms_difference_relative": float(np.max(np.abs(
            rms / inputs["summary"][:, 0, 0] - 1.0))),
    }


LAWS = {
    "SignSwitching": sa.control.SignSwitching(),
    "PowerDriven": sa.control.PowerDriven(),
    "Skyhook": sa.control.Skyhook(),
    "Skyhook(gain)": sa.control.Skyhook(gain=2500.0),
    "Groundhook": sa.control.Groundhook(),
    "HybridHook": sa.control.HybridHook(alpha=0.7, gain=2500.0),
    "ADD": sa.control.ADD(),
    "SkyhookADD": sa.control.SkyhookADD(),
    "ClippedLQR": sa.control.ClippedLQR(),
    "Skyhook + production sensing": sa.control.Skyhook(
        sensing=sa.control.Sensing.production(seed=1)),
}


def bench_laws():
    """Every law on the same 2,000 cases, on the two-state damper (exact integrator) and on
    the continuous one (RK4), each as a paired speed ratio to the seed's law on that damper."""
    car = sa.parameter_set("goszczak2020")
    road = sa.roads.Chirp()
    c_max = np.linspace(1500.0, 3000.0, N_LAW_CASES)
    steps = N_LAW_CASES * round(DURATION / DT)
    out = {"name": "every law, 2,000 chirp cases x 10 s at 1 ms, summary only: speed relative "
                   "to the seed's law on the same damper (paired runs; 1 = as fast)"}
    for damper in (sa.dampers.TwoState(100.0, c_max), sa.dampers.Continuous(100.0, c_max)):
        label = type(damper).__name__

        def run(law, damper=damper):
            return lambda: sa.simulate(car, damper, law, road, dt=DT, signals=[])
        seed = run(LAWS["SignSwitching"])
        out[f"{label}: SignSwitching case_steps_per_second"] = steps / best_time(seed, 2)
        for name, law in LAWS.items():
            if name != "SignSwitching":
                out[f"{label}: {name}"] = paired(seed, run(law), pairs=3)[0]
    active = best_time(lambda: sa.simulate(car, sa.dampers.Active(max_force=np.linspace(
        2e3, 8e3, N_LAW_CASES)), sa.control.ActiveLQR(), road, dt=DT, signals=[]), repeats=2)
    out["Active: ActiveLQR case_steps_per_second"] = steps / active
    return out
