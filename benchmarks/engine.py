"""The batch engine at the machine's limit (`make bench`): the seed's case against the plain
structure-of-arrays baseline (`baseline.py`) in the same run, the cost of each summary metric,
per-case roads against a shared road, the hydraulic damper against the seed's, and the share of
the machine's FP64 peak. Kernel figures time the compiled call alone (the baseline's maps are
set up outside its timing too); simulate figures time the whole user call."""

from __future__ import annotations

import dataclasses
import os
import pathlib

import numpy as np

import baseline
from common import paired
import semiactive as sa
from semiactive.engine import batch, fast

DT = 1e-3
DURATION = 10.0
N_CASES = 10_000
N_ROAD_CASES = 2_000
FLOPS_PER_CASE_STEP = 150
"""Floating-point operations of one case-step of the seed's case with the RMS body
acceleration only: the two exact maps (2 x 32 multiply-adds = 128), the accelerations, the law
and the accumulator (about 22)."""


def fp64_peak():
    """(peak FP64 flop/s, how it was computed): cores x clock x FMA units x lanes x 2, from
    /proc/cpuinfo (clock: the 'cpu MHz' it reports; lanes: 8 with AVX-512, 4 with AVX2;
    two FMA units per core, as on current x86 server cores)."""
    text = pathlib.Path("/proc/cpuinfo").read_text()
    mhz = max(float(line.split(":")[1]) for line in text.splitlines()
              if line.startswith("cpu MHz"))
    flags = next(line for line in text.splitlines() if line.startswith("flags"))
    lanes = 8 if "avx512f" in flags.split() else 4 if "avx2" in flags.split() else 2
    cores = os.cpu_count()
    peak = cores * mhz * 1e6 * 2 * lanes * 2
    return peak, f"{cores} cores x {mhz:.0f} MHz x 2 FMA units x {lanes} FP64 lanes x 2 flops"


def _kernel(car, damper, law, road, summary, block=None):
    plan = batch.plan(car, damper, law, road, duration=DURATION, dt=DT, signals=[],
                      integrator="auto", initial_state=None, comfort_weighting="Wk",
                      summary=summary)
    kernel, arguments, outputs = (fast.prepare(plan) if block is None
                                  else fast.prepare(plan, block))
    return (lambda: kernel(*arguments)), outputs


def bench_engine():
    car = sa.parameter_set("goszczak2020")
    road = sa.roads.Chirp()
    law = sa.control.SignSwitching()
    c_max = np.linspace(1500.0, 3000.0, N_CASES)
    c_min = np.full(N_CASES, 22.0)
    damper = sa.dampers.TwoState(c_min=22.0, c_max=c_max)
    time_grid = np.arange(round(DURATION / DT) + 1) * DT
    soft, firm = baseline.seed_maps(car, c_min, c_max, DT)
    inputs = (soft, firm, road.displacement(time_grid), road.velocity(time_grid),
              car.sprung_mass, car.spring_stiffness, c_min, c_max)
    steps = N_CASES * round(DURATION / DT)
    out = {"name": "seed chirp, SignSwitching + TwoState, 10,000 cases x 10 s at 1 ms: the "
                   "engine against the plain structure-of-arrays baseline, same run"}

    def base():
        return baseline.seed_batch(*inputs)
    rms_only, rms_outputs = _kernel(car, damper, law, road, ["body_acceleration_rms"])
    ratio, base_time, kernel_time = paired(base, rms_only)
    out["baseline_case_steps_per_second"] = steps / base_time
    out["kernel_rms_only_case_steps_per_second"] = steps / kernel_time
    out["kernel_rms_only_ratio_to_baseline"] = ratio
    out["rms_largest_relative_difference_to_baseline"] = float(np.max(np.abs(
        rms_outputs[1][:, 0] / base() - 1.0)))
    whole = paired(base, lambda: sa.simulate(car, damper, law, road, duration=DURATION, dt=DT,
                                             signals=[], summary=["body_acceleration_rms"]),
                   pairs=3)
    out["simulate_rms_only_ratio_to_baseline"] = whole[0]
    default, _ = _kernel(car, damper, law, road, None)
    out["kernel_default_summary_ratio_to_baseline"] = paired(base, default, pairs=5)[0]
    whole = paired(base, lambda: sa.simulate(car, damper, law, road, duration=DURATION, dt=DT,
                                             signals=[]), pairs=3)
    out["simulate_default_summary_ratio_to_baseline"] = whole[0]
    peak, how = fp64_peak()
    out["fp64_peak_flops"] = peak
    print(f"FP64 peak: {how}")
    out["kernel_rms_only_share_of_fp64_peak"] = steps / kernel_time * FLOPS_PER_CASE_STEP / peak
    for metrics in (["body_acceleration_rms", "weighted_body_acceleration_rms"],
                    ["body_acceleration_rms", "body_jerk_rms"],
                    ["body_acceleration_rms", "tyre_lift_off_share"],
                    ["body_acceleration_rms", "damper_power_mean", "tyre_force_peak"]):
        extra, _ = _kernel(car, damper, law, road, metrics)
        out[f"time with {' + '.join(metrics[1:])} / time with the RMS only"] = paired(
            extra, rms_only, pairs=3)[0]
    return out


def bench_roads_and_dampers():
    """Per-case roads against one shared road, and the hydraulic damper against the two-state
    one, kernel calls alone, paired."""
    n = N_ROAD_CASES
    car = dataclasses.replace(sa.parameter_set("goszczak2020"),
                              sprung_mass=np.linspace(300.0, 400.0, n))
    law = sa.control.SignSwitching()
    damper = sa.dampers.TwoState(c_min=22.0, c_max=np.linspace(1500.0, 3000.0, n))
    shared, _ = _kernel(car, damper, law, sa.roads.Chirp(), ["body_acceleration_rms"])
    own, _ = _kernel(car, damper, law, sa.roads.Chirp(amplitude=np.linspace(0.02, 0.05, n)),
                     ["body_acceleration_rms"])
    seed_default, _ = _kernel(car, damper, law, sa.roads.Chirp(), None)
    out = {
        "name": "2,000 chirp cases x 10 s at 1 ms, kernel calls alone (paired; 1 = as fast)",
        "per-case roads rate / shared road rate": paired(shared, own, pairs=5)[0],
    }
    # the seed's damper (critical flow number 1e6) runs on the near-laminar series, with its
    # 5 ms valve and with an ideal one; Amesim's default (1000) on the table
    for label, number, lag in (("", 1e6, 0.005), (" (ideal valve)", 1e6, 0.0),
                               (" (critical flow number 1000: the table)", 1e3, 0.005)):
        hydraulic = sa.dampers.Hydraulic(critical_flow_number=number, time_constant=lag)
        rms, _ = _kernel(car, hydraulic, law, sa.roads.Chirp(), ["body_acceleration_rms"])
        default, _ = _kernel(car, hydraulic, law, sa.roads.Chirp(), None)
        out[f"Hydraulic{label} rate / TwoState rate, RMS only"] = paired(shared, rms,
                                                                         pairs=3)[0]
        out[f"Hydraulic{label} rate / TwoState rate, default summary"] = paired(
            seed_default, default, pairs=3)[0]
    return out
