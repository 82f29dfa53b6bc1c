import numpy as np
import pytest

from pipeline.errors import SceneError
from pipeline.scene.navmesh import bake_walkable
from pipeline.scene.routes import sample_route_point

from bench.scenarios.rooms import ROOM_SIZE, as_meshes, box

ROOM_BOUNDS = np.array([[0, 0, 0], ROOM_SIZE])


def test_free_point_is_walkable_and_deterministic(room_grid):
    points = [sample_route_point(room_grid.walkable, np.random.default_rng(7), None, ROOM_BOUNDS)
              for _ in range(2)]
    np.testing.assert_array_equal(points[0], points[1])
    assert room_grid.walkable.is_walkable(points[0][None])[0]
    other = sample_route_point(room_grid.walkable, np.random.default_rng(8), None, ROOM_BOUNDS)
    assert not np.array_equal(points[0], other)


def test_point_near_object_is_walkable_and_close(room_grid):
    sofa = room_grid.object("Sofa").bounds
    rng = np.random.default_rng(3)
    for _ in range(30):
        xy = sample_route_point(room_grid.walkable, rng, sofa, ROOM_BOUNDS)
        assert room_grid.walkable.is_walkable(xy[None])[0]
        # The first 20 tries stay in the box grown x2 about its centre.
        centre, half = sofa[:, :2].mean(axis=0), 0.5 * np.ptp(sofa[:, :2], axis=0)
        assert np.all(np.abs(xy - centre) <= 3 * half)


def test_box_grows_when_the_target_is_surrounded():
    floor = as_meshes(box([0, 0, -0.1], [6, 5, 0]))
    grid = bake_walkable(floor, as_meshes(box([2.0, 1.5, 0.0], [4.0, 3.5, 1.0])), agent_radius=0.15)
    small_target = np.array([[2.9, 2.4, 0.0], [3.1, 2.6, 0.5]])
    xy = sample_route_point(grid, np.random.default_rng(0), small_target, np.array([[0, 0, 0], [6, 5, 3]]))
    assert grid.is_walkable(xy[None])[0]
    assert np.abs(xy - [3.0, 2.5]).max() > 1.0


def test_gives_up_naming_the_target():
    floor = as_meshes(box([0, 0, -0.1], [2, 2, 0]))
    grid = bake_walkable(floor, as_meshes(box([-1, -1, 0.0], [3, 3, 1.0])), agent_radius=0.15)
    with pytest.raises(SceneError, match="Sofa"):
        sample_route_point(grid, np.random.default_rng(0), np.array([[0.5, 0.5, 0], [1, 1, 1]]),
                           np.array([[0, 0, 0], [2, 2, 3]]), max_tries=50, target_name="Sofa")
