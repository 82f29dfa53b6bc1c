"""Seat and bed affordances measured from geometry: seat height, seat-top polygon, facing.

Furniture meshes have mixed face winding, so "upward-facing" cannot come from normals.
We sample the surface, keep per 2 cm cell the highest sample (what a camera looking down
sees) and call a cell upward-facing when that sample lies on a near-horizontal triangle.
"""
from dataclasses import dataclass, field

import numpy as np
from scipy.spatial import ConvexHull, QhullError

from pipeline.scene.room import Affordance, SceneObject
from pipeline.scene.vocabulary import canonical_class

SIT_LABELS = frozenset({"sofa", "couch", "chair", "armchair", "bench", "stool"})
LIE_LABELS = frozenset({"bed"})
SEAT_RANGE_M = (0.3, 0.75)
#: Bar and counter stools sit higher.
STOOL_RANGE_M = (0.3, 0.85)
BED_RANGE_M = (0.3, 0.8)
CELL_M = 0.02
# A backrest is what rises this far above the seat.
BACKREST_RISE_M = 0.15
#: What a backless seat is turned towards: the classes one sits at, with their top in this range, metres.
WORK_SURFACES = frozenset({"table", "desk", "counter", "coffee_table"})
WORK_TOP_RANGE_M = (0.35, 1.25)
#: What it is turned away from: these classes, and anything taller than ``TALL_M``.
WALL_CLASSES = frozenset({"wall", "partition"})
TALL_M = 1.4
#: Objects covering this share of the room's footprint or more (a floor, a one-mesh room shell) turn nothing.
ROOM_SHARE = 0.25
#: Beyond the seat's edge, how far a work surface in front (a bench tucked under a table reaches under it)
#: and a wall behind or in front are looked for, metres.
SURFACE_REACH_M = (0.05, 0.2, 0.4)
WALL_REACH_M = (0.05, 0.2)
#: A seat whose footprint is less than this much longer than wide (a stool) may face any of its four sides.
ELONGATED = 1.3


def _top_cells(meshes: list[tuple[np.ndarray, np.ndarray]]) -> tuple[np.ndarray, np.ndarray]:
    """Return the top-down view of ``meshes`` on a 2 cm grid.

    Parameters
    ----------
    meshes : list of ((n, 3) float, (m, 3) int)
        World vertices (metres) and triangles.

    Returns
    -------
    cells : (c, 3) float64
        Per occupied cell, the highest sample: cell-centre x, y and its z, metres.
    horizontal : (c,) bool
        Whether that sample lies on a triangle within ~25 degrees of horizontal.
    """
    triangles = np.concatenate([vertices[faces] for vertices, faces in meshes]).astype(np.float64)
    cross = np.cross(triangles[:, 1] - triangles[:, 0], triangles[:, 2] - triangles[:, 0])
    double_area = np.linalg.norm(cross, axis=1)
    keep = double_area > 1e-12
    triangles, cross, double_area = triangles[keep], cross[keep], double_area[keep]
    flat = np.abs(cross[:, 2]) / double_area > 0.9
    # About 8 samples per cell of surface (an empty top cell would show what is below), fixed seed: same mesh, same affordance.
    count = int(np.clip(0.5 * double_area.sum() / CELL_M ** 2 * 8, 2_000, 600_000))
    rng = np.random.default_rng(0)
    chosen = rng.choice(len(triangles), size=count, p=double_area / double_area.sum())
    a, b = rng.random((2, count))
    swap = a + b > 1
    a[swap], b[swap] = 1 - a[swap], 1 - b[swap]
    tri = triangles[chosen]
    # Vertices too, so small flat triangles (a box top of two triangles) are never missed.
    points = np.concatenate([tri[:, 0] + a[:, None] * (tri[:, 1] - tri[:, 0])
                             + b[:, None] * (tri[:, 2] - tri[:, 0]), triangles.reshape(-1, 3)])
    point_flat = np.concatenate([flat[chosen], np.repeat(flat, 3)])
    ij = np.floor(points[:, :2] / CELL_M).astype(np.int64)
    order = np.lexsort((-points[:, 2], ij[:, 1], ij[:, 0]))
    ij, points, point_flat = ij[order], points[order], point_flat[order]
    first = np.ones(len(ij), dtype=bool)
    first[1:] = np.any(ij[1:] != ij[:-1], axis=1)
    cells = np.column_stack([(ij[first] + 0.5) * CELL_M, points[first, 2]])
    return cells, point_flat[first]


def _hull(points_xy: np.ndarray) -> np.ndarray:
    """Return the counter-clockwise convex hull ``(k, 2)`` of ``points_xy`` (n, 2)."""
    try:
        return points_xy[ConvexHull(points_xy).vertices]
    except (QhullError, ValueError):
        low, high = points_xy.min(axis=0), points_xy.max(axis=0)
        return np.array([[low[0], low[1]], [high[0], low[1]], [high[0], high[1]], [low[0], high[1]]])


def seat_surface(meshes: list[tuple[np.ndarray, np.ndarray]], height_m: float,
                 tolerance_m: float = 0.03) -> np.ndarray | None:
    """Return the seat-top polygon ``(k, 3)`` float64 (world metres) at ``height_m``.

    The 2D convex hull of the upward-facing cells within ``tolerance_m`` of the height,
    lifted to that height; None when fewer than 4 such cells exist.
    """
    return _surface_at(*_top_cells(meshes), height_m, tolerance_m)


def _surface_at(cells: np.ndarray, horizontal: np.ndarray, height_m: float,
                tolerance_m: float = 0.03) -> np.ndarray | None:
    """Return :func:`seat_surface` computed from ``_top_cells`` output."""
    near = horizontal & (np.abs(cells[:, 2] - height_m) <= tolerance_m)
    if near.sum() < 4:
        return None
    polygon = _hull(cells[near, :2])
    return np.column_stack([polygon, np.full(len(polygon), height_m)])


def dominant_height(meshes: list[tuple[np.ndarray, np.ndarray]],
                    z_range: tuple[float, float]) -> float | None:
    """Return the height (m) covered by the most upward-facing area within ``z_range``.

    None when no upward-facing cell lies in the range.
    """
    return _dominant_at(*_top_cells(meshes), z_range)


def _dominant_at(cells: np.ndarray, horizontal: np.ndarray,
                 z_range: tuple[float, float]) -> float | None:
    """Return :func:`dominant_height` computed from ``_top_cells`` output."""
    heights = cells[horizontal, 2]
    heights = heights[(heights >= z_range[0]) & (heights <= z_range[1])]
    if len(heights) == 0:
        return None
    bins = np.arange(z_range[0], z_range[1] + 0.02, 0.02)
    counts, edges = np.histogram(heights, bins=bins)
    # Sum neighbouring bins so a gently curved cushion counts as one height.
    smoothed = np.convolve(counts, np.ones(3), mode="same")
    best = int(np.argmax(smoothed))
    window = heights[(heights >= edges[max(best - 1, 0)]) & (heights <= edges[min(best + 2, len(edges) - 1)])]
    return float(np.median(window))


def _footprint_axes(points_xy: np.ndarray) -> np.ndarray:
    """Return the two unit axes ``(2, 2)`` of the minimum-area rectangle around points, long first."""
    hull = _hull(points_xy)
    best = None
    for k in range(len(hull)):
        edge = hull[(k + 1) % len(hull)] - hull[k]
        length = np.linalg.norm(edge)
        if length < 1e-9:
            continue
        u = edge / length
        v = np.array([-u[1], u[0]])
        extent_u = np.ptp(hull @ u)
        extent_v = np.ptp(hull @ v)
        if best is None or extent_u * extent_v < best[0] - 1e-12:
            best = (extent_u * extent_v, u, v, extent_u, extent_v)
    if best is None:
        return np.eye(2)
    _, u, v, extent_u, extent_v = best
    return np.stack([u, v]) if extent_u >= extent_v else np.stack([v, u])


def _snap(direction: np.ndarray, axes: np.ndarray) -> np.ndarray:
    """Return the one of ``±axes`` (2, 2) closest to ``direction`` (2,), as a 3D unit vector."""
    candidates = np.concatenate([axes, -axes])
    best = candidates[int(np.argmax(candidates @ direction))]
    return np.array([best[0], best[1], 0.0])


@dataclass(frozen=True)
class Surroundings:
    """What turns a backless seat or a bed: the room's middle, the tops one sits at, the walls.

    Attributes
    ----------
    centre_xy : (2,) float
        The middle of the room's floor, metres.
    surfaces : list of (k, 2) float
        Footprint hulls of tables, desks and counters (``WORK_SURFACES``), world metres.
    walls : list of (k, 2) float
        Footprint hulls of walls, partitions and tall furniture.
    """

    centre_xy: np.ndarray
    surfaces: list = field(default_factory=list)
    walls: list = field(default_factory=list)


def surroundings(objects: list[SceneObject], bounds: np.ndarray) -> Surroundings:
    """Return the :class:`Surroundings` of a room's ``objects`` inside its floor ``bounds`` (2, 3), metres."""
    room_area = float(np.prod(bounds[1, :2] - bounds[0, :2]))
    surfaces, walls = [], []
    for obj in objects:
        kind = canonical_class(obj.label)
        if kind in ("floor", "rug", "ceiling") or not obj.parts:
            continue
        points = np.concatenate([vertices for vertices, _ in obj.world_meshes()]).astype(np.float64)
        hull = _hull(points[:, :2])
        if _area(hull) >= ROOM_SHARE * room_area:
            continue
        top = float(points[:, 2].max())
        if kind in WORK_SURFACES and WORK_TOP_RANGE_M[0] <= top <= WORK_TOP_RANGE_M[1]:
            surfaces.append(hull)
        elif kind in WALL_CLASSES or top > TALL_M:
            walls.append(hull)
    return Surroundings(0.5 * (bounds[0, :2] + bounds[1, :2]), surfaces, walls)


def _area(hull: np.ndarray) -> float:
    """Return the area (m²) of a counter-clockwise polygon (k, 2)."""
    x, y = hull[:, 0], hull[:, 1]
    return 0.5 * abs(float(x @ np.roll(y, -1) - y @ np.roll(x, -1)))


def _inside(points: np.ndarray, hulls: list[np.ndarray]) -> bool:
    """Return whether any of ``points`` (n, 2) lies inside any counter-clockwise convex hull (k, 2)."""
    for hull in hulls:
        edges = np.roll(hull, -1, axis=0) - hull
        rel = points[:, None, :] - hull[None]
        if ((edges[None, :, 0] * rel[..., 1] - edges[None, :, 1] * rel[..., 0]) >= 0).all(axis=1).any():
            return True
    return False


def _backless_facing(cells: np.ndarray, seat_centre: np.ndarray, axes: np.ndarray, bed: bool,
                     around: Surroundings) -> np.ndarray:
    """Return the facing (2,) of a seat without a backrest or of a bed, one of its footprint's sides.

    A seat faces a table, desk or counter just in front of it (a bench tucked under a table, a stool
    at a counter); else it keeps its back to a wall, never faces one up close, and else faces the room's
    middle. Beds and long seats face one of their long sides, a stool any side.
    """
    extents = np.ptp(cells[:, :2] @ axes.T, axis=0)
    sides = [axes[1], -axes[1]]
    if not bed and extents[0] < ELONGATED * extents[1]:
        sides += [axes[0], -axes[0]]
    to_middle = around.centre_xy - seat_centre
    to_middle = to_middle / max(float(np.linalg.norm(to_middle)), 1e-9)

    def score(side):
        edge = 0.5 * float(extents[0] if abs(side @ axes[0]) > 0.5 else extents[1])
        ahead = seat_centre + side * (edge + np.array(SURFACE_REACH_M))[:, None]
        front = seat_centre + side * (edge + np.array(WALL_REACH_M))[:, None]
        behind = seat_centre - side * (edge + np.array(WALL_REACH_M))[:, None]
        return (2.0 * (not bed and _inside(ahead, around.surfaces)) - 2.0 * _inside(front, around.walls)
                + 1.0 * _inside(behind, around.walls) + 0.5 * float(side @ to_middle))

    return max(sides, key=score)


def estimate_affordance(obj: SceneObject, around: Surroundings | None = None) -> Affordance | None:
    """Return the sit/lie affordance measured from ``obj``'s geometry, or None.

    Only labels whose class (:func:`pipeline.scene.vocabulary.canonical_class`: a ``couch``
    or ``settee`` is a sofa, an ``easy_chair`` an armchair) is in ``SIT_LABELS`` (sit) or is
    ``bed`` (lie and sit) get one.

    - seat height: the dominant height of upward-facing surface between 0.3 and 0.75 m
      (stool: 0.3-0.85 m, bed: 0.3-0.8 m);
    - surface: the 2D hull of that surface at that height, world space;
    - facing: away from the backrest (the part rising 0.15 m above the seat), snapped to
      the footprint's rectangle axes. Beds and backless seats are turned by ``around``
      (:func:`_backless_facing`: towards a table in front, away from a wall, to the room's middle);
      without it, towards the world origin.

    Returns None when no upward-facing surface lies in the height range.
    """
    kind = canonical_class(obj.label)
    if kind in LIE_LABELS:
        kinds, z_range = ("lie", "sit"), BED_RANGE_M
    elif kind in SIT_LABELS:
        kinds, z_range = ("sit",), STOOL_RANGE_M if kind == "stool" else SEAT_RANGE_M
    else:
        return None
    cells, horizontal = _top_cells(obj.world_meshes())
    height = _dominant_at(cells, horizontal, z_range)
    if height is None:
        return None
    surface = _surface_at(cells, horizontal, height)
    if surface is None:
        return None
    axes = _footprint_axes(cells[:, :2])
    seat_cells = horizontal & (np.abs(cells[:, 2] - height) <= 0.03)
    seat_centre = cells[seat_cells, :2].mean(axis=0)
    tall = cells[cells[:, 2] > height + BACKREST_RISE_M, :2]
    if kind not in LIE_LABELS and len(tall) >= 4:
        away = seat_centre - tall.mean(axis=0)
        if np.linalg.norm(away) > 0.05:
            return Affordance(kinds, height, surface, _snap(away, axes))
    if around is not None:
        facing = _backless_facing(cells, seat_centre, axes, kind in LIE_LABELS, around)
        return Affordance(kinds, height, surface, np.array([*facing, 0.0]))
    toward_origin = -seat_centre if np.linalg.norm(seat_centre) > 1e-6 else axes[1]
    # A bed, or a seat with no backrest: perpendicular to the long axis.
    sign = 1.0 if float(axes[1] @ toward_origin) >= 0 else -1.0
    return Affordance(kinds, height, surface, np.array([*(sign * axes[1]), 0.0]))
