"""The scene module: preset or imported scene -> ``scene.usda`` (DESIGN §2, §5).

Writes the room geometry as an asset (``scene/room.usdc``; an imported USD file is
referenced in place), UsdSemantics class labels and CrafterAffordanceAPI as overs on the
object prims, the lights, a guide-purpose Navmesh mesh, the baked walkable and
signed-distance grids as ``.npy`` assets described by CrafterSceneAPI on ``/Shot/Scene``, and
the rooms' places under ``/Shot/Scene/Rooms`` with their region grid (``scene/rooms.npy``).
"""
from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np
from pxr import Gf, Sdf, Usd, UsdGeom, UsdLux, UsdSemantics, Vt

from pipeline.errors import SceneError
from pipeline.graph import BuildContext, Module, Output
from pipeline.limits import check_limit
from pipeline.shot import Shot
from pipeline.usdio.atomic import file_sha256, save_npy

SCENE_PATH = Sdf.Path("/Shot/Scene")
LIGHTS_PATH = Sdf.Path("/Shot/Lights")
ASSET_DIR = "scene"
USD_SUFFIXES = (".usd", ".usda", ".usdc", ".usdz")


def scene_params(shot: Shot) -> dict:
    """Return the shot parameters the scene depends on (files by content hash)."""
    params = shot.params
    if params.scene_asset is not None:
        if not params.scene_asset.is_file():
            raise SceneError("scene asset does not exist; fix crafter:sceneAsset or pass "
                             "`--scene PRESET|PATH` to `crafter-stage new`", str(params.scene_asset))
        found = {"asset": str(params.scene_asset), "asset_sha256": file_sha256(params.scene_asset)}
    else:
        found = {"preset": params.scene_preset}
    if params.scene_labels is not None:
        found["labels"] = read_label_map(params.scene_labels)
    return found


def read_label_map(path: Path) -> dict[str, str]:
    """Return ``{object name: class label}`` from a JSON label map."""
    try:
        mapping = json.loads(Path(path).read_text())
    except FileNotFoundError:
        raise SceneError("label map does not exist", str(path)) from None
    except (ValueError, UnicodeDecodeError) as error:
        raise SceneError(f"label map is not JSON ({error}); expected {{\"Sofa_01\": \"sofa\"}}",
                         str(path)) from None
    if not isinstance(mapping, dict) or not all(isinstance(v, str) for v in mapping.values()):
        raise SceneError('label map must be a JSON object of names to labels, e.g. {"Sofa_01": "sofa"}',
                         str(path))
    return mapping


def _load_room(params: dict):
    from pipeline.scene.importers import load_scene_file
    from pipeline.scene.presets import build_preset

    if "asset" in params:
        return load_scene_file(Path(params["asset"]), params.get("labels"))
    return build_preset(params["preset"])


def _author_labels(stage: Usd.Stage, room) -> None:
    for obj in room.objects:
        prim = stage.OverridePrim(SCENE_PATH.AppendChild(obj.name))
        UsdSemantics.LabelsAPI.Apply(prim, "class").CreateLabelsAttr([obj.label])
        affordance = obj.affordance
        if affordance is None:
            continue
        prim.ApplyAPI("CrafterAffordanceAPI")
        prim.GetAttribute("crafter:affordances").Set(list(affordance.kinds))
        prim.GetAttribute("crafter:seatHeight").Set(float(affordance.seat_height_m))
        prim.GetAttribute("crafter:seatSurface").Set(
            Vt.Vec3fArray.FromNumpy(affordance.surface.astype("float32")))
        prim.GetAttribute("crafter:facing").Set(Gf.Vec3f(*map(float, affordance.facing)))


def _author_doorways(stage: Usd.Stage, grid) -> None:
    """Author each door's doorway (``pipeline.scene.doors.Doorway``) as custom attributes on its prim."""
    for info in grid.objects:
        doorway = info.doorway
        if doorway is None:
            continue
        prim = stage.OverridePrim(info.prim_path)
        for name, kind, value in (
                ("crafter:doorwayCentre", Sdf.ValueTypeNames.Double2, Gf.Vec2d(*map(float, doorway.centre))),
                ("crafter:doorwayInward", Sdf.ValueTypeNames.Double2, Gf.Vec2d(*map(float, doorway.inward))),
                ("crafter:doorwayWidth", Sdf.ValueTypeNames.Double, float(doorway.width_m)),
                ("crafter:doorwayDepth", Sdf.ValueTypeNames.Double, float(doorway.depth_m)),
                ("crafter:doorwayOpen", Sdf.ValueTypeNames.Bool, bool(doorway.open)),
                ("crafter:doorwayOuter", Sdf.ValueTypeNames.Bool, bool(doorway.outer))):
            prim.CreateAttribute(name, kind, custom=True).Set(value)


def _author_places(stage: Usd.Stage, grid, regions_file: str) -> None:
    """Author the rooms' places (``pipeline.scene.rooms``) under ``/Shot/Scene/Rooms``: one Scope each, its
    room word as a UsdSemantics label of taxonomy ``room``, ``crafter:roomIndex`` (its room's value in the
    ``crafter:rooms`` grid, which is authored on ``/Shot/Scene``) and ``crafter:roomAnchors`` (the objects
    that name it)."""
    from pipeline.scene.rooms import ROOMS_PATH

    stage.GetPrimAtPath(SCENE_PATH).CreateAttribute("crafter:rooms", Sdf.ValueTypeNames.Asset, custom=True).Set(
        Sdf.AssetPath(regions_file))
    stage.DefinePrim(ROOMS_PATH, "Scope")
    for info in grid.places:
        prim = stage.DefinePrim(info.prim_path, "Scope")
        UsdSemantics.LabelsAPI.Apply(prim, "room").CreateLabelsAttr([info.place.word])
        prim.CreateAttribute("crafter:roomIndex", Sdf.ValueTypeNames.Int, custom=True).Set(int(info.place.index))
        prim.CreateRelationship("crafter:roomAnchors", custom=True).SetTargets(
            [SCENE_PATH.AppendChild(name) for name in info.place.anchors])


def _author_lights(stage: Usd.Stage, room) -> None:
    stage.DefinePrim(LIGHTS_PATH, "Scope")
    for light in room.lights:
        path = LIGHTS_PATH.AppendChild(light.name)
        if light.kind == "dome":
            lux = UsdLux.DomeLight.Define(stage, path)
            if light.texture_path:
                lux.CreateTextureFileAttr(Sdf.AssetPath(light.texture_path))
                lux.CreateTextureFormatAttr("latlong")
        elif light.kind == "rect":
            lux = UsdLux.RectLight.Define(stage, path)
            lux.CreateWidthAttr(float(light.size[0]))
            lux.CreateHeightAttr(float(light.size[1]))
        elif light.kind == "sphere":
            lux = UsdLux.SphereLight.Define(stage, path)
            lux.CreateRadiusAttr(float(light.size[0]))
        else:
            raise SceneError(f"light kind {light.kind!r} is not dome, rect or sphere", str(path))
        lux.CreateIntensityAttr(float(light.intensity))
        lux.CreateColorAttr(Gf.Vec3f(*map(float, light.color)))
        UsdGeom.Xformable(lux).AddTransformOp().Set(Gf.Matrix4d(light.transform.T.tolist()))


def _author_grids(stage: Usd.Stage, grid, room, sdf_file: str, walkable_file: str) -> None:
    from pipeline.scene.navmesh import navmesh_geometry

    scene = stage.DefinePrim(SCENE_PATH, "Xform")
    scene.ApplyAPI("CrafterSceneAPI")
    scene.SetKind("assembly")
    scene.GetAttribute("crafter:sdf").Set(Sdf.AssetPath(sdf_file))
    scene.GetAttribute("crafter:sdfOrigin").Set(Gf.Vec3d(*map(float, grid.sdf.origin)))
    scene.GetAttribute("crafter:sdfCell").Set(float(grid.sdf.cell))
    scene.GetAttribute("crafter:walkable").Set(Sdf.AssetPath(walkable_file))
    scene.GetAttribute("crafter:walkableOrigin").Set(Gf.Vec2d(*map(float, grid.walkable.origin)))
    scene.GetAttribute("crafter:walkableCell").Set(float(grid.walkable.cell))
    scene.GetAttribute("crafter:agentRadius").Set(float(grid.walkable.agent_radius))
    scene.GetAttribute("crafter:notes").Set(list(room.notes))
    # What the scene is called (preset name or the imported file's stem), for titles.
    scene.CreateAttribute("crafter:sceneName", Sdf.ValueTypeNames.String, custom=True).Set(room.name)
    points, counts, indices = navmesh_geometry(grid.walkable)
    navmesh = UsdGeom.Mesh.Define(stage, SCENE_PATH.AppendChild("Navmesh"))
    navmesh.CreatePurposeAttr(UsdGeom.Tokens.guide)
    navmesh.CreatePointsAttr(Vt.Vec3fArray.FromNumpy(points))
    navmesh.CreateFaceVertexCountsAttr(Vt.IntArray.FromNumpy(counts))
    navmesh.CreateFaceVertexIndicesAttr(Vt.IntArray.FromNumpy(indices))
    navmesh.CreateDisplayColorAttr([Gf.Vec3f(0.2, 0.8, 0.3)])
    lo, hi = points.min(axis=0), points.max(axis=0)
    navmesh.CreateExtentAttr([Gf.Vec3f(*map(float, lo)), Gf.Vec3f(*map(float, hi))])


def _author_source_transform(stage: Usd.Stage, room, asset: Path, pulls) -> None:
    """Author, for a USD file referenced in place, the transform that puts it in the shot's
    Z-up metre world with the floor at z = 0 (its own up axis, units and default-prim
    transform), and the translates of the seats pulled out (``pipeline.scene.arrange``)."""
    to_world = np.asarray(room.source_to_world, dtype=np.float64)
    scene = stage.OverridePrim(SCENE_PATH)
    if not np.allclose(to_world, np.eye(4), atol=1e-9):
        xformable = UsdGeom.Xformable(scene)
        op = xformable.MakeMatrixXform()
        op.Set(Gf.Matrix4d(to_world.tolist()))
    if not pulls:
        return
    source = Usd.Stage.Open(str(asset))
    root = source.GetDefaultPrim() or next(iter(source.GetPseudoRoot().GetChildren()))
    # A world offset seen from the referenced default prim's space (row vectors: v @ M^-1).
    to_local = np.linalg.inv(to_world[:3, :3])
    for pull in pulls:
        order = list(UsdGeom.Xformable(root.GetChild(pull.name)).GetXformOpOrderAttr().Get() or [])
        prim = stage.OverridePrim(SCENE_PATH.AppendChild(pull.name))
        name = "xformOp:translate:pulledOut"
        prim.CreateAttribute(name, Sdf.ValueTypeNames.Double3, custom=False).Set(
            Gf.Vec3d(*map(float, np.asarray(pull.offset) @ to_local)))
        prim.CreateAttribute("xformOpOrder", Sdf.ValueTypeNames.TokenArray, custom=False,
                             variability=Sdf.VariabilityUniform).Set([name, *map(str, order)])


def build_scene(context: BuildContext) -> Output:
    """Build ``scene.usda`` and its assets for the shot."""
    from pipeline.scene.arrange import pull_out_tucked_seats
    from pipeline.scene.grid import bake_scene_grid, room_grid_bounds
    from pipeline.scene.room_usd import write_room_asset

    room = _load_room(context.params)
    pulls, notes = pull_out_tucked_seats(room)
    room.notes.extend(notes)
    objects = [(obj.name, obj.label, str(SCENE_PATH.AppendChild(obj.name)), obj.world_meshes())
               for obj in room.objects]
    check_limit("scene_triangles", sum(len(faces) for *_, meshes in objects for _, faces in meshes),
                context.params.get("asset", "the scene"))
    asset_dir = context.layers_dir / ASSET_DIR
    assets = []
    if "asset" in context.params and Path(context.params["asset"]).suffix.lower() in USD_SUFFIXES:
        reference = os.path.relpath(context.params["asset"], context.layers_dir)
    else:
        assets += write_room_asset(room, asset_dir / "room.usdc")
        reference = f"./{ASSET_DIR}/room.usdc"
    grid = bake_scene_grid(objects, bounds=room_grid_bounds(room.bounds),
                           doorways={o.name: o.doorway for o in room.objects if o.doorway is not None},
                           scene_name=room.name)
    grid.sdf.save(asset_dir / "sdf.npy", asset_dir / "sdf_thin.npy")
    grid.walkable.save(asset_dir / "walkable.npy")
    save_npy(grid.regions, asset_dir / "rooms.npy")
    assets += [asset_dir / "sdf.npy", asset_dir / "sdf_thin.npy", asset_dir / "walkable.npy", asset_dir / "rooms.npy"]

    layer = Sdf.Layer.CreateAnonymous(".usda")
    layer.pseudoRoot.SetInfo("metersPerUnit", 1.0)
    layer.pseudoRoot.SetInfo("upAxis", "Z")
    stage = Usd.Stage.Open(layer)
    stage.OverridePrim("/Shot")
    _author_grids(stage, grid, room, f"./{ASSET_DIR}/sdf.npy", f"./{ASSET_DIR}/walkable.npy")
    stage.GetPrimAtPath(SCENE_PATH).CreateAttribute("crafter:sdfThin", Sdf.ValueTypeNames.Asset, custom=True).Set(
        Sdf.AssetPath(f"./{ASSET_DIR}/sdf_thin.npy"))
    _author_labels(stage, room)
    _author_doorways(stage, grid)
    _author_places(stage, grid, f"./{ASSET_DIR}/rooms.npy")
    _author_lights(stage, room)
    if room.source_to_world is not None:
        _author_source_transform(stage, room, Path(context.params["asset"]), pulls)
    del stage
    # The reference goes in last, through Sdf, so no composition is attempted from an
    # anonymous layer that cannot resolve the relative path yet.
    layer.GetPrimAtPath(SCENE_PATH).referenceList.Prepend(Sdf.Reference(reference))
    return Output(layer=layer, assets=assets)


SCENE = Module(name="scene", version="12", layer="scene.usda", strength=10, inputs=(),
               params=scene_params, build=build_scene)
