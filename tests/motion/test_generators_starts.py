"""Where a character stands at frame 0 (``generators.opening_state``): entrances from outside the door,
first walks from across the room; no build, the living-room preset's grids."""
import numpy as np
import pytest

from pipeline.body.model import build_body
from pipeline.motion.generators import (START_APART_M, WALK_START_M, Task, floor_path, near_spots, opening_state,
                                        out_of_sight, walk_start_spots)
from pipeline.plot.orders import Order

from bench.scenarios.presets import preset_grid


@pytest.fixture(scope="module")
def grid():
    return preset_grid("living_room")


def _tasks(name, grid, *orders):
    return [Task(order, index, name, grid.object(label) if label else None, 30.0, first=index == 0)
            for index, (order, label) in enumerate(orders)]


def test_two_walking_in_by_one_door_queue_outside_it_out_of_sight(grid):
    body = build_body(0.0, 1)
    doorway = grid.object("Door").doorway
    starts = []
    for name in ("Amy", "Ben"):
        tasks = _tasks(name, grid, (Order("start", "door", pose="stand"), "Door"), (Order("walk", "sofa"), "Sofa"))
        starts.append(opening_state(body, grid, np.random.default_rng(0), tasks, tuple(starts)).xy)
    starts = np.array(starts)
    # Both beyond the wall, hidden, one behind the other, and each walks in through the doorway's middle.
    assert ((starts - doorway.centre) @ doorway.inward < -doorway.depth_m / 2 - 0.3).all()
    assert out_of_sight(grid, starts).all()
    assert np.linalg.norm(starts[0] - starts[1]) >= START_APART_M
    sofa = near_spots(grid, grid.object("Sofa"))[0]
    for xy in starts:
        path = floor_path(grid, xy, sofa)
        assert np.linalg.norm(path - doorway.centre, axis=1).min() < 0.05
        assert grid.walkable.is_walkable(path[2:]).all()


def test_a_door_start_with_nothing_to_walk_to_stands_in_the_room(grid):
    tasks = _tasks("Amy", grid, (Order("start", "door", pose="stand"), "Door"), (Order("stay"), None))
    state = opening_state(build_body(0.0, 1), grid, np.random.default_rng(0), tasks)
    assert grid.walkable.is_walkable(state.xy[None])[0] and not out_of_sight(grid, state.xy)[0]


@pytest.mark.parametrize("label", ["Window", "Bookshelf", "Door"])
def test_a_first_walk_starts_across_the_room_facing_its_place(grid, label):
    obj = grid.object(label)
    kind = "leave" if label == "Door" else "walk"
    tasks = _tasks("Jack", grid, (Order(kind, obj.label), label))
    state = opening_state(build_body(0.0, 0), grid, np.random.default_rng(4), tasks)
    gap = np.linalg.norm(near_spots(grid, obj) - state.xy, axis=1).min()
    assert WALK_START_M[0] <= gap <= WALK_START_M[1]
    aim = np.asarray(obj.bounds)[:, :2].mean(axis=0) - state.xy
    assert np.asarray(state.facing) @ aim / np.linalg.norm(aim) > 0.99
    assert len(walk_start_spots(grid, near_spots(grid, obj))) and np.allclose(
        opening_state(build_body(0.0, 0), grid, np.random.default_rng(4), tasks).xy, state.xy)  # deterministic


def test_a_first_walk_starts_on_open_floor_not_against_a_wall(grid):
    """'Jack sits on the sofa.' had Jack set off 0.5 m from two walls of the living room's corner."""
    from pipeline.motion.generators import OPEN_FLOOR_M

    obj = grid.object("Sofa")
    tasks = _tasks("Jack", grid, (Order("walk", obj.label), "Sofa"))
    starts = np.array([opening_state(build_body(0.0, 0), grid, np.random.default_rng(seed), tasks).xy
                       for seed in range(12)])
    cells = grid.walkable.world_to_cell(starts)
    room = grid.walkable.clearance()[cells[:, 0], cells[:, 1]]
    assert room.min() >= OPEN_FLOOR_M - 1e-9, room


@pytest.mark.parametrize("words, action, outside", [("stands by the door", None, False), ("waits at the door", None, False),
                                                     ("walks in from the door", "enter", True), (None, None, True)])
def test_only_an_entrance_starts_outside(grid, words, action, outside):
    """'Amy stands by the door. Then she walks to the sofa.' starts in the room by the door, seen; 'Amy walks in
    from the door ...' (the parser's action 'enter') outside; a start nobody worded (brackets) before a walk too."""
    start = Order("start", "door", text=words, action=action, pose="stand")
    tasks = _tasks("Amy", grid, (start, "Door"), (Order("walk", "sofa"), "Sofa"))
    state = opening_state(build_body(1.0, 2), grid, np.random.default_rng(0), tasks)
    assert bool(out_of_sight(grid, state.xy)[0]) is outside
    assert bool(grid.walkable.is_walkable(state.xy[None])[0]) is not outside
    if not outside:
        assert np.linalg.norm(near_spots(grid, grid.object("Door")) - state.xy, axis=1).min() < 1e-6


def test_a_start_at_the_window_before_a_walk_stands_in_the_room(grid):
    """'Jack is at the window. ... Jack walks over to Amy.': the window's thin box is no doorway (he started
    outside the wall behind it, hidden)."""
    tasks = _tasks("Jack", grid, (Order("start", "window", pose="stand"), "Window"), (Order("walk", "door"), "Door"))
    state = opening_state(build_body(0.0, 0), grid, np.random.default_rng(0), tasks)
    assert grid.walkable.is_walkable(state.xy[None])[0] and not out_of_sight(grid, state.xy)[0]
    assert np.linalg.norm(near_spots(grid, grid.object("Window")) - state.xy, axis=1).min() < 1e-6


@pytest.mark.parametrize("action, label", [("tiptoe", "Bookshelf"), ("storm_off", "Door"), ("collapse", "Sofa")])
def test_a_first_act_that_walks_to_its_place_starts_away_from_it(grid, action, label):
    """'Tom tiptoes over to the wardrobe.' (the parser's act tiptoe at the wardrobe) started by the wardrobe and
    crept 0 m (staging probe s43); an act that walks to its target starts WALK_START_M from it, as a walk does."""
    obj = grid.object(label)
    tasks = _tasks("Tom", grid, (Order("act", obj.label, action=action), label))
    state = opening_state(build_body(0.0, 0), grid, np.random.default_rng(2), tasks)
    assert np.linalg.norm(near_spots(grid, obj) - state.xy, axis=1).min() >= WALK_START_M[0] - 0.05


def test_nobody_starts_on_an_entrance_s_way_in(grid):
    """'Amy walks in from the door. ... Jack walks to the sofa.': Jack's opening spot keeps START_APART_M from
    the doorway's front and the first metre past it (corpus 132:0: he set off 0.45 m inside the door she came
    in by, their bodies overlapping as she walked in), whoever the plot names first."""
    from pipeline.motion.generators import way_in
    from pipeline.motion.module import animate_cast

    enter = (Order("start", "door", text="walks in from the door", action="enter", pose="stand"), "Door")
    amy = _tasks("Amy", grid, enter, (Order("walk", "tv"), "TV"))
    spots = np.array(way_in(grid, amy))
    assert len(spots) == 2
    near = []
    for seed in range(8):
        orders = {"Jack": [(Order("walk", "sofa"), grid.object("Sofa"))],
                  "Amy": [(task.order, task.target) for task in amy]}
        rng = lambda c, i, s=seed: np.random.default_rng([s, sum(map(ord, c)), i + 1])  # noqa: E731
        bodies = {"Jack": build_body(0.0, 0), "Amy": build_body(1.0, 2)}
        jack = animate_cast(orders, bodies, grid, 30.0, rng)["Jack"][0].root_translation[0, :2]
        near.append(float(np.linalg.norm(spots - jack, axis=1).min()))
    assert min(near) >= START_APART_M - 1e-6, near


def test_with_no_spot_clear_of_the_others_one_starts_as_far_from_them_as_it_can():
    """Corpus 373:1: every spot Jack could start from lay within START_APART_M of Amy and her first way, and
    the random draw put him 0.11 m from her at frame 0 (HHP 0.28). The farthest spot is taken instead."""
    from pipeline.motion.generators import _draw_clear

    spots = np.array([[0.0, 0.0], [0.3, 0.0], [0.6, 0.0]])
    for seed in range(10):
        xy = _draw_clear(spots, (np.array([0.1, 0.0]),), np.random.default_rng(seed))
        np.testing.assert_allclose(xy, [0.6, 0.0])
