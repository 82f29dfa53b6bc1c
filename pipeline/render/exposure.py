"""Exposure measured on display images: where skin and the set sit on the display (issue 17 §2).

Character pixels are found by their albedo AOV (``StageScene(aovs=True)`` channels 3:6): a
pixel whose albedo equals one of the cast's look colours (the box filter keeps it exact away
from edges). Luminance is the Rec.709 luma of the 8-bit display values, in [0, 1].
"""
from __future__ import annotations

import numpy as np

#: A display value at or above this (8-bit) in any channel counts as clipped.
CLIPPED = 250
#: The ranges a sitcom frame aims at (display luma): skin bright but not blown, the set bright.
SKIN_RANGE = (0.45, 0.8)
BACKGROUND_RANGE = (0.35, 0.75)


def display_luma(pixels: np.ndarray) -> np.ndarray:
    """Return the Rec.709 luma, (h, w) float64 in [0, 1], of (h, w, 3) uint8 display pixels."""
    return (np.asarray(pixels, dtype=np.float64)[..., :3] / 255.0) @ np.array([0.2126, 0.7152, 0.0722])


def albedo_mask(albedo: np.ndarray, colours, tolerance: float = 0.01) -> np.ndarray:
    """Return the (h, w) bool mask of pixels whose albedo is one of ``colours`` ((k, 3) linear RGB)."""
    albedo = np.asarray(albedo, dtype=np.float64)[..., :3]
    mask = np.zeros(albedo.shape[:2], dtype=bool)
    for colour in np.atleast_2d(np.asarray(colours, dtype=np.float64)):
        mask |= np.abs(albedo - colour).max(axis=-1) < tolerance
    return mask


def exposure_report(pixels: np.ndarray, albedo: np.ndarray, skin_colours, look_colours) -> dict:
    """Return where skin, the characters and the background sit on the display.

    Parameters
    ----------
    pixels : (h, w, 3) uint8
        The display image (``display_image``).
    albedo : (h, w, 3) float
        The albedo AOV of the same render.
    skin_colours : (k, 3) float
        The cast's skin tones (linear RGB).
    look_colours : (m, 3) float
        Every colour of the cast's looks (skin, hair, clothes, eyes).

    Returns
    -------
    dict
        ``skin_median``, ``character_median``, ``background_median`` (display luma), the pixel
        counts ``skin_pixels`` and ``character_pixels``, and ``skin_clipped`` (fraction of skin
        pixels with a channel at or above ``CLIPPED``).
    """
    luma = display_luma(pixels)
    skin = albedo_mask(albedo, skin_colours)
    character = albedo_mask(albedo, look_colours) | skin
    clipped = (np.asarray(pixels)[..., :3] >= CLIPPED).any(axis=-1)
    return {
        "skin_median": float(np.median(luma[skin])) if skin.any() else float("nan"),
        "character_median": float(np.median(luma[character])) if character.any() else float("nan"),
        "background_median": float(np.median(luma[~character])),
        "skin_pixels": int(skin.sum()), "character_pixels": int(character.sum()),
        "skin_clipped": float(clipped[skin].mean()) if skin.any() else 0.0,
    }
