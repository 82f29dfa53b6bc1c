"""Read a built scene back from a composed stage: grids, object table, checks."""
from __future__ import annotations

from pathlib import Path

import numpy as np
from pxr import Usd, UsdGeom, UsdSemantics

from pipeline.errors import SceneError
from pipeline.scene.doors import Doorway
from pipeline.scene.grid import ObjectInfo, SceneGrid, place_rows
from pipeline.scene.navmesh import WalkableGrid
from pipeline.scene.rooms import ROOMS_PATH, Place
from pipeline.scene.sdf import SdfGrid, load_array

SCENE_PATH = "/Shot/Scene"


def _scene_prim(stage: Usd.Stage) -> Usd.Prim:
    prim = stage.GetPrimAtPath(SCENE_PATH)
    if not prim or not prim.HasAPI("CrafterSceneAPI"):
        raise SceneError("has no built scene (/Shot/Scene with CrafterSceneAPI); run `crafter-stage build`",
                         stage.GetRootLayer().identifier)
    return prim


def _asset(prim: Usd.Prim, name: str) -> Path:
    asset = prim.GetAttribute(name).Get()
    path = Path(asset.resolvedPath) if asset and asset.resolvedPath else None
    if path is None or not path.exists():
        raise SceneError(f"{name} names {asset.path if asset else 'nothing'}, which does not exist; "
                         "rebuild with `crafter-stage build --force`", str(prim.GetPath()))
    return path


def scene_title(stage: Usd.Stage) -> str:
    """Return the built scene's name: the preset's, or the imported file's stem."""
    name = _scene_prim(stage).GetAttribute("crafter:sceneName")
    return str(name.Get()) if name and name.Get() else "scene"


def object_table(stage: Usd.Stage) -> list[ObjectInfo]:
    """Return every labelled object under /Shot/Scene with its world bounds and affordance."""
    bbox_cache = UsdGeom.BBoxCache(Usd.TimeCode.Default(), [UsdGeom.Tokens.default_, UsdGeom.Tokens.render])
    objects = []
    for prim in _scene_prim(stage).GetChildren():
        if not prim.HasAPI(UsdSemantics.LabelsAPI, "class"):
            continue
        labels = UsdSemantics.LabelsAPI(prim, "class").GetLabelsAttr().Get() or []
        box = bbox_cache.ComputeWorldBound(prim).ComputeAlignedRange()
        bounds = np.array([box.GetMin(), box.GetMax()], dtype=float)
        affordance = None
        if prim.HasAPI("CrafterAffordanceAPI"):
            affordance = {
                "kinds": list(prim.GetAttribute("crafter:affordances").Get() or []),
                "seat_height_m": float(prim.GetAttribute("crafter:seatHeight").Get()),
                "surface": np.asarray(prim.GetAttribute("crafter:seatSurface").Get(), dtype=float),
                "facing": np.asarray(prim.GetAttribute("crafter:facing").Get(), dtype=float),
            }
        objects.append(ObjectInfo(prim.GetName(), str(labels[0]) if labels else prim.GetName().lower(),
                                  str(prim.GetPath()), bounds, affordance, _doorway(prim)))
    return objects


def _doorway(prim: Usd.Prim) -> Doorway | None:
    """Return the doorway the scene module authored on a door prim, None elsewhere."""
    centre = prim.GetAttribute("crafter:doorwayCentre")
    if not centre or not centre.HasAuthoredValue():
        return None
    value = {name: prim.GetAttribute(f"crafter:doorway{name}").Get()
             for name in ("Centre", "Inward", "Width", "Depth", "Open", "Outer")}
    return Doorway(str(prim.GetPath()), np.array(value["Centre"], dtype=float), np.array(value["Inward"], dtype=float),
                   float(value["Width"]), float(value["Depth"]), bool(value["Open"]), bool(value["Outer"]))


def place_table(stage: Usd.Stage) -> list[Place]:
    """Return the rooms' places the scene module authored under ``/Shot/Scene/Rooms`` (none for a scene
    built before rooms were)."""
    rooms = stage.GetPrimAtPath(ROOMS_PATH)
    places = []
    for prim in (rooms.GetChildren() if rooms else []):
        words = UsdSemantics.LabelsAPI(prim, "room").GetLabelsAttr().Get() or []
        anchors = prim.GetRelationship("crafter:roomAnchors").GetTargets()
        places.append(Place(prim.GetName(), str(words[0]), int(prim.GetAttribute("crafter:roomIndex").Get()),
                            tuple(path.name for path in anchors)))
    return places


def load_scene_grid(stage: Usd.Stage) -> SceneGrid:
    """Return the scene's walkable grid, SDF, object table and rooms from a composed stage."""
    prim = _scene_prim(stage)
    thin = prim.GetAttribute("crafter:sdfThin")
    sdf = SdfGrid.load(_asset(prim, "crafter:sdf"),
                       origin=np.array(prim.GetAttribute("crafter:sdfOrigin").Get(), dtype=float),
                       cell=float(prim.GetAttribute("crafter:sdfCell").Get()),
                       thin_npy=_asset(prim, "crafter:sdfThin") if thin and thin.HasAuthoredValue() else None)
    walkable = WalkableGrid.load(_asset(prim, "crafter:walkable"),
                                 origin=np.array(prim.GetAttribute("crafter:walkableOrigin").Get(), dtype=float),
                                 cell=float(prim.GetAttribute("crafter:walkableCell").Get()),
                                 agent_radius=float(prim.GetAttribute("crafter:agentRadius").Get()))
    rooms = prim.GetAttribute("crafter:rooms")
    if not rooms or not rooms.HasAuthoredValue():
        return SceneGrid(walkable=walkable, sdf=sdf, objects=object_table(stage))
    regions = load_array(_asset(prim, "crafter:rooms"), ndim=2, dtype=np.int16)
    return SceneGrid(walkable=walkable, sdf=sdf, objects=object_table(stage), regions=regions,
                     places=place_rows(regions, walkable, place_table(stage)))


def describe(grid: SceneGrid) -> dict:
    """Return the ``crafter-stage objects --json`` document for a scene grid (its rooms' places too)."""
    def affordance_json(found):
        if found is None:
            return None
        return {"kinds": found["kinds"], "seat_height_m": round(found["seat_height_m"], 4),
                "surface": np.round(found["surface"], 4).tolist(),
                "facing": np.round(found["facing"], 4).tolist()}

    return {
        "objects": [{"path": o.prim_path, "name": o.name, "label": o.label,
                     "bounds": np.round(o.bounds, 4).tolist(),
                     "affordance": affordance_json(o.affordance),
                     **({"doorway": o.doorway.to_json()} if o.doorway is not None else {})} for o in grid.objects],
        "navmesh": {"area_m2": round(float(grid.walkable.area_m2()), 4),
                    "shape": list(grid.walkable.walkable.shape), "cell_m": grid.walkable.cell,
                    "agent_radius_m": grid.walkable.agent_radius},
        "sdf": {"shape": list(grid.sdf.values.shape), "cell_m": grid.sdf.cell,
                "origin": np.round(grid.sdf.origin, 4).tolist()},
        "rooms": [{"path": p.prim_path, "word": p.label, "room": p.place.index, "anchors": list(p.place.anchors),
                   "bounds": np.round(p.bounds, 4).tolist()} for p in grid.places],
    }


def check_scene(stage: Usd.Stage) -> tuple[list[str], dict]:
    """Return (errors, facts) for the scene's own checks: grids load, labels, walkable area."""
    try:
        grid = load_scene_grid(stage)
    except SceneError as error:
        return [str(error)], {}
    errors = []
    if not grid.objects:
        errors.append(f"{SCENE_PATH}: no labelled objects")
    if not any(o.label == "floor" for o in grid.objects):
        errors.append(f"{SCENE_PATH}: no object labelled 'floor'")
    if grid.walkable.area_m2() <= 0:
        errors.append(f"{SCENE_PATH}: the walkable area is empty")
    for obj in grid.objects:
        if obj.affordance is not None:
            centre = obj.affordance["surface"].mean(axis=0) if len(obj.affordance["surface"]) else None
            if centre is None:
                errors.append(f"{obj.prim_path}: affordance without a seat surface")
    facts = {"objects": len(grid.objects), "navmesh_area_m2": round(float(grid.walkable.area_m2()), 3),
             "sdf_shape": list(grid.sdf.values.shape)}
    return errors, facts
