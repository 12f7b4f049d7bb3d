"""The output of a comparison scenario (`semiactive run FILE.toml`): per road a figure of every
law's change against passive and one of the body acceleration, the histories asked for
(NetCDF or CSV, under ``histories/``), ``metrics.json`` and the self-contained
``report.html``. Formats what ``studies.scenario.run_scenario`` returns; computes nothing."""

from __future__ import annotations

import dataclasses
import json
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from .. import __version__
from ..plotting import rendering_in_workers, save_figure
from ..studies.change import EQUAL_WITHIN
from ..studies.scenario import FIGURE_SIGNAL, ScenarioResult, slug
from . import html, jsonable
from .provenance import provenance_part

WINDOW = 2.0
"""Length of the body acceleration window drawn at the end of every run [s]."""
SYMLOG_LINEAR = 20.0
"""The change axis is linear within +-this and logarithmic beyond, so that a peak jerk ten
times passive does not flatten the other metrics' bars [%]."""
COLOURS = ("tab:red", "tab:blue", "tab:green", "tab:orange", "tab:purple", "tab:brown",
           "tab:pink", "tab:olive", "tab:cyan")
"""Colours of the laws, in the scenario's order (passive is grey)."""


def _colour(i: int) -> str:
    return COLOURS[i % len(COLOURS)]


def fig_changes(road, units, path):
    """Every law's change against passive, per metric (bars), on one road."""
    names = list(units)
    fig, ax = plt.subplots(figsize=(9, 3.8))
    width = 0.8 / len(road.laws)
    x = np.arange(len(names))
    for i, law in enumerate(road.laws):
        ax.bar(x + (i - (len(road.laws) - 1) / 2) * width,
               [law.change(name).change for name in names], width, color=_colour(i),
               label=law.label)
    ax.axhline(0.0, color="k", lw=0.8)
    ax.set_yscale("symlog", linthresh=SYMLOG_LINEAR)
    ax.set_xticks(x, [name.replace("_", " ") for name in names], fontsize="small")
    ax.set_ylabel(f"change against passive [%]\n(lower is better; log beyond "
                  f"{SYMLOG_LINEAR:g} %)")
    ax.set_title(f"{road.label}: every law against passive", fontsize="medium")
    ax.grid(alpha=0.3, axis="y")
    ax.legend(fontsize="x-small", ncol=min(4, len(road.laws)))
    return save_figure(fig, path)


def fig_window(road, path):
    """The body acceleration of the first case of every run over the last ``WINDOW`` s."""
    fig, ax = plt.subplots(figsize=(9, 3.2))
    for i, (label, result) in enumerate(road.results.items()):
        t = result.time
        shown = t >= t[-1] - WINDOW
        style = {"color": "0.35", "lw": 1.2} if label == "passive" else {
            "color": _colour(i - 1), "lw": 0.9}
        ax.plot(t[shown], result[FIGURE_SIGNAL][0][shown], label=label, **style)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("body acceleration [m/s^2]")
    ax.set_title(f"{road.label}: the last {WINDOW:g} s (first case)", fontsize="medium")
    ax.grid(alpha=0.3)
    ax.legend(fontsize="x-small", ncol=min(5, len(road.results)))
    return save_figure(fig, path)


def write_histories(out: pathlib.Path, result: ScenarioResult) -> list[str]:
    """The histories the scenario asks for, one file per road and run, under ``histories/``;
    returns their names relative to ``out``."""
    run = result.scenario.run
    if not run.histories:
        return []
    folder = out / "histories"
    folder.mkdir(exist_ok=True)
    names = []
    for road in result.roads:
        for label, outcome in road.results.items():
            stem = f"histories/{slug(road.label)}__{slug(label)}"
            if run.history_format == "netcdf":
                data = outcome.to_xarray()[list(run.histories)]
                data.attrs.update(road=road.label, run=label)
                name = f"{stem}.nc"
                data.to_netcdf(out / name, engine="scipy")
            else:
                name = f"{stem}.csv"
                outcome.to_dataframe()[list(run.histories)].to_csv(out / name)
            names.append(name)
    return names


def _cell(value: float) -> str:
    return f"{value:.4g}"


def _change(change) -> str:
    return "-" if change.verdict == "undefined" else f"{change.change:+.1f} %"


def _road_parts(road, units, figures) -> list[str]:
    header = ["metric", "passive"] + [part for law in road.laws
                                      for part in (law.label, "change")]
    rows, classes = [], []
    for name, unit in units.items():
        row, css = [f"{name} [{unit}]", _cell(road.passive[name])], ["", ""]
        for law in road.laws:
            change = law.change(name)
            row += [_cell(change.controlled), _change(change)]
            css += ["", {"better": "good", "worse": "bad"}.get(change.verdict, "")]
        rows.append(row)
        classes.append(css)
    verdicts = []
    for law in road.laws:
        better, worse = law.better, law.worse
        verdicts.append(html.verdict(
            f"{law.label}: better than passive in {len(better)} of {len(units)} metrics"
            + (f" ({', '.join(better)})" if better else "")
            + (f"; worse in {', '.join(worse)}" if worse else "") + ".",
            holds=not worse))
    best = "; ".join(f"{name}: {road.best(name).label}" for name in units)
    return [html.section(f"Road: {road.label}"),
            html.paragraph(f"{road.road!r}, {road.duration:g} s"
                           + (f", {road.cases} cases pooled" if road.cases > 1 else "")
                           + f". Lowest of the laws per metric: {best}."),
            *verdicts,
            html.table(header, rows, classes),
            html.figure(figures[0], f"Change of every metric against passive on {road.label} "
                        "(below zero: the law is better)."),
            html.figure(figures[1], f"Body acceleration on {road.label}, the last {WINDOW:g} s "
                        "of the first case of every run.")]


def write_scenario(out_dir, result: ScenarioResult, scenario_file) -> dict:
    """Write the figures, histories, metrics.json and report.html of ``result`` into
    ``out_dir`` and return the metrics.

    out_dir : str or Path - the output folder (created if missing) [-]
    result : ScenarioResult - what ``run_scenario`` returned [-]
    scenario_file : str or Path - the scenario file, quoted in the report [-]
    """
    out = pathlib.Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    scenario, units = result.scenario, result.scenario.units
    figures = {}
    with rendering_in_workers():  # the figures written while the histories are
        for i, road in enumerate(result.roads):
            stem = f"scenario_{i + 1}_{slug(road.label)}"
            figures[road.label] = (fig_changes(road, units, out / f"{stem}_changes.png").name,
                                   fig_window(road, out / f"{stem}_{FIGURE_SIGNAL}.png").name)
        histories = write_histories(out, result)
    settings = {"run": dataclasses.asdict(scenario.run),
                "car": {"name": scenario.car_name, **dataclasses.asdict(scenario.car)},
                "passive": {"damper": repr(scenario.passive)},
                "laws": {law.label: f"{law.law!r} on {law.damper!r}" for law in scenario.laws},
                "roads": {road.label: repr(road.road) for road in scenario.roads}}
    metrics = jsonable({
        "semiactive_version": __version__, "study": "comparison",
        "scenario_file": pathlib.Path(scenario_file).name, **result.to_dict(),
        "settings": settings,
        "provenance": next(iter(result.roads[0].results.values())).provenance,
        "files": {"figures": [name for pair in figures.values() for name in pair],
                  "histories": histories}})
    (out / "metrics.json").write_text(json.dumps(metrics, indent=2))
    car = (f"the {scenario.car_name} parameter set ({scenario.car_source})"
           if scenario.car_source else f"a custom car {scenario.car!r}")
    parts = [html.paragraph(
        f"Scenario {pathlib.Path(scenario_file).name}: {len(scenario.laws)} control laws "
        f"against the passive damper {scenario.passive!r} on {len(scenario.roads)} roads, "
        f"with {car}. Step {scenario.run.dt:g} s, {scenario.run.initial_state} start; metrics "
        f"pooled over the cases of a road as seeds are (RMS as RMS, VDV as the fourth-power "
        f"mean, peaks as maxima); a change within {EQUAL_WITHIN:g} % is counted as equal. "
        f"Computed in "
        f"{result.elapsed:.1f} s.")]
    parts.append(html.table(["law", "on the damper"],
                            [[law.label, f"{law.law!r} on {law.damper!r}"]
                             for law in scenario.laws]))
    for road in result.roads:
        parts += _road_parts(road, units, figures[road.label])
    if histories:
        parts.append(html.paragraph(
            f"Histories of {', '.join(scenario.run.histories)} for every run: "
            f"{', '.join(histories)}."))
    parts += [html.section("The scenario file"),
              html.preformatted(scenario.text)]
    parts += provenance_part(settings)
    (out / "report.html").write_text(html.page(scenario.title, parts, out))
    return metrics
