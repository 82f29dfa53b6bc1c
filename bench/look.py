"""Cost of the look on the render path: vertices per character and posing frames/s, old beside new.

Posing = every rendered skinned mesh of a character at a frame, in world space, and its
smooth vertex normals (what the renderer's ``set_time`` needs before the Mitsuba update).
Old: ``UsdSkel.SkinningQuery.ComputeSkinnedPoints`` per mesh (each recomputing the skeleton's
transforms) and one-shot ``vertex_normals`` per mesh, as the renderer did at f55d1cc. New:
``pipeline.usdio.deform.SkinnedStage`` (one sparse product per skeleton and frame) and
``pipeline.body.normals.TopologyNormals`` (precomputed corner sums). Both run interleaved
over the same frames in one process, timed apart (skinning, normals); the points must agree
within 1e-6 m and the two normal computations on the same points within 1e-6.
Goal: >= 300 frames/s per dressed character for the new skinning and the new posing.

Run: ``.venv/bin/python bench/look.py [--shot SHOT] [--frames 60]``. Without ``--shot`` it
poses the default cast's rest layer (no animation); with a built shot it poses its animation.
States the load average.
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
from pipeline.body.normals import TopologyNormals, vertex_normals  # noqa: E402
from pipeline.cast.build import DEFAULT_CAST, build_cast_layer, cast_characters  # noqa: E402
from pipeline.usdio.deform import SkinnedStage, skel_bindings  # noqa: E402

GOAL_FRAMES_PER_S = 300.0
TOLERANCE = 1e-6


def _rendered_meshes(stage: Usd.Stage) -> dict[str, list]:
    """Return {character: [(mesh path, SkinningQuery, SkeletonQuery, triangles)]} of rendered skinned meshes."""
    found: dict[str, list] = {}
    for prim, skeleton_query, skinning_queries in skel_bindings(stage):
        for query in skinning_queries:
            mesh = UsdGeom.Mesh(query.GetPrim())
            if not mesh or UsdGeom.Imageable(mesh).ComputePurpose() == UsdGeom.Tokens.guide:
                continue
            triangles = np.asarray(mesh.GetFaceVertexIndicesAttr().Get(), dtype=np.int64).reshape(-1, 3)
            found.setdefault(prim.GetName(), []).append((str(mesh.GetPath()), query, skeleton_query, triangles))
    return found


def _old_points(stage, meshes, time_code):
    """Return {path: world points} through UsdSkel, mesh by mesh."""
    posed = {}
    for path, query, skeleton_query, _ in meshes:
        points = UsdGeom.Mesh(stage.GetPrimAtPath(path)).GetPointsAttr().Get(time_code)
        query.ComputeSkinnedPoints(skeleton_query.ComputeSkinningTransforms(time_code), points, time_code)
        world = np.asarray(UsdGeom.Xformable(skeleton_query.GetSkeleton().GetPrim())
                           .ComputeLocalToWorldTransform(time_code), dtype=np.float64)
        posed[path] = (np.asarray(points, dtype=np.float64) @ world[:3, :3] + world[3, :3]).astype(np.float32)
    return posed


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--shot", type=Path, help="a built shot to pose (default: the default cast at rest)")
    parser.add_argument("--frames", type=int, default=60)
    args = parser.parse_args()
    print(f"load average {os.getloadavg()[0]:.1f} at the start, {os.cpu_count()} cores")
    for character in cast_characters(DEFAULT_CAST, 0):
        garments = {g.name: len(g.points) for g in character.garments}
        print(f"{character.name} ({character.hair_style} hair): body {len(character.body.rest_vertices)} vertices"
              f" + look {sum(garments.values())} ({', '.join(f'{k} {v}' for k, v in garments.items())})")
    if args.shot:
        stage = Usd.Stage.Open(str(args.shot))
        times = np.linspace(stage.GetStartTimeCode(), stage.GetEndTimeCode(), args.frames).round()
    else:
        stage = Usd.Stage.Open(build_cast_layer(DEFAULT_CAST, 0))
        times = np.arange(args.frames, dtype=np.float64)
    characters = _rendered_meshes(stage)
    deform = SkinnedStage(stage)
    normals = {path: TopologyNormals(triangles, len(UsdGeom.Mesh(stage.GetPrimAtPath(path)).GetPointsAttr().Get()))
               for meshes in characters.values() for path, _, _, triangles in meshes}
    spent = {key: 0.0 for key in ("old_points", "new_points", "old_normals", "new_normals")}
    worst = {"points": 0.0, "normals": 0.0}
    for time_value in times:
        for name, meshes in characters.items():
            clock = [time.perf_counter()]
            old = _old_points(stage, meshes, Usd.TimeCode(float(time_value)))
            clock.append(time.perf_counter())
            new = {path: deform(path, float(time_value)) for path, _, _, _ in meshes}
            clock.append(time.perf_counter())
            old_normals = {path: vertex_normals(old[path], triangles) for path, _, _, triangles in meshes}
            clock.append(time.perf_counter())
            new_normals = {path: normals[path](new[path]) for path in new}
            clock.append(time.perf_counter())
            for key, start, stop in zip(spent, clock, clock[1:]):
                spent[key] += stop - start
            for path in old:
                worst["points"] = max(worst["points"], float(np.abs(old[path] - new[path]).max()))
                same = normals[path](old[path])
                worst["normals"] = max(worst["normals"], float(np.abs(old_normals[path] - same).max()))
    poses = len(times) * len(characters)
    rate = {key: poses / seconds for key, seconds in spent.items()}
    posing = {age: poses / (spent[f"{age}_points"] + spent[f"{age}_normals"]) for age in ("old", "new")}
    print(f"frames/s per character over {len(times)} frames of {', '.join(characters)}, every rendered skinned mesh:")
    print(f"  skinning (world points): old {rate['old_points']:.0f}, new {rate['new_points']:.0f} "
          f"({rate['new_points'] / rate['old_points']:.1f}x)")
    print(f"  smooth normals: old {rate['old_normals']:.0f}, new {rate['new_normals']:.0f}")
    print(f"  posing (points + normals): old {posing['old']:.0f}, new {posing['new']:.0f}")
    print(f"largest difference old vs new: points {worst['points']:.2e} m; normals of the same points "
          f"{worst['normals']:.2e}")
    print(f"load average {os.getloadavg()[0]:.1f} at the end")
    return finish({"new_skinning_at_least_300_frames_per_s": rate["new_points"] >= GOAL_FRAMES_PER_S,
                   "new_posing_at_least_300_frames_per_s": posing["new"] >= GOAL_FRAMES_PER_S,
                   "points_and_normals_agree_within_1e-6": max(worst.values()) <= TOLERANCE})


if __name__ == "__main__":
    sys.exit(main())
