"""Where a camera may stand and what it can see, from the scene's signed distance field."""
from __future__ import annotations

import numpy as np

#: Free space around the lens, metres (a camera body and its operator's hands).
CLEARANCE_M = 0.3
#: Free space a sight line needs, metres.
SIGHT_CLEARANCE_M = 0.02
#: The end of a sight line that may graze what the subject touches (a sofa back), metres.
SIGHT_END_SKIP_M = 0.25
SIGHT_SAMPLES = 24
#: Distance a camera keeps from every character's head and hips, metres.
CHARACTER_CLEARANCE_M = 0.6
#: Where foreground rays run across the frame, fractions of its half-width left and right.
FOREGROUND_OFFSETS = (-0.75, 0.75)
#: Foreground is what stands nearer than this fraction of the subjects' distance.
FOREGROUND_DEPTH = 0.7


def inside_grid(sdf, points: np.ndarray) -> np.ndarray:
    """Return whether points lie inside the SDF grid's box, (n,) bool (outside is unknown space)."""
    points = np.asarray(points, float).reshape(-1, 3)
    upper = sdf.origin + (np.array(sdf.values.shape) - 1) * sdf.cell
    return np.all((points >= sdf.origin) & (points <= upper), axis=1)


def free_space(sdf, points: np.ndarray) -> np.ndarray:
    """Return the clearance at points, (n,) float64 metres: the SDF, or -inf outside its grid."""
    points = np.asarray(points, float).reshape(-1, 3)
    return np.where(inside_grid(sdf, points), sdf.query(points).astype(np.float64), -np.inf)


def sight_clearance(sdf, eyes: np.ndarray, targets: np.ndarray) -> np.ndarray:
    """Return the least clearance along each sight line from an eye to a target.

    The last ``SIGHT_END_SKIP_M`` before the target is not sampled: a head resting
    against a sofa back is still seen.

    Parameters
    ----------
    eyes, targets : (n, 3) float
        Metres.

    Returns
    -------
    (n,) float64
        Metres (negative: the line passes through geometry).
    """
    eyes = np.asarray(eyes, float).reshape(-1, 3)
    targets = np.asarray(targets, float).reshape(-1, 3)
    offset = targets - eyes
    length = np.linalg.norm(offset, axis=1, keepdims=True)
    end = np.clip(1.0 - SIGHT_END_SKIP_M / np.maximum(length, 1e-9), 0.0, 1.0)
    fractions = np.linspace(0.0, 1.0, SIGHT_SAMPLES)[None, :] * end
    samples = eyes[:, None, :] + fractions[..., None] * offset[:, None, :]
    return free_space(sdf, samples.reshape(-1, 3)).reshape(len(eyes), SIGHT_SAMPLES).min(axis=1)


def foreground_blocked(sdf, eyes: np.ndarray, targets: np.ndarray, half_width: np.ndarray,
                       offsets=FOREGROUND_OFFSETS, depth: float = FOREGROUND_DEPTH) -> np.ndarray:
    """Return whether geometry stands in the foreground of the frame, (n, k) bool.

    From each eye, rays run toward the frame's sides at horizontal ``offsets`` (fractions of
    the half-width, at the target's height) out to ``depth`` of the target's distance; a ray
    passing within one SDF cell of a surface meets a foreground occluder (a wall edge, a
    bookcase) that would fill that side of the picture in front of the subjects.

    Parameters
    ----------
    eyes, targets : (n, 3) float
        Metres.
    half_width : (n,) float
        The frame's half-width per unit of depth (half the aperture over the focal length).
    """
    eyes = np.asarray(eyes, float).reshape(-1, 3)
    forward = np.asarray(targets, float).reshape(-1, 3) - eyes
    distance = np.linalg.norm(forward, axis=1, keepdims=True)
    forward /= np.maximum(distance, 1e-9)
    right = np.cross(forward, [0.0, 0.0, 1.0])
    right /= np.maximum(np.linalg.norm(right, axis=1, keepdims=True), 1e-9)
    # Samples start past the lens's own clearance, which is checked on its own.
    fractions = np.linspace(0.0, 1.0, SIGHT_SAMPLES)
    reach = CLEARANCE_M + fractions[None, :] * np.maximum(depth * distance - CLEARANCE_M, 0.0)
    blocked = []
    for offset in offsets:
        direction = forward + (offset * np.asarray(half_width, float))[:, None] * right
        samples = eyes[:, None, :] + reach[..., None] * direction[:, None, :]
        least = free_space(sdf, samples.reshape(-1, 3)).reshape(len(eyes), SIGHT_SAMPLES).min(axis=1)
        blocked.append(least < sdf.cell)
    return np.stack(blocked, axis=1)


def push_clear(sdf, points: np.ndarray, clearance: float, steps: int = 8) -> np.ndarray:
    """Return points moved up the SDF gradient until their clearance exceeds ``clearance``.

    Parameters
    ----------
    points : (n, 3) float
        Metres; those already clear are returned unchanged.
    clearance : float
        Metres.
    """
    points = np.array(points, dtype=np.float64).reshape(-1, 3)
    step = sdf.cell
    for _ in range(steps):
        distance = free_space(sdf, points)
        short = distance <= clearance
        if not short.any():
            break
        near = points[short]
        gradient = np.stack([free_space(sdf, near + step * axis) - free_space(sdf, near - step * axis)
                             for axis in np.eye(3)], axis=1)
        gradient = np.nan_to_num(gradient, nan=0.0, posinf=0.0, neginf=0.0)
        norm = np.linalg.norm(gradient, axis=1, keepdims=True)
        direction = np.where(norm > 1e-9, gradient / np.maximum(norm, 1e-9), 0.0)
        shortfall = np.minimum(clearance - distance[short], 1.0)
        points[short] = near + direction * (np.nan_to_num(shortfall, neginf=1.0) + 0.02)[:, None]
    return points
