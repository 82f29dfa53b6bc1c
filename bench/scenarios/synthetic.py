"""Synthetic benchmark scenes around an interaction (paper §3.2, Fig. 3; reference §8).

A 128³ grid over ±3 m around the first person's pelvis; K ∈ [0, 10] random rectangles or
ellipses (sides 12-64 cells, rotated 0-360°) extruded from below the floor up to a random
flat top; the walkable hull of the motion cleared at all heights (2D convex hull,
dilated by a 3×3 max-pool); the floor below ``floor_z`` and a ceiling above ``U(2.5, 3.5)``
× the highest marker made solid.

One departure: upstream clears the hull of the *ground-truth* clip, which its learned
model does not reproduce exactly. Our reference generator is deterministic, so the hull of
its own clip would make every scene trivially free. We clear the hull of the people as the
generator is given them: both partners standing where the interaction begins (the
conditioning frames), so everything the interaction then does (stepping closer or apart,
reaching, leaning, turning side by side) must find its own room.

The occupancy (±1, as upstream) becomes a metric signed distance (``SdfGrid``) so that
losses have gradients; its sign is the occupancy, so HSP counts the same markers.
"""

from __future__ import annotations

import numpy as np
from scipy.ndimage import distance_transform_edt, maximum_filter
from scipy.spatial import ConvexHull

from pipeline.scene.grid import SceneGrid
from pipeline.scene.navmesh import WalkableGrid
from pipeline.scene.sdf import SdfGrid

CELLS = 128
HALF_EXTENT_M = 3.0
STEP_M = 2 * HALF_EXTENT_M / CELLS
MAX_OBJECTS = 10
SIDE_CELLS = (12, 64)
#: Walkable cells keep this clearance from solid geometry below knee height (agent radius), metres.
AGENT_RADIUS_M = 0.15


def _shape_mask(rng, centre, sides, angle, shape_kind):
    i, j = np.meshgrid(np.arange(CELLS), np.arange(CELLS), indexing="ij")
    di, dj = i - centre[0], j - centre[1]
    c, s = np.cos(angle), np.sin(angle)
    u, v = c * di + s * dj, -s * di + c * dj
    half = np.asarray(sides) / 2
    if shape_kind == "rectangle":
        return (np.abs(u) <= half[0]) & (np.abs(v) <= half[1])
    return (u / half[0]) ** 2 + (v / half[1]) ** 2 <= 1


def _hull_mask(points_xy, origin_xy):
    """Return cells (CELLS, CELLS) bool inside the 2D convex hull of ``points_xy`` (n, 2), dilated 3×3."""
    hull = ConvexHull(points_xy)
    centres = origin_xy + STEP_M * (np.stack(np.meshgrid(np.arange(CELLS), np.arange(CELLS), indexing="ij"), -1) + 0.5)
    inside = np.all(centres.reshape(-1, 2) @ hull.equations[:, :2].T + hull.equations[:, 2] <= 0, axis=1)
    return maximum_filter(inside.reshape(CELLS, CELLS), size=3)


def synthetic_scene(rng: np.random.Generator, pelvis, keep_free_points, max_marker_z: float,
                    floor_z: float = 0.0) -> tuple[SceneGrid, dict]:
    """Return a random benchmark scene around ``pelvis`` and what was drawn.

    Parameters
    ----------
    rng : numpy.random.Generator
    pelvis : (3,) float
        The grid's centre (the first person's pelvis), metres.
    keep_free_points : (n, 3) float
        Body points whose 2D convex hull stays free at all heights, metres.
    max_marker_z : float
        Highest marker of the clip, metres (sets the ceiling).
    floor_z : float
        Floor height, metres.

    Returns
    -------
    scene : SceneGrid
        ``sdf`` (128³, 4.7 cm cells), ``walkable`` (free floor at agent radius), no objects.
    info : dict
        ``objects`` (K), ``ceiling_z``.
    """
    pelvis = np.asarray(pelvis, dtype=np.float64)
    low = pelvis - HALF_EXTENT_M
    # Cell boundaries fall on the floor height, so the floor's zero level is not blurred by a cell.
    low[2] = floor_z - np.ceil((floor_z - low[2]) / STEP_M) * STEP_M
    solid = np.zeros((CELLS,) * 3, dtype=bool)
    z_centres = low[2] + STEP_M * (np.arange(CELLS) + 0.5)
    floor_index = int(np.clip((floor_z - low[2]) // STEP_M, 0, CELLS - 1))
    count = int(rng.integers(0, MAX_OBJECTS + 1))
    for _ in range(count):
        sides = rng.integers(SIDE_CELLS[0], SIDE_CELLS[1] + 1, size=2)
        reach = int(np.ceil(np.hypot(*sides) / 2))
        centre = rng.integers(reach, CELLS - reach, size=2) if reach < CELLS // 2 else np.array([CELLS // 2] * 2)
        angle = np.radians(rng.integers(0, 360))
        kind = "rectangle" if rng.random() < 0.5 else "ellipse"
        top = int(rng.integers(floor_index, CELLS))
        mask = _shape_mask(rng, centre, sides, angle, kind)
        column = np.zeros(CELLS, dtype=bool)
        column[:top + 1] = True
        solid |= mask[:, :, None] & column[None, None, :] & ~solid
    free = _hull_mask(np.asarray(keep_free_points, dtype=np.float64)[:, :2], low[:2])
    solid[free] = False
    solid[:, :, z_centres < floor_z - STEP_M] = True
    ceiling = float(rng.uniform(2.5, 3.5) * max_marker_z)
    solid[:, :, z_centres > ceiling + STEP_M] = True
    outside = distance_transform_edt(~solid, sampling=STEP_M)
    inside = distance_transform_edt(solid, sampling=STEP_M)
    values = np.where(solid, -(inside - STEP_M / 2), outside - STEP_M / 2).astype(np.float32)
    sdf = SdfGrid(values=values, origin=low + STEP_M / 2, cell=STEP_M)
    above_floor = (z_centres > floor_z + 0.05) & (z_centres < floor_z + 1.2)
    clearance = distance_transform_edt(~solid[:, :, above_floor].any(axis=2), sampling=STEP_M)
    walkable = WalkableGrid(walkable=clearance > AGENT_RADIUS_M, origin=low[:2] + STEP_M / 2, cell=STEP_M,
                            agent_radius=AGENT_RADIUS_M)
    return SceneGrid(walkable=walkable, sdf=sdf, objects=[]), {"objects": count, "ceiling_z": ceiling}
