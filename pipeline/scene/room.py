"""In-memory scene types: materials, mesh parts, objects, lights and the room that holds them.

Conventions: Z-up, metres. Furniture fronts face -Y in their local frame (as characters do);
yaw rotates about +Z. Transforms are 4x4 column-vector matrices (``world = T @ local``,
translation in the last column).
"""
from dataclasses import dataclass, field

import numpy as np

from pipeline.scene.doors import Doorway


@dataclass
class Material:
    """A UsdPreviewSurface-like material.

    Parameters
    ----------
    name : str
        Valid USD prim name.
    diffuse_rgb : (3,) float
        Linear diffuse colour, 0..1; the colour used where there is no texture.
    roughness : float
        0 (mirror) .. 1 (matte).
    opacity : float
        0 (invisible) .. 1 (opaque).
    texture : bytes or None
        The raw PNG/JPEG file bytes of the diffuse texture.
    texture_name : str or None
        File name of the texture (with extension), e.g. ``"oak.jpg"``.
    """

    name: str
    diffuse_rgb: np.ndarray
    roughness: float = 0.6
    opacity: float = 1.0
    texture: bytes | None = None
    texture_name: str | None = None


@dataclass
class MeshPart:
    """One triangle mesh with one material.

    Parameters
    ----------
    vertices : (n, 3) float32
        Metres, object-local.
    faces : (m, 3) int32
        Vertex indices of each triangle.
    uvs : (n, 2) float32 or None
        Per-vertex texture coordinates, v up (OpenGL/USD convention).
    material : Material
    """

    vertices: np.ndarray
    faces: np.ndarray
    uvs: np.ndarray | None
    material: Material


@dataclass
class Affordance:
    """Where and how a person can sit or lie on an object.

    Parameters
    ----------
    kinds : tuple of str
        Subset of ``("sit", "lie")``.
    seat_height_m : float
        Height of the seat (or mattress) top above the floor, metres.
    surface : (k, 3) float
        World-space polygon (counter-clockwise seen from above) of the seat top, metres.
    facing : (3,) float
        Unit world vector: the direction a seated person looks.
    """

    kinds: tuple[str, ...]
    seat_height_m: float
    surface: np.ndarray
    facing: np.ndarray


@dataclass
class SceneObject:
    """A labelled piece of the scene (furniture, wall, floor, ...).

    Parameters
    ----------
    name : str
        Valid USD prim name, unique in the room (``Sofa``, ``Chair_01``).
    label : str
        Lowercase class token (``sofa``, ``coffee_table``).
    parts : list of MeshPart
    transform : (4, 4) float64
        Local -> world, column-vector convention.
    affordance : Affordance or None
    source : str
        Catalog id, ``"procedural"`` or the imported file's name.
    license : str
    doorway : Doorway or None
        For a door whose opening is known (the presets'); others are inferred at the bake.
    """

    name: str
    label: str
    parts: list[MeshPart]
    transform: np.ndarray
    affordance: Affordance | None = None
    source: str = "procedural"
    license: str = "CC0-1.0"
    doorway: Doorway | None = None

    def world_meshes(self) -> list[tuple[np.ndarray, np.ndarray]]:
        """Return each part's ``(vertices (n, 3) float64 world metres, faces (m, 3) int32)``."""
        rotation = self.transform[:3, :3]
        translation = self.transform[:3, 3]
        return [(part.vertices.astype(np.float64) @ rotation.T + translation, part.faces)
                for part in self.parts]

    def world_bounds(self) -> np.ndarray:
        """Return the world axis-aligned bounds, ``(2, 3)`` float64 metres (min row, max row)."""
        points = np.concatenate([vertices for vertices, _ in self.world_meshes()])
        return np.stack([points.min(axis=0), points.max(axis=0)])

    def triangle_count(self) -> int:
        """Return the number of triangles over all parts."""
        return int(sum(len(part.faces) for part in self.parts))


@dataclass
class Light:
    """A UsdLux light.

    Parameters
    ----------
    name : str
        Valid USD prim name.
    kind : str
        ``"dome"``, ``"rect"`` or ``"sphere"``.
    transform : (4, 4) float64
        Local -> world. Rect lights emit along their local -Z.
    intensity : float
        UsdLux ``inputs:intensity``.
    color : (3,) float
        Linear RGB.
    size : (2,) float
        Rect: width, height in metres. Sphere: ``(radius, radius)``. Dome: unused ``(0, 0)``.
    texture_path : str or None
        Dome light lat-long HDRI file.
    """

    name: str
    kind: str
    transform: np.ndarray
    intensity: float
    color: np.ndarray
    size: np.ndarray = field(default_factory=lambda: np.zeros(2))
    texture_path: str | None = None


@dataclass
class Room:
    """A furnished room or an imported scene.

    Parameters
    ----------
    name : str
        Valid USD prim name.
    objects : list of SceneObject
    lights : list of Light
    bounds : (2, 3) float
        Interior bounds in metres: ``[[xmin, ymin, 0], [xmax, ymax, ceiling]]``.
    notes : list of str
        Fallbacks and adjustments made while building (missing packages, floor shift, ...).
    source_to_world : (4, 4) float64 or None
        For a USD file referenced in place: the row-vector matrix (USD's convention,
        ``p_world = p @ M``) from its default prim's parent space to this room's world
        (the default prim's own transform, up axis, units and floor shift); None when the
        objects are written out by us.
    """

    name: str
    objects: list[SceneObject]
    lights: list[Light]
    bounds: np.ndarray
    notes: list[str] = field(default_factory=list)
    source_to_world: np.ndarray | None = None

    def object(self, name: str) -> SceneObject:
        """Return the object called ``name`` (KeyError if absent)."""
        for obj in self.objects:
            if obj.name == name:
                return obj
        raise KeyError(name)

    def labels(self) -> set[str]:
        """Return the set of object labels."""
        return {obj.label for obj in self.objects}


def pose_matrix(x: float, y: float, yaw_deg: float = 0.0, z: float = 0.0) -> np.ndarray:
    """Return the ``(4, 4)`` float64 transform: yaw about +Z (degrees), then translate (m)."""
    angle = np.radians(yaw_deg)
    cosine, sine = np.cos(angle), np.sin(angle)
    matrix = np.eye(4)
    matrix[:2, :2] = [[cosine, -sine], [sine, cosine]]
    matrix[:3, 3] = [x, y, z]
    return matrix
