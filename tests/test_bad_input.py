"""Bad input, searched for by property-based tests (hypothesis): every public constructor, every
keyword of ``simulate``, the result's accessors and the comfort helpers either give a finite,
meaningful result or raise the package's own error naming the argument; no numpy, numba or
scipy message reaches the user, and no run silently means nothing. The road readers are tested
in ``test_road_inputs.py``, the command line in ``test_cli_inputs.py``.
"""

import dataclasses
import math
import warnings

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

import semiactive as sa
from semiactive.exceptions import (IncompatibleComponentsError, ParameterError,
                                   SemiactiveWarning, SimulationError)

OWN_ERRORS = (ParameterError, IncompatibleComponentsError, SimulationError)
CAR = sa.parameter_set("goszczak2020")
C_MIN, C_MAX = 100.0, 3000.0  # the levels of tests/test_laws.py (its kernels are reused)

SPECIAL_NUMBERS = [0.0, -0.0, -1.0, 1.0, 0.5, 1e-320, 1e-300, 1e-12, 1e300, -1e300, 1e12,
                   float("nan"), float("inf"), -float("inf"), 10**400, -(10**400)]


def numbers():
    """Any number a user may type: floats of any magnitude and sign, non-finite, integers
    beyond float range, booleans."""
    return st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.sampled_from(SPECIAL_NUMBERS),
                     st.integers(-10**6, 10**6), st.booleans())


def anything():
    """Any value a user may pass by mistake: numbers, strings, None, complex numbers, lists
    and arrays of any shape, objects."""
    return st.one_of(
        numbers(), st.none(), st.text(max_size=4), st.complex_numbers(),
        st.lists(numbers(), max_size=4),
        hnp.arrays(np.float64, hnp.array_shapes(min_dims=0, max_dims=2, max_side=3),
                   elements=st.floats(allow_nan=True, allow_infinity=True)),
        hnp.arrays(np.complex128, st.integers(1, 3)),
        st.just(object()), st.just({"a": 1}))


def plausible():
    """Finite numbers of any magnitude and sign, and small arrays of them: values that are
    numbers, so a constructor may accept them and a run must then give a finite result."""
    finite = st.one_of(st.floats(allow_nan=False, allow_infinity=False),
                       st.sampled_from([v for v in SPECIAL_NUMBERS if isinstance(v, float)
                                        and np.isfinite(v)]),
                       st.floats(1e-3, 1e3))
    return st.one_of(finite, finite, hnp.arrays(np.float64, st.integers(1, 3), elements=finite))


def _fields(cls):
    return [f.name for f in dataclasses.fields(cls) if f.init]


CONSTRUCTORS = {  # every public component class, and the fields it needs given
    "QuarterCar": (sa.QuarterCar, dataclasses.asdict(CAR)),
    **{cls.__name__: (cls, {}) for cls in (sa.dampers.Linear, sa.dampers.TwoState,
                                            sa.dampers.Continuous, sa.dampers.Active,
                                            sa.dampers.Hydraulic)},
    "ChamberModel": (sa.chambers.ChamberModel, {}),
    "Sensing": (sa.control.Sensing, {}),
    **{cls.__name__: (cls, {}) for cls in sa.control.LAWS},
    **{cls.__name__: (cls, {}) for cls in (sa.roads.Chirp, sa.roads.Sine, sa.roads.Step,
                                            sa.roads.Bump)},
}


def _names_argument(error, names):
    text = str(error)
    return any(f"`{name}`" in text for name in names)


def _built_or_refused(data, cls, base, fields, values, max_size):
    """``cls(**base)`` with 1 to ``max_size`` of ``fields`` drawn from ``values``: (the
    component, the drawn fields), or (None, fields) after checking that the refusal names one
    of them."""
    drawn = data.draw(st.lists(st.sampled_from(fields), min_size=1, max_size=max_size,
                               unique=True), label="fields")
    changes = {field: data.draw(values, label=field) for field in drawn}
    try:
        return cls(**{**base, **changes}), drawn
    except OWN_ERRORS as error:
        assert _names_argument(error, drawn), str(error)
        return None, drawn


def _check_run_is_finite_or_refused_by_name(component):
    """Run ``component`` (see ``_run``): every summary metric finite, or a refusal of the
    package's own naming an argument, never its non-finite fallback."""
    try:
        result = _run(component)
    except OWN_ERRORS as error:  # a run may be refused (a step too large), never fail inside
        assert "non-finite" not in str(error), str(error)
        assert "`" in str(error), str(error)
        return
    for key, values in result.summary.items():
        assert np.all(np.isfinite(values)), key


@pytest.mark.parametrize("name", CONSTRUCTORS)
@given(data=st.data())
def test_every_constructor_refuses_a_bad_field_by_name_or_stores_a_number(name, data):
    cls, base = CONSTRUCTORS[name]
    component, fields = _built_or_refused(data, cls, base, _fields(cls), anything(), 2)
    if component is None:
        return
    for field in fields:
        value = getattr(component, field)
        if isinstance(value, (float, np.ndarray)):
            assert np.all(np.isfinite(value)) and np.asarray(value).dtype == np.float64
    repr(component)


SIMULATED = {  # component class -> (partners: damper, law, road) it runs with
    "QuarterCar": (sa.dampers.TwoState(C_MIN, C_MAX), sa.control.SignSwitching(), None),
    "Linear": (None, sa.control.Passive(), None),
    "TwoState": (None, sa.control.SignSwitching(), None),
    "Continuous": (None, sa.control.Skyhook(), None),
    "Active": (None, sa.control.ActiveLQR(), None),
    "Hydraulic": (None, sa.control.SignSwitching(), None),
    **{cls.__name__: (sa.dampers.Continuous(C_MIN, C_MAX), None, None)
       for cls in sa.control.LAWS if cls is not sa.control.ActiveLQR},
    **{cls.__name__: (sa.dampers.TwoState(C_MIN, C_MAX), sa.control.SignSwitching(), None)
       for cls in (sa.roads.Chirp, sa.roads.Sine, sa.roads.Step, sa.roads.Bump)},
}
TIMING = ("period", "delay", "sensing")  # checked against the run by their own tests below


def _run(component, duration=0.2, dt=1e-3, **options):
    car, damper, law, road = CAR, None, None, sa.roads.Chirp()
    partner_damper, partner_law, _ = SIMULATED[type(component).__name__]
    if isinstance(component, sa.QuarterCar):
        car = component
    elif isinstance(component, sa.dampers.Damper):
        damper = component
    elif isinstance(component, sa.control.Controller):
        law = component
    else:
        road = component
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", SemiactiveWarning)
        return sa.simulate(car, damper or partner_damper, law or partner_law, road,
                           duration=duration, dt=dt, signals=[], **options)


@pytest.mark.parametrize("name", SIMULATED)
@given(data=st.data())
def test_every_accepted_component_runs_to_a_finite_result_or_is_refused_by_name(name, data):
    cls, base = CONSTRUCTORS[name]
    fields = [f for f in _fields(cls) if f not in TIMING and f not in ("sizing", "chambers")]
    component, _ = _built_or_refused(data, cls, base, fields, plausible(), 3)
    if component is not None:
        _check_run_is_finite_or_refused_by_name(component)


SENSING_FIELDS = [f for f in _fields(sa.control.Sensing) if f not in ("mode", "seed",
                                                                      "neutral_estimation")]


@given(data=st.data())
def test_accepted_production_sensing_runs_to_a_finite_result_or_is_refused_by_name(data):
    estimation = data.draw(st.sampled_from(["none", "at_stops", "filtered"]), label="neutral")
    base = {"mode": "production", "seed": 1, "neutral_estimation": estimation}
    sensing, _ = _built_or_refused(data, sa.control.Sensing, base, SENSING_FIELDS, plausible(),
                                   3)
    if sensing is not None:
        _check_run_is_finite_or_refused_by_name(sa.control.Skyhook(period=2e-3,
                                                                    sensing=sensing))


def test_a_huge_parameter_is_refused_by_name_not_blamed_on_the_step():
    for build, field in ((lambda: dataclasses.replace(CAR, tyre_damping=1e300), "tyre_damping"),
                         (lambda: dataclasses.replace(CAR, sprung_mass=1e-300), "sprung_mass"),
                         (lambda: sa.dampers.Linear(1e300), "coefficient"),
                         (lambda: sa.roads.Chirp(amplitude=1e300), "amplitude"),
                         (lambda: sa.dampers.Hydraulic(max_speed=1e6), "max_speed")):
        with pytest.raises(ParameterError, match=f"`{field}`=.*sensible range"):
            build()


def test_a_step_too_large_for_the_damper_names_the_damper():
    firm = sa.dampers.TwoState(C_MIN, 1e7, time_constant=0.001)  # RK4: lag
    with pytest.raises(ParameterError, match="damper's firmest coefficient.*`c_max`"):
        sa.simulate(CAR, firm, sa.control.SignSwitching(), sa.roads.Chirp(), dt=1e-3)


def test_shapes_that_do_not_broadcast_inside_one_component_are_named():
    with pytest.raises(ParameterError, match="`c_min` \\(3,\\), `c_max` \\(4,\\)"):
        sa.dampers.TwoState(c_min=np.full(3, 22.0), c_max=np.full(4, 2200.0))
    with pytest.raises(ParameterError, match="`acceleration_weight`"):
        sa.control.ClippedLQR(acceleration_weight=np.ones(2), force_weight=np.ones(3))


def test_complex_values_are_refused_not_cast_to_their_real_part():
    with pytest.raises(ParameterError, match="`coefficient`.*complex"):
        sa.dampers.Linear(np.array([1000 + 1j, 2000.0]))
    with pytest.raises(ParameterError, match="`initial_state`.*complex"):
        sa.simulate(CAR, sa.dampers.Linear(), sa.control.Passive(), sa.roads.Chirp(),
                    initial_state=np.array([0, 0, 0, 1j]))
    with pytest.raises(ParameterError, match="`initial_state`.*sensible range"):
        sa.simulate(CAR, sa.dampers.Linear(), sa.control.Passive(), sa.roads.Chirp(),
                    initial_state=[1e300, 0.0, 0.0, 0.0])


STRINGS = st.sampled_from(["", "fast", "reference", "auto", "exact", "rk4", "Wk", "road", "abc",
                           "body_acceleration", "body_acceleration_rms", "RK4", "WK"])
KEYWORDS = {  # simulate's keywords, and what to draw for them
    "duration": st.one_of(anything(), st.sampled_from([0.1, 0.25, 1e9, 1e308])),
    "dt": st.one_of(anything(), st.sampled_from([1e-3, 5e-4, 1e-320, 0.3])),
    "signals": st.one_of(anything(), st.lists(STRINGS, max_size=3)),
    "method": st.one_of(anything(), STRINGS),
    "integrator": st.one_of(anything(), STRINGS),
    "initial_state": st.one_of(anything(), STRINGS,
                               st.lists(st.floats(-1, 1), min_size=4, max_size=4),
                               st.lists(numbers(), min_size=4, max_size=4)),
    "comfort_weighting": st.one_of(anything(), STRINGS),
    "summary": st.one_of(anything(), st.lists(STRINGS, max_size=3)),
    "strict": st.one_of(anything(), STRINGS),
    "warm_up": st.one_of(anything(), st.sampled_from([0.0, 0.1, 0.2, 0.25, 1e-4, 1e9])),
}


@given(data=st.data())
def test_simulate_refuses_a_bad_keyword_by_name_or_runs_to_a_finite_result(data):
    keywords = data.draw(st.lists(st.sampled_from(list(KEYWORDS)), min_size=1, max_size=3,
                                  unique=True), label="keywords")
    options = {k: data.draw(KEYWORDS[k], label=k) for k in keywords}
    options.setdefault("duration", 0.25)
    options.setdefault("dt", 1e-3)
    if isinstance(options.get("method"), str) and options["method"] == "reference":
        options["duration"] = 0.1
    law = sa.control.SignSwitching()
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", SemiactiveWarning)
            result = sa.simulate(CAR, sa.dampers.TwoState(C_MIN, C_MAX), law, sa.roads.Chirp(),
                                 **options)
    except OWN_ERRORS as error:
        assert "non-finite" not in str(error), str(error)
        assert _names_argument(error, keywords + ["duration", "dt"]), str(error)
        return
    for values in result.summary.values():
        assert np.all(np.isfinite(values))


def test_a_run_too_long_for_memory_is_refused_before_any_allocation():
    road = sa.roads.Chirp()
    for options, field in (({"duration": 1e9}, "`duration`"), ({"dt": 1e-320}, "`duration`"),
                           ({"duration": 1e308}, "`duration`")):
        with pytest.raises(ParameterError, match=field + ".* steps"):
            sa.simulate(CAR, sa.dampers.Linear(), sa.control.Passive(), road, **options)
    with pytest.raises(ParameterError, match="`end_frequency`=1000000.0 Hz is outside"):
        sa.roads.Chirp(end_frequency=1e6)  # a natural duration of 5e6 s: refused at once
    with pytest.raises(ParameterError, match="`dt`.*Chirp road.*5000 Hz"):
        sa.simulate(CAR, sa.dampers.Linear(), sa.control.Passive(),
                    sa.roads.Chirp(end_frequency=5e3))
    with pytest.raises(ParameterError, match="GiB.*kept signal"):
        sa.simulate(CAR, sa.dampers.Linear(np.linspace(1e3, 3e3, 2000)), sa.control.Passive(),
                    road, duration=600.0, dt=1e-3)


def test_a_road_that_never_reaches_the_car_warns_once_and_fails_when_strict():
    step = sa.roads.Step(time=5.0)
    args = (CAR, sa.dampers.Linear(), sa.control.Passive(), step)
    with pytest.warns(SemiactiveWarning, match="`time`=5 s.*never reaches the car") as record:
        result = sa.simulate(*args, duration=1.0, dt=1e-3, signals=[])
    assert len(record) == 1 and result.diagnostics
    with pytest.raises(SimulationError, match="never reaches the car"):
        sa.simulate(*args, duration=1.0, dt=1e-3, signals=[], strict=True)
    with warnings.catch_warnings():
        warnings.simplefilter("error", SemiactiveWarning)
        sa.simulate(*args, duration=6.0, dt=1e-3, signals=[])  # it does reach the car
    bumps = sa.roads.Bump(start_time=np.array([0.5, 3.0]))
    with pytest.warns(SemiactiveWarning, match="`start_time`=3 s.*in 1 of 2 road variants"):
        sa.simulate(CAR, sa.dampers.Linear(), sa.control.Passive(), bumps, duration=2.0,
                    dt=1e-3, signals=[])


def test_a_law_whose_demand_acts_once_warns_and_fails_when_strict():
    law = sa.control.SignSwitching(period=0.6, delay=0.5)  # acts at 0.5 s; the next at 1.1 s
    args = (CAR, sa.dampers.TwoState(C_MIN, C_MAX), law, sa.roads.Chirp())
    with pytest.warns(SemiactiveWarning, match="demand acts 1 time"):
        sa.simulate(*args, duration=1.0, dt=1e-3, signals=[])
    with pytest.raises(SimulationError, match="demand acts 1 time"):
        sa.simulate(*args, duration=1.0, dt=1e-3, signals=[], strict=True)
    with warnings.catch_warnings():
        warnings.simplefilter("error", SemiactiveWarning)
        sa.simulate(*args, duration=1.2, dt=1e-3, signals=[])  # it acts at 0.5 and 1.1 s


def test_an_extrapolated_hydraulic_run_warns_once_and_fails_when_strict():
    damper = sa.dampers.Hydraulic(max_speed=0.05)
    args = (CAR, damper, sa.control.SignSwitching(), sa.roads.Chirp())
    with pytest.warns(SemiactiveWarning, match="left the speed range of its force") as record:
        sa.simulate(*args, duration=2.0, dt=5e-4, signals=[])
    assert len(record) == 1
    with pytest.raises(SimulationError, match="left the speed range of its force"):
        sa.simulate(*args, duration=2.0, dt=5e-4, signals=[], strict=True)


@pytest.fixture(scope="module")
def batch_result():
    return sa.simulate(CAR, sa.dampers.TwoState(C_MIN, np.array([2000.0, 3000.0])),
                       sa.control.SignSwitching(), sa.roads.Chirp(), duration=0.5, dt=1e-3,
                       signals=["body_acceleration"])


@given(key=st.one_of(anything(), STRINGS, st.sampled_from(["body_accel", "time",
                                                          "body_acceleration_RMS"])))
def test_result_lookups_refuse_unknown_names_with_the_closest_one(batch_result, key):
    for mapping, what in ((batch_result, "signal"), (batch_result.summary, "metric")):
        try:
            value = mapping[key]
        except ParameterError as error:
            assert isinstance(error, KeyError) and what in str(error)
            continue
        assert np.all(np.isfinite(value))


def test_typos_in_result_lookups_get_a_did_you_mean(batch_result):
    with pytest.raises(KeyError, match="did you mean 'body_acceleration'"):
        batch_result["body_accel"]
    with pytest.raises(KeyError, match="did you mean 'body_acceleration_rms'"):
        batch_result.summary["body_acceleration_RMS"]
    with pytest.raises(KeyError, match="'body_velocity' was not kept"):
        batch_result["body_velocity"]


@given(index=anything())
def test_a_case_index_is_an_integer_inside_the_batch(batch_result, index):
    try:
        one = batch_result.case(index)
    except ParameterError as error:
        assert "`index`" in str(error)
        return
    assert one.n_cases == 1 and np.all(np.isfinite(one["body_acceleration"]))


def test_plot_refuses_an_unknown_signal_or_case_before_drawing(batch_result):
    import matplotlib
    matplotlib.use("Agg")
    with pytest.raises(ParameterError, match="no signal 'no_such_signal'"):
        batch_result.plot("no_such_signal")
    with pytest.raises(ParameterError, match="case `index`=5 is outside the batch of 2"):
        batch_result.plot("body_acceleration", case=5)


@given(value=anything())
def test_gamt_and_its_inverse_refuse_what_is_not_a_damping(value):
    for function, name in ((sa.gamt, "damping"), (sa.damping_for_gamt, "relative_damping")):
        try:
            out = function(CAR, value)
        except ParameterError as error:
            assert f"`{name}`" in str(error)
            continue
        assert np.all(np.isfinite(out)) and np.all(np.asarray(out) >= 0)
    with pytest.raises(ParameterError, match="`car`"):
        sa.gamt("goszczak2020", 1000.0)


RULES = ["positive", "non_negative", "finite", "fraction"]


def _checked(value, rule, kind):
    """What ``check_number`` gives for ``value``: a float, an array or the ParameterError."""
    from semiactive._validation import check_number
    try:
        return check_number("Owner", "field", value, rule, kind=kind)
    except ParameterError as error:
        return error


def _assert_checked_as_its_array(value, rule, kind):
    """A Python float or int takes ``check_number``'s plain-arithmetic path (a batch builds a
    scalar copy of a component per distinct case); it must give what the array path gives for
    the same value: the same float with the same sign, or a refusal, with the same message for
    a float."""
    plain, array = _checked(value, rule, kind), _checked(np.asarray(value), rule, kind)
    if isinstance(array, ParameterError):
        assert isinstance(plain, ParameterError), (value, rule, kind, plain)
        if isinstance(value, float):
            assert str(plain) == str(array)
    else:
        assert type(plain) is float and plain == array, (value, rule, kind, plain)
        assert math.copysign(1.0, plain) == math.copysign(1.0, array), (value, rule, kind)


@given(value=numbers(), rule=st.sampled_from(RULES),
       kind=st.sampled_from([None, "mass", "damping", "time_constant", "flow_number"]))
def test_a_plain_number_is_checked_as_its_array_is(value, rule, kind):
    _assert_checked_as_its_array(value, rule, kind)


def test_a_plain_number_at_a_range_limit_is_checked_as_its_array_is():
    """Every sensible range's limits, the floats next to them, 0, 1 and the non-finite
    floats, with both signs, under every rule and every kind (and none)."""
    from semiactive._validation import SENSIBLE
    limits = {0.0, 1.0, math.inf, math.nan} | {x for low, high, _, _ in SENSIBLE.values()
                                                for x in (low, high)}
    near = {y for x in limits for y in (x, math.nextafter(x, -math.inf),
                                        math.nextafter(x, math.inf))}
    for value in sorted(near | {-y for y in near}):
        for rule in RULES:
            for kind in [None, *SENSIBLE]:
                _assert_checked_as_its_array(value, rule, kind)


def test_a_number_that_will_not_become_a_float_is_refused_by_name():
    """An int or float subclass whose conversion fails is refused as the array path refuses
    it, not with the conversion's own error."""
    from semiactive._validation import check_number

    class Refusing(int):
        def __float__(self):
            raise ValueError("no float")
    with pytest.raises(ParameterError, match="`field`=3 is not a number"):
        check_number("Owner", "field", Refusing(3), "positive")
