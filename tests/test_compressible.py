"""Hydraulic damper with compressible chambers (chambers.ChamberModel, engine.compressible)."""

import re

import numpy as np
import pytest

import semiactive as sa
from semiactive.chambers import ChamberModel
from semiactive.engine import compressible
from semiactive.signals import SIGNAL_INDEX

# The seed chirp deflects the suspension by up to 0.19 m (Passive) and 0.34 m (SignSwitching):
# chambers of 570 cm^3 give the actuator 0.5 m of stroke each way (the default 57 cm^3: 0.05 m).
LONG_STROKE_VOLUME = 5.7e-4  # [m^3]
CHIRP_DURATION = 5.0  # the sweep up to 1.5 Hz, through the body resonance region [s]
DT = 1e-3  # [s]


def linear_hydraulic(compressible=True, **chamber_fields):
    """The seed's damper made linear (critical flow number 1e6), with compressible chambers
    (ChamberModel(**chamber_fields)) or quasi-static."""
    return sa.dampers.Hydraulic(critical_flow_number=1e6, chambers=ChamberModel(
        **chamber_fields) if compressible else None)


def acceleration_metrics(result):
    a = result["body_acceleration"][0]
    return np.array([np.sqrt(np.mean(a * a)), np.max(np.abs(a))])


# ---------------------------------------------------------------- ChamberModel


def test_default_chamber_model_is_valid_and_holds_floats():
    chambers = ChamberModel()
    assert chambers.precharge_pressure == 25e5 and isinstance(chambers.chamber_volume, float)
    assert chambers.stroke(1143.54e-6) == pytest.approx(0.04985, rel=1e-4)
    assert sa.dampers.Hydraulic(chambers=chambers).chambers is chambers


@pytest.mark.parametrize("field, value", [
    ("liquid_bulk_modulus", 0.0), ("liquid_bulk_modulus", -1.5e9),
    ("liquid_bulk_modulus", float("nan")), ("air_fraction", -0.01), ("air_fraction", 1.0),
    ("chamber_volume", 0.0), ("precharge_pressure", -1.0), ("precharge_pressure", 5e3),
    ("minimum_pressure", -1.0), ("minimum_pressure", 30e5), ("polytropic_index", 0.0),
    ("polytropic_index", 0.9), ("atmospheric_pressure", 0.0), ("chamber_volume", [1e-4, 2e-4]),
    ("air_fraction", "some"),
])
def test_bad_chamber_values_are_rejected_naming_the_field(field, value):
    with pytest.raises(sa.ParameterError, match=f"`{field}`"):
        ChamberModel(**{field: value})


# ---------------------------------------------------------------- physics


@pytest.mark.parametrize("controller", [sa.control.Passive(), sa.control.SignSwitching(),
                                        sa.control.Skyhook()],
                         ids=["Passive", "SignSwitching", "Skyhook"])
def test_compressible_model_converges_to_the_quasi_static_damper(car, controller):
    """RMS and peak body acceleration on the seed chirp tend to the quasi-static reference
    run as the bulk modulus grows, first order in 1 / beta."""
    road = sa.roads.Chirp()
    quasi_static = acceleration_metrics(sa.simulate(
        car, linear_hydraulic(compressible=False), controller, road,
        duration=CHIRP_DURATION, dt=DT, method="reference", signals=["body_acceleration"]))
    errors = []
    for modulus in (1.5e8, 1.5e9, 1.5e10, 1.5e11):
        result = sa.simulate(
            car, linear_hydraulic(liquid_bulk_modulus=modulus, chamber_volume=LONG_STROKE_VOLUME,
                                  precharge_pressure=60e5),
            controller, road, duration=CHIRP_DURATION, dt=DT, signals=["body_acceleration"])
        assert result.diagnostics == []
        errors.append(np.abs(acceleration_metrics(result) / quasi_static - 1.0))
    errors = np.array(errors)  # (modulus, [rms, peak])
    assert np.all(errors[:-1] > 5.0 * errors[1:]), errors  # monotone, ~10x per decade
    assert np.all(errors[-1] < 1e-4), errors
    assert np.all(errors[0] > 1e-3), errors  # a soft oil makes a visible difference


def test_force_tends_to_the_quasi_static_force_sample_by_sample(car):
    # a smooth rise: an ideal step's wheel-velocity impulse jumps the quasi-static force, which
    # compressible chambers cannot do
    road = sa.roads.Step(height=0.02, rise_time=0.01)
    reference = sa.simulate(car, linear_hydraulic(compressible=False), sa.control.Passive(),
                            road, duration=1.0, dt=DT, method="reference")
    stiff = sa.simulate(car, linear_hydraulic(liquid_bulk_modulus=1.5e11),
                        sa.control.Passive(), road, duration=1.0, dt=DT)
    force = stiff["damper_force"][0]
    peak = np.max(np.abs(reference["damper_force"][0]))
    assert np.max(np.abs(force - reference["damper_force"][0])) < 1e-3 * peak
    # the force on the body opposes the suspension velocity (it only dissipates)
    velocity = stiff["suspension_velocity"][0]
    moving = np.abs(velocity) > 0.05
    assert np.all(force[moving] * velocity[moving] < 0.0)


def test_at_rest_the_chambers_stay_at_precharge_and_give_no_force(car):
    damper = linear_hydraulic(precharge_pressure=30e5)
    time = np.arange(1001) * DT
    run = compressible.run_single(car, damper, sa.control.SignSwitching(),
                                sa.roads.Step(height=0.0), time)
    np.testing.assert_array_equal(run.pressures, 30e5)
    result = sa.simulate(car, damper, sa.control.Passive(), sa.roads.Step(height=0.0),
                         duration=1.0, dt=DT)
    for name in ("damper_force", "body_acceleration", "suspension_deflection"):
        np.testing.assert_array_equal(result[name], 0.0)
    assert result.diagnostics == []


@pytest.mark.parametrize("air_fraction", [0.0, 0.005])
def test_oil_mass_is_conserved_and_the_pressures_return_to_precharge(car, air_fraction):
    chambers = ChamberModel(air_fraction=air_fraction)
    damper = sa.dampers.Hydraulic(critical_flow_number=1e6, chambers=chambers)
    time = np.arange(3001) * DT
    run = compressible.run_single(car, damper, sa.control.Passive(), sa.roads.Step(height=0.02),
                                time)
    deflection = run.signals[SIGNAL_INDEX["suspension_deflection"]]
    volumes = (chambers.chamber_volume - damper.active_area * deflection,
               chambers.chamber_volume + damper.active_area * deflection)
    parameters = compressible._parameters(car, damper)
    mass = sum(np.exp([compressible.log_density_ratio(p, chambers.precharge_pressure,
                                                      parameters) for p in pressures]) * volume
               for pressures, volume in zip(run.pressures, volumes))
    assert np.ptp(run.pressures) > 5e5  # the step really loads the chambers
    assert np.max(np.abs(mass / mass[0] - 1.0)) < 1e-8
    # settling, the valves equalise the chambers at the precharge (the total volume of a
    # through-rod actuator is constant); the volumetric form would drift by several bar
    final = run.pressures[:, -1]
    assert abs(final[0] - final[1]) < 1e-3 * np.ptp(run.pressures)
    assert np.mean(final) == pytest.approx(chambers.precharge_pressure, rel=1e-6)


# ---------------------------------------------------------------- cavitation and limits


def _suggested_precharge(message):
    return float(re.search(r"above about ([0-9.]+) bar", message).group(1)) * 1e5


def test_low_precharge_reports_a_cavitation_risk_with_a_precharge_that_avoids_it(car):
    road = sa.roads.Step(height=0.02)  # ~1 m/s of compression on the default 57 cm^3 chambers
    with pytest.warns(sa.SemiactiveWarning, match="cavitation risk"):
        low = sa.simulate(car, linear_hydraulic(precharge_pressure=2e5), sa.control.Passive(),
                          road, duration=1.5, dt=DT)
    assert len(low.diagnostics) == 1
    message = low.diagnostics[0]
    assert "cavitation risk" in message and "non-physical" in message
    assert "ChamberModel(precharge_pressure=" in message
    lowest = float(re.search(r"fell to (-?[0-9.]+) bar", message).group(1))
    assert -7.0 < lowest < -5.0  # 2 bar minus about half of the 19 bar drop at 1 m/s
    needed = _suggested_precharge(message)
    assert 8e5 < needed < 10e5
    enough = sa.simulate(car, linear_hydraulic(precharge_pressure=needed), sa.control.Passive(),
                         road, duration=1.5, dt=DT)
    assert enough.diagnostics == []
    default = sa.simulate(car, linear_hydraulic(), sa.control.Passive(), road, duration=1.5,
                          dt=DT)
    assert default.diagnostics == []  # 25 bar is plenty


def test_strict_mode_raises_on_a_cavitation_risk(car):
    with pytest.raises(sa.SimulationError, match="cavitation risk"):
        sa.simulate(car, linear_hydraulic(precharge_pressure=2e5), sa.control.Passive(),
                    sa.roads.Step(height=0.02), duration=1.5, dt=DT, strict=True)


def test_entrained_air_keeps_the_pressure_physical_but_still_flags_the_risk(car):
    road = sa.roads.Step(height=0.02)
    time = np.arange(1501) * DT
    damper = linear_hydraulic(precharge_pressure=2e5, air_fraction=1e-4)
    run = compressible.run_single(car, damper, sa.control.Passive(), road, time)
    assert 0.0 < run.lowest_pressure < 1e4  # the air expands: the pressure stays above vacuum
    assert len(run.messages) == 1 and "cavitation risk" in run.messages[0]
    assert "non-physical" not in run.messages[0]
    needed = _suggested_precharge(run.messages[0])
    damper = linear_hydraulic(precharge_pressure=needed, air_fraction=1e-4)
    assert compressible.run_single(car, damper, sa.control.Passive(), road, time).messages == []


def test_running_past_the_end_of_the_stroke_is_an_error_naming_the_chamber_volume(car):
    with pytest.raises(sa.SimulationError, match=r"chamber_volume"):
        sa.simulate(car, linear_hydraulic(), sa.control.Passive(), sa.roads.Chirp(),
                    duration=CHIRP_DURATION, dt=DT)


# ---------------------------------------------------------------- signals and controllers


def test_ideal_valve_opening_jumps_with_the_demand(car):
    damper = sa.dampers.Hydraulic(critical_flow_number=1e6, time_constant=0.0,
                                  chambers=ChamberModel())
    result = sa.simulate(car, damper, sa.control.SignSwitching(), sa.roads.Step(height=0.02),
                         duration=1.0, dt=DT)
    demand = result["damping_demand"][0]
    assert 0 < np.sum(demand == 0.0) < demand.size  # it does switch
    np.testing.assert_array_equal(result["valve_opening"][0], 1.0 - demand)
    np.testing.assert_allclose(
        result["damping_coefficient"][0],
        damper.equivalent_coefficient(result["suspension_velocity"][0],
                                      result["valve_opening"][0]), rtol=1e-12)


def test_lagged_valve_opening_moves_continuously(car):
    damper = linear_hydraulic()  # time_constant 5 ms
    result = sa.simulate(car, damper, sa.control.SignSwitching(), sa.roads.Step(height=0.02),
                         duration=1.0, dt=DT)
    opening = result["valve_opening"][0]
    assert 0.0 < np.min(opening) < 0.5 < np.max(opening) <= 1.0
    # first-order lag: it never moves faster than 1 / time_constant
    assert np.max(np.abs(np.diff(opening))) / DT < 1.0 / damper.time_constant


def test_a_sampled_controller_holds_its_demand_between_samples(car):
    controller = sa.control.SignSwitching(period=0.01)
    road = sa.roads.Step(height=0.02)
    stiff = sa.simulate(car, linear_hydraulic(liquid_bulk_modulus=1.5e11), controller, road,
                        duration=1.5, dt=DT)
    reference = sa.simulate(car, linear_hydraulic(compressible=False), controller, road,
                            duration=1.5, dt=DT, method="reference")
    demand = stiff["damping_demand"][0]
    changes = np.flatnonzero(np.diff(demand)) + 1
    assert changes.size > 2
    np.testing.assert_array_equal(changes % 10, 0)  # only at multiples of the period
    np.testing.assert_array_equal(demand, reference["damping_demand"][0])
    assert acceleration_metrics(stiff) == pytest.approx(acceleration_metrics(reference),
                                                        rel=1e-3)
