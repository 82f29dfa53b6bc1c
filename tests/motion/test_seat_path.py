"""The way down onto a seat keeps the body out of the furniture (issue 15): a dining chair left
pushed in under a table (something stands right behind it: it cannot be pulled out) is not sat on
with the chest and arms through the table top; the order is refused naming the seat and the table."""
import numpy as np
import pytest

from pipeline.body.kinematics import forward_kinematics
from pipeline.body.markers import FOOT_MARKER_INDICES
from pipeline.body.model import build_body
from pipeline.body.skinning import skin
from pipeline.errors import MotionError
from pipeline.motion.generators import standing_state
from pipeline.motion.pose import rig_for
from pipeline.motion.seat import seat_plan, sit_down
from pipeline.scene.affordance import estimate_affordance
from pipeline.scene.procedural import FLOOR, WOOD, box
from pipeline.scene.room import Room, SceneObject
from tests.scenes.conftest import room_grid


def _pushed_in_room():
    """A 4 x 3 m room (z up, metres): a 1.2 x 0.8 m dining table (top 0.71-0.75 m) and a chair of
    boxes (seat top 0.475 m, backrest on its +y side) 0.28 m from the table's middle line, its seat
    0.15 m under the top, and a box stool 0.03 m behind it (a hand-built flat's Chair_1 once bar
    stools were pulled out behind it)."""
    table = [box((-0.6, -0.4, 0.71), (0.6, 0.4, 0.75), WOOD)] + [
        box((x, y, 0.0), (x + 0.05, y + 0.05, 0.71), WOOD) for x in (-0.6, 0.55) for y in (-0.4, 0.35)]
    cx, cy = -0.3, 0.28
    chair = [box((cx - 0.22, cy - 0.22, 0.425), (cx + 0.22, cy + 0.22, 0.475), WOOD),
             box((cx - 0.22, cy + 0.18, 0.475), (cx + 0.22, cy + 0.22, 0.925), WOOD)] + [
        box((cx + sx * 0.19 - 0.02, cy + sy * 0.19 - 0.02, 0.0), (cx + sx * 0.19 + 0.02, cy + sy * 0.19 + 0.02, 0.43),
            WOOD) for sx in (-1, 1) for sy in (-1, 1)]
    stool = [box((cx - 0.18, cy + 0.25, 0.0), (cx + 0.18, cy + 0.61, 0.7), WOOD)]
    seat = SceneObject("Chair_1", "chair", chair, np.eye(4))
    seat.affordance = estimate_affordance(seat)
    objects = [SceneObject("Floor", "floor", [box((-2, -1.5, -0.05), (2, 1.5, 0.0), FLOOR)], np.eye(4)),
               SceneObject("DiningTable", "dining_table", table, np.eye(4)), seat,
               SceneObject("Block", "cabinet", stool, np.eye(4))]
    return Room("pushed_in", objects, [], np.array([[-2.0, -1.5, 0.0], [2.0, 1.5, 2.5]]))


def test_a_chair_pushed_in_under_a_table_is_not_sat_on_through_it():
    grid = room_grid(_pushed_in_room())
    body = build_body(1.0, 2)
    chair = grid.object("Chair_1")
    start = standing_state(body, np.array([-1.3, 0.9]), 0.0)
    try:
        plan = seat_plan(body, grid, chair, "sit", start, np.random.default_rng(0), "Amy order 1 (sit)")
    except MotionError as error:
        assert "Chair_1" in str(error) and "DiningTable" in str(error), str(error)
        return
    rig = rig_for(body)
    rotations, root = sit_down(rig, grid, plan["layout"], plan["nominal"], 10.0, plan["height"])
    markers = skin(body, forward_kinematics(body, rotations, root), "markers")
    inside = grid.sdf.inside(markers.reshape(-1, 3)).reshape(markers.shape[:2]).sum(axis=1)
    assert inside.max() <= inside[-1] + 2, f"sitting down puts {inside.max()} markers in the scene"


def _sofa_and_low_table_room():
    """A 4 x 3 m room: a 2 m sofa of boxes (seat top 0.42 m, front edge y = 0, facing +y) and a solid
    0.4 m coffee table 0.3 m before the left half of its front (a hand-built lounge's sofa and table)."""
    sofa = [box((-1.0, -0.9, 0.0), (1.0, 0.0, 0.42), WOOD), box((-1.0, -0.9, 0.42), (1.0, -0.7, 0.85), WOOD)]
    table = [box((-1.0, 0.3, 0.0), (0.0, 0.85, 0.4), WOOD)]
    seat = SceneObject("Sofa", "sofa", sofa, np.eye(4))
    seat.affordance = estimate_affordance(seat)
    objects = [SceneObject("Floor", "floor", [box((-2, -1.5, -0.05), (2, 1.5, 0.0), FLOOR)], np.eye(4)), seat,
               SceneObject("CoffeeTable", "coffee_table", table, np.eye(4))]
    return Room("lounge", objects, [], np.array([[-2.0, -1.5, 0.0], [2.0, 1.5, 2.5]]))


@pytest.mark.parametrize("draw", range(4))
def test_one_sitting_at_the_start_keeps_the_feet_out_of_a_coffee_table(draw):
    """'Sam is sitting on the sofa' (seated from the first frame, no way down shown) with a coffee
    table 0.3 m before half of it: wherever the place along the sofa is drawn, the planted feet's
    markers are out of the table (the lounge: a toe in it for 27 s)."""
    grid = room_grid(_sofa_and_low_table_room())
    body = build_body(0.0, 0)
    start = standing_state(body, np.array([1.5, 1.0]), 0.0)
    plan = seat_plan(body, grid, grid.object("Sofa"), "sit", start, np.random.default_rng(draw), "Sam order 0 (start)",
                     seated_start=True)
    rig = rig_for(body)
    layout = plan["layout"]
    rotations, root = sit_down(rig, grid, layout, plan["nominal"], 10.0)
    markers = skin(body, forward_kinematics(body, rotations[-1:], root[-1:]), "markers")[0]
    assert not grid.sdf.inside(markers[list(FOOT_MARKER_INDICES)]).any(), f"feet in the table at {layout['seat_xy']}"
