"""Plotting helpers (matplotlib) and the one convention of every report figure.

Compute functions never plot, these never compute physics. A report figure is a function
``fig_<name>(computed results..., path) -> path`` in ``report/<part>_figures.py`` (or its
section module): it draws what a study returned, names every axis with its unit, saves one PNG
with ``save_figure`` and returns its path, which ``report.html.page`` embeds. The passive
damper is drawn in ``PASSIVE`` grey with ``passive_label``, the seed's law in ``SEMI`` red.
"""

from __future__ import annotations

import contextlib
import pickle

from . import _workers
from .signals import SIGNALS

_PENDING: list | None = None
"""Futures of the figures being written by worker processes inside ``rendering_in_workers``;
None outside it."""

PASSIVE = {"color": "0.35", "lw": 1.0}
"""Line style of the passive damper in every figure."""
SEMI = {"color": "tab:red", "lw": 1.0}
"""Line style of the seed's law in every figure."""


def passive_label(coefficient: float) -> str:
    """Legend of the passive damper of ``coefficient`` [N s/m]."""
    return f"passive (c = {coefficient:g} N s/m)"


def plot_signals(result, names, case=0, ax=None):
    """Plot signals ``names`` of ``result`` for one ``case`` against time [s]; returns the Axes."""
    import matplotlib.pyplot as plt

    if ax is None:
        _, ax = plt.subplots(figsize=(8, 3.5))
    for name in names:
        unit, meaning = SIGNALS[name][:2]
        ax.plot(result.time, result[name][case], label=f"{name} [{unit}]")
    ax.set_xlabel("time [s]")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize="small")
    return ax


def save_figure(fig, path):
    """Lay out, save (PNG, 110 dpi) and close ``fig``; returns ``path``. Inside
    ``rendering_in_workers`` a worker process lays it out and writes it (the same bytes), and
    the file exists once that block has ended."""
    import matplotlib.pyplot as plt

    if _PENDING is not None:
        data = _pickled(fig)
        future = None if data is None else _workers.submit(_render, data, str(path))
        if future is not None:
            plt.close(fig)
            _PENDING.append(future)
            return path
    _render(fig, path)
    return path


def _pickled(fig):
    """``fig`` pickled, or None where it does not pickle (it is then rendered here)."""
    try:
        return pickle.dumps(fig)
    except Exception:
        return None


def _render(fig, path):
    """Lay out ``fig`` (a Figure, or one pickled: in a worker process) and write it to ``path``
    as PNG, 110 dpi."""
    import matplotlib

    if isinstance(fig, bytes):
        matplotlib.use("Agg")  # a worker draws off screen whatever display it may have
        fig = pickle.loads(fig)
    import matplotlib.pyplot as plt

    fig.tight_layout()
    # tight_layout leaves a placeholder layout engine on the figure, for which savefig draws
    # the whole figure once more before it draws it into the file; without the engine it
    # writes the same bytes (every report figure checked) in 0.8-0.85 of the time (with the
    # rc settings that would make None mean an automatic layout engine turned off)
    with matplotlib.rc_context({"figure.autolayout": False,
                                "figure.constrained_layout.use": False}):
        fig.set_layout_engine(None)
    fig.savefig(path, dpi=110)
    plt.close(fig)


@contextlib.contextmanager
def rendering_in_workers():
    """Within the block, ``save_figure`` hands every figure to the package's worker processes
    (``_workers``, one per core) to lay out and write, so that a report's figures render while
    it computes; on leaving, it waits until every file is written (and raises a render's
    error). A figure that does not pickle, or a process that cannot start workers, renders in
    this process as outside the block."""
    global _PENDING
    outer, _PENDING = _PENDING, []
    try:
        yield
    finally:
        pending, _PENDING = _PENDING, outer
        for future in pending:
            future.result()
