"""The scene's signed distance field: a dense 3D grid baked from non-watertight meshes.

Metres, negative inside objects (and below the floor top z = 0), positive in free space.
Used by motion generators and by the HSP metric (markers with SDF < 0).
"""
from dataclasses import dataclass
from pathlib import Path
from typing import Sequence

import numpy as np
from scipy.ndimage import distance_transform_edt

from pipeline.errors import SceneError
from pipeline.usdio.atomic import save_npy
from pipeline.scene.voxel import fill_interior, fill_thin_gaps, surface_samples

MAX_CELL_M = 0.05
# Shell objects (walls, ceiling) are solid across gaps up to this thickness.
MAX_SHELL_THICKNESS_M = 0.5


@dataclass
class SdfGrid:
    """A signed distance field sampled at cell centres.

    Attributes
    ----------
    values : (nx, ny, nz) float32
        Signed distance, metres; negative inside objects.
    origin : (3,) float64
        World position of cell (0, 0, 0)'s centre, metres.
    cell : float
        Cell size, metres.
    """

    values: np.ndarray
    origin: np.ndarray
    cell: float

    def query(self, points: np.ndarray) -> np.ndarray:
        """Return the signed distance at points, by trilinear interpolation.

        Points outside the grid are clamped onto its border: they get the value of
        the nearest border point, not an extrapolation.

        Parameters
        ----------
        points : (n, 3) float
            Metres, world space.

        Returns
        -------
        distance : (n,) float32
            Metres.
        """
        points = np.asarray(points, dtype=np.float64).reshape(-1, 3)
        shape = np.array(self.values.shape)
        position = (points - self.origin) / self.cell
        np.clip(position, 0, shape - 1, out=position)
        lower = np.minimum(position.astype(np.int64), np.maximum(shape - 2, 0))
        frac = (position - lower).astype(np.float32)
        upper = np.minimum(lower + 1, shape - 1)
        flat = self.values.ravel()
        stride_y, stride_z = shape[1] * shape[2], shape[2]
        xs = (lower[:, 0] * stride_y, upper[:, 0] * stride_y)
        ys = (lower[:, 1] * stride_z, upper[:, 1] * stride_z)
        zs = (lower[:, 2], upper[:, 2])
        fx, fy, fz = frac[:, 0], frac[:, 1], frac[:, 2]
        result = np.zeros(len(points), dtype=np.float32)
        for ix, wx in ((0, 1 - fx), (1, fx)):
            for iy, wy in ((0, 1 - fy), (1, fy)):
                base = xs[ix] + ys[iy]
                wxy = wx * wy
                result += wxy * ((1 - fz) * flat[base + zs[0]] + fz * flat[base + zs[1]])
        return result

    def save(self, path_npy: Path) -> None:
        """Write ``values`` as a plain ``.npy`` file, atomically (temp file + rename).

        ``origin`` and ``cell`` are not stored: the caller records them (USD attributes).

        Parameters
        ----------
        path_npy : Path
            Destination; written byte-identically for identical values.
        """
        save_npy(self.values, Path(path_npy))

    @classmethod
    def load(cls, path_npy: Path, origin: np.ndarray, cell: float) -> "SdfGrid":
        """Return the grid stored at ``path_npy`` by :meth:`save`.

        Parameters
        ----------
        path_npy : Path
            A ``.npy`` file holding a (nx, ny, nz) float32 array.
        origin : (3,) float
            World position of cell (0, 0, 0)'s centre, metres.
        cell : float
            Cell size, metres.
        """
        values = load_array(path_npy, ndim=3, dtype=np.float32)
        return cls(values=values, origin=np.asarray(origin, dtype=np.float64).reshape(3), cell=float(cell))


def load_array(path: Path, ndim: int, dtype: type) -> np.ndarray:
    """Return the array in a ``.npy`` file, checking its rank and dtype.

    Parameters
    ----------
    path : Path
        A ``.npy`` file.
    ndim : int
        Expected number of dimensions.
    dtype : numpy dtype
        Expected dtype.

    Raises
    ------
    SceneError
        When the file is missing, unreadable, or holds another kind of array.
    """
    try:
        array = np.load(Path(path), allow_pickle=False)
    except (OSError, ValueError) as error:
        raise SceneError(f"cannot read the baked grid ({error}); rebuild the scene layer to re-bake it",
                         where=str(path)) from error
    if array.ndim != ndim or array.dtype != dtype:
        raise SceneError(f"expected a {ndim}D {np.dtype(dtype).name} array, found {array.ndim}D "
                         f"{array.dtype.name}; rebuild the scene layer to re-bake it", where=str(path))
    return array


def grid_shape(bounds: np.ndarray, cell: float) -> tuple[np.ndarray, tuple[int, ...]]:
    """Return the centre of cell 0 and the number of cells covering ``bounds``.

    Parameters
    ----------
    bounds : (2, d) float
        Min and max corner, metres.
    cell : float
        Cell size, metres.

    Returns
    -------
    origin : (d,) float64
        Centre of cell 0, half a cell inside the min corner.
    shape : tuple of d int
        At least one cell per axis.
    """
    bounds = np.asarray(bounds, dtype=np.float64)
    extent = bounds[1] - bounds[0]
    counts = np.maximum(1, np.ceil(extent / cell - 1e-9)).astype(int)
    return bounds[0] + cell / 2, tuple(int(n) for n in counts)


def bake_sdf(object_meshes: Sequence[tuple[np.ndarray, np.ndarray]], bounds: np.ndarray,
             cell: float = 0.05, floor_solid: bool = True,
             shell: Sequence[bool] | None = None) -> SdfGrid:
    """Return the signed distance field of a set of objects (and the floor slab).

    Each object's surface is voxelised, then its interior filled by the six-ray vote of
    :func:`pipeline.scene.voxel.fill_interior`, inside that object's own box. Shell
    objects (walls, ceiling), whose six-ray vote would fill the room they enclose, are
    only made solid across their own thickness (up to 0.5 m, see
    :func:`pipeline.scene.voxel.fill_thin_gaps`). Distances are then taken with
    ``scipy.ndimage.distance_transform_edt``, corrected to sub-cell accuracy: see
    :func:`signed_distance`.

    Parameters
    ----------
    object_meshes : sequence of ((v, 3) float, (f, 3) int)
        World-space triangle meshes, metres, Z-up, one per object.
    bounds : (2, 3) float
        Min and max corner of the grid, metres. Include some space below z = 0 for
        the floor slab (e.g. min z = -0.2).
    cell : float
        Cell size, metres, at most 0.05.
    floor_solid : bool
        Make every cell whose centre lies below z = 0 solid.
    shell : sequence of bool, optional
        Per object: True for walls, ceiling and other room-enclosing meshes. Default: all False.

    Returns
    -------
    SdfGrid
    """
    bounds = np.asarray(bounds, dtype=np.float64)
    if bounds.shape != (2, 3) or np.any(bounds[1] <= bounds[0]):
        raise SceneError(f"expected bounds as [[xmin, ymin, zmin], [xmax, ymax, zmax]] with max > min, "
                         f"got {np.asarray(bounds).tolist()}")
    if not 0 < cell <= MAX_CELL_M:
        raise SceneError(f"expected an SDF cell of at most {MAX_CELL_M} m, got {cell}; lower the cell size")
    shell = [False] * len(object_meshes) if shell is None else list(shell)
    if len(shell) != len(object_meshes):
        raise SceneError(f"expected one shell flag per object ({len(object_meshes)}), got {len(shell)}")
    origin, shape = grid_shape(bounds, cell)
    count = int(np.prod(shape))
    solid = np.zeros(shape, dtype=bool)
    if floor_solid:
        solid[:, :, origin[2] + cell * np.arange(shape[2]) < 0] = True
    sample_sum = np.zeros((count, 3))
    sample_count = np.zeros(count)
    shell_gap = int(round(MAX_SHELL_THICKNESS_M / cell))
    for (vertices, faces), is_shell in zip(object_meshes, shell):
        flat_index, points = surface_samples(vertices, faces, origin, cell, shape)
        sample_count += np.bincount(flat_index, minlength=count)
        for axis in range(3):
            sample_sum[:, axis] += np.bincount(flat_index, points[:, axis], minlength=count)
        surface = np.zeros(count, dtype=bool)
        surface[flat_index] = True
        surface = surface.reshape(shape)
        solid |= fill_thin_gaps(surface, shell_gap) if is_shell else fill_interior(surface)
    surface = sample_count > 0
    sample_sum[surface] /= sample_count[surface, None]
    values = signed_distance(solid, surface.reshape(shape), sample_sum.reshape(shape + (3,)), origin, cell)
    return SdfGrid(values=values, origin=origin, cell=float(cell))


def signed_distance(solid: np.ndarray, surface: np.ndarray, surface_point: np.ndarray,
                    origin: np.ndarray, cell: float) -> np.ndarray:
    """Return the signed distance of an occupancy grid, negative in solid cells.

    A plain distance transform measures to the voxelised surface, which lies up to a
    cell outside the true one. Instead, each surface cell carries the mean of the
    surface samples inside it (a point on the surface), and distances are measured to
    that point of the nearest surface cell. Solid cells with no surface sample (filled
    interiors, the floor slab) count by their face: centre distance minus half a cell.
    Inside, the depth is the smaller of the distance to the nearest surface point and
    the distance to the solid's boundary (which is what bounds an open bottom).

    Parameters
    ----------
    solid : (nx, ny, nz) bool
        Occupied cells.
    surface : (nx, ny, nz) bool
        Cells holding surface samples (a subset of ``solid``).
    surface_point : (nx, ny, nz, 3) float64
        Mean surface sample per surface cell, metres; ignored elsewhere.
    origin : (3,) float
        Centre of cell (0, 0, 0), metres.
    cell : float
        Cell size, metres.

    Returns
    -------
    values : (nx, ny, nz) float32
        Metres.
    """
    if solid.all() or not solid.any():
        far = float(np.linalg.norm(np.array(solid.shape) * cell))
        return np.full(solid.shape, -far if solid.all() else far, dtype=np.float32)
    half = cell / 2
    centres = np.stack(np.meshgrid(*(origin[axis] + cell * np.arange(solid.shape[axis])
                                     for axis in range(3)), indexing="ij"), axis=-1)

    def distance_via(nearest: np.ndarray) -> np.ndarray:
        # The distance transform picks the nearest target cell by centre; the nearest
        # target point may belong to a neighbour's pick, so those are tried as well.
        best = np.full(solid.shape, np.inf)
        for axis, shift in [(None, 0)] + [(a, s) for a in range(1, 4) for s in (-1, 1)]:
            candidate = nearest if axis is None else np.roll(nearest, shift, axis=axis)
            target = tuple(candidate)
            on_surface = surface[target]
            point = np.where(on_surface[..., None], surface_point[target], centres[target])
            distance = np.linalg.norm(centres - point, axis=-1) - np.where(on_surface, 0.0, half)
            np.minimum(best, distance, out=best)
        return best

    outside = distance_via(distance_transform_edt(~solid, return_distances=False, return_indices=True))
    boundary, nearest_free = distance_transform_edt(solid, sampling=cell, return_indices=True)
    boundary -= half
    if not surface.any():
        return np.where(solid, -boundary, np.maximum(outside, 0.0)).astype(np.float32)
    nearest_surface = distance_transform_edt(~surface, return_distances=False, return_indices=True)
    depth = np.minimum(boundary, distance_via(nearest_surface))
    values = np.where(solid, -depth, np.maximum(outside, 0.0))
    # A surface cell whose centre lies beyond the surface, on the free side, is outside
    # the object when solid cells lie behind it. With nothing solid behind, the object
    # is thinner than a cell (a 3 cm leg, a panel): it is kept a full cell thick, so its
    # zero level lies on the cell's faces and it stays negative under interpolation.
    cells = np.argwhere(surface)
    index = tuple(cells.T)
    beyond = centres[index] - surface_point[index]
    outward = nearest_free[(slice(None),) + index].T - cells
    step = np.rint(outward / np.maximum(np.abs(outward).max(axis=1, keepdims=True), 1)).astype(np.int64)
    behind = np.clip(cells - step, 0, np.array(solid.shape) - 1)
    backed = solid[tuple(behind.T)]
    flip = (np.einsum("ij,ij->i", beyond, outward) > 0) & backed
    values[tuple(cells[flip].T)] = np.linalg.norm(beyond[flip], axis=1)
    thin = tuple(cells[~backed].T)
    values[thin] = np.minimum(values[thin], -half)
    return values.astype(np.float32)
