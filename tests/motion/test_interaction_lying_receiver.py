"""Issue 13: one lying on a bed takes a kiss, a cup or a pat on the shoulder where she lies.

"Lena is asleep on the bed. Tom tiptoes in, kisses her on the forehead and leaves." stood Lena up for the kiss
(the parser added a stand; ``plays_seated`` was for a sitting receiver only, and the pair generator raised "add
a stand order" without it). Now the standing actor walks to the bedside, faces her head (not her hips, the
lying body's root) and bends over her: the hand-over and the pat close their contacts, the kiss comes down to
her face.
"""
import numpy as np
import pytest

from pipeline.body.kinematics import forward_kinematics
from pipeline.body.model import build_body
from pipeline.body.skinning import skin
from pipeline.motion.generators import Task, get_pair_generator, grid_path, initial_state
from pipeline.motion.interaction import mouth_points
from pipeline.motion.seat import seat_motion
from pipeline.motion.types import concatenate
from pipeline.plot.orders import Order


def _lie(grid, body):
    start = initial_state(body, grid, np.random.default_rng(7), "Lena")
    return seat_motion(body, grid, grid.object("Bed"), "lie", start, 30.0, np.random.default_rng(8), "Lena lie",
                       walk_path=lambda a, b: grid_path(grid, a, b, "Lena"))[-1][1].end_state


@pytest.mark.parametrize("action,text", [("kiss", "one person kisses the other on the forehead"),
                                         ("hand_over", "one hands the other a cup"),
                                         ("pat_shoulder", "one pats the other on the shoulder")])
def test_one_lying_on_the_bed_is_reached_where_she_lies(grids, action, text):
    grid = grids("bedroom")
    bodies = build_body(0.0, 1), build_body(1.0, 2)
    lena = _lie(grid, bodies[1])
    tom = initial_state(bodies[0], grid, np.random.default_rng(5), "Tom", (np.array([-1.5, -1.0]), 0.0))
    tasks = (Task(Order("interact", None, text, "Lena", role="actor", action=action), 0, "Tom", None, 30.0),
             Task(Order("interact", None, text, "Tom", role="receiver", action=action), 1, "Lena", None, 30.0))
    clips = get_pair_generator("interaction")(tasks, (tom, lena), (0, 40), grid, bodies, np.random.default_rng(2))
    inter = [parts[-1] for parts in clips]
    # she lies still the whole time and is still lying after it
    root = concatenate(clips[1]).root_translation
    assert np.abs(root - lena.root).max() < 0.02
    assert inter[1].end_state.seated is lena.seated and inter[1].end_state.seated.kind == "lie"
    key = inter[0].checks[0]["frame"]
    world = [forward_kinematics(b, c.joint_rotations, c.root_translation) for b, c in zip(bodies, inter)]
    head = world[1][key, bodies[1].joint_index("Head"), :3, 3]
    if action == "kiss":
        # his lips come down to her face: within a head's breadth of her head joint (before: 'add a stand order')
        lips = mouth_points(bodies[0], skin(bodies[0], world[0], "markers"))[key]
        assert np.linalg.norm(lips - head) <= 0.25
    else:
        assert inter[0].checks[0]["contact_error_m"] <= 0.03
    # he stands by the bed, not on it, and bends towards her head (not her hips, the lying body's root)
    stand = inter[0].root_translation[0, :2]
    assert grid.walkable.is_walkable(stand[None])[0]
    his_head = world[0][key, bodies[0].joint_index("Head"), :2, 3]
    assert np.linalg.norm(head[:2] - his_head) <= np.linalg.norm(head[:2] - stand) - 0.4
