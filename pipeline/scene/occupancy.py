"""A fine occupancy grid of the scene meshes: the second opinion on what is inside them.

``crafter-stage check`` counts markers inside the scene with the SDF and its thin-part
voxels (:meth:`pipeline.scene.sdf.SdfGrid.inside`). This grid answers the same question
another way, to test that count: 1 cm voxels of each object in its own box, filled by the
six-ray vote (solids) or across their thickness (walls, ceiling); in the voxels its surface
passes through, the mesh's generalized winding number decides (exact for closed meshes,
and it reads a point under a draped sheet as inside). No distance field, no interpolation,
no thin-part rule. Floors are voxelised
as the solid slabs they are; floor coverings (rugs) are walked on and left out, as the SDF
leaves them out.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import numpy as np
from scipy.ndimage import binary_dilation

from pipeline.errors import SceneError
from pipeline.scene.sdf import MAX_SHELL_THICKNESS_M
from pipeline.scene.vocabulary import FLOOR_COVER_CLASSES, canonical_class
from pipeline.scene.voxel import fill_interior, fill_thin_gaps, surface_points

#: Voxel size, metres: a quarter of the thinnest door leaf we meet (4 cm).
OCCUPANCY_CELL_M = 0.01
#: Height of the voxel faces nearest the floor top (z = 0), metres.
FLOOR_FACE_M = 1e-4
#: A point in a surface voxel is inside at this generalized winding number (as HHP's test).
WINDING_INSIDE = 0.5
#: Voxels this many cells from a solid's surface are decided by its winding number too.
WINDING_BAND_CELLS = 2
#: Points whose winding numbers are summed at once (memory ~ points x faces x 100 bytes).
WINDING_BLOCK = 32
#: Largest box of voxels baked for one object (1 byte each).
MAX_OBJECT_VOXELS = 150_000_000


@dataclass
class ObjectOccupancy:
    """Occupied voxels of one object, in its own box, and the mesh that decides at its surface.

    Attributes
    ----------
    solid : (nx, ny, nz) bool
        Voxels enclosed by the object (surface voxels excluded).
    surface : (nx, ny, nz) bool
        Voxels the surface passes through, and for solids those within ``WINDING_BAND_CELLS``
        of them: a point there is inside when its generalized winding number
        (:func:`pipeline.metrics.physical.winding_numbers`) is at least ``WINDING_INSIDE``.
    origin : (3,) float64
        World position of voxel (0, 0, 0)'s centre, metres.
    cell : float
        Voxel size, metres.
    vertices : (v, 3) float64
    faces : (f, 3) int64
    """

    solid: np.ndarray
    surface: np.ndarray
    origin: np.ndarray
    cell: float
    vertices: np.ndarray
    faces: np.ndarray

    def inside(self, points: np.ndarray) -> np.ndarray:
        """Return whether each point is inside the object, (n,) bool (False outside its box).

        Parameters
        ----------
        points : (n, 3) float
            Metres, world space.
        """
        from pipeline.metrics.physical import winding_numbers

        points = np.asarray(points, dtype=np.float64).reshape(-1, 3)
        index = np.floor((points - self.origin) / self.cell + 0.5).astype(np.int64)
        in_box = np.flatnonzero(np.all((index >= 0) & (index < np.array(self.solid.shape)), axis=1))
        inside = np.zeros(len(points), bool)
        voxel = tuple(index[in_box].T)
        inside[in_box] = self.solid[voxel]
        near = in_box[self.surface[voxel]]
        for start in range(0, len(near), WINDING_BLOCK):
            rows = near[start:start + WINDING_BLOCK]
            inside[rows] = np.abs(winding_numbers(points[rows], self.vertices, self.faces)) >= WINDING_INSIDE
        return inside


@dataclass
class OccupancyGrid:
    """The scene's objects, each with its voxels and mesh, on one lattice.

    Attributes
    ----------
    objects : list of ObjectOccupancy
    """

    objects: list[ObjectOccupancy]

    def inside(self, points: np.ndarray) -> np.ndarray:
        """Return whether each point is inside some object (:meth:`ObjectOccupancy.inside`), (n,) bool.

        Parameters
        ----------
        points : (n, 3) float
            Metres, world space.
        """
        points = np.asarray(points, dtype=np.float64).reshape(-1, 3)
        inside = np.zeros(len(points), bool)
        for occupancy in self.objects:
            inside |= occupancy.inside(points)
        return inside


def bake_object_occupancy(vertices: np.ndarray, faces: np.ndarray, is_shell: bool,
                          cell: float = OCCUPANCY_CELL_M) -> ObjectOccupancy:
    """Return the occupancy of one object in its own box of voxels.

    The surface is sampled a voxel apart; the voxels the six-ray vote finds enclosed (solids)
    or those across a shell's thickness (walls, ceilings) are occupied, and in the voxels the
    surface passes through the mesh's winding number decides. Voxel faces lie on the lattice
    ``z = FLOOR_FACE_M + k cell`` (and x, y = k cell).

    Parameters
    ----------
    vertices : (v, 3) float
        World metres.
    faces : (f, 3) int
    is_shell : bool
    cell : float
        Voxel size, metres.

    Raises
    ------
    SceneError
        When the object's box holds more than ``MAX_OBJECT_VOXELS`` voxels.
    """
    vertices = np.asarray(vertices, dtype=np.float64).reshape(-1, 3)
    face_offset = np.array([0.0, 0.0, FLOOR_FACE_M])
    low = np.floor((vertices.min(axis=0) - face_offset) / cell) * cell + face_offset
    high = np.ceil((vertices.max(axis=0) - face_offset) / cell) * cell + face_offset
    origin = low + cell / 2
    shape = tuple(int(n) for n in np.maximum(1, np.rint((high - low) / cell)).astype(int) + 1)
    if int(np.prod(shape)) > MAX_OBJECT_VOXELS:
        raise SceneError(f"an object's box of {shape} voxels of {cell} m exceeds {MAX_OBJECT_VOXELS:,}; "
                         "use a coarser cell or split the mesh")
    points = surface_points(vertices, faces, cell)
    index = np.clip(np.floor((points - origin) / cell + 0.5).astype(np.int64), 0, np.array(shape) - 1)
    surface = np.zeros(shape, dtype=bool)
    surface[tuple(index.T)] = True
    solid = fill_thin_gaps(surface, int(round(MAX_SHELL_THICKNESS_M / cell))) if is_shell else fill_interior(surface)
    # The six-ray vote also fills air pockets a solid's own parts surround (1-2 cm over a chair's seat
    # between its back and arms: winding number 0 there); near a solid's surface the mesh decides.
    if not is_shell and WINDING_BAND_CELLS > 0:  # (scipy dilates until nothing changes at 0 iterations)
        surface = binary_dilation(surface, iterations=WINDING_BAND_CELLS)
    return ObjectOccupancy(solid=solid & ~surface, surface=surface, origin=origin, cell=float(cell),
                           vertices=vertices, faces=np.asarray(faces, dtype=np.int64).reshape(-1, 3))


def scene_occupancy(objects: Sequence[tuple[str, str, str, Sequence[tuple[np.ndarray, np.ndarray]]]],
                    cell: float = OCCUPANCY_CELL_M) -> OccupancyGrid:
    """Return the occupancy of a scene given as :func:`pipeline.scene.grid.bake_scene_grid` takes it.

    Parameters
    ----------
    objects : sequence of (name, label, prim_path, meshes)
        ``meshes``: world-space ``((v, 3) float, (f, 3) int)``, metres. Floor coverings
        (``FLOOR_COVER_CLASSES``) are skipped; ``SHELL_LABELS`` are shells.
    cell : float
        Voxel size, metres.
    """
    from pipeline.scene.grid import SHELL_LABELS

    occupancies = []
    for _, label, _, parts in objects:
        if canonical_class(label) in FLOOR_COVER_CLASSES:
            continue
        parts = [(np.asarray(v, np.float64).reshape(-1, 3), np.asarray(f, np.int64).reshape(-1, 3)) for v, f in parts]
        offsets = np.cumsum([0] + [len(v) for v, _ in parts[:-1]])
        occupancies.append(bake_object_occupancy(
            np.concatenate([v for v, _ in parts]),
            np.concatenate([f + offset for (_, f), offset in zip(parts, offsets)]), label in SHELL_LABELS, cell))
    return OccupancyGrid(occupancies)
