"""The composed shot cut down to what an exchange file holds, as one flat USD layer.

Exporters get the characters (skeleton, animation, skinned meshes, looks) and, with
``with_scene``, the room, its lights and the cameras — flattened, so a reader needs no
value clips, sublayers or references, and without what only our checks use: the guides
(markers, collision proxy, navmesh) and the scene's data files (SDF, walkable grid). The
stage metadata (Z-up, metres, frame rate, the exported frame range) is authored on the
layer itself.
"""
from __future__ import annotations

from pxr import Sdf, Usd, UsdGeom

from pipeline.usdio.skel import CAST_PATH

#: Character children that are ours only (purpose guide): not exchanged.
GUIDE_CHILDREN = ("Markers", "Proxy")
#: Shot prims that ``with_scene`` adds to the characters.
SCENE_PATHS = ("/Shot/Scene", "/Shot/Cameras", "/Shot/Lights")


def _trim(layer: Sdf.Layer, first: float, last: float) -> None:
    """Drop time samples outside ``first``-``last`` and our data files (``crafter:*`` assets:
    the scene's SDF and walkable grid), which no exchange reader knows."""
    paths = []
    layer.Traverse(Sdf.Path.absoluteRootPath, lambda path: paths.append(path) if path.IsPropertyPath() else None)
    for path in paths:
        attribute = layer.GetAttributeAtPath(path)
        if attribute and attribute.name.startswith("crafter:") and attribute.typeName == Sdf.ValueTypeNames.Asset:
            attribute.owner.RemoveProperty(attribute)
            continue
        for time in layer.ListTimeSamplesForPath(path):
            if time < first or time > last:
                layer.EraseTimeSample(path, time)


def exchange_layer(stage: Usd.Stage, characters: list[str], first: float, last: float,
                   with_scene: bool = False) -> Sdf.Layer:
    """Return an anonymous flat layer of the shot's ``characters`` (and scene) over ``first``-``last``.

    Parameters
    ----------
    stage : Usd.Stage
        The composed shot (its root layer is reopened with a population mask).
    characters : list of str
        Names under ``/Shot/Cast``.
    first, last : float
        The exported time codes (inclusive); samples outside are dropped.
    with_scene : bool
        Also hold ``/Shot/Scene``, ``/Shot/Cameras`` and ``/Shot/Lights``.
    """
    paths = [f"{CAST_PATH}/{name}" for name in characters] + (list(SCENE_PATHS) if with_scene else [])
    masked = Usd.Stage.OpenMasked(stage.GetRootLayer(), Usd.StagePopulationMask(paths))
    layer = masked.Flatten()
    for name in characters:
        spec = layer.GetPrimAtPath(f"{CAST_PATH}/{name}")
        for child in GUIDE_CHILDREN:
            if child in spec.nameChildren:
                del spec.nameChildren[child]
    scene = layer.GetPrimAtPath("/Shot/Scene")
    if scene and "Navmesh" in scene.nameChildren:
        del scene.nameChildren["Navmesh"]
    _trim(layer, first, last)
    layer.defaultPrim = "Shot"
    layer.startTimeCode, layer.endTimeCode = first, last
    layer.timeCodesPerSecond = layer.framesPerSecond = stage.GetTimeCodesPerSecond()
    layer.pseudoRoot.SetInfo(UsdGeom.Tokens.upAxis, UsdGeom.GetStageUpAxis(stage))
    layer.pseudoRoot.SetInfo(UsdGeom.Tokens.metersPerUnit, UsdGeom.GetStageMetersPerUnit(stage))
    return layer
