"""The walkable grid: where a character's root may stand, its guide mesh, and paths on it.

Walkable cells lie on the floor, have no obstacle between 5 cm and 1.8 m above them
(table tops included, so the floor under a table is not walkable) and are at least
the agent radius away from any blocked cell.
"""
from dataclasses import dataclass
from pathlib import Path
from typing import Sequence

import numpy as np
from scipy.ndimage import distance_transform_edt
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import dijkstra

from pipeline.errors import SceneError
from pipeline.scene.sdf import SdfGrid, bake_sdf, grid_shape, load_array
from pipeline.usdio.atomic import save_npy

NAVMESH_HEIGHT_M = 0.01
#: A path's straight shortcuts keep at most this much of the cell path's clearance from the walkable
#: edge (itself an agent radius from obstacles): shoulders, elbows and a swinging hand reach past it, metres.
SHORTCUT_CLEARANCE_M = 0.15
# Triangles rasterised at once are padded to a square window; this bounds window memory.
_WINDOW_CELLS_PER_CHUNK = 4_000_000


@dataclass
class WalkableGrid:
    """A 2D grid of cells a character's root may stand on.

    Attributes
    ----------
    walkable : (nx, ny) bool
        True where the agent fits.
    origin : (2,) float64
        World xy of cell (0, 0)'s centre, metres.
    cell : float
        Cell size, metres.
    agent_radius : float
        Radius the free space was eroded by, metres.
    """

    walkable: np.ndarray
    origin: np.ndarray
    cell: float = 0.05
    agent_radius: float = 0.15

    def area_m2(self) -> float:
        """Return the walkable area, square metres."""
        return float(self.walkable.sum()) * self.cell ** 2

    def world_to_cell(self, xy: np.ndarray) -> np.ndarray:
        """Return the (i, j) cell index containing each point.

        Parameters
        ----------
        xy : (n, 2) float
            Metres, world space.

        Returns
        -------
        index : (n, 2) int64
            May lie outside the grid.
        """
        xy = np.asarray(xy, dtype=np.float64).reshape(-1, 2)
        return np.floor((xy - self.origin) / self.cell + 0.5).astype(np.int64)

    def cell_to_world(self, index: np.ndarray) -> np.ndarray:
        """Return the world xy of cell centres.

        Parameters
        ----------
        index : (n, 2) int
            Cell indices (i along x, j along y).

        Returns
        -------
        xy : (n, 2) float64
            Metres.
        """
        return self.origin + self.cell * np.asarray(index, dtype=np.float64).reshape(-1, 2)

    def is_walkable(self, xy: np.ndarray) -> np.ndarray:
        """Return whether each point lies in a walkable cell (False outside the grid).

        Parameters
        ----------
        xy : (n, 2) float
            Metres, world space.

        Returns
        -------
        walkable : (n,) bool
        """
        index = self.world_to_cell(xy)
        inside = np.all((index >= 0) & (index < np.array(self.walkable.shape)), axis=1)
        result = np.zeros(len(index), dtype=bool)
        result[inside] = self.walkable[index[inside, 0], index[inside, 1]]
        return result

    def nearest_walkable(self, xy: np.ndarray) -> np.ndarray:
        """Return each point itself if walkable, else the centre of the nearest walkable cell.

        Parameters
        ----------
        xy : (n, 2) float
            Metres, world space.

        Returns
        -------
        xy : (n, 2) float64
            Metres.

        Raises
        ------
        SceneError
            When no cell is walkable.
        """
        if not self.walkable.any():
            raise SceneError("the walkable grid is empty: no floor cell is free of obstacles; "
                             "check the floor labels and the agent radius")
        xy = np.asarray(xy, dtype=np.float64).reshape(-1, 2)
        shape = np.array(self.walkable.shape)
        index = np.clip(self.world_to_cell(xy), 0, shape - 1)
        nearest = distance_transform_edt(~self.walkable, return_distances=False, return_indices=True)
        snapped = self.cell_to_world(nearest[:, index[:, 0], index[:, 1]].T)
        return np.where(self.is_walkable(xy)[:, None], xy, snapped)

    def save(self, path_npy: Path) -> None:
        """Write ``walkable`` as a plain ``.npy`` file, atomically.

        ``origin``, ``cell`` and ``agent_radius`` are recorded by the caller.
        """
        save_npy(self.walkable, Path(path_npy))

    @classmethod
    def load(cls, path_npy: Path, origin: np.ndarray, cell: float = 0.05,
             agent_radius: float = 0.15) -> "WalkableGrid":
        """Return the grid stored at ``path_npy`` by :meth:`save`.

        Parameters
        ----------
        path_npy : Path
            A ``.npy`` file holding a (nx, ny) bool array.
        origin : (2,) float
            World xy of cell (0, 0)'s centre, metres.
        cell, agent_radius : float
            Metres, as baked.
        """
        walkable = load_array(path_npy, ndim=2, dtype=np.bool_)
        return cls(walkable=walkable, origin=np.asarray(origin, dtype=np.float64).reshape(2),
                   cell=float(cell), agent_radius=float(agent_radius))

    def clearance(self) -> np.ndarray:
        """Return each cell's distance to the nearest non-walkable cell or the grid edge.

        Returns
        -------
        clearance : (nx, ny) float64
            Metres between cell centres; 0 on non-walkable cells.
        """
        padded = np.pad(self.walkable, 1)
        return distance_transform_edt(padded, sampling=self.cell)[1:-1, 1:-1]


def rasterise_triangles_xy(triangles_xy: np.ndarray, origin: np.ndarray, shape: tuple[int, int],
                           cell: float) -> np.ndarray:
    """Return the cells whose centre lies inside any of the triangles (projected on xy).

    Parameters
    ----------
    triangles_xy : (t, 3, 2) float
        Triangle corners, metres.
    origin : (2,) float
        World xy of cell (0, 0)'s centre, metres.
    shape : (2,) int
        Grid size in cells.
    cell : float
        Cell size, metres.

    Returns
    -------
    covered : (nx, ny) bool
    """
    covered = np.zeros(shape, dtype=bool)
    a, b, c = (triangles_xy[:, k] for k in range(3))
    doubled_area = (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0])
    keep = np.abs(doubled_area) > 1e-12
    triangles_xy = triangles_xy[keep]
    low = np.ceil((triangles_xy.min(axis=1) - origin) / cell).astype(np.int64)
    high = np.floor((triangles_xy.max(axis=1) - origin) / cell).astype(np.int64)
    low = np.maximum(low, 0)
    high = np.minimum(high, np.array(shape) - 1)
    window = np.max(high - low + 1, axis=1)
    keep = window > 0
    triangles_xy, low, window = triangles_xy[keep], low[keep], window[keep]
    size_class = np.ceil(np.log2(np.maximum(window, 1))).astype(int)
    for size_exp in np.unique(size_class):
        size = 2 ** int(size_exp)
        offsets = np.stack(np.meshgrid(np.arange(size), np.arange(size), indexing="ij"), -1).reshape(-1, 2)
        group = np.flatnonzero(size_class == size_exp)
        per_chunk = max(1, _WINDOW_CELLS_PER_CHUNK // len(offsets))
        for start in range(0, len(group), per_chunk):
            rows = group[start:start + per_chunk]
            cells = low[rows][:, None, :] + offsets[None]
            centre = origin + cell * cells
            corners = triangles_xy[rows]
            signs = []
            for k in range(3):
                p, q = corners[:, k][:, None], corners[:, (k + 1) % 3][:, None]
                signs.append((q[..., 0] - p[..., 0]) * (centre[..., 1] - p[..., 1])
                             - (q[..., 1] - p[..., 1]) * (centre[..., 0] - p[..., 0]))
            signs = np.stack(signs)
            inside = (np.all(signs >= 0, axis=0) | np.all(signs <= 0, axis=0))
            inside &= np.all(cells < np.array(shape), axis=-1)
            hit = cells[inside]
            covered[hit[:, 0], hit[:, 1]] = True
    return covered


def floor_raster(floor_meshes: Sequence[tuple[np.ndarray, np.ndarray]], cell: float = 0.05) -> WalkableGrid:
    """Return the floor seen from above over the floor meshes' xy extent (no obstacles, no clearance).

    Parameters
    ----------
    floor_meshes : sequence of ((v, 3) float, (f, 3) int)
        Floor triangles, metres; a cell is floor when its centre lies inside one of them
        seen from above.
    cell : float
        Cell size, metres.

    Returns
    -------
    WalkableGrid
        ``walkable`` holds the floor cells; ``agent_radius`` is 0.
    """
    triangles = [np.asarray(v, dtype=np.float64)[np.asarray(f, dtype=np.int64).reshape(-1, 3)]
                 for v, f in floor_meshes]
    triangles = np.concatenate(triangles) if triangles else np.zeros((0, 3, 3))
    if len(triangles) == 0:
        raise SceneError("expected at least one floor triangle to bake the walkable grid; "
                         "label the floor object 'floor' or pass its label in floor_labels")
    low = np.floor(triangles[..., :2].reshape(-1, 2).min(axis=0) / cell) * cell
    high = np.ceil(triangles[..., :2].reshape(-1, 2).max(axis=0) / cell) * cell
    origin, shape = grid_shape(np.stack([low, high]), cell)
    floor = rasterise_triangles_xy(triangles[..., :2], origin, shape, cell)
    return WalkableGrid(walkable=floor, origin=origin, cell=float(cell), agent_radius=0.0)


def bake_walkable(floor_meshes: Sequence[tuple[np.ndarray, np.ndarray]],
                  obstacles: Sequence[tuple[np.ndarray, np.ndarray]] | SdfGrid,
                  cell: float = 0.05, agent_radius: float = 0.15,
                  height_range: tuple[float, float] = (0.05, 1.8)) -> WalkableGrid:
    """Return the walkable grid over the floor meshes' xy extent.

    Parameters
    ----------
    floor_meshes : sequence of ((v, 3) float, (f, 3) int)
        Floor triangles, metres; a cell is floor when its centre lies inside one of
        them seen from above.
    obstacles : sequence of ((v, 3) float, (f, 3) int) or SdfGrid
        Everything a character cannot walk through. Meshes are baked into an SDF
        first (no floor slab); with an SdfGrid, a cell is blocked when the SDF is
        negative anywhere in ``height_range`` above it (sampled at the SDF's cell
        centres in that range).
    cell : float
        Cell size, metres.
    agent_radius : float
        Free cells are eroded by this disk, metres.
    height_range : (2,) float
        Lowest and highest obstacle heights that block, metres.

    Returns
    -------
    WalkableGrid
    """
    raster = floor_raster(floor_meshes, cell)
    floor, origin, shape = raster.walkable, raster.origin, raster.walkable.shape
    low, high = origin - cell / 2, origin - cell / 2 + cell * np.array(shape)
    if not isinstance(obstacles, SdfGrid):
        margin = 2 * cell
        bounds = np.array([[*(low - margin), height_range[0] - margin],
                           [*(high + margin), height_range[1] + margin]])
        obstacles = bake_sdf(list(obstacles), bounds, cell=min(cell, 0.05), floor_solid=False, refine_thin=False)
    sdf_z = obstacles.origin[2] + obstacles.cell * np.arange(obstacles.values.shape[2])
    heights = sdf_z[(sdf_z >= height_range[0]) & (sdf_z <= height_range[1])]
    if len(heights) == 0:
        heights = np.asarray(height_range, dtype=np.float64)
    centres = np.stack(np.meshgrid(*(origin[k] + cell * np.arange(shape[k]) for k in range(2)),
                                   indexing="ij"), -1).reshape(-1, 2)
    blocked = np.zeros(len(centres), dtype=bool)
    for height in heights:
        blocked |= obstacles.query(np.column_stack([centres, np.full(len(centres), height)])) < 0
    free = floor & ~blocked.reshape(shape)
    grid = WalkableGrid(walkable=free, origin=origin, cell=float(cell), agent_radius=float(agent_radius))
    grid.walkable = free & (grid.clearance() - cell / 2 >= agent_radius - 1e-9)
    return grid


def navmesh_geometry(grid: WalkableGrid) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Return a quad mesh of the walkable area at z = 0.01 m, for a guide USD Mesh.

    Runs of walkable cells along x in each row become one quad; quads share corner
    vertices. Quads wind counter-clockwise seen from above (normal +z).

    Returns
    -------
    points : (p, 3) float32
        Metres.
    face_vertex_counts : (f,) int32
        All 4.
    face_vertex_indices : (4 f,) int32
    """
    padded = np.pad(grid.walkable, ((1, 1), (0, 0))).astype(np.int8)
    change = np.diff(padded, axis=0)
    start_j, start_i = np.nonzero(change.T == 1)
    _, end_i = np.nonzero(change.T == -1)
    # nonzero on the transpose lists runs row by row (j), ordered along x: starts and
    # ends pair up in order.
    corner_i = np.stack([start_i, end_i, end_i, start_i], axis=1)
    corner_j = np.stack([start_j, start_j, start_j + 1, start_j + 1], axis=1)
    corner_id = corner_j.astype(np.int64) * (grid.walkable.shape[0] + 1) + corner_i
    unique_id, indices = np.unique(corner_id.ravel(), return_inverse=True)
    lattice_j, lattice_i = np.divmod(unique_id, grid.walkable.shape[0] + 1)
    corner_origin = grid.origin - grid.cell / 2
    points = np.column_stack([corner_origin[0] + grid.cell * lattice_i,
                              corner_origin[1] + grid.cell * lattice_j,
                              np.full(len(unique_id), NAVMESH_HEIGHT_M)]).astype(np.float32)
    counts = np.full(len(start_i), 4, dtype=np.int32)
    return points, counts, indices.astype(np.int32)


def find_path(grid: WalkableGrid, start_xy: np.ndarray, goal_xy: np.ndarray,
              clearance_weight: float = 2.0, preferred_clearance: float = 0.5,
              snap_radius: float = 0.3, chaikin_iterations: int = 2) -> np.ndarray:
    """Return waypoints from start to goal over walkable cells, kept away from obstacles.

    A shortest path on the 8-connected grid (no corner cutting) whose step cost is the
    step length times ``1 + clearance_weight * max(0, 1 - clearance / preferred_clearance)``,
    so it keeps to open floor. Dijkstra runs in C (``scipy.sparse.csgraph``), which
    beats a Python A* on room-sized grids. The cell path is then shortcut by line of
    sight where the straight line keeps the clearance the cell path had (up to
    ``SHORTCUT_CLEARANCE_M``), and rounded by Chaikin corner cutting, each cut kept only
    if it stays on walkable cells with that clearance.

    Parameters
    ----------
    grid : WalkableGrid
    start_xy, goal_xy : (2,) float
        Metres. A point off the walkable cells is joined to the nearest walkable
        cell if it lies within ``snap_radius``.
    clearance_weight : float
        Extra cost factor for hugging obstacles (0: plain shortest path).
    preferred_clearance : float
        Clearance beyond which no extra cost applies, metres (measured from the
        eroded walkable edge).
    snap_radius : float
        Metres.
    chaikin_iterations : int
        Rounds of corner cutting.

    Returns
    -------
    waypoints : (k, 2) float64
        Metres; the first is ``start_xy`` and the last ``goal_xy``.

    Raises
    ------
    SceneError
        When start or goal is too far from walkable cells or the goal is unreachable.
    """
    start_xy = np.asarray(start_xy, dtype=np.float64).reshape(2)
    goal_xy = np.asarray(goal_xy, dtype=np.float64).reshape(2)
    shape = grid.walkable.shape
    cells = []
    for name, point in (("start", start_xy), ("goal", goal_xy)):
        snapped = grid.nearest_walkable(point[None])[0]
        if np.linalg.norm(snapped - point) > snap_radius:
            raise SceneError(f"the path {name} {_fmt(point)} is {np.linalg.norm(snapped - point):.2f} m from "
                             f"walkable floor (at most {snap_radius} m allowed); move it onto open floor",
                             where=f"path {_fmt(start_xy)} -> {_fmt(goal_xy)}")
        cells.append(grid.world_to_cell(snapped[None])[0])
    start_cell, goal_cell = cells
    node = np.full(shape, -1, dtype=np.int64)
    node[grid.walkable] = np.arange(int(grid.walkable.sum()))
    penalty = clearance_weight * np.clip(1 - grid.clearance() / preferred_clearance, 0, 1)
    rows, cols, weights = [], [], []
    for di, dj in ((1, 0), (0, 1), (1, 1), (1, -1)):
        a = grid.walkable[max(0, -di):shape[0] - max(0, di), max(0, -dj):shape[1] - max(0, dj)]
        ia, ja = np.nonzero(a)
        ia, ja = ia + max(0, -di), ja + max(0, -dj)
        ib, jb = ia + di, ja + dj
        ok = grid.walkable[ib, jb]
        if di and dj:
            ok &= grid.walkable[ia + di, ja] & grid.walkable[ia, ja + dj]
        ia, ja, ib, jb = ia[ok], ja[ok], ib[ok], jb[ok]
        rows.append(node[ia, ja])
        cols.append(node[ib, jb])
        weights.append(np.hypot(di, dj) * grid.cell * (1 + 0.5 * (penalty[ia, ja] + penalty[ib, jb])))
    count = int(grid.walkable.sum())
    graph = coo_matrix((np.concatenate(weights), (np.concatenate(rows), np.concatenate(cols))),
                       shape=(count, count)).tocsr()
    source, target = node[tuple(start_cell)], node[tuple(goal_cell)]
    _, predecessors = dijkstra(graph, directed=False, indices=source, return_predecessors=True)
    if source != target and predecessors[target] < 0:
        raise SceneError(f"no walkable route from {_fmt(start_xy)} to {_fmt(goal_xy)}: the goal lies in a "
                         f"region cut off from the start; pick a goal in the same open area",
                         where=f"path {_fmt(start_xy)} -> {_fmt(goal_xy)}")
    chain = [target]
    while chain[-1] != source:
        chain.append(predecessors[chain[-1]])
    cell_index = np.argwhere(grid.walkable)
    cells_on_path = cell_index[np.array(chain[::-1])]
    path = np.vstack([start_xy, grid.cell_to_world(cells_on_path), goal_xy])
    clearance = grid.clearance()
    along = clearance[tuple(cells_on_path.T)]
    # What the cell path keeps from obstacles at each point (start and goal: their cells'), capped.
    keeps = np.minimum(np.concatenate([along[:1], along, along[-1:]]), SHORTCUT_CLEARANCE_M)
    path, kept = _shortcut(grid, clearance, path, keeps)
    for _ in range(chaikin_iterations):
        rounded = _chaikin(path)
        if not all(_visible(grid, clearance, p, q, kept.min()) for p, q in zip(rounded[:-1], rounded[1:])):
            break
        path = rounded
    return path


def _fmt(xy: np.ndarray) -> str:
    return f"({xy[0]:.2f}, {xy[1]:.2f})"


def _visible(grid: WalkableGrid, clearance: np.ndarray, p: np.ndarray, q: np.ndarray, keep: float) -> bool:
    """Return whether the segment p-q crosses walkable cells only, each at least ``keep`` metres of
    ``clearance`` (:meth:`WalkableGrid.clearance`) from the walkable edge (sampled at cell / 4)."""
    samples = max(2, int(np.ceil(np.linalg.norm(q - p) / (grid.cell / 4))) + 1)
    t = np.linspace(0.0, 1.0, samples)[1:-1, None]
    points = p + t * (q - p)
    if not grid.is_walkable(points).all():
        return False
    return bool((clearance[tuple(grid.world_to_cell(points).T)] >= keep - 1e-9).all())


def _shortcut(grid: WalkableGrid, clearance: np.ndarray, path: np.ndarray,
              keeps: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Return the path with every waypoint dropped that a straight line skips, and its points' ``keeps``.

    A straight line replaces a stretch of the path only where it keeps as far from obstacles
    as that stretch did (``keeps`` (n,): metres of clearance per path point): the line of
    sight over any walkable cell would cut a doorway's jamb or a table's corner that the
    clearance-weighted cell path went round.
    """
    kept = [0]
    anchor, probe = 0, 1
    while probe < len(path) - 1:
        if _visible(grid, clearance, path[anchor], path[probe + 1], keeps[anchor:probe + 2].min()):
            probe += 1
        else:
            kept.append(probe)
            anchor, probe = probe, probe + 1
    kept.append(len(path) - 1)
    return path[kept], keeps[kept]



def _chaikin(path: np.ndarray) -> np.ndarray:
    """Return one round of Chaikin corner cutting, keeping both end points."""
    if len(path) < 3:
        return path
    p, q = path[:-1], path[1:]
    cut = np.stack([0.75 * p + 0.25 * q, 0.25 * p + 0.75 * q], axis=1).reshape(-1, 2)
    return np.vstack([path[0], cut[1:-1], path[-1]])
