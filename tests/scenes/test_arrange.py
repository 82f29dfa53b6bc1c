"""Seats pushed in are pulled out as far as sitting down there needs: past a table top, or clear of
a counter's cabinet front (no room under it for the feet)."""
import dataclasses

import numpy as np
import pytest

from pipeline.scene import furniture
from pipeline.scene.affordance import estimate_affordance
from pipeline.scene.arrange import AISLE_M, DOOR_CLEAR_M, FEET_FREE_M, FREE_M, ROOMY_FREE_M, pull_out_tucked_seats
from pipeline.scene.procedural import FLOOR, WALL, WOOD, box
from pipeline.scene.room import Room, SceneObject, pose_matrix

pytestmark = pytest.mark.skipif(not furniture.library_available(), reason="sweethome3d-furniture is not installed")


#: Where the blocker's front face stands (y, m); the room lies at lower y.
FRONT = 0.5


def _room(blocker_parts, item="stool2", wall=False):
    """A 4 x 4 m room: ``blocker_parts`` (given with the front face at y = 0, moved to ``FRONT``) and a
    seat of the catalog ``item`` facing +y with its front 0.1 m short of it; a wall 0.7 m behind it if ``wall``."""
    size = furniture.catalog_item(item).size_m
    for part in blocker_parts:
        part.vertices = part.vertices + np.array([0.0, FRONT, 0.0])
    seat = SceneObject("Seat", "stool" if item.startswith("stool") else "chair", furniture.load_item(item, size),
                       pose_matrix(0.0, FRONT - 0.1 - size[1] / 2, 180.0))
    # A stool has no front of its own: it faces the blocker it is pushed in at, as at a counter.
    seat.affordance = dataclasses.replace(estimate_affordance(seat), facing=np.array([0.0, 1.0, 0.0]))
    objects = [SceneObject("Floor", "floor", [box((-2, -2, -0.05), (2, 2, 0.0), FLOOR)], np.eye(4)),
               SceneObject("Blocker", "counter", blocker_parts, np.eye(4)), seat]
    if wall:
        objects.append(SceneObject("Wall_1", "wall", [box((-2, FRONT + 0.7, 0.0), (2, FRONT + 0.8, 2.5), WALL)],
                                   np.eye(4)))
    return Room("arrange", objects, [], np.array([[-2.0, -2.0, 0.0], [2.0, 2.0, 2.5]]))


def _free_before(room):
    seat = room.object("Seat")
    edge = float(np.asarray(seat.affordance.surface)[:, 1].max())
    return FRONT - edge


def test_a_stool_at_a_cabinet_front_is_pulled_clear_for_the_feet():
    # A counter: a cabinet down to the floor under a top overhanging it by 0.15 m.
    room = _room([box((-0.8, 0.15, 0.0), (0.8, 0.7, 0.86), WOOD), box((-0.8, 0.0, 0.86), (0.8, 0.7, 0.9), WOOD)])
    pulls, notes = pull_out_tucked_seats(room)
    assert [p.name for p in pulls] == ["Seat"], notes
    # Nothing, the top's edge included, stands within FEET_FREE_M before the seat's edge (was FREE_M:
    # the standing body's place between the stool and the counter, off the walkable floor).
    assert _free_before(room) == pytest.approx(FEET_FREE_M, abs=0.03)


@pytest.mark.parametrize("item", ["stool2", "chair"])
def test_a_seat_under_a_table_top_is_pulled_past_it_only(item):
    # A table: top 0.72-0.75 m on corner legs, a low stretcher between them (no cabinet front).
    legs = [box((x, y, 0.0), (x + 0.05, y + 0.05, 0.72), WOOD) for x in (-0.8, 0.75) for y in (0.0, 0.65)]
    stretcher = box((-0.8, 0.3, 0.1), (0.8, 0.33, 0.16), WOOD)
    room = _room([box((-0.8, 0.0, 0.72), (0.8, 0.7, 0.75), WOOD), *legs, stretcher], item)
    pulls, _ = pull_out_tucked_seats(room)
    assert [p.name for p in pulls] == ["Seat"]
    # The floor behind is open: room to step in from the side and turn, not only the least.
    assert _free_before(room) == pytest.approx(ROOMY_FREE_M, abs=0.03)


def test_a_desk_against_a_wall_is_no_cabinet():
    # A desk top 0.7 m deep against a wall: the wall behind its knee room is not a cabinet front.
    room = _room([box((-0.6, 0.0, 0.72), (0.6, 0.7, 0.75), WOOD),
                  *[box((x, 0.0, 0.0), (x + 0.05, 0.7, 0.72), WOOD) for x in (-0.6, 0.55)]], "chair", wall=True)
    pull_out_tucked_seats(room)
    assert _free_before(room) == pytest.approx(ROOMY_FREE_M, abs=0.03)


@pytest.mark.parametrize("facing", [(1.0, 0.0), (0.0, -1.0)])
def test_a_stool_faces_the_counter_it_stands_at(facing):
    """A square stool's shape gives no front: measured facing sideways or away from the counter
    (corpus 106: towards its neighbour, away from the island), it is turned to the counter first."""
    room = _room([box((-0.8, 0.15, 0.0), (0.8, 0.7, 0.86), WOOD), box((-0.8, 0.0, 0.86), (0.8, 0.7, 0.9), WOOD)])
    seat = room.object("Seat")
    seat.affordance = dataclasses.replace(seat.affordance, facing=np.array([*facing, 0.0]))
    pull_out_tucked_seats(room)
    assert np.allclose(seat.affordance.facing, [0.0, 1.0, 0.0])
    assert _free_before(room) == pytest.approx(FEET_FREE_M, abs=0.03)


def _table_room(door_gap=None):
    legs = [box((x, y, 0.0), (x + 0.05, y + 0.05, 0.72), WOOD) for x in (-0.8, 0.75) for y in (0.0, 0.65)]
    room = _room([box((-0.8, 0.0, 0.72), (0.8, 0.7, 0.75), WOOD), *legs], "chair")
    if door_gap is not None:
        back = float(room.object("Seat").world_bounds()[0, 1])
        leaf = box((-0.45, back - door_gap - 0.04, 0.0), (0.45, back - door_gap, 2.05), WOOD)
        room.objects.append(SceneObject("FrontDoor", "front_door", [leaf], np.eye(4)))
    return room


def test_a_chair_is_not_pulled_out_into_a_doorway():
    """A dining chair pushed in with the front door behind it (a hand-built flat: the chair was pulled
    0.67 m, into the way in, 0.13 m from the leaf): it moves only as far as the door's way through
    allows, and the note says why it stays pushed in."""
    assert [p.name for p in pull_out_tucked_seats(_table_room())[0]] == ["Seat"]
    far = _table_room(door_gap=DOOR_CLEAR_M + 0.4)
    assert [p.name for p in pull_out_tucked_seats(far)[0]] == ["Seat"]
    room = _table_room(door_gap=0.5)
    pulls, notes = pull_out_tucked_seats(room)
    assert pulls == [] and "doorway" in notes[0], notes


def test_a_pull_keeps_a_way_past_behind_the_chair_when_it_can():
    """A wall behind the chair leaves room for the least pull and a 0.6 m aisle, not for the roomier
    pull and the aisle (corpus 135/141: chairs pulled against a wall closed the only way to the next
    seat, or a desk chair left a 0.3 m slot to step into): the seat gets the least room, the aisle stays."""
    room = _table_room()
    seat = room.object("Seat")
    back = float(seat.world_bounds()[0, 1])
    gap = (FREE_M - _free_before(room)) + AISLE_M + 0.05
    room.objects.append(SceneObject("Wall_1", "wall", [box((-2, back - gap - 0.1, 0.0), (2, back - gap, 2.5), WALL)],
                                    np.eye(4)))
    assert [p.name for p in pull_out_tucked_seats(room)[0]] == ["Seat"]
    assert _free_before(room) == pytest.approx(FREE_M, abs=0.03)
    assert float(seat.world_bounds()[0, 1]) - (back - gap) >= AISLE_M - 0.01
