"""The seed's law near its 7.45-7.5 Hz jump: one periodic solution or two?

The seed's frequency response from rest jumps between neighbouring frequencies near 7.45-7.5 Hz
(Table 1 car, the seed's TwoState damper, 10 mm sine). A jump of a nonlinear response may be the
start from rest crossing from the basin of one periodic solution into that of another while
both exist. This module settles it:

- ``continue_sweep``: sweep the frequency up, then down, each run starting from the end state
  [x, vx, y, vy] of the previous one over whole road periods (``periodic_run``: an even whole
  number of steps per period, so every run ends at road phase 0, where the next one starts, and
  the half-period shift that maps the odd-symmetric car and road onto themselves is on the
  grid); ``hysteresis_loops``: where the two sweeps end on different solutions;
- ``probe_starts``: at a few frequencies, starts from rest, from both sweep solutions, their
  mirror images (-x(t + T/2) is a solution too), scaled copies and random states;
- ``reference_branch_end``: the sampled (fixed-step) switching can stabilise or create
  solutions near a bifurcation, so where each solution stops existing is decided with the
  event-located reference solver (continuous-time switching): the symmetric solution by
  whether a small offset grows or dies over ``reference_periods``, the offset one by whether
  it persists; searched on the sweep grid from where the compiled engine lost the solution.

The reference runs (closed-form segments, ``engine.piecewise``: about 0.3-0.5 s each) are
independent of each other but for the steps of one search, so they run in ``workers``
processes: each probe's continuation is one job and each search another; every run gives the
same result in any process.

A solution is "symmetric" when its mean suspension deflection is ~0, "offset" when the
suspension settles compressed (or, its mirror, extended) on average: the law then switches
firm mostly in one direction of travel and its mean force holds the offset against the spring.

Compute only; figures and HTML are in ``report.compare_figures`` and
``report.compare_section``.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, replace

import numpy as np

from .. import _workers, control, dampers, roads
from .._validation import check_choice, check_number
from ..exceptions import ParameterError
from ..parameter_sets import load, parameter_sets
from ..simulate import simulate
from ..vehicle import QuarterCar
from . import frequency as freq
from .goszczak2020 import SEED

STATE_SIGNALS = ("body_displacement", "body_velocity", "wheel_displacement", "wheel_velocity")
"""The state [x, vx, y, vy] a run continues from [m, m/s, m, m/s]."""
BRANCHES = ("symmetric", "offset down", "offset up")
"""Classes of a periodic solution by its mean suspension deflection."""


def check_numbers(owner, instance, rules):
    """Validate scalar fields of a frozen settings ``instance`` (name -> (rule, unit))."""
    for name, (rule, unit) in rules.items():
        value = check_number(owner, name, getattr(instance, name), rule, unit)
        if np.ndim(value):
            raise ParameterError(f"{owner}: `{name}` must be one number [{unit}]")
        object.__setattr__(instance, name, value)


def check_integers(owner, instance, lowest):
    """Validate integer fields of ``instance`` (name -> smallest allowed value)."""
    for name, low in lowest.items():
        value = getattr(instance, name)
        if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < low:
            raise ParameterError(f"{owner}: `{name}`={value!r} must be an integer >= {low}")


@dataclass(frozen=True)
class HysteresisSettings:
    """The seed's law around its 7.45-7.5 Hz jump (SI units).

    car : str - parameter set [-]
    c_min, c_max : float - the seed's TwoState levels; c_max is also the passive damper [N s/m]
    amplitude : float - road sine amplitude, as in ``studies.frequency`` (the law is
        homogeneous: the solutions scale with it) [m]
    frequency_low, frequency_high : float - ends of the sweeps [Hz]
    frequency_step : float - step of the sweeps [Hz]
    dt : float - target step; each frequency uses an even whole number of steps per period [s]
    first_periods : int - road periods of the first run from rest [-]
    settle_periods : int - periods of each continuation run [-]
    measure_periods : int - last periods over which the gains are taken [-]
    probe_frequencies : tuple of float - frequencies of the perturbed starts [Hz]
    random_starts : int - random starts per probe frequency [-]
    probe_periods : int - periods of each perturbed start [-]
    seed : int - seed of the random starts [-]
    reference : bool - run the reference-solver checks (about 0.3-0.5 s per run) [-]
    reference_periods : int - periods of each reference run [-]
    perturbation : float - offset of the body displacement, as a share of the amplitude, added
        to a symmetric solution before its reference stability test [-]
    jump_tolerance : float - relative change between neighbouring frequencies that counts as
        a jump [-]
    loop_tolerance : float - relative difference between the up and down sweeps that counts
        as two solutions [-]
    offset_tolerance : float - |mean suspension deflection| / amplitude above which a solution
        is offset from the neutral position [-]
    workers : int or None - processes running the reference runs; None: one per core the
        process may use (no result depends on it; in a worker process of the package's pool,
        where ``compare.run_study`` hands the study, they run in that process) [-]
    """

    car: str = "goszczak2020"
    c_min: float = SEED.soft_damping
    c_max: float = SEED.damping
    amplitude: float = 0.01
    frequency_low: float = 7.0
    frequency_high: float = 8.2
    frequency_step: float = 0.02
    dt: float = 2.5e-4
    first_periods: int = 400
    settle_periods: int = 150
    measure_periods: int = 20
    probe_frequencies: tuple = (7.45, 7.5, 7.55)
    random_starts: int = 4
    probe_periods: int = 300
    seed: int = 1
    reference: bool = True
    reference_periods: int = 120
    perturbation: float = 0.02
    jump_tolerance: float = 0.05
    loop_tolerance: float = 0.02
    offset_tolerance: float = 0.2
    workers: int | None = None

    def __post_init__(self):
        owner = "HysteresisSettings"
        check_choice(owner, "car", self.car, list(parameter_sets()))
        check_numbers(owner, self, {
            "c_min": ("non_negative", "N s/m"), "c_max": ("positive", "N s/m"),
            "amplitude": ("positive", "m"), "frequency_low": ("positive", "Hz"),
            "frequency_high": ("positive", "Hz"), "frequency_step": ("positive", "Hz"),
            "dt": ("positive", "s"), "perturbation": ("positive", "-"),
            "jump_tolerance": ("positive", "-"), "loop_tolerance": ("positive", "-"),
            "offset_tolerance": ("positive", "-")})
        check_integers(owner, self, {"first_periods": 2, "settle_periods": 2,
                                     "measure_periods": 1, "random_starts": 0,
                                     "probe_periods": 2, "seed": 0, "reference_periods": 10})
        if self.workers is not None:
            check_integers(owner, self, {"workers": 1})
        if not isinstance(self.reference, bool):
            raise ParameterError(f"{owner}: `reference`={self.reference!r} must be True or "
                                 "False")
        if self.c_min >= self.c_max:
            raise ParameterError(f"{owner}: `c_min`={self.c_min} N s/m must be below "
                                 f"`c_max`={self.c_max} N s/m")
        if self.frequency_high <= self.frequency_low:
            raise ParameterError(f"{owner}: `frequency_high`={self.frequency_high} Hz must "
                                 f"exceed `frequency_low`={self.frequency_low} Hz")
        if self.measure_periods >= min(self.settle_periods, self.probe_periods,
                                       self.reference_periods):
            raise ParameterError(f"{owner}: `measure_periods`={self.measure_periods} must be "
                                 "fewer than `settle_periods`, `probe_periods` and "
                                 "`reference_periods`")
        probes = np.atleast_1d(check_number(owner, "probe_frequencies", self.probe_frequencies,
                                            "positive", "Hz"))
        object.__setattr__(self, "probe_frequencies", tuple(float(f) for f in probes))

    @property
    def processes(self) -> int:
        """The reference runs' processes: ``workers``, or the cores this process may use [-]."""
        return self.workers or _workers.cores()

    @property
    def frequencies(self) -> np.ndarray:
        """The sweep grid, frequency_low to frequency_high [Hz]."""
        count = round((self.frequency_high - self.frequency_low) / self.frequency_step) + 1
        return np.round(np.linspace(self.frequency_low, self.frequency_high, max(count, 2)), 6)


def steps_per_period(frequency: float, dt: float) -> int:
    """An even whole number of steps per road period close to 1 / (frequency dt) [-]."""
    return max(2, 2 * round(0.5 / (frequency * dt)))


def branch_of(mean_deflection: float, amplitude: float, tolerance: float) -> str:
    """"symmetric" when |mean deflection| <= tolerance x amplitude, else "offset down" (mean
    < 0, the suspension sits compressed) or "offset up" [-]; mean, amplitude [m]."""
    if abs(mean_deflection) <= tolerance * amplitude:
        return "symmetric"
    return "offset down" if mean_deflection < 0 else "offset up"


@dataclass(frozen=True)
class PeriodicSolution:
    """The steady state of one run over whole road periods.

    frequency : float - road frequency [Hz]
    gains : dict - output -> RMS output / RMS road over the last measured periods
        [see frequency.GAIN_UNITS]
    mean_deflection : float - mean suspension deflection over those periods [m]
    periodicity : float - max |deflection(t) - deflection(t - T)| over the last period divided
        by its peak-to-peak value; 0 for an exactly periodic response [-]
    branch : str - one of BRANCHES [-]
    end_state : ndarray (4,) - [x, vx, y, vy] at the end, road phase 0 [m, m/s, m, m/s]
    half_period_state : ndarray (4,) - the state half a period before the end [m, m/s, m, m/s]
    deflection : ndarray (M,) - suspension deflection over the last period [m]
    period_means : ndarray (P,) - mean suspension deflection of every period of the run [m]
    method : str - "fast" (compiled engine) or "reference" (event-located reference solver) [-]
    """

    frequency: float
    gains: dict
    mean_deflection: float
    periodicity: float
    branch: str
    end_state: np.ndarray
    half_period_state: np.ndarray
    deflection: np.ndarray
    period_means: np.ndarray
    method: str = "fast"

    def mirror_state(self) -> np.ndarray:
        """Start of the mirror solution: the car and road are odd-symmetric, so -x(t + T/2)
        is a solution too; at road phase 0 it starts from -(the half-period state)."""
        return -self.half_period_state

    def offset_growth(self) -> float:
        """|mean deflection| over the last tenth of the periods / over the first tenth: > 1
        when an offset grows (the symmetric solution is unstable), < 1 when it dies [-]."""
        tenth = max(1, self.period_means.size // 10)
        first = np.mean(np.abs(self.period_means[:tenth]))
        return float(np.mean(np.abs(self.period_means[-tenth:])) / max(first, 1e-300))


def periodic_run(car: QuarterCar, damper, law, frequency: float, amplitude: float,
                 initial_state, periods: int, measure_periods: int, dt: float,
                 offset_tolerance: float = 0.2, method: str = "fast") -> PeriodicSolution:
    """Run a road sine for whole periods from ``initial_state`` and take its steady state.

    The step is 1 / (frequency M), M = ``steps_per_period``, so every period has the same
    samples and the run ends at road phase 0, where the next frequency of a sweep starts.

    car, damper, law : the components; frequency [Hz]; amplitude [m]; initial_state : (4,) or
    None (rest) [m, m/s, m, m/s]; periods, measure_periods : int [-]; dt : target step [s];
    offset_tolerance : see ``branch_of`` [-]; method : "fast" or "reference" (event location)
    """
    return periodic_runs(car, damper, law, frequency, amplitude,
                         np.zeros((1, 4)) if initial_state is None
                         else np.reshape(initial_state, (1, 4)),
                         periods, measure_periods, dt, offset_tolerance, method)[0]


def periodic_runs(car: QuarterCar, damper, law, frequency: float, amplitude: float,
                  initial_states, periods: int, measure_periods: int, dt: float,
                  offset_tolerance: float = 0.2, method: str = "fast") -> list:
    """``periodic_run`` from each of the ``initial_states`` (k, 4) [m, m/s, m, m/s], as one
    batch of k cases (each case the bits of its own run): k PeriodicSolution."""
    steps = steps_per_period(frequency, dt)
    step = 1.0 / (frequency * steps)
    result = simulate(car, damper, law, roads.Sine(amplitude, frequency),
                      duration=periods * steps * step, dt=step, initial_state=initial_states,
                      signals=["road_displacement", *freq.OUTPUTS, *STATE_SIGNALS],
                      comfort_weighting=None, method=method)
    n = result.n_cases
    settle = (periods - measure_periods) / frequency - 0.5 * step
    gains, _ = freq.steady_state_gains(result.time, result["road_displacement"],
                                       {name: result[name] for name in freq.OUTPUTS},
                                       [frequency] * n, settle)
    means = freq.steady_state_mean(result.time, result["suspension_deflection"],
                                   [frequency] * n, settle)
    solutions = []
    for i in range(n):
        deflection = result["suspension_deflection"][i]
        last, previous = deflection[-steps:], deflection[-2 * steps:-steps]
        state = np.array([result[name][i] for name in STATE_SIGNALS])
        mean = float(means[i])
        solutions.append(PeriodicSolution(
            float(frequency), {k: float(v[i]) for k, v in gains.items()}, mean,
            float(np.max(np.abs(last - previous)) / max(np.ptp(last), 1e-300)),
            branch_of(mean, amplitude, offset_tolerance), state[:, -1].copy(),
            state[:, -1 - steps // 2].copy(), last.copy(),
            deflection[1:].reshape(periods, steps).mean(axis=1), method))
    return solutions


@dataclass(frozen=True)
class Sweep:
    """A continuation sweep: each frequency starts from the end state of the previous one.

    direction : str - "up" or "down" [-]
    solutions : tuple of PeriodicSolution - in increasing frequency order
    """

    direction: str
    solutions: tuple

    @property
    def frequency(self) -> np.ndarray:
        """Frequencies [Hz], increasing."""
        return np.array([s.frequency for s in self.solutions])

    def gains(self, output: str) -> np.ndarray:
        """Gain of ``output`` per frequency [see frequency.GAIN_UNITS]."""
        return np.array([s.gains[output] for s in self.solutions])

    def all_gains(self) -> dict:
        """output -> gains per frequency, every output of ``frequency.OUTPUTS``."""
        return {name: self.gains(name) for name in freq.OUTPUTS}

    @property
    def mean_deflection(self) -> np.ndarray:
        """Mean suspension deflection per frequency [m]."""
        return np.array([s.mean_deflection for s in self.solutions])

    @property
    def branches(self) -> list[str]:
        """Branch per frequency [-]."""
        return [s.branch for s in self.solutions]

    def at(self, frequency: float) -> PeriodicSolution:
        """The solution at the grid frequency nearest ``frequency`` [Hz]."""
        return self.solutions[int(np.argmin(np.abs(self.frequency - frequency)))]


def continue_sweep(car, damper, law, frequencies, amplitude, initial_state, *, first_periods,
                   periods, measure_periods, dt, offset_tolerance=0.2, direction="up") -> Sweep:
    """Sweep the road frequency in the given order, each run starting from the end state of
    the previous one (whole periods, road phase 0 at every start); the first run from
    ``initial_state`` lasts ``first_periods``. Arguments as in ``periodic_run``; frequencies
    [Hz], in the order swept."""
    state, solutions = initial_state, []
    for i, f in enumerate(frequencies):
        solution = periodic_run(car, damper, law, float(f), amplitude, state,
                                first_periods if i == 0 else periods, measure_periods, dt,
                                offset_tolerance)
        solutions.append(solution)
        state = solution.end_state
    return Sweep(direction, tuple(sorted(solutions, key=lambda s: s.frequency)))


def jumps(frequency, values, tolerance: float) -> list[tuple[float, float, float]]:
    """Neighbouring grid frequencies between which ``values`` changes by more than
    ``tolerance`` (relative to the smaller magnitude): (f_left, f_right, relative change).

    frequency : array_like (F,) - increasing [Hz]; values : array_like (F,) [any unit];
    tolerance : float [-]
    """
    f, v = np.asarray(frequency, float), np.asarray(values, float)
    scale = np.minimum(np.abs(v[:-1]), np.abs(v[1:]))
    with np.errstate(divide="ignore", invalid="ignore"):
        change = np.abs(np.diff(v)) / scale
    return [(float(f[i]), float(f[i + 1]), float(change[i]))
            for i in np.flatnonzero(change > tolerance)]


def curve_jumps(frequency, gains: dict, tolerance: float) -> list[tuple[float, float, float]]:
    """Jumps of any output of ``gains`` (output -> (F,)), each with the largest relative change
    of any output there (see ``jumps``)."""
    largest = {}
    for values in gains.values():
        for a, b, change in jumps(frequency, values, tolerance):
            largest[(a, b)] = max(largest.get((a, b), 0.0), change)
    return [(a, b, largest[(a, b)]) for a, b in sorted(largest)]


def hysteresis_loops(frequency, up: dict, down: dict, tolerance: float) -> list[tuple]:
    """Frequency ranges where the up and down sweeps end on different solutions: some output
    differs by more than ``tolerance`` relative to the mean of the two [Hz].

    frequency : array_like (F,) - increasing [Hz]; up, down : dict output -> (F,) values of
    each sweep [any unit]; tolerance : float [-]
    """
    differs = np.zeros(len(frequency), dtype=bool)
    for name, a in up.items():
        a, b = np.asarray(a, float), np.asarray(down[name], float)
        differs |= np.abs(a - b) > tolerance * 0.5 * (np.abs(a) + np.abs(b))
    return freq.intervals(frequency, differs)


@dataclass(frozen=True)
class ProbeStart:
    """One start at a probe frequency and where it ends.

    label : str - how the start was made [-]
    initial_state : ndarray (4,) - [x, vx, y, vy] [m, m/s, m, m/s]
    solution : PeriodicSolution - the steady state reached (compiled engine)
    """

    label: str
    initial_state: np.ndarray
    solution: PeriodicSolution


@dataclass(frozen=True)
class Probe:
    """Perturbed starts at one frequency, and each branch reached continued by the reference.

    frequency : float [Hz]
    starts : tuple of ProbeStart
    reference : dict - branch reached -> PeriodicSolution of the reference solver continuing
        the first start that reached it (empty without reference checks)
    """

    frequency: float
    starts: tuple
    reference: dict

    def branch_counts(self) -> dict[str, int]:
        """How many starts end on each branch [-]."""
        return {b: sum(s.solution.branch == b for s in self.starts) for b in BRANCHES}

    def confirmed(self) -> list[str]:
        """Branches reached whose reference continuation stays on the branch (all reached
        branches when there are no reference checks) [-]."""
        reached = [b for b, n in self.branch_counts().items() if n]
        if not self.reference:
            return reached
        return [b for b in reached if self.reference[b].branch == b]

    def gains_by_branch(self, output: str) -> dict[str, float]:
        """Gain of ``output`` per confirmed branch, from the reference continuation where there
        is one, else the mean over the starts [see frequency.GAIN_UNITS]."""
        out = {}
        for branch in self.confirmed():
            if branch in self.reference:
                out[branch] = self.reference[branch].gains[output]
            else:
                out[branch] = float(np.mean([s.solution.gains[output] for s in self.starts
                                             if s.solution.branch == branch]))
        return out


def probe_starts(car, damper, law, frequency, up: PeriodicSolution, down: PeriodicSolution,
                 settings: HysteresisSettings) -> Probe:
    """Start at ``frequency`` from rest, from the up- and down-sweep solutions there, their
    mirror images, scaled copies and ``settings.random_starts`` random states (uniform within
    twice the largest |state| of the two solutions, seeded), with the compiled engine; the
    probe's ``reference`` is empty (``probe_continuations`` gives its runs)."""
    s = settings
    rng = np.random.default_rng([s.seed, round(frequency * 1e6)])
    scale = 2.0 * np.max(np.abs([up.end_state, down.end_state, up.half_period_state,
                                 down.half_period_state]), axis=0)
    states = [("rest", np.zeros(4)),
              (f"up-sweep solution ({up.branch})", up.end_state),
              (f"down-sweep solution ({down.branch})", down.end_state),
              ("mirror of the up-sweep solution", up.mirror_state()),
              ("mirror of the down-sweep solution", down.mirror_state()),
              ("up-sweep solution x 2", 2.0 * up.end_state),
              ("down-sweep solution x 0.5", 0.5 * down.end_state)]
    states += [(f"random {i + 1}", rng.uniform(-scale, scale)) for i in range(s.random_starts)]
    initial = np.array([state for _, state in states], dtype=float)
    solutions = periodic_runs(car, damper, law, frequency, s.amplitude, initial,
                              s.probe_periods, s.measure_periods, s.dt, s.offset_tolerance)
    starts = tuple(ProbeStart(label, state, solution)
                   for (label, _), state, solution in zip(states, initial, solutions))
    return Probe(float(frequency), starts, {})


def probe_continuations(probe: Probe) -> dict[str, np.ndarray]:
    """branch -> the end state of the probe's first start that reached it: where the
    reference solver continues each branch reached [m, m/s, m, m/s]."""
    out = {}
    for start in probe.starts:
        out.setdefault(start.solution.branch, start.solution.end_state)
    return out


@dataclass(frozen=True)
class BranchEnd:
    """Where one solution stops existing, decided with the reference solver on the sweep grid.

    branch : str - "symmetric" (its upper end) or "offset" (its lower end) [-]
    tested : tuple of (frequency [Hz], holds [bool], measure [-]) - the reference runs:
        for "symmetric" the offset growth (``PeriodicSolution.offset_growth``, holds when < 1),
        for "offset" the final |mean deflection| / the starting one (holds when >= 0.5)
    bracket : (holding, failing) or None - neighbouring grid frequencies where the solution
        holds and where it no longer does; None when it holds (or fails) at every candidate
        [Hz]
    """

    branch: str
    tested: tuple
    bracket: tuple | None


def bracket_from_end(count: int, holds):
    """Index bracket (last holding, first failing) of candidates 0 .. count - 1 that hold, then
    fail, searched from the last one (the compiled engine's end of the solution, near which the
    reference's end usually lies): steps of 1, 2, 4, ... down until one holds, then bisection;
    ``holds(i)`` is evaluated only where needed; None when the last holds or none does."""
    high, step = count - 1, 1
    if holds(high):
        return None
    while True:
        low = max(high - step, 0)
        if holds(low):
            break
        if low == 0:
            return None
        high, step = low, 2 * step
    while high - low > 1:
        middle = (low + high) // 2
        if holds(middle):
            low = middle
        else:
            high = middle
    return low, high


def branch_candidates(branch: str, up: Sweep, down: Sweep) -> list[PeriodicSolution]:
    """Where the compiled engine has ``branch`` ("symmetric": the up sweep's symmetric
    solutions, increasing frequency; "offset": the down sweep's offset ones, decreasing), so
    that the last candidate is where it lost the solution."""
    if branch == "symmetric":
        return [x for x in up.solutions if x.branch == "symmetric"]
    return [x for x in down.solutions if x.branch != "symmetric"][::-1]


def reference_branch_end(car, damper, law, branch: str, candidates: list,
                         settings: HysteresisSettings) -> BranchEnd:
    """Where ``branch`` ("symmetric": its upper end, from the up sweep's solutions with an
    offset of ``perturbation`` x amplitude added to the body displacement; "offset": its
    lower end, from the down sweep's) stops holding in continuous-time switching, searched
    over ``candidates`` (``branch_candidates``) by ``bracket_from_end``."""
    s = settings
    tested, cache = [], {}

    def holds(i):
        if i not in cache:
            start = candidates[i]
            state = start.end_state.copy()
            if branch == "symmetric":
                state[0] += s.perturbation * s.amplitude
            run = periodic_run(car, damper, law, start.frequency, s.amplitude, state,
                               s.reference_periods, s.measure_periods, s.dt,
                               s.offset_tolerance, method="reference")
            if branch == "symmetric":
                measure = run.offset_growth()
                cache[i] = measure < 1.0
            else:
                measure = abs(run.mean_deflection) / abs(start.mean_deflection)
                cache[i] = measure >= 0.5
            tested.append((start.frequency, bool(cache[i]), float(measure)))
        return cache[i]

    bracket = bracket_from_end(len(candidates), holds) if candidates else None
    return BranchEnd(branch, tuple(sorted(tested)), None if bracket is None else (
        candidates[bracket[0]].frequency, candidates[bracket[1]].frequency))


def run_jobs(jobs: list, processes: int) -> list:
    """The results of ``jobs`` (function, positional arguments), in order: in this process
    when ``processes`` is 1 or there is one job, else in the package's pool of that many
    worker processes and this one (``semiactive._workers.run_all``), the workers taking them
    in the order given (the longest jobs first) and this process from the other end."""
    if processes == 1 or len(jobs) <= 1:
        return [function(*args) for function, args in jobs]
    return _workers.run_all(jobs, processes)


@dataclass(frozen=True)
class HysteresisStudy:
    """The seed's law near its 7.45-7.5 Hz jump.

    settings : HysteresisSettings
    up, down : Sweep - the continuation sweeps (down starts where up ended)
    rest : FrequencyResponse - every grid frequency from rest (``frequency_response``)
    rest_wide : FrequencyResponse - the ride section's 0.5-20 Hz grid from rest
    passive : dict - output -> (F,) analytic gains of the linear car at c_max on the grid
    loops : list of (f_low, f_high) - where the up and down sweeps differ [Hz]
    up_jumps, down_jumps, rest_jumps : list of (f_left, f_right, change) - jumps along each
        curve [Hz, Hz, -]
    probes : tuple of Probe
    symmetric_end, offset_end : BranchEnd or None - reference-solver ends (None without
        reference checks)
    elapsed : float - wall time [s]
    """

    settings: HysteresisSettings
    up: Sweep
    down: Sweep
    rest: freq.FrequencyResponse
    rest_wide: freq.FrequencyResponse
    passive: dict
    loops: list
    up_jumps: list
    down_jumps: list
    rest_jumps: list
    probes: tuple
    symmetric_end: BranchEnd | None
    offset_end: BranchEnd | None
    elapsed: float

    @property
    def coexisting(self) -> bool:
        """True when two different solutions exist at one frequency: a probe with more than
        one confirmed branch, or (without probes) a loop of the sweeps [-]."""
        if self.probes:
            return any(len(p.confirmed()) > 1 for p in self.probes)
        return bool(self.loops)

    def continuous_time_range(self) -> tuple[float, float] | None:
        """Frequencies where both solutions hold in continuous-time switching: from the
        offset solution's lowest holding frequency to the symmetric one's highest; None
        without reference checks or brackets [Hz]."""
        if self.symmetric_end is None or self.offset_end is None:
            return None
        if self.symmetric_end.bracket is None or self.offset_end.bracket is None:
            return None
        low, high = self.offset_end.bracket[0], self.symmetric_end.bracket[0]
        return (low, high) if low <= high else None

    @property
    def mirror_pair_confirmed(self) -> bool:
        """True when some probe confirmed both offset solutions (compressed and extended) [-]."""
        return any({"offset down", "offset up"} <= set(p.confirmed()) for p in self.probes)

    @property
    def sampling_widens_loop(self) -> bool | None:
        """True when the compiled engine's loop reaches above the continuous-time range (the
        sampled switching keeps the symmetric solution beyond its end); None without both [-]."""
        span = self.continuous_time_range()
        if span is None or not self.loops:
            return None
        return max(b for _, b in self.loops) > span[1]

    def offset_effect(self) -> dict[str, str] | None:
        """output -> "lower", "higher" or "mixed": the offset solution's gain against the
        symmetric one's at every probe where both are confirmed; None when no probe has
        both [-]."""
        pairs = [p for p in self.probes if "symmetric" in p.confirmed()
                 and "offset down" in p.confirmed()]
        if not pairs:
            return None
        out = {}
        for o in freq.OUTPUTS:
            lower = [p.gains_by_branch(o)["offset down"] < p.gains_by_branch(o)["symmetric"]
                     for p in pairs]
            out[o] = "lower" if all(lower) else "higher" if not any(lower) else "mixed"
        return out

    @property
    def rest_largest_offset(self) -> float:
        """Largest |mean suspension deflection| / amplitude on the wide from-rest grid [-]."""
        return float(np.max(np.abs(self.rest_wide.mean_deflection[0])))

    def rest_offset_ranges(self) -> list[tuple[float, float]]:
        """Frequency ranges of the wide from-rest grid whose response settles offset [Hz]."""
        mean = np.abs(self.rest_wide.mean_deflection[0])
        return freq.intervals(self.rest_wide.frequency, mean > self.settings.offset_tolerance)

    def rest_branch_changes(self) -> list[tuple[float, float]]:
        """Neighbouring frequencies of the fine from-rest grid where the branch changes [Hz]."""
        s = self.settings
        branches = [branch_of(m * s.amplitude, s.amplitude, s.offset_tolerance)
                    for m in self.rest.mean_deflection[0]]
        f = self.rest.frequency
        return [(float(f[i]), float(f[i + 1])) for i in range(len(f) - 1)
                if branches[i] != branches[i + 1]]

    def passive_at(self, frequency: float, output: str) -> float:
        """Analytic passive gain at the grid frequency nearest ``frequency``."""
        i = int(np.argmin(np.abs(self.up.frequency - frequency)))
        return float(self.passive[output][i])

    def branch_ratios(self, probe: Probe) -> dict:
        """branch -> output -> gain of the confirmed solution / the passive gain at the probe's
        frequency (< 1: better than the passive c_max damper) [-]."""
        out = {}
        for output in freq.OUTPUTS:
            for branch, gain in probe.gains_by_branch(output).items():
                out.setdefault(branch, {})[output] = gain / self.passive_at(probe.frequency,
                                                                            output)
        return out

    def rest_jump_inside(self) -> bool | None:
        """True when every branch change of the fine from-rest grid lies inside the
        continuous-time coexistence range (the start from rest changes basin there, no
        solution appears or vanishes); None without that range [-]."""
        span = self.continuous_time_range()
        changes = self.rest_branch_changes()
        if span is None or not changes:
            return None
        return all(span[0] <= a and b <= span[1] for a, b in changes)


def run_hysteresis(settings: HysteresisSettings | None = None) -> HysteresisStudy:
    """Sweep the seed's law up and down through the jump, probe with perturbed starts and
    decide the ends of both solutions with the reference solver (see ``HysteresisStudy``)."""
    s = settings or HysteresisSettings()
    start = time.perf_counter()
    car = load(s.car).car
    damper, law = dampers.TwoState(s.c_min, s.c_max), control.SignSwitching()
    grid = s.frequencies
    common = dict(periods=s.settle_periods, measure_periods=s.measure_periods, dt=s.dt,
                  offset_tolerance=s.offset_tolerance)
    up = continue_sweep(car, damper, law, grid, s.amplitude, None,
                        first_periods=s.first_periods, direction="up", **common)
    down = continue_sweep(car, damper, law, grid[::-1], s.amplitude, up.solutions[-1].end_state,
                          first_periods=s.settle_periods, direction="down", **common)
    rest = freq.frequency_response(car, damper, law, grid, (s.amplitude,), window=5.0, dt=s.dt)
    rest_wide = freq.frequency_response(car, damper, law, freq.sine_frequencies(),
                                        (s.amplitude,), window=5.0, dt=s.dt)
    probes = tuple(probe_starts(car, damper, law, up.at(f).frequency, up.at(f), down.at(f), s)
                   for f in s.probe_frequencies)
    ends = (None, None)
    if s.reference:
        searches = [(reference_branch_end, (car, damper, law, branch,
                                            branch_candidates(branch, up, down), s))
                    for branch in ("symmetric", "offset")]
        continuations = [(i, branch, (car, damper, law, p.frequency, s.amplitude, state,
                                      s.reference_periods, s.measure_periods, s.dt,
                                      s.offset_tolerance, "reference"))
                         for i, p in enumerate(probes)
                         for branch, state in probe_continuations(p).items()]
        results = run_jobs(searches + [(periodic_run, args) for *_, args in continuations],
                           s.processes)
        ends = tuple(results[:2])
        reference = [{} for _ in probes]  # by probe: two probes may share a grid frequency
        for (i, branch, _), solution in zip(continuations, results[2:]):
            reference[i][branch] = solution
        probes = tuple(replace(p, reference=r) for p, r in zip(probes, reference))
    return HysteresisStudy(
        s, up, down, rest, rest_wide, freq.analytic_gains(car, s.c_max, grid),
        hysteresis_loops(grid, up.all_gains(), down.all_gains(), s.loop_tolerance),
        curve_jumps(grid, up.all_gains(), s.jump_tolerance),
        curve_jumps(grid, down.all_gains(), s.jump_tolerance),
        curve_jumps(grid, {o: rest.gains[o][0] for o in freq.OUTPUTS}, s.jump_tolerance),
        probes, ends[0], ends[1], time.perf_counter() - start)
