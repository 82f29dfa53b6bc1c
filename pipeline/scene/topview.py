"""A top-view picture of a SceneGrid: walkable floor, obstacles, object boxes and paths."""
import io
from pathlib import Path
from typing import Sequence

import numpy as np

from pipeline.scene.grid import SceneGrid
from pipeline.usdio.atomic import write_bytes

SLICE_HEIGHT_M = 0.4


def plot_top_view(scene_grid: SceneGrid, out_png: Path, title: str,
                  paths: Sequence[np.ndarray] = ()) -> Path:
    """Write a PNG of the scene seen from above and return its path.

    Walkable cells are green, obstacles (SDF < 0 in a slice 0.4 m above the floor)
    grey, object boxes outlined with their labels; axes in metres. The file is
    written atomically (temp file + rename).

    Parameters
    ----------
    scene_grid : SceneGrid
    out_png : Path
        Destination ``.png``.
    title : str
        Figure title.
    paths : sequence of (k, 2) float
        Routes to draw, metres.
    """
    import matplotlib
    matplotlib.use("Agg")
    from matplotlib import pyplot as plt
    from matplotlib.patches import Rectangle

    walk, sdf = scene_grid.walkable, scene_grid.sdf
    xs = sdf.origin[0] + sdf.cell * np.arange(sdf.values.shape[0])
    ys = sdf.origin[1] + sdf.cell * np.arange(sdf.values.shape[1])
    grid_x, grid_y = np.meshgrid(xs, ys, indexing="ij")
    heights = np.column_stack([grid_x.ravel(), grid_y.ravel(), np.full(grid_x.size, SLICE_HEIGHT_M)])
    blocked = (sdf.query(heights) < 0).reshape(grid_x.shape)

    figure, axes = plt.subplots(figsize=(8, 7), dpi=110)
    half = sdf.cell / 2
    axes.imshow(np.where(blocked, 0.45, 1.0).T, origin="lower", cmap="gray", vmin=0, vmax=1,
                extent=(xs[0] - half, xs[-1] + half, ys[0] - half, ys[-1] + half))
    walk_half = walk.cell / 2
    shape = walk.walkable.shape
    overlay = np.zeros(shape[::-1] + (4,))
    overlay[walk.walkable.T] = (0.2, 0.7, 0.25, 0.55)
    axes.imshow(overlay, origin="lower", interpolation="nearest",
                extent=(walk.origin[0] - walk_half, walk.origin[0] + walk.cell * shape[0] - walk_half,
                        walk.origin[1] - walk_half, walk.origin[1] + walk.cell * shape[1] - walk_half))
    scene_area = np.ptp(xs) * np.ptp(ys)
    enclosing = 0
    for info in scene_grid.objects:
        (x0, y0, _), (x1, y1, _) = info.bounds
        axes.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, fill=False, edgecolor="tab:blue", linewidth=1))
        if (x1 - x0) * (y1 - y0) > 0.5 * scene_area:
            # Room-sized objects (floor, walls, ceiling) would all label the centre: list them
            # down the left edge instead.
            position, align = (x0 + 0.15, y1 - 0.25 - 0.22 * enclosing), "left"
            enclosing += 1
        else:
            position, align = (0.5 * (x0 + x1), 0.5 * (y0 + y1)), "center"
        axes.text(*position, info.label, ha=align, va="center", fontsize=7, color="navy",
                  bbox=dict(facecolor="white", alpha=0.6, edgecolor="none", pad=1))
    for index, path in enumerate(paths):
        path = np.asarray(path)
        axes.plot(path[:, 0], path[:, 1], "-o", color=f"C{(index + 3) % 10}", markersize=3, linewidth=1.5)
    axes.set_xlabel("x (m)")
    axes.set_ylabel("y (m)")
    axes.set_aspect("equal")
    axes.set_title(f"{title}\nwalkable {walk.area_m2():.1f} m² (green), obstacles at "
                   f"{SLICE_HEIGHT_M} m (grey)", fontsize=9)
    axes.grid(alpha=0.3)
    buffer = io.BytesIO()
    try:
        figure.savefig(buffer, format="png")
    finally:
        plt.close(figure)
    return write_bytes(Path(out_png), buffer.getvalue())
