"""Doors (issue 14 §5): doorways, nobody stands in one, and check's HSP sees a 4 cm leaf.

The HSP of ``check`` (SDF < 0 plus the thin-part voxels) is compared with an independent
count: 1 cm voxels of each scene mesh (:mod:`pipeline.scene.occupancy`). Counts of a few
marker-frames in a shot hang on millimetres at contacts (a sole grazing a chair's base),
so the two must agree within 25 % or within 0.05 markers per frame.
"""
import numpy as np
import pytest

from pipeline.body.skinning import skin
from pipeline.metrics.physical import scene_penetration
from pipeline.motion.module import animate_cast
from pipeline.plot.orders import Order
from pipeline.scene import procedural
from pipeline.scene.doors import doorways
from pipeline.scene.grid import bake_room
from pipeline.scene.occupancy import scene_occupancy
from pipeline.scene.presets import PRESETS, build_preset
from pipeline.scene.procedural import Opening
from pipeline.scene.room import Room, SceneObject

from bench.scenarios.plots import orders_for
from bench.scenarios.presets import preset_grid, rng_factory

#: Agreement of check's HSP and the voxel count: relative, or absolute (markers per frame).
AGREE_RELATIVE = 0.25
AGREE_ABSOLUTE = 0.05


def agree(a: float, b: float) -> bool:
    return abs(a - b) <= max(AGREE_RELATIVE * max(a, b), AGREE_ABSOLUTE)


def closed_door_room() -> Room:
    """A 3 x 3 m room with a closed procedural door (4 cm leaf) in its south wall."""
    bounds = np.array([[-1.5, -1.5, 0.0], [1.5, 1.5, 2.6]])
    door = Opening("south", 0.0, 0.9, 0.0, 2.1)
    objects = procedural.room_shell(bounds, [door])
    objects.append(SceneObject("Door", "door", procedural.door_parts(0.9, 2.1),
                               procedural.opening_transform(door, bounds)))
    return Room(name="closed_door", objects=objects, lights=[], bounds=bounds)


def occupancy_of(room: Room):
    return scene_occupancy([(o.name, o.label, "", o.world_meshes()) for o in room.objects])


@pytest.fixture(scope="module")
def closed():
    room = closed_door_room()
    return room, bake_room(room), occupancy_of(room)


def test_closed_door_is_inferred_closed_outer_with_the_room_inside(closed):
    _, grid, _ = closed
    (doorway,) = doorways(grid)
    assert not doorway.open and doorway.outer
    assert np.allclose(doorway.inward, [0.0, 1.0])
    assert np.allclose(doorway.centre, [0.0, -1.5 - procedural.WALL_THICKNESS_M / 2], atol=0.02)
    assert grid.walkable.is_walkable(doorway.front[None])[0]
    # nobody stands in the doorway or right against the leaf
    assert not grid.walkable.is_walkable(np.array([[0.0, -1.45], [0.0, -1.55]])).any()


def test_sdf_sees_the_leaf_the_coarse_field_misses(closed):
    _, grid, occupancy = closed
    leaf_y = -1.5 - procedural.WALL_THICKNESS_M / 2
    xs, zs = np.meshgrid(np.linspace(-0.3, 0.3, 13), np.linspace(0.2, 1.9, 18))
    inside_leaf = np.column_stack([xs.ravel(), np.full(xs.size, leaf_y + 0.01), zs.ravel()])
    in_front = inside_leaf + [0.0, 0.05, 0.0]
    assert grid.sdf.inside(inside_leaf).mean() == 1.0
    assert occupancy.inside(inside_leaf).mean() == 1.0
    assert not grid.sdf.inside(in_front).any() and not occupancy.inside(in_front).any()
    # the 5 cm field alone: the leaf holds no cell centre on this side of its mid-plane
    assert (grid.sdf.query(inside_leaf) < 0).mean() < 0.5


def test_a_character_inside_the_leaf_is_seen_by_both_counts(closed, body):
    _, grid, occupancy = closed
    leaf = np.array([0.0, -1.5 - procedural.WALL_THICKNESS_M / 2, 0.0])
    markers = (body.marker_rest_positions[None] + leaf)  # (1, 67, 3): standing in the leaf plane
    hsp = scene_penetration(markers, grid.sdf)
    voxels = scene_penetration(markers, occupancy)
    assert hsp >= 10 and agree(hsp, voxels), (hsp, voxels)
    # half a metre back, in front of the leaf on the room side: neither count sees anything
    back = markers + [0.0, 0.5, 0.0]
    assert scene_penetration(back, grid.sdf) == 0 and scene_penetration(back, occupancy) == 0


def test_preset_doors_are_open_doorways_to_the_outside():
    for preset in PRESETS:
        room = build_preset(preset)
        grid = preset_grid(preset)
        (doorway,) = doorways(grid)
        assert doorway.open and doorway.outer
        low, high = room.bounds[:, :2]
        assert np.all(doorway.front > low) and np.all(doorway.front < high)
        assert not (np.all(doorway.outside > low - 0.2) and np.all(doorway.outside < high + 0.2))
        assert grid.walkable.is_walkable(doorway.front[None])[0]
        # the way out is free: the SDF keeps a body's half-width through the opening's middle
        line = [np.r_[doorway.front + (doorway.outside - doorway.front) * t, z]
                for t in np.linspace(0, 1, 21) for z in (0.3, 1.0, 1.6)]
        assert not grid.sdf.inside(np.array(line)).any()


@pytest.fixture(scope="module")
def preset_occupancy():
    cache = {}

    def get(preset):
        if preset not in cache:
            cache[preset] = occupancy_of(build_preset(preset))
        return cache[preset]
    return get


def shot_counts(preset, orders, body, occupancy):
    grid = preset_grid(preset)
    motion, _ = animate_cast({"Jack": orders}, {"Jack": body}, grid, 30.0, rng_factory)["Jack"]
    markers = skin(body, motion.world(body), "markers")
    return motion, scene_penetration(markers, grid.sdf), scene_penetration(markers, occupancy)


@pytest.mark.parametrize("preset", PRESETS)
def test_door_walks_hsp_agrees_and_ends_in_front_of_the_door(preset, body, preset_occupancy):
    grid = preset_grid(preset)
    door = grid.object("Door")
    motion, hsp, voxels = shot_counts(preset, [(Order("walk", "door"), door), (Order("leave", "door"), door)],
                                      body, preset_occupancy(preset))
    assert agree(hsp, voxels), (hsp, voxels)
    (doorway,) = doorways(grid)
    # the walk to the door ends in front of it, on the room side; leaving goes out through it
    walk_end = motion.root_translation[max(s.end for s in motion.segments if s.order_index == 0) - 1, :2]
    assert (walk_end - doorway.centre) @ doorway.inward > doorway.depth_m / 2 + 0.1
    assert (motion.root_translation[-1, :2] - doorway.centre) @ doorway.inward < -doorway.depth_m / 2


@pytest.mark.parametrize("preset", PRESETS)
def test_preset_plot_hsp_agrees_with_the_voxel_count(preset, body, preset_occupancy):
    grid = preset_grid(preset)
    _, hsp, voxels = shot_counts(preset, orders_for(grid, preset), body, preset_occupancy(preset))
    assert agree(hsp, voxels), (hsp, voxels)
