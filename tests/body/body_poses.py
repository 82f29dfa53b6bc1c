"""Random poses of a body for tests."""

import numpy as np

from pipeline.body.kinematics import rest_pose
from pipeline.body.quaternion import axis_angle_to_quat, quat_multiply

FINGER_WORDS = ("Index", "Middle", "Ring", "Pinky", "Thumb")


def random_pose(body, frames, seed, spread=0.3):
    """Return (local_rotations, root_translation): random body-joint rotations, any heading, moved root."""
    rng = np.random.default_rng(seed)
    rotations, root = rest_pose(body, frames)
    limbs = [i for i, name in enumerate(body.joint_names) if i > 0 and not any(w in name for w in FINGER_WORDS)]
    deltas = np.zeros((frames, body.joint_count, 3))
    deltas[:, limbs] = rng.normal(0.0, spread, (frames, len(limbs), 3))
    deltas[:, 0, 2] = rng.uniform(-np.pi, np.pi, frames)
    return quat_multiply(rotations, axis_angle_to_quat(deltas)), root + rng.normal(0.0, 0.5, (frames, 3))
