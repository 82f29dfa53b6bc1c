"""Vertex normals of triangle meshes (numpy): shared by the garment shells and the renderer."""

import numpy as np


def vertex_normals(points: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """Return area-weighted unit vertex normals, (n, 3) float32, of a triangle mesh.

    Parameters
    ----------
    points : (n, 3) float
        Vertex positions, metres.
    triangles : (t, 3) int
        Indices into ``points``, counter-clockwise seen from outside.
    """
    a, b, c = (points[triangles[:, i]] for i in range(3))
    face_normals = np.cross(b - a, c - a)
    corners = triangles.ravel()
    normals = np.stack([np.bincount(corners, np.repeat(face_normals[:, k], 3), len(points))
                        for k in range(3)], axis=1)
    length = np.linalg.norm(normals, axis=1, keepdims=True)
    return (normals / np.where(length > 0, length, 1.0)).astype(np.float32)
