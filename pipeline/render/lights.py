"""UsdLux lights -> Mitsuba emitter dictionaries (static: lights are translated once).

Radiance follows UsdLux: ``intensity * 2**exposure * color`` (times the blackbody colour when
``enableColorTemperature``), divided by the light's world area when ``normalize`` is on.

- ``DomeLight`` with a lat-long ``texture:file`` -> ``envmap`` (the OpenEXR lat-long layout
  UsdLux specifies, pole on the light's +Y), without a texture -> ``constant``. The pole is
  turned onto the stage up axis, as ``DomeLight_1``'s default ``poleAxis = "scene"`` does, so an
  untransformed dome in a Z-up shot has its sky up. ``DomeLight_1`` with ``poleAxis = "Y"`` keeps
  the legacy +Y pole.
- ``RectLight`` (emits along local -Z) -> area emitter on a ``rectangle`` width x height.
- ``DiskLight`` -> area emitter on a ``disk``; ``SphereLight`` -> area emitter on a ``sphere``,
  or a ``point`` light when ``treatAsPoint`` or radius 0; ``DistantLight`` -> ``directional``.
"""
from __future__ import annotations

import math
import warnings

import numpy as np
from pxr import Sdf, Usd, UsdGeom, UsdLux

from pipeline.errors import RenderError
from pipeline.render.image import read_exr

# Mitsuba's rectangle/disk face +Z; UsdLux area lights emit along -Z: turn 180 deg about X.
_FACE_MINUS_Z = np.diag([1.0, -1.0, -1.0, 1.0])
# Light space +Y (the lat-long pole) onto world +Z, and light +Z onto world -Y.
_Y_POLE_TO_Z = np.array([[1.0, 0, 0, 0], [0, 0, -1.0, 0], [0, 1.0, 0, 0], [0, 0, 0, 1.0]])


def world_matrix(prim: Usd.Prim, time: Usd.TimeCode, cache: UsdGeom.XformCache | None = None
                 ) -> np.ndarray:
    """Return a prim's local-to-world transform, (4, 4) float64, column-vector convention."""
    cache = cache or UsdGeom.XformCache(time)
    return np.array(cache.GetLocalToWorldTransform(prim), dtype=np.float64).T


def _value(light: UsdLux.LightAPI, getter: str, default):
    attribute = getattr(light, getter)()
    value = attribute.Get() if attribute else None
    return default if value is None else value


def light_radiance(prim: Usd.Prim) -> np.ndarray:
    """Return a light's radiance before area normalisation, (3,) float64, linear sRGB."""
    light = UsdLux.LightAPI(prim)
    color = np.array(_value(light, "GetColorAttr", (1.0, 1.0, 1.0)), dtype=np.float64)
    if _value(light, "GetEnableColorTemperatureAttr", False):
        kelvin = float(_value(light, "GetColorTemperatureAttr", 6500.0))
        color = color * np.array(UsdLux.BlackbodyTemperatureAsRgb(kelvin), dtype=np.float64)
    scale = float(_value(light, "GetIntensityAttr", 1.0)) * 2.0 ** float(
        _value(light, "GetExposureAttr", 0.0))
    return color * scale


def _normalized(prim: Usd.Prim, radiance: np.ndarray, area_m2: float) -> np.ndarray:
    if _value(UsdLux.LightAPI(prim), "GetNormalizeAttr", False) and area_m2 > 0.0:
        return radiance / area_m2
    return radiance


def _rgb(value: np.ndarray) -> dict:
    return {"type": "rgb", "value": [float(v) for v in value]}


def _linear_rgb(path: str) -> np.ndarray:
    """Return an HDRI's pixels as (h, w, 3) float32 linear RGB, read with OpenImageIO.

    Not ``mi.Bitmap(path)``: its EXR reader waits on Dr.Jit's thread pool and deadlocks when
    the pool has a single thread (a farm worker given one core).
    """
    pixels, _ = read_exr(path, "the dome texture (expected a lat-long HDRI, EXR or HDR)")
    if pixels.ndim == 2:
        pixels = pixels[..., None]
    channels = pixels.shape[2]
    return np.ascontiguousarray(pixels[..., :3] if channels >= 3 else np.repeat(pixels[..., :1], 3, axis=2))


def _dome(prim: Usd.Prim, to_world: np.ndarray, up_axis: str, mi) -> dict:
    radiance = light_radiance(prim)
    pole = prim.GetAttribute("poleAxis").Get() if prim.GetAttribute("poleAxis") else None
    if up_axis == UsdGeom.Tokens.z and pole != "Y":
        to_world = to_world @ _Y_POLE_TO_Z
    texture = prim.GetAttribute("inputs:texture:file").Get()
    if not isinstance(texture, Sdf.AssetPath) or not texture.path:
        return {"type": "constant", "radiance": _rgb(radiance)}
    if not texture.resolvedPath:
        raise RenderError(f"dome texture {texture.path} does not resolve; expected a lat-long "
                          "HDRI beside the layer that names it", where=str(prim.GetPath()))
    texture_format = prim.GetAttribute("inputs:texture:format").Get() or "automatic"
    if texture_format not in ("automatic", "latlong"):
        raise RenderError(f"dome texture format {texture_format!r} is not supported; expected "
                          "a lat-long image (texture:format = latlong)", where=str(prim.GetPath()))
    pixels = _linear_rgb(texture.resolvedPath)
    # envmap has one scalar scale: fold the light colour into the pixels.
    pixels *= (radiance / max(radiance.max(), 1e-12)).astype(np.float32)
    return {"type": "envmap", "bitmap": mi.Bitmap(pixels), "scale": float(radiance.max()),
            "to_world": mi.ScalarTransform4f(to_world)}


def light_emitters(stage: Usd.Stage, time: Usd.TimeCode, mi) -> dict[str, dict]:
    """Return Mitsuba emitter/shape dictionaries for every active UsdLux light in ``stage``.

    Parameters
    ----------
    stage : Usd.Stage
    time : Usd.TimeCode
        Light transforms are taken at this time.
    mi : module
        ``mitsuba`` with a variant set.

    Returns
    -------
    dict
        Scene-dictionary entries keyed by a unique id (``light_<n>``).
    """
    cache = UsdGeom.XformCache(time)
    up_axis = UsdGeom.GetStageUpAxis(stage)
    entries = {}
    for prim in Usd.PrimRange(stage.GetPseudoRoot(), Usd.TraverseInstanceProxies()):
        if not prim.HasAPI(UsdLux.LightAPI):
            continue
        if UsdGeom.Imageable(prim) and UsdGeom.Imageable(prim).ComputeVisibility(time) == "invisible":
            continue
        to_world = world_matrix(prim, time, cache)
        scale = np.linalg.norm(to_world[:3, :3], axis=0)
        key = f"light_{len(entries):03d}"
        radiance = light_radiance(prim)
        if prim.IsA(UsdLux.DomeLight) or prim.GetTypeName() == "DomeLight_1":
            entries[key] = _dome(prim, to_world, up_axis, mi)
        elif prim.IsA(UsdLux.RectLight):
            rect = UsdLux.RectLight(prim)
            width, height = float(rect.GetWidthAttr().Get()), float(rect.GetHeightAttr().Get())
            area = width * height * scale[0] * scale[1]
            entries[key] = {
                "type": "rectangle",
                "to_world": mi.ScalarTransform4f(
                    to_world @ np.diag([width / 2, height / 2, 1.0, 1.0]) @ _FACE_MINUS_Z),
                "bsdf": {"type": "diffuse", "reflectance": _rgb(np.zeros(3))},
                "emitter": {"type": "area", "radiance": _rgb(_normalized(prim, radiance, area))}}
        elif prim.IsA(UsdLux.DiskLight):
            radius = float(UsdLux.DiskLight(prim).GetRadiusAttr().Get())
            area = math.pi * radius**2 * scale[0] * scale[1]
            entries[key] = {
                "type": "disk",
                "to_world": mi.ScalarTransform4f(
                    to_world @ np.diag([radius, radius, 1.0, 1.0]) @ _FACE_MINUS_Z),
                "bsdf": {"type": "diffuse", "reflectance": _rgb(np.zeros(3))},
                "emitter": {"type": "area", "radiance": _rgb(_normalized(prim, radiance, area))}}
        elif prim.IsA(UsdLux.SphereLight):
            sphere = UsdLux.SphereLight(prim)
            radius = float(sphere.GetRadiusAttr().Get()) * float(scale.mean())
            centre = [float(v) for v in to_world[:3, 3]]
            if sphere.GetTreatAsPointAttr().Get() or radius <= 0.0:
                # Point intensity of a sphere of radiance L, radius r: I = L * pi * r^2.
                intensity = radiance * math.pi * max(radius, 0.0) ** 2 if radius > 0 else radiance
                entries[key] = {"type": "point", "position": centre, "intensity": _rgb(intensity)}
            else:
                area = 4.0 * math.pi * radius**2
                entries[key] = {
                    "type": "sphere", "center": centre, "radius": radius,
                    "bsdf": {"type": "diffuse", "reflectance": _rgb(np.zeros(3))},
                    "emitter": {"type": "area", "radiance": _rgb(_normalized(prim, radiance, area))}}
        elif prim.IsA(UsdLux.DistantLight):
            direction = -to_world[:3, 2] / max(np.linalg.norm(to_world[:3, 2]), 1e-12)
            entries[key] = {"type": "directional", "direction": [float(v) for v in direction],
                            "irradiance": _rgb(radiance)}
        else:
            warnings.warn(f"{prim.GetPath()}: {prim.GetTypeName()} lights are not rendered "
                          "(supported: Dome, Rect, Disk, Sphere, Distant)", RuntimeWarning,
                          stacklevel=2)
    return entries
