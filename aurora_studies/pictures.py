"""Still pictures of behaviours for papers and READMEs, drawn with matplotlib from a
``Drawable`` simulator's shapes (records.EpisodeShapes): a filmstrip of one episode,
and the ground paths of a few policies' bodies over a task's grid. No display is needed."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np

from aurora_core.grids import Grid
from aurora_core.records import EpisodeShapes

BOX, CAPSULE, SPHERE = (0.86, 0.52, 0.22), (0.55, 0.33, 0.18), (0.25, 0.25, 0.28)
CYLINDER, ELLIPSOID = (0.42, 0.52, 0.62), (0.50, 0.62, 0.40)
OUTLINE = np.linspace(0, 2 * np.pi, 32, endpoint=False)  # angles of a drawn circle's points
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


def _corners(solids: np.ndarray) -> np.ndarray:
    """[..., 6, 3]: a box's or ellipsoid's centre plus and minus each half-axis ([..., 4, 3])."""
    return solids[..., :1, :] + np.concatenate([solids[..., 1:, :], -solids[..., 1:, :]], axis=-2)


def _scene_points(shapes: EpisodeShapes, episode: int) -> np.ndarray:
    frames = shapes.frames
    return np.concatenate(
        [
            shapes.capsules[episode].reshape(frames, -1, 3),
            shapes.spheres[episode],
            _corners(shapes.boxes[episode]).reshape(frames, -1, 3),
            shapes.cylinders[episode].reshape(frames, -1, 3),
            _corners(shapes.ellipsoids[episode]).reshape(frames, -1, 3),
        ],
        axis=1,
    )


def _circle(centre: np.ndarray, axis: np.ndarray, radius: float) -> np.ndarray:
    """[32, 3] points of the circle of ``radius`` about ``centre`` in the plane normal to ``axis``."""
    normal = axis / np.linalg.norm(axis)
    helper = np.array([1.0, 0.0, 0.0]) if abs(normal[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    first = np.cross(normal, helper)
    first /= np.linalg.norm(first)
    second = np.cross(normal, first)
    return centre + radius * (np.cos(OUTLINE)[:, None] * first + np.sin(OUTLINE)[:, None] * second)


def _ellipse(centre: np.ndarray, axes: np.ndarray) -> np.ndarray:
    """[32, 2] outline of the 2-D image ``centre`` + ``axes`` u of the unit sphere (``axes`` [2, 3])."""
    spread, turn = np.linalg.eigh(axes @ axes.T)
    unit_circle = np.stack([np.cos(OUTLINE), np.sin(OUTLINE)])
    return (centre[:, None] + (turn * np.sqrt(np.maximum(spread, 0.0))) @ unit_circle).T


def convex_hull(points: np.ndarray) -> np.ndarray:
    """The convex hull of 2-D points [N, 2], counter-clockwise (Andrew's monotone chain)."""
    ordered = sorted(map(tuple, points))

    def half(sequence):
        kept: list[tuple[float, float]] = []
        for point in sequence:
            while len(kept) >= 2 and (
                (kept[-1][0] - kept[-2][0]) * (point[1] - kept[-2][1])
                - (kept[-1][1] - kept[-2][1]) * (point[0] - kept[-2][0])
                <= 0
            ):
                kept.pop()
            kept.append(point)
        return kept[:-1]

    return np.array(half(ordered) + half(reversed(ordered)))


# A solid to paint, far ones first: its depth, and its calls of the axes' methods (name,
# positional arguments, keyword arguments), each made with the solid's z-order.
Painting = tuple[float, list[tuple[str, tuple, dict]]]
FLAT = np.array([1.0, 1.0, 0.0])  # onto the ground: a shadow straight below
SHADOW = "0.7"


def _edge(colour: tuple[float, float, float]) -> tuple[float, ...]:
    return tuple(0.6 * c for c in colour)


def _capsules_and_spheres(ax, shapes: EpisodeShapes, at: tuple[int, int], camera: Camera, scale: float):
    paintings: list[Painting] = []
    for ends, radius in zip(shapes.capsules[at], shapes.capsule_radius, strict=True):
        shadow, _ = camera.project(ends * FLAT)
        ax.plot(*shadow.T, color=SHADOW, linewidth=2 * radius * scale, solid_capstyle="round", zorder=1)
        screen, depth = camera.project(ends)
        style = {"color": CAPSULE, "linewidth": 2 * radius * scale, "solid_capstyle": "round"}
        paintings.append((float(depth.mean()), [("plot", tuple(screen.T), style)]))
    for centre, radius in zip(shapes.spheres[at], shapes.sphere_radius, strict=True):
        screen, depth = camera.project(centre)
        style = {"s": (2 * radius * scale) ** 2, "color": SPHERE, "linewidths": 0}
        paintings.append((float(depth), [("scatter", tuple(screen), style)]))
    return paintings


def _boxes(ax, shapes: EpisodeShapes, at: tuple[int, int], camera: Camera) -> list[Painting]:
    """Each box's faces towards the camera, its top face lighter, and its shadow."""
    corners = np.array([(1, 1), (1, -1), (-1, -1), (-1, 1)])
    paintings: list[Painting] = []
    for box in shapes.boxes[at]:
        centre, halves = box[0], box[1:]
        for axis in range(3):
            others = np.stack([halves[a] for a in range(3) if a != axis])
            for sign in (1.0, -1.0):
                normal = sign * halves[axis] / np.linalg.norm(halves[axis])
                if normal @ camera.towards >= 0:
                    continue  # faces away from the camera
                screen, depth = camera.project(centre + sign * halves[axis] + corners @ others)
                colour = TOP if (axis, sign) == (2, 1.0) else BOX
                shaded = tuple((0.55 + 0.45 * max(0.0, float(normal @ LIGHT))) * c for c in colour)
                style = {"color": shaded, "linewidth": 0.3, "edgecolor": _edge(BOX)}
                paintings.append((float(depth.mean()), [("fill", tuple(screen.T), style)]))
        shadow, _ = camera.project(centre * FLAT + (corners @ halves[:2]) * FLAT)
        ax.fill(*shadow.T, color=SHADOW, zorder=1, linewidth=0)
    return paintings


def _cylinders(ax, shapes: EpisodeShapes, at: tuple[int, int], camera: Camera) -> list[Painting]:
    """Each cylinder's outline (the hull of its two end circles), the end face towards
    the camera over it, and its shadow."""
    paintings: list[Painting] = []
    for ends, radius in zip(shapes.cylinders[at], shapes.cylinder_radius, strict=True):
        rims = np.concatenate([_circle(end, ends[1] - ends[0], float(radius)) for end in ends])
        ax.fill(*convex_hull(camera.project(rims * FLAT)[0]).T, color=SHADOW, zorder=1, linewidth=0)
        screen, depth = camera.project(rims)
        axis = (ends[1] - ends[0]) / np.linalg.norm(ends[1] - ends[0])
        near_end = 1 if axis @ camera.towards < 0 else 0
        cap = screen[near_end * len(OUTLINE) : (near_end + 1) * len(OUTLINE)]
        # The side is lit most where the light meets it square: across the axis.
        side = tuple((0.55 + 0.45 * float(np.sqrt(max(0.0, 1 - (axis @ LIGHT) ** 2)))) * c for c in CYLINDER)
        calls = [
            ("fill", tuple(convex_hull(screen).T), {"color": side, "linewidth": 0}),
            ("fill", tuple(cap.T), {"color": CYLINDER, "linewidth": 0.3, "edgecolor": _edge(CYLINDER)}),
        ]
        paintings.append((float(depth.mean()), calls))
    return paintings


def _ellipsoids(ax, shapes: EpisodeShapes, at: tuple[int, int], camera: Camera) -> list[Painting]:
    """Each ellipsoid's outline (the image of its surface on the screen) and its shadow."""
    projection = np.stack([camera.right, camera.up])
    paintings: list[Painting] = []
    for ellipsoid in shapes.ellipsoids[at]:
        centre, semi_axes = ellipsoid[0], ellipsoid[1:].T  # one semi-axis per column
        shadow = _ellipse(centre[:2], semi_axes[:2])
        ax.fill(*camera.project(np.column_stack([shadow, np.zeros(len(shadow))]))[0].T, color=SHADOW, zorder=1, lw=0)
        screen, depth = camera.project(centre)
        outline = _ellipse(screen, projection @ semi_axes)
        style = {"color": ELLIPSOID, "linewidth": 0.3, "edgecolor": _edge(ELLIPSOID)}
        paintings.append((float(depth), [("fill", tuple(outline.T), style)]))
    return paintings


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
    at = (episode, frame)
    paintings = [
        *_capsules_and_spheres(ax, shapes, at, camera, points_per_metre),
        *_boxes(ax, shapes, at, camera),
        *_cylinders(ax, shapes, at, camera),
        *_ellipsoids(ax, shapes, at, camera),
    ]
    for order, (_, calls) in enumerate(sorted(paintings, key=lambda painting: -painting[0])):
        for method, arguments, style in calls:
            getattr(ax, method)(*arguments, zorder=2 + order, **style)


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
    meshes = int(shapes.mesh_boxes.sum())
    drawn_as = f"; a mesh is drawn as its bounding box ({meshes} here)" if meshes else ""
    figure.suptitle(f"{title}{': ' if title else ''}a box's light face is its top{drawn_as}", fontsize=10)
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
