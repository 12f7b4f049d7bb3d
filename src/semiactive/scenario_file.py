"""Reading a scenario file (TOML): its tables, the line of every key, and the components and
settings it describes, every mistake named by file, key and line.

``ScenarioFile(path)`` parses the file with the standard library's ``tomllib`` (a syntax error
keeps tomllib's line and column) and maps every key to the line that writes it
(``key_lines``), since tomllib keeps no positions. ``build`` turns one table into a frozen
dataclass (a settings class, or a component chosen by its ``type`` key among the classes of a
module): an unknown key is an error with a "did you mean", a value the class refuses is the
class's own message prefixed with ``FILE:LINE: `table.key```, so nothing runs on a bad file.
The layout of a scenario and what each table means are in ``semiactive.scenario``.
"""

from __future__ import annotations

import dataclasses
import pathlib
import re
import tomllib
import types
import typing

from ._validation import _closest, closest_choice
from .exceptions import ParameterError

_HEADER = re.compile(r"^\s*(\[\[?)\s*([^\]\[]+?)\s*\]\]?\s*(?:#.*)?$")
_PART = r"(?:[A-Za-z0-9_\-]+|\"[^\"]*\"|'[^']*')"
_KEY = re.compile(rf"^\s*({_PART}(?:\s*\.\s*{_PART})*)\s*=")
_STRINGS = re.compile(r'"""|\'\'\'|"(?:[^"\\]|\\.)*"|\'[^\']*\'')


def _dotted(text: str) -> tuple[str, ...]:
    return tuple(part.strip().strip("\"'") for part in re.findall(_PART, text))


def _open_brackets(line: str, depth: int, quote: str | None):
    """(bracket depth, open multi-line quote) after ``line``, given those before it; strings
    and comments are skipped."""
    position = 0
    while position < len(line):
        if quote:
            end = line.find(quote, position)
            if end < 0:
                return depth, quote
            position, quote = end + 3, None
            continue
        match = _STRINGS.match(line, position)
        if match:
            if match[0] in ('"""', "'''"):
                quote = match[0]
            position = match.end()
            continue
        char = line[position]
        if char == "#":
            break
        depth += {"[": 1, "]": -1}.get(char, 0)
        position += 1
    return depth, quote


def key_lines(text: str) -> dict[tuple, int]:
    """The line (1-based) of every table header and key of the TOML ``text``, by path: a key
    ``gain`` of the second ``[[laws]]`` is ``("laws", 1, "gain")``. Lines inside a multi-line
    array or string are not keys or headers; keys inside inline tables are not listed (their
    table's or key's line stands for them)."""
    lines: dict[tuple, int] = {}
    arrays: dict[tuple, int] = {}
    table: tuple = ()
    depth, quote = 0, None
    for number, line in enumerate(text.splitlines(), 1):
        inside = depth > 0 or quote is not None
        header = None if inside else _HEADER.match(line)
        if header:
            names = _dotted(header[2])
            path: tuple = ()
            for part in names:
                path += (part,)
                if path in arrays and (header[1] == "[" or len(path) < len(names)):
                    path += (arrays[path],)
            if header[1] == "[[":
                arrays[path] = arrays.get(path, -1) + 1
                path += (arrays[path],)
            table = path
            lines.setdefault(table, number)
            continue
        key = None if inside else _KEY.match(line)
        if key:
            lines.setdefault(table + _dotted(key[1]), number)
            depth, quote = _open_brackets(line[key.end():], depth, quote)
        else:
            depth, quote = _open_brackets(line, depth, quote)
    return lines


def dotted(path: tuple) -> str:
    """A key path as the file writes it: ("laws", 1, "gain") -> "laws[2].gain"."""
    text = ""
    for part in path:
        text += f"[{part + 1}]" if isinstance(part, int) else (f".{part}" if text else part)
    return text


class ScenarioFile:
    """A parsed TOML file with the lines of its keys.

    path : str or Path - the file [-]
    text : str - its text, as read [-]
    data : dict - its tables, as tomllib reads them [-]
    """

    def __init__(self, path):
        self.path = pathlib.Path(path)
        try:
            text = self.path.read_text(encoding="utf-8-sig")
        except UnicodeDecodeError as error:
            raise ParameterError(f"{self.path}: is not a UTF-8 text file ({error.reason} at "
                                 f"byte {error.start}); save the scenario as UTF-8") from None
        self.text = text
        try:
            self.data = tomllib.loads(text)
        except tomllib.TOMLDecodeError as error:
            raise ParameterError(f"{self.path}: is not valid TOML: {error}; see the files in "
                                 "examples/ for the layout") from None
        self._lines = key_lines(text)

    def line(self, path: tuple) -> int:
        """The line of ``path``, or of its nearest enclosing key or table (1 for the top)."""
        for end in range(len(path), 0, -1):
            if path[:end] in self._lines:
                return self._lines[path[:end]]
        return 1

    def where(self, path: tuple) -> str:
        """"FILE:LINE: `key`" for messages."""
        return f"{self.path}:{self.line(path)}: `{dotted(path)}`"

    def error(self, path: tuple, problem: str) -> ParameterError:
        """A ParameterError naming the file, the line and the key ``path``; a ``problem``
        starting with "=" follows the key directly (as in "`dt`=0.1 s is ...")."""
        space = "" if problem.startswith("=") else " "
        return ParameterError(f"{self.where(path)}{space}{problem}")

    def table(self, path: tuple, required: bool = False) -> dict:
        """The table at ``path`` (``{}`` when absent and not ``required``)."""
        value = self.data
        for part in path:
            value = value.get(part) if isinstance(value, dict) else value[part]
            if value is None:
                if required:
                    raise self.error(path, "is missing: add the table (see examples/)")
                return {}
        if not isinstance(value, dict):
            raise self.error(path, f"is {value!r}, not a table: write it as [{dotted(path)}]")
        return value

    def relative_file(self, path: tuple, value) -> pathlib.Path:
        """The file ``value`` (the key at ``path``) names, relative to this file's folder (an
        absolute path stays absolute); it must exist."""
        if not isinstance(value, str) or not value.strip():
            raise self.error(path, f"={value!r} must be the path of a file, relative to the "
                             "scenario's folder")
        found = self.path.parent / value
        if not found.is_file():
            raise self.error(path, f"={value!r} is not a file (looked for {found}); give a "
                             "path relative to the scenario's folder")
        return found

    def check_keys(self, path: tuple, table: dict, allowed) -> None:
        """Refuse a key of ``table`` (at ``path``) not in ``allowed``, with a did-you-mean."""
        allowed = list(allowed)
        for key in table:
            if key not in allowed:
                close = closest_choice(key, allowed)
                hint = f"did you mean {close!r}? " if close else ""
                raise self.error(path + (key,), f"is not a key here: {hint}(allowed: "
                                 f"{', '.join(allowed)})")

    def choice(self, path: tuple, value, choices) -> str:
        """``value`` when it is one of ``choices``, else an error with a did-you-mean."""
        choices = list(choices)
        if value in choices:
            return value
        raise self.error(path, f"={value!r} is not one of {', '.join(choices)}"
                         f"{_closest(value, choices)}")

    def build(self, cls, path: tuple, table: dict, skip=(), defaults=None):
        """``cls`` built from ``table`` (at ``path``), every key checked against its fields
        (``skip`` keys are the caller's); ``defaults`` gives fields the table leaves out. A
        table value of a field typed as a dataclass builds that class; a list becomes a tuple
        where the field's default is one. The class's own error is raised naming this file,
        the key's line and the key."""
        fields = {f.name: f for f in dataclasses.fields(cls) if f.init}
        given = {k: v for k, v in table.items() if k not in skip}
        self.check_keys(path, given, fields)
        values = dict(defaults or {})
        for key, value in given.items():
            nested = _dataclass_of(cls, key)
            if isinstance(value, dict) and nested is not None:
                value = self.build(nested, path + (key,), value)
            elif isinstance(value, list) and isinstance(fields[key].default, tuple):
                value = tuple(value)
            values[key] = value
        try:
            return cls(**values)
        except ParameterError as error:
            key = named_key(str(error), given)
            raise self.error(path + ((key,) if key else ()),
                             f"is refused by {cls.__name__}: {error}") from None
        except TypeError as error:  # a required field left out, or a value of the wrong kind
            raise self.error(path, f"is refused by {cls.__name__}: {error}") from None


def named_key(message: str, values: dict):
    """The first key of ``values`` that ``message`` names as `key`, else None."""
    named = re.findall(r"`(\w+)`", message)
    return next((name for name in named if name in values), None)


def _dataclass_of(cls, name: str):
    """The dataclass a field ``name`` of ``cls`` is annotated with (``X`` or ``X | None``),
    else None."""
    try:
        hint = typing.get_type_hints(cls).get(name)
    except (NameError, TypeError):
        return None
    options = typing.get_args(hint) if isinstance(hint, types.UnionType) else (hint,)
    return next((option for option in options if dataclasses.is_dataclass(option)), None)
