"""Coverage -> USD: ``UsdGeom.Camera`` prims under ``/Shot/Cameras`` and the edit list.

``camera.usda`` holds what a person reads and overrides: each camera's film back,
clipping range, role and subjects, its frame-0 pose as defaults, and the edit list
``crafter:liveCamera`` on ``/Shot/Cameras`` (a held string sampled at each cut, naming a
child camera). ``camera/tracks.usdc`` holds the dense per-frame samples of every
camera's translate, rotateXYZ and focal length (DESIGN §2: dense animation in .usdc).
"""
from __future__ import annotations

import numpy as np
from pxr import Gf, Sdf, Vt

from pipeline.camera.coverage import Coverage
from pipeline.camera.lens import HORIZONTAL_APERTURE_MM, VERTICAL_APERTURE_MM, look_frames, xform_euler

CAMERAS_PATH = Sdf.Path("/Shot/Cameras")
LIVE_CAMERA_ATTR = "crafter:liveCamera"
TRACKS_LAYER = "camera/tracks.usdc"
CLIPPING_RANGE_M = (0.05, 60.0)
_XFORM_OPS = ("xformOp:translate", "xformOp:rotateXYZ")


def _new_layer(fps: float) -> Sdf.Layer:
    layer = Sdf.Layer.CreateAnonymous(".usda")
    layer.pseudoRoot.SetInfo("metersPerUnit", 1.0)
    layer.pseudoRoot.SetInfo("upAxis", "Z")
    layer.timeCodesPerSecond = layer.framesPerSecond = fps
    return layer


def _attribute(prim: Sdf.PrimSpec, name: str, type_name, default=None,
               variability=Sdf.VariabilityVarying) -> Sdf.AttributeSpec:
    spec = Sdf.AttributeSpec(prim, name, type_name, variability)
    if default is not None:
        spec.default = default
    return spec


def _poses(track) -> tuple[np.ndarray, np.ndarray]:
    return track.eyes, xform_euler(look_frames(track.eyes, track.targets))


def coverage_layers(coverage: Coverage, fps: float) -> tuple[Sdf.Layer, Sdf.Layer]:
    """Return ``(camera.usda, camera/tracks.usdc)`` layers for ``coverage``.

    Parameters
    ----------
    coverage : Coverage
    fps : float
        Time codes per second of the shot.
    """
    layer, tracks = _new_layer(fps), _new_layer(fps)
    cameras = Sdf.CreatePrimInLayer(layer, CAMERAS_PATH)
    cameras.specifier, cameras.typeName = Sdf.SpecifierDef, "Scope"
    layer.GetPrimAtPath("/Shot").specifier = Sdf.SpecifierOver
    for framing in coverage.framings:
        name = framing.name
        translate, rotate = _poses(coverage.tracks[name])
        focal = coverage.tracks[name].focal_mm
        prim = Sdf.PrimSpec(cameras, name, Sdf.SpecifierDef, "Camera")
        _attribute(prim, "projection", Sdf.ValueTypeNames.Token, "perspective", Sdf.VariabilityUniform)
        _attribute(prim, "horizontalAperture", Sdf.ValueTypeNames.Float, HORIZONTAL_APERTURE_MM)
        _attribute(prim, "verticalAperture", Sdf.ValueTypeNames.Float, VERTICAL_APERTURE_MM)
        _attribute(prim, "clippingRange", Sdf.ValueTypeNames.Float2, Gf.Vec2f(*CLIPPING_RANGE_M))
        _attribute(prim, "focalLength", Sdf.ValueTypeNames.Float, float(focal[0]))
        _attribute(prim, "xformOp:translate", Sdf.ValueTypeNames.Double3, Gf.Vec3d(*translate[0]))
        _attribute(prim, "xformOp:rotateXYZ", Sdf.ValueTypeNames.Float3, Gf.Vec3f(*rotate[0]))
        _attribute(prim, "xformOpOrder", Sdf.ValueTypeNames.TokenArray, Vt.TokenArray(_XFORM_OPS),
                   Sdf.VariabilityUniform)
        _attribute(prim, "crafter:role", Sdf.ValueTypeNames.Token, framing.kind, Sdf.VariabilityUniform)
        _attribute(prim, "crafter:subjects", Sdf.ValueTypeNames.StringArray,
                   Vt.StringArray(list(framing.subjects)), Sdf.VariabilityUniform)
        over = Sdf.CreatePrimInLayer(tracks, CAMERAS_PATH.AppendChild(name))
        samples = {"xformOp:translate": (Sdf.ValueTypeNames.Double3, Gf.Vec3d, translate),
                   "xformOp:rotateXYZ": (Sdf.ValueTypeNames.Float3, Gf.Vec3f, rotate),
                   "focalLength": (Sdf.ValueTypeNames.Float, float, focal)}
        for attribute, (type_name, make, values) in samples.items():
            spec = _attribute(over, attribute, type_name)
            for frame, value in enumerate(values):
                tracks.SetTimeSample(spec.path, float(frame), make(*value) if values.ndim > 1 else make(value))
    live = _attribute(cameras, LIVE_CAMERA_ATTR, Sdf.ValueTypeNames.String)
    for shot in coverage.shots:
        layer.SetTimeSample(live.path, float(shot.start), shot.framing.name)
    cuts = Vt.StringArray([f"{s.start}-{s.end}:{s.framing.name}" for s in coverage.shots])
    _attribute(cameras, "crafter:shots", Sdf.ValueTypeNames.StringArray, cuts, Sdf.VariabilityUniform)
    sides = Vt.StringArray([f"{'_'.join(w.pair)}:{w.start}-{w.end}:{'left' if side > 0 else 'right'}"
                            for w, side in coverage.sides.items()])
    _attribute(cameras, "crafter:actionLineSides", Sdf.ValueTypeNames.StringArray, sides, Sdf.VariabilityUniform)
    return layer, tracks
