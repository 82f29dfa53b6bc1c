"""Where a character goes to reach an object: reachable free floor at the object's accessible side.

Upstream Sitcom-Crafter samples a walk goal in the target's box grown about its centre;
a door panel inside a wall, or anything against a wall, never reaches the walkable band
that way. Here the goal is drawn among the walkable cells the character can reach that
lie nearest the object's box (within ``NEAR_BAND_M`` of the nearest): in front of a door
leaf on the side the character is on, at the free side of a table, before a TV. A seat is
approached from its front when that is free (the upstream rule), else from its side or
at an angle, from the free floor nearest its stand spot with a clear line to it.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.ndimage import label as connected_regions

from pipeline.errors import SceneError
from pipeline.scene.navmesh import WalkableGrid

#: Goals are drawn among reachable cells at most this much farther from the object than the nearest, metres.
NEAR_BAND_M = 0.15
#: A goal farther than this from the object's box does not reach it: it is reported as a repair, metres.
REACH_M = 1.5
#: Seat approach points lie this far from the stand spot (metres) ...
SEAT_APPROACH_RANGE_M = (0.35, 1.4)
#: ... within this angle of the seat's facing (front, sides and angles; never from behind), radians.
SEAT_APPROACH_HALF_ANGLE = np.radians(115.0)
#: The straight last steps to the stand spot keep clearance from the scene (SDF) at these
#: heights above the floor, metres: the legs pass close to a seat's front, the trunk (above
#: seat and table tops) needs its half-depth, so a stand spot under a table top is not free.
LINE_HEIGHTS_M = (0.15, 0.35, 0.6, 0.8, 1.0, 1.25, 1.5)
LINE_CLEARANCES_M = (0.06, 0.06, 0.06, 0.12, 0.12, 0.12, 0.12)


@dataclass(frozen=True)
class WalkTarget:
    """A walk goal near an object.

    Attributes
    ----------
    xy : (2,) float64
        The goal, metres.
    gap_m : float
        Distance from the goal to the object's box (xy), metres.
    repair : str or None
        Set when the goal does not reach the object (farther than ``REACH_M``): what was done.
    """

    xy: np.ndarray
    gap_m: float
    repair: str | None = None


def reachable_cells(grid: WalkableGrid, start_xy: np.ndarray | None) -> np.ndarray:
    """Return the walkable cells connected to ``start_xy`` (all walkable cells when None).

    Parameters
    ----------
    grid : WalkableGrid
    start_xy : (2,) float or None
        Metres; snapped to the nearest walkable cell first.

    Returns
    -------
    reachable : (nx, ny) bool
        4-connected to the start's cell (the path finder never cuts corners).
    """
    if start_xy is None:
        return grid.walkable.copy()
    start = grid.world_to_cell(grid.nearest_walkable(np.asarray(start_xy, dtype=np.float64)[None]))[0]
    regions, _ = connected_regions(grid.walkable)
    return regions == regions[start[0], start[1]]


def box_distance(points_xy: np.ndarray, bounds: np.ndarray) -> np.ndarray:
    """Return the xy distance of each point to a box, (n,) metres (0 inside).

    Parameters
    ----------
    points_xy : (n, 2) float
        Metres.
    bounds : (2, 3) or (2, 2) float
        The box's min and max corners, metres.
    """
    bounds = np.asarray(bounds, dtype=np.float64)[:, :2]
    outside = np.maximum(0.0, np.maximum(bounds[0] - points_xy, points_xy - bounds[1]))
    return np.linalg.norm(outside, axis=1)


def walk_target(grid: WalkableGrid, bounds: np.ndarray, start_xy: np.ndarray | None,
                rng: np.random.Generator, name: str | None = None) -> WalkTarget:
    """Return a walk goal at the object's accessible side, reachable from ``start_xy``.

    Parameters
    ----------
    grid : WalkableGrid
    bounds : (2, 3) float
        The object's world box, metres.
    start_xy : (2,) float or None
        Where the character stands now, metres (None: any walkable cell).
    rng : numpy.random.Generator
        One draw among the near cells.
    name : str, optional
        The object's prim path, for messages.

    Returns
    -------
    WalkTarget
        ``repair`` says so when the nearest reachable floor is farther than ``REACH_M``.

    Raises
    ------
    SceneError
        No walkable cell is reachable at all.
    """
    reachable = reachable_cells(grid, start_xy)
    cells = np.argwhere(reachable)
    if len(cells) == 0:
        raise SceneError("no walkable floor is reachable: the floor is fully covered or the start is "
                         "enclosed; free some floor", where=name)
    centres = grid.cell_to_world(cells)
    distance = box_distance(centres, bounds)
    near = np.flatnonzero(distance <= distance.min() + NEAR_BAND_M)
    pick = near[int(rng.integers(len(near)))]
    gap = float(distance[pick])
    repair = None
    if gap > REACH_M:
        repair = (f"{name or 'the target'} has no free floor within {REACH_M} m that can be reached "
                  f"(nearest {distance.min():.2f} m): walked to the nearest reachable point instead")
    return WalkTarget(centres[pick], gap, repair)


def clear_line(sdf, a: np.ndarray, b: np.ndarray) -> bool:
    """Return whether the straight walk from ``a`` to ``b`` (2,) keeps clear of the scene.

    Sampled every 5 cm at ``LINE_HEIGHTS_M`` above the floor, each with its
    ``LINE_CLEARANCES_M``.
    """
    a, b = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
    samples = max(2, int(np.ceil(np.linalg.norm(b - a) / 0.05)) + 1)
    line = a + np.linspace(0.0, 1.0, samples)[:, None] * (b - a)
    points = np.concatenate([np.column_stack([line, np.full(len(line), z)]) for z in LINE_HEIGHTS_M])
    needed = np.repeat(np.asarray(LINE_CLEARANCES_M), len(line))
    return bool(np.all(sdf.query(points) > needed))


def seat_approach(scene, stand_xy: np.ndarray, facing: np.ndarray, start_xy: np.ndarray | None = None,
                  rng: np.random.Generator | None = None) -> np.ndarray | None:
    """Return a walkable point from which a person steps straight to a seat's stand spot, or None.

    Candidates are the reachable walkable cells ``SEAT_APPROACH_RANGE_M`` from the stand
    spot within ``SEAT_APPROACH_HALF_ANGLE`` of the seat's facing, whose straight line to
    the stand spot is clear (:func:`clear_line`); the nearest to the seat's front axis
    wins (then the nearest), so a free front is used first, then an angle, then a side.

    Parameters
    ----------
    scene : SceneGrid
    stand_xy : (2,) float
        Where the pelvis stands before sitting down, metres.
    facing : (2,) float
        The seat's facing (unit), world.
    start_xy : (2,) float, optional
        The character's position: only cells reachable from it count.
    rng : numpy.random.Generator, optional
        Breaks ties among equally good cells (default: the first).

    Returns
    -------
    (2,) float64 or None
        Metres; None when no candidate has a clear line.
    """
    grid = scene.walkable
    stand_xy = np.asarray(stand_xy, dtype=np.float64)
    forward = np.asarray(facing, dtype=np.float64)[:2]
    forward = forward / np.linalg.norm(forward)
    cells = np.argwhere(reachable_cells(grid, start_xy))
    centres = grid.cell_to_world(cells)
    offset = centres - stand_xy
    distance = np.linalg.norm(offset, axis=1)
    cosine = (offset @ forward) / np.maximum(distance, 1e-9)
    angle = np.arccos(np.clip(cosine, -1.0, 1.0))
    keep = (distance >= SEAT_APPROACH_RANGE_M[0]) & (distance <= SEAT_APPROACH_RANGE_M[1]) \
        & (angle <= SEAT_APPROACH_HALF_ANGLE)
    if not keep.any():
        return None
    candidates, angle, distance = centres[keep], angle[keep], distance[keep]
    # Round the angle to 15° steps so nearby cells at about the same angle compete by distance
    # to the middle of the upstream 1.0-1.2 m range only when nothing nearer the front is free.
    cost = np.round(angle / np.radians(15.0)) * 10.0 + np.abs(distance - 0.9)
    if rng is not None:
        cost = cost + 1e-3 * rng.random(len(cost))
    for index in np.argsort(cost, kind="stable")[:400]:
        if clear_line(scene.sdf, candidates[index], stand_xy):
            return candidates[index]
    return None


def blocking_object(scene, xy: np.ndarray, exclude: tuple[str, ...] = ()) -> str | None:
    """Return the prim path of the object whose box is nearest to ``xy`` (2,), floors and rugs aside.

    Names what stands in the way in "no free approach" messages.
    """
    from pipeline.scene.vocabulary import FLOOR_COVER_CLASSES, canonical_class

    best, best_distance = None, np.inf
    for obj in scene.objects:
        if obj.prim_path in exclude or obj.label == "floor" or canonical_class(obj.label) in FLOOR_COVER_CLASSES:
            continue
        distance = float(box_distance(np.asarray(xy, dtype=np.float64)[None], obj.bounds)[0])
        if distance < best_distance:
            best, best_distance = obj.prim_path, distance
    return best
