"""The ``act`` generator: every canonical action plays as its own clip on a real body, feet planted."""
from types import SimpleNamespace

import numpy as np
import pytest

from pipeline.body.kinematics import forward_kinematics
from pipeline.body.skinning import skin
from pipeline.errors import MotionError
from pipeline.metrics.physical import foot_penetration, foot_sliding, foot_thresholds
from pipeline.motion.act import ACT_ACTIONS, ACTIONS, closest_actions
from pipeline.motion.generators import Task, get_generator, standing_state
from pipeline.motion.interaction import palm_points

#: Standing clips keep both feet planted (FS as the metrics compute it, m²/frame²) and on the floor (FP, m).
FS_MAX, FP_MAX = 1e-4, 0.005
START_XY, START_YAW = np.array([0.5, -0.8]), 0.3


def act_order(action, target=None):
    return SimpleNamespace(kind="act", action=action, target=target, text=None, partner=None)


def play(body, grid, action, start=None, target=None, seed=1):
    start = start or standing_state(body, START_XY, START_YAW)
    task = Task(act_order(action, None if target is None else target.label), 0, "Jack", target, 30.0)
    return get_generator("act")(task, start, grid, body, np.random.default_rng(seed))


def posed(body, motion):
    world = forward_kinematics(body, motion.joint_rotations, motion.root_translation)
    return world, skin(body, world, "markers")


@pytest.fixture(scope="module")
def living(grids):
    return grids("living_room")


@pytest.mark.parametrize("action", sorted(ACTIONS))
def test_every_action_is_its_own_clip_with_planted_feet(action, body, living):
    motion = play(body, living, action)
    assert motion.segments[0].generator == "act" and motion.checks[0]["action"] == action
    world, markers = posed(body, motion)
    thresholds = foot_thresholds(body)
    assert foot_sliding(markers, thresholds) <= FS_MAX
    assert foot_penetration(markers, thresholds) <= FP_MAX
    # Something besides breathing moves: the clip is not a relabelled idle.
    local = markers - world[:, :1, :3, 3]
    assert np.linalg.norm(local - local[:1], axis=-1).max() > 0.06
    assert np.linalg.norm(np.diff(motion.root_translation, axis=0), axis=1).max() < 0.08


def test_vocabulary_is_the_contract():
    assert set(ACT_ACTIONS) <= set(ACTIONS) and all(isinstance(v, str) and v for v in ACT_ACTIONS.values())


def test_unknown_action_names_the_closest(body, living):
    with pytest.raises(MotionError) as error:
        play(body, living, "clapp")
    assert "clapp" in str(error.value) and "clap" in str(error.value) and "Jack order 0" in str(error.value)
    assert closest_actions("shake head")[0] == "shake_head"


def test_nod_pitches_the_head(body, living):
    motion = play(body, living, "nod")
    world, _ = posed(body, motion)
    head = world[:, body.joint_index("Head"), :3, :3]
    forward = head @ np.linalg.inv(head[0]) @ np.array([0.0, 0.0, 1.0])
    tilt = np.degrees(np.arccos(np.clip(forward[:, 2], -1, 1)))
    assert tilt.max() > 12


def test_clap_brings_the_palms_together(body, living):
    world, _ = posed(body, play(body, living, "clap"))
    gap = np.linalg.norm(palm_points(body, world, "Left") - palm_points(body, world, "Right"), axis=1)
    assert gap.min() < 0.05 and gap.max() > 0.15


def test_point_extends_the_arm_at_the_target(body, living):
    tv = living.object("TV")
    motion = play(body, living, "point", target=tv)
    world, _ = posed(body, motion)
    key = motion.checks[0]["frame"]
    side = "Left" if np.linalg.norm(palm_points(body, world, "Left")[key] - world[key, body.joint_index("LeftArm"), :3, 3]) > \
        np.linalg.norm(palm_points(body, world, "Right")[key] - world[key, body.joint_index("RightArm"), :3, 3]) else "Right"
    shoulder, elbow, hand = (world[key, body.joint_index(f"{side}{n}"), :3, 3] for n in ("Arm", "ForeArm", "Hand"))
    angle = np.degrees(np.arccos(np.dot(shoulder - elbow, hand - elbow)
                                 / np.linalg.norm(shoulder - elbow) / np.linalg.norm(hand - elbow)))
    assert angle > 150
    aim = tv.bounds.mean(axis=0)
    direction = (hand - shoulder) / np.linalg.norm(hand - shoulder)
    assert np.dot(direction, (aim - shoulder) / np.linalg.norm(aim - shoulder)) > 0.95
