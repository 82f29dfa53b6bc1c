"""Talking from a seat (issue 13): a seated partner stays seated; a standing one comes to face it.

``InteractionSpec.seated_ok`` (talk) plays through ``pipeline.motion.seated_pair``; any other
interaction with a seated partner still asks for a stand order.
"""
import numpy as np
import pytest

from pipeline.body.kinematics import forward_kinematics
from pipeline.body.model import build_body
from pipeline.body.skinning import skin
from pipeline.errors import MotionError
from pipeline.metrics.physical import foot_sliding, foot_thresholds
from pipeline.motion.generators import Task, get_pair_generator, grid_path, initial_state
from pipeline.motion.pose import yaw_of
from pipeline.motion.seat import seat_motion
from pipeline.motion.types import concatenate
from pipeline.plot.orders import Order


def _seated(grid, body, label, name, seed):
    start = initial_state(body, grid, np.random.default_rng(seed), name)
    return seat_motion(body, grid, grid.object(label), "sit", start, 30.0, np.random.default_rng(seed + 1),
                       f"{name} sit", walk_path=lambda a, b: grid_path(grid, a, b, name))[-1][1].end_state


def _tasks(action="talk"):
    return (Task(Order("interact", None, "they talk", "Amy", role="mutual", action=action), 2, "Jack", None, 30.0),
            Task(Order("interact", None, "they talk", "Jack", role="mutual", action=action), 1, "Amy", None, 30.0))


def test_a_standing_partner_comes_to_talk_to_a_seated_one(grids):
    grid = grids("living_room")
    bodies = build_body(0.0, 1), build_body(1.0, 2)
    jack = _seated(grid, bodies[0], "Sofa", "Jack", 3)
    amy = initial_state(bodies[1], grid, np.random.default_rng(5), "Amy", (np.array([1.5, -1.0]), 0.0))
    clips = get_pair_generator("interaction")(_tasks(), (jack, amy), (40, 0), grid, bodies, np.random.default_rng(2))
    whole = [concatenate(parts) for parts in clips]
    assert 40 + whole[0].frames == whole[1].frames  # both talk from the same shot frame on
    sitting = whole[0].root_translation
    # Jack stays on the sofa the whole time, and is still seated after it.
    assert np.abs(sitting[:, :2] - jack.root[:2]).max() < 0.02 and sitting[:, 2].max() < jack.root[2] + 0.03
    assert clips[0][-1].end_state.seated == jack.seated
    # Amy walked up and stands in front of him, facing him, at talking distance.
    standing = whole[1].root_translation
    assert np.linalg.norm(standing[-1, :2] - amy.xy) > 1.0 and standing[-1, 2] > 0.8
    apart = standing[-1, :2] - sitting[-1, :2]
    assert 0.7 <= np.linalg.norm(apart) <= 1.5
    assert np.asarray(jack.facing) @ apart / np.linalg.norm(apart) > 0.3  # in front of the seat
    facing = np.asarray(clips[1][-1].end_state.facing)
    assert facing @ -apart / np.linalg.norm(apart) > 0.9
    # They talk: each one's hands move while it speaks.
    for body, clip in zip(bodies, (clips[0][-1], clips[1][-1])):
        world = forward_kinematics(body, clip.joint_rotations, clip.root_translation)
        hand = world[:, body.joint_index("RightHand"), :3, 3]
        assert np.ptp(hand, axis=0).max() > 0.1
    markers = skin(bodies[1], forward_kinematics(bodies[1], whole[1].joint_rotations, whole[1].root_translation),
                   "markers")
    assert foot_sliding(markers, foot_thresholds(bodies[1])) <= 1e-4


def test_two_seated_partners_talk_where_they_sit(grids):
    grid = grids("living_room")
    bodies = build_body(0.0, 1), build_body(1.0, 2)
    jack, amy = _seated(grid, bodies[0], "Sofa", "Jack", 3), _seated(grid, bodies[1], "Armchair", "Amy", 7)
    clips = get_pair_generator("interaction")(_tasks(), (jack, amy), (0, 0), grid, bodies, np.random.default_rng(2))
    for clip, state in zip(clips, (jack, amy)):
        root = concatenate(clip).root_translation
        assert np.abs(root[:, :2] - state.root[:2]).max() < 0.02
        assert clip[-1].end_state.seated == state.seated


def test_only_talk_is_played_seated(grids):
    grid = grids("living_room")
    bodies = build_body(0.0, 1), build_body(1.0, 2)
    jack = _seated(grid, bodies[0], "Sofa", "Jack", 3)
    amy = initial_state(bodies[1], grid, np.random.default_rng(5), "Amy", (np.array([1.5, -1.0]), float(yaw_of([1, 0]))))
    with pytest.raises(MotionError, match="add a stand order"):
        get_pair_generator("interaction")(_tasks("hug"), (jack, amy), (0, 0), grid, bodies, np.random.default_rng(2))
