"""Micro-bench of the scene grid bakes: SDF and walkable bake, SDF queries, path planning.

Run: ``.venv/bin/python bench/scene_grids.py`` (prints one line per measurement).
"""
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from pipeline.scene.grid import bake_scene_grid  # noqa: E402
from pipeline.scene.navmesh import find_path  # noqa: E402
from bench.scenarios.rooms import SDF_BOUNDS, furnished_room  # noqa: E402


def main() -> None:
    """Print bake times per room detail, SDF query throughput and path planning time."""
    for detail in (0, 3, 4):
        objects = furnished_room(detail)
        triangles = sum(len(faces) for *_, meshes in objects for _, faces in meshes)
        started = time.perf_counter()
        grid = bake_scene_grid(objects, SDF_BOUNDS)
        total = time.perf_counter() - started
        print(f"bake detail {detail}: {triangles} triangles, grid {grid.sdf.values.shape}, "
              f"sdf {grid.bake_seconds['sdf']:.2f} s, walkable {grid.bake_seconds['walkable']:.2f} s, "
              f"total {total:.2f} s")
    points = np.random.default_rng(0).uniform(SDF_BOUNDS[0], SDF_BOUNDS[1], (4_000_000, 3))
    started = time.perf_counter()
    grid.sdf.query(points)
    print(f"sdf query: {len(points) / (time.perf_counter() - started) / 1e6:.2f} M points/s")
    started = time.perf_counter()
    for _ in range(10):
        find_path(grid.walkable, [0.5, 0.5], [5.3, 4.0])
    print(f"find_path 6x5 m room: {(time.perf_counter() - started) / 10 * 1000:.1f} ms")


if __name__ == "__main__":
    main()
