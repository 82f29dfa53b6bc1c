"""Export a character's composed animation onto another UsdSkel rig (beyond the paper's
manual Blender retarget): joint-name mapping, rest-pose compensation, unit and up-axis
conversion. The result is a layer that sublayers the rig and binds a new SkelAnimation.
"""
from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np
from pxr import Sdf, Usd, UsdGeom, UsdSkel

from pipeline.cast.retarget import retarget
from pipeline.errors import CastError
from pipeline.usdio.atomic import save_layer
from pipeline.usdio.open import open_stage
from pipeline.usdio.skel import read_animation, write_animation

# Our skeleton space is Z-up; a Y-up rig's space is ours turned -90 degrees about X.
Z_UP_TO_Y_UP = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]])


def _skeleton(stage: Usd.Stage, where: str) -> UsdSkel.Skeleton:
    for prim in stage.Traverse():
        if prim.IsA(UsdSkel.Skeleton):
            return UsdSkel.Skeleton(prim)
    raise CastError("holds no Skeleton prim to export onto", where)


def _rest_local(skeleton: UsdSkel.Skeleton) -> np.ndarray:
    # USD matrices are row-vector; retarget works with column vectors.
    rest = skeleton.GetRestTransformsAttr().Get()
    if not rest:
        raise CastError("the skeleton has no restTransforms", str(skeleton.GetPath()))
    return np.transpose(np.array(rest, dtype=np.float64), (0, 2, 1))


def read_name_map(path: Path) -> dict[str, str]:
    """Return ``{our joint name: rig joint name}`` from a JSON file."""
    try:
        mapping = json.loads(Path(path).read_text())
    except (OSError, ValueError) as error:
        raise CastError(f"cannot read the joint map ({error.__class__.__name__}); expected a JSON object "
                        'like {"mixamorig_Hips": "pelvis"}', str(path)) from None
    if not isinstance(mapping, dict):
        raise CastError('the joint map must be a JSON object like {"mixamorig_Hips": "pelvis"}', str(path))
    return mapping


def export_animation(shot_path: Path, character: str, rig_path: Path, out_path: Path,
                     name_map: dict[str, str] | None = None) -> Path:
    """Write ``out_path``: the rig with ``character``'s animation bound to its skeleton.

    Parameters
    ----------
    shot_path, rig_path : Path
        The built shot and a USD file holding the target Skeleton.
    name_map : dict, optional
        Our joint name -> rig joint name; default: mixamo names, ignoring namespaces.

    Returns
    -------
    Path
        ``out_path``, which sublayers ``rig_path`` (relative) and adds
        ``<Skeleton>_<character>Anim``, bound as the skeleton's animation source.
    """
    stage = open_stage(shot_path)
    if not stage.GetPrimAtPath(f"/Shot/Cast/{character}"):
        names = [p.GetName() for p in (stage.GetPrimAtPath("/Shot/Cast").GetChildren()
                                       if stage.GetPrimAtPath("/Shot/Cast") else [])]
        raise CastError(f"no character {character!r}; the cast is {', '.join(names) or 'empty'}", str(shot_path))
    source = UsdSkel.Skeleton(stage.GetPrimAtPath(f"/Shot/Cast/{character}/Skel"))
    rotations, root, times = read_animation(stage, character)
    rig = open_stage(rig_path)
    target = _skeleton(rig, str(rig_path))
    target_joints = [str(j) for j in target.GetJointsAttr().Get()]
    axes = Z_UP_TO_Y_UP if UsdGeom.GetStageUpAxis(rig) == UsdGeom.Tokens.y else np.eye(3)
    target_rest = _rest_local(target)
    target_rotations, target_root = retarget([str(j) for j in source.GetJointsAttr().Get()], _rest_local(source),
                                             rotations, root, target_joints, target_rest, name_map, axes)
    layer = Sdf.Layer.CreateAnonymous(".usda")
    layer.subLayerPaths.append(os.path.relpath(Path(rig_path).resolve(), Path(out_path).resolve().parent))
    layer.timeCodesPerSecond = layer.framesPerSecond = stage.GetTimeCodesPerSecond()
    if not np.isnan(times[0]):
        layer.startTimeCode, layer.endTimeCode = float(times[0]), float(times[-1])
    anim_path = target.GetPath().GetParentPath().AppendChild(f"{target.GetPrim().GetName()}_{character}Anim")
    write_animation(layer, str(anim_path), target_joints, target_rotations, target_root,
                    None if np.isnan(times[0]) else times, target_rest[:, :3, 3], define=True)
    skeleton_spec = Sdf.CreatePrimInLayer(layer, target.GetPath())
    source_rel = Sdf.RelationshipSpec(skeleton_spec, UsdSkel.Tokens.skelAnimationSource)
    source_rel.targetPathList.explicitItems = [anim_path]
    skeleton_spec.SetInfo("apiSchemas", Sdf.TokenListOp.Create(prependedItems=["SkelBindingAPI"]))
    return save_layer(layer, Path(out_path))
