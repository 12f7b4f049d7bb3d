import numpy as np
import pytest

import semiactive as sa
from semiactive.parameter_sets import load
from semiactive.vehicle import STANDARD_GRAVITY, transmissibility


def test_seed_table_1_values(car):
    assert (car.sprung_mass, car.unsprung_mass, car.spring_stiffness, car.tyre_stiffness,
            car.tyre_damping) == (350.0, 30.0, 35373.0, 250000.0, 50.0)
    assert load("goszczak2020").damping == 2200.0


def test_the_seed_dampers_are_its_cited_parameter_set():
    """The seed's hydraulic damper (its Figs. 7-8 and 11) and soft level are values of the
    goszczak2020 file, and every default that means the seed's damper is read from there."""
    from semiactive.studies.compare_hysteresis import HysteresisSettings
    from semiactive.studies.control_timing import TimingSettings
    from semiactive.studies.goszczak2020 import SeedSettings
    from semiactive.studies.ride import RideSettings

    seed = load("goszczak2020")
    assert seed.hydraulic == {"piston_diameter": 0.040, "rod_diameter": 0.012,
                              "flow_rate": 1.144e-3, "pressure_drop": 1.92e6}
    assert "Figs. 7-8 and 11" in seed.hydraulic_source and seed.soft_damping == 22.0
    hydraulic = sa.dampers.Hydraulic()
    assert {name: getattr(hydraulic, name) for name in seed.hydraulic} == seed.hydraulic
    assert sa.dampers.Linear().coefficient == sa.dampers.TwoState().c_max == seed.damping
    for settings in (SeedSettings(), RideSettings(), HysteresisSettings(), TimingSettings()):
        assert (settings.c_min, settings.c_max) == (22.0, 2200.0), type(settings).__name__
    assert load("megane").hydraulic is None and load("megane").soft_damping is None


def test_a_parameter_set_value_in_another_unit_is_refused(monkeypatch):
    import importlib

    sets = importlib.import_module("semiactive.parameter_sets")  # the module, not the function
    text = (sets.resources.files(sets.__package__) / "goszczak2020.toml").read_text()
    bad = text.replace('rod_diameter = { value = 0.012, unit = "m" }',
                       'rod_diameter = { value = 12.0, unit = "mm" }')
    assert bad != text
    monkeypatch.setattr(sets.tomllib, "loads", lambda _, original=sets.tomllib.loads:
                        original(bad))
    with pytest.raises(sa.ParameterError, match=r"\[hydraulic\]: `rod_diameter` is given in "
                       r"'mm'; write it in 'm'"):
        load("goszczak2020")


def test_parameter_sets_listed_with_sources():
    sets = sa.parameter_sets()
    assert set(sets) == {"goszczak2020", "megane", "matlab_active"}
    assert all("Source:" in text for text in sets.values())
    megane = sa.parameter_set("megane")
    assert (megane.sprung_mass, megane.unsprung_mass, megane.spring_stiffness,
            megane.tyre_stiffness) == (315.0, 37.5, 29500.0, 208000.0)
    matlab = sa.parameter_set("matlab_active")
    assert (matlab.sprung_mass, matlab.unsprung_mass, matlab.spring_stiffness,
            matlab.tyre_stiffness) == (300.0, 60.0, 16000.0, 190000.0)


def test_unknown_parameter_set_suggests_the_closest():
    with pytest.raises(sa.ParameterError, match="did you mean 'goszczak2020'"):
        sa.parameter_set("goszczak2021")


def test_natural_frequencies_match_the_generalised_eigenproblem(car):
    mass = np.diag([car.sprung_mass, car.unsprung_mass])
    k1, k2 = car.spring_stiffness, car.tyre_stiffness
    stiffness = np.array([[k1, -k1], [-k1, k1 + k2]])
    expected = np.sqrt(np.sort(np.linalg.eigvals(np.linalg.solve(mass, stiffness)).real))
    body, wheel = car.natural_frequencies()
    np.testing.assert_allclose([body, wheel], expected / (2 * np.pi), rtol=1e-12)
    assert body < np.sqrt(k1 / car.sprung_mass) / (2 * np.pi)  # tyre compliance lowers it


def test_gamt_uses_the_undamped_two_mass_frequency(car):
    omega_01 = 2 * np.pi * car.natural_frequencies()[0]
    assert sa.gamt(car, 2200.0) == pytest.approx(2200.0 / (2 * 350.0 * omega_01), rel=1e-12)
    assert sa.damping_for_gamt(car, sa.gamt(car, 1234.0)) == pytest.approx(1234.0, rel=1e-12)


def test_static_deflections(car):
    spring, tyre = car.static_deflections()
    assert spring == pytest.approx(350.0 * STANDARD_GRAVITY / 35373.0)
    assert tyre == pytest.approx(380.0 * STANDARD_GRAVITY / 250000.0)


@pytest.mark.parametrize("name", ["sprung_mass", "unsprung_mass", "spring_stiffness",
                                  "tyre_stiffness"])
@pytest.mark.parametrize("value", [0.0, -1.0])
def test_non_positive_masses_and_stiffnesses_are_refused(name, value):
    values = dict(sprung_mass=350.0, unsprung_mass=30.0, spring_stiffness=35373.0,
                  tyre_stiffness=250000.0)
    values[name] = value
    with pytest.raises(sa.ParameterError, match=f"`{name}`.*must be > 0"):
        sa.QuarterCar(**values)


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_non_finite_values_are_refused(bad):
    with pytest.raises(sa.ParameterError, match="`sprung_mass`.*finite"):
        sa.QuarterCar(sprung_mass=bad, unsprung_mass=30.0, spring_stiffness=1e4,
                      tyre_stiffness=2e5)
    with pytest.raises(sa.ParameterError, match="`sprung_mass`.*finite"):
        sa.QuarterCar(sprung_mass=[350.0, bad], unsprung_mass=30.0, spring_stiffness=1e4,
                      tyre_stiffness=2e5)


def test_negative_tyre_damping_is_refused():
    with pytest.raises(sa.ParameterError, match="`tyre_damping`.*>= 0"):
        sa.QuarterCar(350.0, 30.0, 35373.0, 250000.0, tyre_damping=-1.0)


def test_array_parameters_are_read_only():
    car = sa.QuarterCar(sprung_mass=[300.0, 400.0], unsprung_mass=30.0,
                        spring_stiffness=35373.0, tyre_stiffness=250000.0)
    with pytest.raises(ValueError):
        car.sprung_mass[0] = 1.0


def test_wheel_hop_invariant_point_of_the_body_transmissibility():
    """Without tyre damping, |body / road| at w = sqrt(k2/m2) does not depend on c1."""
    car = sa.QuarterCar(350.0, 30.0, 35373.0, 250000.0, 0.0)
    f_invariant = np.sqrt(250000.0 / 30.0) / (2 * np.pi)
    gains = [abs(transmissibility(car, c, [f_invariant])["body_acceleration"][0])
             for c in (0.0, 500.0, 2200.0, 8000.0)]
    np.testing.assert_allclose(gains, gains[0], rtol=1e-10)
    off_point = [abs(transmissibility(car, c, [0.8 * f_invariant])["body_acceleration"][0])
                 for c in (500.0, 8000.0)]
    assert abs(off_point[0] / off_point[1] - 1) > 0.05


def test_booleans_are_not_numbers():
    with pytest.raises(sa.ParameterError, match="`sprung_mass`=True is a boolean"):
        sa.QuarterCar(sprung_mass=True, unsprung_mass=30.0, spring_stiffness=1e4,
                      tyre_stiffness=2e5)
