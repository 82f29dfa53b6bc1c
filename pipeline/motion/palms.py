"""Palms that face what they touch (issue 14 §2): the palm's normal, its angle to the way to a
contact point, and the wrist turn that closes that angle.

The turn is split as a person's arm does it: first the forearm twists (pronation and
supination) about its own axis, up to ``PALM_TWIST_MAX_RAD``; what is left the wrist bends,
up to ``PALM_BEND_MAX_RAD``. The rig has no twist bone, so the forearm joint takes
``FOREARM_TWIST_SHARE`` of the twist and the hand the rest (the skin twists along the forearm,
not all at the wrist); the fingers ride on the hand. The wrist does not move.
"""

from __future__ import annotations

import numpy as np

from pipeline.body.kinematics import forward_kinematics
from pipeline.body.quaternion import (axis_angle_to_quat, matrix_to_quat, quat_multiply, quat_rotate, quat_to_matrix,
                                      rotation_between, slerp)

#: The forearm twists the palm round by at most this much either way, radians, ...
PALM_TWIST_MAX_RAD = np.radians(90)
#: ... and the wrist bends it at most this much more, radians.
PALM_BEND_MAX_RAD = np.radians(70)
#: The forearm joint's share of the twist (the hand joint takes the rest).
FOREARM_TWIST_SHARE = 0.5


def palm_normals(body, world, side: str) -> np.ndarray:
    """Return the unit normal out of the palm per frame, (T, 3).

    Across the knuckles (pinky to index) crossed with the hand's length (wrist to the middle
    knuckle), signed per side so it points out of the palm's face; the knuckles are the hand
    joint's children, so finger curls do not move it.

    Parameters
    ----------
    body : BodyModel
    world : (T, J, 4, 4) float
        World joint transforms, metres.
    side : {"Left", "Right"}
    """
    def position(name):
        return world[:, body.joint_index(f"{side}{name}"), :3, 3]

    along = position("HandMiddle1") - position("Hand")
    across = position("HandIndex1") - position("HandPinky1")
    normal = np.cross(along, across) * (1.0 if side == "Left" else -1.0)
    return normal / np.maximum(np.linalg.norm(normal, axis=-1, keepdims=True), 1e-12)


def facing_angles(normals, palm, point) -> np.ndarray:
    """Return the angle between each palm normal and the way from the palm to ``point``, (T,) degrees.

    Parameters
    ----------
    normals : (T, 3) float
        Unit palm normals (:func:`palm_normals`).
    palm, point : (T, 3) float
        The palm centre and what it touches, metres.
    """
    toward = np.asarray(point, dtype=np.float64) - np.asarray(palm, dtype=np.float64)
    toward /= np.maximum(np.linalg.norm(toward, axis=-1, keepdims=True), 1e-12)
    return np.degrees(np.arccos(np.clip(np.sum(normals * toward, axis=-1), -1.0, 1.0)))


def _limited(quaternion, limit: float) -> np.ndarray:
    """Return unit quaternions (..., 4) turned by at most ``limit`` radians about their own axes."""
    quaternion = np.where(quaternion[..., :1] < 0, -quaternion, quaternion)
    angle = 2 * np.arccos(np.clip(quaternion[..., 0], -1.0, 1.0))
    axis = quaternion[..., 1:] / np.maximum(np.linalg.norm(quaternion[..., 1:], axis=-1, keepdims=True), 1e-12)
    return axis_angle_to_quat(axis * np.minimum(angle, limit)[..., None])


def turn_palm(body, rotations, root, side: str, toward, weight) -> np.ndarray:
    """Return local rotations with one hand turned so its palm faces along ``toward``, by ``weight``.

    Parameters
    ----------
    body : BodyModel
    rotations : (T, J, 4) float
        Local joint rotations.
    root : (T, 3) float
        Hips positions, metres.
    side : {"Left", "Right"}
    toward : (T, 3) float
        The way the palm should face per frame (need not be unit).
    weight : (T,) float
        0 keeps the hand as it is, 1 turns it fully (within the twist and bend limits).

    Returns
    -------
    (T, J, 4) float64
        Only the forearm's and the hand's rotations change.
    """
    rotations = np.array(rotations, dtype=np.float64)
    world = forward_kinematics(body, rotations, root)
    hand, elbow = body.joint_index(f"{side}Hand"), body.joint_index(f"{side}ForeArm")
    forearm = world[:, hand, :3, 3] - world[:, elbow, :3, 3]
    axis = forearm / np.maximum(np.linalg.norm(forearm, axis=-1, keepdims=True), 1e-12)
    normal = palm_normals(body, world, side)
    goal = np.asarray(toward, dtype=np.float64)
    goal = goal / np.maximum(np.linalg.norm(goal, axis=-1, keepdims=True), 1e-12)
    # The twist: the angle about the forearm between the normal's and the goal's parts across it.
    normal_across = normal - np.sum(normal * axis, axis=-1, keepdims=True) * axis
    goal_across = goal - np.sum(goal * axis, axis=-1, keepdims=True) * axis
    twist = np.arctan2(np.sum(axis * np.cross(normal_across, goal_across), axis=-1),
                       np.sum(normal_across * goal_across, axis=-1))
    twist = np.clip(twist, -PALM_TWIST_MAX_RAD, PALM_TWIST_MAX_RAD)
    twist_q = axis_angle_to_quat(axis * twist[:, None])
    bend_q = _limited(rotation_between(quat_rotate(twist_q, normal), goal), PALM_BEND_MAX_RAD)
    identity = np.broadcast_to([1.0, 0.0, 0.0, 0.0], bend_q.shape)
    weight = np.asarray(weight, dtype=np.float64)
    hand_world = quat_to_matrix(slerp(identity, quat_multiply(bend_q, twist_q), weight)) @ world[:, hand, :3, :3]
    # A twist about the forearm's own axis through the elbow leaves the wrist where it is.
    forearm_world = (quat_to_matrix(slerp(identity, twist_q, FOREARM_TWIST_SHARE * weight))
                     @ world[:, elbow, :3, :3])
    rotations[:, elbow] = matrix_to_quat(np.swapaxes(world[:, body.parents[elbow], :3, :3], 1, 2) @ forearm_world)
    rotations[:, hand] = matrix_to_quat(np.swapaxes(forearm_world, 1, 2) @ hand_world)
    return rotations


#: A palm laid flat on something lays its thumb beside it: the thumb's tip joint comes to this far
#: behind the palm's plane (the thumb's flesh is in front of it), metres.
THUMB_BEHIND_M = 0.01


def flatten_thumb(body, rotations, root, side: str, weight) -> np.ndarray:
    """Return local rotations with one thumb swung back into the palm's plane, by ``weight`` (T,).

    The rest hand holds its thumb opposed, its tip ~4 cm in front of the palm: a palm flat on a
    partner's back would push it into the body. The thumb's base joint turns about the axis
    across the thumb in the palm's plane until its tip joint lies ``THUMB_BEHIND_M`` behind it.

    Parameters and return as :func:`turn_palm` (only the thumb's base joint changes).
    """
    rotations = np.array(rotations, dtype=np.float64)
    world = forward_kinematics(body, rotations, root)
    base, tip = body.joint_index(f"{side}HandThumb1"), body.joint_index(f"{side}HandThumb3")
    normal = palm_normals(body, world, side)
    thumb = world[:, tip, :3, 3] - world[:, base, :3, 3]
    length = np.maximum(np.linalg.norm(thumb, axis=-1), 1e-9)
    axis = np.cross(normal, thumb)
    axis /= np.maximum(np.linalg.norm(axis, axis=-1, keepdims=True), 1e-12)
    # Turning about normal x thumb moves the tip along -normal.
    angle = (np.arcsin(np.clip(np.sum(thumb * normal, axis=-1) / length, -1.0, 1.0))
             + np.arcsin(np.clip(THUMB_BEHIND_M / length, 0.0, 1.0)))
    turn = axis_angle_to_quat(axis * (np.asarray(weight, dtype=np.float64) * angle)[:, None])
    thumb_world = quat_to_matrix(turn) @ world[:, base, :3, :3]
    rotations[:, base] = matrix_to_quat(np.swapaxes(world[:, body.parents[base], :3, :3], 1, 2) @ thumb_world)
    return rotations
