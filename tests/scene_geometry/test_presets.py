"""The embedded presets: labels, placement, walkways, affordances, determinism, fallback."""
import re

import numpy as np
import pytest
from matplotlib.path import Path as PolygonPath
from scipy import ndimage

from pipeline.errors import SceneError
from pipeline.scene import furniture
from pipeline.scene.affordance import estimate_affordance
from pipeline.scene.presets import PRESETS, build_preset

REQUIRED_LABELS = {
    "living_room": {"sofa", "armchair", "coffee_table", "tv", "bookshelf", "door", "window",
                    "plant", "lamp", "floor", "wall", "ceiling"},
    "bedroom": {"bed", "nightstand", "wardrobe", "desk", "chair", "door", "window", "floor",
                "wall", "ceiling"},
    "cafe": {"table", "chair", "counter", "sofa", "door", "window", "plant", "floor", "wall",
             "ceiling"},
}
SITTABLE = {"sofa", "armchair", "chair", "bed"}
STRUCTURE = {"floor", "wall", "ceiling", "door", "window"}
CELL_M = 0.05
WALKWAY_HALF_WIDTH_M = 0.4


def test_preset_names():
    assert set(PRESETS) == {"living_room", "bedroom", "cafe"}


def test_unknown_preset_lists_valid_names():
    with pytest.raises(SceneError, match="living_room, bedroom, cafe"):
        build_preset("kitchen")


@pytest.mark.parametrize("name", sorted(REQUIRED_LABELS))
def test_preset_has_its_labels_and_valid_names(preset_rooms, name):
    room = preset_rooms[name]
    assert REQUIRED_LABELS[name] <= room.labels()
    names = [obj.name for obj in room.objects]
    assert len(names) == len(set(names))
    assert all(re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", n) for n in names)
    if name == "cafe":
        labels = [obj.label for obj in room.objects]
        assert labels.count("table") >= 2 and labels.count("chair") >= 4
    assert room.notes == []  # the library and the HDRI are installed here


@pytest.mark.parametrize("name", sorted(REQUIRED_LABELS))
def test_furniture_inside_room_on_floor(preset_rooms, name):
    room = preset_rooms[name]
    low, high = room.bounds
    for obj in room.objects:
        if obj.label in STRUCTURE:
            continue
        bounds = obj.world_bounds()
        assert np.all(bounds[0, :2] >= low[:2] - 1e-6) and np.all(bounds[1, :2] <= high[:2] + 1e-6), obj.name
        assert bounds[0, 2] >= -1e-4 and bounds[1, 2] <= high[2], obj.name


def test_floor_top_at_zero_ceiling_height(preset_rooms):
    for room in preset_rooms.values():
        floor = next(o for o in room.objects if o.label == "floor")
        assert floor.world_bounds()[1, 2] == pytest.approx(0.0)
        ceiling = next(o for o in room.objects if o.label == "ceiling")
        assert ceiling.world_bounds()[0, 2] == pytest.approx(2.6)


def _footprint(obj):
    """Return the world polygon (4, 2) of the object's local bounding rectangle."""
    points = np.concatenate([part.vertices for part in obj.parts])
    (x0, y0), (x1, y1) = points[:, :2].min(axis=0), points[:, :2].max(axis=0)
    corners = np.array([[x0, y0, 0], [x1, y0, 0], [x1, y1, 0], [x0, y1, 0]])
    return (corners @ obj.transform[:3, :3].T + obj.transform[:3, 3])[:, :2]


def _anchors(room):
    """Return named points people must reach: inside the door, before the window, before each seat."""
    anchors = {}
    centre = room.bounds[:, :2].mean(axis=0)
    for obj in room.objects:
        if obj.label in ("door", "window"):
            inward = obj.transform[:2, :2] @ np.array([0.0, -1.0])
            anchors[obj.name] = obj.transform[:2, 3] + 0.6 * inward
            assert inward @ (centre - obj.transform[:2, 3]) > 0, f"{obj.name} must face into the room"
        if obj.affordance is not None:
            surface = obj.affordance.surface[:, :2]
            facing = obj.affordance.facing[:2]
            middle = surface.mean(axis=0)
            front = float(np.max((surface - middle) @ facing))
            anchors[obj.name] = middle + facing * (front + 0.6)
    return anchors


@pytest.mark.parametrize("name", sorted(REQUIRED_LABELS))
def test_walkways_connect_door_seats_and_window(preset_rooms, name):
    room = preset_rooms[name]
    low, high = room.bounds[:, :2]
    xs = np.arange(low[0] + CELL_M / 2, high[0], CELL_M)
    ys = np.arange(low[1] + CELL_M / 2, high[1], CELL_M)
    grid = np.stack(np.meshgrid(xs, ys, indexing="ij"), axis=-1).reshape(-1, 2)
    free = np.ones(len(grid), dtype=bool)
    for obj in room.objects:
        if obj.label not in STRUCTURE and obj.world_bounds()[0, 2] < 1.8:
            free &= ~PolygonPath(_footprint(obj)).contains_points(grid)
    free = free.reshape(len(xs), len(ys))
    padded = np.pad(free, 1, constant_values=False)  # walls all around
    clearance = ndimage.distance_transform_edt(padded)[1:-1, 1:-1] * CELL_M
    walkway = clearance > WALKWAY_HALF_WIDTH_M
    components, _ = ndimage.label(walkway)
    cells = np.argwhere(walkway)
    reached = {}
    for anchor_name, point in _anchors(room).items():
        distance = np.linalg.norm(grid.reshape(len(xs), len(ys), 2)[tuple(cells.T)] - point, axis=1)
        nearest = int(np.argmin(distance))
        assert distance[nearest] <= 0.35, f"{anchor_name}: no 0.8 m walkway within 0.35 m of {point}"
        reached[anchor_name] = components[tuple(cells[nearest])]
    assert len(set(reached.values())) == 1, f"walkways split the room: {reached}"
    assert {"Door", "Window"} <= set(reached)


@pytest.mark.parametrize("name", sorted(REQUIRED_LABELS))
def test_seat_affordances(preset_rooms, name):
    room = preset_rooms[name]
    seats = [obj for obj in room.objects if obj.label in SITTABLE]
    assert seats
    for obj in seats:
        affordance = obj.affordance
        assert affordance is not None, obj.name
        catalog = furniture.catalog_item(obj.source.split("#")[-1])
        assert affordance.seat_height_m == pytest.approx(catalog.seat_height_m)
        assert np.linalg.norm(affordance.facing) == pytest.approx(1.0)
        front = obj.transform[:3, :3] @ np.array([0.0, -1.0, 0.0])
        assert affordance.facing == pytest.approx(front)
        assert affordance.surface.shape[1] == 3 and len(affordance.surface) >= 3
        assert affordance.surface[:, 2] == pytest.approx(affordance.seat_height_m)
        # The seat polygon lies over the object's footprint.
        assert PolygonPath(_footprint(obj)).contains_points(affordance.surface[:, :2], radius=0.05).all()
        assert ("lie" in affordance.kinds) == (obj.label == "bed")
        estimate = estimate_affordance(obj)
        assert estimate.seat_height_m == pytest.approx(catalog.seat_height_m, abs=0.03), obj.name
        if obj.label != "bed":
            # Snapped to the footprint rectangle measured on a 2 cm grid: within 5 degrees.
            assert estimate.facing @ affordance.facing > np.cos(np.radians(5)), obj.name


def test_lights(preset_rooms):
    for name, room in preset_rooms.items():
        kinds = [light.kind for light in room.lights]
        assert kinds.count("dome") == 1 and 1 <= kinds.count("rect") <= 2
        dome = next(light for light in room.lights if light.kind == "dome")
        assert dome.texture_path.endswith("interior.exr")
    living = preset_rooms["living_room"]
    bulb = next(light for light in living.lights if light.kind == "sphere")
    lamp = living.object("Lamp")
    low, high = lamp.world_bounds()
    assert np.all(bulb.transform[:3, 3] > low) and np.all(bulb.transform[:3, 3] < high)


def test_deterministic(preset_rooms):
    again = build_preset("cafe")
    first = preset_rooms["cafe"]
    assert [o.name for o in again.objects] == [o.name for o in first.objects]
    for a, b in zip(first.objects, again.objects):
        assert np.array_equal(a.transform, b.transform)
        for pa, pb in zip(a.parts, b.parts):
            assert np.array_equal(pa.vertices, pb.vertices) and np.array_equal(pa.faces, pb.faces)
        if a.affordance is not None:
            assert np.array_equal(a.affordance.surface, b.affordance.surface)


def test_procedural_fallback_when_library_missing(tmp_path):
    room = build_preset("living_room", library=tmp_path / "missing.sh3f", hdri=tmp_path / "none.exr")
    assert any("sweethome3d-furniture not installed" in note for note in room.notes)
    assert any("none.exr" in note for note in room.notes)
    assert REQUIRED_LABELS["living_room"] <= room.labels()
    assert next(l for l in room.lights if l.kind == "dome").texture_path is None
    sofa = room.object("Sofa")
    assert sofa.source == "procedural"
    size = np.ptp(np.concatenate([p.vertices for p in sofa.parts]), axis=0)
    assert size == pytest.approx([2.074, 0.876, 0.856], abs=1e-3)
    assert estimate_affordance(sofa).seat_height_m == pytest.approx(0.48, abs=0.03)
    assert sofa.affordance.seat_height_m == pytest.approx(0.48)
