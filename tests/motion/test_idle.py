"""Waiting standing: weight shifts, breathing and glances on planted feet, deterministic for a seed."""
import numpy as np

from pipeline.metrics.physical import foot_thresholds, skate_speeds, skate_summary
from pipeline.motion.generators import linger, standing_state


def test_a_waiting_character_shifts_its_weight_and_looks_about_on_planted_feet(body):
    state = standing_state(body, np.array([0.5, 0.2]), 0.7)
    motion = linger(body, state, 240, 30.0, np.random.default_rng(3))
    world = motion.world(body)
    pelvis = world[:, 0, :3, 3]
    left = np.array([np.cos(0.7), np.sin(0.7)])
    sideways = (pelvis[:, :2] - pelvis[0, :2]) @ left
    assert 0.02 < np.ptp(sideways) < 0.07  # a weight shift, not a statue, not a lurch
    head = world[:, body.joint_index("Head"), :3, :3]
    turned = np.arccos(np.clip((np.einsum("ij,tij->t", head[0], head) - 1) / 2, -1, 1))  # angle from frame 0
    assert np.degrees(turned).max() > 5  # glances
    skate = skate_summary(skate_speeds(motion.markers(body), foot_thresholds(body), motion.fps))
    assert skate["skate_p99_cm_s"] < 0.1  # the feet stay where they are
    # It eases in from and back to the pose it started from (the next clip starts there).
    assert np.allclose(motion.joint_rotations[[0, -1]], state.rotations, atol=1e-5)
    assert np.allclose(motion.root_translation[[0, -1]], state.root, atol=1e-5)
    again = linger(body, state, 240, 30.0, np.random.default_rng(3))
    other = linger(body, state, 240, 30.0, np.random.default_rng(4))
    assert np.array_equal(again.joint_rotations, motion.joint_rotations)
    assert not np.allclose(other.joint_rotations, motion.joint_rotations)
