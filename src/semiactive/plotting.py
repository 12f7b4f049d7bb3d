"""Plotting helpers (matplotlib); compute functions never plot, these never compute physics."""

from __future__ import annotations

from .signals import SIGNALS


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
