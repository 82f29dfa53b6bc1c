"""Image error against a reference, on the display image: SSIM (numpy), mean absolute error, FLIP.

Both images go through the same display transform first, so two renderers are judged on what a
viewer sees: 8-bit pixels (``uint8``) are taken as display-referred sRGB; float pixels are
linear scene-referred Rec.709 radiance and are turned into display pixels by the pipeline's
own ACES view (:func:`pipeline.render.image.display_image`).

SSIM follows its published definition (Wang, Bovik, Sheikh and Simoncelli, "Image quality
assessment: from error visibility to structural similarity", IEEE TIP 13(4), 2004), which is
for grey images: here the Rec.709 luma of the display pixels, local means, variances and
covariance under an 11x11 Gaussian window of sigma 1.5 px, constants ``C1 = (0.01 L)**2`` and
``C2 = (0.03 L)**2`` with ``L = 1``, the map averaged over the window positions inside the
image. Its structure term punishes lost detail, so a blurred copy scores below a noisy copy of
larger mean error (tests/bench/test_image_error.py). Per-channel SSIM does not: noise that is
independent per channel weighs about twice as much there as in luma, and a blur then beats it.
FLIP (LDR, the ``flip-evaluator`` package of the ``[bench]`` extra) is optional.

Use: ``compare(image, reference) -> {"ssim", "ssim_error", "mae", ...}``, where an image is an
array or the path of a PNG (display) or EXR (linear).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from pipeline.render.exposure import display_luma

GAUSSIAN_SIGMA_PX = 1.5
WINDOW_PX = 11
K1, K2 = 0.01, 0.03


def to_display(image) -> np.ndarray:
    """Return display pixels, (h, w, 3) uint8 sRGB, of an image or an image file.

    Parameters
    ----------
    image : (h, w, >=3) uint8 or float array, or str / Path
        ``uint8``: display sRGB. Float: linear Rec.709 radiance (extra channels such as AOVs
        are dropped). A path: a PNG/JPEG (display) or an EXR/HDR (linear).

    Raises
    ------
    ValueError
        The array is not (h, w, >=3), or its dtype is neither uint8 nor float.
    """
    if isinstance(image, (str, Path)):
        image = _read(Path(image))
    pixels = np.asarray(image)
    if pixels.ndim != 3 or pixels.shape[2] < 3:
        raise ValueError(f"an image must be (h, w, 3) pixels, got shape {pixels.shape}; pass RGB "
                         "display pixels (uint8) or linear radiance (float)")
    if pixels.dtype == np.uint8:
        return np.ascontiguousarray(pixels[..., :3])
    if np.issubdtype(pixels.dtype, np.floating):
        from pipeline.render.image import display_image

        return display_image(pixels[..., :3])
    raise ValueError(f"image dtype {pixels.dtype} is neither uint8 (display pixels) nor float "
                     "(linear radiance); convert it first")


def _read(path: Path) -> np.ndarray:
    if not path.is_file():
        raise ValueError(f"{path}: no such image file; expected a PNG (display) or EXR (linear)")
    if path.suffix.lower() in (".exr", ".hdr"):
        from pipeline.render.image import read_exr

        return read_exr(path, "the image to compare")[0]
    from PIL import Image

    with Image.open(path) as opened:
        return np.asarray(opened.convert("RGB"))


def gaussian_window(size: int = WINDOW_PX, sigma: float = GAUSSIAN_SIGMA_PX) -> np.ndarray:
    """Return the normalised 1-D Gaussian taps, (size,) float64, of the separable SSIM window."""
    offsets = np.arange(size, dtype=np.float64) - (size - 1) / 2.0
    taps = np.exp(-0.5 * (offsets / sigma) ** 2)
    return taps / taps.sum()


def _filter_valid(plane: np.ndarray, taps: np.ndarray) -> np.ndarray:
    """Return the separable filter of (h, w) ``plane`` by (k,) ``taps`` at the windows inside
    it, (h - k + 1, w - k + 1)."""
    k = len(taps)
    rows = np.lib.stride_tricks.sliding_window_view(plane, k, axis=0) @ taps
    return np.lib.stride_tricks.sliding_window_view(rows, k, axis=1) @ taps


def ssim_map(image: np.ndarray, reference: np.ndarray) -> np.ndarray:
    """Return the SSIM map, (h - 10, w - 10) float64 in [-1, 1], of two grey images.

    Parameters
    ----------
    image, reference : (h, w) float
        Display luma in [0, 1] (dynamic range ``L = 1``), the same shape, at least 11x11.
    """
    if image.shape != reference.shape:
        raise ValueError(f"image {image.shape} and reference {reference.shape} differ in shape; "
                         "render both at the same resolution")
    if min(image.shape[:2]) < WINDOW_PX:
        raise ValueError(f"SSIM needs at least {WINDOW_PX}x{WINDOW_PX} pixels, got {image.shape[:2]}")
    taps = gaussian_window()
    c1, c2 = K1 ** 2, K2 ** 2
    mean_x, mean_y = _filter_valid(image, taps), _filter_valid(reference, taps)
    var_x = _filter_valid(image * image, taps) - mean_x ** 2
    var_y = _filter_valid(reference * reference, taps) - mean_y ** 2
    covariance = _filter_valid(image * reference, taps) - mean_x * mean_y
    return ((2 * mean_x * mean_y + c1) * (2 * covariance + c2)
            / ((mean_x ** 2 + mean_y ** 2 + c1) * (var_x + var_y + c2)))


def flip_error(image: np.ndarray, reference: np.ndarray) -> tuple[float, np.ndarray]:
    """Return the mean LDR-FLIP error (0 = same, 1 = most different) and its (h, w) map.

    Parameters
    ----------
    image, reference : (h, w, 3) uint8
        Display sRGB pixels.

    Raises
    ------
    ImportError
        ``flip-evaluator`` is not installed (``pip install -e '.[bench]'``, or ``make bench``).
    """
    try:
        import flip_evaluator
    except ImportError as missing:
        raise ImportError("FLIP needs the flip-evaluator package: pip install -e '.[bench]' "
                          "(make bench installs it)") from missing
    error_map, mean_error, _ = flip_evaluator.evaluate(
        reference.astype(np.float32) / 255.0, image.astype(np.float32) / 255.0, "LDR", applyMagma=False)
    return float(mean_error), np.asarray(error_map).reshape(image.shape[:2])


def compare(image, reference, flip: bool = False) -> dict:
    """Return the errors of ``image`` against ``reference``, both seen on the display.

    Parameters
    ----------
    image, reference : array or path
        As :func:`to_display` takes them; the same width and height.
    flip : bool
        Also compute LDR-FLIP (needs the ``[bench]`` extra).

    Returns
    -------
    dict
        ``ssim`` (mean SSIM of the display luma, 1 = identical), ``ssim_error`` (``1 - ssim``), ``mae`` (mean
        absolute difference of display values, 0..1), and ``flip`` (mean LDR-FLIP) when asked.
    """
    shown, truth = to_display(image), to_display(reference)
    score = float(np.mean(ssim_map(display_luma(shown), display_luma(truth))))
    difference = np.abs(shown.astype(np.float64) - truth.astype(np.float64)) / 255.0
    result = {"ssim": score, "ssim_error": 1.0 - score, "mae": float(np.mean(difference))}
    if flip:
        result["flip"] = flip_error(shown, truth)[0]
    return result
