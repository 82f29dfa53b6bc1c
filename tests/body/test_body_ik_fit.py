import numpy as np

from pipeline.body.fit import fit_pose_to_markers
from pipeline.body.kinematics import LIMBS, forward_kinematics, heading, rest_pose, two_bone_ik
from pipeline.body.skinning import skin

from body_poses import random_pose


def test_two_bone_ik_reaches_reachable_targets(male):
    start = random_pose(male, 8, seed=6, spread=0.2)
    goal = random_pose(male, 8, seed=7, spread=0.5)
    start_world = forward_kinematics(male, *start)
    for limb, (upper, middle, end) in LIMBS.items():
        upper_i, middle_i, end_i = (male.joint_index(n) for n in (upper, middle, end))
        # A target the limb reaches in another pose, expressed relative to the upper joint of this one.
        goal_world = forward_kinematics(male, goal[0], start[1])
        reach = goal_world[:, end_i, :3, 3] - goal_world[:, upper_i, :3, 3]
        target = start_world[:, upper_i, :3, 3] + reach
        pole = start_world[:, middle_i, :3, 3] + np.array([0.0, -0.5, 0.0])
        rotations = two_bone_ik(male, start[0], start[1], limb, target, pole)
        world = forward_kinematics(male, rotations, start[1])
        assert np.linalg.norm(world[:, end_i, :3, 3] - target, axis=1).max() < 1e-3, limb
        # Only the chain changed; the knee/elbow bends towards the pole side.
        others = [j for j in range(male.joint_count) if j not in (upper_i, middle_i, end_i)]
        np.testing.assert_allclose(np.abs(rotations[:, others]), np.abs(start[0][:, others]), atol=1e-6)
        line = target - world[:, upper_i, :3, 3]
        to_middle = world[:, middle_i, :3, 3] - world[:, upper_i, :3, 3]
        to_pole = pole - world[:, upper_i, :3, 3]
        perpendicular = lambda v: v - np.sum(v * line, 1, keepdims=True) / np.sum(line * line, 1, keepdims=True) * line  # noqa: E731
        assert (np.sum(perpendicular(to_middle) * perpendicular(to_pole), axis=1) >= -1e-9).all()
        # Planted feet keep their world orientation.
        np.testing.assert_allclose(world[:, end_i, :3, :3], start_world[:, end_i, :3, :3], atol=1e-9)


def test_heading_at_rest_faces_minus_y(female):
    np.testing.assert_allclose(heading(female, forward_kinematics(female, *rest_pose(female, 1))), [[0.0, -1.0]], atol=1e-9)


def test_heading_of_one_lying_on_the_back_is_where_the_head_lies(female):
    from scipy.spatial.transform import Rotation

    rotations, root = (np.array(a) for a in rest_pose(female, 2))
    rest = Rotation.from_quat(rotations[0, 0][[1, 2, 3, 0]])  # wxyz -> xyzw
    for frame, angle in enumerate((-90.0, 90.0)):  # on the back, on the belly: the belly faces up, down
        lying = (Rotation.from_euler("x", angle, degrees=True) * rest).as_quat()
        rotations[frame, 0] = lying[[3, 0, 1, 2]]
    found = heading(female, forward_kinematics(female, rotations, root))
    np.testing.assert_allclose(found, [[0.0, 1.0], [0.0, -1.0]], atol=1e-6)


def test_marker_fit_round_trip(female):
    rotations, root = random_pose(female, 4, seed=8)
    markers = skin(female, forward_kinematics(female, rotations, root), "markers")
    fitted = fit_pose_to_markers(female, markers)
    again = skin(female, forward_kinematics(female, *fitted), "markers")
    error = np.linalg.norm(again - markers, axis=-1)
    assert error.mean() < 0.01, error.mean(axis=1)
