"""Linear blend skinning of the body mesh, the markers, the proxy or any vertex subset (numpy)."""

import numpy as np

from pipeline.body.quaternion import rigid_inverse

#: Blended matrix entries per block (float32): bounds the working memory to about 100 MB.
BLOCK_ENTRIES = 25_000_000


def skinning_transforms(body, world):
    """Return the joint skinning transforms ``world @ inv(bind)``.

    Parameters
    ----------
    body : BodyModel
    world : (T, J, 4, 4) float
        World joint transforms from :func:`pipeline.body.kinematics.forward_kinematics`.

    Returns
    -------
    (T, J, 4, 4) float32
    """
    return (np.asarray(world, dtype=np.float64) @ rigid_inverse(body.bind_transforms)).astype(np.float32)


def _influences(body, which):
    if isinstance(which, str):
        if which == "body":
            return body.rest_vertices, body.skin_indices, body.skin_weights
        if which == "markers":
            ids = body.marker_vertices
        elif which == "proxy":
            return body.proxy_vertices, body.proxy_skin_indices, body.proxy_skin_weights
        else:
            raise ValueError(f"which must be 'body', 'markers', 'proxy' or vertex ids, not {which!r}")
    else:
        ids = np.asarray(which, dtype=np.int64)
    return body.rest_vertices[ids], body.skin_indices[ids], body.skin_weights[ids]


def skin(body, world, which="body"):
    """Return skinned vertex positions by linear blend skinning.

    Parameters
    ----------
    body : BodyModel
    world : (T, J, 4, 4) float
        World joint transforms, metres.
    which : {"body", "markers", "proxy"} or (n,) int
        The full body mesh, the 67 markers, the 369-vertex proxy, or body vertex ids.

    Returns
    -------
    (T, n, 3) float32
        World positions, metres.
    """
    return skin_points(body, world, *_influences(body, which))


def skin_points(body, world, rest, indices, weights):
    """Return any rest points skinned to ``body``'s skeleton (garments, hair), (T, n, 3) float32.

    Parameters
    ----------
    body : BodyModel
    world : (T, J, 4, 4) float
        World joint transforms, metres.
    rest : (n, 3) float
        Rest positions, metres.
    indices, weights : (n, K) int, (n, K) float
        Joint influences per point (weights sum to 1).
    """
    transforms = skinning_transforms(body, world)
    frames, joints = transforms.shape[:2]
    dense = np.zeros((len(rest), joints), dtype=np.float32)
    np.add.at(dense, (np.arange(len(rest))[:, None], indices), weights)
    out = np.empty((frames, len(rest), 3), dtype=np.float32)
    block_frames = max(1, BLOCK_ENTRIES // (12 * max(len(rest), 1)))
    rest = np.asarray(rest, dtype=np.float32).T[:, :, None, None]  # (3, n, 1, 1)
    for start in range(0, frames, block_frames):
        block = transforms[start:start + block_frames, :, :3, :]  # (B, J, 3, 4)
        count = len(block)
        # Blend the 3x4 matrices per vertex with one BLAS product: (n, J) @ (J, B*12).
        blended = (dense @ block.transpose(1, 0, 2, 3).reshape(joints, count * 12)).reshape(-1, count, 3, 4)
        posed = blended[..., 3] + blended[..., 0] * rest[0] + blended[..., 1] * rest[1] + blended[..., 2] * rest[2]
        out[start:start + count] = posed.transpose(1, 0, 2)
    return out
