"""Measured road profiles (arrays, CSV, OpenCRG) and the profile spline shared with ISO8608.

A profile is a height-vs-distance series. The road under a tyre moving at constant ``speed``
is read through a C2 cubic spline (not-a-knot) of it: displacement(t) = s(x0 + speed t) and
velocity(t) = speed s'(x0 + speed t), the spline's exact derivative; time 0 is at x0, the first
sample.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from functools import cached_property
from typing import ClassVar

import numpy as np
from scipy.interpolate import CubicSpline

from .._validation import check_number
from ..exceptions import ParameterError
from .base import Road
from .profile_csv import read_profile_columns

LARGEST_MAGNITUDE = math.sqrt(np.finfo(float).max)
"""Largest road height [m] and tyre vertical velocity [m/s] a road may reach, 1.3e154: beyond
it their squares (in every RMS and PSD) overflow float64."""


class ProfileSpline:
    """C2 cubic spline through a profile, read by a tyre moving at constant speed.

    owner : str - road class the profile belongs to, for the messages [-]
    distance : ndarray - strictly increasing finite sample positions [m]
    height : ndarray - finite road heights at those positions [m]

    ``slope_bound`` bounds the spline's |slope| [-]; ParameterError if it or the spline's
    height exceeds LARGEST_MAGNITUDE (heights in a wrong unit, samples almost on top of each
    other).
    """

    def __init__(self, owner: str, distance: np.ndarray, height: np.ndarray):
        self.distance = distance
        self.height = height
        self._spline, self.slope_bound = _fit_spline(owner, distance, height)

    def position(self, owner: str, time, speed: float, remedy: str) -> np.ndarray:
        """Distance under the tyre, x0 + speed t [m], at ``time`` [s]; raises ParameterError,
        ending with ``remedy``, for a time outside the profile.

        owner : str - road class for the message [-]
        time : array_like - times from the first sample [s]
        speed : float - travel speed [m/s]
        remedy : str - the fix offered when the time is beyond the profile's end [-]
        """
        if np.ndim(speed):
            raise ParameterError(f"{owner}: `speed` is an array (a batch of roads): evaluate "
                                 "one case, e.g. dataclasses.replace(road, speed=25.0)")
        time = _times(owner, time)
        start, end = self.distance[0], self.distance[-1]
        last_time = (end - start) / speed
        slack = 1e-9 * last_time
        outside = ~((time >= -slack) & (time <= last_time + slack))
        if outside.any():
            bad = float(time.flat[int(np.flatnonzero(outside)[0])])
            if not math.isfinite(bad):
                raise ParameterError(f"{owner}: time {bad!r} s is not a finite number: give "
                                     "finite times [s]")
            raise ParameterError(
                f"{owner}: time {bad!r} s is outside the road profile, which covers 0 to "
                f"{last_time:.6g} s ({end - start:.6g} m at {speed:.6g} m/s): "
                + ("times start at 0 (the first sample)" if bad < 0 else remedy))
        return np.clip(start + speed * time, start, end)

    def displacement(self, owner: str, time, speed: float, remedy: str) -> np.ndarray:
        """Spline height at the tyre [m]; arguments as for ``position``."""
        return self._spline(self.position(owner, time, speed, remedy))

    def velocity(self, owner: str, time, speed: float, remedy: str) -> np.ndarray:
        """speed times the spline's exact slope at the tyre [m/s]; arguments as for
        ``position``."""
        return speed * self._spline(self.position(owner, time, speed, remedy), 1)


def _times(owner: str, time) -> np.ndarray:
    """``time`` as a float array [s]; ParameterError unless it holds real numbers (integers or
    floats, not booleans, complex numbers or strings)."""
    try:
        given = np.asarray(time)
    except ValueError:   # a ragged nesting of sequences
        given = np.asarray(None)
    if given.dtype.kind not in "iuf":
        raise ParameterError(f"{owner}: `time`={time!r} is not real numbers: give the times as "
                             "a float or an array of floats [s]")
    return given.astype(float, copy=False)


def _fit_spline(owner: str, distance: np.ndarray,
                height: np.ndarray) -> tuple[CubicSpline, float]:
    """(the not-a-knot cubic spline through the samples, a bound of its |slope| [-]);
    ParameterError if its height or slope would exceed LARGEST_MAGNITUDE (arguments as
    ``ProfileSpline``)."""
    with np.errstate(all="ignore"):
        try:
            spline = CubicSpline(distance, height, bc_type="not-a-knot")
        except ValueError:   # scipy refuses the end slopes it computed: they overflowed
            spline = None
        height_bound, slope_bound = (math.inf, math.inf) if spline is None else _bounds(spline)
    if height_bound <= LARGEST_MAGNITUDE and slope_bound <= LARGEST_MAGNITUDE:
        return spline, slope_bound
    raise ParameterError(
        f"{owner}: the spline through the profile reaches heights of ~{height_bound:.3g} m or "
        f"slopes of ~{slope_bound:.3g}, beyond {LARGEST_MAGNITUDE:.3g} where float64 "
        "overflows: check the units of `height` and `distance`, and that no two samples are "
        f"almost at the same distance (smallest step {np.min(np.diff(distance)):.3g} m)")


def _bounds(spline: CubicSpline) -> tuple[float, float]:
    """Upper bounds of the spline's |height| [m] and |slope| [-] over its knots' span, from its
    piecewise coefficients (NaN or inf if they overflowed)."""
    with np.errstate(all="ignore"):
        cubic, square, linear, constant = np.abs(spline.c)
        step = np.diff(spline.x)
        height = ((cubic * step + square) * step + linear) * step + constant
        slope = (3.0 * cubic * step + 2.0 * square) * step + linear
    return float(np.max(height)), float(np.max(slope))


def _profile_array(name: str, value) -> np.ndarray:
    """``value`` as a read-only 1-D float64 array of at least 4 finite samples [m];
    ParameterError naming ``name`` otherwise."""
    try:
        given = np.asarray(value)
    except ValueError:   # a ragged nesting of sequences
        given = np.asarray(None)
    if given.dtype.kind == "c":
        raise ParameterError(f"Measured: `{name}` is complex: a road profile is real; give its "
                             "real part (np.real) if the imaginary part is noise, or the "
                             "profile it stands for [m]")
    if given.dtype.kind not in "iuf":
        raise ParameterError(f"Measured: `{name}` holds {given.dtype.name} values, not real "
                             "numbers: give a 1-D array of floats [m]")
    array = given.astype(float)
    if array.ndim != 1 or array.size < 4:
        raise ParameterError(f"Measured: `{name}` has shape {array.shape}: give a 1-D array of "
                             "at least 4 samples [m]")
    bad = np.flatnonzero(~np.isfinite(array))
    if bad.size:
        raise ParameterError(f"Measured: `{name}`[{bad[0]}]={float(array[bad[0]])!r} is not "
                             "finite: remove or repair that sample")
    array.setflags(write=False)
    return array


def _check_span(distance: np.ndarray, speed) -> None:
    """ParameterError unless the profile's length [m] and its duration at every ``speed``
    [m/s] are finite in float64."""
    with np.errstate(over="ignore"):
        span = distance[-1] - distance[0]
        duration = span / np.min(speed)
    if not np.isfinite(span):
        raise ParameterError(f"Measured: `distance` runs from {float(distance[0])!r} to "
                             f"{float(distance[-1])!r} m, a length beyond float64: check its "
                             "unit")
    if not np.isfinite(duration):
        raise ParameterError(f"Measured: `speed`={float(np.min(speed))!r} m/s makes the "
                             f"{span:.6g} m profile last longer than float64 holds: give the "
                             "speed in m/s")


@dataclass(frozen=True, eq=False)
class Measured(Road):
    """A measured road profile driven over at constant speed.

    distance : array_like - strictly increasing sample positions, at least 4 [m]
    height : array_like - road heights at those positions, positive up [m]
    speed : float - travel speed; may be an array (batch) [m/s]

    Time 0 is the first sample; ``natural_duration`` = (distance[-1] - distance[0]) / speed.
    Heights between samples come from a C2 cubic spline, velocity is speed times its exact
    slope. Build from files with ``Measured.from_csv`` and ``Measured.from_crg``.

    Two profiles compare by identity (arrays have no single truth value): ``eq=False`` alone
    would inherit the field-less comparison of ``Road``, under which every two profiles are
    equal.
    """

    __eq__ = object.__eq__
    __hash__ = object.__hash__

    distance: np.ndarray
    height: np.ndarray
    speed: float = 25.0

    batch_fields: ClassVar[tuple[str, ...]] = ("speed",)

    def __post_init__(self):
        distance = _profile_array("distance", self.distance)
        height = _profile_array("height", self.height)
        if height.shape != distance.shape:
            raise ParameterError(f"Measured: `distance` has {distance.size} samples but `height` "
                                 f"{height.size}: give one height per distance")
        with np.errstate(over="ignore"):
            steps = np.diff(distance)
        if np.any(steps <= 0):
            i = int(np.flatnonzero(steps <= 0)[0]) + 1
            raise ParameterError(
                f"Measured: `distance`[{i}]={float(distance[i])!r} m is not greater than "
                f"`distance`[{i - 1}]={float(distance[i - 1])!r} m: distance must increase "
                "strictly; sort the samples and remove duplicates")
        speed = check_number("Measured", "speed", self.speed, "positive", kind="speed")
        _check_span(distance, speed)
        object.__setattr__(self, "distance", distance)
        object.__setattr__(self, "height", height)
        object.__setattr__(self, "speed", speed)
        top_speed = float(np.max(speed))
        velocity_bound = top_speed * self._profile.slope_bound   # builds the spline now
        if not velocity_bound <= LARGEST_MAGNITUDE:
            raise ParameterError(
                f"Measured: `speed`={top_speed!r} m/s drives the profile at vertical velocities "
                f"up to ~{velocity_bound:.3g} m/s, beyond {LARGEST_MAGNITUDE:.3g} where float64 "
                "overflows: give the speed in m/s and the profile in m")

    @property
    def max_frequency(self):
        """Nyquist frequency of the profile's finest sampling at the speed [Hz]."""
        return np.asarray(self.speed) / (2.0 * np.min(np.diff(self.distance)))

    @property
    def natural_duration(self):
        return (self.distance[-1] - self.distance[0]) / self.speed

    @cached_property
    def _profile(self) -> ProfileSpline:
        return ProfileSpline("Measured", self.distance, self.height)

    def _remedy(self) -> str:
        return (f"use a longer profile or a simulation duration <= "
                f"{float(np.min(self.natural_duration)):.6g} s")

    def displacement(self, time):
        return self._profile.displacement("Measured", time, self.speed, self._remedy())

    def velocity(self, time):
        return self._profile.velocity("Measured", time, self.speed, self._remedy())

    @classmethod
    def from_csv(cls, path, speed, distance_unit=None, height_unit=None, max_gap_ratio=10.0,
                 delimiter=None, encoding="utf-8-sig", distance_column=None, height_column=None):
        """Read a profile (distance and height columns) from a delimited text file, as
        instruments and spreadsheets write it (see ``semiactive.roads.profile_csv``).

        The header line, if any, names the columns with their units in any of the usual forms:
        ``distance [m], height [mm]``, ``Distance (m); Elevation (mm)``, ``distance_m	height_m``
        (mm, cm, m and km); the columns are found by name (distance, station, chainage or x;
        height, elevation, z or profile; any case) or picked by ``distance_column`` and
        ``height_column``, and other columns are ignored. The delimiter (tab, ``;``, ``,`` or
        spaces) is detected unless given. Lines starting with ``#`` are comments; CR LF and CR
        line ends and a UTF-8 byte-order mark are read as such. Every bad line (wrong column
        count, empty or non-numeric field, NaN, distance not increasing, a gap wider than
        ``max_gap_ratio`` median spacings, a blank line before the data ends, a byte that is
        not text in ``encoding``) is named in the ParameterError, with the file; so is a file
        that is missing, a directory or unreadable.

        path : str or PathLike - the file [-]
        speed : float - travel speed [m/s]
        distance_unit : str or None - unit of the distance column when the header gives none;
            must agree with the header if both are given [-]
        height_unit : str or None - unit of the height column, as ``distance_unit`` [-]
        max_gap_ratio : float or None - largest step allowed, in median steps; None accepts
            any gap [-]
        delimiter : str or None - column separator; None detects it [-]
        encoding : str - text encoding of the file; the default reads UTF-8, with or without
            a byte-order mark [-]
        distance_column, height_column : int, str or None - the column by position (0-based)
            or by header name; None finds it by name, or takes the first and second columns
            of a file of two [-]
        """
        owner = "Measured.from_csv"
        speed = check_number(owner, "speed", speed, "positive", kind="speed")
        if max_gap_ratio is not None:
            max_gap_ratio = check_number(owner, "max_gap_ratio", max_gap_ratio, "positive")
            if np.ndim(max_gap_ratio):
                raise ParameterError(f"{owner}: `max_gap_ratio` must be one number, not an "
                                     "array: e.g. 10.0, or None to accept any gap")
        encoding = _check_encoding(owner, encoding)
        where, data = _read_file(owner, path)
        distance, height = read_profile_columns(
            where, _decode(where, data, encoding), delimiter, distance_unit, height_unit,
            distance_column, height_column, max_gap_ratio)
        return _from_file(cls, where, distance, height, speed)

    @classmethod
    def from_crg(cls, path, speed, lateral_offset=0.0):
        """Read the longitudinal profile of an OpenCRG road file (with pycrg).

        Heights are OpenCRG's evaluated elevations (reference line elevation, slope and
        banking included) at every cross section u along the reference line, at the lateral
        position ``lateral_offset``; distance is u. The file's modifiers are applied; a file
        without a $ROAD_CRG_MODS section gets OpenCRG's defaults, which shift the surface to
        z = 0 at the start of the reference line (a constant offset).

        path : str or PathLike - the .crg file [-]
        speed : float - travel speed [m/s]
        lateral_offset : float - v, lateral position of the wheel track, positive left [m]
        """
        owner = "Measured.from_crg"
        try:
            import pycrg
        except ImportError:
            raise ParameterError(f"{owner} needs pycrg: pip install 'semiactive[crg]'") from None
        speed = check_number(owner, "speed", speed, "positive", kind="speed")
        lateral_offset = check_number(owner, "lateral_offset", lateral_offset, "finite", "m")
        if np.ndim(lateral_offset):
            raise ParameterError(f"{owner}: `lateral_offset` must be one number [m], not an "
                                 "array: read one wheel track at a time")
        fspath, where = _file_path(owner, path)
        invalid = f"{owner}: {where} is not a valid OpenCRG file"
        try:
            reason = _crg_reference_line_error(pycrg.read_header(fspath).road)
            if reason:   # OpenCRG's loader would crash the process on this file
                raise ParameterError(f"{invalid}: in $ROAD_CRG, {reason}: correct the header")
            with pycrg.DataSet.open(fspath) as dataset:
                v_min, v_max = dataset.v_range()
                u = dataset.grid().u
                height = dataset.create_contact_point().uv_to_z_many(u, lateral_offset)
        except OSError as error:
            raise _file_error(owner, where, error) from None
        except pycrg.OpenCRGError as error:
            raise ParameterError(f"{invalid}: {error}") from None
        if not v_min <= v_max:
            raise ParameterError(f"{invalid}: its lateral range v runs from {v_min!r} to "
                                 f"{v_max!r} m: correct the long section positions")
        if not v_min <= lateral_offset <= v_max:
            raise ParameterError(
                f"{owner}: `lateral_offset`={lateral_offset!r} m is outside the road of {where} "
                f"(v from {v_min:.6g} to {v_max:.6g} m): choose a value in that range")
        missing = np.flatnonzero(~np.isfinite(height))
        if missing.size:
            raise ParameterError(
                f"{owner}: {where} has no height at u={u[missing[0]]:.6g} m, "
                f"v={lateral_offset!r} m (NaN at the road border): choose a lateral_offset "
                "nearer the reference line")
        return _from_file(cls, where, u, height, speed)


def _file_path(owner: str, path) -> tuple[str | bytes, str]:
    """(the path as ``os.fspath`` gives it, its text for messages); ParameterError if ``path``
    is not a file path."""
    try:
        fspath = os.fspath(path)
    except TypeError:
        raise ParameterError(f"{owner}: `path`={path!r} is not a file path: give a str or a "
                             "pathlib.Path") from None
    where = os.fsdecode(fspath)
    if "\0" in where:
        raise ParameterError(f"{owner}: `path`={where!r} contains a NUL character: give the "
                             "file's real path")
    return fspath, where


def _file_error(owner: str, where: str, error: OSError) -> ParameterError:
    """The ParameterError for the file ``where`` that could not be read (``error``)."""
    if isinstance(error, FileNotFoundError):
        reason = f"does not exist: check the path (a relative one starts in {os.getcwd()})"
    elif isinstance(error, IsADirectoryError):
        reason = "is a directory, not a file: give the path of the profile file in it"
    else:
        reason = (f"cannot be read ({error.strerror or error}): check that it is a file you "
                  "may read")
    return ParameterError(f"{owner}: {where} {reason}")


def _read_file(owner: str, path) -> tuple[str, bytes]:
    """(the file's name for messages, its bytes); ParameterError if it cannot be read."""
    fspath, where = _file_path(owner, path)
    try:
        with open(fspath, "rb") as file:
            return where, file.read()
    except OSError as error:
        raise _file_error(owner, where, error) from None


def _check_encoding(owner: str, encoding) -> str:
    """``encoding`` if it names a text encoding, else ParameterError; probed on one byte, as
    Python checks nothing when decoding no bytes."""
    try:
        b"0".decode(encoding)
    except UnicodeError:   # a text encoding of wider units (UTF-16)
        return encoding
    except (LookupError, TypeError):
        raise ParameterError(f"{owner}: `encoding`={encoding!r} is not a text encoding: use "
                             "e.g. 'utf-8' or 'latin-1'") from None
    return encoding


def _decode(where: str, data: bytes, encoding: str) -> str:
    """The text of the file ``where``, newlines (CR LF, CR) turned into LF; ParameterError
    naming the line of the first byte that is not text in ``encoding``."""
    try:
        text = data.decode(encoding)
    except UnicodeDecodeError as error:
        before = data[:error.start].decode(encoding, errors="replace")
        line = _normal_newlines(before).count("\n") + 1
        name = "UTF-8" if encoding == "utf-8-sig" else encoding
        raise ParameterError(
            f"{where}, line {line}: byte {error.start} (0x{data[error.start]:02x}) is not "
            f"{name} text: save the file as UTF-8, or pass the encoding it was saved in, "
            "e.g. encoding='latin-1'") from None
    except UnicodeError as error:
        raise ParameterError(f"{where}: cannot be decoded as {encoding} ({error}): save the "
                             "file as UTF-8") from None
    return _normal_newlines(text)


def _normal_newlines(text: str) -> str:
    """``text`` with its CR LF and CR line ends turned into LF."""
    return text.replace("\r\n", "\n").replace("\r", "\n")


def _from_file(cls, where: str, distance, height, speed):
    """``cls(distance, height, speed)`` for samples read from the file ``where``, naming the
    file in its ParameterError."""
    try:
        return cls(distance, height, speed)
    except ParameterError as error:
        raise ParameterError(f"{where}: {error}") from None


def _crg_reference_line_error(road: dict) -> str | None:
    """Why the $ROAD_CRG entries of an OpenCRG header give no cross section (a reference line
    increment <= 0, or an end u not after the start u), or None. OpenCRG's loader crashes the
    process on such files instead of refusing them.

    road : dict - ``pycrg.read_header(path).road``: numbers as float, other values as str [-]
    """
    start = road.get("reference_line_start_u", 0.0)
    end = road.get("reference_line_end_u")
    increment = road.get("reference_line_increment")
    if isinstance(increment, float) and not increment > 0:
        return f"reference_line_increment = {increment!r} must be > 0"
    if isinstance(start, float) and isinstance(end, float) and not end > start:
        return (f"reference_line_end_u = {end!r} must be greater than reference_line_start_u "
                f"= {start!r}")
    return None
