"""One who steps aside for a walker side-steps, keeping the way it faces (issue 13 s10, motion item 2):
it turned to the spot, walked there and turned back (0.4-0.7 m aside took 4.3-5.7 s and 10 steps);
people step aside in a few side steps, the feet opening and closing, never crossing."""
import numpy as np
import pytest

from pipeline.augment.feet import plant_feet
from pipeline.body.model import build_body
from pipeline.metrics.physical import foot_thresholds, skate_contact
from pipeline.motion.generators import standing_state, step_to
from pipeline.motion.pose import yaw_of
from pipeline.motion.types import Motion
from pipeline.scene.procedural import FLOOR, box
from pipeline.scene.room import Room, SceneObject
from tests.scenes.conftest import room_grid


@pytest.fixture(scope="module")
def floor():
    """A bare 4 x 4 m floor (z up, metres)."""
    return room_grid(Room("bare", [SceneObject("Floor", "floor", [box((-2, -2, -0.05), (2, 2, 0.0), FLOOR)],
                                               np.eye(4))], [], np.array([[-2.0, -2.0, 0.0], [2.0, 2.0, 2.5]])))


@pytest.mark.parametrize("aside_m", [0.5, -0.8])
def test_a_step_aside_keeps_the_facing_and_the_feet_apart(floor, aside_m):
    """step_to(keep_facing=True) 0.5 m to the left / 0.8 m to the right of a body facing -y: the pelvis
    faces within 10 deg of -y throughout, its clip (still tail included) ends within 3.5 s (turning
    there and back took 4.7 / 5.1 s; now 2.7 / 3.4 s), the feet never come within 8 cm of crossing (ankles along the body's left axis), it ends
    on the spot, and the feet layer leaves skate p99 <= 2 cm/s."""
    body = build_body(1.0, 2)
    start = standing_state(body, np.zeros(2), 0.0)  # facing -y; its left is +x
    goal = np.array([aside_m, 0.0])
    motion = step_to(body, floor, start, goal, 0.0, 30.0, np.random.default_rng(3), "Amy order 1 (aside)",
                     keep_facing=True)
    world = motion.world(body)
    hips = world[:, body.joint_index("mixamorig:LeftUpLeg"), :2, 3] - world[:, body.joint_index("mixamorig:RightUpLeg"), :2, 3]
    assert np.degrees(np.abs(np.arctan2(hips[:, 1], hips[:, 0]))).max() < 10.0
    assert motion.frames / motion.fps <= 3.5, motion.frames
    ankles = [world[:, body.joint_index(f"mixamorig:{side}Foot"), 0, 3] for side in ("Left", "Right")]
    assert (ankles[0] - ankles[1]).min() >= 0.08
    assert np.linalg.norm(motion.end_state.xy - goal) < 0.03
    assert abs(float(yaw_of(motion.end_state.facing))) < np.radians(3)
    planted = Motion(fps=motion.fps, root_translation=motion.root_translation,
                     joint_rotations=plant_feet(body, motion.joint_rotations, motion.root_translation)[0])
    speed, contact = skate_contact(planted.markers(body), foot_thresholds(body), motion.fps)
    assert np.percentile(speed[contact], 99) <= 2.0


def test_a_step_aside_backwards_still_turns(floor):
    """A move behind the body is not side-stepped backwards: it turns and walks (keep_facing only
    covers moves within 135 deg of the facing)."""
    body = build_body(1.0, 2)
    start = standing_state(body, np.zeros(2), 0.0)
    motion = step_to(body, floor, start, np.array([0.0, 0.6]), 0.0, 30.0, np.random.default_rng(3),
                     "Amy order 1 (aside)", keep_facing=True)
    world = motion.world(body)
    hips = world[:, body.joint_index("mixamorig:LeftUpLeg"), :2, 3] - world[:, body.joint_index("mixamorig:RightUpLeg"), :2, 3]
    assert np.degrees(np.abs(np.arctan2(hips[:, 1], hips[:, 0]))).max() > 90.0
