"""Motion-capture clips put on our bodies: the DeepMimic feet and pelvis, scaled to the leg.

The reference for the foot-contact measures (``pipeline.metrics.physical``): real walking,
skinned with our markers, tells what a supporting foot's markers do in capture. The feet
follow the capture exactly (ankle position scaled by leg length, the foot link's rotation);
DeepMimic's foot is one rigid box, so our toes bend at the ball as a foot's do: flat on the
floor while the heel is raised, rigid with the foot otherwise. The pelvis follows it too and
the legs are solved between them (``Rig.solve_legs``), so any sliding on our markers is the
capture's own, not a retargeting error's. The upper body keeps the standing pose.
"""

from __future__ import annotations

import numpy as np

from pipeline.body.quaternion import axis_angle_to_quat, matrix_to_quat, quat_to_matrix
from pipeline.motion.mocap import URDF_SCALE, MocapClip
from pipeline.motion.pose import SIDES, rig_for, rot_z
from pipeline.motion.types import Motion

#: DeepMimic's thigh + shank length at scale 1 (``humanoid.urdf``).
_LEG_UNITS = 1.686184 + 1.63948
#: Our rest body faces -Y; the capture's identity faces +x: a quarter turn counter-clockwise.
_FACE_CAPTURE = rot_z(np.pi / 2)


def _flat_toes(foot) -> np.ndarray:
    """Return the world turns (T, 3, 3) that bring the toes of capture feet ``foot`` (T, 3, 3)
    back to level where the foot points down (heel raised), identity elsewhere."""
    forward, lateral = foot[:, :, 0], foot[:, :, 1]  # the foot link's +x (toes) and +y (its left)
    pitch = np.minimum(np.arcsin(np.clip(forward[:, 2], -1.0, 1.0)), 0.0)
    # turning about the foot's left axis by a negative angle raises the toes
    return quat_to_matrix(axis_angle_to_quat(lateral * pitch[:, None]))


def mocap_on_body(clip: MocapClip, body) -> tuple[Motion, float]:
    """Return the clip on ``body`` and the scale used (our leg length / the capture's).

    Capture floors are not ours, and a capture's stance foot is not exactly level (the
    DeepMimic walks stand 0.5-1.4 cm toes-up on their floor): the whole clip is moved up or
    down so that the feet stand on z = 0 most of the time, i.e. the median over frames of the
    lowest foot marker (above its rest height) is 0. In walking one foot always stands, so
    that marker is a standing foot's; the heel strikes and toe-offs then dip up to ~1 cm
    below (FP), which the skate measure does not count.

    Parameters
    ----------
    clip : MocapClip
        From :func:`pipeline.motion.mocap.load_clip`.
    body : BodyModel

    Returns
    -------
    motion : Motion
        ``clip.fps``, T frames.
    scale : float
    """
    from pipeline.body.markers import FOOT_MARKER_INDICES
    from pipeline.body.skinning import skin
    from pipeline.metrics.physical import foot_thresholds

    rig = rig_for(body)
    bind = body.bind_transforms
    scale = rig.leg_length / (URDF_SCALE * _LEG_UNITS)
    frames = len(clip.pelvis)
    turn = clip.root_rotations @ _FACE_CAPTURE  # (T, 3, 3) world turn of our rest hips
    rotations = rig.base(frames)
    rotations[:, 0] = matrix_to_quat(turn @ bind[0, :3, :3])
    hip_centre = 0.5 * (rig.foot["Left"]["hip"] + rig.foot["Right"]["hip"])
    root = scale * clip.pelvis - np.einsum("tij,j->ti", turn, hip_centre)
    feet = {}
    for k, side in enumerate(SIDES):
        foot_turn = clip.foot_rotations[:, k] @ _FACE_CAPTURE
        feet[side] = (scale * clip.ankles[:, k], foot_turn @ bind[rig.joint(f"{side}Foot"), :3, :3],
                      _flat_toes(clip.foot_rotations[:, k]) @ foot_turn @ bind[rig.joint(f"{side}ToeBase"), :3, :3])
    rotations = rig.solve_legs(rotations, root, feet)
    motion = Motion(fps=clip.fps, root_translation=root, joint_rotations=rotations)
    markers = skin(body, motion.world(body), "markers")[:, list(FOOT_MARKER_INDICES)]
    lift = -float(np.median((markers[..., 2] - foot_thresholds(body)).min(axis=1)))
    return Motion(fps=clip.fps, root_translation=root + [0.0, 0.0, lift], joint_rotations=rotations), scale
