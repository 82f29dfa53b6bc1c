"""Unit quaternions (w, x, y, z), their blends, and rigid 4x4 transforms as numpy arrays.

All functions broadcast over leading axes. Rotation matrices act on column
vectors; a 4x4 transform ``M`` maps a point ``p`` to ``M[:3, :3] @ p + M[:3, 3]``.
"""

import numpy as np


def quat_multiply(a, b):
    """Return the Hamilton product ``a * b``.

    Parameters
    ----------
    a, b : (..., 4) float
        Quaternions (w, x, y, z).

    Returns
    -------
    (..., 4) float
    """
    aw, ax, ay, az = np.moveaxis(np.asarray(a), -1, 0)
    bw, bx, by, bz = np.moveaxis(np.asarray(b), -1, 0)
    return np.stack(
        [
            aw * bw - ax * bx - ay * by - az * bz,
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
        ],
        axis=-1,
    )


def quat_conjugate(q):
    """Return the conjugate (the inverse of a unit quaternion), shape (..., 4)."""
    q = np.asarray(q)
    return q * np.array([1.0, -1.0, -1.0, -1.0], dtype=q.dtype)


def quat_normalize(q):
    """Return ``q`` scaled to unit length with a non-negative w, shape (..., 4)."""
    q = np.asarray(q)
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    return np.where(q[..., :1] < 0, -q, q)


def quat_to_matrix(q):
    """Return the rotation matrices of unit quaternions.

    Parameters
    ----------
    q : (..., 4) float
        Unit quaternions (w, x, y, z).

    Returns
    -------
    (..., 3, 3) float
    """
    w, x, y, z = np.moveaxis(np.asarray(q), -1, 0)
    return np.stack(
        [
            1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y),
            2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
            2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y),
        ],
        axis=-1,
    ).reshape(np.shape(w) + (3, 3))


def matrix_to_quat(m):
    """Return unit quaternions (w >= 0) of rotation matrices.

    Parameters
    ----------
    m : (..., 3, 3) float
        Rotation matrices (orthonormal, det +1).

    Returns
    -------
    (..., 4) float
    """
    m = np.asarray(m, dtype=np.float64)
    m00, m11, m22 = m[..., 0, 0], m[..., 1, 1], m[..., 2, 2]
    # Shepperd's method: pick the largest of 4w^2, 4x^2, 4y^2, 4z^2 for stability.
    candidates = np.stack(
        [
            np.stack([1 + m00 + m11 + m22, m[..., 2, 1] - m[..., 1, 2], m[..., 0, 2] - m[..., 2, 0], m[..., 1, 0] - m[..., 0, 1]], -1),
            np.stack([m[..., 2, 1] - m[..., 1, 2], 1 + m00 - m11 - m22, m[..., 0, 1] + m[..., 1, 0], m[..., 0, 2] + m[..., 2, 0]], -1),
            np.stack([m[..., 0, 2] - m[..., 2, 0], m[..., 0, 1] + m[..., 1, 0], 1 - m00 + m11 - m22, m[..., 1, 2] + m[..., 2, 1]], -1),
            np.stack([m[..., 1, 0] - m[..., 0, 1], m[..., 0, 2] + m[..., 2, 0], m[..., 1, 2] + m[..., 2, 1], 1 - m00 - m11 + m22], -1),
        ],
        axis=-2,
    )
    diagonal = np.stack([1 + m00 + m11 + m22, 1 + m00 - m11 - m22, 1 - m00 + m11 - m22, 1 - m00 - m11 + m22], -1)
    best = np.argmax(diagonal, axis=-1)
    q = np.take_along_axis(candidates, best[..., None, None], axis=-2)[..., 0, :]
    return quat_normalize(q)


def quat_rotate(q, v):
    """Return vectors ``v`` rotated by unit quaternions ``q``.

    Parameters
    ----------
    q : (..., 4) float
    v : (..., 3) float

    Returns
    -------
    (..., 3) float
    """
    q = np.asarray(q)
    v = np.asarray(v)
    u = q[..., 1:]
    t = 2.0 * np.cross(u, v)
    return v + q[..., :1] * t + np.cross(u, t)


def axis_angle_to_quat(axis_angle):
    """Return unit quaternions of rotation vectors (axis times angle in radians).

    Parameters
    ----------
    axis_angle : (..., 3) float

    Returns
    -------
    (..., 4) float
    """
    axis_angle = np.asarray(axis_angle, dtype=np.float64)
    angle = np.linalg.norm(axis_angle, axis=-1, keepdims=True)
    # sin(a/2)/a -> 1/2 as a -> 0
    scale = np.where(angle > 1e-12, np.sin(angle / 2) / np.maximum(angle, 1e-12), 0.5)
    return np.concatenate([np.cos(angle / 2), axis_angle * scale], axis=-1)


def rotation_between(a, b):
    """Return the shortest-arc unit quaternions rotating directions ``a`` onto ``b``.

    Parameters
    ----------
    a, b : (..., 3) float
        Non-zero vectors (normalised here).

    Returns
    -------
    (..., 4) float
    """
    a = np.asarray(a, dtype=np.float64)
    b = np.asarray(b, dtype=np.float64)
    a = a / np.linalg.norm(a, axis=-1, keepdims=True)
    b = b / np.linalg.norm(b, axis=-1, keepdims=True)
    w = 1.0 + np.sum(a * b, axis=-1, keepdims=True)
    xyz = np.cross(a, b)
    # Opposite vectors: rotate by pi about any axis orthogonal to a.
    helper = np.where(np.abs(a[..., :1]) < 0.9, [1.0, 0.0, 0.0], [0.0, 1.0, 0.0])
    orthogonal = np.cross(a, helper)
    opposite = w < 1e-9
    xyz = np.where(opposite, orthogonal, xyz)
    w = np.where(opposite, 0.0, w)
    return quat_normalize(np.concatenate([w, xyz], axis=-1))


def rigid(rotation, translation):
    """Return 4x4 transforms from rotation matrices and translations.

    Parameters
    ----------
    rotation : (..., 3, 3) float
    translation : (..., 3) float

    Returns
    -------
    (..., 4, 4) float
    """
    rotation = np.asarray(rotation)
    translation = np.asarray(translation)
    shape = np.broadcast_shapes(rotation.shape[:-2], translation.shape[:-1])
    out = np.zeros(shape + (4, 4), dtype=np.result_type(rotation, translation))
    out[..., :3, :3] = rotation
    out[..., :3, 3] = translation
    out[..., 3, 3] = 1.0
    return out


def rigid_inverse(m):
    """Return the inverses of rigid 4x4 transforms, shape (..., 4, 4)."""
    m = np.asarray(m)
    rotation_t = np.swapaxes(m[..., :3, :3], -1, -2)
    return rigid(rotation_t, -np.einsum("...ij,...j->...i", rotation_t, m[..., :3, 3]))


def slerp(a, b, weight):
    """Return the shortest-arc spherical interpolation of unit quaternions.

    Parameters
    ----------
    a, b : (..., 4) float
    weight : (...,) float
        0 gives ``a``, 1 gives ``b``.
    """
    a = np.asarray(a, dtype=np.float64)
    b = np.asarray(b, dtype=np.float64)
    weight = np.asarray(weight, dtype=np.float64)[..., None]
    dot = np.sum(a * b, axis=-1, keepdims=True)
    b = np.where(dot < 0, -b, b)
    dot = np.abs(dot)
    theta = np.arccos(np.clip(dot, -1.0, 1.0))
    small = theta < 1e-5
    sin_theta = np.where(small, 1.0, np.sin(theta))
    wa = np.where(small, 1 - weight, np.sin((1 - weight) * theta) / sin_theta)
    wb = np.where(small, weight, np.sin(weight * theta) / sin_theta)
    return quat_normalize(wa * a + wb * b)


def smoothstep(x):
    """Return the C1 ease ``3x² - 2x³`` of ``x`` clipped to [0, 1]."""
    x = np.clip(np.asarray(x, dtype=np.float64), 0.0, 1.0)
    return x * x * (3 - 2 * x)
