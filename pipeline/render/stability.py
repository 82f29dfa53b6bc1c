"""Temporal stability of a rendered sequence: frame-to-frame change on pixels that stay still.

A pixel is *static* between two frames when its first-hit albedo and shading normal are the
same in both (rendered with the same seed, so only moving geometry changes them) and no moving
pixel lies within ``margin`` pixels (edges, soft contact). On static pixels any change of the
display image from one frame to the next is noise the eye reads as flicker (plus a little real
change: moving characters' shadows and bounce light, the same for every renderer setting).
"""
from __future__ import annotations

import numpy as np

from pipeline.errors import RenderError

STATIC_TOLERANCE = 1e-4
STATIC_MARGIN_PX = 2


def static_pixels(aovs_a: np.ndarray, aovs_b: np.ndarray, margin: int = STATIC_MARGIN_PX,
                  tolerance: float = STATIC_TOLERANCE) -> np.ndarray:
    """Return the pixels whose first hit is the same in two frames, (h, w) bool.

    Parameters
    ----------
    aovs_a, aovs_b : (h, w, c) float
        AOV images of the two frames (albedo, normals, ...) rendered with the same seed and
        camera.
    margin : int
        Pixels this close (Chebyshev distance, px) to a changed pixel are not static either.
    tolerance : float
        Largest per-channel difference still counted as unchanged.
    """
    from scipy.ndimage import binary_dilation

    if aovs_a.shape != aovs_b.shape:
        raise RenderError(f"AOV images differ in shape {aovs_a.shape} vs {aovs_b.shape}; render "
                          "both frames at one resolution")
    changed = np.abs(np.asarray(aovs_a, np.float64) - aovs_b).max(axis=2) > tolerance
    if margin > 0 and changed.any():
        changed = binary_dilation(changed, np.ones((2 * margin + 1, 2 * margin + 1), bool))
    return ~changed


def static_flicker(frames: list[np.ndarray], masks: list[np.ndarray]) -> float:
    """Return the mean frame-to-frame change on static pixels, display units in [0, 1].

    Parameters
    ----------
    frames : list of (h, w, 3) uint8
        Consecutive display images (n >= 2).
    masks : list of (h, w) bool
        ``n - 1`` static-pixel masks, one per consecutive pair (see ``static_pixels``).
    """
    if len(frames) < 2 or len(masks) != len(frames) - 1:
        raise RenderError(f"flicker needs n >= 2 frames and n - 1 masks, got {len(frames)} "
                          f"frames and {len(masks)} masks")
    changes, counted = 0.0, 0
    for before, after, mask in zip(frames[:-1], frames[1:], masks):
        if not mask.any():
            continue
        delta = np.abs(after.astype(np.float64) - before.astype(np.float64)).mean(axis=2) / 255.0
        changes += float(delta[mask].sum())
        counted += int(mask.sum())
    if counted == 0:
        raise RenderError("no pixel stays still between these frames; pick frames with a "
                          "static camera (e.g. --camera wide_master)")
    return changes / counted
