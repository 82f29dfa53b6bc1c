"""The shoulder girdle pass: clavicles rise with arms above the chest, wrists and hands stay put."""
import numpy as np

from pipeline.body.kinematics import forward_kinematics
from pipeline.motion.pose import Y_AXIS, rig_for
from pipeline.motion.upper import arm_elevation, shoulder_girdle


def test_raised_arms_lift_the_clavicle_and_keep_the_hand(body):
    rig = rig_for(body)
    rotations = rig.base(4)
    root = np.tile([0.0, 0.0, rig.standing_hips_z], (4, 1))
    for frame, degrees in enumerate((0, 40, 110, 150)):
        rig.rotate(rotations[frame:frame + 1], "LeftArm", Y_AXIS, np.radians(degrees))
    before = forward_kinematics(body, rotations, root)
    elevation = np.degrees(arm_elevation(body, before, "Left"))
    assert elevation[0] < 20 and elevation[3] > 140
    after = forward_kinematics(body, shoulder_girdle(body, rotations, root), root)
    shoulder, hand = body.joint_index("LeftArm"), body.joint_index("LeftHand")
    rise = after[:, shoulder, 2, 3] - before[:, shoulder, 2, 3]
    # Arms below the chest: untouched; overhead: the shoulder joint rises 3-6 cm.
    assert np.all(rise[:2] == 0.0) and 0.02 < rise[2] < rise[3] < 0.07
    assert np.allclose(after[:, hand, :3, 3], before[:, hand, :3, 3], atol=1e-5)
    assert np.allclose(after[:, hand, :3, :3], before[:, hand, :3, :3], atol=1e-5)
    # The other arm hangs: nothing of it moves.
    right = body.joint_index("RightHand")
    assert np.array_equal(after[:, right], before[:, right])
