"""Plotting helpers (matplotlib) and the one convention of every report figure.

Compute functions never plot, these never compute physics. A report figure is a function
``fig_<name>(computed results..., path) -> path`` in ``report/<part>_figures.py`` (or its
section module): it draws what a study returned, names every axis with its unit, saves one PNG
with ``save_figure`` and returns its path, which ``report.html.page`` embeds. The passive
damper is drawn in ``PASSIVE`` grey with ``passive_label``, the seed's law in ``SEMI`` red.
"""

from __future__ import annotations

from .signals import SIGNALS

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
    """Lay out, save (PNG, 110 dpi) and close ``fig``; returns ``path``."""
    import matplotlib.pyplot as plt

    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
