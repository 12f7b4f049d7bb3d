"""Cars with several corners (``cars.HalfCar``, ``cars.FullCar``) in the engine: the plan of a
run and its two back-ends, the compiled batch kernel (``_vehicle_template``) and the
reference solver (scipy ``solve_ivp`` per case, with the same sampled controller).

A corner is planned as the quarter car it would be alone (``batch.plan`` on the corner's
``equivalent_quarter_car``, its damper, its law and the road of its track): so every check of
a component, its parameter vectors, the controller's timing, the summary metrics and the
comfort filter are those of the quarter car, written once. The car adds the body (its masses,
the kinematics of its corners and its seat), the wheelbase delay of the rear wheels' roads
and the body's comfort metrics, ``BODY_METRICS``.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from scipy.integrate import solve_ivp

from .. import metrics as iso2631
from ..control.base import Controller
from ..control.sensing import is_exact
from ..dampers import Damper, Hydraulic
from ..exceptions import ParameterError
from ..roads.base import Road
from ..signals import SIGNAL_INDEX, evaluate, metrics_of_histories
from . import batch as batching
from . import build
from .fast import lane_cases
from .kernel import N_FLAGS, pad_sections
from .segments import law_over_samples

BODY_METRICS: dict[str, tuple[str, str]] = {
    "seat_acceleration_rms": ("m/s^2", "RMS vertical acceleration at the seat"),
    "seat_acceleration_peak": ("m/s^2", "peak |vertical acceleration| at the seat"),
    "pitch_acceleration_rms": ("rad/s^2", "RMS pitch acceleration of the body"),
    "roll_acceleration_rms": ("rad/s^2", "RMS roll acceleration of the body"),
    "weighted_seat_acceleration_rms": (
        "m/s^2", "ISO 2631-1 a_w of the vertical seat acceleration (the comfort weighting)"),
    "weighted_seat_acceleration_vdv": (
        "m/s^1.75", "ISO 2631-1 vibration dose value of the weighted seat acceleration"),
    "weighted_pitch_acceleration_rms": (
        "rad/s^2", "ISO 2631-1 a_w of the pitch acceleration (We weighting)"),
    "weighted_roll_acceleration_rms": (
        "rad/s^2", "ISO 2631-1 a_w of the roll acceleration (We weighting)"),
}
"""The body's summary metrics, in the order the kernel streams them (each over the summary's
window, after the warm-up)."""
TOTAL_VALUE = "vibration_total_value"
TOTAL_VALUE_ENTRY = ("m/s^2", "ISO 2631-1 vibration total value at the seat, sqrt((a_w,z)^2 + "
                              "(k_pitch a_w,pitch)^2 + (k_roll a_w,roll)^2) (Eq. 9, comfort "
                              "factors of metrics.COMFORT_FACTORS)")
ROTATIONAL_WEIGHTING = "We"
"""The ISO 2631-1 weighting of the body's rotations (pitch, roll) for comfort."""
STEP_LIMIT_RK4 = 2.5
"""Largest |lambda| dt of the car's fastest mode that RK4 is run at (as the quarter car's)."""


def body_signal_names(car) -> tuple[str, ...]:
    """Names of the body's histories: each body coordinate, its rate and its acceleration, then
    the seat's vertical acceleration."""
    names = []
    for coordinate in car.body_coordinates:
        names += [coordinate, f"{coordinate}_velocity", f"{coordinate}_acceleration"]
    return (*names, "seat_acceleration")


def body_signal_units(car) -> dict[str, str]:
    """{body signal: unit}."""
    units = {}
    for coordinate, unit in zip(car.body_coordinates, car.body_units):
        units.update({coordinate: unit, f"{coordinate}_velocity": f"{unit}/s",
                      f"{coordinate}_acceleration": f"{unit}/s^2"})
    return {**units, "seat_acceleration": "m/s^2"}


def body_metric_names(car, weighted: bool) -> tuple[str, ...]:
    """The body metrics a run of ``car`` reports: roll only for a car that rolls, the weighted
    ones and the total value only with a comfort weighting."""
    names = [name for name in BODY_METRICS
             if ("roll" not in name or "roll" in car.body_coordinates)
             and (weighted or not name.startswith("weighted"))]
    return (*names, TOTAL_VALUE) if weighted else tuple(names)


@dataclasses.dataclass(frozen=True)
class VehiclePlan:
    """Everything the back-ends need for a batch of a car with several corners.

    car : the car; tracks : the roads.Tracks; corners : one quarter-car ``batch.RunPlan`` per
        corner (its components and checks)
    shape : the batch's shape; time [s], dt [s], warm_steps, period_steps, delay_steps, keep,
        metrics : as ``batch.RunPlan`` (the same for every corner)
    per-case arrays, the corner on the second axis: car_values (n, NC, 5), law_parameters,
        control, damper_parameters, levels, time_constant, static_load [N], table_of;
        tables (n_tables, r, c); road_z, road_v (n_roads, n_samples) [m, m/s] and road_of
        (n, NC): the samples of each wheel's road, its wheelbase delay included
    delays : (n, NC) each wheel's delay behind the front axle [s]
    preview_of, preview_available : (n, NC) the row of road_v each corner's law previews and
        1 where it has a preview (a rear corner, for a law with a ``preview_time``), else 0
    sos, sos_rotation : the comfort weighting of the vertical and the rotational
        accelerations at 1/dt (no rows without a comfort weighting)
    coords : the swept parameters per case ("component.field", or "corner.component.field"
        where the corners differ)
    """

    car: object
    tracks: object
    corners: tuple
    shape: tuple
    time: np.ndarray
    dt: float
    warm_steps: int
    period_steps: int
    delay_steps: int
    keep: tuple
    metrics: tuple
    car_values: np.ndarray
    law_parameters: np.ndarray
    control: np.ndarray
    damper_parameters: np.ndarray
    levels: np.ndarray
    time_constant: np.ndarray
    static_load: np.ndarray
    tables: np.ndarray
    table_of: np.ndarray
    road_z: np.ndarray
    road_v: np.ndarray
    road_of: np.ndarray
    delays: np.ndarray
    preview_of: np.ndarray
    preview_available: np.ndarray
    sos: np.ndarray
    sos_rotation: np.ndarray
    coords: dict
    diagnostics: tuple = ()

    @property
    def n_cases(self) -> int:
        return int(np.prod(self.shape, dtype=np.int64))

    @property
    def on_off(self) -> bool:
        return self.corners[0].on_off


def per_corner(car, name, value, kind, example):
    """``value`` for every corner of ``car``, in corner order: one ``kind`` for all corners, or
    a dict {corner name: one} (a full car also takes "front" and "rear" for both corners of
    an axle); every corner of one class (the kernel is compiled for one law and one damper)."""
    names = car.corner_names
    if isinstance(value, dict):
        given = {}
        for key, item in value.items():
            matches = [c for c in names if c == key or c.startswith(f"{key}_")]
            if not matches:
                raise ParameterError(
                    f"simulate: `{name}` names the corner {key!r}, which the "
                    f"{type(car).__name__} has not; its corners are {', '.join(names)}")
            for corner in matches:
                if corner in given:
                    raise ParameterError(f"simulate: `{name}` gives the corner {corner!r} twice")
                given[corner] = item
        missing = [c for c in names if c not in given]
        if missing:
            raise ParameterError(
                f"simulate: `{name}` gives no {kind.__name__} for the corner(s) "
                f"{', '.join(missing)}; give one for every corner, or one for all")
        values = tuple(given[c] for c in names)
    else:
        values = (value,) * len(names)
    for corner, item in zip(names, values):
        if not isinstance(item, kind):
            raise ParameterError(
                f"simulate: `{name}` for the corner {corner!r} is {item!r}, not a "
                f"{kind.__name__}; give e.g. {example}")
    classes = {type(item) for item in values}
    if len(classes) > 1:
        listed = ", ".join(sorted(c.__name__ for c in classes))
        raise ParameterError(
            f"simulate: `{name}` mixes the classes {listed} over the corners; every corner "
            "takes the same class (its parameters may differ)")
    return values


def _tracks(road):
    from ..roads.tracks import Tracks

    if isinstance(road, Tracks):
        return road
    if isinstance(road, Road):
        return Tracks(road)
    raise ParameterError(
        f"simulate: `road`={road!r} is neither a Road nor a roads.Tracks; give e.g. "
        "sa.roads.Tracks(sa.roads.Bump(), speed=10.0)")


def _expand(values, shape, full):
    """Per-case ``values`` (prod(shape), ...) of a corner's batch broadcast to the car's batch
    ``full``: (prod(full), ...)."""
    tail = values.shape[1:]
    grid = np.broadcast_to(values.reshape(tuple(shape) + tail), tuple(full) + tail)
    return grid.reshape((-1,) + tail)


def _delay_factors(car):
    """Distance of each corner's axle behind the front axle [m]."""
    return car.axle_delays(1.0)


def _duration(tracks, car, duration, dt):
    """The run's duration: as given, or the left track's natural duration plus the rear
    wheels' delay (so that every wheel drives the whole road)."""
    if duration is not None:
        return duration
    road = tracks.track("left")
    if road.natural_duration is None or np.ndim(road.natural_duration) > 0:
        return duration  # batch.time_grid explains what to give
    speed = tracks.speed if tracks.speed is not None else getattr(road, "speed", None)
    if speed is None:
        tracks.travel_speed(road)  # the error naming what to give
    base = float(batching.time_grid(road, None, dt)[1][-1])
    extra = float(np.max(_delay_factors(car)) / np.min(speed))
    return round((base + extra) / dt) * dt


def plan(car, damper, controller, road, *, duration, dt, signals, integrator, initial_state,
         comfort_weighting, summary=None, warm_up=0.0) -> VehiclePlan:
    """Check a run of a car with several corners and prepare its arrays (``VehiclePlan``)."""
    if integrator not in ("auto", "rk4"):
        raise ParameterError(
            f"simulate: `integrator`={integrator!r} is not available for a "
            f"{type(car).__name__}: its corners switch independently, so it runs with "
            '"rk4" (or "auto")')
    if initial_state is not None:
        raise ParameterError(
            f"simulate: `initial_state`={initial_state!r}: a {type(car).__name__} starts at "
            "rest (static equilibrium) in this version; give initial_state=None and a "
            "warm_up to leave the start out of the summary")
    dampers = per_corner(car, "damper", damper, Damper, "sa.dampers.Linear(1500.0)")
    laws = per_corner(car, "controller", controller, Controller, "sa.control.Passive()")
    for corner, item in zip(car.corner_names, dampers):
        if isinstance(item, Hydraulic) and item.chambers is not None:
            raise ParameterError(
                f"simulate: the damper of the corner {corner!r} has compressible chambers, "
                f"which run one quarter car at a time; a {type(car).__name__} takes "
                "Hydraulic(chambers=None)")
    tracks = _tracks(road)
    positions = car.corner_positions()
    quarter_cars = car.equivalent_quarter_cars()
    duration = _duration(tracks, car, duration, dt)
    corners = []
    for j, corner in enumerate(car.corner_names):
        corner_road = tracks.track("left" if positions[j, 1] >= 0.0 else "right")
        try:
            corner_plan = batching.plan(
                quarter_cars[j], dampers[j], laws[j], corner_road, duration=duration, dt=dt,
                signals=signals, integrator="rk4", initial_state=None,
                comfort_weighting=comfort_weighting, summary=summary, warm_up=warm_up,
                body=(type(car).__name__, car.body_coordinates))
        except ParameterError as error:
            raise ParameterError(f"{error} (corner {corner!r})") from None
        if not is_exact(corner_plan.sensing):
            raise ParameterError(
                f"simulate: the controller of the corner {corner!r} has production sensing; a "
                f"{type(car).__name__} runs with ideal sensing (Sensing()) in this version")
        corners.append(corner_plan)
    shapes = [p.batch.shape for p in corners]
    try:
        shape = np.broadcast_shapes(*shapes)
    except ValueError:
        raise ParameterError(
            "simulate: the array parameters of the corners' components have the shapes "
            f"{', '.join(f'{n} {s}' for n, s in zip(car.corner_names, shapes))}, which do "
            "not broadcast together; give arrays of one shape (or scalars)") from None
    first = corners[0]

    def stacked(name):
        return np.ascontiguousarray(np.stack(
            [_expand(getattr(p, name), p.batch.shape, shape) for p in corners], axis=1))
    table_rows = max(p.tables.shape[1] for p in corners)
    table_columns = max(p.tables.shape[2] for p in corners)
    tables, table_of, offset = [], [], 0
    for p in corners:
        padded = np.zeros((p.tables.shape[0], table_rows, table_columns))
        padded[:, :p.tables.shape[1], :p.tables.shape[2]] = p.tables
        tables.append(padded)
        table_of.append(_expand(p.table_of_case, p.batch.shape, shape) + offset)
        offset += p.tables.shape[0]
    road_z, road_v, road_of, delays, preview_of, preview_available = _wheel_roads(
        car, tracks, corners, shape)
    _check_car_step(car, dampers, first.dt)
    law_width = max(p.law_parameters.shape[1] for p in corners)
    sos = first.sos
    sos_rotation = (batching.comfort_filter(ROTATIONAL_WEIGHTING, first.dt)
                    if sos.shape[0] else np.zeros((0, 6)))
    return VehiclePlan(
        car=car, tracks=tracks, corners=tuple(corners), shape=tuple(shape), time=first.time,
        dt=first.dt, warm_steps=first.warm_steps, period_steps=first.period_steps,
        delay_steps=first.delay_steps, keep=first.keep, metrics=first.metrics,
        car_values=stacked("car_values"),
        law_parameters=np.ascontiguousarray(np.stack(
            [_expand(np.pad(p.law_parameters,
                            ((0, 0), (0, law_width - p.law_parameters.shape[1]))),
                     p.batch.shape, shape) for p in corners], axis=1)),
        control=stacked("control"), damper_parameters=stacked("damper_parameters"),
        levels=stacked("levels"), time_constant=stacked("time_constant"),
        static_load=stacked("static_load"), tables=np.ascontiguousarray(np.concatenate(tables)),
        table_of=np.ascontiguousarray(np.stack(table_of, axis=1)), road_z=road_z,
        road_v=road_v, road_of=road_of, delays=delays, preview_of=preview_of,
        preview_available=preview_available, sos=sos, sos_rotation=sos_rotation,
        coords=_coords(car, corners, shape),
        diagnostics=tuple(dict.fromkeys(d for p in corners for d in p.diagnostics)))


def _wheel_roads(car, tracks, corners, shape):
    """(road_z, road_v, road_of (n, NC), delays (n, NC), preview_of (n, NC), preview_available
    (n, NC)) of every wheel: each distinct road of a corner's batch sampled on the time grid
    behind its wheelbase delay, samples shared by the corners of one track and axle; and the
    road a rear corner's law previews (``preview_time`` s ahead of its wheel, as the front
    wheel of its track met it), a row of zeros where a corner has no preview."""
    from ..roads.tracks import delayed_samples

    factors = _delay_factors(car)
    samples, index = [], {}

    def row(key, evaluate):
        if key not in index:
            index[key] = len(samples)
            samples.append(evaluate())
        return index[key]
    columns = {"road_of": [], "delays": [], "preview_of": [], "preview_available": []}
    for j, p in enumerate(corners):
        variants, of_case = p.batch.distinct({"road": p.road})
        preview = _preview_time(p.controller, car.corner_names[j])
        rows, lags, previews, available = [], [], [], []
        for (variant,) in variants:
            delay = float(factors[j] / tracks.travel_speed(variant)) if factors[j] else 0.0
            name = repr(variant) if len(variants) < 64 else id(variant)
            rows.append(row((id(p.road), name, delay),
                            lambda: delayed_samples(variant, p.time, delay)))
            lags.append(delay)
            if preview is not None and factors[j] > 0.0:
                if preview > delay:
                    raise ParameterError(
                        f"simulate: the {type(p.controller).__name__} law of the corner "
                        f"{car.corner_names[j]!r} previews `preview_time`={preview} s ahead, "
                        f"more than the wheelbase delay {delay:.4g} s at "
                        f"{tracks.travel_speed(variant):g} m/s: the front wheel has not met "
                        f"that road yet; give preview_time <= {delay:.4g} s")
                previews.append(row((id(p.road), name, delay - preview),
                                    lambda: delayed_samples(variant, p.time, delay - preview)))
                available.append(1.0)
            else:
                previews.append(row("none", lambda: (np.zeros(p.time.size),
                                                     np.zeros(p.time.size))))
                available.append(0.0)
        for key, values in (("road_of", np.asarray(rows, np.int64)), ("delays", lags),
                            ("preview_of", np.asarray(previews, np.int64)),
                            ("preview_available", available)):
            columns[key].append(_expand(np.asarray(values)[of_case], p.batch.shape, shape))
    road_z = np.ascontiguousarray(np.array([z for z, _ in samples]))
    road_v = np.ascontiguousarray(np.array([v for _, v in samples]))
    stacked = {key: np.ascontiguousarray(np.stack(values, axis=1))
               for key, values in columns.items()}
    return (road_z, road_v, stacked["road_of"], stacked["delays"], stacked["preview_of"],
            stacked["preview_available"].astype(float))


def _preview_time(controller, corner):
    """The law's ``preview_time`` [s] (None for a law without preview), one scalar."""
    value = getattr(controller, "preview_time", None)
    if value is not None and np.ndim(value) > 0:
        raise ParameterError(
            f"simulate: the law of the corner {corner!r} has an array `preview_time`; give one "
            "preview time [s] per run")
    return None if value is None else float(value)


def _check_car_step(car, dampers, dt):
    """Refuse a step too large for the car's fastest mode with every damper at its firmest
    (|lambda| dt <= STEP_LIMIT_RK4, as the quarter car's RK4)."""
    firm = np.array([float(np.max(d.coefficient_range()[1])) for d in dampers])
    eigenvalues = np.linalg.eigvals(car.state_matrix(firm))
    fastest = float(np.max(np.abs(eigenvalues)))
    if fastest * dt > STEP_LIMIT_RK4:
        raise ParameterError(
            f"simulate: `dt`={dt} s is too large for the {type(car).__name__}'s fastest mode "
            f"(|lambda| = {fastest:.4g} 1/s with the dampers at their firmest): RK4 needs "
            f"|lambda| dt <= {STEP_LIMIT_RK4}; use dt <= {STEP_LIMIT_RK4 / fastest:.3g} s")


def _coords(car, corners, shape):
    """The swept parameters per case: "component.field" when every corner that sweeps it
    sweeps the same values, else prefixed with the corner's name."""
    found = {}
    for corner, p in zip(car.corner_names, corners):
        for name in p.batch.swept:
            if name.startswith("car."):
                continue
            found.setdefault(name, []).append(
                (corner, _expand(p.batch.values[name][:, None], p.batch.shape, shape)[:, 0]))
    coords = {}
    for name, entries in found.items():
        if len(entries) == len(corners) and all(np.array_equal(entries[0][1], v)
                                                for _, v in entries):
            coords[name] = entries[0][1]
        else:
            coords.update({f"{corner}.{name}": values for corner, values in entries})
    return coords


def prepare(plan: VehiclePlan, block: int = build.BLOCK, load=build.compiled):
    """(the compiled kernel, its arguments, (histories, body histories, summary, body summary,
    flags) outputs) of the batch."""
    car = plan.car
    n, n_corners, n_body = plan.n_cases, len(car.corner_names), len(car.body_coordinates)
    samples = plan.time.size
    kept = len(plan.keep)
    outputs = (np.empty((kept, n, n_corners, samples)),
               np.empty((len(body_signal_names(car)), n if kept else 0, samples if kept else 0)),
               np.empty((n, n_corners, len(plan.metrics))), np.empty((n, len(BODY_METRICS))),
               np.zeros((n, n_corners, N_FLAGS), dtype=np.int64))
    first = plan.corners[0]
    on_off = build.kernel_on_off(type(first.controller), plan.on_off)
    laws = build.law_vector(type(first.controller), on_off, plan.law_parameters)
    kernel = build.vehicle_kernel(type(first.controller), on_off, type(first.damper),
                                  plan.metrics, laws.shape[2], plan.damper_parameters.shape[2],
                                  n_body, n_corners, block)
    _, group = batching.unique_rows([plan.table_of[:, j] for j in range(n_corners)])
    arguments = (1.0 / car.body_masses(), np.ascontiguousarray(car.kinematics()),
                 np.ascontiguousarray(car.seat_kinematics()), plan.car_values,
                 laws, plan.control,
                 np.array([plan.period_steps, plan.delay_steps], dtype=np.int64),
                 plan.damper_parameters, plan.tables, plan.table_of, plan.levels,
                 plan.time_constant, plan.road_z, plan.road_v, plan.road_of,
                 plan.preview_of, plan.preview_available, batching.keep_indices(plan.keep),
                 *outputs,
                 pad_sections(plan.sos), pad_sections(plan.sos_rotation), plan.static_load,
                 plan.dt, plan.warm_steps, *lane_cases(group, block))
    return load(kernel, arguments), arguments, outputs


def run(plan: VehiclePlan, block: int = build.BLOCK):
    """(histories (n_keep, n, NC, n_samples), body histories (n_body_signals, n, n_samples),
    summary (n, NC, n_metrics), body summary (n, n_body_metrics of ``body_metric_names``),
    flags (n, NC, N_FLAGS)) of the batch from the compiled kernel."""
    kernel, arguments, (histories, body_histories, summary, body, flags) = prepare(plan, block)
    kernel(*arguments)
    return histories, body_histories, summary, _body_summary(plan, body), flags


def _body_summary(plan, streamed):
    """The body metrics ``body_metric_names`` from the kernel's streamed ones (n, 8): the
    total value from the weighted ones (``metrics.vibration_total_value``)."""
    names = body_metric_names(plan.car, plan.sos.shape[0] > 0)
    order = list(BODY_METRICS)
    columns = {name: streamed[:, order.index(name)] for name in names if name in BODY_METRICS}
    if TOTAL_VALUE in names:
        axes = {"z": columns["weighted_seat_acceleration_rms"],
                "pitch": columns["weighted_pitch_acceleration_rms"]}
        if "weighted_roll_acceleration_rms" in columns:
            axes["roll"] = columns["weighted_roll_acceleration_rms"]
        columns[TOTAL_VALUE] = iso2631.vibration_total_value(axes)
    return np.column_stack([columns[name] for name in names])


def body_metrics_of_histories(plan: VehiclePlan, body_values, warm_steps):
    """The body's streamed metrics (8, in ``BODY_METRICS`` order) of one case from its body
    histories (n_body_signals, n_samples), as the kernel streams them: the weightings applied
    to the whole record, then windowed to the samples k >= warm_steps."""
    import scipy.signal

    names = body_signal_names(plan.car)
    seat = body_values[names.index("seat_acceleration")]
    pitch = body_values[names.index("pitch_acceleration")]
    roll = (body_values[names.index("roll_acceleration")] if "roll" in plan.car.body_coordinates
            else np.zeros_like(seat))

    def rms(x):
        return float(np.sqrt(np.mean(x[warm_steps:] ** 2)))

    def weighted(sos, x):
        return scipy.signal.sosfilt(sos, x) if sos.shape[0] else np.zeros_like(x)
    w_seat = weighted(plan.sos, seat)
    return np.array([rms(seat), float(np.max(np.abs(seat[warm_steps:]))), rms(pitch), rms(roll),
                     rms(w_seat), float(np.sum(w_seat[warm_steps:] ** 4) * plan.dt) ** 0.25,
                     rms(weighted(plan.sos_rotation, pitch)),
                     rms(weighted(plan.sos_rotation, roll))])


def run_reference(plan: VehiclePlan):
    """The outputs of ``run`` from the reference solver, one case at a time (slow)."""
    car = plan.car
    n, n_corners = plan.n_cases, len(car.corner_names)
    kept = [SIGNAL_INDEX[name] for name in plan.keep]
    histories = np.empty((len(kept), n, n_corners, plan.time.size))
    body_histories = np.empty((len(body_signal_names(car)), n, plan.time.size))
    summary = np.empty((n, n_corners, len(plan.metrics)))
    body = np.empty((n, len(BODY_METRICS)))
    for i in range(n):
        signals, body_values = reference_case(plan, i)
        for j in range(n_corners):
            histories[:, i, j] = signals[j][kept]
            summary[i, j] = metrics_of_histories(signals[j], plan.metrics, plan.sos,
                                                 plan.static_load[i, j], plan.dt,
                                                 plan.warm_steps)
        body_histories[:, i] = body_values
        body[i] = body_metrics_of_histories(plan, body_values, plan.warm_steps)
    return (histories, body_histories, summary, _body_summary(plan, body),
            np.zeros((n, n_corners, N_FLAGS), dtype=np.int64))


def _local_case(case, shape, local_shape):
    """The case of a corner's batch of shape ``local_shape`` that case ``case`` of the car's
    batch ``shape`` broadcasts from (numpy's rules: trailing axes align, size 1 repeats)."""
    if not local_shape:
        return 0
    index = np.unravel_index(case, shape)[len(shape) - len(local_shape):]
    return int(np.ravel_multi_index(tuple(i if size > 1 else 0
                                          for i, size in zip(index, local_shape)),
                                    local_shape))


def reference_case(plan: VehiclePlan, case: int):
    """Integrate one case with scipy ``solve_ivp`` (DOP853, rtol 1e-10, atol 1e-12) from one
    control sample to the next, the demands held between them as the kernel holds them, the
    roads from their exact functions behind their delays. Returns (the signals of every
    corner, (NC, len(SIGNALS), n_samples); the body's histories)."""
    from ..roads.tracks import delayed_breakpoints, delayed_samples
    from .reference import ATOL, RTOL, force_law
    from .segments import CaseControl

    car = plan.car
    nb, nc = len(car.body_coordinates), len(car.corner_names)
    inverse_body = 1.0 / car.body_masses()
    kinematics = car.kinematics()
    time = plan.time
    controls, roads, forces = [], [], []
    for j, p in enumerate(plan.corners):
        local = _local_case(case, plan.shape, p.batch.shape)
        controls.append(CaseControl(p, local))
        _, damper, _, road = p.case_components(local)
        roads.append((road, float(plan.delays[case, j])))
        forces.append((force_law(type(damper)), type(damper)))
    m2, k1, k2, c2 = (plan.car_values[case, :, j] for j in (1, 2, 3, 4))
    tau = plan.time_constant[case]

    def road_at(t):
        values = [delayed_samples(r, np.array([t]), d) for r, d in roads]
        return np.array([z[0] for z, _ in values]), np.array([v[0] for _, v in values])

    def mechanics(t, s):
        """(the state's accelerations: body (nb,), wheels (nc,), the points' (nc,), the
        suspension forces (nc,), damper forces (nc,)) at state s = [body, body rates, wheels,
        wheel rates, actuators]."""
        body, rates = s[:nb], s[nb:2 * nb]
        wheels, wheel_rates = s[2 * nb:2 * nb + nc], s[2 * nb + nc:2 * nb + 2 * nc]
        actuator = s[2 * nb + 2 * nc:]
        z, vz = road_at(t)
        x, vx = kinematics @ body, kinematics @ rates
        fd = np.array([forces[j][0](vx[j] - wheel_rates[j], actuator[j], controls[j].q,
                                    controls[j].table) for j in range(nc)])
        suspension = k1 * (wheels - x) + fd
        body_acc = (kinematics.T @ suspension) * inverse_body
        wheel_acc = (k2 * (z - wheels) + c2 * (vz - wheel_rates) - suspension) / m2
        return body_acc, wheel_acc, kinematics @ body_acc, suspension, fd

    def rhs(t, s, targets):
        body_acc, wheel_acc, *_ = mechanics(t, s)
        actuator = s[2 * nb + 2 * nc:]
        lag = np.where(tau > 0.0, (targets - actuator) / np.where(tau > 0.0, tau, 1.0), 0.0)
        return np.concatenate([s[nb:2 * nb], body_acc, s[2 * nb + nc:2 * nb + 2 * nc],
                               wheel_acc, lag])

    state = np.zeros(2 * nb + 2 * nc + nc)
    state[2 * nb + 2 * nc:] = [c.target(1.0) for c in controls]  # the first sample: firm
    breakpoints = sorted({b for r, d in roads for b in delayed_breakpoints(r, d)})
    n_samples = time.size
    states = np.empty((n_samples, state.size))
    demands = np.empty((n_samples, nc))
    held = np.zeros(nc)
    held_at = []  # the demands held after each sample, for the delay line
    for k in range(n_samples):
        t = float(time[k])
        if k % plan.period_steps == 0:
            body_acc, wheel_acc, point_acc, *_ = mechanics(t, state)
            z, _ = road_at(t)
            x, vx = kinematics @ state[:nb], kinematics @ state[nb:2 * nb]
            rates = np.zeros(5)
            rates[:nb] = state[nb:2 * nb]
            for j in range(nc):
                corner = (x[j], vx[j], state[2 * nb + j], state[2 * nb + nc + j])
                rates[3] = plan.road_v[plan.preview_of[case, j], k]
                rates[4] = plan.preview_available[case, j]
                held[j] = controls[j].sample(k, corner, z[j], (point_acc[j], wheel_acc[j]),
                                             rates)
        held_at.append(held.copy())
        acting = held_at[max(k - plan.delay_steps, 0)]
        demands[k] = acting
        targets = np.array([controls[j].target(acting[j]) for j in range(nc)])
        actuator = state[2 * nb + 2 * nc:]
        actuator[:] = targets if k == 0 else np.where(tau > 0.0, actuator, targets)
        states[k] = state
        if k == n_samples - 1:
            break
        stops = [t] + [b for b in breakpoints if t < b < float(time[k + 1])] + [float(time[k + 1])]
        for a, b in zip(stops[:-1], stops[1:]):
            solution = solve_ivp(rhs, (a, b), state, method="DOP853", rtol=RTOL, atol=ATOL,
                                 args=(targets,))
            state = solution.y[:, -1].copy()
    return _reference_signals(plan, case, states, demands, mechanics, road_at, forces,
                              controls)


def _reference_signals(plan, case, states, demands, mechanics, road_at, forces, controls):
    """Every corner's signals (NC, len(SIGNALS), n_samples) and the body's histories of the
    reference states (n_samples, n_states) sampled on the grid."""
    car = plan.car
    nb, nc = len(car.body_coordinates), len(car.corner_names)
    kinematics = car.kinematics()
    n = plan.time.size
    body_acc = np.empty((n, nb))
    point_acc, wheel_acc, fd = (np.empty((n, nc)) for _ in range(3))
    z, vz = np.empty((n, nc)), np.empty((n, nc))
    for k, t in enumerate(plan.time):
        body_acc[k], wheel_acc[k], point_acc[k], _, fd[k] = mechanics(float(t), states[k])
        z[k], vz[k] = road_at(float(t))
    x = states[:, :nb] @ kinematics.T
    vx = states[:, nb:2 * nb] @ kinematics.T
    y, vy = states[:, 2 * nb:2 * nb + nc], states[:, 2 * nb + nc:2 * nb + 2 * nc]
    actuator = states[:, 2 * nb + 2 * nc:]
    signals = []
    for j in range(nc):
        law, damper_class = forces[j]
        q, table = controls[j].q, controls[j].table
        velocity = vx[:, j] - vy[:, j]
        coefficient = law_over_samples(damper_class.coefficient_law, velocity, actuator[:, j],
                                       q, table)
        jerk = np.concatenate([[0.0], iso2631.jerk_sample(point_acc[1:, j], point_acc[:-1, j],
                                                          1.0 / plan.dt)])
        opening = (actuator[:, j] if getattr(damper_class, "actuator_is_opening", False)
                   else 0.0 * actuator[:, j])
        _, k1, k2, c2 = (plan.car_values[case, j, i] for i in (1, 2, 3, 4))
        signals.append(evaluate({
            "z": z[:, j], "vz": vz[:, j], "x": x[:, j], "vx": vx[:, j], "ax": point_acc[:, j],
            "y": y[:, j], "vy": vy[:, j], "ay": wheel_acc[:, j], "k1": k1, "k2": k2, "c2": c2,
            "fd": fd[:, j], "c": coefficient, "demand": demands[:, j], "jerk": jerk,
            "opening": opening}))
    body = []
    for b in range(nb):
        body += [states[:, b], states[:, nb + b], body_acc[:, b]]
    body.append(body_acc @ car.seat_kinematics())
    return signals, np.array(body)
