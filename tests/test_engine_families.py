"""Law families (``engine.build.law_family``): the library's on-off laws of one kind share
one compiled kernel, each case running its own law by the index that ends its law vector; the
linear clipped laws share the one rule of theirs, and with it one kernel."""

import numpy as np
import pytest

import semiactive as sa
from semiactive.engine import build

CAR = sa.parameter_set("goszczak2020")
N = 20


class OwnGroundhook(sa.control.Groundhook):
    """The groundhook outside the library: a family of one, its own kernel."""


class OwnSkyhookADD(sa.control.SkyhookADD):
    """The mixed skyhook-ADD outside the library: a family of one, its own kernel."""


class OwnPowerDriven(sa.control.PowerDriven):
    """The power-driven law outside the library: a family of one, its own kernel."""


class OwnPassive(sa.control.Passive):
    """The passive law as a user's law: no constant switching, a continuous kernel of its own."""

    constant_switching = None


class OwnLinear(sa.dampers.Linear):
    """The linear damper in a kernel of its own (not the two-state one's)."""

    def engine_form(self):
        return type(self)


def _instances(law_class):
    """Every form of ``law_class`` its tests give (the on-off and the continuous one)."""
    if issubclass(law_class, sa.control.Skyhook) or issubclass(law_class,
                                                                sa.control.Groundhook):
        return [law_class(), law_class(gain=2500.0)]
    return [law_class()]


@pytest.mark.parametrize("law_class", sa.control.LAWS, ids=lambda c: c.__name__)
def test_every_library_law_declares_the_length_of_its_parameter_vector(law_class):
    for law in _instances(law_class):
        assert law.parameters(CAR).shape == (law_class.parameter_count,)


def test_the_on_off_laws_of_one_kind_and_the_linear_clipped_laws_share_families():
    on_off = build.law_family(sa.control.SignSwitching, True)
    assert on_off == (sa.control.Passive, sa.control.SignSwitching, sa.control.Skyhook,
                      sa.control.Groundhook)  # Passive by its constant switching function
    assert build.kernel_on_off(sa.control.Passive, False)
    assert not build.kernel_on_off(sa.control.HybridHook, False)
    assert build.law_family(sa.control.ADD, True) == (sa.control.ADD, sa.control.SkyhookADD)
    clipped = (sa.control.PowerDriven, sa.control.Skyhook, sa.control.Groundhook,
               sa.control.ClippedLQR)
    for law_class in clipped:
        assert build.law_family(law_class, False) == clipped
    for law_class in (sa.control.HybridHook, sa.control.ActiveLQR, sa.control.Passive):
        assert build.law_family(law_class, False) == (law_class,)  # a rule of its own
    assert build.law_family(OwnGroundhook, True) == (OwnGroundhook,)
    assert build.law_family(OwnPowerDriven, False) == (OwnPowerDriven,)
    for law_class in sa.control.LAWS:
        for form in (True, False):
            if getattr(law_class, "switching" if form else "demand") is not None:
                assert law_class in build.law_family(law_class, form)


def test_a_law_vector_ends_with_the_laws_index_in_its_family():
    family = build.law_family(sa.control.SignSwitching, True)
    width = max(cls.parameter_count for cls in family)
    given = np.zeros((2, 1))  # SignSwitching has no parameter: one placeholder column
    vector = build.law_vector(sa.control.SignSwitching, True, given)
    assert vector.shape == (2, width + 1)
    np.testing.assert_array_equal(vector[:, :width], 0.0)
    np.testing.assert_array_equal(vector[:, width], family.index(sa.control.SignSwitching))
    gains = np.array([[0.0, 0.0, 0.0, -2500.0], [0.0, 0.0, 0.0, -2000.0]])
    vector = build.law_vector(sa.control.Groundhook, True, gains)
    np.testing.assert_array_equal(vector[:, :4], gains)
    np.testing.assert_array_equal(vector[:, width], family.index(sa.control.Groundhook))
    assert build.law_vector(OwnGroundhook, True, gains) is gains  # a family of one
    assert build.law_vector(sa.control.Skyhook, False, gains) is gains  # one rule: no index
    with pytest.raises(RuntimeError, match="parameter_count"):
        build.law_vector(sa.control.Groundhook, True, np.zeros((2, 3)))


@pytest.mark.parametrize("on_off", [True, False], ids=["on-off", "linear clipped"])
def test_the_laws_of_a_family_run_in_one_compiled_kernel(on_off):
    kernels = {build.kernel(law, on_off, sa.dampers.TwoState, 0, ("body_acceleration_rms",), 2,
                            3).run_block for law in build.law_family(sa.control.Skyhook, on_off)}
    assert len(kernels) == 1


def test_each_linear_clipped_law_is_its_own_definition():
    """The shared rule with each law's gains gives the demand its docstring defines: the
    clipped coefficient where the damper can give it, the softest setting elsewhere."""
    from semiactive.control import measurements as M
    rng = np.random.default_rng(5)
    soft, firm = 300.0, 2500.0
    definitions = {  # the coefficient each law asks for, and where it can get it
        sa.control.Skyhook(gain=2000.0): lambda d, v, vs, t, vu: (2000.0 * vs / v, vs * v > 0),
        sa.control.Groundhook(gain=1500.0): lambda d, v, vs, t, vu: (-1500.0 * vu / v,
                                                                     vu * v < 0),
        sa.control.PowerDriven(): lambda d, v, vs, t, vu: (-CAR.spring_stiffness * d / v,
                                                           d * v < 0)}
    for law, definition in definitions.items():
        p = law.parameters(CAR)
        for _ in range(200):
            d, v, vs, t, vu = rng.normal(0.0, [0.02, 0.3, 0.3, 0.005, 0.3])
            m = np.zeros(M.N_MEASUREMENTS)
            m[[M.DEFLECTION, M.DEFLECTION_VELOCITY, M.BODY_VELOCITY, M.TYRE_DEFLECTION,
               M.WHEEL_VELOCITY, M.SOFT_LEVEL, M.FIRM_LEVEL]] = d, v, vs, t, vu, soft, firm
            coefficient, possible = definition(d, v, vs, t, vu)
            expected = min(max((coefficient - soft) / (firm - soft), 0.0), 1.0) if possible else 0.0
            assert type(law).demand(tuple(m), p) == pytest.approx(expected, rel=1e-12, abs=1e-15)


@pytest.mark.parametrize("own, library, damper", [
    (OwnGroundhook(), sa.control.Groundhook(), sa.dampers.TwoState(
        c_min=300.0, c_max=np.linspace(1500.0, 3000.0, N))),
    (OwnSkyhookADD(crossover_frequency=1.5), sa.control.SkyhookADD(crossover_frequency=1.5),
     sa.dampers.Hydraulic()),
    (OwnPowerDriven(), sa.control.PowerDriven(), sa.dampers.Continuous(
        c_min=300.0, c_max=np.linspace(1500.0, 3000.0, N))),
], ids=["groundhook on TwoState, its family's last law",
        "skyhook-ADD on Hydraulic, with a parameter and the accelerations",
        "power-driven on Continuous, in the linear clipped laws' kernel"])
def test_a_law_run_in_its_familys_kernel_gives_the_bits_of_its_own_kernel(own, library, damper):
    road = sa.roads.Chirp()
    options = dict(duration=2.0, dt=1e-3, signals=["body_acceleration", "damping_demand"])
    alone = sa.simulate(CAR, damper, own, road, **options)
    shared = sa.simulate(CAR, damper, library, road, **options)
    assert len(build.law_family(type(library), library.on_off)) > 1
    for key in alone.summary:
        np.testing.assert_array_equal(shared.summary[key], alone.summary[key], err_msg=key)
    for name in ("body_acceleration", "damping_demand"):
        np.testing.assert_array_equal(shared[name], alone[name], err_msg=name)


@pytest.mark.parametrize("damper", [
    sa.dampers.TwoState(c_min=300.0, c_max=np.linspace(1500.0, 3000.0, N)),
    sa.dampers.Hydraulic(critical_flow_number=1e6), sa.dampers.Hydraulic()],
    ids=["TwoState", "Hydraulic, near-laminar", "Hydraulic, table"])
def test_passive_in_its_dampers_on_off_kernel_gives_the_bits_of_its_own_kernel(damper):
    road = sa.roads.Chirp()
    options = dict(duration=2.0, dt=1e-3, signals=["body_acceleration", "damping_demand"])
    alone = sa.simulate(CAR, damper, OwnPassive(rate_limit=20.0), road, **options)
    shared = sa.simulate(CAR, damper, sa.control.Passive(rate_limit=20.0), road, **options)
    for key in alone.summary:
        np.testing.assert_array_equal(shared.summary[key], alone.summary[key], err_msg=key)
    for name in ("body_acceleration", "damping_demand"):
        np.testing.assert_array_equal(shared[name], alone[name], err_msg=name)


def test_a_linear_damper_in_the_two_state_kernel_gives_the_bits_of_its_own_kernel():
    road, law = sa.roads.Chirp(), sa.control.Passive()
    coefficient = np.linspace(1000.0, 3000.0, N)
    options = dict(duration=2.0, dt=1e-3, signals=["body_acceleration", "damper_force"])
    alone = sa.simulate(CAR, OwnLinear(coefficient), law, road, **options)
    shared = sa.simulate(CAR, sa.dampers.Linear(coefficient), law, road, **options)
    for key in alone.summary:
        np.testing.assert_array_equal(shared.summary[key], alone.summary[key], err_msg=key)
    for name in ("body_acceleration", "damper_force"):
        np.testing.assert_array_equal(shared[name], alone[name], err_msg=name)
