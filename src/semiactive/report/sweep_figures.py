"""The figure of a sweep (``semiactive sweep``): every metric against its first numeric
parameter, one line per value of the next parameter, averaged over the others."""

from __future__ import annotations

import numpy as np

from ..plotting import save_figure

MAX_LINES = 8
"""Most lines per panel; a second parameter with more values is averaged over too [-]."""


def axes_of(dataset) -> tuple[str | None, str | None, tuple[str, ...]]:
    """(x parameter, line parameter or None, parameters averaged over) of a sweep's Dataset:
    x is the first numeric dimension with more than one value, the lines the next dimension
    with 2 to ``MAX_LINES`` values, the rest averaged. x is None for a listed sweep."""
    dims = [d for d in dataset.dims if d != "case"]
    numeric = [d for d in dims if dataset[d].dtype.kind in "iuf" and dataset.sizes[d] > 1]
    if not numeric:
        return None, None, ()
    x = numeric[0]
    lines = next((d for d in dims if d != x and 1 < dataset.sizes[d] <= MAX_LINES), None)
    return x, lines, tuple(d for d in dims if d not in (x, lines))


def fig_sweep(dataset, path):
    """One panel per metric of ``dataset`` (a sweep's result): the metric, averaged over the
    parameters ``axes_of`` leaves, against the x parameter, a line per value of the line
    parameter; returns ``path``, or None when the sweep has no numeric axis to draw."""
    import matplotlib.pyplot as plt

    x, lines, averaged = axes_of(dataset)
    if x is None:
        return None
    metrics = list(dataset.data_vars)
    fig, axes = plt.subplots(1, len(metrics), figsize=(4.2 * len(metrics), 3.6), squeeze=False)
    for ax, key in zip(axes[0], metrics):
        values = dataset[key].mean(averaged) if averaged else dataset[key]
        groups = values[lines].values if lines else [None]
        for group in groups:
            line = values.sel({lines: group}) if lines else values
            ax.plot(dataset[x].values, np.asarray(line.transpose(x).values), marker=".",
                    label=f"{lines} = {group}" if lines else None)
        ax.set_xlabel(f"{x} [{dataset[x].attrs.get('units', '')}]")
        ax.set_ylabel(f"{key} [{dataset[key].attrs.get('units', '')}]")
        ax.grid(True, alpha=0.3)
        if lines:
            ax.legend(fontsize="small")
    if averaged:
        fig.suptitle(f"mean over {', '.join(averaged)}", fontsize="medium")
    return save_figure(fig, path)
