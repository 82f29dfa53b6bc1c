"""UsdPreviewSurface materials -> Mitsuba BSDF (and area emitter) dictionaries.

Mapping: ``diffuseColor`` -> ``base_color`` (or ``reflectance``), ``roughness``, ``metallic``,
``ior`` -> ``eta``, ``clearcoat``/``clearcoatRoughness``, ``emissiveColor`` -> an area emitter,
``opacity`` < 1 -> a ``mask``; ``doubleSided`` meshes get ``twosided``. A surface that is fully
rough, non-metallic and without clearcoat becomes the cheaper ``diffuse`` BSDF. Inputs may be
connected to a ``UsdUVTexture`` (file, wrapS, sourceColorSpace), read through ``primvars:st``.
Unsupported: texture scale/bias, textured opacity, ``opacityThreshold`` cut-outs, displacement.
"""
from __future__ import annotations

from dataclasses import dataclass

from pxr import Sdf, UsdShade

from pipeline.errors import RenderError

DEFAULT_GREY = (0.5, 0.5, 0.5)
FULLY_ROUGH = 0.99
_WRAP_MODES = {"repeat": "repeat", "mirror": "mirror", "clamp": "clamp", "black": "clamp",
               "useMetadata": "repeat"}


@dataclass(frozen=True)
class Look:
    """A translated material: the BSDF dictionary and the emitted radiance, if any.

    Attributes
    ----------
    bsdf : dict
        Mitsuba plugin dictionary (``diffuse``, ``principled``, wrapped in ``twosided``/``mask``).
    emission : tuple of 3 float or None
        Linear sRGB radiance (W/(m^2 sr)) of the surface, from ``emissiveColor``.
    """

    bsdf: dict
    emission: tuple | None


def _texture(shader: UsdShade.Shader, where: str) -> dict:
    """Return a Mitsuba ``bitmap`` dictionary for a UsdUVTexture shader.

    A float input fed by a texture reads Mitsuba's channel average, exact for grey maps.
    """
    file_input = shader.GetInput("file")
    asset = file_input.Get() if file_input else None
    path = asset.resolvedPath if isinstance(asset, Sdf.AssetPath) else ""
    if not path:
        raise RenderError(f"UsdUVTexture file {asset} does not resolve; expected an image beside "
                          "the layer that names it (fix the path or add the file)", where=where)

    def token(name, default):
        value = shader.GetInput(name).Get() if shader.GetInput(name) else None
        return str(value) if value else default

    texture = {"type": "bitmap", "filename": path,
               "wrap_mode": _WRAP_MODES.get(token("wrapS", "useMetadata"), "repeat"),
               "raw": token("sourceColorSpace", "auto") == "raw"}
    return texture


def _input(shader: UsdShade.Shader, name: str, default):
    """Return an input's value (float or RGB tuple) or a ``bitmap`` dict when it is textured."""
    usd_input = shader.GetInput(name)
    if not usd_input:
        return default
    if usd_input.HasConnectedSource():
        source, _, _ = usd_input.GetConnectedSource()
        upstream = UsdShade.Shader(source.GetPrim())
        if upstream and upstream.GetIdAttr().Get() == "UsdUVTexture":
            return _texture(upstream, str(upstream.GetPath()))
        return default
    value = usd_input.Get()
    if value is None:
        return default
    return tuple(float(v) for v in value) if hasattr(value, "__len__") else float(value)


def _spectrum(value) -> dict:
    """Return a Mitsuba texture/spectrum dict for an RGB tuple, float or bitmap dict."""
    if isinstance(value, dict):
        return value
    if isinstance(value, tuple):
        return {"type": "rgb", "value": list(value)}
    return value


def preview_surface_look(shader: UsdShade.Shader | None, double_sided: bool,
                         display_color: tuple | None = None) -> Look:
    """Return the Mitsuba look of a UsdPreviewSurface shader (or of an unbound mesh).

    Parameters
    ----------
    shader : UsdShade.Shader or None
        The material's surface shader; ``None`` (or a non-preview shader) gives a diffuse look
        in ``display_color`` or mid grey.
    double_sided : bool
        The mesh's ``doubleSided``: wrap in ``twosided`` so back faces shade like front faces.
    display_color : tuple of 3 float, optional
        The mesh's constant ``primvars:displayColor``, linear sRGB.
    """
    if shader is None or shader.GetIdAttr().Get() != "UsdPreviewSurface":
        bsdf = {"type": "diffuse",
                "reflectance": _spectrum(tuple(display_color or DEFAULT_GREY))}
        return Look({"type": "twosided", "bsdf": bsdf} if double_sided else bsdf, None)
    color = _input(shader, "diffuseColor", (0.18, 0.18, 0.18))
    roughness = _input(shader, "roughness", 0.5)
    metallic = _input(shader, "metallic", 0.0)
    clearcoat = _input(shader, "clearcoat", 0.0)
    if shader.GetInput("useSpecularWorkflow") and shader.GetInput("useSpecularWorkflow").Get():
        metallic = 0.0  # no principled equivalent for the specular workflow: dielectric look
    plain = (isinstance(roughness, float) and roughness >= FULLY_ROUGH and metallic == 0.0
             and clearcoat == 0.0)
    if plain:
        bsdf = {"type": "diffuse", "reflectance": _spectrum(color)}
    else:
        bsdf = {"type": "principled", "base_color": _spectrum(color),
                "roughness": roughness, "metallic": metallic}
        ior = _input(shader, "ior", 1.5)
        if isinstance(ior, float) and ior > 1.0:
            bsdf["eta"] = ior
        else:
            bsdf["specular"] = 0.0
        if isinstance(clearcoat, float) and clearcoat > 0.0:
            bsdf["clearcoat"] = clearcoat
            coat_roughness = _input(shader, "clearcoatRoughness", 0.01)
            if isinstance(coat_roughness, float):
                bsdf["clearcoat_gloss"] = 1.0 - coat_roughness
    if double_sided:
        bsdf = {"type": "twosided", "bsdf": bsdf}
    opacity = _input(shader, "opacity", 1.0)
    if isinstance(opacity, float) and opacity < 1.0:
        bsdf = {"type": "mask", "opacity": max(opacity, 0.0), "bsdf": bsdf}
    emissive = _input(shader, "emissiveColor", (0.0, 0.0, 0.0))
    emission = emissive if isinstance(emissive, tuple) and max(emissive) > 0.0 else None
    return Look(bsdf, emission)


def surface_shader(material: UsdShade.Material | None) -> UsdShade.Shader | None:
    """Return a material's surface shader (the universal render context), or ``None``."""
    if material is None or not material.GetPrim().IsValid():
        return None
    shader = material.ComputeSurfaceSource()[0]
    return shader if shader and shader.GetPrim().IsValid() else None
