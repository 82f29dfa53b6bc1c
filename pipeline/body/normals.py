"""Vertex normals of triangle meshes (numpy): shared by the garment shells and the renderer."""

import numpy as np
from scipy import sparse


class TopologyNormals:
    """Area-weighted unit vertex normals of one triangle topology, for many poses of its points.

    The corner-to-vertex sums are one precomputed sparse matrix, so a pose costs the face
    cross products and one sparse product (the renderer re-poses every frame).

    Parameters
    ----------
    triangles : (t, 3) int
        Indices into the points, counter-clockwise seen from outside.
    point_count : int
        n, the number of points.
    """

    def __init__(self, triangles: np.ndarray, point_count: int):
        self.triangles = np.asarray(triangles, dtype=np.int64)
        corners = self.triangles.ravel()
        self.corner_sums = sparse.csr_matrix(
            (np.ones(len(corners)), (corners, np.repeat(np.arange(len(self.triangles)), 3))),
            shape=(int(point_count), len(self.triangles)))

    def __call__(self, points: np.ndarray) -> np.ndarray:
        """Return the unit vertex normals, (n, 3) float32, of ``points`` (n, 3) metres."""
        a, b, c = (points[self.triangles[:, i]] for i in range(3))
        normals = self.corner_sums @ np.cross(b - a, c - a).astype(np.float64)
        length = np.linalg.norm(normals, axis=1, keepdims=True)
        return (normals / np.where(length > 0, length, 1.0)).astype(np.float32)


def vertex_normals(points: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """Return area-weighted unit vertex normals, (n, 3) float32, of a triangle mesh.

    Parameters
    ----------
    points : (n, 3) float
        Vertex positions, metres.
    triangles : (t, 3) int
        Indices into ``points``, counter-clockwise seen from outside.
    """
    return TopologyNormals(triangles, len(points))(points)
