"""The block kernel: no result depends on the block size or the number of threads, per-case
roads stream as a shared road does, and the summary holds what was asked for, computed as the
default run computes it."""

import numba
import numpy as np
import pytest

import semiactive as sa
from semiactive import signals
from semiactive.engine import batch, build, fast
from semiactive.engine.kernel import RK4

CAR = sa.parameter_set("goszczak2020")
N = 37  # not a multiple of any block size: the last block has idle lanes


def _plan(damper, law, road, summary=None, signals=("body_acceleration", "damping_demand")):
    return batch.plan(CAR, damper, law, road, duration=1.5, dt=1e-3, signals=list(signals),
                      integrator="auto", initial_state=None, comfort_weighting="Wk",
                      summary=summary)


SHARED_ROAD = sa.roads.Chirp(end_frequency=8.0, sweep_rate=5.0)
CASES = {
    "seed law, exact integrator": (sa.dampers.TwoState(c_min=22.0,
                                                       c_max=np.linspace(1500, 3000, N)),
                                   sa.control.SignSwitching(), SHARED_ROAD),
    "skyhook, lagged continuous damper, period, delay, production sensing": (
        sa.dampers.Continuous(c_min=100.0, c_max=np.linspace(1500, 3000, N),
                              time_constant=0.01),
        sa.control.Skyhook(period=2e-3, delay=3e-3,
                           sensing=sa.control.Sensing.production(seed=3)), SHARED_ROAD),
    # the first 20 cases on one road, the others each on its own: with blocks of 8 the first
    # two blocks read their one road directly and the others buffer several; with blocks of 16
    # cases 16-19 change sides
    "per-case roads, some blocks on one road, others on several": (
        sa.dampers.TwoState(c_min=22.0, c_max=np.linspace(1500, 3000, N)),
        sa.control.Skyhook(gain=2500.0),
        sa.roads.Chirp(end_frequency=8.0, sweep_rate=5.0,
                       amplitude=np.r_[np.full(20, 0.03), np.linspace(0.01, 0.05, N - 20)])),
    # its table's force runs in lane loops of its own between the Runge-Kutta stages'
    "hydraulic damper, ADD": (sa.dampers.Hydraulic(max_speed=np.linspace(3.0, 6.0, N)),
                              sa.control.ADD(), SHARED_ROAD),
    # near-laminar dampers (the series, one lane loop) and others (the table) in one batch:
    # two kernels, each on its own cases' blocks
    "hydraulic dampers of both forms": (
        sa.dampers.Hydraulic(critical_flow_number=np.where(np.arange(N) % 3, 1e6, 1e3)),
        sa.control.SignSwitching(), SHARED_ROAD),
    # the series' opening terms: a block whose every valve lags starts each step from the
    # terms the last one ended with, a block with an ideal valve (the first five cases)
    # computes them at the sample; the series reads no table, so its cases fill their blocks
    # whatever their tables: with blocks of 8 cases 8-15 are in a lagged block, with blocks of
    # 16 in the mixed one
    "near-laminar hydraulic, lagged and ideal valves, period and delay": (
        sa.dampers.Hydraulic(critical_flow_number=1e6,
                             time_constant=np.where(np.arange(N) < 5, 0.0, 0.005)),
        sa.control.SignSwitching(period=2e-3, delay=3e-3), SHARED_ROAD),
}


@pytest.mark.parametrize("name", CASES)
def test_block_size_and_threads_change_no_bit(name):
    damper, law, road = CASES[name]
    plan = _plan(damper, law, road)
    reference = fast.run(plan)
    threads = numba.get_num_threads()
    try:
        numba.set_num_threads(1)
        single = fast.run(plan)
    finally:
        numba.set_num_threads(threads)
    other_block = fast.run(plan, block=8)
    for got in (single, other_block):
        for a, b in zip(reference, got):
            np.testing.assert_array_equal(a, b)
    assert np.all(np.isfinite(reference[1]))


class _ForceInItsOwnLoops(sa.dampers.TwoState):
    """TwoState with its force in lane loops of its own, as a table's force runs."""

    force_vectorises = False


def test_the_runge_kutta_step_in_one_lane_loop_equals_the_step_in_several():
    fields = dict(c_min=100.0, c_max=np.linspace(1500, 3000, N), time_constant=0.01)
    for summary in (None, ["body_acceleration_rms"]):
        one = _plan(sa.dampers.TwoState(**fields), sa.control.SignSwitching(), SHARED_ROAD,
                    summary)
        several = _plan(_ForceInItsOwnLoops(**fields), sa.control.SignSwitching(),
                        SHARED_ROAD, summary)
        assert one.integrator == several.integrator == RK4
        for a, b in zip(fast.run(one), fast.run(several)):
            np.testing.assert_array_equal(a, b)


class _TableWithoutCells(sa.dampers.Hydraulic):
    """The hydraulic table's force from its terms in lane loops of its own, no cells gathered."""

    cell_width = 0
    cell_place_law = None
    force_of_cell_law = None


@pytest.mark.parametrize("gathers", [True, False], ids=["cells gathered (AVX-512's form)",
                                                      "stage forces in loops (AVX2's form)"])
def test_the_gathered_table_cells_give_the_bits_of_the_lookups(gathers, monkeypatch):
    # the machine's form chosen either way (build.GATHERS_CELLS), so that both run anywhere;
    # one damper table, the lanes differing by their roads: full blocks, in two groups of
    # lanes where the cells are gathered (one otherwise, which takes an odd block); blocks of
    # 6 leave groups of 3 (a cell copied a number at a time), of 12 one group of four lanes
    # and two more, of 64 (the phased step's largest) two groups of 32 lanes.
    # Cases 0-8 have an ideal valve: a block holding one of them recomputes the sample's terms
    # every step, a block of lagged cases only takes them from the last step's end (the phased
    # step's kept terms), and the blocks of 6, 12, 16 and 64 mix the two differently
    road = sa.roads.Chirp(end_frequency=8.0, sweep_rate=5.0, amplitude=np.linspace(0.01, 0.05, N))
    fields = dict(time_constant=np.where(np.arange(N) < 9, 0.0, 0.005))
    monkeypatch.setattr(build, "GATHERS_CELLS", gathers)
    odd = () if gathers else (7,)  # one group of lanes takes any block
    for summary, blocks in ((None, (16, 6)), (["body_acceleration_rms"], (12, 64) + odd)):
        cells = _plan(sa.dampers.Hydraulic(**fields), sa.control.SignSwitching(), road, summary)
        lookups = _plan(_TableWithoutCells(**fields), sa.control.SignSwitching(), road, summary)
        assert cells.damper_forms == (sa.dampers.Hydraulic,)
        assert lookups.damper_forms == (_TableWithoutCells,)
        reference = fast.run(lookups)
        assert np.all(np.isfinite(reference[1]))
        for block in blocks:
            prepared = fast.prepare(cells, block)[0]
            assert prepared.module.CELL_WIDTH == (sa.hydraulics.CELL_WIDTH if gathers else 0)
            for a, b in zip(reference, fast.run(cells, block=block)):
                np.testing.assert_array_equal(a, b)


def test_a_phased_step_refuses_an_odd_block_and_the_others_take_one():
    """The phased Runge-Kutta step that gathers cells runs its lane loops over two equal
    groups of lanes: its kernel is not generated for an odd block (the error names the block
    and an even one), while the exact step's, the one-loop step's and the phased step's
    without cells (one group) are."""
    family = build.law_family(sa.control.SignSwitching, True)
    with pytest.raises(ValueError,
                       match=r"block: 7 lanes .* must be a multiple of 2 \(give 8, or None"):
        build.source(family, True, sa.dampers.Hydraulic, RK4, ("body_acceleration_rms",), 3,
                     18, block=7)
    assert "GROUPS = 2" in build.source(family, True, sa.dampers.Hydraulic, RK4,
                                        ("body_acceleration_rms",), 3, 18, block=8)
    for damper, integrator in ((sa.dampers.TwoState, 0), (sa.dampers.NearLaminarHydraulic, RK4)):
        assert "BLOCK = 7" in build.source(family, True, damper, integrator,
                                           ("body_acceleration_rms",), 3, 2, block=7)
    source = build.source(family, True, sa.dampers.Hydraulic, RK4, ("body_acceleration_rms",), 3,
                          18, block=7, cells=False)
    assert "BLOCK = 7" in source and "GROUPS = 1" in source


class _OwnTableForce(sa.dampers.Hydraulic):
    """A force of its own on the table's terms: the inherited cell laws are not its force."""

    force_of_terms_law = sa.dampers.Hydraulic.force_of_terms_law
    force_law = sa.dampers.Hydraulic.force_law


def test_the_kernel_gathers_cells_only_for_the_cell_laws_of_the_force():
    assert build.reads_cells(sa.dampers.Hydraulic)
    for damper in (_OwnTableForce, _TableWithoutCells, sa.dampers.NearLaminarHydraulic,
                   sa.dampers.TwoState, _ForceInItsOwnLoops):
        assert not build.reads_cells(damper) and build.cell_width(damper) == 0


def test_the_machine_form_follows_numbas_target_cpu(monkeypatch):
    for features, avx512 in (("+avx2,+fma,-avx512f", False), ("+avx2,+avx512f", True)):
        monkeypatch.setattr(numba.config, "CPU_FEATURES", features)
        assert build._compiles_for_avx512() is avx512
    monkeypatch.setattr(numba.config, "CPU_FEATURES", None)
    monkeypatch.setattr(numba.config, "CPU_NAME", "generic")  # a portable cache's target
    assert build._compiles_for_avx512() is False


def test_a_phased_step_takes_larger_blocks_where_its_tables_fill_them(monkeypatch):
    many = _plan(sa.dampers.Hydraulic(), sa.control.SignSwitching(),
                 sa.roads.Chirp(amplitude=np.linspace(0.01, 0.05, 200)))
    monkeypatch.setattr(build, "GATHERS_CELLS", False)  # the stage forces in loops: no wait
    assert fast.form_block(many, 0) == build.BLOCK
    monkeypatch.setattr(build, "GATHERS_CELLS", True)
    assert fast.form_block(many, 0) == 64  # 256 lanes, against 208 in blocks of 16
    # 70 cases: 128 lanes in blocks of 64, 96 in blocks of 32, against 80 in blocks of 16
    assert fast.form_block(_plan(sa.dampers.Hydraulic(), sa.control.SignSwitching(),
                                 sa.roads.Chirp(amplitude=np.linspace(0.01, 0.05, 70))), 0) == 32
    # a table per case: a block each, of 16 lanes; the series and the exact maps: 16
    one_each = _plan(sa.dampers.Hydraulic(max_speed=np.linspace(3.0, 6.0, N)),
                     sa.control.SignSwitching(), SHARED_ROAD)
    series = _plan(sa.dampers.Hydraulic(critical_flow_number=1e6), sa.control.SignSwitching(),
                   sa.roads.Chirp(amplitude=np.linspace(0.01, 0.05, 200)))
    exact = _plan(sa.dampers.TwoState(c_min=22.0, c_max=np.linspace(1500, 3000, 200)),
                  sa.control.SignSwitching(), SHARED_ROAD)
    for plan in (one_each, series, exact):
        assert fast.form_block(plan, 0) == build.BLOCK


class _SeriesWithoutTerms(sa.dampers.NearLaminarHydraulic):
    """The near-laminar series through its ``force_law`` at every stage, no terms kept."""

    terms_law = None
    force_of_terms_law = None
    term_count = 0


def test_the_kept_opening_terms_give_the_bits_of_the_force_law_at_every_stage():
    # blocks of 16: the first all ideal valves (the sample's terms from its actuator state),
    # the second mixed, the third all lagged (the last step's end terms kept)
    lagged = np.arange(N) >= 21
    fields = dict(critical_flow_number=1e6,
                  time_constant=np.where(lagged, np.linspace(0.002, 0.01, N), 0.0))
    for summary in (None, ["body_acceleration_rms"]):
        kept = _plan(sa.dampers.Hydraulic(**fields), sa.control.SignSwitching(), SHARED_ROAD,
                     summary)
        every_stage = _plan(_SeriesWithoutTerms(**fields), sa.control.SignSwitching(),
                            SHARED_ROAD, summary)
        assert kept.damper_forms == (sa.dampers.NearLaminarHydraulic,)
        lanes = fast.prepare(kept, 16)[1][-2]
        assert [int(np.sum(lagged[lanes[b:b + 16]])) for b in (0, 16, 32)] == [0, 11, 16]
        assert every_stage.damper_forms == (_SeriesWithoutTerms,)
        for a, b in zip(fast.run(kept), fast.run(every_stage)):
            np.testing.assert_array_equal(a, b)


def test_the_workspace_rows_are_an_odd_count_of_whole_cache_lines():
    """Each workspace row holds the block's lanes in the fewest whole cache lines of an odd
    count (rows come back to one place in 4096 bytes every 64 rows), and a block's kernel
    is generated with that row length."""
    for block in range(1, 130):
        lanes = build.workspace_lanes(block)
        lines = lanes // build.CACHE_LINE
        assert lanes % build.CACHE_LINE == 0 and lines % 2 == 1 and lanes >= block
        assert lanes - 2 * build.CACHE_LINE < block  # no odd count of lines fewer holds it
    assert [build.workspace_lanes(block) for block in (6, 8, 16, 32, 64)] == [8, 8, 24, 40, 72]
    source = build.source(build.law_family(sa.control.SignSwitching, True), True,
                          sa.dampers.TwoState, 0, ("body_acceleration_rms",), 3, 2, block=32)
    assert "WS_LANES = 40" in source.splitlines()


def test_the_exact_maps_shared_among_threads_are_those_of_one_case_at_a_time():
    """The exact maps of many cases, computed in parts on two threads, are the bits of each
    case's maps alone, across the parts' edges."""
    from semiactive.engine.linear import exact_step_matrices
    n = 2500  # three parts of 1024 cases
    masses, damping = np.linspace(300.0, 400.0, n), np.linspace(22.0, 3000.0, n)
    threads = numba.get_num_threads()
    numba.set_num_threads(2)
    try:
        phi, gain = exact_step_matrices(masses, 30.0, 35373.0, 250000.0, 50.0, damping, 1e-3)
    finally:
        numba.set_num_threads(threads)
    for i in (0, 1023, 1024, 2047, 2048, n - 1):
        alone = exact_step_matrices(masses[i], 30.0, 35373.0, 250000.0, 50.0, damping[i], 1e-3)
        np.testing.assert_array_equal(phi[i], alone[0])
        np.testing.assert_array_equal(gain[i], alone[1])


@pytest.mark.parametrize("lanes", [16, 6, 3])
def test_copy_across_moves_four_samples_of_each_lanes_own_row(lanes):
    """The per-case roads' buffer fill: four samples of each lane's row of the roads into
    four buffer rows, in groups of four lanes and one by one past them; nothing else moved."""
    from semiactive.engine.kernel import copy_across

    @numba.njit
    def copy(destination, source, rows, column):
        copy_across(destination, 2, source, rows, column, lanes)

    source = np.random.default_rng(3).normal(size=(9, 40))
    rows = np.array([8, 0, 3, 3, 5, 1, 7, 2, 6, 4, 0, 8, 2, 5, 1, 7])[:lanes]
    destination = np.full((8, 16), np.nan)
    copy(destination, source, rows, 33)
    expected = np.full((8, 16), np.nan)
    expected[2:6, :lanes] = source[rows][:, 33:37].T
    np.testing.assert_array_equal(destination, expected)


def test_dampers_whose_laws_read_no_table_fill_their_blocks():
    """Near-laminar dampers that differ (a table each, which their laws do not read) run in
    full blocks, not a case per block, and each case gets what it gets alone."""
    lags = np.linspace(0.002, 0.01, N)
    plan = _plan(sa.dampers.Hydraulic(critical_flow_number=1e6, time_constant=lags),
                 sa.control.SignSwitching(), SHARED_ROAD)
    assert plan.damper_forms == (sa.dampers.NearLaminarHydraulic,)
    assert np.unique(plan.table_of_case).size == N
    lanes, writes = fast.prepare(plan)[1][-2:]
    assert lanes.size == 48 and np.array_equal(np.sort(lanes[writes]), np.arange(N))
    summary = fast.run(plan)[1]
    for i in (0, 17, N - 1):
        alone = _plan(sa.dampers.Hydraulic(critical_flow_number=1e6, time_constant=lags[i]),
                      sa.control.SignSwitching(), SHARED_ROAD)
        np.testing.assert_array_equal(fast.run(alone)[1][0], summary[i])


def test_per_case_roads_equal_the_same_roads_run_one_by_one():
    amplitudes = np.linspace(0.01, 0.05, 5)
    damper = sa.dampers.TwoState(c_min=22.0, c_max=2200.0)
    law = sa.control.SignSwitching()
    together = fast.run(_plan(damper, law, sa.roads.Chirp(amplitude=amplitudes)))
    for i, amplitude in enumerate(amplitudes):
        alone = fast.run(_plan(damper, law, sa.roads.Chirp(amplitude=amplitude)))
        np.testing.assert_array_equal(together[0][:, i], alone[0][:, 0])
        np.testing.assert_array_equal(together[1][i], alone[1][0])


def test_a_chosen_summary_equals_the_default_summary_and_the_histories():
    damper = sa.dampers.TwoState(c_min=22.0, c_max=np.linspace(1500, 3000, 5))
    law = sa.control.SignSwitching()
    road = sa.roads.Chirp(end_frequency=8.0, sweep_rate=5.0)
    default = sa.simulate(CAR, damper, law, road, duration=1.5, dt=1e-3)
    chosen = ["weighted_body_acceleration_vdv", "body_jerk_rms", "wheel_acceleration_rms",
              "damping_demand_mean"]
    picked = sa.simulate(CAR, damper, law, road, duration=1.5, dt=1e-3, summary=chosen)
    assert list(picked.summary) == chosen
    for key in ("weighted_body_acceleration_vdv", "body_jerk_rms"):
        # another metric set is another compiled kernel: the same arithmetic, though the
        # compiler may fuse a multiply-add differently (one rounding, ~1e-16)
        np.testing.assert_allclose(picked.summary[key], default.summary[key], rtol=1e-14)
    wheel = default["wheel_acceleration"]
    np.testing.assert_allclose(picked.summary["wheel_acceleration_rms"],
                               np.sqrt(np.mean(wheel**2, axis=1)), rtol=1e-12)
    np.testing.assert_allclose(picked.summary["damping_demand_mean"],
                               np.mean(default["damping_demand"], axis=1), rtol=1e-12)
    assert picked.summary.units["wheel_acceleration_rms"] == "m/s^2"


def test_the_reference_solver_streams_the_same_chosen_summary():
    damper = sa.dampers.TwoState(c_min=22.0, c_max=2200.0)
    law = sa.control.SignSwitching()
    road = sa.roads.Chirp(end_frequency=6.0, sweep_rate=4.0)
    chosen = ["body_acceleration_rms", "tyre_lift_off_share", "dynamic_tyre_load_ratio"]
    fast_run = sa.simulate(CAR, damper, law, road, duration=1.5, dt=1e-3, summary=chosen)
    reference = sa.simulate(CAR, damper, law, road, duration=1.5, dt=1e-3, summary=chosen,
                            method="reference")
    assert list(reference.summary) == chosen
    assert reference.summary["body_acceleration_rms"][0] == pytest.approx(
        fast_run.summary["body_acceleration_rms"][0], rel=5e-3)


def test_an_unknown_or_impossible_metric_is_refused_with_the_fix():
    damper = sa.dampers.Linear(2200.0)
    law = sa.control.Passive()
    road = sa.roads.Chirp()
    with pytest.raises(sa.ParameterError, match=r"`summary`.*did you mean 'body_acceleration_rms'"):
        sa.simulate(CAR, damper, law, road, duration=1.0, summary=["body_aceleration_rms"])
    with pytest.raises(sa.ParameterError, match="comfort_weighting"):
        sa.simulate(CAR, damper, law, road, duration=1.0, comfort_weighting=None,
                    summary=["weighted_body_acceleration_rms"])
    with pytest.raises(sa.ParameterError, match="list of metric names"):
        sa.simulate(CAR, damper, law, road, duration=1.0, summary="body_acceleration_rms")


def test_a_run_without_comfort_weighting_reuses_the_default_kernel_and_its_values():
    damper = sa.dampers.TwoState(c_min=22.0, c_max=np.linspace(1500, 3000, N))
    law = sa.control.SignSwitching()
    weighted = sa.simulate(CAR, damper, law, SHARED_ROAD, duration=1.5, dt=1e-3, signals=[])
    compiled = build.kernel.cache_info().currsize
    plain = sa.simulate(CAR, damper, law, SHARED_ROAD, duration=1.5, dt=1e-3, signals=[],
                        comfort_weighting=None)
    assert build.kernel.cache_info().currsize == compiled  # no kernel of its own
    assert "weighted_body_acceleration_rms" in weighted.summary
    assert list(plain.summary) == list(signals.summary_keys(False))
    for key in plain.summary:
        np.testing.assert_array_equal(plain.summary[key], weighted.summary[key])


def test_a_road_sampling_is_kept_read_only_and_shared_by_equal_roads():
    fast._KEPT_SAMPLINGS.clear()
    runs = [sa.simulate(CAR, sa.dampers.Linear(1500.0), sa.control.Passive(),
                        sa.roads.Sine(0.01, 2.0), duration=1.0, dt=1e-3,
                        signals=["body_acceleration"]) for _ in range(2)]
    assert len(fast._KEPT_SAMPLINGS) == 1  # two equal roads (not the same object): one kept
    np.testing.assert_array_equal(runs[0]["body_acceleration"], runs[1]["body_acceleration"])
    time = runs[0].time
    z, v = fast.road_samples(sa.roads.Sine(0.01, 2.0), time)
    assert not z.flags.writeable and not v.flags.writeable
    np.testing.assert_array_equal(z, sa.roads.Sine(0.01, 2.0).displacement(time))
    np.testing.assert_array_equal(v, sa.roads.Sine(0.01, 2.0).velocity(time))

    iso = [sa.roads.ISO8608("B", speed=20.0, seed=3) for _ in range(2)]  # None, tuple fields
    assert fast.road_samples(iso[0], time)[0] is fast.road_samples(iso[1], time)[0]
    assert len(fast._KEPT_SAMPLINGS) == 2

    def measured(height):  # compared by its arrays' values (its class compares by identity)
        return sa.roads.Measured(np.linspace(0.0, 20.0, 41), height, 10.0)

    profile = 0.01 * np.sin(np.arange(41.0))
    kept = fast.road_samples(measured(profile), time)[0]
    assert fast.road_samples(measured(profile.copy()), time)[0] is kept
    other = fast.road_samples(measured(profile + 1e-6), time)[0]
    assert len(fast._KEPT_SAMPLINGS) == 4
    np.testing.assert_allclose(other - kept, 1e-6, rtol=1e-9)


def test_road_samplings_are_dropped_oldest_first_beyond_their_memory(monkeypatch):
    fast._KEPT_SAMPLINGS.clear()
    time = np.arange(1001) * 1e-3
    monkeypatch.setattr(fast, "KEPT_SAMPLING_BYTES", 3 * 2 * time.nbytes)  # three samplings
    roads = [sa.roads.Sine(0.01, f) for f in (1.0, 2.0, 3.0, 4.0)]
    first = fast.road_samples(roads[0], time)[0]
    for road in roads[1:3]:
        fast.road_samples(road, time)
    assert fast.road_samples(roads[0], time)[0] is first  # used again: now the newest
    fast.road_samples(roads[3], time)  # drops the oldest, 2 Hz
    assert [key[1][1] for key in fast._KEPT_SAMPLINGS] == [3.0, 1.0, 4.0]
    fast._KEPT_SAMPLINGS.clear()


def test_a_road_class_that_is_not_a_dataclass_of_its_own_is_not_kept():
    class Scaled(sa.roads.Sine):  # holds a value that is not a field: never shared
        def __init__(self, scale):
            super().__init__(0.01, 2.0)
            object.__setattr__(self, "scale", scale)

        def displacement(self, time):
            return self.scale * super().displacement(time)

    time = np.arange(101) * 1e-3
    small, large = (fast.road_samples(Scaled(s), time)[0] for s in (1.0, 2.0))
    np.testing.assert_allclose(large, 2.0 * small, rtol=1e-15)


FORKED = """
import multiprocessing
import numpy as np
import semiactive as sa

def run():
    damper = sa.dampers.TwoState(c_min=22.0, c_max=np.linspace(1500.0, 3000.0, 64))
    result = sa.simulate(sa.parameter_set("goszczak2020"), damper, sa.control.SignSwitching(),
                         sa.roads.Chirp(), duration=1.0, dt=1e-3, signals=[])
    return result.summary["body_acceleration_rms"].tolist()

parent = run()  # 4 blocks: the thread pool has started
with multiprocessing.get_context("fork").Pool(1) as pool:
    child = pool.apply_async(run).get(timeout=120)
print(child == parent)
"""


def test_a_forked_process_runs_its_blocks_on_threads_of_its_own():
    """A fork copies the block threads' pool but not its threads: the child must start its
    own, not wait for ever on the copy's (it did, before ``build._thread_pool`` was cleared
    after a fork). The child's results are the parent's, bit for bit."""
    import subprocess
    import sys

    if numba.get_num_threads() < 2:
        pytest.skip("one thread: no pool is used")
    completed = subprocess.run([sys.executable, "-c", FORKED], capture_output=True, text=True,
                               timeout=600)
    assert completed.returncode == 0, completed.stderr[-2000:]
    assert completed.stdout.strip().splitlines()[-1] == "True"


def test_running_max_keeps_the_value_np_fmax_gives():
    from semiactive.engine.kernel import running_max

    @numba.njit
    def peaks(values, terms):
        out = np.empty(values.size)
        for i in range(values.size):
            out[i] = running_max(values[i], terms[i])
        return out

    nan = np.nan
    values = np.array([0.0, 2.0, 1.0, nan, 3.0, nan, -0.0, 5e-324, np.inf])
    terms = np.array([1.0, 1.0, 2.0, 4.0, nan, nan, 0.0, 0.0, 1.0])
    kept = peaks(values, terms)
    np.testing.assert_array_equal(kept, np.fmax(values, terms))  # a NaN ignored, as fmax
    assert not np.isnan(kept[3]) and not np.isnan(kept[4]) and np.isnan(kept[5])


def test_the_weighted_terms_are_summed_in_the_weighting_loop_and_may_read_nothing_else(
        monkeypatch):
    """The quarter car's kernel sums the terms that read ``weighted`` in the weighting filter's
    own lane loop (``_weigh``), the others in the step's: every term lands in one of the two,
    and a term that mixes the weighted acceleration with another signal is refused."""
    keys = signals.summary_keys()
    _, step, weighted, _ = build._metric_lines(keys)
    assert weighted and all("weighted" in line for line in weighted)
    assert not any("weighted" in line for line in step)
    pairs, _ = build.accumulators(keys)
    assert sum(line.startswith("WS[R_ACC") for line in step + weighted) == len(pairs)
    monkeypatch.setitem(signals.STREAMED, "mixed_term", (
        "-", "a weighted term that also reads the body acceleration",
        "weighted * body_acceleration", "sum", "total / n"))
    with pytest.raises(ValueError, match="reads `weighted` and another signal"):
        build._metric_lines(("mixed_term",))
    monkeypatch.setitem(signals.STREAMED, "mixed_load", (
        "-", "a weighted term that also reads the static load",
        "weighted * static_load", "sum", "total / n"))
    with pytest.raises(ValueError, match="reads `weighted` and another signal"):
        build._metric_lines(("mixed_load",))


def test_zeros_on_lines_start_on_a_cache_line_whatever_the_allocator_gives():
    from semiactive.engine.kernel import CACHE_LINE, zeros_on_lines

    @numba.njit
    def made(count, rows, columns):
        offsets = np.empty(count, np.int64)
        keep = []  # every array alive, so that each comes from a new place
        for j in range(count):
            array = zeros_on_lines((rows + j, columns))
            offsets[j] = array.ctypes.data % (8 * CACHE_LINE)
            keep.append(array)
        return offsets, keep[-1], zeros_on_lines((2, 3, columns))

    offsets, last, three = made(64, 5, 24)
    assert not offsets.any()
    assert last.shape == (68, 24) and last.strides == (192, 8) and not last.any()
    assert three.shape == (2, 3, 24) and three.flags.c_contiguous and not three.any()

    @numba.njit
    def negative(rows):
        return zeros_on_lines((rows, 8))

    with pytest.raises(ValueError, match="negative dimensions"):
        negative(-1)  # as np.zeros, not a write past the allocation
