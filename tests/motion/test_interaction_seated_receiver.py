"""Issue 13: a sitting receiver takes a kiss, a cup, a pat on the shoulder, a wave or a bow in its seat.

``InteractionSpec.seated_receiver`` interactions with the receiver (B) sitting and the actor (A)
standing play through ``pipeline.motion.seated_pair``: B's pelvis stays on the seat, A walks up,
stands clear of B's knees and bends at the waist until its lips or hand reach, and the declared
contacts are enforced and measured. Before this change each of them raised "add a stand order"
(the parser stood the receiver up first).
"""
import numpy as np
import pytest

from pipeline.body.kinematics import forward_kinematics
from pipeline.body.model import build_body
from pipeline.body.skinning import skin
from pipeline.errors import MotionError
from pipeline.metrics.physical import foot_sliding, foot_thresholds, human_penetration
from pipeline.motion.generators import Task, get_pair_generator, grid_path, initial_state
from pipeline.motion.interaction import mouth_points, palm_points
from pipeline.motion.interaction_library import BY_NAME, LIBRARY
from pipeline.motion.seat import seat_motion
from pipeline.motion.seated_pair import plays_seated
from pipeline.motion.types import concatenate
from pipeline.plot.orders import Order

#: Contacts of a seated receiver close within this of their declared gap, metres (the standing pairs' gate).
CONTACT_M = 0.02
#: Two people interpenetrate at most this much (HHP, m², issue 13/14 gate).
HHP_MAX = 0.05


def _sit(grid, body, name, seed, label="Sofa"):
    start = initial_state(body, grid, np.random.default_rng(seed), name)
    return seat_motion(body, grid, grid.object(label), "sit", start, 30.0, np.random.default_rng(seed + 1),
                       f"{name} sit", walk_path=lambda a, b: grid_path(grid, a, b, name))[-1][1].end_state


def _play(grid, bodies, action, text, seated_b=None):
    """Return (clips per person, B's seated state) of standing A doing ``action`` to B sitting on the sofa."""
    amy = seated_b if seated_b is not None else _sit(grid, bodies[1], "Amy", 7)
    jack = initial_state(bodies[0], grid, np.random.default_rng(5), "Jack", (np.array([1.5, -1.0]), 0.0))
    tasks = (Task(Order("interact", None, text, "Amy", role="actor", action=action), 0, "Jack", None, 30.0),
             Task(Order("interact", None, text, "Jack", role="receiver", action=action), 1, "Amy", None, 30.0))
    return get_pair_generator("interaction")(tasks, (jack, amy), (0, 40), grid, bodies, np.random.default_rng(2)), amy


def _posed(body, clip):
    world = forward_kinematics(body, clip.joint_rotations, clip.root_translation)
    return world, skin(body, world, "markers")


def _trunk_bend_deg(body, world):
    up = world[:, body.joint_index("Neck"), :3, 3] - world[:, body.joint_index("Hips"), :3, 3]
    return np.degrees(np.arccos(np.clip(up[:, 2] / np.linalg.norm(up, axis=1), -1, 1)))


CASES = [("kiss", "one person kisses the other", "mouth", 0.085),
         ("kiss", "one kisses the other on the cheek", "LCHEECK", 0.035),
         ("hand_over", "one hands the other a cup", "palm", 0.05),
         ("pat_shoulder", "one pats the other on the shoulder", "LSHO", 0.02)]


@pytest.mark.parametrize("genders", [(0.0, 1.0), (1.0, 0.0)], ids=("he-to-her", "she-to-him"))
@pytest.mark.parametrize("action,text,target,gap", CASES, ids=[c[1].split(" ", 2)[-1][:14] for c in CASES])
def test_a_sitting_receiver_is_reached_in_her_seat(grids, genders, action, text, target, gap):
    grid = grids("living_room")
    bodies = build_body(genders[0], 1), build_body(genders[1], 2)
    clips, amy = _play(grid, bodies, action, text)
    inter = [parts[-1] for parts in clips]
    check = inter[0].checks[0]
    # B stays on the seat the whole time (pelvis within 2 cm) and is still seated after it.
    seat = concatenate(clips[1]).root_translation
    assert np.abs(seat[:, :2] - amy.root[:2]).max() < 0.02 and np.abs(seat[:, 2] - amy.root[2]).max() < 0.02
    assert inter[1].end_state.seated is amy.seated and inter[0].end_state.seated is None
    # A's lips (hand) reach B's face (hand, shoulder) on the key frame, at the declared gap.
    (world_a, markers_a), (world_b, markers_b) = _posed(bodies[0], inter[0]), _posed(bodies[1], inter[1])
    key = check["frame"]
    names = bodies[1].marker_names
    if action == "kiss":
        source = mouth_points(bodies[0], markers_a)[key]
    else:
        source = palm_points(bodies[0], world_a, "Right")[key]
    aim = {"mouth": lambda: mouth_points(bodies[1], markers_b)[key],
           "palm": lambda: palm_points(bodies[1], world_b, "Right")[key]}.get(
        target, lambda: markers_b[key, names.index(target)])()
    assert abs(np.linalg.norm(source - aim) - gap) <= CONTACT_M + 0.01
    assert check["contact_error_m"] <= CONTACT_M and check["palm_angle_deg"] <= 30.0
    # A stands clear of B's knees and bends at the waist to reach (not a squat, not an arm's stretch).
    apart = np.linalg.norm(inter[0].root_translation[key, :2] - amy.root[:2])
    assert 0.5 <= apart <= 1.0
    assert _trunk_bend_deg(bodies[0], world_a)[key] >= 15.0
    assert inter[0].root_translation[key, 2] >= 0.8 * inter[0].root_translation[0, 2]
    proxies = [skin(b, w, "proxy") for b, w in ((bodies[0], world_a), (bodies[1], world_b))]
    assert human_penetration(proxies[0], bodies[0].proxy_faces, proxies[1], bodies[1].proxy_faces) <= HHP_MAX
    walk = concatenate(clips[0])
    assert foot_sliding(skin(bodies[0], forward_kinematics(bodies[0], walk.joint_rotations, walk.root_translation),
                             "markers"), foot_thresholds(bodies[0])) <= 1e-4


def test_a_wave_at_a_sitting_receiver_is_nodded_to_from_the_seat(grids):
    grid = grids("living_room")
    bodies = build_body(0.0, 1), build_body(1.0, 2)
    clips, amy = _play(grid, bodies, "wave", "one waves at the other")
    inter = [parts[-1] for parts in clips]
    assert np.abs(concatenate(clips[1]).root_translation - amy.root).max() < 0.02
    world_a, world_b = (forward_kinematics(b, m.joint_rotations, m.root_translation) for b, m in zip(bodies, inter))
    over = lambda body, world: (world[:, body.joint_index("RightHand"), 2, 3]
                                - world[:, body.joint_index("RightArm"), 2, 3]).max()
    assert over(bodies[0], world_a) >= 0.15 and over(bodies[1], world_b) <= 0.0  # he waves, she does not


def test_what_a_seated_person_cannot_take_still_asks_for_a_stand(grids):
    grid = grids("living_room")
    bodies = build_body(0.0, 1), build_body(1.0, 2)
    with pytest.raises(MotionError, match="add a stand order"):
        _play(grid, bodies, "handshake", "one shakes the other's hand")


def test_only_a_sitting_or_lying_receiver_and_a_standing_actor_play_seated(grids):
    grid = grids("living_room")
    body = build_body(1.0, 2)
    sitting = _sit(grid, body, "Amy", 7)
    standing = initial_state(body, grid, np.random.default_rng(5), "Jack", (np.array([1.5, -1.0]), 0.0))
    kiss = BY_NAME["kiss"]
    assert plays_seated(kiss, (standing, sitting))
    assert not plays_seated(kiss, (sitting, standing))  # a seated actor gets up to kiss
    assert not plays_seated(kiss, (sitting, sitting))
    lying = type(sitting)(**{**vars(sitting), "seated": type(sitting.seated)(**{**vars(sitting.seated), "kind": "lie"})})
    assert plays_seated(kiss, (standing, lying))  # kissed where she lies (tests/motion/test_interaction_lying_receiver)
    assert not plays_seated(BY_NAME["hug"], (standing, lying))
    assert {spec.name for spec in LIBRARY if spec.seated_receiver} == {"kiss", "hand_over", "pat_shoulder", "wave",
                                                                        "bow"}
