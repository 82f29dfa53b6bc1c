"""A picture of a cast, front and side, plotted with matplotlib: ``python -m pipeline.cast.preview``."""

import sys
from pathlib import Path

import numpy as np

from pipeline.body.regions import REGION_NAMES


def _shade(body, palette, view):
    vertices = body.rest_vertices.astype(np.float64)
    triangles = vertices[body.faces]
    normals = np.cross(triangles[:, 1] - triangles[:, 0], triangles[:, 2] - triangles[:, 0])
    normals /= np.linalg.norm(normals, axis=1, keepdims=True) + 1e-12
    towards_camera = np.array({"front": (0.0, -1.0, 0.0), "side": (-1.0, 0.0, 0.0)}[view])
    light = np.array([0.3, 0.0, 0.5]) + towards_camera
    light /= np.linalg.norm(light)
    facing = normals @ towards_camera
    colours = np.array([palette[REGION_NAMES[r]] for r in body.face_regions])
    shaded = colours * (0.35 + 0.65 * np.clip(normals @ light, 0.0, 1.0))[:, None]
    depth = triangles.mean(axis=1) @ towards_camera
    keep = facing > 0
    order = np.argsort(depth[keep])
    axes = (0, 2) if view == "front" else (1, 2)
    return triangles[keep][order][:, :, axes], shaded[keep][order]


def plot_cast(characters, path):
    """Write a PNG of each character, front and side views, side by side.

    Parameters
    ----------
    characters : list[Character]
    path : str or Path
        Output PNG.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.collections import PolyCollection

    figure, axes = plt.subplots(1, 2 * len(characters), figsize=(2.6 * len(characters) * 2, 5.6), dpi=110)
    for column, character in enumerate(characters):
        for offset, view in enumerate(("front", "side")):
            axis = axes[2 * column + offset]
            polygons, colours = _shade(character.body, character.palette, view)
            axis.add_collection(PolyCollection(polygons, facecolors=colours, edgecolors=colours, linewidths=0.2))
            if view == "front":
                markers = character.body.marker_rest_positions
                axis.scatter(markers[:, 0], markers[:, 2], s=4, c="magenta", zorder=3)
            axis.set_xlim(-0.75, 0.75) if view == "front" else axis.set_xlim(0.75, -0.75)
            axis.set_ylim(-0.02, 2.0)
            axis.set_aspect("equal")
            axis.set_title(f"{character.name} ({view}, {character.body.height_m:.2f} m)", fontsize=9)
            axis.axhline(0.0, color="0.6", linewidth=0.5)
            axis.set_xticks([])
    figure.tight_layout()
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(path)
    plt.close(figure)


def main(argv=None) -> None:
    """Plot the default cast (Jack, Amy) to ``stages/cast/default_cast.png`` or the given path."""
    from pipeline.cast.build import DEFAULT_CAST, DEFAULT_SEED, cast_characters

    argv = sys.argv[1:] if argv is None else argv
    path = argv[0] if argv else "stages/cast/default_cast.png"
    plot_cast(cast_characters(DEFAULT_CAST, DEFAULT_SEED), path)
    print(path)


if __name__ == "__main__":
    main()
