"""Markers -> pose by optimisation in torch (the role of the paper's marker-to-body regressor)."""

import numpy as np

from pipeline.body.kinematics import rest_pose
from pipeline.body.quaternion import matrix_to_quat, quat_multiply, quat_to_matrix
from pipeline.errors import CastError

#: Markers on the rigid-ish torso, used to initialise the global orientation by Kabsch.
TORSO_MARKERS = ("C7", "CLAV", "STRN", "T8", "MBLLY", "LFWT", "RFWT", "LBWT", "RBWT", "LSHO", "RSHO", "LBAK", "RBAK")


def _kabsch(source, target):
    """Return (R, t) minimising |R source + t - target|, for (n, 3) point sets."""
    source_centre, target_centre = source.mean(axis=0), target.mean(axis=0)
    u, _, vt = np.linalg.svd((target - target_centre).T @ (source - source_centre))
    d = np.sign(np.linalg.det(u @ vt))
    rotation = u @ np.diag([1.0, 1.0, d]) @ vt
    return rotation, target_centre - rotation @ source_centre


def _initial_pose(body, markers):
    rotations, root = rest_pose(body, len(markers))
    rotations, root = rotations.astype(np.float64), root.astype(np.float64)
    torso = [body.marker_names.index(name) for name in TORSO_MARKERS]
    rest_markers = body.marker_rest_positions.astype(np.float64)[torso]
    for frame, frame_markers in enumerate(markers):
        rotation, translation = _kabsch(rest_markers, frame_markers[torso])
        rotations[frame, 0] = quat_multiply(matrix_to_quat(rotation), rotations[frame, 0])
        root[frame] = rotation @ root[frame] + translation
    return rotations, root


def _rodrigues(torch, vectors):
    """Return rotation matrices (..., 3, 3) of rotation vectors (..., 3)."""
    angle_sq = (vectors * vectors).sum(-1, keepdim=True)[..., None]
    angle = torch.sqrt(angle_sq)
    skew = _skew(torch, vectors)
    eye = torch.eye(3, dtype=vectors.dtype).expand_as(skew)
    small = angle_sq < 1e-12
    # sin(a)/a and (1 - cos a)/a^2 with their small-angle limits.
    a = torch.where(small, 1 - angle_sq / 6, torch.sin(angle) / torch.where(small, 1.0, angle))
    b = torch.where(small, 0.5 - angle_sq / 24, (1 - torch.cos(angle)) / torch.where(small, 1.0, angle_sq))
    return eye + a * skew + b * (skew @ skew)


def _skew(torch, v):
    x, y, z = v.unbind(-1)
    zero = torch.zeros_like(x)
    return torch.stack([zero, -z, y, z, zero, -x, -y, x, zero], -1).reshape(v.shape[:-1] + (3, 3))


def _depth_levels(parents):
    """Return the joints grouped by depth, root level first: list of (n_level,) int arrays."""
    depth = np.zeros(len(parents), dtype=int)
    for joint in range(1, len(parents)):
        depth[joint] = depth[parents[joint]] + 1
    return [np.flatnonzero(depth == d) for d in range(depth.max() + 1)]


def fit_pose_to_markers(body, markers, init=None, iterations=20, prior_weight=1e-4):
    """Return the pose whose skinned markers best match ``markers`` (least squares).

    Levenberg-Marquardt in torch, per frame: each step rotates every joint by a
    small rotation vector (folded into its local rotation) and moves the root.
    The Jacobian is analytic: turning joint j about world axis w moves a marker
    by ``w x (p_j - s_j c_j)``, where ``p_j`` and ``s_j`` are the marker's
    position and weight share carried by j's subtree and ``c_j`` is j's
    position. A small penalty on the accumulated rotation vectors keeps joints
    the markers do not see (fingers, twists) near the initial pose.

    Parameters
    ----------
    body : BodyModel
    markers : (T, 67, 3) float
        Target marker positions in ``body.marker_names`` order, metres.
    init : tuple of ((T, J, 4), (T, 3)), optional
        Initial (local_rotations, root_translation); default the rest pose
        rotated and moved onto the torso markers (Kabsch).
    iterations : int
        Levenberg-Marquardt iterations.
    prior_weight : float
        Weight of the squared accumulated rotation vectors (radians^2) against
        the squared marker errors (metres^2).

    Returns
    -------
    local_rotations : (T, J, 4) float32
        Unit quaternions (w, x, y, z).
    root_translation : (T, 3) float32
        Root joint world position, metres.
    """
    import torch

    markers = np.asarray(markers, dtype=np.float64)
    if markers.ndim != 3 or markers.shape[1:] != (len(body.marker_names), 3):
        raise CastError(f"markers must be (T, {len(body.marker_names)}, 3), got {markers.shape}", where="fit")
    if init is None:
        init_rotations, init_root = _initial_pose(body, markers)
    else:
        init_rotations, init_root = np.asarray(init[0], np.float64), np.asarray(init[1], np.float64)

    dtype = torch.float64
    joints, frames = body.joint_count, len(markers)
    local = torch.tensor(quat_to_matrix(init_rotations / np.linalg.norm(init_rotations, axis=-1, keepdims=True)), dtype=dtype)
    root = torch.tensor(init_root, dtype=dtype)
    offsets = torch.tensor(body.rest_local_translations, dtype=dtype)
    inverse_bind = np.linalg.inv(body.bind_transforms)
    bind_rotation_t = torch.tensor(inverse_bind[:, :3, :3], dtype=dtype)
    bind_translation = torch.tensor(inverse_bind[:, :3, 3], dtype=dtype)
    rest_points = torch.tensor(body.marker_rest_positions, dtype=dtype)
    indices = torch.tensor(body.skin_indices[body.marker_vertices], dtype=torch.long)
    weights = torch.tensor(body.skin_weights[body.marker_vertices], dtype=dtype)
    target = torch.tensor(markers, dtype=dtype)
    levels = _depth_levels(body.parents)
    inverse_order = torch.tensor(np.argsort(np.concatenate(levels)), dtype=torch.long)
    slots = [torch.tensor([list(previous).index(body.parents[j]) for j in level], dtype=torch.long)
             for previous, level in zip(levels[:-1], levels[1:])]
    level_indices = [torch.tensor(level, dtype=torch.long) for level in levels]
    # subtree[j, k] = 1 when joint k is j or one of its descendants.
    subtree = np.eye(joints)
    for joint in range(joints - 1, 0, -1):
        subtree[body.parents[joint]] += subtree[joint]
    carried = torch.tensor(subtree, dtype=dtype)[:, indices] * weights  # (J, 67, K)
    share = carried.sum(-1).T  # (67, J)

    def pose(local, root):
        """World rotations (T, J, 3, 3), joint positions (T, J, 3) and marker influence points (T, 67, K, 3)."""
        rotations, translations = [local[:, :1]], [root[:, None]]
        for slot, level in zip(slots, level_indices[1:]):
            parent_rotation, parent_translation = rotations[-1][:, slot], translations[-1][:, slot]
            rotations.append(parent_rotation @ local[:, level])
            translations.append(parent_translation + (parent_rotation @ offsets[level][..., None])[..., 0])
        world_rotation = torch.cat(rotations, 1)[:, inverse_order]
        world_translation = torch.cat(translations, 1)[:, inverse_order]
        rotation = world_rotation @ bind_rotation_t
        translation = world_translation + (world_rotation @ bind_translation[..., None])[..., 0]
        points = (rotation[:, indices] @ rest_points[None, :, None, :, None])[..., 0] + translation[:, indices]
        return world_rotation, world_translation, points

    def cost_of(points, accumulated):
        residual = (points * weights[..., None]).sum(2) - target
        return residual, (residual**2).sum((1, 2)) + prior_weight * (accumulated**2).sum((1, 2))

    unknowns = joints * 3 + 3
    prior = torch.diag(torch.cat([torch.full((joints * 3,), prior_weight, dtype=dtype), torch.zeros(3, dtype=dtype)]))
    eye = torch.eye(unknowns, dtype=dtype)
    accumulated = torch.zeros((frames, joints, 3), dtype=dtype)
    damping = torch.full((frames, 1, 1), 1e-3, dtype=dtype)
    world_rotation, world_translation, points = pose(local, root)
    residual, cost = cost_of(points, accumulated)
    for _ in range(iterations):
        subtree_points = torch.einsum("jmk,tmkd->tmjd", carried, points)
        lever = subtree_points - share[None, :, :, None] * world_translation[:, None]
        rotation_jacobian = -_skew(torch, lever) @ world_rotation[:, None]  # (T, 67, J, 3, 3)
        jacobian = torch.cat([rotation_jacobian.permute(0, 1, 3, 2, 4).reshape(frames, -1, joints * 3),
                              torch.eye(3, dtype=dtype).repeat(frames, len(indices), 1)], 2)
        normal = jacobian.transpose(1, 2) @ jacobian + prior
        gradient = jacobian.transpose(1, 2) @ residual.reshape(frames, -1, 1)
        gradient[:, : joints * 3, 0] += prior_weight * accumulated.reshape(frames, -1)
        scaled = damping * (eye * normal.diagonal(dim1=1, dim2=2)[:, None, :]) + 1e-9 * eye
        step = torch.linalg.solve(normal + scaled, -gradient)[..., 0]
        turn = step[:, : joints * 3].reshape(frames, joints, 3)
        trial_local, trial_root = local @ _rodrigues(torch, turn), root + step[:, joints * 3:]
        trial = pose(trial_local, trial_root)
        trial_residual, trial_cost = cost_of(trial[2], accumulated + turn)
        better = trial_cost < cost
        pick = lambda new, old: torch.where(better.reshape((-1,) + (1,) * (old.dim() - 1)), new, old)  # noqa: E731
        local, root, accumulated = pick(trial_local, local), pick(trial_root, root), pick(accumulated + turn, accumulated)
        world_rotation, world_translation, points = (pick(n, o) for n, o in zip(trial, (world_rotation, world_translation, points)))
        residual, cost = pick(trial_residual, residual), pick(trial_cost, cost)
        damping = torch.where(better[:, None, None], damping / 3, damping * 4).clamp(1e-9, 1e9)
    return matrix_to_quat(local.numpy()).astype(np.float32), root.numpy().astype(np.float32)
