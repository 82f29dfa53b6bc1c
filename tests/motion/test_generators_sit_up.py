"""Issue 13: "Lena is lying on the bed. ... Lena sits up." sits up on the edge of the same bed.

A ``sit`` order on the bed or sofa the character lies on plays ``lying.sit_up`` (the first half of
getting up: the trunk curls up, the legs swing off the edge to the floor): no standing frame, no walk,
seated on the same place after it, and a later ``stand`` gets up from there. Before this change the
seat generator raised "add a stand order first" (the parser stood her up, walked her round and sat her
down again).
"""
import numpy as np
import pytest

from pipeline.body.kinematics import forward_kinematics
from pipeline.body.model import build_body
from pipeline.errors import MotionError
from pipeline.metrics.fidelity import SIT_THIGH_DEG
from pipeline.motion.generators import Task, get_generator, grid_path, initial_state
from pipeline.motion.pose import rig_for
from pipeline.motion.seat import seat_motion
from pipeline.plot.orders import Order


def _lying(grid, body, seat, seed=3):
    start = initial_state(body, grid, np.random.default_rng(seed), "Lena")
    clips = seat_motion(body, grid, grid.object(seat), "lie", start, 30.0, np.random.default_rng(seed + 1), "Lena lie",
                        walk_path=lambda a, b: grid_path(grid, a, b, "Lena"), seated_start=True)
    return clips[-1][1].end_state


@pytest.mark.parametrize("preset,seat", [("bedroom", "Bed"), ("living_room", "Sofa")])
def test_she_sits_up_on_the_bed_she_lies_on(grids, preset, seat):
    grid = grids(preset)
    body = build_body(1.0, 2)
    lying = _lying(grid, body, seat)
    target = grid.object(seat)
    task = Task(Order("sit", seat.lower()), 1, "Lena", target, 30.0)
    clip = get_generator("seat")(task, lying, grid, body, np.random.default_rng(5))
    assert [segment.generator for segment in clip.segments] == ["seat"] and 1.5 < clip.frames / 30.0 < 4.0
    end = clip.end_state
    assert end.seated is not None and end.seated.kind == "sit" and end.seated.prim_path == lying.seated.prim_path
    # Never up on its feet: the pelvis stays over the bed (its box grown by a hand), never rising above
    # where it lay or sits on the edge by more than the pivot on the buttocks lifts it (the legs and
    # heels kept clear of the mattress: 0.07 m on the preset bed), and on every frame both thighs are
    # bent more than the stage's sitting posture asks (fidelity.SIT_THIGH_DEG: 55 deg from hanging down).
    bounds = np.asarray(target.bounds)
    pelvis = clip.root_translation
    assert np.all((pelvis[:, :2] >= bounds[0, :2] - 0.1) & (pelvis[:, :2] <= bounds[1, :2] + 0.1))
    assert pelvis[:, 2].max() <= max(pelvis[0, 2], pelvis[-1, 2]) + 0.1
    worlds = forward_kinematics(body, clip.joint_rotations, clip.root_translation)
    for side in ("Left", "Right"):
        thigh = worlds[:, body.joint_index(f"{side}Leg"), :3, 3] - worlds[:, body.joint_index(f"{side}UpLeg"), :3, 3]
        bent = np.degrees(np.arccos(np.clip(-thigh[:, 2] / np.linalg.norm(thigh, axis=1), -1.0, 1.0)))
        assert bent.min() > SIT_THIGH_DEG, (side, bent.min())
    # Sitting at the end: trunk upright (head over the pelvis), thighs forward, not lying.
    world = worlds[-1]
    trunk = world[body.joint_index("Head"), :3, 3] - world[body.joint_index("Hips"), :3, 3]
    assert trunk[2] / np.linalg.norm(trunk) > 0.85
    # From there a stand order gets up as from any seat.
    standing_z = float(rig_for(body).standing_hips_z)
    up = get_generator("seat")(Task(Order("stand", seat.lower()), 2, "Lena", target, 30.0), end, grid, body,
                               np.random.default_rng(6))
    assert up.end_state.seated is None and up.root_translation[-1, 2] > standing_z - 0.05


def test_a_sit_on_another_seat_still_needs_a_stand(grids):
    grid = grids("bedroom")
    body = build_body(1.0, 2)
    lying = _lying(grid, body, "Bed")
    task = Task(Order("sit", "chair"), 1, "Lena", grid.object("Chair"), 30.0)
    with pytest.raises(MotionError, match="add a stand order"):
        get_generator("seat")(task, lying, grid, body, np.random.default_rng(5))
