"""Report figures written by the worker processes (``plotting.rendering_in_workers``) are the
bytes written in the running process, and exist once the block ends."""

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.ticker import FuncFormatter  # noqa: E402

from semiactive import plotting  # noqa: E402


def _figure():
    fig, ax = plt.subplots(figsize=(5, 3))
    t = np.linspace(0.0, 2.0, 400)
    ax.plot(t, np.sin(2 * np.pi * t), **plotting.PASSIVE)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("body acceleration [m/s^2]")
    return fig


def test_a_figure_rendered_by_a_worker_is_the_one_rendered_here(tmp_path):
    open_before = set(plt.get_fignums())  # other tests of this process may leave some open
    here = plotting.save_figure(_figure(), tmp_path / "here.png")
    with plotting.rendering_in_workers():
        there = plotting.save_figure(_figure(), tmp_path / "there.png")
        unpicklable = _figure()  # a lambda does not pickle: this one is rendered here, at once
        unpicklable.axes[0].xaxis.set_major_formatter(FuncFormatter(lambda x, _: f"{x:g}"))
        local = plotting.save_figure(unpicklable, tmp_path / "local.png")
        assert local.exists()
    assert there.read_bytes() == here.read_bytes()
    assert set(plt.get_fignums()) <= open_before  # every figure of this test closed
