"""A character's skeleton and animation read from a composed stage, for exporters and checks.

Two readers over the same ``/Shot/Cast/<Char>`` layout (DESIGN §3):
:func:`read_character` returns the arrays an exporter writes (hierarchy, rest transforms,
local rotations, root path), :func:`joint_world_positions` returns what a viewer sees —
UsdSkel's own joint transforms in world space — the reference every round trip is held to.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pxr import Usd, UsdGeom, UsdSkel

from pipeline.errors import CastError
from pipeline.usdio.skel import CAST_PATH, read_animation


@dataclass(frozen=True)
class CharacterAnimation:
    """One character's skeleton and composed animation.

    Attributes
    ----------
    name : str
        The prim name under ``/Shot/Cast``.
    joint_paths : tuple of str
        J UsdSkel joint paths, parents before children (``mixamorig_Hips/mixamorig_Spine``).
    joint_names : tuple of str
        J original joint names (``jointNames``, e.g. ``mixamorig:Hips``; the last path
        element where the skeleton authors none).
    parents : (J,) int
        Parent joint index, -1 for the root.
    rest_local : (J, 4, 4) float64
        Rest transforms local to the parent (column-vector convention), metres.
    skeleton_to_world : (4, 4) float64
        The Skeleton prim's local-to-world transform (column-vector convention).
    local_rotations : (T, J, 4) float64
        Unit quaternions (w, x, y, z) local to the parent joint.
    root_translation : (T, 3) float64
        Root joint position in skeleton space, metres.
    frames : (T,) float64
        Time codes of the samples.
    fps : float
        The stage's time codes per second.
    """

    name: str
    joint_paths: tuple
    joint_names: tuple
    parents: np.ndarray
    rest_local: np.ndarray
    skeleton_to_world: np.ndarray
    local_rotations: np.ndarray
    root_translation: np.ndarray
    frames: np.ndarray
    fps: float


def cast_names(stage: Usd.Stage) -> list[str]:
    """Return the names of the SkelRoots under ``/Shot/Cast``, in prim order."""
    cast = stage.GetPrimAtPath(CAST_PATH)
    return [prim.GetName() for prim in cast.GetChildren() if prim.IsA(UsdSkel.Root)] if cast else []


def _skeleton(stage: Usd.Stage, name: str, where: str) -> UsdSkel.Skeleton:
    names = cast_names(stage)
    if name not in names:
        hint = (f"the cast is {', '.join(names)}" if names
                else "the stage has no characters; build the shot first with `crafter-stage build SHOT`")
        raise CastError(f"no character {name!r}; {hint}", where)
    skeleton = UsdSkel.Skeleton(stage.GetPrimAtPath(f"{CAST_PATH}/{name}/Skel"))
    if not skeleton:
        raise CastError("no Skeleton here", f"{CAST_PATH}/{name}/Skel")
    return skeleton


def _parents(joint_paths) -> np.ndarray:
    index = {path: i for i, path in enumerate(joint_paths)}
    return np.array([index.get(path.rsplit("/", 1)[0], -1) if "/" in path else -1 for path in joint_paths])


def read_character(stage: Usd.Stage, name: str, where: str = "stage") -> CharacterAnimation:
    """Return a character's skeleton and animation from the composed stage.

    Parameters
    ----------
    stage : Usd.Stage
    name : str
        The character's prim name under ``/Shot/Cast``.
    where : str
        What to name in errors (the shot file).
    """
    skeleton = _skeleton(stage, name, where)
    joint_paths = tuple(str(j) for j in skeleton.GetJointsAttr().Get())
    authored_names = skeleton.GetJointNamesAttr().Get()
    joint_names = (tuple(str(n) for n in authored_names) if authored_names and len(authored_names) == len(joint_paths)
                   else tuple(p.rsplit("/", 1)[-1] for p in joint_paths))
    rest = skeleton.GetRestTransformsAttr().Get()
    if not rest or len(rest) != len(joint_paths):
        raise CastError("the skeleton has no restTransforms for every joint", str(skeleton.GetPath()))
    rotations, root, times = read_animation(stage, name)
    to_world = UsdGeom.Xformable(skeleton.GetPrim()).ComputeLocalToWorldTransform(Usd.TimeCode.Default())
    return CharacterAnimation(
        name=name, joint_paths=joint_paths, joint_names=joint_names, parents=_parents(joint_paths),
        rest_local=np.transpose(np.array(rest, dtype=np.float64), (0, 2, 1)),
        skeleton_to_world=np.array(to_world, dtype=np.float64).T,
        local_rotations=rotations.astype(np.float64), root_translation=root.astype(np.float64),
        frames=np.where(np.isnan(times), 0.0, times), fps=float(stage.GetTimeCodesPerSecond()))


def joint_world_positions(stage: Usd.Stage, name: str, frames, where: str = "stage") -> np.ndarray:
    """Return UsdSkel's world positions of a character's joints at ``frames``.

    Parameters
    ----------
    stage : Usd.Stage
    name : str
        The character's prim name under ``/Shot/Cast`` (of this stage, which may be a
        packaged export).
    frames : (F,) float
        Time codes.

    Returns
    -------
    (F, J, 3) float64
        World space, in the stage's units (metres on our shots; metersPerUnit is not
        applied), joints in the skeleton's order.
    """
    skeleton = _skeleton(stage, name, where)
    query = UsdSkel.Cache().GetSkelQuery(skeleton)
    xformable = UsdGeom.Xformable(skeleton.GetPrim())
    out = []
    for frame in frames:
        time = Usd.TimeCode(float(frame))
        to_world = np.array(xformable.ComputeLocalToWorldTransform(time), dtype=np.float64)
        skel_space = np.array(query.ComputeJointSkelTransforms(time), dtype=np.float64)
        # Row-vector matrices: a point is p @ M, so world = skel-space @ local-to-world.
        out.append((skel_space @ to_world)[:, 3, :3])
    return np.stack(out)
