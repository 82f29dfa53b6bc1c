"""The three failures of issue 15, reproduced on generated scenes of the same kind, and fixed.

- a walk to a door whose 4 cm leaf sits inside a 10 cm wall;
- sitting on chairs pushed in under a dining table;
- "sits down on the sofa" in a scene whose sofa is labelled ``couch``.
"""
import numpy as np
import pytest

from pipeline.body.kinematics import forward_kinematics
from pipeline.body.markers import FOOT_MARKER_INDICES
from pipeline.body.skinning import skin
from pipeline.errors import MotionError
from pipeline.metrics.report import pelvis_positions, seat_check
from pipeline.motion.generators import Task, locomotion, standing_state
from pipeline.motion.seat import approach_point, seat_layout, seat_motion
from pipeline.plot.orders import Order
from pipeline.scene.arrange import pull_out_tucked_seats
from pipeline.scene.importers import load_scene_file
from pipeline.scene.routes import sample_route_point
from pipeline.scene.targets import box_distance, reachable_cells, walk_target
from pipeline.scene.vocabulary import canonical_class

from .conftest import room_grid

DINING_SEED = 1  # usda, Z-up metres: living room + dining room, four chairs pushed in


def _door(grid):
    return next(o for o in grid.objects if canonical_class(o.label) == "door")


def _centre_start(grid):
    cells = np.argwhere(grid.walkable.walkable)
    return grid.walkable.cell_to_world(cells[len(cells) // 2][None])[0]


@pytest.mark.parametrize("seed", [0, DINING_SEED])
def test_door_in_a_wall_plane_is_reached_from_the_room_side(corpus, seed):
    _, _, room = corpus(seed)
    grid = room_grid(room)
    door = _door(grid)
    # The door is a thin leaf inside the wall: its box, grown about its centre (upstream), reaches
    # the walkable band only once it is grown several times, by then far along the wall too.
    assert door.bounds[1, 1] - door.bounds[0, 1] < 0.12
    upstream = [sample_route_point(grid.walkable, np.random.default_rng(k), door.bounds, door.bounds)
                for k in range(12)]
    assert max(box_distance(np.array(upstream), door.bounds)) > 0.5
    start = _centre_start(grid)
    for draw in range(5):
        target = walk_target(grid.walkable, door.bounds, start, np.random.default_rng(draw), door.prim_path)
        assert target.repair is None and target.gap_m < 0.5
        # In front of the leaf (within its width), on the room side (the door is in the south wall).
        assert door.bounds[0, 0] - 0.3 <= target.xy[0] <= door.bounds[1, 0] + 0.3
        assert target.xy[1] > door.bounds[1, 1]


def test_walk_to_the_door_through_the_generator(corpus, body):
    _, _, room = corpus(DINING_SEED)
    grid = room_grid(room)
    door = _door(grid)
    start = standing_state(body, _centre_start(grid), 0.0)
    motion = locomotion(Task(Order("walk", door.label), 0, "Amy", door, 30.0), start, grid, body,
                        np.random.default_rng(3))
    target = [c for c in motion.checks if c["kind"] == "target"][0]
    assert target["gap_m"] < 0.7 and target["repair"] is None
    end = motion.end_state.xy
    assert box_distance(end[None], door.bounds)[0] < 0.8
    # In front of the leaf, on the room side.
    assert door.bounds[0, 0] - 0.3 <= end[0] <= door.bounds[1, 0] + 0.3 and end[1] > door.bounds[1, 1]


def test_far_only_target_is_walked_to_and_reported_as_a_repair(corpus):
    _, _, room = corpus(DINING_SEED)
    grid = room_grid(room)
    far = np.array([[20.0, 20.0, 0.0], [21.0, 21.0, 1.0]])
    target = walk_target(grid.walkable, far, _centre_start(grid), np.random.default_rng(0), "/Shot/Scene/Far")
    assert target.repair is not None and "/Shot/Scene/Far" in target.repair
    assert grid.walkable.is_walkable(target.xy[None])[0]


def test_reachable_cells_stay_in_the_start_region(corpus):
    _, _, room = corpus(DINING_SEED)
    grid = room_grid(room)
    reachable = reachable_cells(grid.walkable, _centre_start(grid))
    assert reachable.sum() <= grid.walkable.walkable.sum() and reachable.any()


def test_chairs_pushed_under_a_table_are_pulled_out_and_sat_on(corpus, body):
    path, scene, _ = corpus(DINING_SEED)
    tucked = set(scene.facts["tucked"])
    assert len(tucked) >= 2
    room = load_scene_file(path)  # fresh: pulling out changes the room
    pushed_in = room_grid(load_scene_file(path))
    chair = next(o for o in pushed_in.objects if o.name in tucked)
    layout = seat_layout(chair, pushed_in, "sit", np.random.default_rng(0))
    # Pushed in, the chair's stand spot is under the table: no approach at all.
    with pytest.raises(MotionError, match="no free approach"):
        approach_point(pushed_in, layout, np.random.default_rng(0), "Amy order 1 (sit)", _centre_start(pushed_in),
                       chair.prim_path)
    pulls, notes = pull_out_tucked_seats(room)
    assert {p.name for p in pulls} == tucked and len(notes) == len(tucked)
    grid = room_grid(room)
    start = standing_state(body, _centre_start(grid), 0.0)
    table = next(o for o in grid.objects if canonical_class(o.label) == "table")
    for name in sorted(tucked):
        seat = grid.object(name)
        clips = seat_motion(body, grid, seat, "sit", start, 30.0, np.random.default_rng(1), f"Amy sit {name}",
                            walk_path=lambda a, b: __import__("pipeline.scene.navmesh", fromlist=["find_path"]).find_path(
                                grid.walkable, a, b))
        final = clips[-1][1]
        world = forward_kinematics(body, final.joint_rotations[-1:], final.root_translation[-1:])
        assert seat_check(pelvis_positions(body, world)[0], final.checks[0])
        markers = skin(body, world, "markers")[0]
        above_feet = np.delete(markers, list(FOOT_MARKER_INDICES), axis=0)
        # The sitting body is clear of the table (and of everything else) by more than a skin's depth.
        assert grid.sdf.query(above_feet).min() > -0.03
        # Nothing of the body reaches more than 3 cm in over the table top (thighs and knees go under it).
        inside = np.all((above_feet[:, :2] > table.bounds[0, :2] + 0.03) & (above_feet[:, :2] < table.bounds[1, :2] - 0.03),
                        axis=1)
        assert not np.any(inside & (above_feet[:, 2] > table.bounds[1, 2] - 0.06))


def test_sofa_plot_on_a_couch_scene_sits_on_the_couch(corpus):
    from pipeline.plot.module import orders_for_scene

    seed = next(s for s in range(40) if _sofa_named_couch(s))
    path, scene, room = corpus(seed)
    document = orders_for_scene(str(path), "Amy sits down on the sofa.", {"Amy": "female"})
    sits = [row for row in document["characters"]["Amy"] if row["kind"] == "sit"]
    assert sits and all(canonical_class(row["target"]) == "sofa" for row in sits)


def _sofa_named_couch(seed):
    from pipeline.scene.corpus import corpus_room

    room, _ = corpus_room(seed)
    return any(o.label == "sofa" and o.name.lower().startswith("couch") for o in room.objects) and seed % 6 in (0, 2)
