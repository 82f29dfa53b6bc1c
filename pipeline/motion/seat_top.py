"""Where a seat's top really is under the hips: the seat-top polygon less its empty corners.

The scene gives each seat the convex hull of its top at the seat height. For a chair or a
straight sofa that is the seat; for an L-shaped or corner sofa (a chaise, two wings) the hull
also spans the floor in the inner corner, and a seat edge taken from it lies out in the room:
a sitter placed by it sits on air. :func:`seat_top_cells` maps which parts of the hull hold a
seat top (geometry just under the seat height, nothing on it), and :func:`band_edges` gives the
seat's back and front edges across the band the hips and thighs take at one place along it.
"""
from __future__ import annotations

import numpy as np

#: The seat top is mapped on a grid this fine, metres.
SEAT_CELL_M = 0.04
#: A cell holds the seat top when geometry lies within ``UNDER_NEAR_M`` of the point
#: ``UNDER_DEPTH_M`` under the seat height and the point ``COVER_RISE_M`` above it is free (a
#: backrest or an arm is not seat), metres.
UNDER_DEPTH_M = 0.015
UNDER_NEAR_M = 0.03
COVER_RISE_M = 0.12
#: Depths under the check's height at which :func:`over_seat_top` looks for the seat: a bed's check height
#: is the top of the bedding near the hips (``lying.support_height``: the highest within 0.1 m), the
#: mattress right under the pelvis may lie lower; the floor of an L-shaped sofa's inner corner lies far lower.
OVER_DEPTHS_M = (UNDER_DEPTH_M, 0.06, 0.12)
#: A sitter's hips and thighs take this much of the seat either side of the pelvis, metres.
HIPS_HALF_WIDTH_M = 0.2
#: ... of which the thighs, which rest on it up to its front edge, take this much, metres.
THIGHS_HALF_WIDTH_M = 0.12
#: Rows of seat top under the thighs whose fronts lie this far apart or more straddle a wing's edge, metres.
WING_STEP_M = 0.25
#: A band's edge within this of the polygon's is the polygon's (the map is coarser), metres.
EDGE_TOLERANCE_M = 0.06


def inside_polygon(points: np.ndarray, polygon: np.ndarray) -> np.ndarray:
    """Return whether each of ``points`` (n, 2) lies inside ``polygon`` (k, 2) (even-odd rule), (n,) bool."""
    points = np.asarray(points, dtype=np.float64)
    polygon = np.asarray(polygon, dtype=np.float64)
    x, y = points[:, 0:1], points[:, 1:2]
    x0, y0 = polygon[:, 0], polygon[:, 1]
    x1, y1 = np.roll(x0, -1), np.roll(y0, -1)
    crosses = (y0 > y) != (y1 > y)
    with np.errstate(divide="ignore", invalid="ignore"):
        at = x0 + (y - y0) * (x1 - x0) / (y1 - y0)
    return np.count_nonzero(crosses & (x < at), axis=1) % 2 == 1


def seat_top_cells(scene, surface: np.ndarray, height_m: float) -> np.ndarray:
    """Return the centres (n, 2) of the ``SEAT_CELL_M`` cells of the seat-top polygon that hold a seat top.

    Parameters
    ----------
    scene : SceneGrid
        Its SDF (metres) tells where geometry is.
    surface : (k, 2) or (k, 3) float
        The seat-top polygon (convex hull), world metres.
    height_m : float
        The seat height, metres.

    Returns
    -------
    (n, 2) float64
        World xy of the cells inside the polygon with geometry just under ``height_m`` (or a thin
        part's fine voxel there) and none just above: the cushions, not the floor in an L-shaped
        sofa's inner corner, nor its backrest or arms.
    """
    grid = _held_cells(scene, surface, height_m)
    if not len(grid):
        return grid
    over = np.column_stack([grid, np.full(len(grid), height_m + COVER_RISE_M)])
    covered = (scene.sdf.query(over) < 0.0) | scene.sdf.inside(over)
    return grid[~covered]


def _held_cells(scene, surface: np.ndarray, height_m: float, depths=(UNDER_DEPTH_M,)) -> np.ndarray:
    """Return the centres (n, 2) of the ``SEAT_CELL_M`` cells of the polygon ``surface`` (k, 2|3) with
    geometry near one of ``depths`` (metres) under ``height_m`` (or a thin part's fine voxel there),
    covered or not, world metres."""
    polygon = np.asarray(surface, dtype=np.float64)[:, :2]
    low, high = polygon.min(axis=0), polygon.max(axis=0)
    axes = [np.arange(lo + 0.5 * SEAT_CELL_M, hi, SEAT_CELL_M) for lo, hi in zip(low, high)]
    grid = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 2)
    grid = grid[inside_polygon(grid, polygon)]
    if not len(grid):
        return grid
    held = np.zeros(len(grid), dtype=bool)
    for depth in depths:
        under = np.column_stack([grid, np.full(len(grid), height_m - depth)])
        held |= (scene.sdf.query(under) < UNDER_NEAR_M) | scene.sdf.inside(under)
    return grid[held]


def over_seat_top(scene, surface: np.ndarray, height_m: float, xy: np.ndarray) -> bool:
    """Return whether ``xy`` (2,) world metres lies over the seat: over a cell of the polygon with
    geometry at one of ``OVER_DEPTHS_M`` under the seat height.

    Over a cell: within ``SEAT_CELL_M`` of a held cell's centre along both axes, so inside it or
    within half a cell of it (the cells are laid from the polygon's corner, not from ``xy``). An
    L-shaped sofa's inner corner lies inside its seat-top polygon but holds no cell. Unlike
    :func:`seat_top_cells`, a cell with something on it counts: a sitter's hips on a bed's
    duvet fold or a cushion's bulge are over the seat (the seat check's height and HSP judge the rest).
    """
    cells = _held_cells(scene, surface, height_m, OVER_DEPTHS_M)
    if not len(cells):
        return False
    return bool(np.abs(cells - np.asarray(xy, dtype=np.float64)[:2]).max(axis=1).min() <= SEAT_CELL_M)


def band_depths(cells: np.ndarray, forward: np.ndarray, along: float) -> np.ndarray:
    """Return how far forward (``xy @ forward``, metres) lie the seat-top ``cells`` (n, 2) of the band
    the hips and thighs take at ``along`` (within ``HIPS_HALF_WIDTH_M`` of it across ``forward``
    turned +90 degrees), (m,) float, m possibly 0."""
    return cells[_in_band(cells, forward, along)] @ np.asarray(forward, dtype=np.float64)


def _in_band(cells, forward, along) -> np.ndarray:
    """Return which of ``cells`` (n, 2) lie within ``HIPS_HALF_WIDTH_M`` of ``along`` across ``forward``, (n,) bool."""
    forward = np.asarray(forward, dtype=np.float64)
    return np.abs(cells @ np.array([-forward[1], forward[0]]) - along) <= HIPS_HALF_WIDTH_M


def band_front(cells: np.ndarray, polygon: np.ndarray, forward: np.ndarray, along: float) -> float | None:
    """Return the front edge along ``forward`` (metres) of the seat top the hips and thighs take at ``along``.

    Parameters
    ----------
    cells : (n, 2) float
        :func:`seat_top_cells`.
    polygon : (k, 2) or (k, 3) float
        The seat-top polygon, world metres.
    forward : (2,) float
        Unit facing of the sitter.
    along : float
        Where along the seat (``xy @ lateral``, lateral = ``forward`` turned +90 degrees) the hips are, metres.

    Returns
    -------
    float or None
        The farthest forward of the band's cells under the thighs (rows within
        ``THIGHS_HALF_WIDTH_M`` of ``along``; the band's when none), to its cell's edge; where
        those rows end more than ``WING_STEP_M`` apart (an L-shaped sofa's other wing reaches
        under one thigh), the nearest of the rows' fronts. Within ``EDGE_TOLERANCE_M`` of the polygon's own front, the polygon's (a
        straight seat keeps its edge exactly). None when no cell of the band holds a seat top.
    """
    forward = np.asarray(forward, dtype=np.float64)
    band = cells[_in_band(cells, forward, along)]
    if not len(band):
        return None
    # Row by row across the thighs (cells the same distance along the seat), the front of the cells
    # the row holds. Rows that end more than WING_STEP_M apart straddle the edge of an L-shaped
    # sofa's other wing, which holds one thigh, not both: then the nearest row's front is the band's.
    across = band @ np.array([-forward[1], forward[0]]) - along
    rows = np.round(across / SEAT_CELL_M).astype(np.int64)
    depths = band @ forward
    fronts = [depths[rows == row].max() for row in np.unique(rows[np.abs(across) <= THIGHS_HALF_WIDTH_M])] \
        or [depths.max()]
    front = float(min(fronts) if max(fronts) - min(fronts) > WING_STEP_M else max(fronts)) + 0.5 * SEAT_CELL_M
    outline = float(np.max(np.asarray(polygon, dtype=np.float64)[:, :2] @ np.asarray(forward, dtype=np.float64)))
    return outline if outline - front <= EDGE_TOLERANCE_M else front
