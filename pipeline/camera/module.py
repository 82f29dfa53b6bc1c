"""Graph entry of the camera module: automatic coverage -> ``camera.usda``.

The layer sits below motion in the stack (strength 40, DESIGN §2) but is built last:
it reads the final composed animation, so its inputs are scene, orders, cast, motion
and whichever of the animation override modules (sync, collision, feet, hands) are
registered before it.
"""
from __future__ import annotations

from typing import Sequence

from pipeline.graph import BuildContext, Module, Output
from pipeline.memo import Memo, digest_value
from pipeline.shot import Shot

#: Keyframe costs kept for the next build (:class:`pipeline.memo.Memo`), under ``camera/``.
COSTS_DIR = ".costs"
#: Modules the camera reads when registered: the scene, the orders, the cast and every
#: layer that shapes the composed animation.
SOURCES = ("scene", "orders", "cast", "motion", "sync", "collision", "feet", "hands")


def camera_params(shot: Shot) -> dict:
    """Return the shot parameters the cameras depend on."""
    return {"fps": shot.params.fps}


def build_camera(context: BuildContext) -> Output:
    """Graph entry: plan the coverage of the composed shot and author its cameras."""
    from pipeline.camera.coverage import plan_coverage
    from pipeline.camera.layer import TRACKS_LAYER, coverage_layers
    from pipeline.camera.subjects import read_subjects
    from pipeline.usdio.skel import read_bodies
    from pipeline.plot.module import read_orders
    from pipeline.scene.load import load_scene_grid

    stage = context.composed_inputs()
    fps = context.params["fps"]
    characters = read_orders(stage)["characters"]
    last_order = max([row["endFrame"] for rows in characters.values() for row in rows] + [0])
    bodies = read_bodies(stage)
    subjects = read_subjects(stage, bodies, last_order + 1)
    frames = max([last_order + 1] + [len(s.head) for s in subjects.values()])
    sdf = load_scene_grid(stage).sdf
    memo = Memo(context.layers_dir / "camera" / COSTS_DIR, _cost_salt(sdf, fps))
    coverage = plan_coverage(characters, subjects, sdf, fps, frames, memo)
    memo.save()
    layer, tracks = coverage_layers(coverage, fps)
    return Output(layer=layer, sublayers={TRACKS_LAYER: tracks})


def _cost_salt(sdf, fps: float) -> str:
    """Return what every keyframe cost shares: the camera code, the frame rate and the SDF by value."""
    import hashlib
    import json

    from pipeline.provenance import code_record

    digest = hashlib.sha256()
    digest_value(sdf, digest)
    return json.dumps({"code": code_record(__name__), "fps": fps, "sdf": digest.hexdigest()}, sort_keys=True)


def camera_module(upstream: Sequence[Module]) -> Module:
    """Return the camera module reading whichever of ``SOURCES`` are in ``upstream``.

    Parameters
    ----------
    upstream : sequence of Module
        The modules registered before the camera.
    """
    return Module(name="camera", version="4", layer="camera.usda", strength=40,
                  inputs=tuple(m.name for m in upstream if m.name in SOURCES),
                  params=camera_params, build=build_camera)
