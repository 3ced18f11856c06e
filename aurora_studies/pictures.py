"""Still pictures of behaviours for papers and READMEs, drawn with matplotlib from a
``Drawable`` simulator's shapes (records.EpisodeShapes): a filmstrip of one episode,
and the ground paths of a few policies' bodies over a task's grid. No display is needed."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from aurora_core.grids import Grid
from aurora_core.records import EpisodeShapes

BOX, CAPSULE, SPHERE = (0.86, 0.52, 0.22), (0.55, 0.33, 0.18), (0.25, 0.25, 0.28)
TOP = (0.98, 0.88, 0.45)  # a box's top face (its local +z), so upright and upside down differ
LIGHT = np.array([0.4, -0.3, 0.87]) / np.linalg.norm([0.4, -0.3, 0.87])


class Camera:
    """A fixed orthographic camera: it looks at the scene from ``azimuth`` degrees about z
    (0: from +x) and ``elevation`` degrees above the ground."""

    def __init__(self, azimuth: float = -60.0, elevation: float = 22.0):
        a, e = np.radians(azimuth), np.radians(elevation)
        self.towards = -np.array([np.cos(e) * np.cos(a), np.cos(e) * np.sin(a), np.sin(e)])  # into the screen
        self.right = np.array([-np.sin(a), np.cos(a), 0.0])
        self.up = np.cross(self.right, self.towards)

    def project(self, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Screen (x, y) [..., 2] and depth [...] of world points [..., 3]."""
        return np.stack([points @ self.right, points @ self.up], -1), points @ self.towards


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _scene_points(shapes: EpisodeShapes, episode: int) -> np.ndarray:
    boxes = shapes.boxes[episode]
    corners = boxes[:, :, :1] + np.concatenate([boxes[:, :, 1:], -boxes[:, :, 1:]], axis=2)
    return np.concatenate(
        [
            shapes.capsules[episode].reshape(shapes.frames, -1, 3),
            shapes.spheres[episode],
            corners.reshape(shapes.frames, -1, 3),
        ],
        axis=1,
    )


def _draw_frame(
    ax,
    shapes: EpisodeShapes,
    episode: int,
    frame: int,
    camera: Camera,
    points_per_metre: float,
    ground: tuple[float, float, float, float],
) -> None:
    """One frame: the ground's grid, the body's shadow, then its shapes, far ones first."""
    x0, x1, y0, y1 = ground
    step = 0.1
    for x in np.arange(np.floor(x0 / step) * step, x1 + step, step):
        line, _ = camera.project(np.array([[x, y0, 0.0], [x, y1, 0.0]]))
        ax.plot(*line.T, color="0.82", linewidth=0.5, zorder=0)
    for y in np.arange(np.floor(y0 / step) * step, y1 + step, step):
        line, _ = camera.project(np.array([[x0, y, 0.0], [x1, y, 0.0]]))
        ax.plot(*line.T, color="0.82", linewidth=0.5, zorder=0)

    drawn: list[tuple[float, str, Any]] = []
    capsules, spheres, boxes = (
        shapes.capsules[episode, frame],
        shapes.spheres[episode, frame],
        shapes.boxes[episode, frame],
    )
    flat = np.array([1.0, 1.0, 0.0])
    for ends, radius in zip(capsules, shapes.capsule_radius, strict=True):
        shadow, _ = camera.project(ends * flat)
        ax.plot(*shadow.T, color="0.7", linewidth=2 * radius * points_per_metre, solid_capstyle="round", zorder=1)
        screen, depth = camera.project(ends)
        drawn.append((float(depth.mean()), "capsule", (screen, radius)))
    for centre, radius in zip(spheres, shapes.sphere_radius, strict=True):
        screen, depth = camera.project(centre)
        drawn.append((float(depth), "sphere", (screen, radius)))
    for box in boxes:
        centre, halves = box[0], box[1:]
        for axis in range(3):
            for sign in (1.0, -1.0):
                normal = sign * halves[axis] / np.linalg.norm(halves[axis])
                if normal @ camera.towards >= 0:
                    continue  # faces away from the camera
                others = [halves[a] for a in range(3) if a != axis]
                face = (
                    centre
                    + sign * halves[axis]
                    + np.array([s * others[0] + t * others[1] for s, t in ((1, 1), (1, -1), (-1, -1), (-1, 1))])
                )
                screen, depth = camera.project(face)
                colour = TOP if (axis, sign) == (2, 1.0) else BOX
                drawn.append(
                    (float(depth.mean()), "face", (screen, 0.55 + 0.45 * max(0.0, float(normal @ LIGHT)), colour))
                )
        shadow_face = (
            centre * flat
            + np.array([s * halves[0] + t * halves[1] for s, t in ((1, 1), (1, -1), (-1, -1), (-1, 1))]) * flat
        )
        screen, _ = camera.project(shadow_face)
        ax.fill(*screen.T, color="0.7", zorder=1, linewidth=0)
    for order, (_, kind, item) in enumerate(sorted(drawn, key=lambda entry: -entry[0])):
        if kind == "capsule":
            screen, radius = item
            ax.plot(
                *screen.T,
                color=CAPSULE,
                linewidth=2 * radius * points_per_metre,
                solid_capstyle="round",
                zorder=2 + order,
            )
        elif kind == "sphere":
            screen, radius = item
            ax.scatter(*screen, s=(2 * radius * points_per_metre) ** 2, color=SPHERE, zorder=2 + order, linewidths=0)
        else:
            screen, shade, colour = item
            ax.fill(
                *screen.T,
                color=tuple(shade * c for c in colour),
                zorder=2 + order,
                linewidth=0.3,
                edgecolor=tuple(0.6 * c for c in BOX),
            )


def filmstrip(
    shapes: EpisodeShapes, path: Path, episode: int = 0, frames: int = 8, title: str = "", columns: int = 4
) -> None:
    """``frames`` evenly spaced frames of one episode (6 to 8 read best), each with its
    time, from one fixed camera that frames the whole episode, as a PNG."""
    if not 1 <= frames <= shapes.frames:
        raise ValueError(f"frames must be between 1 and {shapes.frames}, not {frames}")
    plt = _pyplot()
    camera = Camera()
    points = _scene_points(shapes, episode)
    screen, _ = camera.project(points.reshape(-1, 3))
    margin = 0.06
    low, high = screen.min(0) - margin, screen.max(0) + margin
    ground_points = points.reshape(-1, 3)
    ground = (
        ground_points[:, 0].min() - 0.15,
        ground_points[:, 0].max() + 0.15,
        ground_points[:, 1].min() - 0.15,
        ground_points[:, 1].max() + 0.15,
    )
    rows = -(-frames // columns)
    panel = 2.4
    span = high - low
    width = panel
    height = panel * span[1] / span[0]
    figure, axes = plt.subplots(rows, columns, figsize=(width * columns, (height + 0.3) * rows), squeeze=False)
    points_per_metre = width * 72 / span[0]
    chosen = np.linspace(0, shapes.frames - 1, frames).round().astype(int)
    for ax in axes.flat:
        ax.set_axis_off()
    for ax, frame in zip(axes.flat, chosen, strict=False):
        _draw_frame(ax, shapes, episode, int(frame), camera, points_per_metre, ground)
        ax.set_xlim(low[0], high[0])
        ax.set_ylim(low[1], high[1])
        ax.set_aspect("equal")
        ax.set_title(f"t = {(frame + 1) * shapes.frame_dt:.2f} s", fontsize=9)
    figure.suptitle(f"{title}{': ' if title else ''}a box's light face is its top", fontsize=10)
    figure.tight_layout()
    figure.savefig(path, dpi=110)
    plt.close(figure)


def ground_paths(paths: np.ndarray, labels: Sequence[str], grid: Grid | None, path: Path, title: str = "") -> None:
    """Each episode's path over the ground ([B, T, 2], start to end), drawn over ``grid``'s cells when
    the grid is two-dimensional (a task whose descriptor is where the body ends), as a PNG."""
    plt = _pyplot()
    figure, ax = plt.subplots(figsize=(5.2, 5.2))
    if grid is not None and len(grid.shape) == 2:
        for axis, draw in ((0, ax.axvline), (1, ax.axhline)):
            for edge in np.linspace(grid.low[axis], grid.high[axis], grid.shape[axis] + 1):
                draw(edge, color="0.92", linewidth=0.4, zorder=0)
        ax.set_xlim(grid.low[0], grid.high[0])
        ax.set_ylim(grid.low[1], grid.high[1])
        if grid.labels:
            ax.set_xlabel(grid.labels[0])
            ax.set_ylabel(grid.labels[1])
    else:
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
    colours = plt.get_cmap("tab10")
    for episode, label in enumerate(labels):
        xy = paths[episode]
        ax.plot(xy[:, 0], xy[:, 1], color=colours(episode % 10), linewidth=1.6, label=label)
        ax.scatter(*xy[-1], color=colours(episode % 10), s=30, zorder=3)
    ax.scatter(*paths[0, 0], color="black", marker="x", s=40, zorder=4, label="start")
    ax.set_aspect("equal")
    ax.legend(fontsize=7, loc="best")
    if title:
        ax.set_title(title, fontsize=9)
    figure.tight_layout()
    figure.savefig(path, dpi=110)
    plt.close(figure)
