"""Doorways: where a door is, which side is the room, whether one can pass, where to stand.

A door object (class ``door``: ``door``, ``front_door``, ``Door_1`` ...) sits in a wall.
Its :class:`Doorway` is the opening: a centre on the wall's mid-plane, the horizontal
normal pointing into the room, the clear width and the wall's depth. The presets know
theirs (``procedural.Opening``); for a door in a scene users bring it is read from the
door's box (its thin horizontal axis is the wall's normal) and the baked grids (the room
is the side with walkable floor; the door is open when the SDF is free through it).

Nobody stands in a doorway to the outside: :func:`clear_thresholds` takes its cells out of
the walkable grid, so a walk "to the door" ends in front of it, on the room side. Going
out is a straight walk from :attr:`Doorway.front` through :attr:`Doorway.centre` to
:attr:`Doorway.outside`, which lies beyond the wall, off the walkable grid.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pipeline.scene.vocabulary import canonical_class

#: The spot in front of a door is this far from the wall's room-side face, metres.
FRONT_M = 0.45
#: A leaving character walks on to this far beyond the wall's outer face, metres.
OUTSIDE_M = 1.0
#: The door is open when the SDF keeps this clearance through the opening's middle, metres.
OPEN_CLEARANCE_M = 0.1
#: Heights at which the opening is probed, metres.
PROBE_HEIGHTS_M = (0.3, 1.0, 1.6)
#: Floor is looked for on each side this far from the wall, metres.
SIDE_PROBE_M = (0.3, 0.6, 0.9)


@dataclass(frozen=True)
class Doorway:
    """The opening a door fills.

    Attributes
    ----------
    prim_path : str
        The door object's prim.
    centre : (2,) float64
        Middle of the opening on the wall's mid-plane, world metres.
    inward : (2,) float64
        Unit horizontal vector into the room (the side a walk "to the door" ends on).
    width_m : float
        Clear width of the opening, metres.
    depth_m : float
        Wall thickness at the door (the door's box along ``inward``), metres.
    open : bool
        Whether one can walk through (no leaf or frame in the way).
    outer : bool
        Whether the far side has no floor: a door to the outside, not between two rooms.
    """

    prim_path: str
    centre: np.ndarray
    inward: np.ndarray
    width_m: float
    depth_m: float
    open: bool
    outer: bool

    @property
    def front(self) -> np.ndarray:
        """Where a character stands at the door, (2,) metres: ``FRONT_M`` in front of the wall, room side."""
        return self.centre + self.inward * (self.depth_m / 2 + FRONT_M)

    @property
    def outside(self) -> np.ndarray:
        """Where a character leaving through the door ends, (2,) metres: ``OUTSIDE_M`` beyond the wall."""
        return self.centre - self.inward * (self.depth_m / 2 + OUTSIDE_M)

    @property
    def facing_out_yaw(self) -> float:
        """Return the yaw (radians, about +Z from +X) of a body facing out through the door."""
        return float(np.arctan2(-self.inward[1], -self.inward[0]))

    def to_json(self) -> dict:
        """Return the doorway as plain lists and numbers (``objects --json``)."""
        return {"centre": np.round(self.centre, 4).tolist(), "inward": np.round(self.inward, 4).tolist(),
                "width_m": round(self.width_m, 4), "depth_m": round(self.depth_m, 4), "open": self.open,
                "outer": self.outer, "front": np.round(self.front, 4).tolist(),
                "outside": np.round(self.outside, 4).tolist()}


def is_door(label: str) -> bool:
    """Return whether a label names a door (any spelling of the class)."""
    return canonical_class(label) == "door"


def _floor_fraction(floor, points: np.ndarray) -> float:
    """Return the fraction of ``points`` (n, 2) over floor cells of a (walkable-shaped) grid."""
    cells = floor.world_to_cell(points)
    inside = np.all((cells >= 0) & (cells < np.array(floor.walkable.shape)), axis=1)
    hits = np.zeros(len(points), bool)
    hits[inside] = floor.walkable[tuple(cells[inside].T)]
    return float(hits.mean())


def infer_doorway(prim_path: str, bounds: np.ndarray, sdf, walkable, floor) -> Doorway:
    """Return the doorway of a door object from its box and the baked grids.

    Parameters
    ----------
    prim_path : str
    bounds : (2, 3) float
        The door's world box, metres; its thinner horizontal side is the wall's normal.
    sdf : SdfGrid
        Probed through the opening (``open``).
    walkable : WalkableGrid
        The side with more walkable floor is the room (``inward``).
    floor : WalkableGrid
        The floor raster (same grid as ``walkable``, before clearance): no floor beyond
        the wall makes the door ``outer``.
    """
    bounds = np.asarray(bounds, dtype=np.float64)
    extent = bounds[1, :2] - bounds[0, :2]
    normal_axis = int(np.argmin(extent))
    along = np.zeros(2)
    along[1 - normal_axis] = 1.0
    normal = np.zeros(2)
    normal[normal_axis] = 1.0
    centre = bounds[:, :2].mean(axis=0)
    width, depth = float(extent[1 - normal_axis]), float(extent[normal_axis])
    offsets = np.linspace(-0.3, 0.3, 5) * width

    def side_points(sign):
        return np.array([centre + sign * normal * (depth / 2 + d) + along * o
                         for d in SIDE_PROBE_M for o in offsets])

    walk = {sign: _floor_fraction(walkable, side_points(sign)) for sign in (1.0, -1.0)}
    sign = 1.0 if walk[1.0] >= walk[-1.0] else -1.0
    inward = sign * normal
    outer = _floor_fraction(floor, side_points(-sign)) < 0.5
    probes = np.array([[*(centre + inward * s + along * o), z]
                       for s in np.linspace(-depth / 2, depth / 2, 5) for o in (-0.2 * width, 0.0, 0.2 * width)
                       for z in PROBE_HEIGHTS_M])
    is_open = bool(np.all(sdf.query(probes) > OPEN_CLEARANCE_M) and not np.any(sdf.inside(probes)))
    return Doorway(prim_path, centre, inward, width, depth, is_open, outer)


def clear_thresholds(walkable, doorways: list[Doorway]) -> None:
    """Take the cells inside outer doorways (the wall's thickness across the opening) out of
    ``walkable``, in place.

    The cells in front stay: the nearest free floor to a door is then right before it, not
    beside it along the wall.

    Parameters
    ----------
    walkable : WalkableGrid
    doorways : list of Doorway
        Only ``outer`` ones are cleared: an interior doorway is walked through.
    """
    cells = np.argwhere(walkable.walkable)
    if not len(cells):
        return
    centres = walkable.cell_to_world(cells)
    for doorway in doorways:
        if not doorway.outer:
            continue
        offset = centres - doorway.centre
        across = np.abs(offset @ doorway.inward)
        along = np.abs(offset @ np.array([-doorway.inward[1], doorway.inward[0]]))
        near = (across <= doorway.depth_m / 2 + walkable.cell / 2) & (along <= doorway.width_m / 2)
        walkable.walkable[tuple(cells[near].T)] = False


def doorways(scene) -> list[Doorway]:
    """Return the doorways of a scene's door objects (those with one), in object order.

    Parameters
    ----------
    scene : SceneGrid
    """
    return [obj.doorway for obj in scene.objects if getattr(obj, "doorway", None) is not None]


def doorway_of(scene, prim_path: str) -> Doorway | None:
    """Return the doorway of the object at ``prim_path``, None when it is no door."""
    for obj in scene.objects:
        if obj.prim_path == prim_path:
            return obj.doorway
    return None
