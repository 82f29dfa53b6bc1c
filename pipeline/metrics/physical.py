"""FS, FP, HSP and HHP as upstream Sitcom-Crafter's ``eval-long-story.py`` defines them
(reference §7), on our 67 SSM2 markers, our scene SDF and our collision proxies.

One departure, forced by the body model: upstream's per-marker height threshold is "the
marker's rest height minus the lowest joint's", and SMPL-X's joint set includes heel and
toe landmarks on the sole, so its lowest joint lies on the floor. Our mixamo skeleton's
lowest joint (the toe base) is 3 cm above the sole, which would push every threshold 3 cm
below the floor and make FS and FP vacuous; we use the rest sole (z = 0) instead.
"""

from __future__ import annotations

import numpy as np

from pipeline.body.markers import FOOT_MARKER_INDICES

#: Contact test of FS: squared per-frame displacement below this (m²/frame²) ...
CONTACT_SPEED2 = 0.001
#: ... and height below the threshold plus this, metres.
CONTACT_HEIGHT_M = 0.005
#: HHP samples every this many frames, as upstream.
HHP_STRIDE = 10
WINDING_INSIDE = 0.99


def foot_thresholds(body) -> np.ndarray:
    """Return the per-foot-marker height thresholds, (6,) metres: rest height above the rest sole."""
    rest = body.marker_rest_positions[list(FOOT_MARKER_INDICES), 2].astype(np.float64)
    return rest - float(body.rest_vertices[:, 2].min())


def foot_sliding(markers, thresholds) -> float:
    """Return FS: mean over frames of the mean squared displacement of feet markers in contact.

    Parameters
    ----------
    markers : (T, 67, 3) float
        Metres, world space, floor at z = 0.
    thresholds : (6,) float
        From :func:`foot_thresholds`.
    """
    feet = np.asarray(markers, dtype=np.float64)[:, list(FOOT_MARKER_INDICES)]
    if len(feet) < 2:
        return 0.0
    velocity = np.diff(feet, axis=0)
    height = feet[:-1, :, 2]
    contact = (np.sum(velocity ** 2, axis=-1) < CONTACT_SPEED2) & (height < thresholds + CONTACT_HEIGHT_M)
    per_marker = np.mean(velocity ** 2, axis=-1)
    counts = contact.sum(axis=1)
    per_frame = np.where(counts > 0, np.sum(per_marker * contact, axis=1) / np.maximum(counts, 1), 0.0)
    return float(per_frame.mean())


def foot_penetration(markers, thresholds) -> float:
    """Return FP: mean over frames of the mean depth |h - thr| of feet markers below their threshold, metres."""
    height = np.asarray(markers, dtype=np.float64)[:, list(FOOT_MARKER_INDICES), 2]
    below = height < thresholds
    counts = below.sum(axis=1)
    depth = np.abs(height - thresholds) * below
    per_frame = np.where(counts > 0, depth.sum(axis=1) / np.maximum(counts, 1), 0.0)
    return float(per_frame.mean()) if len(per_frame) else 0.0


def scene_penetration(markers, sdf) -> float:
    """Return HSP: the mean over frames of the number of markers with SDF < 0.

    Parameters
    ----------
    markers : (T, 67, 3) float
    sdf : SdfGrid
    """
    markers = np.asarray(markers, dtype=np.float64)
    inside = sdf.query(markers.reshape(-1, 3)).reshape(markers.shape[:2]) < 0
    return float(inside.sum(axis=1).mean()) if len(markers) else 0.0


def winding_numbers(points, vertices, faces) -> np.ndarray:
    """Return the generalized winding number of each point w.r.t. a triangle mesh, (n,).

    Van Oosterom-Strackee solid angles summed over triangles, divided by 4π: ~1 inside a
    closed, outward-oriented mesh, ~0 outside, graceful for holes.

    Parameters
    ----------
    points : (n, 3) float
    vertices : (V, 3) float
    faces : (F, 3) int
    """
    triangles = np.asarray(vertices, dtype=np.float64)[np.asarray(faces)]
    a, b, c = (triangles[None, :, k] - np.asarray(points, dtype=np.float64)[:, None] for k in range(3))
    la, lb, lc = (np.linalg.norm(x, axis=-1) for x in (a, b, c))
    numerator = np.einsum("nfi,nfi->nf", a, np.cross(b, c))
    denominator = (la * lb * lc + np.einsum("nfi,nfi->nf", a, b) * lc
                   + np.einsum("nfi,nfi->nf", b, c) * la + np.einsum("nfi,nfi->nf", c, a) * lb)
    return 2 * np.arctan2(numerator, denominator).sum(axis=1) / (4 * np.pi)


def _inside_cost(points, other_vertices, faces) -> float:
    inside = np.abs(winding_numbers(points, other_vertices, faces)) >= WINDING_INSIDE
    if not inside.any():
        return 0.0
    distance = np.linalg.norm(points[inside][:, None] - other_vertices[None], axis=-1).min(axis=1)
    return float(np.sum(distance ** 2))


def human_penetration(proxy_a, faces_a, proxy_b, faces_b, stride: int = HHP_STRIDE) -> float:
    """Return HHP of two characters: summed squared depth (m²) over sampled frames with mutual penetration.

    Every ``stride``-th frame, each proxy vertex of one body inside the other (winding
    number ≥ 0.99) adds its squared distance to the other's nearest proxy vertex, both
    ways; the total is divided by the number of sampled frames whose score is positive.

    Parameters
    ----------
    proxy_a, proxy_b : (T, P, 3) float
        Skinned collision proxies, metres (trimmed to the same length).
    faces_a, faces_b : (F, 3) int
    """
    frames = min(len(proxy_a), len(proxy_b))
    total, penetrating = 0.0, 0
    for frame in range(0, frames, stride):
        a, b = np.asarray(proxy_a[frame], np.float64), np.asarray(proxy_b[frame], np.float64)
        if np.any(a.max(axis=0) < b.min(axis=0)) or np.any(b.max(axis=0) < a.min(axis=0)):
            continue
        score = _inside_cost(a, b, faces_b) + _inside_cost(b, a, faces_a)
        if score > 0:
            total += score
            penetrating += 1
    return total / penetrating if penetrating else 0.0
