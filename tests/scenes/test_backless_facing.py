"""Seats without a backrest and beds face where a person on them would: the table a bench is tucked
under, the counter a stool stands at, away from the wall a bed stands by — wherever the origin is."""
import numpy as np

from pipeline.scene.affordance import estimate_affordance, surroundings
from pipeline.scene.arrange import FREE_M, pull_out_tucked_seats
from pipeline.scene.procedural import FLOOR, WALL, WOOD, box
from pipeline.scene.room import Room, SceneObject


def _room(shift):
    """A 6 x 4 m room whose floor starts at ``shift`` (2,) metres: the old rule turned seats to the origin."""
    x0, y0 = shift

    def part(low, high, material=WOOD):
        return box((x0 + low[0], y0 + low[1], low[2]), (x0 + high[0], y0 + high[1], high[2]), material)

    objects = [
        SceneObject("Floor", "floor", [part((0, 0, -0.05), (6, 4, 0), FLOOR)], np.eye(4)),
        SceneObject("Wall_W", "wall", [part((-0.1, 0, 0), (0, 4, 2.5), WALL)], np.eye(4)),
        SceneObject("Wall_S", "wall", [part((0, -0.1, 0), (6, 0, 2.5), WALL)], np.eye(4)),
        # A double bed with its long side 0.3 m from the west wall, its head at the south wall.
        SceneObject("Bed", "bed", [part((0.3, 0, 0), (1.7, 2.0, 0.5)), part((0.3, 0, 0), (1.7, 0.08, 1.0))], np.eye(4)),
        # A dining table with a bench tucked under its south side (the bench is south of the table).
        SceneObject("Table", "dining_table", [part((3.0, 2.5, 0.71), (4.6, 3.3, 0.75)),
                                              part((3.0, 2.5, 0), (3.05, 2.55, 0.71)),
                                              part((4.55, 2.5, 0), (4.6, 2.55, 0.71))], np.eye(4)),
        SceneObject("Bench", "bench", [part((3.1, 2.3, 0.42), (4.5, 2.65, 0.46)), part((3.15, 2.35, 0), (3.2, 2.6, 0.42)),
                                       part((4.4, 2.35, 0), (4.45, 2.6, 0.42))], np.eye(4)),
        # A bar stool standing 0.15 m west of a kitchen counter.
        SceneObject("Counter", "kitchen_counter", [part((5.4, 0.5, 0), (6.0, 2.0, 0.9))], np.eye(4)),
        SceneObject("Stool", "bar_stool", [part((4.9, 1.0, 0.64), (5.25, 1.35, 0.68)),
                                           part((5.05, 1.15, 0), (5.1, 1.2, 0.64))], np.eye(4)),
    ]
    bounds = np.array([[x0, y0, 0.0], [x0 + 6, y0 + 4, 2.5]])
    around = surroundings(objects, bounds)
    for obj in objects:
        obj.affordance = estimate_affordance(obj, around)
    return Room("backless", objects, [], bounds)


def test_backless_seats_and_beds_face_the_room_not_the_origin():
    # The same room with the origin at its south-west corner, at its north-east corner, and in its middle.
    for shift in ((0.0, 0.0), (-6.0, -4.0), (-3.0, -2.0)):
        facing = {obj.name: np.round(obj.affordance.facing[:2], 3) for obj in _room(shift).objects if obj.affordance}
        assert facing["Bed"].tolist() == [1.0, 0.0], shift  # away from the wall 0.3 m beside it
        assert facing["Bench"].tolist() == [0.0, 1.0], shift  # the table it is tucked under
        assert facing["Stool"].tolist() == [1.0, 0.0], shift  # the counter


def test_a_bench_tucked_under_a_table_is_pulled_out_to_face_it():
    room = _room((0.0, 0.0))
    pulls, notes = pull_out_tucked_seats(room)
    bench = next(pull for pull in pulls if pull.name == "Bench")
    assert bench.offset[0] == 0.0 and bench.offset[1] < 0.0  # straight back, away from the table
    front = np.asarray(next(o for o in room.objects if o.name == "Bench").affordance.surface)[:, 1].max()
    assert 2.5 - front >= FREE_M - 1e-6  # room to stand before it and sit down
