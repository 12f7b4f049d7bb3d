"""The output of an optimisation (``semiactive optimize FILE --out DIR``): the front against the
passive GAMT curve and the library's laws in the comfort / road-holding plane (the seed's
Fig. 1), the data (``front.nc``, ``candidates.nc``, ``front.csv``), ``metrics.json`` and the
self-contained ``report.html``. Draws and formats what ``studies.optimize`` returned; computes
no physics."""

from __future__ import annotations

import json
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .. import __version__  # noqa: E402
from ..indicators import COMFORT_INDEX, ROAD_HOLDING_INDEX  # noqa: E402
from ..plotting import PASSIVE, SEMI, save_figure  # noqa: E402
from ..studies.optimize import TRAVEL_WORST, OptimizationResult  # noqa: E402
from ..studies.sweep import save  # noqa: E402
from . import html, jsonable  # noqa: E402
from .compare_figures import law_colours  # noqa: E402
from .provenance import provenance_part  # noqa: E402
from .ride_figures import LABELLED_GAMT  # noqa: E402

FIGURE = "front.png"
"""File name of the front figure."""
FILES = ("front.nc", "candidates.nc", "front.csv", FIGURE, "metrics.json", "report.html")
"""What ``write_optimization`` writes."""
LAW_MARKERS = ("D", "^", "v", "P", "X", "s", "<", ">", "h", "p")
"""Markers of the law points, in order."""


def _plane_label(key: str) -> str:
    return {COMFORT_INDEX: "a_w, ISO 2631-1 weighted body acceleration [m/s^2]",
            ROAD_HOLDING_INDEX: "sigma(F_dyn) / F_stat, dynamic tyre load ratio [-]"}[key]


def fig_front(result: OptimizationResult, path):
    """The front (a_w against sigma(F_dyn) / F_stat, each the mean over the cases) with every
    evaluated candidate, the passive GAMT curve (annotated with GAMT; hollow where it exceeds
    the travel limit) and the library's laws, like the seed's Fig. 1."""
    x_key, y_key = ROAD_HOLDING_INDEX, COMFORT_INDEX
    candidates, front, passive = result.candidates, result.front, result.passive
    fig, ax = plt.subplots(figsize=(8.5, 6))
    feasible = candidates["feasible"].values
    ax.plot(candidates[x_key].values[feasible], candidates[y_key].values[feasible], ".",
            color="0.7", ms=3, label=f"evaluated, feasible ({feasible.sum()})")
    infeasible = ~feasible & candidates["accepted"].values
    if infeasible.any():
        ax.plot(candidates[x_key].values[infeasible], candidates[y_key].values[infeasible],
                "x", color="0.75", ms=3, label=f"evaluated, over the travel limit "
                                              f"({infeasible.sum()})")
    ax.plot(passive[x_key].values, passive[y_key].values, "-", **PASSIVE,
            label=f"passive, Linear at GAMT {passive['gamt'].values[0]:g}-"
                  f"{passive['gamt'].values[-1]:g}")
    ok = passive["feasible"].values
    for shown, face, label in ((ok, None, None), (~ok, "none", "passive, over the travel limit")):
        if shown.any():
            ax.plot(passive[x_key].values[shown], passive[y_key].values[shown], "o", ms=3,
                    color=PASSIVE["color"], mfc=face, label=label)
    grid = passive["gamt"].values
    for value in LABELLED_GAMT:
        i = int(np.argmin(np.abs(grid - value)))
        ax.annotate(f"GAMT {grid[i]:.2f}", (passive[x_key].values[i], passive[y_key].values[i]),
                    fontsize=7, textcoords="offset points", xytext=(4, 3), color="0.3")
    order = np.argsort(front[x_key].values)
    ax.plot(front[x_key].values[order], front[y_key].values[order], "o-", ms=4, **SEMI,
            label=f"front ({front.sizes['candidate']} point"
                  f"{'' if front.sizes['candidate'] == 1 else 's'})")
    if result.laws is not None:
        colours = law_colours(result.problem.law_entries())
        for i, key in enumerate(result.laws["law"].values):
            law = result.laws.sel(law=key)
            ax.plot(law[x_key].item(), law[y_key].item(), LAW_MARKERS[i % len(LAW_MARKERS)],
                    color=colours[str(key)], ms=7, mfc="none" if not law["feasible"].item()
                    else None, label=str(law["label"].item()))
    ax.set_xlabel(f"{_plane_label(x_key)}\n(road holding, better <-)")
    ax.set_ylabel(f"{_plane_label(y_key)}\n(comfort, better v)")
    problem = result.problem
    limit = (f"peak travel <= {problem.travel_limit:g} m on every case (hollow: over it)"
             if problem.travel_limit else "no travel limit")
    ax.set_title(f"Front of {', '.join(problem.variables)} ({problem.algorithm})\n"
                 f"each point the mean over {problem.n_cases} cases; {limit}",
                 fontsize="small")
    ax.grid(alpha=0.3)
    ax.legend(fontsize="x-small", loc="best")
    return save_figure(fig, path)


def _cell(value) -> str:
    return f"{value:.4g}" if isinstance(value, float) else str(value)


def _front_table(result: OptimizationResult, dominance: dict) -> str:
    problem = result.problem
    columns = [*problem.variables, *problem.objectives,
               *(k for k in (COMFORT_INDEX, ROAD_HOLDING_INDEX) if k not in problem.objectives),
               TRAVEL_WORST]
    header = ["candidate", *(f"{name} [{result.front[name].attrs['units']}]" for name in columns),
              "generation", "dominates passive at GAMT"]
    rows = []
    for i, candidate in enumerate(result.front["candidate"].values):
        ranges = ", ".join(f"{a:.2f}-{b:.2f}" for a, b in dominance["ranges"][i]) or "-"
        rows.append([int(candidate), *(_cell(result.front[name].values[i].item())
                                       for name in columns),
                     int(result.front["generation"].values[i]), ranges])
    return html.table(header, rows)


def _laws_table(result: OptimizationResult) -> str:
    problem, laws = result.problem, result.laws
    dominated = result.laws_dominated()
    keys = [*problem.objectives, TRAVEL_WORST]
    rows = [[str(laws["label"].values[i]), str(laws["damper"].values[i]),
             *(_cell(laws[k].values[i].item()) for k in keys),
             "yes" if laws["feasible"].values[i] else "no",
             ", ".join(str(c) for c in dominated[str(key)]) or "none"]
            for i, key in enumerate(laws["law"].values)]
    return html.table(["law (defaults)", "on the damper",
                       *(f"{k} [{laws[k].attrs['units']}]" for k in keys),
                       "meets the travel limit", "front points dominating it"], rows)


def _verdict(result: OptimizationResult, dominance: dict) -> str:
    ranges = dominance["any"]
    if not result.front.sizes["candidate"]:
        return html.verdict("No candidate met the travel limit: there is no front.", False)
    if not ranges:
        return html.verdict("No front point dominates any point of the passive curve (lower "
                            f"in every objective: {', '.join(result.problem.objectives)}).",
                            False)
    def text(spans):
        return ", ".join(f"{a:.3g}-{b:.3g}" for a, b in spans) or "nowhere"

    limit = result.problem.travel_limit
    within = (f"; of these, the passive damper itself meets the travel limit at GAMT "
              f"{text(dominance['any_feasible'])}" if limit else "")
    return html.verdict(f"The front dominates the passive curve at GAMT {text(ranges)} "
                        "(interpolated linearly between the computed GAMT values): there, some "
                        "front point is lower in every objective "
                        f"({', '.join(result.problem.objectives)}) than the passive damper"
                        f"{within}.", True)


def write_optimization(out_dir, result: OptimizationResult, spec=None) -> dict:
    """Write ``FILES`` of ``result`` into ``out_dir`` and return the metrics.

    out_dir : str or Path - the output folder (created if missing) [-]
    result : OptimizationResult - what ``studies.optimize`` returned [-]
    spec : OptimizationSpec or None - the file it came from (title and text, quoted in the
        report); None: a run from Python [-]
    """
    out = pathlib.Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    save(result.front, out / "front.nc")
    save(result.candidates, out / "candidates.nc")
    columns = [*result.problem.variables, *result.problem.metrics, TRAVEL_WORST, "generation"]
    result.front[columns].reset_coords(drop=True).to_dataframe().to_csv(out / "front.csv")
    fig_front(result, out / FIGURE)
    metrics = jsonable({"semiactive_version": __version__, "study": "optimisation",
                        "title": spec.title if spec else "optimisation", **result.to_dict(),
                        "files": list(FILES)})
    (out / "metrics.json").write_text(json.dumps(metrics, indent=2))
    problem, dominance = result.problem, result.passive_dominance()
    cases = ", ".join(f"{name} in {list(values)}" for name, values in problem.cases.items())
    candidates = result.candidates
    parts = [html.paragraph(
        f"{problem.algorithm} (pymoo) over {', '.join(problem.variables)} of {problem.scenario!r}"
        f": population {problem.population}, {problem.generations} generations, seed "
        f"{problem.seed}; each generation one batch of population x {problem.n_cases} "
        f"cases ({cases or 'the scenario road only'}). Objectives, each the mean over the "
        f"cases: {', '.join(problem.objectives)}. Constraint: "
        + (f"the largest peak suspension deflection over the cases <= "
           f"{problem.travel_limit:g} m." if problem.travel_limit else "none.")
        + f" {candidates.sizes['candidate']} candidates evaluated, "
        f"{int((~candidates['accepted'].values).sum())} refused by their components, "
        f"{int(candidates['feasible'].values.sum())} feasible; computed in "
        f"{result.elapsed:.0f} s."),
        _verdict(result, dominance),
        html.figure(FIGURE, "The front against the passive damper over GAMT (grey, annotated; "
                    "hollow where it exceeds the travel limit) and the library's laws at "
                    "their defaults, each point the mean over the cases; lower-left is "
                    "better."),
        html.section("The front"), _front_table(result, dominance)]
    if result.laws is not None:
        parts += [html.section("The library's laws, same cases"), _laws_table(result)]
    if spec is not None:
        parts += [html.section("The optimisation file"), html.preformatted(spec.text)]
    settings = {"optimisation": problem.to_dict(),
                "software": {"pymoo": metrics["pymoo_version"]}}
    parts += provenance_part(jsonable(settings))
    title = spec.title if spec else "Optimisation"
    (out / "report.html").write_text(html.page(title, parts, out))
    return metrics
