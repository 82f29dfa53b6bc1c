"""Procedural geometry: the room shell, doors, windows, a floor lamp, and box furniture.

Box furniture stands in for the Sweet Home 3D models when that Debian package is missing,
at the same catalog sizes. Every builder returns object-local parts: footprint centred on
the origin, bottom at z = 0, front facing -Y, metres.
"""
from dataclasses import dataclass

import numpy as np
import trimesh

from pipeline.scene.room import Material, MeshPart, SceneObject, pose_matrix

WALL_THICKNESS_M = 0.12
SLAB_THICKNESS_M = 0.1
CEILING_HEIGHT_M = 2.6

WALL = Material("Wall_Paint", np.array([0.62, 0.56, 0.48]), roughness=0.9)
FLOOR = Material("Floor_Wood", np.array([0.30, 0.18, 0.09]), roughness=0.5)
CEILING = Material("Ceiling_Paint", np.array([0.8, 0.8, 0.78]), roughness=0.95)
WOOD = Material("Wood", np.array([0.35, 0.2, 0.1]), roughness=0.55)
PAINTED_WOOD = Material("Painted_Wood", np.array([0.75, 0.73, 0.68]), roughness=0.6)
FABRIC = Material("Fabric", np.array([0.25, 0.3, 0.4]), roughness=0.95)
LINEN = Material("Linen", np.array([0.8, 0.78, 0.72]), roughness=0.95)
METAL = Material("Metal", np.array([0.5, 0.5, 0.5]), roughness=0.3)
GLASS = Material("Glass", np.array([0.8, 0.9, 0.95]), roughness=0.05, opacity=0.2)
SCREEN = Material("Screen", np.array([0.02, 0.02, 0.02]), roughness=0.2)
LEAVES = Material("Leaves", np.array([0.1, 0.3, 0.08]), roughness=0.8)
SHADE = Material("Lamp_Shade", np.array([0.9, 0.85, 0.7]), roughness=0.9, opacity=0.6)
RUG = Material("Rug", np.array([0.45, 0.12, 0.1]), roughness=1.0)


def box(low: tuple[float, float, float], high: tuple[float, float, float],
        material: Material) -> MeshPart:
    """Return an axis-aligned box between corners ``low`` and ``high`` (metres).

    24 vertices (4 per side, so each side gets its own 0..1 UVs) and 12 triangles,
    wound counter-clockwise seen from outside.
    """
    low, high = np.asarray(low, np.float64), np.asarray(high, np.float64)
    vertices, faces = [], []
    for axis in range(3):
        u_axis, v_axis = [k for k in range(3) if k != axis]
        for side in (0.0, 1.0):
            base = len(vertices)
            for du, dv in ((0, 0), (1, 0), (1, 1), (0, 1)):
                corner = np.zeros(3)
                corner[axis], corner[u_axis], corner[v_axis] = side, du, dv
                vertices.append(corner)
            # (u, v, axis) is right-handed for axes 0 and 2 only, hence the parity test.
            outward = (side == 1.0) == (axis != 1)
            quad = [(0, 1, 2), (0, 2, 3)] if outward else [(0, 2, 1), (0, 3, 2)]
            faces.extend([(base + a, base + b, base + c) for a, b, c in quad])
    points = low + np.array(vertices) * (high - low)
    uvs = np.tile(np.array([(0, 0), (1, 0), (1, 1), (0, 1)], np.float32), (6, 1))
    return MeshPart(vertices=points.astype(np.float32), faces=np.array(faces, np.int32),
                    uvs=uvs, material=material)


def _trimesh_part(mesh: trimesh.Trimesh, material: Material) -> MeshPart:
    """Return a trimesh mesh as a MeshPart without UVs."""
    return MeshPart(vertices=np.asarray(mesh.vertices, np.float32),
                    faces=np.asarray(mesh.faces, np.int32), uvs=None, material=material)


def cylinder(radius: float, z_low: float, z_high: float, material: Material,
             open_ends: bool = False, sections: int = 24) -> MeshPart:
    """Return a vertical cylinder on the z axis from ``z_low`` to ``z_high`` (metres)."""
    mesh = trimesh.creation.cylinder(radius=radius, height=z_high - z_low, sections=sections)
    mesh.apply_translation([0, 0, (z_low + z_high) / 2])
    if open_ends:
        mesh.update_faces(np.abs(mesh.face_normals[:, 2]) < 0.5)
        mesh.remove_unreferenced_vertices()
    return _trimesh_part(mesh, material)


def _legs(width: float, depth: float, height: float, thickness: float,
          material: Material) -> list[MeshPart]:
    """Return four square legs flush with the corners of a ``width x depth`` footprint (m)."""
    hw, hd = width / 2, depth / 2
    return [box((hw - thickness if sx > 0 else -hw, hd - thickness if sy > 0 else -hd, 0.0),
                (hw if sx > 0 else -hw + thickness, hd if sy > 0 else -hd + thickness, height),
                material)
            for sx in (-1, 1) for sy in (-1, 1)]


def furniture_parts(label: str, size_m: tuple[float, float, float],
                    seat_height_m: float | None = None) -> list[MeshPart]:
    """Return box furniture of class ``label`` filling a ``(width, depth, height)`` m box.

    Seats (sofa, armchair, chair, bed) put their seat (mattress) top at ``seat_height_m``;
    the backrest (headboard) is on the +Y side, so the front faces -Y.
    """
    w, d, h = size_m
    hw, hd = w / 2, d / 2
    seat = seat_height_m if seat_height_m is not None else 0.45 * h
    if label in ("sofa", "armchair"):
        arm = min(0.18, 0.15 * w)
        back = min(0.22, 0.3 * d)
        arm_top = seat + 0.6 * (h - seat)
        return [box((-hw + arm, -hd, 0.08), (hw - arm, hd - back, seat), FABRIC),
                box((-hw, hd - back, 0.08), (hw, hd, h), FABRIC),
                box((-hw, -hd, 0.08), (-hw + arm, hd - back, arm_top), FABRIC),
                box((hw - arm, -hd, 0.08), (hw, hd - back, arm_top), FABRIC),
                box((-hw, -hd, 0.0), (hw, hd, 0.08), WOOD)]
    if label == "chair":
        return [*_legs(w, d, seat - 0.04, 0.04, WOOD),
                box((-hw, -hd, seat - 0.04), (hw, hd, seat), WOOD),
                box((-hw, hd - 0.05, seat), (hw, hd, h), WOOD)]
    if label == "bed":
        return [box((-hw, -hd, 0.0), (hw, hd, seat - 0.2), WOOD),
                box((-hw + 0.02, -hd + 0.02, seat - 0.2), (hw - 0.02, hd - 0.02, seat), LINEN),
                box((-hw, hd - 0.06, 0.0), (hw, hd, h), WOOD)]
    if label in ("table", "coffee_table", "desk"):
        return [*_legs(w, d, h - 0.04, 0.05, WOOD), box((-hw, -hd, h - 0.04), (hw, hd, h), WOOD)]
    if label == "tv":
        return [box((-hw, -0.02, 0.08), (hw, 0.02, h), SCREEN),
                box((-0.15 * w, -hd, 0.0), (0.15 * w, hd, 0.08), METAL)]
    if label == "plant":
        pot = cylinder(min(hw, hd) * 0.5, 0.0, 0.3 * h, PAINTED_WOOD)
        leaves = trimesh.creation.icosphere(subdivisions=2, radius=1.0)
        leaves.apply_scale([hw, hd, 0.35 * h])
        leaves.apply_translation([0, 0, 0.65 * h])
        return [pot, _trimesh_part(leaves, LEAVES)]
    if label == "lamp":
        return floor_lamp_parts(height_m=h)
    return [box((-hw, -hd, 0.0), (hw, hd, h), PAINTED_WOOD)]


def floor_lamp_parts(height_m: float = 1.7) -> list[MeshPart]:
    """Return a floor lamp: base disc, pole, open shade; the bulb is at :func:`lamp_bulb_z`."""
    return [cylinder(0.16, 0.0, 0.03, METAL), cylinder(0.015, 0.03, height_m - 0.25, METAL),
            cylinder(0.2, height_m - 0.3, height_m, SHADE, open_ends=True)]


def lamp_bulb_z(height_m: float = 1.7) -> float:
    """Return the height (m) of a floor lamp's bulb, inside its shade."""
    return height_m - 0.18


#: Door frame (jamb and head) width, and the leaf's thickness, metres.
DOOR_FRAME_M = 0.05
DOOR_LEAF_M = 0.04


def door_parts(width_m: float, height_m: float, thickness_m: float = WALL_THICKNESS_M,
               open_outward: bool = False) -> list[MeshPart]:
    """Return a door filling a ``width x height`` opening: frame and leaf.

    Local frame: origin at the opening's bottom centre, the wall along x, -Y into the room.
    Closed, the 4 cm leaf fills the opening on the wall's mid-plane; open, it stands at
    right angles to the wall outside the room, hinged on the +x jamb's outer edge, and the
    opening is clear (``width_m - 2 DOOR_FRAME_M`` wide).
    """
    hw, ht, frame = width_m / 2, thickness_m / 2 + 0.01, DOOR_FRAME_M
    parts = [box((-hw, -ht, 0.0), (-hw + frame, ht, height_m), PAINTED_WOOD),
             box((hw - frame, -ht, 0.0), (hw, ht, height_m), PAINTED_WOOD),
             box((-hw, -ht, height_m - frame), (hw, ht, height_m), PAINTED_WOOD)]
    leaf = width_m - 2 * frame
    if open_outward:
        parts.append(box((hw - frame - DOOR_LEAF_M, ht, 0.0), (hw - frame, ht + leaf, height_m - frame), WOOD))
    else:
        parts.append(box((-hw + frame, -DOOR_LEAF_M / 2, 0.0), (hw - frame, DOOR_LEAF_M / 2, height_m - frame), WOOD))
    return parts


def window_parts(width_m: float, sill_m: float, top_m: float,
                 thickness_m: float = WALL_THICKNESS_M) -> list[MeshPart]:
    """Return a window for an opening from ``sill_m`` to ``top_m``: frame, glass (opacity 0.2), sill.

    Local frame as for :func:`door_parts`.
    """
    hw, ht, frame = width_m / 2, thickness_m / 2, 0.05
    return [box((-hw, -ht, sill_m), (-hw + frame, ht, top_m), PAINTED_WOOD),
            box((hw - frame, -ht, sill_m), (hw, ht, top_m), PAINTED_WOOD),
            box((-hw, -ht, top_m - frame), (hw, ht, top_m), PAINTED_WOOD),
            box((-hw, -ht - 0.06, sill_m - 0.03), (hw, ht, sill_m + frame), PAINTED_WOOD),
            box((-hw + frame, -0.005, sill_m + frame), (hw - frame, 0.005, top_m - frame), GLASS)]


@dataclass(frozen=True)
class Opening:
    """A hole in one wall.

    Parameters
    ----------
    wall : str
        ``"north"`` (+Y), ``"south"`` (-Y), ``"east"`` (+X) or ``"west"`` (-X).
    centre_m : float
        World x (north/south walls) or y (east/west walls) of the opening's centre.
    width_m, bottom_m, top_m : float
        Size and vertical extent, metres above the floor.
    """

    wall: str
    centre_m: float
    width_m: float
    bottom_m: float
    top_m: float


# Yaw that turns local -Y into the room.
_INWARD_YAW = {"north": 0.0, "south": 180.0, "east": -90.0, "west": 90.0}


def opening_transform(opening: Opening, bounds: np.ndarray) -> np.ndarray:
    """Return the ``(4, 4)`` transform of an opening: bottom centre on the wall's mid-plane,
    local -Y pointing into the room."""
    (x0, y0, _), (x1, y1, _) = bounds
    half = WALL_THICKNESS_M / 2
    if opening.wall in ("north", "south"):
        y = y1 + half if opening.wall == "north" else y0 - half
        return pose_matrix(opening.centre_m, y, _INWARD_YAW[opening.wall])
    x = x1 + half if opening.wall == "east" else x0 - half
    return pose_matrix(x, opening.centre_m, _INWARD_YAW[opening.wall])


def wall_segments(length_low: float, length_high: float, height: float,
                   openings: list[Opening]) -> list[tuple[float, float, float, float]]:
    """Return ``(along_low, along_high, z_low, z_high)`` rectangles covering a wall but its openings."""
    segments = []
    cursor = length_low
    for opening in sorted(openings, key=lambda o: o.centre_m):
        left, right = opening.centre_m - opening.width_m / 2, opening.centre_m + opening.width_m / 2
        if left > cursor:
            segments.append((cursor, left, 0.0, height))
        if opening.bottom_m > 0:
            segments.append((left, right, 0.0, opening.bottom_m))
        if opening.top_m < height:
            segments.append((left, right, opening.top_m, height))
        cursor = right
    if cursor < length_high:
        segments.append((cursor, length_high, 0.0, height))
    return segments


def room_shell(bounds: np.ndarray, openings: list[Opening]) -> list[SceneObject]:
    """Return floor, ceiling and four walls (openings cut out as separate wall segments).

    Parameters
    ----------
    bounds : (2, 3) float
        Interior ``[[xmin, ymin, 0], [xmax, ymax, ceiling]]``, metres.
    openings : list of Opening

    Returns
    -------
    list of SceneObject
        ``Floor`` (top at z = 0), ``Ceiling``, ``Wall_North/South/East/West``, all in world
        coordinates (identity transforms).
    """
    (x0, y0, _), (x1, y1, height) = np.asarray(bounds, np.float64)
    t = WALL_THICKNESS_M
    objects = [
        SceneObject("Floor", "floor", [box((x0 - t, y0 - t, -SLAB_THICKNESS_M), (x1 + t, y1 + t, 0.0), FLOOR)],
                    np.eye(4)),
        SceneObject("Ceiling", "ceiling",
                    [box((x0 - t, y0 - t, height), (x1 + t, y1 + t, height + SLAB_THICKNESS_M), CEILING)],
                    np.eye(4)),
    ]
    for wall in ("north", "south", "east", "west"):
        mine = [o for o in openings if o.wall == wall]
        parts = []
        if wall in ("north", "south"):
            y_low, y_high = (y1, y1 + t) if wall == "north" else (y0 - t, y0)
            for a, b, z_low, z_high in wall_segments(x0 - t, x1 + t, height, mine):
                parts.append(box((a, y_low, z_low), (b, y_high, z_high), WALL))
        else:
            x_low, x_high = (x1, x1 + t) if wall == "east" else (x0 - t, x0)
            for a, b, z_low, z_high in wall_segments(y0, y1, height, mine):
                parts.append(box((x_low, a, z_low), (x_high, b, z_high), WALL))
        objects.append(SceneObject(f"Wall_{wall.capitalize()}", "wall", parts, np.eye(4)))
    return objects
