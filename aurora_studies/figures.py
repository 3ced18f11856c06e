"""The paper's two figures, drawn with matplotlib from the runs of aurora_studies.report.

Figure 1: the containers (columns) projected into each task's descriptor space (rows),
coloured by that task's fitness; a hand-coded container of another task is grey.
Figure 2: coverage given minimum performance per task, median and interquartile
range over seeds; a dashed line where the total coverage is read.
Figure 3: each claim's quantity against evaluations (aurora_studies.claims), median and
interquartile band over seeds, the crossings of AURORA's line marked.
The paper-budget figure: from committed files alone, each paper run's roll-grid coverage
and half-rolls at every record, beside the quick and long studies' medians and
interquartile ranges at their budgets (``python -m aurora_studies.figures``).
"""

from __future__ import annotations

import os
import sys
import textwrap
from collections import defaultdict
from pathlib import Path

import numpy as np

from aurora_core.algorithm import metrics
from aurora_core.algorithm.evolution import SUMMARY_PREFIX
from aurora_core.archive import task_bd_key, task_fitness_key
from aurora_core.grids import Grid
from aurora_studies import claims
from aurora_studies.model import (
    BUDGET_GRID,
    HAND_CODED,
    PAPER_CONTAINERS,
    RunResult,
    container_label,
    final_records,
    paper_runs,
    summaries_of,
)

GREY = "0.6"


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")  # files only: no display, no GUI toolkit
    import matplotlib.pyplot as plt

    return plt


TITLES = {"aurora": "AURORA", "mes": "MeS"}


def label(container: str) -> str:
    """The paper's name of a container (``<variant>-<task>[@<container>]``): AURORA, MeS,
    HC-x, with ``@grid`` (or another container) kept."""
    container, at, box = container.partition("@")
    variant, _, task = container.rpartition("-")
    return (f"HC-{task}" if variant == HAND_CODED else TITLES.get(variant, variant)) + at + box


def column_title(column: str) -> str:
    if column.startswith(f"{HAND_CODED}-"):
        return label(column)
    variant, at, box = column.partition("@")
    return TITLES.get(variant, variant) + at + box


def figure_columns(runs: list[RunResult], tasks: list[str]) -> list[str]:
    """The paper's columns: one per variant and container (in a task's row, its run of
    the task), then one per hand-coded container HC-x (and container)."""
    variants = list(dict.fromkeys(run.variant_label for run in runs if run.variant != HAND_CODED))
    hand_coded = [
        c for t in tasks for c in dict.fromkeys(r.container for r in runs if r.variant == HAND_CODED and r.task == t)
    ]
    return variants + hand_coded


def shown_run(runs: list[RunResult], column: str, task: str) -> RunResult | None:
    """The run a (column, task) cell shows: the lowest seed of the column's container
    for that task; for a variant run on one task only (a single run), that run."""
    if column.startswith(f"{HAND_CODED}-"):
        candidates = [r for r in runs if r.container == column]
    else:
        candidates = [r for r in runs if r.variant_label == column and r.task == task]
        if not candidates and len({r.task for r in runs if r.variant_label == column}) == 1:
            candidates = [r for r in runs if r.variant_label == column]
    return min(candidates, key=lambda r: r.seed) if candidates else None


def containers_figure(runs: list[RunResult], grids: dict[str, Grid], path: Path) -> None:
    """Figure 1. A 2-D grid shows each policy as a dot; a grid of more axes shows each
    cell's best policy on the nested grid of Cully et al. (2014) (aurora_core.grids.nested_grid_position)."""
    plt = _pyplot()
    tasks = list(grids)
    columns = figure_columns(runs, tasks)
    figure, axes = plt.subplots(
        len(tasks), len(columns), figsize=(2.6 * len(columns), 2.6 * len(tasks)), squeeze=False, constrained_layout=True
    )
    for row, task in enumerate(tasks):
        grid = grids[task]
        shown = {column: shown_run(runs, column, task) for column in columns}
        own = [
            r.arrays[task_fitness_key(task)]
            for r in shown.values()
            if r is not None and not _greyed(r, task) and len(r.arrays[task_fitness_key(task)])
        ]
        values = np.concatenate(own) if own else np.zeros(1)
        colour_range = dict(vmin=float(values.min()), vmax=float(values.max()), cmap="viridis")
        image = None
        for col, column in enumerate(columns):
            ax, run = axes[row][col], shown[column]
            ax.set_xticks([])
            ax.set_yticks([])
            if row == 0:
                # Wrapped, so that a long name (a third party's container) is not cut off.
                ax.set_title(textwrap.fill(column_title(column), 16), fontsize=9)
            x_label, y_label = axis_labels(grid)
            ax.set_xlabel(x_label, fontsize=7)
            ax.set_ylabel(f"{task}\n{y_label}" if col == 0 else y_label, fontsize=7)
            if run is None:
                ax.set_facecolor("0.95")
                continue
            bd, fitness = run.arrays[task_bd_key(task)], run.arrays[task_fitness_key(task)]
            greyed = _greyed(run, task)
            if len(grid.shape) == 2:
                clipped = np.clip(bd, grid.low, grid.high)
                if greyed:
                    ax.scatter(clipped[:, 0], clipped[:, 1], s=2, c=GREY, linewidths=0)
                else:
                    image = ax.scatter(clipped[:, 0], clipped[:, 1], s=2, c=fitness, linewidths=0, **colour_range)
                ax.set_xlim(grid.low[0], grid.high[0])
                ax.set_ylim(grid.low[1], grid.high[1])
                # The bounds only, so that the units in the axis labels have a scale.
                ax.set_xticks([grid.low[0], 0.5 * (grid.low[0] + grid.high[0]), grid.high[0]])
                ax.set_yticks([grid.low[1], 0.5 * (grid.low[1] + grid.high[1]), grid.high[1]])
                ax.tick_params(labelsize=6, length=2)
            else:
                best = metrics.best_fitness_grid(bd, fitness, grid.low, grid.high, grid.shape)
                filled = np.isfinite(best)
                if greyed:
                    ax.imshow(
                        np.where(filled, 0.6, 1.0), cmap="gray", vmin=0, vmax=1, origin="lower", interpolation="nearest"
                    )
                else:
                    image = ax.imshow(
                        np.ma.masked_where(~filled, best), origin="lower", interpolation="nearest", **colour_range
                    )
                _nested_grid_lines(ax, grid.shape)
            ax.set_aspect("equal" if len(grid.shape) != 2 else "auto")
        if image is not None:
            figure.colorbar(image, ax=list(axes[row]), shrink=0.8, label=f"{task} fitness")
    figure.suptitle(_caption_seed(runs), fontsize=9)
    figure.savefig(path, dpi=120)
    plt.close(figure)


def axis_labels(grid: Grid) -> tuple[str, str]:
    """The x and y labels of a grid's picture: its two axes, or for more axes the nested
    ones drawn across (the even axes) and down (the odd ones), outermost first."""
    names = grid.labels or tuple(f"axis {i + 1}" for i in range(len(grid.shape)))
    if len(grid.shape) == 2:
        return names[0], names[1]

    def nested(axes: tuple[str, ...]) -> str:
        shared = os.path.commonprefix(list(axes)) if len(axes) > 1 else ""
        return textwrap.fill(f"{shared}{', '.join(a[len(shared) :] for a in axes)} (nested, outermost first)", 34)

    return nested(names[0::2]), nested(names[1::2])


def _greyed(run: RunResult, task: str) -> bool:
    return run.variant == HAND_CODED and run.task != task


def _nested_grid_lines(ax, shape) -> None:
    """The boundaries of the outermost nesting level, so the coarse bins can be read."""
    across, down = shape[0::2], shape[1::2]
    width, height = int(np.prod(across)), int(np.prod(down)) if down else 1
    for x in np.arange(0, width + 1, width // across[0]):
        ax.axvline(x - 0.5, color="0.85", linewidth=0.4)
    if down:
        for y in np.arange(0, height + 1, height // down[0]):
            ax.axhline(y - 0.5, color="0.85", linewidth=0.4)


def _caption_seed(runs: list[RunResult]) -> str:
    seeds = sorted({r.seed for r in runs})
    return f"each cell: the run of the lowest seed ({seeds[0]}) of {len(seeds)} seed(s)"


def own_task(container: str) -> str:
    """The task a container (``<variant>-<task>[@<container>]``) optimised."""
    return container.split("-", 1)[-1].split("@", 1)[0]


def coverage_figure(rows: list[dict], grids: dict[str, Grid], path: Path) -> dict[str, list[str]]:
    """Figure 2, from coverage.csv's rows; returns each panel's legend labels, by task."""
    plt = _pyplot()
    tasks = list(grids)
    figure, axes = plt.subplots(1, len(tasks), figsize=(4.2 * len(tasks), 3.6), squeeze=False, constrained_layout=True)
    curves = defaultdict(lambda: defaultdict(dict))  # task -> container -> seed -> {f_min: coverage}
    totals = defaultdict(lambda: defaultdict(dict))  # task -> container -> seed -> coverage
    for row in rows:
        if own_task(row["variant"]) != row["task"]:
            continue  # the paper's figure 2 shows each task's own containers; coverage.csv has all
        if row["f_min"] is None:
            totals[row["task"]][row["variant"]][row["seed"]] = row["coverage"]
        else:
            curves[row["task"]][row["variant"]].setdefault(row["seed"], {})[row["f_min"]] = row["coverage"]
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    legends: dict[str, list[str]] = {}
    for ax, task in zip(axes[0], tasks, strict=True):
        associated = sorted(curves[task])
        for index, container in enumerate(associated):
            per_seed = curves[task][container]
            f_min = np.array(sorted(next(iter(per_seed.values()))))
            values = np.array([[per_seed[seed][f] for f in f_min] for seed in sorted(per_seed)])
            low, median, high = np.percentile(values, [25, 50, 75], axis=0)
            colour = colours[index % len(colours)]
            ax.plot(f_min, median, color=colour, linewidth=2, label=f"{label(container)} ({len(values)})")
            ax.fill_between(f_min, low, high, color=colour, alpha=0.25, linewidth=0)
        if associated:
            read_at = min(min(next(iter(curves[task][c].values()))) for c in associated)
            ax.axvline(read_at, color="k", linestyle="--", linewidth=1)
            others = [c for c in totals[task] if c not in curves[task] and c.startswith(f"{HAND_CODED}-")]
            for marker, container in zip("osD^v<>p", sorted(others), strict=False):
                values = np.array(list(totals[task][container].values()), float)
                low, median, high = np.percentile(values, [25, 50, 75])
                ax.errorbar(
                    [read_at],
                    [median],
                    yerr=[[median - low], [high - median]],
                    fmt=marker,
                    color=GREY,
                    markersize=5,
                    capsize=3,
                    alpha=0.9,
                    label=f"{label(container)} total ({len(values)})",
                )
        ax.set_title(task)
        legends[task] = list(ax.get_legend_handles_labels()[1])
        ax.set_xlabel("minimum performance $f_{min}$")
        ax.set_ylabel(f"cells of {'x'.join(map(str, grids[task].shape))}")
        if associated:
            ax.legend(fontsize=7)
        else:
            ax.text(0.5, 0.5, "no run optimised this task", ha="center", va="center", transform=ax.transAxes)
    figure.savefig(path, dpi=120)
    plt.close(figure)
    return legends


def budget_figure(runs: list[RunResult], path: Path) -> None:
    """Figure 3: one panel per comparison of aurora_studies.claims, the claim's container
    first; an x where another container's median line crosses it."""
    plt = _pyplot()
    panels = claims.comparisons(runs)
    columns = max(1, min(3, len(panels)))
    rows = max(1, -(-len(panels) // columns))
    figure, axes = plt.subplots(
        rows, columns, figsize=(4.2 * columns, 3.3 * rows), squeeze=False, constrained_layout=True
    )
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for ax, panel in zip(axes.flat, panels, strict=False):
        curves = [claims.container_curve(runs, container, panel.quantity) for container in panel.containers]
        for index, curve in enumerate(curves):
            if curve is None:
                continue
            colour = colours[index % len(colours)]
            ax.plot(
                curve.evaluations,
                curve.median,
                color=colour,
                linewidth=2,
                label=f"{label(curve.container)} ({curve.seeds})",
            )
            ax.fill_between(curve.evaluations, curve.low, curve.high, color=colour, alpha=0.2, linewidth=0)
        first = curves[0]
        for curve in curves[1:]:
            if first is not None and curve is not None:
                for x, y in claims.crossings(first, curve):
                    ax.plot([x], [y], marker="x", color="k", markersize=7, markeredgewidth=1.5)
        ax.set_title(f"claim {' & '.join(map(str, panel.claims))}: {panel.title}", fontsize=9)
        ax.set_xlabel("evaluations")
        ax.set_ylabel(
            panel.quantity.rpartition("/")[2].replace("_", " ")
            if panel.quantity.startswith(SUMMARY_PREFIX)
            else "cells covered"
        )
        ax.legend(fontsize=7)
    for ax in list(axes.flat)[len(panels) :]:
        ax.set_visible(False)
    figure.suptitle("median and interquartile range over seeds; x: a crossing of the first line", fontsize=9)
    figure.savefig(path, dpi=120)
    plt.close(figure)


def paper_budget_figure(
    paper_folder: Path, studies: list[Path], path: Path
) -> dict[str, dict[str, tuple[list[float], list[float]]]]:
    """The roll grid across budgets: one panel per quantity (coverage, half-rolls and
    their cells), each registered paper run's value at every record as a line, and each
    study's median over seeds at its last record as a point with its interquartile range,
    in the colour of its container, on a log scale of evaluations.

    Returns what it drew: per quantity, per legend label, (evaluations, values); a
    study's point is its median."""
    drawn: dict[str, dict[str, tuple[list[float], list[float]]]] = {}
    plt = _pyplot()
    quantities = {
        "coverage": lambda record: record[f"coverage/{BUDGET_GRID}"],
        "half_rolls": lambda record: record[f"summary/{BUDGET_GRID}/half_rolls"],
        "half_roll_cells": lambda record: record[f"summary/{BUDGET_GRID}/half_roll_cells"],
    }
    finals = {
        (study, container): final_records(study, container, BUDGET_GRID)
        for study in studies
        for container in PAPER_CONTAINERS
    }
    runs = paper_runs(paper_folder)
    figure, axes = plt.subplots(1, len(quantities), figsize=(4.4 * len(quantities), 3.6), constrained_layout=True)
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    markers = "os^Dv"
    for ax, (quantity, value) in zip(axes, quantities.items(), strict=True):
        for index, container in enumerate(PAPER_CONTAINERS):
            colour = colours[index % len(colours)]
            if container in runs:
                records = [r for r in runs[container][1] if r["evaluations"] > 0]
                line = ([r["evaluations"] for r in records], [value(r) for r in records])
                name = f"{container_label(container)}, paper run"
                ax.plot(*line, color=colour, linewidth=1.5, label=name)
                drawn.setdefault(quantity, {})[name] = line
            for number, study in enumerate(studies):
                rows = finals[(study, container)]
                if not rows:
                    continue
                values = [
                    float(row["coverage"]) if quantity == "coverage" else summaries_of(row["summaries"])[quantity]
                    for row in rows
                ]
                low, median, high = np.percentile(values, [25, 50, 75])
                name = f"{container_label(container)}, {study.name} ({len(rows)})"
                ax.errorbar(
                    [int(rows[0]["evaluations"])],
                    [median],
                    yerr=[[median - low], [high - median]],
                    color=colour,
                    marker=markers[number % len(markers)],
                    linestyle="none",
                    capsize=3,
                    label=name,
                )
                drawn.setdefault(quantity, {})[name] = ([float(rows[0]["evaluations"])], [float(median)])
        ax.set_xscale("log")
        ax.set_xlabel("evaluations")
        ax.set_title(f"{BUDGET_GRID} grid: {quantity.replace('_', ' ')}", fontsize=9)
    axes[0].set_ylabel("cells or members")
    axes[-1].legend(fontsize=6, loc="upper left", bbox_to_anchor=(1.02, 1.0))
    figure.suptitle(
        f"{paper_folder.name}: one seed at every record (lines); the studies' median and "
        "interquartile range over seeds at their budgets (points, seeds in brackets)",
        fontsize=9,
    )
    figure.savefig(path, dpi=120)
    plt.close(figure)
    return drawn


def main(argv: list[str]) -> int:
    """``python -m aurora_studies.figures PAPER_FOLDER STUDY[,STUDY] OUT.png``: the
    paper-budget figure, the studies named as siblings of PAPER_FOLDER."""
    if len(argv) != 3:
        print("usage: python -m aurora_studies.figures PAPER_FOLDER STUDY[,STUDY] OUT.png", file=sys.stderr)
        return 2
    paper_folder = Path(argv[0])
    paper_budget_figure(paper_folder, [paper_folder.parent / name for name in argv[1].split(",")], Path(argv[2]))
    print(f"wrote {argv[2]}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
