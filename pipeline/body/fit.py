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
    angle_sq = (vectors * vectors).sum(-1, keepdim=True)[..., None]
    angle = torch.sqrt(angle_sq + 1e-20)
    x, y, z = vectors.unbind(-1)
    zero = torch.zeros_like(x)
    skew = torch.stack([zero, -z, y, z, zero, -x, -y, x, zero], -1).reshape(vectors.shape[:-1] + (3, 3))
    eye = torch.eye(3, dtype=vectors.dtype).expand_as(skew)
    # sin(a)/a and (1 - cos a)/a^2 with their small-angle limits.
    a = torch.where(angle_sq < 1e-12, 1 - angle_sq / 6, torch.sin(angle) / angle)
    b = torch.where(angle_sq < 1e-12, 0.5 - angle_sq / 24, (1 - torch.cos(angle)) / (angle_sq + 1e-30))
    return eye + a * skew + b * (skew @ skew)


def _depth_levels(parents):
    """Return the joints grouped by depth, root level first: list of (n_level,) int arrays."""
    depth = np.zeros(len(parents), dtype=int)
    for joint in range(1, len(parents)):
        depth[joint] = depth[parents[joint]] + 1
    return [np.flatnonzero(depth == d) for d in range(depth.max() + 1)]


def fit_pose_to_markers(body, markers, init=None, iterations=15, prior_weight=1e-4):
    """Return the pose whose skinned markers best match ``markers`` (least squares).

    Each joint's local rotation is the initial one times a rotation vector;
    the rotation vectors and the root translation are solved per frame by
    Levenberg-Marquardt, with Jacobians from torch (``torch.func``), and a
    small penalty on the rotation vectors keeps unobserved joints near the
    initial pose.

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
        Weight of the squared rotation vectors (radians^2) against the squared
        marker errors (metres^2).

    Returns
    -------
    local_rotations : (T, J, 4) float32
        Unit quaternions (w, x, y, z).
    root_translation : (T, 3) float32
        Root joint world position, metres.
    """
    import torch
    from torch.func import jacrev, vmap

    markers = np.asarray(markers, dtype=np.float64)
    if markers.ndim != 3 or markers.shape[1:] != (len(body.marker_names), 3):
        raise CastError(f"markers must be (T, {len(body.marker_names)}, 3), got {markers.shape}", where="fit")
    if init is None:
        init_rotations, init_root = _initial_pose(body, markers)
    else:
        init_rotations, init_root = np.asarray(init[0], np.float64), np.asarray(init[1], np.float64)

    dtype = torch.float64
    joints = body.joint_count
    base = torch.tensor(quat_to_matrix(init_rotations / np.linalg.norm(init_rotations, axis=-1, keepdims=True)), dtype=dtype)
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

    def residuals(parameters, frame_base, frame_target):
        deltas, root = parameters[:-3].reshape(joints, 3), parameters[-3:]
        local = frame_base @ _rodrigues(torch, deltas)
        # Chain the joints one depth level at a time: W_child = W_parent [L_child | offset].
        rotations, translations = [local[:1]], [root[None]]
        for slot, level in zip(slots, level_indices[1:]):
            parent_rotation, parent_translation = rotations[-1][slot], translations[-1][slot]
            rotations.append(parent_rotation @ local[level])
            translations.append(parent_translation + (parent_rotation @ offsets[level][..., None])[..., 0])
        world_rotation = torch.cat(rotations)[inverse_order]
        world_translation = torch.cat(translations)[inverse_order]
        rotation = world_rotation @ bind_rotation_t
        translation = world_translation + (world_rotation @ bind_translation[..., None])[..., 0]
        posed = (rotation[indices] @ rest_points[:, None, :, None])[..., 0] + translation[indices]
        skinned = (posed * weights[..., None]).sum(1)
        return (skinned - frame_target).reshape(-1)

    def cost_of(parameters, residual):
        return (residual**2).sum(1) + prior_weight * (parameters[:, :-3] ** 2).sum(1)

    batched_residuals = vmap(residuals)
    batched_jacobian = vmap(jacrev(residuals))
    frames = len(markers)
    parameters = torch.cat([torch.zeros((frames, joints * 3), dtype=dtype), torch.tensor(init_root, dtype=dtype)], 1)
    damping = torch.full((frames, 1, 1), 1e-3, dtype=dtype)
    eye = torch.eye(parameters.shape[1], dtype=dtype)
    prior = torch.diag(torch.cat([torch.full((joints * 3,), prior_weight, dtype=dtype), torch.zeros(3, dtype=dtype)]))
    with torch.no_grad():
        residual = batched_residuals(parameters, base, target)
        cost = cost_of(parameters, residual)
        for _ in range(iterations):
            jacobian = batched_jacobian(parameters, base, target)
            # Gauss-Newton on the marker residuals plus the exact quadratic prior.
            normal = jacobian.transpose(1, 2) @ jacobian + prior
            gradient = jacobian.transpose(1, 2) @ residual[..., None] + (parameters @ prior)[..., None]
            step = torch.linalg.solve(normal + damping * (eye * normal.diagonal(dim1=1, dim2=2)[:, None, :] + 1e-9 * eye), -gradient)[..., 0]
            trial = parameters + step
            trial_residual = batched_residuals(trial, base, target)
            trial_cost = cost_of(trial, trial_residual)
            better = trial_cost < cost
            parameters = torch.where(better[:, None], trial, parameters)
            residual = torch.where(better[:, None], trial_residual, residual)
            cost = torch.where(better, trial_cost, cost)
            damping = torch.where(better[:, None, None], damping / 3, damping * 4).clamp(1e-9, 1e9)
        local = (base @ _rodrigues(torch, parameters[:, :-3].reshape(frames, joints, 3))).numpy()
    return matrix_to_quat(local).astype(np.float32), parameters[:, -3:].numpy().astype(np.float32)
