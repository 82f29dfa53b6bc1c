"""Write a Room's geometry and looks as a USD asset (``.usdc``) plus its texture files.

Layout: defaultPrim ``/Room``; ``/Room/<Object>`` Xforms (kind component, one matrix
xformOp) with ``Mesh_NN`` children; UsdPreviewSurface materials under ``/Room/Looks``.
Labels and lights are not written here: the scene module adds them as overs in its layer.
"""
import hashlib
from pathlib import Path, PurePosixPath

import numpy as np
from pxr import Gf, Kind, Sdf, Usd, UsdGeom, UsdShade, Vt

from pipeline.errors import SceneError
from pipeline.scene.room import Material, MeshPart, Room
from pipeline.usdio.atomic import save_layer, write_bytes

TEXTURE_FOLDER = "textures"


def _texture_file_name(material: Material) -> str:
    """Return a content-addressed file name so equal names with different pixels never clash."""
    name = PurePosixPath(material.texture_name or "texture.png")
    digest = hashlib.sha1(material.texture).hexdigest()[:10]
    return f"{name.stem}_{digest}{name.suffix.lower() or '.png'}"


def _define_material(stage: Usd.Stage, path: Sdf.Path, material: Material) -> UsdShade.Material:
    """Return a UsdPreviewSurface material at ``path``, textured when the material has a texture."""
    looks = UsdShade.Material.Define(stage, path)
    surface = UsdShade.Shader.Define(stage, path.AppendChild("PreviewSurface"))
    surface.CreateIdAttr("UsdPreviewSurface")
    diffuse = surface.CreateInput("diffuseColor", Sdf.ValueTypeNames.Color3f)
    diffuse.Set(Gf.Vec3f(*map(float, material.diffuse_rgb)))
    surface.CreateInput("roughness", Sdf.ValueTypeNames.Float).Set(float(material.roughness))
    surface.CreateInput("opacity", Sdf.ValueTypeNames.Float).Set(float(material.opacity))
    looks.CreateSurfaceOutput().ConnectToSource(surface.ConnectableAPI(), "surface")
    if material.texture is not None:
        reader = UsdShade.Shader.Define(stage, path.AppendChild("StReader"))
        reader.CreateIdAttr("UsdPrimvarReader_float2")
        reader.CreateInput("varname", Sdf.ValueTypeNames.String).Set("st")
        reader.CreateOutput("result", Sdf.ValueTypeNames.Float2)
        texture = UsdShade.Shader.Define(stage, path.AppendChild("DiffuseTexture"))
        texture.CreateIdAttr("UsdUVTexture")
        texture.CreateInput("file", Sdf.ValueTypeNames.Asset).Set(
            Sdf.AssetPath(f"./{TEXTURE_FOLDER}/{_texture_file_name(material)}"))
        texture.CreateInput("sourceColorSpace", Sdf.ValueTypeNames.Token).Set("sRGB")
        texture.CreateInput("wrapS", Sdf.ValueTypeNames.Token).Set("repeat")
        texture.CreateInput("wrapT", Sdf.ValueTypeNames.Token).Set("repeat")
        texture.CreateInput("st", Sdf.ValueTypeNames.Float2).ConnectToSource(
            reader.ConnectableAPI(), "result")
        texture.CreateOutput("rgb", Sdf.ValueTypeNames.Float3)
        diffuse.ConnectToSource(texture.ConnectableAPI(), "rgb")
    return looks


def _define_mesh(stage: Usd.Stage, path: Sdf.Path, part: MeshPart) -> UsdGeom.Mesh:
    """Return a triangle Mesh at ``path`` with points, topology, st and extent."""
    mesh = UsdGeom.Mesh.Define(stage, path)
    points = np.ascontiguousarray(part.vertices, dtype=np.float32)
    mesh.CreatePointsAttr(Vt.Vec3fArray.FromNumpy(points))
    mesh.CreateFaceVertexCountsAttr(Vt.IntArray.FromNumpy(np.full(len(part.faces), 3, np.int32)))
    mesh.CreateFaceVertexIndicesAttr(Vt.IntArray.FromNumpy(
        np.ascontiguousarray(part.faces, dtype=np.int32).ravel()))
    mesh.CreateExtentAttr(Vt.Vec3fArray.FromNumpy(np.stack([points.min(axis=0), points.max(axis=0)])))
    # Catalog meshes mix face windings; render both sides, never subdivide.
    mesh.CreateDoubleSidedAttr(True)
    mesh.CreateSubdivisionSchemeAttr(UsdGeom.Tokens.none)
    if part.uvs is not None:
        primvar = UsdGeom.PrimvarsAPI(mesh).CreatePrimvar(
            "st", Sdf.ValueTypeNames.TexCoord2fArray, UsdGeom.Tokens.vertex)
        primvar.Set(Vt.Vec2fArray.FromNumpy(np.ascontiguousarray(part.uvs, dtype=np.float32)))
    return mesh


def write_room_asset(room: Room, path: Path) -> list[Path]:
    """Write ``room``'s geometry and materials to the USD asset ``path`` and return the files written.

    Parameters
    ----------
    room : Room
    path : Path
        Target ``.usdc`` (or ``.usda``/``.usd``) file; textures go to ``path.parent / "textures"``.

    Returns
    -------
    list of Path
        The asset first, then each texture file. Every file is written atomically and the
        same room always gives byte-identical files.

    Raises
    ------
    SceneError
        ``path`` has no USD extension, or two objects share a name.
    """
    path = Path(path)
    if path.suffix not in (".usdc", ".usda", ".usd"):
        raise SceneError("expected a .usdc (or .usda/.usd) file name for the room asset",
                         where=str(path))
    names = [obj.name for obj in room.objects]
    duplicates = sorted({n for n in names if names.count(n) > 1})
    if duplicates:
        raise SceneError(f"object names must be unique prim names; rename {', '.join(duplicates)}",
                         where=room.name)
    stage = Usd.Stage.CreateInMemory()
    UsdGeom.SetStageUpAxis(stage, UsdGeom.Tokens.z)
    UsdGeom.SetStageMetersPerUnit(stage, 1.0)
    root = UsdGeom.Xform.Define(stage, "/Room")
    stage.SetDefaultPrim(root.GetPrim())
    Usd.ModelAPI(root.GetPrim()).SetKind(Kind.Tokens.assembly)
    looks_root = Sdf.Path("/Room/Looks")
    UsdGeom.Scope.Define(stage, looks_root)
    textures: dict[str, bytes] = {}
    for obj in room.objects:
        xform = UsdGeom.Xform.Define(stage, f"/Room/{obj.name}")
        Usd.ModelAPI(xform.GetPrim()).SetKind(Kind.Tokens.component)
        # USD matrices are row-vector (translation in the last row): transpose ours.
        xform.AddTransformOp().Set(Gf.Matrix4d(np.asarray(obj.transform, np.float64).T.tolist()))
        for index, part in enumerate(obj.parts):
            mesh = _define_mesh(stage, xform.GetPath().AppendChild(f"Mesh_{index:02d}"), part)
            material = _define_material(
                stage, looks_root.AppendChild(f"{obj.name}_{part.material.name}"), part.material)
            UsdShade.MaterialBindingAPI.Apply(mesh.GetPrim()).Bind(material)
            if part.material.texture is not None:
                textures[_texture_file_name(part.material)] = part.material.texture
    written = [save_layer(stage.GetRootLayer(), path)]
    for file_name in sorted(textures):
        written.append(write_bytes(path.parent / TEXTURE_FOLDER / file_name, textures[file_name]))
    return written
