"""Rearrangements that make furniture usable: chairs, stools and benches pushed in under a table pulled out.

A chair pushed in at a dining table or a desk has the table top where a person stands to
sit down. The scene module pulls such a seat straight back (away from its facing) until
``FREE_M`` of floor lies clear in front of its seat, ``FEET_FREE_M`` where what stands there
comes down to the floor (a kitchen counter or island: no room under it for the feet of one
standing to sit down), as far as the floor behind it allows and never into a doorway's way
through, and records the move: a translate on the seat's prim in the scene layer and a note in
``crafter:notes``. What cannot be pulled out far enough stays where it is, noted with what
stands behind it; the seat generator then approaches it from the side or says it cannot.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pipeline.scene.doors import is_door
from pipeline.scene.grid import SHELL_LABELS
from pipeline.scene.room import Room, SceneObject
from pipeline.scene.vocabulary import FLOOR_COVER_CLASSES, canonical_class
from pipeline.scene.voxel import surface_points

#: Classes that are pulled out when pushed in.
MOVABLE_SEATS = frozenset({"chair", "stool", "bench"})
#: Free floor a person needs in front of the seat's front edge to stand and sit down, and what
#: leaves them room to step in from the side and turn, metres.
FREE_M = 0.34
ROOMY_FREE_M = 0.5
#: Floor a pull leaves behind the seat where it can (a way past it), metres; the seat gets the
#: room to sit first, and narrows what lies behind only when there is no other way.
AISLE_M = 0.6
#: What it needs where geometry under ``FEET_HEIGHT_M`` stands that close (the toes go under a
#: table top, not into a cabinet): the standing body 0.2 m before the edge, toes to 0.4, a margin, metres.
FEET_FREE_M = 0.55
FEET_HEIGHT_M = 0.5
#: Share of the face before the seat's width, up to ``FEET_HEIGHT_M``, such geometry fills to
#: count as a cabinet front, and the cell size it is counted in, metres.
CABINET_SPAN = 0.6
CABINET_CELL_M = 0.06
#: A stool (no front of its own) within this of a table or counter top faces it, metres; such a
#: top stands at least as high as the seat less ``FACE_TOP_BELOW_M``, at most ``FACE_TOP_MAX_M``.
FACE_WITHIN_M = 0.3
FACE_TOP_BELOW_M = 0.1
FACE_TOP_MAX_M = 1.3
#: The most a seat is pulled, metres.
MAX_PULL_M = 0.9
#: Floor kept free before and behind a door leaf (its way in and out), and beyond its sides, metres:
#: a chair is not pulled out into a doorway.
DOOR_CLEAR_M = 0.7
DOOR_SIDE_M = 0.1
#: What counts as in the way: geometry between these heights above the floor, metres.
BLOCK_HEIGHTS_M = (0.08, 1.2)
SAMPLE_SPACING_M = 0.03


@dataclass(frozen=True)
class Pull:
    """One seat moved: its name and the world offset applied, (3,) metres."""

    name: str
    offset: np.ndarray


def _points_near(objects: list[SceneObject], low: np.ndarray, high: np.ndarray) -> np.ndarray:
    """Return surface samples (n, 3) of ``objects`` inside the box ``low``-``high`` (3,), metres."""
    found = []
    for obj in objects:
        bounds = obj.world_bounds()
        if np.any(bounds[0] > high) or np.any(bounds[1] < low):
            continue
        for vertices, faces in obj.world_meshes():
            triangles = vertices[np.asarray(faces, np.int64)]
            keep = np.all(triangles.max(axis=1) >= low, axis=1) & np.all(triangles.min(axis=1) <= high, axis=1)
            if not keep.any():
                continue
            used, remap = np.unique(np.asarray(faces)[keep], return_inverse=True)
            points = surface_points(vertices[used], remap.reshape(-1, 3), SAMPLE_SPACING_M)
            found.append(points[np.all((points >= low) & (points <= high), axis=1)])
    return np.concatenate(found) if found else np.zeros((0, 3))


def _free_ahead(others: list[SceneObject], forward: np.ndarray, lateral: np.ndarray, edge: float,
                across: tuple[float, float], reach: float, back: float = 0.0,
                heights: tuple[float, float] = BLOCK_HEIGHTS_M) -> float:
    """Return how far (m) the floor ahead of ``edge`` along ``forward`` is free, capped at ``reach``.

    Geometry between ``heights`` (m over the floor) counts; geometry up to ``back`` behind the
    edge too (a table top over the seat): then the answer is negative, minus how far it reaches back.
    """
    corners = np.array([edge * forward + a * lateral + r * forward
                        for a in across for r in (-back, reach)])
    low = np.array([*corners.min(axis=0), heights[0]])
    high = np.array([*corners.max(axis=0), heights[1]])
    points = _points_near(others, low, high)
    if len(points) == 0:
        return reach
    along = points[:, :2] @ forward - edge
    side = points[:, :2] @ lateral
    inside = (along >= -back) & (side >= across[0]) & (side <= across[1])
    return float(along[inside].min()) if inside.any() else reach


def _cabinet_ahead(others: list[SceneObject], forward: np.ndarray, lateral: np.ndarray, edge: float,
                   across: tuple[float, float]) -> bool:
    """Return whether geometry within ``FEET_FREE_M`` ahead of ``edge`` fills most (>= ``CABINET_SPAN``)
    of the face across ``across`` from ``BLOCK_HEIGHTS_M[0]`` up to ``FEET_HEIGHT_M``, seen along
    ``forward`` in ``CABINET_CELL_M`` cells: a cabinet or counter front, not a table's legs or stretchers."""
    corners = np.array([edge * forward + a * lateral + r * forward for a in across for r in (0.0, FEET_FREE_M)])
    low = np.array([*corners.min(axis=0), BLOCK_HEIGHTS_M[0]])
    high = np.array([*corners.max(axis=0), FEET_HEIGHT_M])
    points = _points_near(others, low, high)
    along = points[:, :2] @ forward - edge
    side = points[:, :2] @ lateral
    keep = (along >= 0.0) & (along <= FEET_FREE_M) & (side >= across[0]) & (side <= across[1])
    shape = (max(int(np.ceil((across[1] - across[0]) / CABINET_CELL_M)), 1),
             max(int(np.ceil((FEET_HEIGHT_M - BLOCK_HEIGHTS_M[0]) / CABINET_CELL_M)), 1))
    cells = np.stack([(side[keep] - across[0]) / CABINET_CELL_M,
                      (points[keep, 2] - BLOCK_HEIGHTS_M[0]) / CABINET_CELL_M], axis=1).astype(int)
    cells = np.minimum(cells, np.array(shape) - 1)
    return len(np.unique(cells, axis=0)) >= CABINET_SPAN * shape[0] * shape[1]


def _face_what_it_stands_at(stool: SceneObject, fixed: list[SceneObject]) -> str | None:
    """Turn a stool's facing to the table or counter top it stands at; return that object's name.

    A stool's affordance facing comes from its shape alone, which a round or square seat does not
    give; at a kitchen island it may face its neighbour. The top nearest its footprint (within
    ``FACE_WITHIN_M``, between ``FACE_TOP_BELOW_M`` under the seat and ``FACE_TOP_MAX_M``) wins;
    the facing becomes whichever of its four axis directions points most at that top's nearest
    point. None (facing kept) when no such top stands by.
    """
    affordance = stool.affordance
    bounds = stool.world_bounds()
    centre = bounds.mean(axis=0)[:2]

    def gap(obj):
        box = obj.world_bounds()
        apart = np.maximum(box[0, :2] - bounds[1, :2], bounds[0, :2] - box[1, :2])
        return float(np.linalg.norm(np.maximum(0.0, apart)))
    tops = [obj for obj in fixed
            if affordance.seat_height_m - FACE_TOP_BELOW_M <= obj.world_bounds()[1, 2] <= FACE_TOP_MAX_M
            and gap(obj) <= FACE_WITHIN_M]
    if not tops:
        return None
    top = min(tops, key=gap)
    box = top.world_bounds()
    toward = np.clip(centre, box[0, :2], box[1, :2]) - centre
    facing = np.asarray(affordance.facing[:2], dtype=np.float64)
    axes = np.array([facing, -facing, [-facing[1], facing[0]], [facing[1], -facing[0]]])
    best = axes[int(np.argmax(axes @ toward))]
    affordance.facing = np.array([best[0], best[1], 0.0])
    return top.name


def pull_out_tucked_seats(room: Room) -> tuple[list[Pull], list[str]]:
    """Pull every chair, stool or bench pushed in under something out, in place; return the moves and notes.

    A seat (class in ``MOVABLE_SEATS``, with a sit affordance) is pushed in when less than
    ``FREE_M`` of its front is free of other objects' geometry between ``BLOCK_HEIGHTS_M``
    across its seat's width; ``FEET_FREE_M`` where geometry under ``FEET_HEIGHT_M`` stands
    within that of its front. It is moved back along ``-facing`` until ``ROOMY_FREE_M`` (at a
    cabinet ``FEET_FREE_M``) lies free before it with ``AISLE_M`` left free behind it, else
    ``FREE_M`` with that aisle, else as far as the floor behind allows; at most ``MAX_PULL_M``,
    and short of a door's way through (:func:`_door_zone`). Its transform and affordance
    surface move with it. A stool first faces the table or counter top it stands at
    (:func:`_face_what_it_stands_at`).

    Parameters
    ----------
    room : Room
        Modified in place.

    Returns
    -------
    pulls : list of Pull
    notes : list of str
        One line per seat pulled out, or left pushed in with what blocks it.
    """
    pulls, notes = [], []
    solid = [obj for obj in room.objects
             if obj.label != "floor" and canonical_class(obj.label) not in FLOOR_COVER_CLASSES]
    doorways = [_door_zone(obj) for obj in room.objects if is_door(obj.label)]
    for seat in room.objects:
        affordance = seat.affordance
        if affordance is None or "sit" not in affordance.kinds or canonical_class(seat.label) not in MOVABLE_SEATS:
            continue
        others = [obj for obj in solid if obj is not seat]
        # What stands: other seats move themselves, a wall is no cabinet (a desk's knee room reaches it).
        fixed = [obj for obj in others if canonical_class(obj.label) not in MOVABLE_SEATS | SHELL_LABELS]
        if canonical_class(seat.label) == "stool":
            _face_what_it_stands_at(seat, fixed)
        forward = np.asarray(affordance.facing[:2], dtype=np.float64)
        forward = forward / np.linalg.norm(forward)
        lateral = np.array([-forward[1], forward[0]])
        surface = np.asarray(affordance.surface, dtype=np.float64)[:, :2]
        edge = float((surface @ forward).max())
        across = (float((surface @ lateral).min()) + 0.03, float((surface @ lateral).max()) - 0.03)
        depth = edge - float((surface @ forward).min())
        footprint = seat.world_bounds()
        back = float(min(_corners(footprint) @ forward))
        seat_across = (float(min(c @ lateral for c in _corners(footprint))) + 0.02,
                       float(max(c @ lateral for c in _corners(footprint))) - 0.02)
        behind = _free_ahead(others, -forward, lateral, -back, seat_across, MAX_PULL_M + AISLE_M)
        in_doorway = _pull_clear_of(doorways, footprint, -forward)
        at_cabinet = _cabinet_ahead(fixed, forward, lateral, edge, across)
        # The feet's room at a cabinet front, else room to step in; a way past kept behind where it can be.
        attempts = (((FEET_FREE_M, AISLE_M), (FEET_FREE_M, 0.02), (FREE_M, AISLE_M), (FREE_M, 0.02)) if at_cabinet
                    else ((ROOMY_FREE_M, AISLE_M), (FREE_M, AISLE_M), (FREE_M, 0.02)))
        needs = {clear: clear - _free_ahead(others, forward, lateral, edge, across, clear, back=depth)
                 for clear, _ in attempts}
        if needs[attempts[0][0]] <= 0.0 or (not at_cabinet and needs[FREE_M] <= 0.0):
            continue
        for clear, keep in attempts:
            needed = needs[clear]
            pull = min(needed, behind - keep, MAX_PULL_M, in_doorway)
            if needed <= 0.0 or pull >= needed - 1e-6:
                break
        if needed <= 0.0:
            continue
        blocker = _nearest_name(others, seat, forward)
        if pull < needed - 1e-6:
            why = "of floor lies free behind it" if pull < in_doorway - 1e-6 else "before it stands in a doorway"
            notes.append(f"{seat.name} is pushed in under {blocker} and cannot be pulled out {needed:.2f} m: "
                         f"only {max(pull, 0.0):.2f} m {why}; left where it is")
            continue
        offset = np.array([*(-pull * forward), 0.0])
        move = np.eye(4)
        move[:3, 3] = offset
        seat.transform = move @ seat.transform
        affordance.surface = np.asarray(affordance.surface, dtype=np.float64) + offset
        pulls.append(Pull(seat.name, offset))
        notes.append(f"{seat.name} was pushed in under {blocker}: pulled out {pull:.2f} m so a person can "
                     "sit down (a translate on its prim in the scene layer)")
    return pulls, notes


def _door_zone(door: SceneObject) -> np.ndarray:
    """Return the floor a door's way through keeps free, (2, 2) min/max corners in x, y, metres:
    its leaf's box grown ``DOOR_CLEAR_M`` along its thin side and ``DOOR_SIDE_M`` along its width."""
    bounds = door.world_bounds()[:, :2]
    thin = int(np.argmin(bounds[1] - bounds[0]))
    grow = np.full(2, DOOR_SIDE_M)
    grow[thin] = DOOR_CLEAR_M
    return np.stack([bounds[0] - grow, bounds[1] + grow])


def _pull_clear_of(zones: list[np.ndarray], footprint: np.ndarray, direction: np.ndarray,
                   step: float = 0.01) -> float:
    """Return how far (m, up to ``MAX_PULL_M``) a seat's ``footprint`` (2, 3) box moves along
    ``direction`` (2,) before it enters one of ``zones`` ((2, 2) boxes): 0 when it already stands in
    one that lies ahead, ``MAX_PULL_M`` when it meets none."""
    box = footprint[:, :2]

    def overlaps(shift, zone):
        return bool(np.all(box[0] + shift < zone[1]) and np.all(zone[0] < box[1] + shift))
    for pull in np.arange(0.0, MAX_PULL_M + step / 2, step):
        for zone in zones:
            ahead = float((zone.mean(axis=0) - box.mean(axis=0)) @ direction) > 0.0
            if ahead and overlaps(pull * direction, zone):
                return max(float(pull) - step, 0.0)
    return MAX_PULL_M


def _corners(bounds: np.ndarray) -> np.ndarray:
    return np.array([[x, y] for x in bounds[:, 0] for y in bounds[:, 1]])


def _nearest_name(others: list[SceneObject], seat: SceneObject, forward: np.ndarray) -> str:
    """Return the name of the object whose box centre lies nearest in front of the seat."""
    centre = seat.world_bounds().mean(axis=0)[:2]

    def cost(obj):
        offset = obj.world_bounds().mean(axis=0)[:2] - centre
        return np.linalg.norm(offset) - 0.5 * float(offset @ forward)
    return min(others, key=cost).name
