"""Small hand-made USD stages for render tests: built in code so they stay reviewable."""
from __future__ import annotations

from pathlib import Path

import numpy as np
from PIL import Image
from pxr import Gf, Sdf, Usd, UsdGeom, UsdLux, UsdShade, Vt


def new_stage(path: Path) -> Usd.Stage:
    """Return a new Z-up, metres, 30 fps stage saved at ``path`` (frames 0-1)."""
    stage = Usd.Stage.CreateNew(str(path))
    UsdGeom.SetStageUpAxis(stage, UsdGeom.Tokens.z)
    UsdGeom.SetStageMetersPerUnit(stage, 1.0)
    stage.SetTimeCodesPerSecond(30)
    stage.SetFramesPerSecond(30)
    stage.SetStartTimeCode(0)
    stage.SetEndTimeCode(1)
    UsdGeom.Scope.Define(stage, "/Shot")
    UsdGeom.Xform.Define(stage, "/Shot/Scene")
    return stage


def quad(stage, path, corners, st=None, double_sided=True) -> UsdGeom.Mesh:
    """Return a one-polygon Mesh with (4, 3) ``corners`` (counter-clockwise seen from the front)."""
    mesh = UsdGeom.Mesh.Define(stage, path)
    mesh.CreatePointsAttr(Vt.Vec3fArray.FromNumpy(np.asarray(corners, np.float32)))
    mesh.CreateFaceVertexCountsAttr([4])
    mesh.CreateFaceVertexIndicesAttr([0, 1, 2, 3])
    mesh.CreateSubdivisionSchemeAttr(UsdGeom.Tokens.none)
    mesh.CreateDoubleSidedAttr(double_sided)
    if st is not None:
        UsdGeom.PrimvarsAPI(mesh).CreatePrimvar(
            "st", Sdf.ValueTypeNames.TexCoord2fArray, UsdGeom.Tokens.faceVarying).Set(
            Vt.Vec2fArray.FromNumpy(np.asarray(st, np.float32)))
    return mesh


def box(stage, path, lo, hi) -> UsdGeom.Mesh:
    """Return an axis-aligned box Mesh of 6 quads from ``lo`` to ``hi`` (metres)."""
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    corners = np.array([[x, y, z] for z in (0, 1) for y in (0, 1) for x in (0, 1)], float)
    points = lo + corners * (hi - lo)
    faces = [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]]
    mesh = UsdGeom.Mesh.Define(stage, path)
    mesh.CreatePointsAttr(Vt.Vec3fArray.FromNumpy(points.astype(np.float32)))
    mesh.CreateFaceVertexCountsAttr([4] * 6)
    mesh.CreateFaceVertexIndicesAttr([i for face in faces for i in face])
    mesh.CreateSubdivisionSchemeAttr(UsdGeom.Tokens.none)
    return mesh


def preview_material(stage, path, color, roughness=0.6, texture: str | None = None,
                     opacity: float = 1.0, emission=None) -> UsdShade.Material:
    """Return a UsdPreviewSurface material, its diffuseColor read from ``texture`` if given."""
    material = UsdShade.Material.Define(stage, path)
    shader = UsdShade.Shader.Define(stage, f"{path}/Surface")
    shader.CreateIdAttr("UsdPreviewSurface")
    diffuse = shader.CreateInput("diffuseColor", Sdf.ValueTypeNames.Color3f)
    diffuse.Set(Gf.Vec3f(*color))
    shader.CreateInput("roughness", Sdf.ValueTypeNames.Float).Set(roughness)
    shader.CreateInput("opacity", Sdf.ValueTypeNames.Float).Set(opacity)
    if emission is not None:
        shader.CreateInput("emissiveColor", Sdf.ValueTypeNames.Color3f).Set(Gf.Vec3f(*emission))
    material.CreateSurfaceOutput().ConnectToSource(shader.ConnectableAPI(), "surface")
    if texture:
        reader = UsdShade.Shader.Define(stage, f"{path}/St")
        reader.CreateIdAttr("UsdPrimvarReader_float2")
        reader.CreateInput("varname", Sdf.ValueTypeNames.String).Set("st")
        reader.CreateOutput("result", Sdf.ValueTypeNames.Float2)
        image = UsdShade.Shader.Define(stage, f"{path}/Texture")
        image.CreateIdAttr("UsdUVTexture")
        image.CreateInput("file", Sdf.ValueTypeNames.Asset).Set(texture)
        image.CreateInput("wrapS", Sdf.ValueTypeNames.Token).Set("clamp")
        image.CreateInput("st", Sdf.ValueTypeNames.Float2).ConnectToSource(
            reader.ConnectableAPI(), "result")
        image.CreateOutput("rgb", Sdf.ValueTypeNames.Float3)
        diffuse.ConnectToSource(image.ConnectableAPI(), "rgb")
    return material


def bind(mesh, material) -> None:
    UsdShade.MaterialBindingAPI.Apply(mesh.GetPrim()).Bind(material)


def write_split_texture(path: Path, top=(230, 30, 30), bottom=(30, 200, 30)) -> Path:
    """Write an 8x8 PNG whose top half is ``top`` and bottom half ``bottom`` (sRGB bytes)."""
    pixels = np.zeros((8, 8, 3), np.uint8)
    pixels[:4], pixels[4:] = top, bottom
    Image.fromarray(pixels).save(path)
    return path


def write_latlong(path: Path, bright_rows=slice(0, 4), bright_cols=slice(None), size=(64, 32),
                  bright=40.0, base=0.02) -> Path:
    """Write a lat-long EXR: ``base`` everywhere, ``bright`` in the given rows/columns."""
    import mitsuba as mi

    pixels = np.full((size[1], size[0], 3), base, np.float32)
    pixels[bright_rows, bright_cols] = bright
    mi.Bitmap(pixels).write(str(path))
    return path


def camera(stage, path, eye, target, focal_mm=24.0, aperture_mm=36.0) -> UsdGeom.Camera:
    """Return a Camera at ``eye`` looking at ``target`` (Z up), 36 mm wide aperture."""
    from pipeline.render.sensor import look_at

    cam = UsdGeom.Camera.Define(stage, path)
    cam.CreateFocalLengthAttr(focal_mm)
    cam.CreateHorizontalApertureAttr(aperture_mm)
    cam.CreateVerticalApertureAttr(aperture_mm * 9 / 16)
    cam.CreateClippingRangeAttr(Gf.Vec2f(0.01, 100.0))
    cam.AddTransformOp().Set(Gf.Matrix4d(look_at(np.array(eye, float), np.array(target, float)).T.tolist()))
    return cam


def tiny_shot(folder: Path) -> Path:
    """Write the reference test shot: a lit corner, a box, a textured card, a glowing panel
    (radiance 6, so the linear EXR holds values above 1) and a moving box.

    Frames 0-1; the small box slides 0.3 m along +X between them. Returns the shot path.
    """
    folder.mkdir(parents=True, exist_ok=True)
    write_split_texture(folder / "split.png")
    write_latlong(folder / "sky.exr", bright=8.0, base=0.3)
    stage = new_stage(folder / "shot.usda")
    floor = quad(stage, "/Shot/Scene/Floor", [[-2, -2, 0], [2, -2, 0], [2, 2, 0], [-2, 2, 0]])
    wall = quad(stage, "/Shot/Scene/Wall", [[-2, 2, 0], [2, 2, 0], [2, 2, 2.5], [-2, 2, 2.5]])
    card = quad(stage, "/Shot/Scene/Card", [[-1.2, 1.9, 0.6], [-0.2, 1.9, 0.6], [-0.2, 1.9, 1.6],
                                           [-1.2, 1.9, 1.6]], st=[[0, 0], [1, 0], [1, 1], [0, 1]])
    panel = quad(stage, "/Shot/Scene/Panel", [[0.4, 1.95, 1.6], [1.0, 1.95, 1.6], [1.0, 1.95, 1.9],
                                             [0.4, 1.95, 1.9]], double_sided=False)
    table = box(stage, "/Shot/Scene/Table", [0.3, 0.6, 0], [1.1, 1.3, 0.7])
    mover = box(stage, "/Shot/Scene/Mover", [-0.6, -0.2, 0], [-0.2, 0.2, 0.4])
    translate = UsdGeom.Xformable(mover).AddTranslateOp()
    translate.Set(Gf.Vec3d(0, 0, 0), 0)
    translate.Set(Gf.Vec3d(0.3, 0, 0), 1)
    looks = "/Shot/Scene/Looks"
    bind(floor, preview_material(stage, f"{looks}/Floor", (0.5, 0.45, 0.4), roughness=1.0))
    bind(wall, preview_material(stage, f"{looks}/Wall", (0.7, 0.7, 0.75), roughness=1.0))
    bind(card, preview_material(stage, f"{looks}/Card", (1, 1, 1), roughness=1.0,
                                texture="./split.png"))
    bind(panel, preview_material(stage, f"{looks}/Panel", (0.1, 0.1, 0.1), roughness=1.0,
                                 emission=(6.0, 5.5, 4.5)))
    bind(table, preview_material(stage, f"{looks}/Table", (0.2, 0.3, 0.7), roughness=0.4))
    bind(mover, preview_material(stage, f"{looks}/Mover", (0.8, 0.6, 0.1), roughness=0.8))
    UsdGeom.Scope.Define(stage, "/Shot/Lights")
    dome = UsdLux.DomeLight.Define(stage, "/Shot/Lights/Dome")
    dome.CreateTextureFileAttr("./sky.exr")
    dome.CreateTextureFormatAttr("latlong")
    dome.CreateIntensityAttr(0.5)
    rect = UsdLux.RectLight.Define(stage, "/Shot/Lights/Key")
    rect.CreateWidthAttr(1.0)
    rect.CreateHeightAttr(1.0)
    rect.CreateIntensityAttr(6.0)
    rect.CreateColorAttr(Gf.Vec3f(1.0, 0.95, 0.85))
    rect.AddTranslateOp().Set(Gf.Vec3d(0, 0, 2.4))
    camera(stage, "/Shot/Cameras/Wide", eye=[0.5, -3.2, 1.5], target=[0, 0.8, 0.7])
    stage.GetRootLayer().Save()
    return folder / "shot.usda"
