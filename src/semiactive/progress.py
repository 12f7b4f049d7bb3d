"""Progress of a long run, stage by stage, on the terminal that started it.

A run of the command line (``semiactive paper``, ``semiactive compare``) takes minutes; its
stages are announced on stderr as they start and closed with their time, for example::

    [2/5] hydraulic damper: 41 s (total 58 s)

Nothing is written when the caller asks for quiet (``--quiet``) or when stderr is not a
terminal (a pipe, a file, a CI log), so that captured output holds only the results.
"""

from __future__ import annotations

import sys
import time
from contextlib import contextmanager


class Progress:
    """Announces the stages of a run on ``stream`` (stderr by default).

    stages : int - number of stages the run will go through [-]
    stream : text stream or None - where to write; None is sys.stderr at each write [-]
    quiet : bool - write nothing [-]
    """

    def __init__(self, stages: int, stream=None, quiet: bool = False):
        self.stages = stages
        self._stream = stream
        self.quiet = quiet
        self.done = 0
        self._start = time.perf_counter()

    @property
    def stream(self):
        return sys.stderr if self._stream is None else self._stream

    @property
    def enabled(self) -> bool:
        """True when the stages are written: not quiet, and the stream is a terminal."""
        isatty = getattr(self.stream, "isatty", None)
        return not self.quiet and callable(isatty) and bool(isatty())

    @classmethod
    def silent(cls) -> Progress:
        """A Progress that writes nothing (for calls from Python)."""
        return cls(0, quiet=True)

    @contextmanager
    def stage(self, label: str):
        """Context of one stage: announced when it starts, closed with its time [s]."""
        self.done += 1
        prefix = f"[{self.done}/{self.stages}] {label}"
        self._write(f"{prefix} ...", end="\r")
        started = time.perf_counter()
        yield
        now = time.perf_counter()
        self._write(f"{prefix}: {now - started:.0f} s (total {now - self._start:.0f} s)")

    def _write(self, text: str, end: str = "\n") -> None:
        if self.enabled:
            print(text, end=end, file=self.stream, flush=True)
