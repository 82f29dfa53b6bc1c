"""Camera geometry: look-at frames, projection onto a 16:9 film back, focal lengths that fit.

Film back in millimetres (USD's camera attributes keep the ratio focal : aperture, so the
numbers read as a 35 mm-style camera in usdview and DCCs).
"""
from __future__ import annotations

import numpy as np

HORIZONTAL_APERTURE_MM = 36.0
VERTICAL_APERTURE_MM = HORIZONTAL_APERTURE_MM * 9.0 / 16.0
NEAREST_DEPTH_M = 0.2
UP = np.array([0.0, 0.0, 1.0])


def look_frames(eyes: np.ndarray, targets: np.ndarray) -> np.ndarray:
    """Return roll-free camera axes (right, up, forward) per frame, (T, 3, 3) float64.

    Parameters
    ----------
    eyes, targets : (T, 3) float
        Camera positions and look-at points, metres; never straight above or below.
    """
    forward = np.asarray(targets, float) - np.asarray(eyes, float)
    forward /= np.linalg.norm(forward, axis=-1, keepdims=True)
    right = np.cross(forward, UP)
    right /= np.linalg.norm(right, axis=-1, keepdims=True)
    up = np.cross(right, forward)
    return np.stack([right, up, forward], axis=-2)


def project(axes: np.ndarray, eyes: np.ndarray, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Return points in camera space as image slopes and depths.

    Parameters
    ----------
    axes : (..., 3, 3) float
        From :func:`look_frames`.
    eyes : (..., 3) float
    points : (..., P, 3) float
        World points, metres.

    Returns
    -------
    slopes : (..., P, 2) float64
        (x / depth, y / depth): right and up over depth.
    depth : (..., P) float64
        Distance along the view axis, metres.
    """
    local = np.einsum("...ij,...pj->...pi", axes, np.asarray(points, float) - np.asarray(eyes, float)[..., None, :])
    depth = local[..., 2]
    slopes = local[..., :2] / np.maximum(depth, NEAREST_DEPTH_M)[..., None]
    return slopes, depth


def image_coordinates(slopes: np.ndarray, focal_mm) -> np.ndarray:
    """Return normalised image coordinates in [-1, 1] across the frame, (..., P, 2) float64.

    Parameters
    ----------
    slopes : (..., P, 2) float
        From :func:`project`.
    focal_mm : float or (...,) float
    """
    focal = np.asarray(focal_mm, float)[..., None, None]
    half = np.array([HORIZONTAL_APERTURE_MM, VERTICAL_APERTURE_MM]) / 2
    return slopes * focal / half


def fitting_focal(slopes: np.ndarray, depth: np.ndarray, margin: float) -> np.ndarray:
    """Return the longest focal length (mm) that keeps every point inside the frame.

    Parameters
    ----------
    slopes : (..., P, 2) float
    depth : (..., P) float
    margin : float
        Fraction of the half frame kept free at each edge.

    Returns
    -------
    (...,) float64
        Millimetres; 0 where a point lies behind or too near the lens.
    """
    half = np.array([HORIZONTAL_APERTURE_MM, VERTICAL_APERTURE_MM]) / 2
    limits = (1.0 - margin) * half / np.maximum(np.abs(slopes), 1e-9)
    focal = limits.min(axis=(-1, -2))
    return np.where((depth > NEAREST_DEPTH_M).all(axis=-1), focal, 0.0)


def xform_euler(axes: np.ndarray) -> np.ndarray:
    """Return ``xformOp:rotateXYZ`` angles (degrees) that turn a USD camera onto ``axes``.

    A USD camera looks along -Z with +Y up; ``rotateXYZ`` applies X, then Y, then Z.
    For a roll-free camera X = 90° + pitch, Y = 0, Z = yaw; yaw is unwrapped over time
    so interpolation between samples never spins.

    Parameters
    ----------
    axes : (T, 3, 3) float
        From :func:`look_frames`.

    Returns
    -------
    (T, 3) float64
    """
    forward = axes[:, 2]
    pitch = np.degrees(np.arctan2(forward[:, 2], np.linalg.norm(forward[:, :2], axis=1)))
    yaw = np.degrees(np.unwrap(np.arctan2(-forward[:, 0], forward[:, 1])))
    return np.stack([90.0 + pitch, np.zeros_like(yaw), yaw], axis=1)
