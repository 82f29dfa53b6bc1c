"""Seats shared by several people: each gets a part of the seat top, side by side.

Two people told to sit on one sofa sit side by side, not in each other. A seat that several
characters' orders sit on is cut into one equal part per character along its width
(:func:`split_part`), wide enough parts only (one sitter: the part between its armrests or
bolsters); and given where people already seated on a
seat have their hips, :func:`free_part` cuts it down to one person's width at the free place
farthest from them. Either way the seat generator, which sits in the middle of a narrow
seat, puts each person on their own part.
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np

#: Hip centres of two people sitting side by side are at least this far apart (a loveseat's), metres.
HIPS_APART_M = 0.45
#: Half the seat width one person takes; the hips keep this far from the seat's ends, metres.
HALF_PLACE_M = 0.22
#: Places tried along the seat, per metre of its width.
PLACES_PER_M = 40
#: Where a seat's sittable stretch is probed: heights over the seat and depth in front of its back
#: edge (the hips), and how near geometry ends it (an armrest), metres.
PROBE_HEIGHTS_M = (0.12, 0.25)
PROBE_DEPTH_M = 0.2
PROBE_HIT_M = 0.03


def _clip(polygon: np.ndarray, normal: np.ndarray, offset: float) -> np.ndarray:
    """Return the convex ``polygon`` (k, 2) cut to ``points @ normal >= offset`` (Sutherland-Hodgman)."""
    kept = []
    for k in range(len(polygon)):
        a, b = polygon[k], polygon[(k + 1) % len(polygon)]
        side_a, side_b = a @ normal - offset, b @ normal - offset
        if side_a >= 0:
            kept.append(a)
        if side_a * side_b < 0:
            kept.append(a + (b - a) * side_a / (side_a - side_b))
    return np.array(kept).reshape(-1, 2)


def _axes(affordance) -> tuple[np.ndarray, np.ndarray]:
    """Return the seat's unit forward (its facing) and lateral (along its width) axes, (2,) each."""
    forward = np.asarray(affordance["facing"][:2], dtype=np.float64)
    forward = forward / np.linalg.norm(forward)
    return forward, np.array([-forward[1], forward[0]])


def _cut(info, lateral: np.ndarray, low: float, high: float):
    """Return ``info`` with its seat top cut to ``low <= points @ lateral <= high`` (metres)."""
    affordance = info.affordance
    surface = np.asarray(affordance["surface"], dtype=np.float64)
    polygon = _clip(_clip(surface[:, :2], lateral, low), -lateral, -high)
    cut = np.column_stack([polygon, np.full(len(polygon), float(affordance["seat_height_m"]))])
    return replace(info, affordance={**affordance, "surface": cut})


def sittable_span(info, sdf) -> tuple[float, float]:
    """Return the stretch of the seat, along its lateral axis (metres), that hips can sit on.

    The seat-top polygon's width, narrowed to where a ray along the seat at hip height
    (``PROBE_HEIGHTS_M`` over the seat, ``PROBE_DEPTH_M`` in front of its back edge) first
    meets geometry on either side of the middle: a sofa's armrests or bolsters, whose seat
    cushion often shows beside them and widens the polygon. A height already blocked over the
    middle meets something above the seat (the top of a table a bench is tucked under), not an
    end, and is not probed.
    """
    affordance = info.affordance
    forward, lateral = _axes(affordance)
    points = np.asarray(affordance["surface"], dtype=np.float64)[:, :2]
    across, depth = points @ lateral, points @ forward
    low, high = float(across.min()), float(across.max())
    middle = 0.5 * (low + high)
    back = float(depth.min()) + min(PROBE_DEPTH_M, 0.45 * float(np.ptp(depth)))
    steps = np.arange(0.0, 0.5 * (high - low) + 1e-9, 0.01)
    span = []
    for sign, end in ((-1.0, low), (1.0, high)):
        t = middle + sign * steps
        xy = t[:, None] * lateral + back * forward
        z = float(affordance["seat_height_m"]) + np.array(PROBE_HEIGHTS_M)
        probe = np.column_stack([np.repeat(xy, len(z), axis=0), np.tile(z, len(xy))])
        hits = sdf.query(probe).reshape(len(xy), len(z)) < PROBE_HIT_M
        blocked = hits[:, ~hits[0]].any(axis=1)
        span.append(float(t[np.argmax(blocked)]) if blocked.any() else end)
    return span[0], span[1]


def split_part(info, index: int, count: int, sdf):
    """Return ``info`` with its seat top cut to the ``index``-th of ``count`` equal parts along its width.

    Parts divide :func:`sittable_span` along the seat's lateral axis (its facing turned +90
    degrees); one sitter gets the whole span (not the cushion under a bolster or an armrest).
    A seat too narrow for ``count`` parts of ``2 * HALF_PLACE_M`` each is returned as it is (a
    chair shared: who sits when decides, :func:`free_part`).
    """
    _, lateral = _axes(info.affordance)
    low, high = sittable_span(info, sdf)
    width = (high - low) / count
    across = np.asarray(info.affordance["surface"], dtype=np.float64)[:, :2] @ lateral
    if width < 2 * HALF_PLACE_M or count == 1 and (low, high) == (across.min(), across.max()):
        return info
    return _cut(info, lateral, low + index * width, low + (index + 1) * width)


def free_part(info, taken_xy: list[np.ndarray], sdf):
    """Return ``info`` with its seat cut to the free place beside the people on it, or None when full.

    Parameters
    ----------
    info : pipeline.scene.grid.ObjectInfo
        A seat (``affordance`` with ``surface`` (k, 3) and ``facing`` (3,)).
    taken_xy : list of (2,) float
        Hip (pelvis) positions of the people sitting on it, metres.
    sdf : pipeline.scene.sdf.SdfGrid
        The scene (:func:`sittable_span`).

    Returns
    -------
    ObjectInfo or None
        A copy whose ``affordance["surface"]`` is the seat top between ``±HALF_PLACE_M`` of
        the chosen hip place along the seat: among places ``HALF_PLACE_M`` inside the ends of
        its :func:`sittable_span` and at least ``HIPS_APART_M`` from every taken hip, the one farthest from the
        nearest of them (ties: nearest the seat's middle). None when no such place exists.
    """
    _, lateral = _axes(info.affordance)
    low, high = sittable_span(info, sdf)
    low, high = low + HALF_PLACE_M, high - HALF_PLACE_M
    taken = np.array([np.asarray(xy, dtype=np.float64)[:2] @ lateral for xy in taken_xy])
    if high < low:
        return None
    places = np.linspace(low, high, max(2, int(np.ceil((high - low) * PLACES_PER_M)) + 1))
    distance = np.abs(places[:, None] - taken[None]).min(axis=1)
    allowed = distance >= HIPS_APART_M
    if not allowed.any():
        return None
    middle = 0.5 * (low + high)
    best = places[allowed][np.lexsort((np.abs(places[allowed] - middle), -distance[allowed]))[0]]
    return _cut(info, lateral, best - HALF_PLACE_M, best + HALF_PLACE_M)
