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

    def cases(self, done: int, total: int, computed: int, elapsed: float) -> None:
        """Show a long computation's bar (``progress_line``) in place; a newline at the end."""
        self._write(progress_line(done, total, computed, elapsed),
                    end="\n" if done >= total else "\r")


BAR_WIDTH = 24
"""Characters of a progress bar [-]."""


def progress_line(done: int, total: int, computed: int, elapsed: float) -> str:
    """A bar with the cases done, the time taken and the time left, e.g.
    ``[#########---------------]  40 % 4,000/10,000 cases, 12 s, about 18 s left``; the time
    left extrapolates this call's rate (``computed`` cases in ``elapsed`` s: cases found done
    in a store cost nothing)."""
    share = done / total if total else 1.0
    filled = round(share * BAR_WIDTH)
    line = (f"[{'#' * filled}{'-' * (BAR_WIDTH - filled)}] {100 * share:3.0f} % "
            f"{done:,}/{total:,} cases, {elapsed:.0f} s")
    if 0 < computed and done < total:
        line += f", about {elapsed / computed * (total - done):.0f} s left"
    return line
