"""TensorBoard: every numeric metric as a scalar, and archive pictures per task."""

from __future__ import annotations

import contextlib
import threading
from collections.abc import Iterator
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from aurora_core.plugin_api import (
    TENSORBOARD,
    RunView,
    best_fitness_grid,
    coverage_curve,
    minimum_performances,
    task_bd_key,
    task_fitness_key,
)


@dataclass
class TensorBoardReporter:
    """Scalars at every record under ``tb/``; each task's archive picture after every
    encoder update and at the end. A resumed run continues the same steps."""

    _writer: Any = field(default=None, init=False)
    _pictured_at: int | None = field(default=None, init=False)
    _failure: OSError | None = field(default=None, init=False)  # of the writer's own thread
    _previous_hook: Any = field(default=None, init=False)

    def start(self, run: RunView) -> None:
        from tensorboardX import SummaryWriter

        # A resumed run purges the steps past its checkpoint that the stopped run wrote.
        purge_step = None if run.resumed_from is None else run.resumed_from + 1
        self._writer = SummaryWriter(str(run.run_dir / TENSORBOARD), purge_step=purge_step)
        self._catch_writer_thread_failures()

    def _catch_writer_thread_failures(self) -> None:
        """tensorboardX writes events from a thread of its own, where a full disk would
        print a traceback; the failure is kept instead and raised, naming the event files'
        directory, at the next record."""
        self._previous_hook = threading.excepthook

        def hook(args):
            if not type(args.thread).__module__.startswith("tensorboardX"):
                self._previous_hook(args)
                return
            if self._failure is None and isinstance(args.exc_value, OSError):
                self._failure = args.exc_value
            # No thread drains the queue any more: later events are dropped, and one the
            # run is waiting to put is let in, so that nothing blocks on it.
            event_writer = getattr(getattr(self._writer, "file_writer", None), "event_writer", None)
            if event_writer is not None:
                event_writer._closed = True
                with contextlib.suppress(Exception):
                    while True:
                        event_writer._event_queue.get_nowait()

        threading.excepthook = hook

    def report(self, record: dict[str, Any], run: RunView) -> None:
        if self._failure is not None:
            with self._naming_failures(run):
                raise self._failure
        for name, value in record.items():
            if name != "iteration" and isinstance(value, (int, float)) and not isinstance(value, bool):
                self._writer.add_scalar(name, value, record["iteration"])
        self._coverage_curve(run, record["iteration"])
        if "encoder_loss" in record:
            self._pictures(run)
        # On disk before the runner's checkpoint, so a kill loses no step a resume skips.
        with self._naming_failures(run):
            self._writer.flush()

    def finish(self, run: RunView, interrupted: bool) -> None:
        if self._writer is None:
            return
        if self._pictured_at != run.iteration:
            self._pictures(run)
        with self._naming_failures(run):
            if self._failure is not None:
                raise self._failure
            self._writer.close()
        # Closed cleanly, its thread is gone; after a failure the hook stays, for a thread
        # that may still fail on its way out.
        threading.excepthook = self._previous_hook

    @contextlib.contextmanager
    def _naming_failures(self, run: RunView) -> Iterator[None]:
        """A failed write (a full disk) as an OSError naming the event files' directory.
        The writer is given up: its pending events cannot be written, and tensorboardX
        would otherwise retry the close at exit and print a traceback."""
        try:
            yield
        except OSError as error:
            event_writer = getattr(getattr(self._writer, "file_writer", None), "event_writer", None)
            if event_writer is not None:
                event_writer._closed = True
            self._writer = None
            raise OSError(error.errno, error.strerror or str(error), str(run.run_dir / TENSORBOARD)) from error

    def _pictures(self, run: RunView) -> None:
        arrays = run.arrays()
        for task in run.components.tasks:
            picture = grid_image(
                arrays[task_bd_key(task.name)],
                arrays[task_fitness_key(task.name)],
                task.descriptor_low,
                task.descriptor_high,
                task.grid_shape,
            )
            self._writer.add_image(f"archive/{task.name}", picture, run.iteration, dataformats="HWC")
        self._pictured_at = run.iteration

    def _coverage_curve(self, run: RunView, iteration: int) -> None:
        """The run's task's coverage against minimum performance now, as a picture: the
        curve of the paper's figure 2, from the lowest member fitness (the total
        coverage) to the highest."""
        task = run.components.task
        arrays = run.arrays()
        fitness, descriptors = arrays[task_fitness_key(task.name)], arrays[task_bd_key(task.name)]
        thresholds = minimum_performances(fitness)
        if thresholds.size == 0:
            return
        curve = coverage_curve(
            descriptors, fitness, task.descriptor_low, task.descriptor_high, task.grid_shape, thresholds
        )
        self._writer.add_image(
            f"coverage_curve/{task.name}", curve_picture(thresholds, curve, task.name), iteration, dataformats="HWC"
        )


def curve_picture(thresholds: np.ndarray, coverage: list[int], task: str) -> np.ndarray:
    """A small line plot of coverage against minimum performance, as an [H, W, 3] uint8 image."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg  # drawn in memory: no display, no pyplot
    from matplotlib.figure import Figure

    figure = Figure(figsize=(4, 3), dpi=80)
    canvas = FigureCanvasAgg(figure)
    ax = figure.subplots()
    ax.plot(thresholds, coverage, linewidth=2)
    ax.set_xlabel("minimum performance $f_{min}$")
    ax.set_ylabel(f"{task} cells covered")
    ax.set_ylim(bottom=0)
    figure.tight_layout()
    canvas.draw()
    return np.asarray(canvas.buffer_rgba())[..., :3].copy()


def grid_image(
    descriptors: np.ndarray, fitness: np.ndarray, low, high, grid_shape, pixels_per_cell: int = 4
) -> np.ndarray:
    """An HWC uint8 picture of the archive in a task's grid, each cell coloured by best fitness.

    Grids of more than two axes are nested (``nested_grid_position``).
    """
    best = best_fitness_grid(descriptors, fitness, low, high, grid_shape)
    image = np.full((*best.shape, 3), 255, np.uint8)
    filled = np.isfinite(best)
    if filled.any():
        values = best[filled]
        span = values.max() - values.min()
        image[filled] = _viridis((values - values.min()) / span if span > 0 else np.ones_like(values))
    image = np.flipud(image)  # the second descriptor axis grows upwards
    return image.repeat(pixels_per_cell, 0).repeat(pixels_per_cell, 1)


_VIRIDIS_STOPS = np.array([[68, 1, 84], [59, 82, 139], [33, 145, 140], [94, 201, 98], [253, 231, 37]], float)


def _viridis(t: np.ndarray) -> np.ndarray:
    position = np.clip(t, 0, 1) * (len(_VIRIDIS_STOPS) - 1)
    lower = np.minimum(position.astype(int), len(_VIRIDIS_STOPS) - 2)
    fraction = (position - lower)[:, None]
    colours = _VIRIDIS_STOPS[lower] * (1 - fraction) + _VIRIDIS_STOPS[lower + 1] * fraction
    return colours.astype(np.uint8)
