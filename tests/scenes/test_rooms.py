"""Rooms (issue 13): a generated apartment's floor splits at its partition doorways into the rooms the corpus
planned, each named by what stands in it; the scene module authors them as places (``/Shot/Scene/Rooms``),
they read back as baked, and a walk into one ends inside it, past its doorway, clear of walls and furniture.
Before, a room word grounded to nothing and the walk went to a random point."""
import numpy as np
import pytest
from pxr import Usd

from pipeline.body.model import build_body
from pipeline.graph import build
from pipeline.modules import registry
from pipeline.motion.module import animate_cast
from pipeline.plot.orders import ENTRANCE, Order
from pipeline.scene.load import load_scene_grid
from pipeline.scene.rooms import (PAST_OPENING_M, ROOM_CLEARANCE_M, _openings, place_middle, room_at, scene_places,
                                  split_floor)
from pipeline.seeding import seeded_rng
from pipeline.shot import Shot, ShotParams, create_shot

SEED = 0  # .glb, Y-up metres: bedroom | living room (the front door) | kitchen, west to east
KIND = {"bedroom": "bedroom", "living": "living_room", "kitchen": "kitchen", "dining": "dining_room"}


@pytest.fixture(scope="module")
def apartment(corpus, tmp_path_factory):
    """The corpus apartment built through the scene module and read back: (stage, SceneGrid, CorpusScene)."""
    path, scene, _ = corpus(SEED)
    shot = create_shot(tmp_path_factory.mktemp("rooms") / "shot.usda", ShotParams(scene_asset=path.resolve()))
    build(Shot(shot), registry(), only=["scene"])
    stage = Usd.Stage.Open(str(shot))
    return stage, load_scene_grid(stage), scene


def _place(grid, word):
    return next(row for row in grid.places if row.label == word)


def _room_x(grid, index):
    return float(grid.walkable.cell_to_world(np.argwhere(grid.regions == index))[:, 0].mean())


def _partitions(grid) -> list[float]:
    """Return the x of the partition walls (the north-south wall slabs between the outer ones), metres."""
    slabs = sorted(float(o.bounds[:, 0].mean()) for o in grid.objects
                   if o.label == "wall" and np.ptp(o.bounds[:, 0]) < 0.2 and np.ptp(o.bounds[:, 1]) > 2.0)
    return slabs[1:-1]


def test_the_floor_splits_at_the_doorways_into_the_planned_rooms(apartment):
    _, grid, scene = apartment
    rooms = sorted({row.place.index for row in grid.places}, key=lambda index: _room_x(grid, index))
    first_words = [next(row.label for row in grid.places if row.place.index == index) for index in rooms]
    assert first_words == [KIND[kind] for kind in scene.facts["kinds"]]
    # Every walkable cell half a metre or more from a partition lies in the room its side of it says.
    partitions = _partitions(grid)
    assert len(partitions) == len(rooms) - 1
    cells = np.argwhere(grid.walkable.walkable)
    x = grid.walkable.cell_to_world(cells)[:, 0]
    away = np.min(np.abs(x[:, None] - np.array(partitions)[None]), axis=1) >= 0.5
    side = np.searchsorted(partitions, x[away])
    assert np.array_equal(grid.regions[cells[away, 0], cells[away, 1]], np.array(rooms)[side])


def test_the_authored_places_read_back_as_baked(apartment):
    stage, grid, _ = apartment
    regions, places = scene_places(grid.walkable, grid.objects, "")
    assert np.array_equal(regions, grid.regions)
    assert [(p.name, p.word, p.index, p.anchors) for p in places] == [
        (row.name, row.label, row.place.index, row.place.anchors) for row in grid.places]
    assert all(stage.GetPrimAtPath(row.prim_path).IsValid() for row in grid.places)
    bed = _place(grid, "bedroom").place
    assert any(grid.object(name).label.startswith("bed") for name in bed.anchors)


def test_a_doorway_as_wide_as_the_wall_joins_the_rooms(apartment):
    """The split is made by the narrow openings: with the partitions' floor opened up (walkable over the
    whole wall between the kitchen and the living room), those two rooms are one."""
    _, grid, _ = apartment
    kitchen, living = _place(grid, "kitchen").place.index, _place(grid, "living_room").place.index
    between = float(np.mean([_room_x(grid, kitchen), _room_x(grid, living)]))
    partition = min(_partitions(grid), key=lambda x: abs(x - between))
    walkable = grid.walkable.walkable
    index = np.argwhere(np.ones(walkable.shape, dtype=bool))
    xy = grid.walkable.cell_to_world(index).reshape(*walkable.shape, 2)
    floor_y = grid.walkable.cell_to_world(np.argwhere(walkable))[:, 1]
    opened = type(grid.walkable)(walkable | ((np.abs(xy[..., 0] - partition) < 0.3) & (xy[..., 1] >= floor_y.min())
                                             & (xy[..., 1] <= floor_y.max())),
                                 grid.walkable.origin, grid.walkable.cell, grid.walkable.agent_radius)
    regions = split_floor(opened, grid.objects)
    assert regions.max() == grid.regions.max() - 1


@pytest.fixture(scope="module")
def amy():
    return {"Amy": build_body(1.0, 2)}


def test_a_walk_into_a_room_ends_inside_it_past_the_doorway(apartment, amy):
    _, grid, _ = apartment
    bedroom, kitchen = _place(grid, "bedroom"), _place(grid, "kitchen")
    start = grid.walkable.cell_to_world(np.argwhere((grid.regions == kitchen.place.index) & grid.walkable.walkable))
    start = start[np.argmax(grid.walkable.clearance()[grid.walkable.walkable & (grid.regions == kitchen.place.index)])]
    results = animate_cast({"Amy": [(Order("walk", "bedroom"), bedroom)]}, amy, grid, 30.0,
                           lambda name, index: seeded_rng(SEED, "motion", name, index), {"Amy": (start, 0.0)})
    end = results["Amy"][0].root_translation[-1, :2]
    assert room_at(grid, start) == kitchen.place.index and room_at(grid, end) == bedroom.place.index
    cell = grid.walkable.world_to_cell(end[None])[0]
    openings = _openings(grid.regions, bedroom.place.index)
    assert np.min(np.linalg.norm(grid.walkable.cell_to_world(np.argwhere(openings)) - end, axis=1)) >= PAST_OPENING_M
    assert grid.walkable.clearance()[cell[0], cell[1]] >= ROOM_CLEARANCE_M
    target = next(c for c in results["Amy"][0].checks if c["kind"] == "target")
    assert target["prim_path"] == "/Shot/Scene/Rooms/Bedroom" and target["gap_m"] == 0.0
    # She ends facing into the room (its open floor's middle), not the way she came in (v80 did).
    toward = place_middle(grid, bedroom.place) - end
    facing = results["Amy"][0].end_state.facing
    assert float(facing @ toward) / np.linalg.norm(toward) > np.cos(np.radians(20))


def test_coming_into_a_room_the_door_does_not_open_into_starts_before_its_doorway(apartment, amy):
    """'Amy comes into the kitchen', the front door in the living room: she starts in the living room in
    front of the kitchen's doorway, facing it, and walks in (not from beyond the front door)."""
    _, grid, _ = apartment
    door = next(o for o in grid.objects if o.doorway is not None and o.doorway.outer)
    kitchen = _place(grid, "kitchen")
    orders = [(Order("start", door.label, pose="stand", action=ENTRANCE), door), (Order("walk", "kitchen"), kitchen)]
    motion = animate_cast({"Amy": orders}, amy, grid, 30.0,
                          lambda name, index: seeded_rng(SEED, "motion", name, index))["Amy"][0]
    start, end = motion.root_translation[0, :2], motion.root_translation[-1, :2]
    assert room_at(grid, door.doorway.front) != kitchen.place.index
    assert room_at(grid, start) not in (-1, kitchen.place.index) and room_at(grid, end) == kitchen.place.index
    openings = grid.walkable.cell_to_world(np.argwhere(_openings(grid.regions, kitchen.place.index)))
    assert np.min(np.linalg.norm(openings - start, axis=1)) <= 1.2


def test_one_whose_first_order_walks_into_a_room_sets_off_from_another(apartment, amy):
    _, grid, _ = apartment
    bedroom = _place(grid, "bedroom")
    motion = animate_cast({"Amy": [(Order("walk", "bedroom"), bedroom)]}, amy, grid, 30.0,
                          lambda name, index: seeded_rng(SEED, "motion", name, index))["Amy"][0]
    start, end = motion.root_translation[0, :2], motion.root_translation[-1, :2]
    assert room_at(grid, start) not in (-1, bedroom.place.index) and room_at(grid, end) == bedroom.place.index
