"""Intel Open Image Denoise (pyoidn, CPU) on Mitsuba's RGB + albedo + normal channels."""
from __future__ import annotations

import sys

import numpy as np

from pipeline.errors import RenderError


def _pyoidn():
    """Return the ``pyoidn`` module, imported without PyTorch unless PyTorch is already loaded.

    pyoidn imports torch at import time only for its tensor inputs; we pass numpy arrays, and
    the import costs a render process seconds of start-up (3-12 s on 2 loaded cores).
    """
    if "pyoidn" in sys.modules or "torch" in sys.modules:
        import pyoidn

        return pyoidn
    sys.modules["torch"] = None  # makes `import torch` inside pyoidn raise ImportError
    try:
        import pyoidn
    finally:
        del sys.modules["torch"]
    return pyoidn


def denoise(color: np.ndarray, albedo: np.ndarray | None = None,
            normal: np.ndarray | None = None) -> np.ndarray:
    """Return the denoised image, (h, w, 3) float32 linear radiance.

    Parameters
    ----------
    color : (h, w, 3) float
        Noisy linear HDR radiance. It is passed with ``hdr=True``: OIDN's default LDR mode
        expects [0, 1] display values and leaves an HDR render nearly unchanged.
    albedo : (h, w, 3) float, optional
        First-hit albedo in [0, 1] (Mitsuba ``albedo`` AOV).
    normal : (h, w, 3) float, optional
        First-hit shading normals in [-1, 1], world space (Mitsuba ``sh_normal`` AOV).
        Requires ``albedo``.
    """
    pyoidn = _pyoidn()
    if normal is not None and albedo is None:
        raise RenderError("OIDN needs the albedo image whenever it is given normals; render "
                          "with AOVs (albedo and normal) or pass neither")
    prepared = [np.ascontiguousarray(np.nan_to_num(color[..., :3]), dtype=np.float32)]
    for image, low in ((albedo, 0.0), (normal, -1.0)):
        prepared.append(None if image is None else np.ascontiguousarray(
            np.clip(np.nan_to_num(image[..., :3]), low, 1.0), dtype=np.float32))
    result = pyoidn.denoise(prepared[0], albedo=prepared[1], normal=prepared[2], hdr=True)
    return np.asarray(result, dtype=np.float32)


def split_channels(image: np.ndarray) -> tuple[np.ndarray, np.ndarray | None, np.ndarray | None]:
    """Return (color, albedo, normal) from a 3- or 9-channel render, each (h, w, 3) or None."""
    if image.shape[-1] >= 9:
        return image[..., 0:3], image[..., 3:6], image[..., 6:9]
    return image[..., :3], None, None
