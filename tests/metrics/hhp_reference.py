"""The reference HHP cost, upstream's way: winding numbers of every point, frame by frame.

``metrics.physical.frame_penetration`` and the collision module must reproduce it to the last bit.
"""
import numpy as np

from pipeline.metrics.physical import WINDING_INSIDE, winding_numbers


def reference_inside_cost(points, other_vertices, faces) -> float:
    """Return one frame's one-way cost, m²: squared distance to ``other_vertices``' nearest vertex of
    each point inside that mesh (|winding number| >= ``WINDING_INSIDE``).

    Parameters
    ----------
    points : (P, 3) float
    other_vertices : (V, 3) float
    faces : (F, 3) int
        ``other_vertices``' triangles.
    """
    inside = np.abs(winding_numbers(points, other_vertices, faces)) >= WINDING_INSIDE
    if not inside.any():
        return 0.0
    distance = np.linalg.norm(points[inside][:, None] - other_vertices[None], axis=-1).min(axis=1)
    return float(np.sum(distance ** 2))
