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
from pipeline.metrics.report import character_metrics
from pipeline.motion.module import animate_cast
from pipeline.motion.generators import standing_state
from pipeline.motion.pose import rig_for
from pipeline.motion.seat import seat_plan, sit_down
from pipeline.plot.orders import Order
from pipeline.scene.affordance import estimate_affordance
from pipeline.scene.procedural import FLOOR, WOOD, box
from pipeline.scene.room import Room, SceneObject
from pipeline.seeding import seeded_rng
from tests.scenes.conftest import room_grid


def _chair(name, cx, cy, back):
    """Return a dining chair of boxes centred at (``cx``, ``cy``) m: a 0.44 m seat (top 0.475 m), four
    legs and a backrest on its ``back`` (+1: +y, -1: -y) side, so it faces -``back`` y."""
    chair = [box((cx - 0.22, cy - 0.22, 0.425), (cx + 0.22, cy + 0.22, 0.475), WOOD),
             box((cx - 0.22, cy + back * 0.2 - 0.02, 0.475), (cx + 0.22, cy + back * 0.2 + 0.02, 0.925), WOOD)] + [
        box((cx + sx * 0.19 - 0.02, cy + sy * 0.19 - 0.02, 0.0), (cx + sx * 0.19 + 0.02, cy + sy * 0.19 + 0.02, 0.43),
            WOOD) for sx in (-1, 1) for sy in (-1, 1)]
    seat = SceneObject(name, "chair", chair, np.eye(4))
    seat.affordance = estimate_affordance(seat)
    return seat


def _pushed_in_room(free_chair=False):
    """A 4 x 3 m room (z up, metres): a 1.2 x 0.8 m dining table (top 0.71-0.75 m) and a chair of
    boxes (seat top 0.475 m, backrest on its +y side) 0.28 m from the table's middle line, its seat
    0.15 m under the top, and a box stool 0.03 m behind it (a hand-built flat's Chair_1 once bar
    stools were pulled out behind it). ``free_chair``: also Chair_2 across the table, pulled out
    (its front edge 0.48 m from the table's), facing it."""
    table = [box((-0.6, -0.4, 0.71), (0.6, 0.4, 0.75), WOOD)] + [
        box((x, y, 0.0), (x + 0.05, y + 0.05, 0.71), WOOD) for x in (-0.6, 0.55) for y in (-0.4, 0.35)]
    cx, cy = -0.3, 0.28
    stool = [box((cx - 0.18, cy + 0.25, 0.0), (cx + 0.18, cy + 0.61, 0.7), WOOD)]
    objects = [SceneObject("Floor", "floor", [box((-2, -1.5, -0.05), (2, 1.5, 0.0), FLOOR)], np.eye(4)),
               SceneObject("DiningTable", "dining_table", table, np.eye(4)), _chair("Chair_1", cx, cy, 1),
               SceneObject("Block", "cabinet", stool, np.eye(4))]
    if free_chair:
        objects.append(_chair("Chair_2", 0.3, -1.1, -1))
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


def test_a_sit_on_a_chair_that_cannot_be_used_takes_the_other_free_chair():
    """'Amy sits on the chair' given Chair_1 (pushed in, cannot be sat on, above) with Chair_2 free
    across the table: she sits on Chair_2 (sit success 1.0, body out of the table) and the clip
    carries a repair naming Chair_1 and why; the build does not stop with exit 2."""
    grid = room_grid(_pushed_in_room(free_chair=True))
    body = build_body(1.0, 2)
    chair_1, chair_2 = grid.object("Chair_1"), grid.object("Chair_2")
    orders = {"Amy": [(Order("start", pose="stand"), None), (Order("sit", target="chair"), chair_1)]}
    results = animate_cast(orders, {"Amy": body}, grid, 30.0, lambda name, index: seeded_rng(5, "motion", name, index),
                           {"Amy": (np.array([-1.3, 0.9]), 0.0)})
    motion = results["Amy"][0]
    seats = [check for check in motion.checks if check["kind"] == "seat"]
    repairs = [check["repair"] for check in motion.checks if check["kind"] == "repair"]
    assert [check["prim_path"] for check in seats] == [chair_2.prim_path]
    assert len(repairs) == 1 and chair_1.prim_path in repairs[0] and "DiningTable" in repairs[0], repairs
    metrics = character_metrics(motion, body, grid)
    assert metrics["sit_success"] == 1.0 and metrics["HSP"] < 0.05, metrics


def test_no_usable_chair_is_one_line_naming_every_chair_tried():
    """With Chair_1 the only chair, the sit still stops with a one-line error naming it and the table."""
    grid = room_grid(_pushed_in_room())
    orders = {"Amy": [(Order("start", pose="stand"), None), (Order("sit", target="chair"), grid.object("Chair_1"))]}
    with pytest.raises(MotionError) as caught:
        animate_cast(orders, {"Amy": build_body(1.0, 2)}, grid, 30.0,
                     lambda name, index: seeded_rng(5, "motion", name, index), {"Amy": (np.array([-1.3, 0.9]), 0.0)})
    message = str(caught.value)
    assert "\n" not in message and "Chair_1" in message and "DiningTable" in message, message


def test_a_walk_to_a_chair_that_cannot_be_used_goes_straight_to_the_chair_sat_on():
    """'Amy walks to the chair and sits down' given Chair_1 (pushed in, cannot be sat on) and Chair_2
    free across the table: the walk ends by Chair_2, the one she sits on (it went to Chair_1's near
    spots first, then round the table: a viewer saw her go to the wrong chair), the sit sits down
    where the walk ended, and the one repair names both chairs."""
    grid = room_grid(_pushed_in_room(free_chair=True))
    body = build_body(1.0, 2)
    chair_1, chair_2 = grid.object("Chair_1"), grid.object("Chair_2")
    orders = {"Amy": [(Order("start", pose="stand"), None), (Order("walk", target="chair"), chair_1),
                      (Order("sit", target="chair"), chair_1)]}
    motion, frames = animate_cast(orders, {"Amy": body}, grid, 30.0,
                                  lambda name, index: seeded_rng(5, "motion", name, index),
                                  {"Amy": (np.array([-1.3, 0.9]), 0.0)})["Amy"]
    roots = motion.root_translation[:, :2]
    walk_end = roots[frames[1][1] - 1]
    centres = {chair.prim_path: np.asarray(chair.bounds)[:, :2].mean(axis=0) for chair in (chair_1, chair_2)}
    assert np.linalg.norm(walk_end - centres[chair_2.prim_path]) < 0.8, f"the walk ends at {walk_end}"
    sit = roots[frames[2][0]:frames[2][1]]
    assert np.linalg.norm(np.diff(sit, axis=0), axis=1).sum() < 0.5, "the sit walks on after the walk"
    assert [check["prim_path"] for check in motion.checks if check["kind"] == "seat"] == [chair_2.prim_path]
    repairs = [check["repair"] for check in motion.checks if check["kind"] == "repair"]
    assert len(repairs) == 1 and chair_1.prim_path in repairs[0] and chair_2.prim_path in repairs[0], repairs
    assert character_metrics(motion, body, grid)["sit_success"] == 1.0
