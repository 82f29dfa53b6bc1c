"""Issue 13: a wave carries across a room ('Amy sits on a stool. ... Amy waves at him.': she got up,
walked over to the armchair he sat in and stood pressed against it to wave, the lead's QA p2).

``InteractionSpec.carries_m`` interactions (the wave) between partners in sight of each other, farther
apart than the interaction's own distance but within ``carries_m``, play where both are
(``seated_pair.seen_from_afar``): whoever stands turns to face the other, nobody walks up; a
seated waver waves from the seat (``seated_actor``)."""
import numpy as np
import pytest

from pipeline.body.kinematics import forward_kinematics
from pipeline.body.model import build_body
from pipeline.motion.generators import (Task, entrance_xy, get_pair_generator, grid_path, initial_state, out_of_sight,
                                        standing_state)
from pipeline.motion.interaction_library import BY_NAME
from pipeline.motion.pose import yaw_of
from pipeline.motion.seat import seat_motion
from pipeline.motion.seated_pair import AFAR_SHARE, seen_from_afar
from pipeline.motion.types import concatenate
from pipeline.plot.orders import Order

from bench.scenarios.presets import preset_grid


@pytest.fixture(scope="module")
def grid():
    return preset_grid("living_room")


def _seated(grid, body, name, seed, seat="Sofa"):
    start = initial_state(body, grid, np.random.default_rng(seed), name)
    return seat_motion(body, grid, grid.object(seat), "sit", start, 30.0, np.random.default_rng(seed + 1),
                       f"{name} sit", walk_path=lambda a, b: grid_path(grid, a, b, name))[-1][1].end_state


def _wave(grid, bodies, states):
    text = "one waves at the other"
    tasks = (Task(Order("interact", None, text, "Amy", role="actor", action="wave"), 0, "Jack", None, 30.0),
             Task(Order("interact", None, text, "Jack", role="receiver", action="wave"), 0, "Amy", None, 30.0))
    return get_pair_generator("interaction")(tasks, states, (0, 0), grid, bodies, np.random.default_rng(2))


def _hand_over_shoulder(body, clip) -> float:
    world = forward_kinematics(body, clip.joint_rotations, clip.root_translation)
    return float((world[:, body.joint_index("RightHand"), 2, 3] - world[:, body.joint_index("RightArm"), 2, 3]).max())


@pytest.mark.parametrize("amy_seated", [True, False], ids=("at-her-on-the-sofa", "both-standing"))
def test_a_wave_across_the_room_is_waved_from_where_he_stands(grid, amy_seated):
    bodies = build_body(0.0, 1), build_body(1.0, 2)
    amy = (_seated(grid, bodies[1], "Amy", 7) if amy_seated
           else initial_state(bodies[1], grid, np.random.default_rng(3), "Amy", (np.array([-1.0, 1.0]), 0.0)))
    jack = initial_state(bodies[0], grid, np.random.default_rng(5), "Jack", (np.array([1.5, -1.0]), 0.0))
    apart = float(np.linalg.norm(jack.xy - amy.xy))
    assert AFAR_SHARE * BY_NAME["wave"].distance_m < apart <= BY_NAME["wave"].carries_m
    clips = _wave(grid, bodies, (jack, amy))
    for body, parts, state in zip(bodies, clips, (jack, amy)):
        moved = np.linalg.norm(concatenate(parts).root_translation[:, :2] - state.root[:2], axis=1).max()
        assert moved < 0.15, moved  # turns on the spot (a step), never walks over
    inter = [parts[-1] for parts in clips]
    assert _hand_over_shoulder(bodies[0], inter[0]) >= 0.15 and _hand_over_shoulder(bodies[1], inter[1]) <= 0.0
    # He ends facing her.
    to_her = (amy.xy - inter[0].end_state.xy) / np.linalg.norm(amy.xy - inter[0].end_state.xy)
    assert float(np.asarray(inter[0].end_state.facing) @ to_her) > np.cos(np.radians(20))


def test_a_seated_waver_waves_from_her_seat(grid):
    bodies = build_body(1.0, 2), build_body(0.0, 1)
    amy = _seated(grid, bodies[0], "Amy", 7)
    jack = initial_state(bodies[1], grid, np.random.default_rng(5), "Jack", (np.array([1.5, -1.0]), 0.0))
    text = "one waves at the other"
    tasks = (Task(Order("interact", None, text, "Jack", role="actor", action="wave"), 1, "Amy", None, 30.0),
             Task(Order("interact", None, text, "Amy", role="receiver", action="wave"), 0, "Jack", None, 30.0))
    clips = get_pair_generator("interaction")(tasks, (amy, jack), (0, 0), grid, bodies, np.random.default_rng(2))
    seat = concatenate(clips[0]).root_translation
    assert np.abs(seat - amy.root).max() < 0.02 and clips[0][-1].end_state.seated is amy.seated
    assert _hand_over_shoulder(bodies[0], clips[0][-1]) >= 0.15


def test_only_a_wave_in_sight_and_in_range_is_waved_from_afar(grid):
    body = build_body(0.0, 1)
    at = lambda xy: initial_state(body, grid, np.random.default_rng(1), "X", (np.asarray(xy, dtype=float), 0.0))  # noqa: E731
    wave, hug = BY_NAME["wave"], BY_NAME["hug"]
    far = (at([1.5, -1.0]), at([-1.0, 1.0]))
    assert seen_from_afar(grid, wave, far) and not seen_from_afar(grid, hug, far)
    assert not seen_from_afar(grid, wave, (at([1.5, -1.0]), at([1.5, -0.4])))  # an arm's length away: steps into it


def test_a_wave_at_someone_a_few_steps_off_is_waved_where_both_stand(grid):
    """'Priya waves at Omar from the doorway. Omar waves back.' (stage probe s89 on main 0537b7d): 1.99 m
    and then 1.17 m apart, under 1.5 x the wave's 1.35 m, she walked past him to wave and he walked 1.5 m
    round her to wave back. 1.2 m apart, nobody walks now."""
    bodies = build_body(0.0, 1), build_body(1.0, 2)
    jack = initial_state(bodies[0], grid, np.random.default_rng(5), "Jack", (np.array([1.5, -1.0]), 0.0))
    amy = initial_state(bodies[1], grid, np.random.default_rng(3), "Amy", (np.array([1.5, 0.2]), np.pi))
    assert seen_from_afar(grid, BY_NAME["wave"], (jack, amy))
    clips = _wave(grid, bodies, (jack, amy))
    for parts, state in zip(clips, (jack, amy)):
        moved = np.linalg.norm(concatenate(parts).root_translation[:, :2] - state.root[:2], axis=1).max()
        assert moved < 0.15, moved
    assert _hand_over_shoulder(bodies[0], clips[0][-1]) >= 0.15


def test_one_coming_in_by_the_door_comes_into_the_room_to_wave():
    """'Nora is sitting at a table, reading. Ben comes in, waves at her and sits down opposite her.' (lead's
    review, main a6bcc0c): outside beyond the doorway he was 'where he stands', so he stepped in, walked back
    out and waved from outside, unseen, for 6 s. Now he comes in past the doorway's front and waves from the
    room."""
    grid = preset_grid("cafe")
    bodies = build_body(0.0, 1), build_body(1.0, 2)
    amy = _seated(grid, bodies[1], "Amy", 7, "Chair_04")
    outside, front = entrance_xy(grid, grid.object("Door"))
    jack = standing_state(bodies[0], outside, float(yaw_of(front - outside)))
    assert out_of_sight(grid, jack.xy)[0] and seen_from_afar(grid, BY_NAME["wave"], (jack, amy))
    clips = _wave(grid, bodies, (jack, amy))
    path = concatenate(clips[0]).root_translation[:, :2]
    hidden = out_of_sight(grid, path)
    inside = np.flatnonzero(~hidden)
    assert len(inside) and not hidden[inside[0]:].any()  # once in, he stays in (was: back out again)
    wave = clips[0][-1]
    world = forward_kinematics(bodies[0], wave.joint_rotations, wave.root_translation)
    key = int(np.argmax(world[:, bodies[0].joint_index("RightHand"), 2, 3]))
    assert not out_of_sight(grid, wave.root_translation[key, :2])[0]
    assert np.linalg.norm(wave.root_translation[key, :2] - front) >= 0.5  # in the room, past the doorway's front
    assert _hand_over_shoulder(bodies[0], wave) >= 0.15
