"""Forward kinematics, analytic two-bone IK and foot/hand/pelvis helpers (numpy).

A pose is ``local_rotations (T, J, 4)``: unit quaternions (w, x, y, z) of each
joint relative to its parent, as UsdSkel's ``rotations``; plus
``root_translation (T, 3)``: the world position of the root joint (hips),
metres. Joint offsets stay at the rest bone lengths.
"""

import numpy as np

from pipeline.body.quaternion import matrix_to_quat, quat_to_matrix, rigid, rotation_between
from pipeline.errors import CastError

#: Limb chains for :func:`two_bone_ik`: (upper, middle, end) joint short names.
LIMBS = {
    "left_leg": ("LeftUpLeg", "LeftLeg", "LeftFoot"),
    "right_leg": ("RightUpLeg", "RightLeg", "RightFoot"),
    "left_arm": ("LeftArm", "LeftForeArm", "LeftHand"),
    "right_arm": ("RightArm", "RightForeArm", "RightHand"),
}


def rest_pose(body, frames: int = 1):
    """Return the rest pose repeated over ``frames``.

    Returns
    -------
    local_rotations : (frames, J, 4) float32
    root_translation : (frames, 3) float32
        The rest position of the root joint, metres.
    """
    rotations = np.broadcast_to(body.rest_local_rotations, (frames,) + body.rest_local_rotations.shape)
    translation = np.broadcast_to(body.bind_transforms[0, :3, 3], (frames, 3))
    return rotations.astype(np.float32), translation.astype(np.float32)


def forward_kinematics(body, local_rotations, root_translation):
    """Return world joint transforms of a pose.

    Parameters
    ----------
    body : BodyModel
    local_rotations : (T, J, 4) float
        Unit quaternions (w, x, y, z), local to the parent joint.
    root_translation : (T, 3) float
        World position of the root joint, metres.

    Returns
    -------
    (T, J, 4, 4) float64
        World transforms (column-vector convention).
    """
    local_rotations = np.asarray(local_rotations, dtype=np.float64)
    root_translation = np.asarray(root_translation, dtype=np.float64)
    if local_rotations.ndim != 3 or local_rotations.shape[1:] != (body.joint_count, 4):
        raise CastError(f"local_rotations must be (T, {body.joint_count}, 4), got {local_rotations.shape}", where="body")
    norms = np.linalg.norm(local_rotations, axis=-1, keepdims=True)
    local = rigid(quat_to_matrix(local_rotations / norms), body.rest_local_translations)
    local[:, 0, :3, 3] = root_translation
    world = np.empty_like(local)
    world[:, 0] = local[:, 0]
    for joint in range(1, body.joint_count):
        world[:, joint] = world[:, body.parents[joint]] @ local[:, joint]
    return world


def local_from_world(body, world):
    """Return the pose (local rotations, root translation) of world joint transforms.

    Parameters
    ----------
    body : BodyModel
    world : (T, J, 4, 4) float
        World transforms whose joint offsets are the rest bone lengths.

    Returns
    -------
    local_rotations : (T, J, 4) float64
    root_translation : (T, 3) float64
    """
    world = np.asarray(world, dtype=np.float64)
    rotations = world[..., :3, :3]
    local = rotations.copy()
    parent_rotations = rotations[:, body.parents[1:]]
    local[:, 1:] = np.swapaxes(parent_rotations, -1, -2) @ rotations[:, 1:]
    return matrix_to_quat(local), world[:, 0, :3, 3].copy()


def joint_positions(world):
    """Return joint world positions, (T, J, 3), from world transforms (T, J, 4, 4)."""
    return np.asarray(world)[..., :3, 3]


def pelvis_position(body, world):
    """Return the hips joint's world position, (T, 3) metres."""
    return joint_positions(world)[:, body.joint_index("Hips")]


def ankle_positions(body, world):
    """Return the (left, right) ankle joint world positions, (T, 2, 3) metres."""
    return joint_positions(world)[:, [body.joint_index("LeftFoot"), body.joint_index("RightFoot")]]


def toe_positions(body, world):
    """Return the (left, right) toe-base joint world positions, (T, 2, 3) metres."""
    return joint_positions(world)[:, [body.joint_index("LeftToeBase"), body.joint_index("RightToeBase")]]


def hand_positions(body, world):
    """Return the (left, right) wrist joint world positions, (T, 2, 3) metres."""
    return joint_positions(world)[:, [body.joint_index("LeftHand"), body.joint_index("RightHand")]]


def foot_vertex_ids(body, side: str):
    """Return the body vertices mostly driven by a foot or its toes, (n,) int.

    Parameters
    ----------
    side : {"left", "right"}
    """
    prefix = {"left": "Left", "right": "Right"}[side]
    joints = [body.joint_index(prefix + "Foot"), body.joint_index(prefix + "ToeBase")]
    dominant = body.skin_indices[np.arange(len(body.skin_indices)), np.argmax(body.skin_weights, axis=1)]
    return np.flatnonzero(np.isin(dominant, joints))


def sole_heights(body, world):
    """Return the lowest point of each foot, (T, 2) metres (left, right): z = 0 is the floor at rest."""
    from pipeline.body.skinning import skin

    return np.stack([skin(body, world, foot_vertex_ids(body, side))[..., 2].min(axis=1) for side in ("left", "right")], axis=1)


#: Below this horizontal length of the hips' forward axis (lying on the back or the belly), the heading
#: is where the head lies instead.
FLAT_HEADING = 0.05


def heading(body, world):
    """Return the horizontal facing direction of the hips, (T, 2) unit vectors (x, y); rest is (0, -1).

    Where the hips face straight up or down (one lying on the back), the direction from the hips
    towards the head.
    """
    hips = body.joint_index("Hips")
    relative = np.asarray(world)[:, hips, :3, :3] @ body.bind_transforms[hips, :3, :3].T
    planar = (relative @ np.array([0.0, -1.0, 0.0]))[:, :2]
    flat = np.linalg.norm(planar, axis=1) < FLAT_HEADING
    planar[flat] = (relative[flat] @ np.array([0.0, 0.0, 1.0]))[:, :2]
    return planar / np.linalg.norm(planar, axis=1, keepdims=True)


def _unit(v):
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def two_bone_ik(body, local_rotations, root_translation, limb: str, target, pole=None, keep_end_orientation=True):
    """Return local rotations with a limb's end joint moved onto ``target``.

    Analytic: the upper and middle joints of the chain (``LIMBS[limb]``) rotate so
    the end joint reaches the target (clamped to the reachable distance), with the
    middle joint (knee, elbow) in the plane through the upper joint, the target
    and the pole point.

    Parameters
    ----------
    body : BodyModel
    local_rotations : (T, J, 4) float
    root_translation : (T, 3) float
    limb : {"left_leg", "right_leg", "left_arm", "right_arm"}
    target : (T, 3) or (3,) float
        World position for the end joint (ankle or wrist), metres.
    pole : (T, 3) or (3,) float, optional
        World point the knee/elbow bends towards; default its current position.
    keep_end_orientation : bool
        Keep the end joint's world rotation (a planted foot stays flat).

    Returns
    -------
    (T, J, 4) float64
        The new local rotations; only the chain's three joints change.
    """
    if limb not in LIMBS:
        raise CastError(f"unknown limb {limb!r}; use one of {sorted(LIMBS)}", where="body")
    upper, middle, end = (body.joint_index(name) for name in LIMBS[limb])
    local_rotations = np.array(local_rotations, dtype=np.float64)
    world = forward_kinematics(body, local_rotations, root_translation)
    frames = len(world)
    a, b, c = (world[:, j, :3, 3] for j in (upper, middle, end))
    target = np.broadcast_to(np.asarray(target, dtype=np.float64), (frames, 3))
    pole = b if pole is None else np.broadcast_to(np.asarray(pole, dtype=np.float64), (frames, 3))

    upper_length = np.linalg.norm(body.rest_local_translations[middle])
    lower_length = np.linalg.norm(body.rest_local_translations[end])
    to_target = target - a
    distance = np.clip(np.linalg.norm(to_target, axis=1), abs(upper_length - lower_length) + 1e-6, upper_length + lower_length - 1e-6)
    along = _unit(to_target)
    bend = (pole - a) - np.sum((pole - a) * along, axis=1, keepdims=True) * along
    # A pole on the target line leaves the plane free: keep the current bend instead.
    current = (b - a) - np.sum((b - a) * along, axis=1, keepdims=True) * along
    bend = np.where(np.linalg.norm(bend, axis=1, keepdims=True) > 1e-6, bend, current)
    bend = _unit(bend)
    cos_upper = np.clip((upper_length**2 + distance**2 - lower_length**2) / (2 * upper_length * distance), -1.0, 1.0)
    new_b = a + upper_length * (cos_upper[:, None] * along + np.sqrt(1 - cos_upper**2)[:, None] * bend)
    new_c = a + distance[:, None] * along

    swing_upper = quat_to_matrix(rotation_between(b - a, new_b - a))
    moved_c = a + np.einsum("tij,tj->ti", swing_upper, c - a)
    swing_lower = quat_to_matrix(rotation_between(moved_c - new_b, new_c - new_b))

    rotation = world[:, :, :3, :3]
    upper_world = swing_upper @ rotation[:, upper]
    middle_world = swing_lower @ swing_upper @ rotation[:, middle]
    end_world = rotation[:, end] if keep_end_orientation else swing_lower @ swing_upper @ rotation[:, end]
    parent_world = rotation[:, body.parents[upper]]
    local_rotations[:, upper] = matrix_to_quat(np.swapaxes(parent_world, 1, 2) @ upper_world)
    local_rotations[:, middle] = matrix_to_quat(np.swapaxes(upper_world, 1, 2) @ middle_world)
    local_rotations[:, end] = matrix_to_quat(np.swapaxes(middle_world, 1, 2) @ end_world)
    return local_rotations
