"""Frame images: linear EXR (OpenImageIO), display PNG (OpenColorIO's built-in ACES config),
contact sheets. Every file is written atomically (temp file in the target folder + os.replace).

Mitsuba's ``*_rgb`` variants render linear Rec.709/sRGB primaries, so the EXR holds
``Linear Rec.709 (sRGB)`` scene-referred values and the display transform starts from there.
"""
from __future__ import annotations

import os
import tempfile
from contextlib import contextmanager
from functools import lru_cache
from pathlib import Path

import numpy as np

from pipeline.errors import RenderError

OCIO_CONFIG = "ocio://cg-config-latest"
SCENE_LINEAR = "Linear Rec.709 (sRGB)"
DISPLAY = "sRGB - Display"
DEFAULT_VIEW = "ACES 2.0 - SDR 100 nits (Rec.709)"
UNTONEMAPPED_VIEW = "Un-tone-mapped"
METADATA_PREFIX = "crafter:"


@contextmanager
def atomic_target(target: Path):
    """Yield a temp path beside ``target`` (same suffix); on success it replaces ``target``."""
    target = Path(target)
    target.parent.mkdir(parents=True, exist_ok=True)
    handle, name = tempfile.mkstemp(prefix=f".{target.stem}.", suffix=target.suffix,
                                    dir=target.parent)
    os.close(handle)
    temp = Path(name)
    try:
        yield temp
        os.chmod(temp, 0o644)  # mkstemp makes 0600 files; renders are shared
        os.replace(temp, target)
    finally:
        temp.unlink(missing_ok=True)


def write_exr(path: Path, rgb: np.ndarray, metadata: dict) -> Path:
    """Write a half-float RGB EXR with ``crafter:*`` metadata atomically and return ``path``.

    Parameters
    ----------
    path : Path
    rgb : (h, w, 3) float
        Linear scene-referred Rec.709 radiance; values above 1 are kept.
    metadata : dict
        str -> str, int or float (e.g. shot, frame, camera, spp, stageHash); stored as
        ``crafter:<key>`` header attributes.
    """
    import OpenImageIO as oiio

    rgb = np.ascontiguousarray(rgb[..., :3], dtype=np.float32)
    spec = oiio.ImageSpec(rgb.shape[1], rgb.shape[0], 3, oiio.HALF)
    spec.attribute("compression", "zip")
    for key, value in metadata.items():
        spec.attribute(METADATA_PREFIX + key, value if isinstance(value, (int, float)) else str(value))
    with atomic_target(path) as temp:
        output = oiio.ImageOutput.create(str(temp))
        if output is None or not output.open(str(temp), spec):
            raise RenderError(f"OpenImageIO cannot write EXR ({oiio.geterror()}); check the "
                              "folder is writable", where=str(path))
        ok = output.write_image(rgb)
        output.close()
        if not ok:
            raise RenderError(f"OpenImageIO failed writing pixels ({output.geterror()})",
                              where=str(path))
    return Path(path)


def read_exr(path: Path, what: str = "EXR") -> tuple[np.ndarray, dict]:
    """Return an image's pixels, (h, w, c) float32, and its ``crafter:*`` metadata (prefix removed).

    Any format OpenImageIO reads (EXR, HDR, PNG, ...); ``what`` names the image in the error.
    """
    import OpenImageIO as oiio

    image = oiio.ImageInput.open(str(path))
    if image is None:
        raise RenderError(f"cannot read {what} ({oiio.geterror()})", where=str(path))
    try:
        pixels = np.asarray(image.read_image(oiio.FLOAT), dtype=np.float32)
        metadata = _metadata(image.spec())
    finally:
        image.close()
    return pixels, metadata


def exr_metadata(path: Path) -> dict | None:
    """Return an EXR's ``crafter:*`` metadata, or ``None`` when it is missing or unreadable."""
    import OpenImageIO as oiio

    if not Path(path).is_file():
        return None
    image = oiio.ImageInput.open(str(path))
    if image is None:
        oiio.geterror()
        return None
    try:
        return _metadata(image.spec())
    finally:
        image.close()


def _metadata(spec) -> dict:
    return {p.name[len(METADATA_PREFIX):]: p.value for p in spec.extra_attribs
            if p.name.startswith(METADATA_PREFIX)}


@lru_cache(maxsize=8)
def _display_processor(view: str):
    """Return the cached OCIO CPU processor: scene-linear Rec.709 -> sRGB display ``view``."""
    import PyOpenColorIO as OCIO

    config = OCIO.Config.CreateFromFile(OCIO_CONFIG)
    if view not in config.getViews(DISPLAY):
        raise RenderError(f"unknown OCIO view {view!r}; expected one of "
                          f"{', '.join(config.getViews(DISPLAY))}", where=OCIO_CONFIG)
    transform = OCIO.DisplayViewTransform(src=SCENE_LINEAR, display=DISPLAY, view=view)
    return config.getProcessor(transform).getDefaultCPUProcessor()


def display_image(rgb: np.ndarray, view: str = DEFAULT_VIEW) -> np.ndarray:
    """Return display-referred 8-bit sRGB pixels, (h, w, 3) uint8, of linear ``rgb``.

    The transform is exactly ``colour.io.process_image_OpenColorIO(rgb, SCENE_LINEAR, DISPLAY,
    view, config=OCIO_CONFIG)`` (a test holds them equal) with the OCIO processor cached and
    applied in float32, which is about 3x faster per frame.

    Parameters
    ----------
    rgb : (h, w, 3) float
        Linear Rec.709 scene-referred radiance.
    view : str
        An OCIO view of the ``sRGB - Display`` in the built-in CG config: the ACES 2.0 SDR
        tone map (default; rolls highlights off) or ``"Un-tone-mapped"`` (plain sRGB curve,
        linear 0.18 -> 0.46).
    """
    encoded = np.array(np.nan_to_num(rgb[..., :3], nan=0.0, posinf=65504.0),
                       dtype=np.float32, order="C")
    _display_processor(view).applyRGB(encoded)
    return (np.clip(encoded, 0.0, 1.0) * 255.0 + 0.5).astype(np.uint8)


def write_png(path: Path, pixels: np.ndarray) -> Path:
    """Write 8-bit RGB ``pixels``, (h, w, 3) uint8, as a PNG atomically and return ``path``.

    zlib level 1: a 480x270 frame takes 13 ms instead of 54 ms at the default level 6, for
    files about 15 % larger.
    """
    from PIL import Image

    with atomic_target(path) as temp:
        Image.fromarray(np.ascontiguousarray(pixels)).save(temp, format="PNG", compress_level=1)
    return Path(path)


def contact_sheet(frames: list[tuple[int, np.ndarray]], columns: int = 6,
                  thumb_width: int = 240) -> np.ndarray:
    """Return a grid of frame thumbnails, each labelled with its frame number, (H, W, 3) uint8.

    Parameters
    ----------
    frames : list of (frame number, (h, w, 3) uint8 display pixels)
    columns : int
        Thumbnails per row (fewer when there are fewer frames).
    thumb_width : int
        Thumbnail width in pixels; the height keeps the first frame's aspect.
    """
    from PIL import Image, ImageDraw

    if not frames:
        raise RenderError("no frames to put on a contact sheet; render at least one frame")
    height, width = frames[0][1].shape[:2]
    thumb = (thumb_width, max(1, round(thumb_width * height / width)))
    columns = max(1, min(columns, len(frames)))
    rows = -(-len(frames) // columns)
    gap, label = 4, 14
    sheet = Image.new("RGB", (columns * (thumb[0] + gap) + gap,
                              rows * (thumb[1] + label + gap) + gap), (24, 24, 24))
    draw = ImageDraw.Draw(sheet)
    for index, (frame, pixels) in enumerate(frames):
        x = gap + (index % columns) * (thumb[0] + gap)
        y = gap + (index // columns) * (thumb[1] + label + gap)
        sheet.paste(Image.fromarray(pixels).resize(thumb, Image.Resampling.LANCZOS), (x, y + label))
        draw.text((x + 2, y + 1), f"{frame:04d}", fill=(230, 230, 230))
    return np.asarray(sheet)
