"""The lighting module: the set's sitcom rig as UsdLux -> ``lights.usda`` (issue 17 §2).

Reads the composed scene (its object table: the room's floor and ceiling, the seats' facing, the
lamps) and authors under ``/Shot/Lights``: ``Key``, ``Fill`` and ``Back`` rect lights and one warm
``Practical_<NN>`` sphere per lamp (``pipeline.lighting.rig``). A scene sphere light inside a
lamp is deactivated here, since the practical replaces it. The layer sits above the scene
(strength 35), so muting it in usdview shows the scene's own lights alone.
"""
from __future__ import annotations

import numpy as np
from pxr import Gf, Sdf, Usd, UsdGeom, UsdLux

from pipeline.errors import SceneError
from pipeline.graph import BuildContext, Module, Output
from pipeline.shot import Shot

LIGHTS_PATH = Sdf.Path("/Shot/Lights")


def lighting_params(shot: Shot) -> dict:
    """Return the shot parameters the rig depends on (none beyond the scene layer)."""
    return {}


def set_bounds(objects) -> np.ndarray:
    """Return the set's interior ``[[xmin, ymin, floor], [xmax, ymax, ceiling]]`` (m) from its objects.

    The floor's footprint and the ceiling's underside when the scene labels them; else the
    union of every object's bounds.
    """
    by_label = {o.label: o.bounds for o in objects}
    if not objects:
        raise SceneError("the scene has no labelled objects to light", "/Shot/Scene")
    union = np.array([np.min([o.bounds[0] for o in objects], axis=0), np.max([o.bounds[1] for o in objects], axis=0)])
    bounds = union.copy()
    if "floor" in by_label:
        bounds[0, :2], bounds[1, :2] = by_label["floor"][0, :2], by_label["floor"][1, :2]
        bounds[0, 2] = by_label["floor"][1, 2]
    if "ceiling" in by_label:
        bounds[1, 2] = by_label["ceiling"][0, 2]
    return bounds


def build_lighting(context: BuildContext) -> Output:
    """Build ``lights.usda``: the sitcom rig of the composed scene."""
    from pipeline.lighting.rig import LAMP_LABELS, audience_direction, sitcom_rig
    from pipeline.scene.load import object_table

    stage = context.input_stage("scene")
    objects = object_table(stage)
    facings = [o.affordance["facing"] for o in objects if o.affordance and "sit" in o.affordance["kinds"]]
    lamps = [o.bounds for o in objects if o.label in LAMP_LABELS]
    rig = sitcom_rig(set_bounds(objects), audience_direction(facings), lamps)

    layer = Sdf.Layer.CreateAnonymous(".usda")
    out = Usd.Stage.Open(layer)
    UsdGeom.SetStageUpAxis(out, UsdGeom.Tokens.z)
    UsdGeom.SetStageMetersPerUnit(out, 1.0)
    out.OverridePrim("/Shot")
    out.DefinePrim(LIGHTS_PATH, "Scope")
    for light in rig:
        path = LIGHTS_PATH.AppendChild(light.name)
        if light.kind == "rect":
            lux = UsdLux.RectLight.Define(out, path)
            lux.CreateWidthAttr(float(light.size[0]))
            lux.CreateHeightAttr(float(light.size[1]))
        else:
            lux = UsdLux.SphereLight.Define(out, path)
            lux.CreateRadiusAttr(float(light.size[0]))
        lux.CreateIntensityAttr(float(light.intensity))
        lux.CreateEnableColorTemperatureAttr(True)
        lux.CreateColorTemperatureAttr(float(light.kelvin))
        UsdGeom.Xformable(lux).AddTransformOp().Set(Gf.Matrix4d(light.transform.T.tolist()))
    cache = UsdGeom.XformCache()
    scene_lights = stage.GetPrimAtPath(LIGHTS_PATH)
    for prim in (scene_lights.GetChildren() if scene_lights else []):
        if not prim.IsA(UsdLux.SphereLight):
            continue
        position = np.array(cache.GetLocalToWorldTransform(prim).ExtractTranslation())
        if any(np.all(position >= lamp[0] - 0.05) and np.all(position <= lamp[1] + 0.05) for lamp in lamps):
            out.OverridePrim(prim.GetPath()).SetActive(False)
    return Output(layer=layer)


LIGHTING = Module(name="lighting", version="1", layer="lights.usda", strength=35, inputs=("scene",),
                  params=lighting_params, build=build_lighting)
