import numpy as np
import pytest
from PIL import Image

from pipeline.errors import SceneError
from pipeline.scene.grid import bake_scene_grid
from pipeline.scene.navmesh import find_path
from pipeline.scene.topview import plot_top_view

from bench.scenarios.rooms import SDF_BOUNDS, as_meshes, box, furnished_room


def test_scene_grid_tables_objects_and_times_bakes(room_grid):
    names = [o.name for o in room_grid.objects]
    assert names[:3] == ["Floor", "Walls", "Ceiling"]
    sofa = room_grid.object("Sofa")
    assert sofa.label == "sofa" and sofa.prim_path == "/Shot/Scene/Sofa" and sofa.affordance is None
    np.testing.assert_allclose(sofa.bounds, [[0.6, 3.8, 0.0], [2.8, 4.7, 0.9]])
    assert set(room_grid.bake_seconds) == {"sdf", "walkable"}
    assert room_grid.bake_seconds["sdf"] < 20
    with pytest.raises(SceneError, match="known objects"):
        room_grid.object("Piano")


def test_room_sdf_signs(room_grid):
    sdf = room_grid.sdf
    points = np.array([
        [3.0, 3.0, 1.5],     # open space mid-room
        [3.0, 2.0, 0.3],     # under the table top, 0.3 m above the floor
        [1.7, 4.2, 0.2],     # inside the open-bottom sofa
        [5.2, 2.25, 0.4],    # inside the cabinet with a hole
        [3.0, 0.05, 1.0],    # inside a wall
        [3.0, 2.5, 2.75],    # inside the ceiling slab
        [3.0, 2.5, -0.05],   # below the floor top
    ])
    values = sdf.query(points)
    assert values[0] > 0.9
    assert values[1] == pytest.approx(0.3, abs=0.05)
    assert np.all(values[2:] < 0)


def test_missing_floor_raises():
    objects = [("Box", "box", "/Shot/Scene/Box", as_meshes(box([0, 0, 0], [1, 1, 1])))]
    with pytest.raises(SceneError, match="floor"):
        bake_scene_grid(objects, SDF_BOUNDS)


def test_top_view_is_written(room_grid, tmp_path):
    path = find_path(room_grid.walkable, [0.5, 0.5], [5.3, 4.0])
    out = plot_top_view(room_grid, tmp_path / "top.png", "furnished room", [path])
    image = Image.open(out)
    assert image.size[0] > 400 and image.size[1] > 400
    assert [p.name for p in tmp_path.iterdir()] == ["top.png"]
    pixels = np.asarray(image.convert("RGB")).reshape(-1, 3).astype(int)
    greenish = (pixels[:, 1] > pixels[:, 0] + 30) & (pixels[:, 1] > pixels[:, 2] + 30)
    assert greenish.mean() > 0.1


def test_detailed_room_bakes_same_occupancy_as_coarse(room_grid):
    detailed = bake_scene_grid(furnished_room(detail=2), SDF_BOUNDS)
    agree = (detailed.sdf.values < 0) == (room_grid.sdf.values < 0)
    assert agree.mean() > 0.995
    assert abs(detailed.walkable.area_m2() - room_grid.walkable.area_m2()) < 0.3
