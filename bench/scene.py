"""Scene module benchmark: build time per preset and SDF query throughput (points/s).

Run: ``.venv/bin/python bench/scene.py`` (``make bench`` runs every bench script).
"""
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from pxr import Usd

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from pipeline.graph import build  # noqa: E402
from pipeline.modules import registry  # noqa: E402
from pipeline.scene.load import load_scene_grid  # noqa: E402
from pipeline.shot import Shot, ShotParams, create_shot  # noqa: E402

PRESETS = ("living_room", "bedroom", "cafe")


def main() -> None:
    print(f"{'preset':<12} {'build s':>8} {'rebuild s':>9} {'sdf cells':>12} {'walkable m2':>11} "
          f"{'query Mpts/s':>12}")
    with tempfile.TemporaryDirectory() as tmp:
        for preset in PRESETS:
            path = create_shot(Path(tmp) / preset / "shot.usda", ShotParams(scene_preset=preset))
            started = time.perf_counter()
            build(Shot(path), registry())
            built = time.perf_counter() - started
            started = time.perf_counter()
            build(Shot(path), registry())
            rebuilt = time.perf_counter() - started
            grid = load_scene_grid(Usd.Stage.Open(str(path)))
            lo = grid.sdf.origin
            hi = lo + (np.array(grid.sdf.values.shape) - 1) * grid.sdf.cell
            points = np.random.default_rng(0).uniform(lo, hi, size=(1_000_000, 3))
            grid.sdf.query(points[:1000])
            started = time.perf_counter()
            grid.sdf.query(points)
            rate = len(points) / (time.perf_counter() - started)
            print(f"{preset:<12} {built:8.2f} {rebuilt:9.3f} {grid.sdf.values.size:12,d} "
                  f"{grid.walkable.area_m2():11.2f} {rate / 1e6:12.2f}")


if __name__ == "__main__":
    main()
