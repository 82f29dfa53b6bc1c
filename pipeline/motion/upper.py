"""The shoulder girdle's share of raised arms, as a pass over any finished motion.

Above the chest a person's arm does not rise from the shoulder joint alone: the scapula
rotates and the clavicle elevates with it (the scapulohumeral rhythm: beyond about 30 deg
of arm elevation roughly a third is the shoulder girdle's). Generators pose arms by their
own means (interaction contacts, act clips, the walk's swing); :func:`shoulder_girdle`
adds the clavicle's elevation from the arm's elevation afterwards and re-solves the arm so
that every wrist keeps its world position and the hand its world rotation: contacts placed
by the generators stay where they were.
"""

from __future__ import annotations

import numpy as np

from pipeline.body.kinematics import forward_kinematics, two_bone_ik
from pipeline.body.quaternion import matrix_to_quat
from pipeline.motion.pose import SIDES, Y_AXIS, rig_for

#: Arm elevation (angle of the upper arm from hanging down, relative to the trunk) at which the
#: clavicle starts to rise, and the share of the elevation beyond it that the clavicle takes.
GIRDLE_START_RAD, GIRDLE_SHARE = np.radians(60.0), 0.3
#: The most the clavicle elevates, radians.
GIRDLE_MAX_RAD = np.radians(25.0)


def arm_elevation(body, world, side: str) -> np.ndarray:
    """Return the elevation (T,) radians of a side's upper arm from hanging along the trunk.

    Parameters
    ----------
    body : BodyModel
    world : (T, J, 4, 4) float
        World transforms of the joints.
    side : {"Left", "Right"}
    """
    down = world[:, body.joint_index("Hips"), :3, 3] - world[:, body.joint_index("Neck"), :3, 3]
    arm = world[:, body.joint_index(f"{side}ForeArm"), :3, 3] - world[:, body.joint_index(f"{side}Arm"), :3, 3]
    cosine = np.sum(down * arm, axis=1) / (np.linalg.norm(down, axis=1) * np.linalg.norm(arm, axis=1))
    return np.arccos(np.clip(cosine, -1.0, 1.0))


def shoulder_girdle(body, rotations, root) -> np.ndarray:
    """Return local rotations (T, J, 4) with the clavicles raised for arms above the chest.

    Frames whose arms stay below ``GIRDLE_START_RAD`` are returned unchanged; elsewhere the
    clavicle (``*Shoulder`` joint) elevates by ``GIRDLE_SHARE`` of the elevation beyond it (at
    most ``GIRDLE_MAX_RAD``) and the arm is solved again to the same wrist position, elbow
    side and hand rotation.

    Parameters
    ----------
    body : BodyModel
    rotations : (T, J, 4) float
        Local joint rotations.
    root : (T, 3) float
        Hips translation, metres.
    """
    rig = rig_for(body)
    rotations = np.array(rotations, dtype=np.float64)
    root = np.asarray(root, dtype=np.float64)
    world = forward_kinematics(body, rotations, root)
    for side, sign in zip(SIDES, (-1.0, 1.0)):
        lift = np.minimum(GIRDLE_SHARE * np.maximum(arm_elevation(body, world, side) - GIRDLE_START_RAD, 0.0),
                          GIRDLE_MAX_RAD)
        raised = np.flatnonzero(lift > 0)
        if not len(raised):
            continue
        part = rotations[raised]
        hand, forearm = body.joint_index(f"{side}Hand"), body.joint_index(f"{side}ForeArm")
        rig.rotate(part, f"{side}Shoulder", Y_AXIS, sign * lift[raised])
        part = two_bone_ik(body, part, root[raised], f"{side.lower()}_arm", world[raised, hand, :3, 3],
                           world[raised, forearm, :3, 3])
        # The hand keeps its world rotation (what it holds or touches stays as it was).
        elbow_world = forward_kinematics(body, part, root[raised])[:, forearm, :3, :3]
        part[:, hand] = matrix_to_quat(np.swapaxes(elbow_world, 1, 2) @ world[raised, hand, :3, :3])
        rotations[raised] = part
    return rotations
