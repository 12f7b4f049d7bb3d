"""Reading a road profile from a delimited text file, as instruments and spreadsheets write it.

The file is decoded (UTF-8 by default, with or without a byte-order mark), its line ends (CR LF,
CR, LF) made alike, and its lines split into fields:

- Lines starting with ``#`` are comments; blank lines may only end the file.
- The delimiter, unless given, is the first of tab, ``;`` and ``,`` found in the first line
  that is not a comment, else runs of spaces.
- A first line whose first field is not a number is the header. Each label is a column name
  with its unit in one of the usual forms, ``height [mm]``, ``height (mm)``, ``height_mm``, or
  a name alone; names are compared without case, and a profile's columns are found by the
  names in ``DISTANCE_NAMES`` and ``HEIGHT_NAMES``, or picked by name or position.
- Every line has the header's number of fields (without a header: the first data line's).

Every bad line is named in the error (the first ``LISTED_BAD_LINES`` of them in full, with the
count of the others). A clean file is parsed by pandas' C reader; a file with a bad field is
parsed again line by line, which names each bad line.
"""

from __future__ import annotations

import csv
import io
import math
import re
from dataclasses import dataclass

import numpy as np
import pandas as pd

from .._validation import _closest
from ..exceptions import ParameterError

LENGTH_UNITS = {"mm": 1e-3, "cm": 1e-2, "m": 1.0, "km": 1e3}
"""Length units accepted in profile files, with their factor to metres [m/unit]."""
DISTANCE_NAMES = ("distance", "station", "chainage", "x")
"""Header names recognised as the distance column (any case)."""
HEIGHT_NAMES = ("height", "elevation", "z", "profile")
"""Header names recognised as the height column (any case)."""
DELIMITERS = ("\t", ";", ",")
"""Delimiters looked for, in this order, when none is given; runs of spaces otherwise."""
LISTED_BAD_LINES = 10
"""Bad lines described one by one in an error; the rest are counted."""

_LABEL_FORMS = (re.compile(r"^(?P<name>.*?)\s*\[(?P<unit>[^\]]*)\]$"),
                re.compile(r"^(?P<name>.*?)\s*\((?P<unit>[^)]*)\)$"),
                re.compile(r"^(?P<name>.+?)_(?P<unit>" + "|".join(LENGTH_UNITS) + r")$"))


@dataclass(frozen=True)
class Column:
    """One column of a profile file: its role ('distance' or 'height'), its position
    (0-based), its name and the unit its label gives (None without a header or without a unit
    in the label)."""

    role: str
    position: int
    name: str | None
    unit: str | None


def parse_label(label: str) -> tuple[str, str | None]:
    """(name, unit or None) of a header label in the forms ``name [unit]``, ``name (unit)``,
    ``name_unit`` (a length unit only) or ``name``."""
    for form in _LABEL_FORMS:
        match = form.match(label)
        if match:
            return match["name"].strip(), match["unit"].strip()
    return label.strip(), None


def read_profile_columns(where: str, text: str, delimiter, distance_unit, height_unit,
                         distance_column, height_column, max_gap_ratio):
    """(distance [m], height [m]) of the profile file ``where`` (its decoded ``text``, LF line
    ends); ParameterError naming the file, and each bad line, otherwise.

    delimiter : str or None - column separator; None detects it (see the module) [-]
    distance_unit, height_unit : str or None - units when the header gives none; must agree
        with the header when both are given [-]
    distance_column, height_column : int, str or None - the column by position (0-based) or
        header name; None finds it by name (``DISTANCE_NAMES``, ``HEIGHT_NAMES``) or takes
        the first and second column of a two-column file [-]
    max_gap_ratio : float or None - largest step allowed, in median steps; None: any [-]
    """
    body, numbers = _content(where, text)
    first = body.partition("\n")[0]
    delimiter = _delimiter(first, delimiter)
    fields = _splitter(delimiter)
    header = None
    if first and not _is_number(fields(first)[0]):
        header = (int(numbers[0]), [parse_label(label.strip("\"'")) for label in fields(first)])
        body, numbers = body.partition("\n")[2], numbers[1:]
        first = body.partition("\n")[0]
    width = len(header[1]) if header else len(fields(first)) if first else 2
    distance = _column(where, header, width, "distance", distance_column, 0)
    height = _column(where, header, width, "height", height_column, 1)
    if distance.position == height.position:
        raise ParameterError(
            f"Measured.from_csv: distance and height are both column {distance.position} of "
            f"{where}: pick two different columns (`distance_column`, `height_column`)")
    chosen = (distance, height)
    values = _fast_values(body, numbers.size, delimiter, width, chosen)
    if values is None:
        entries = zip(numbers, (line.strip() for line in body.split("\n")))
        values = _checked_values(where, entries, fields, width, delimiter, chosen)
    if numbers.size < 4:
        raise ParameterError(
            f"{where}: {numbers.size} data line{'' if numbers.size == 1 else 's'}; a profile "
            "needs at least 4 lines of distance and height: add samples, or check that this is "
            "the profile file")
    units = (_unit(where, header, distance, distance_unit),
             _unit(where, header, height, height_unit))
    _check_increasing(where, values[:, 0], numbers)
    distance, height = [_in_metres(where, column, values[:, i], numbers, unit)
                        for i, (column, unit) in enumerate(zip(chosen, units))]
    if max_gap_ratio is not None:
        _check_gaps(where, distance, numbers, max_gap_ratio)
    return distance, height


def _content(where: str, text: str) -> tuple[str, np.ndarray]:
    """(the lines that are neither comments nor blank, joined by LF; their line numbers,
    1-based); ParameterError naming the blank lines before the last line with content. A file
    without comments and blank lines is taken whole, without a pass over its lines."""
    text = text.rstrip()
    if not text:
        return "", np.zeros(0, dtype=np.int64)
    if not text[0].isspace() and not any(mark in text for mark in ("#", "\n\n", "\n ", "\n\t")):
        return text, np.arange(1, text.count("\n") + 2)  # no comment, blank or indented line
    stripped = [line.strip() for line in text.split("\n")]
    blank = [i + 1 for i, line in enumerate(stripped) if not line]
    if blank:
        _raise_bad_lines(where, [(number, "blank line inside the data: delete it (or comment it "
                                          "with #)") for number in blank])
    kept = [i for i, line in enumerate(stripped) if not line.startswith("#")]
    return "\n".join(stripped[i] for i in kept), np.array(kept, dtype=np.int64) + 1


def _delimiter(first: str, delimiter):
    """The given delimiter, checked, or the first of ``DELIMITERS`` in the ``first`` line with
    content (None: runs of spaces)."""
    if delimiter is not None:
        if not isinstance(delimiter, str) or not delimiter:
            raise ParameterError(f"Measured.from_csv: `delimiter`={delimiter!r} must be a "
                                 "non-empty string, e.g. ',' or ';', or None to detect it")
        return delimiter
    return next((d for d in DELIMITERS if d in first), None)


def _splitter(delimiter):
    """The function splitting a line into its stripped fields."""
    if delimiter is None:
        return str.split
    return lambda line: [field.strip() for field in line.split(delimiter)]


def _delimiter_name(delimiter) -> str:
    return {None: "spaces", "\t": "tabs"}.get(delimiter, repr(delimiter))


def _column(where, header, width, role, choice, default) -> Column:
    """The ``role`` ('distance' or 'height') column: by ``choice`` (position or header name),
    else by its names in the header, else the ``default`` position of a two-column file."""
    names = DISTANCE_NAMES if role == "distance" else HEIGHT_NAMES
    argument = f"{role}_column"
    labels = [name for name, _ in header[1]] if header else []
    if choice is None:
        if header:
            found = [i for i, name in enumerate(labels) if name.lower() in names]
            if found:
                return Column(role, found[0], labels[found[0]], header[1][found[0]][1])
            raise ParameterError(
                f"{where}, line {header[0]} (header): no {role} column among "
                f"{labels}: name it {' or '.join(repr(n) for n in names)} (with its unit, e.g. "
                f"'{names[0]} [m]'), or pass `{argument}`= its name or position (0-based)")
        if width != 2:
            raise ParameterError(
                f"{where}: {width} columns and no header: pass `{argument}`= the position "
                "(0-based) of the column, or keep two columns, distance then height")
        return Column(role, default, None, None)
    if isinstance(choice, str):
        lowered = [name.lower() for name in labels]
        if choice.lower() in lowered:
            position = lowered.index(choice.lower())
            return Column(role, position, labels[position], header[1][position][1])
        raise ParameterError(
            f"Measured.from_csv: `{argument}`={choice!r} is not a column of {where}"
            + (f"{_closest(choice, labels)} (its header names {labels})" if header else
               " (it has no header): give the column's position, 0-based"))
    if isinstance(choice, (int, np.integer)) and not isinstance(choice, bool) \
            and 0 <= choice < width:
        position = int(choice)
        return Column(role, position, *(header[1][position] if header else (None, None)))
    raise ParameterError(f"Measured.from_csv: `{argument}`={choice!r} is not a column of "
                         f"{where}: give a position from 0 to {width - 1} or a header name")


def _unit(where, header, column: Column, argument) -> str:
    """The unit of ``column`` from its label and/or the ``*_unit`` argument, checked."""
    argument_name = f"{column.role}_unit"
    if column.unit is not None:
        _known_unit(f"{where}, line {header[0]} (header), column {column.name!r}", column.unit)
    if argument is not None:
        _known_unit(f"Measured.from_csv: `{argument_name}`", argument)
        if column.unit is not None and column.unit != argument:
            raise ParameterError(
                f"{where}: the header gives {column.role} in {column.unit!r} but "
                f"`{argument_name}`={argument!r}: they disagree; drop the argument or correct "
                "the header")
        return argument
    if column.unit is None:
        raise ParameterError(
            f"{where}: no unit for the {column.role} column: write the header as 'distance [m], "
            f"height [mm]' or pass {argument_name}= one of {list(LENGTH_UNITS)}")
    return column.unit


def _fast_values(body, n_lines, delimiter, width, columns):
    """The (lines, 2) float array of the ``columns`` (distance, height) of the data lines
    ``body`` (``n_lines`` of them) from pandas' C reader, or None when any line has another
    width or any field is missing, not a number or not finite (the line-by-line pass then names
    the bad lines)."""
    try:
        frame = pd.read_csv(io.StringIO(body), sep=r"\s+" if delimiter is None else delimiter,
                            header=None, dtype=float, engine="c", quoting=csv.QUOTE_NONE,
                            skip_blank_lines=False)
    except (ValueError, pd.errors.ParserError, pd.errors.EmptyDataError):
        return None
    if frame.shape != (n_lines, width):
        return None
    values = frame.to_numpy(dtype=float)[:, [c.position for c in columns]]
    return values if np.all(np.isfinite(values)) else None


def _checked_values(where, entries, fields, width, delimiter, columns) -> np.ndarray:
    """The (lines, 2) float array of the ``columns`` (distance, height), parsed line by line;
    ParameterError naming every line with another number of fields than ``width``, or a field
    of those columns that is empty, not a number or not finite."""
    rows, bad = [], []
    for number, line in entries:
        parts = fields(line)
        if len(parts) != width:
            bad.append((number, f"{len(parts)} columns in {line!r}: every line needs {width}, "
                                f"separated by {_delimiter_name(delimiter)}"))
            continue
        problems = [_field_problem(c.role, parts[c.position]) for c in columns]
        problem = next((p for p in problems if p), None)
        if problem:
            bad.append((number, problem))
            continue
        rows.append([float(parts[c.position]) for c in columns])
    if bad:
        _raise_bad_lines(where, bad)
    return np.array(rows).reshape(-1, 2)


def _field_problem(role: str, field: str) -> str | None:
    """Why ``field`` of the ``role`` column is not a finite number, or None."""
    if not field:
        return f"the {role} field is empty: fill it in or delete the line"
    if not _is_number(field):
        return f"{role} {field!r} is not a number: correct it or delete the line"
    if not math.isfinite(float(field)):
        return f"{role} is {field!r}: values must be finite; repair or delete the line"
    return None


def _raise_bad_lines(where: str, bad: list[tuple[int, str | None]]):
    """Raise the ParameterError naming every bad line of the file: (line number, reason) for
    each, the reason needed for the first ``LISTED_BAD_LINES`` only."""
    first, reason = bad[0]
    listed = "".join(f"; line {number}: {why}" for number, why in bad[1:LISTED_BAD_LINES])
    others = [str(number) for number, _ in bad[LISTED_BAD_LINES:]]
    counted = (f"; and {len(others)} more bad line{'s' if len(others) > 1 else ''}: "
               f"{', '.join(others[:20])}{', ...' if len(others) > 20 else ''}"
               if others else "")
    raise ParameterError(f"{where}, line {first}: {reason}{listed}{counted}")


def _check_increasing(where, distance, line_numbers):
    """ParameterError naming every line whose distance is not greater than the line before."""
    bad = np.flatnonzero(~(np.diff(distance) > 0)) + 1
    if bad.size:
        _raise_bad_lines(where, [
            (int(line_numbers[i]), f"distance {float(distance[i])!r} is not greater than "
                                   f"{float(distance[i - 1])!r} on line {line_numbers[i - 1]}: "
                                   "distance "
                                   "must increase strictly; sort the file and remove duplicate "
                                   "rows" if n < LISTED_BAD_LINES else None)
            for n, i in enumerate(bad)])


def _in_metres(where, column: Column, values, line_numbers, unit) -> np.ndarray:
    """One column converted from ``unit`` to metres [m]; ParameterError at the first line whose
    value overflows float64 once converted."""
    with np.errstate(over="ignore"):
        metres = values * LENGTH_UNITS[unit]
    bad = np.flatnonzero(~np.isfinite(metres))
    if bad.size:
        i = int(bad[0])
        raise ParameterError(f"{where}, line {line_numbers[i]}: {column.role} "
                             f"{float(values[i])!r} {unit} overflows float64 in m: check the "
                             "column's unit")
    return metres


def _check_gaps(where: str, distance: np.ndarray, line_numbers: np.ndarray,
                max_gap_ratio: float) -> None:
    """ParameterError naming every step wider than ``max_gap_ratio`` median steps."""
    steps = np.diff(distance)
    median = np.median(steps)
    wide = np.flatnonzero(steps > max_gap_ratio * median)
    if wide.size:
        _raise_bad_lines(where, [
            (int(line_numbers[i + 1]), f"a gap of {steps[i]:.6g} m after line "
                                       f"{line_numbers[i]}, more than `max_gap_ratio`="
                                       f"{max_gap_ratio:g} median steps ({median:.6g} m): fill "
                                       "the gap, split the file, or raise max_gap_ratio"
             if n < LISTED_BAD_LINES else None) for n, i in enumerate(wide)])


def _known_unit(where: str, unit) -> None:
    if not isinstance(unit, str) or unit not in LENGTH_UNITS:
        raise ParameterError(f"{where}: unit {unit!r} is not one of {list(LENGTH_UNITS)}: use "
                             "one of those")


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True
