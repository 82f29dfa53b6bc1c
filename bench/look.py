"""Cost of the default look on the render path: vertices per character and skinning frames/s.

For the default cast (Jack, Amy): numpy LBS of the body and its look batched over the frames
(as motion and metrics skin), then the render path: it builds the cast layer, translates it with the renderer's
``StageScene`` and times ``set_time``'s posing (UsdSkel skinning of every skinned mesh, smooth
normals, Mitsuba buffer updates before ``params.update``), per character, once with the body
alone (the garments deactivated: the cast as it was before the look) and once dressed.
Goal: >= 300 frames/s per character dressed, on both.

Run: ``.venv/bin/python bench/look.py [--frames 60]`` (a few seconds; states the load average).
"""
import argparse
import os
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from pxr import Usd, UsdGeom  # noqa: E402

from bench.scenarios.goals import finish  # noqa: E402
from pipeline.body.skinning import skin_points  # noqa: E402
from pipeline.cast.build import DEFAULT_CAST, build_cast_layer, cast_characters  # noqa: E402
from pipeline.render.translate import StageScene  # noqa: E402

GOAL_FRAMES_PER_S = 300.0


def _stage(layer, dressed: bool) -> Usd.Stage:
    stage = Usd.Stage.CreateInMemory()
    stage.GetRootLayer().subLayerPaths.append(layer.identifier)
    UsdGeom.SetStageUpAxis(stage, UsdGeom.Tokens.z)
    if not dressed:
        for character in cast_characters(DEFAULT_CAST, 0):
            for garment in character.garments:
                stage.GetPrimAtPath(f"/Shot/Cast/{character.name}/{garment.name}").SetActive(False)
    return stage


def _frames_per_second(stage: Usd.Stage, frames: int) -> float:
    scene = StageScene(stage, 0, (64, 36))
    scene.set_time(0)
    pose_s = sum(scene.set_time(float(t))["pose_s"] for t in range(frames))
    return frames * len(DEFAULT_CAST) / pose_s


def _lbs_frames_per_second(character, frames: int) -> float:
    """Return numpy LBS frames/s of the body and every garment of one character in one batched call."""
    body = character.body
    meshes = [(body.rest_vertices, body.skin_indices, body.skin_weights)] + \
        [(g.points, g.skin_indices, g.skin_weights) for g in character.garments]
    width = max(indices.shape[1] for _, indices, _ in meshes)
    rest = np.concatenate([points for points, _, _ in meshes])
    indices = np.concatenate([np.pad(i, ((0, 0), (0, width - i.shape[1]))) for _, i, _ in meshes])
    weights = np.concatenate([np.pad(w, ((0, 0), (0, width - w.shape[1]))) for _, _, w in meshes])
    world = np.broadcast_to(body.bind_transforms, (frames, body.joint_count, 4, 4))
    started = time.perf_counter()
    skin_points(body, world, rest, indices, weights)
    return frames / (time.perf_counter() - started)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=60)
    args = parser.parse_args()
    print(f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")
    for character in cast_characters(DEFAULT_CAST, 0):
        garments = {g.name: len(g.points) for g in character.garments}
        print(f"{character.name} ({character.hair_style} hair): body {len(character.body.rest_vertices)} vertices"
              f" + look {sum(garments.values())} ({', '.join(f'{k} {v}' for k, v in garments.items())})")
        print(f"  numpy LBS of body + look, {args.frames * 5} frames batched: "
              f"{_lbs_frames_per_second(character, args.frames * 5):.0f} frames/s")
    layer = build_cast_layer(DEFAULT_CAST, 0)
    bare = _frames_per_second(_stage(layer, dressed=False), args.frames)
    dressed = _frames_per_second(_stage(layer, dressed=True), args.frames)
    print(f"render-path posing (UsdSkel + normals + buffer copies), frames/s per character: "
          f"body only {bare:.0f}, dressed {dressed:.0f}")
    lbs = min(_lbs_frames_per_second(c, args.frames * 5) for c in cast_characters(DEFAULT_CAST, 0))
    return finish({"dressed_lbs_at_least_300_frames_per_s": lbs >= GOAL_FRAMES_PER_S,
                   "dressed_render_posing_at_least_300_frames_per_s": dressed >= GOAL_FRAMES_PER_S})


if __name__ == "__main__":
    sys.exit(main())
