"""Issue 13: a sitting actor hands something over from its seat ("Mia, on the sofa, hands Ben a cup").

``InteractionSpec.seated_actor`` interactions with the actor (A) sitting and the receiver (B)
standing play through ``pipeline.motion.seated_pair``: A's pelvis stays on the seat, B walks up,
stands clear of A's knees and bends to take it; the palms meet at the declared gap. Before this
change the pair raised "add a stand order" (the parser stood the actor up first).
"""
import numpy as np
import pytest

from pipeline.body.kinematics import forward_kinematics
from pipeline.body.model import build_body
from pipeline.body.skinning import skin
from pipeline.metrics.physical import foot_sliding, foot_thresholds, human_penetration
from pipeline.motion.generators import Task, get_pair_generator, grid_path, initial_state
from pipeline.motion.interaction import palm_points
from pipeline.motion.interaction_library import BY_NAME, LIBRARY
from pipeline.motion.seat import seat_motion
from pipeline.motion.seated_pair import plays_seated
from pipeline.motion.types import concatenate
from pipeline.plot.orders import Order

#: The standing pairs' contact gate and the HHP gate (issue 13/14).
CONTACT_M = 0.02
HHP_MAX = 0.05


def _seated(grid, body, name, seed):
    start = initial_state(body, grid, np.random.default_rng(seed), name)
    return seat_motion(body, grid, grid.object("Sofa"), "sit", start, 30.0, np.random.default_rng(seed + 1),
                       f"{name} sit", walk_path=lambda a, b: grid_path(grid, a, b, name))[-1][1].end_state


def _hand_over(grid, bodies):
    """Return (clips per person, A's seated state): Amy (A, seated on the sofa) hands Jack (B, standing) a cup."""
    amy = _seated(grid, bodies[0], "Amy", 7)
    jack = initial_state(bodies[1], grid, np.random.default_rng(5), "Jack", (np.array([1.5, -1.0]), 0.0))
    text = "one hands the other a cup"
    tasks = (Task(Order("interact", None, text, "Jack", role="actor", action="hand_over"), 1, "Amy", None, 30.0),
             Task(Order("interact", None, text, "Amy", role="receiver", action="hand_over"), 0, "Jack", None, 30.0))
    return get_pair_generator("interaction")(tasks, (amy, jack), (40, 0), grid, bodies, np.random.default_rng(2)), amy


@pytest.mark.parametrize("genders", [(1.0, 0.0), (0.0, 1.0)], ids=("she-to-him", "he-to-her"))
def test_a_sitting_actor_hands_it_over_from_her_seat(grids, genders):
    grid = grids("living_room")
    bodies = build_body(genders[0], 2), build_body(genders[1], 1)
    clips, amy = _hand_over(grid, bodies)
    inter = [parts[-1] for parts in clips]
    check = inter[0].checks[0]
    assert check["interaction"] == "hand_over" and check["role"] == "A" and check["seated"]
    # A stays on the seat the whole time (pelvis within 2 cm) and is still seated after it; B stands.
    seat = concatenate(clips[0]).root_translation
    assert np.abs(seat[:, :2] - amy.root[:2]).max() < 0.02 and np.abs(seat[:, 2] - amy.root[2]).max() < 0.02
    assert inter[0].end_state.seated is amy.seated and inter[1].end_state.seated is None
    # B came to A: its walk ends within reach in front of her.
    walk = concatenate(clips[1])
    assert np.linalg.norm(walk.root_translation[0, :2] - amy.root[:2]) > 1.5
    key = check["frame"]
    assert 0.4 <= np.linalg.norm(inter[1].root_translation[key, :2] - amy.root[:2]) <= 1.1
    # Her right palm meets his right palm on the key frame, at the declared gap.
    worlds = [forward_kinematics(b, m.joint_rotations, m.root_translation) for b, m in zip(bodies, inter)]
    gap = BY_NAME["hand_over"].touches[0].gap
    apart = np.linalg.norm(palm_points(bodies[0], worlds[0], "Right")[key] - palm_points(bodies[1], worlds[1], "Right")[key])
    assert abs(apart - gap) <= CONTACT_M + 0.01
    assert check["contact_error_m"] <= CONTACT_M and check["palm_angle_deg"] <= 30.0
    # The hand is held out over her knees, not above her head nor on the floor.
    hand_z = worlds[0][key, bodies[0].joint_index("RightHand"), 2, 3]
    assert 0.5 <= hand_z - amy.root[2] + 0.45 <= 1.3
    proxies = [skin(b, w, "proxy") for b, w in zip(bodies, worlds)]
    assert human_penetration(proxies[0], bodies[0].proxy_faces, proxies[1], bodies[1].proxy_faces) <= HHP_MAX
    assert foot_sliding(skin(bodies[1], forward_kinematics(bodies[1], walk.joint_rotations, walk.root_translation),
                             "markers"), foot_thresholds(bodies[1])) <= 1e-4


def test_only_a_hand_over_or_a_wave_is_done_from_the_seat(grids):
    grid = grids("living_room")
    body = build_body(1.0, 2)
    sitting = _seated(grid, body, "Amy", 7)
    standing = initial_state(body, grid, np.random.default_rng(5), "Jack", (np.array([1.5, -1.0]), 0.0))
    assert {spec.name for spec in LIBRARY if spec.seated_actor} == {"hand_over", "wave"}
    assert plays_seated(BY_NAME["hand_over"], (sitting, standing))
    assert not plays_seated(BY_NAME["kiss"], (sitting, standing))  # a seated actor gets up to kiss
    assert not plays_seated(BY_NAME["slap"], (sitting, standing))
    lying = type(sitting)(**{**vars(sitting), "seated": type(sitting.seated)(**{**vars(sitting.seated), "kind": "lie"})})
    assert not plays_seated(BY_NAME["hand_over"], (lying, standing))


def test_a_wave_between_two_sitting_is_waved_from_the_seats(grids):
    """'Tom is lying on the bed. Maya ... sits down on the desk chair ... Tom sits up and waves at her.'
    (the lead's apartment p2 on main 0537b7d): both sitting, the wave raised 'the character is still
    sit-ing ...; add a stand order'. Two sitters wave from their seats, however near (here one sofa)."""
    grid = grids("living_room")
    bodies = build_body(1.0, 2), build_body(0.0, 1)
    amy, jack = _seated(grid, bodies[0], "Amy", 7), _seated(grid, bodies[1], "Jack", 3)
    assert plays_seated(BY_NAME["wave"], (amy, jack)) and not plays_seated(BY_NAME["handshake"], (amy, jack))
    text = "one waves at the other"
    tasks = (Task(Order("interact", None, text, "Jack", role="actor", action="wave"), 1, "Amy", None, 30.0),
             Task(Order("interact", None, text, "Amy", role="receiver", action="wave"), 1, "Jack", None, 30.0))
    clips = get_pair_generator("interaction")(tasks, (amy, jack), (0, 0), grid, bodies, np.random.default_rng(2))
    for parts, state in zip(clips, (amy, jack)):
        assert np.abs(concatenate(parts).root_translation - state.root).max() < 0.02
        assert parts[-1].end_state.seated is state.seated
