import time

import numpy as np
import pytest

from pipeline.errors import SceneError
from pipeline.scene.navmesh import WalkableGrid, bake_walkable, find_path, navmesh_geometry
from pipeline.scene.sdf import bake_sdf

from bench.scenarios.rooms import as_meshes, box, table

FLOOR = as_meshes(box([0, 0, -0.1], [4, 3, 0]))


def test_empty_floor_is_walkable_inside_the_agent_radius():
    grid = bake_walkable(FLOOR, [], agent_radius=0.15)
    assert grid.walkable.shape == (80, 60)
    assert grid.area_m2() == pytest.approx((4 - 0.3) * (3 - 0.3), abs=0.05)
    assert grid.is_walkable([[2, 1.5], [0.05, 1.5], [9, 9]]).tolist() == [True, False, False]


def test_table_footprint_excluded_including_under_the_top():
    sdf = bake_sdf(as_meshes(table(1.0, 1.0, width=1.2, depth=0.8)), [[-0.1, -0.1, -0.2], [4.1, 3.1, 2.0]])
    grid = bake_walkable(FLOOR, sdf, agent_radius=0.15)
    under_top = [[1.6, 1.4], [1.2, 1.2], [2.1, 1.7]]
    assert not grid.is_walkable(under_top).any()
    margin = [[0.9, 1.4], [1.6, 1.9]]
    assert not grid.is_walkable(margin).any()
    assert grid.is_walkable([[0.7, 1.4], [1.6, 2.1], [3.5, 2.5]]).all()


def test_obstacle_meshes_baked_directly():
    grid = bake_walkable(FLOOR, as_meshes(box([1.5, 1.0, 0.0], [2.5, 2.0, 1.0])), agent_radius=0.15)
    assert not grid.is_walkable([[2.0, 1.5], [1.4, 1.5]]).any()
    assert grid.is_walkable([[1.3, 1.5]]).all()


def test_floor_only_where_floor_triangles_are():
    l_shape = as_meshes(box([0, 0, -0.1], [4, 1.5, 0])) + as_meshes(box([0, 1.5, -0.1], [1.5, 3, 0]))
    grid = bake_walkable(l_shape, [], agent_radius=0.15)
    assert grid.is_walkable([[1, 1], [0.7, 2.5], [3, 0.7]]).all()
    assert not grid.is_walkable([[3, 2.5]]).any()


def test_room_grid_excludes_furniture_and_walls(room_grid):
    walk = room_grid.walkable
    for name in ("Sofa", "Table", "Cabinet", "Ball", "Plant", "Chair_1"):
        (x0, y0, _), (x1, y1, _) = room_grid.object(name).bounds
        xs, ys = np.meshgrid(np.linspace(x0, x1, 9), np.linspace(y0, y1, 9))
        assert not walk.is_walkable(np.column_stack([xs.ravel(), ys.ravel()])).any(), name
    assert not walk.is_walkable([[0.05, 2.5], [3.0, 4.95]]).any()
    assert 14 < walk.area_m2() < 22


def test_path_avoids_obstacles_and_stays_walkable(room_grid):
    walk = room_grid.walkable
    start, goal = np.array([3.0, 0.5]), np.array([3.0, 3.3])
    path = find_path(walk, start, goal)
    np.testing.assert_allclose(path[0], start)
    np.testing.assert_allclose(path[-1], goal)
    steps = np.linspace(0, 1, 50)[:, None]
    dense = np.concatenate([p + steps * (q - p) for p, q in zip(path[:-1], path[1:])])
    assert walk.is_walkable(dense).all()
    sdf_at_hip = room_grid.sdf.query(np.column_stack([dense, np.full(len(dense), 0.5)]))
    assert sdf_at_hip.min() > 0.1
    assert np.linalg.norm(np.diff(path, axis=0), axis=1).sum() > np.linalg.norm(goal - start)


def test_path_is_fast(room_grid):
    started = time.perf_counter()
    for _ in range(5):
        find_path(room_grid.walkable, [0.5, 0.5], [5.3, 4.0])
    assert (time.perf_counter() - started) / 5 <= 0.2


def test_unreachable_goal_raises_naming_it():
    floor = as_meshes(box([0, 0, -0.1], [4, 3, 0]))
    grid = bake_walkable(floor, as_meshes(box([1.9, -0.5, 0.0], [2.1, 3.5, 2.0])), agent_radius=0.15)
    with pytest.raises(SceneError, match=r"\(3.50, 1.50\)"):
        find_path(grid, [0.5, 1.5], [3.5, 1.5])
    with pytest.raises(SceneError, match="goal"):
        find_path(grid, [0.5, 1.5], [2.0, 1.5])


def test_nearest_walkable_and_cell_round_trip():
    grid = bake_walkable(FLOOR, [], agent_radius=0.15)
    snapped = grid.nearest_walkable([[0.0, 1.5], [2.0, 1.5]])
    assert grid.is_walkable(snapped).all()
    np.testing.assert_allclose(snapped[1], [2.0, 1.5])
    assert snapped[0, 0] == pytest.approx(0.175, abs=0.026)
    index = grid.world_to_cell([[2.01, 1.49]])
    np.testing.assert_allclose(grid.cell_to_world(index), [[2.025, 1.475]])


def test_navmesh_geometry_covers_walkable_area():
    grid = bake_walkable(FLOOR, as_meshes(box([1.5, 1.0, 0.0], [2.5, 2.0, 1.0])), agent_radius=0.15)
    points, counts, indices = navmesh_geometry(grid)
    assert points.dtype == np.float32 and np.all(points[:, 2] == np.float32(0.01))
    assert np.all(counts == 4) and len(indices) == 4 * len(counts)
    quads = points[indices.reshape(-1, 4), :2].astype(np.float64)
    x, y = quads[..., 0], quads[..., 1]
    area = 0.5 * np.sum(x * np.roll(y, -1, axis=1) - np.roll(x, -1, axis=1) * y, axis=1)
    assert np.all(area > 0)
    assert area.sum() == pytest.approx(grid.area_m2(), rel=1e-5)
    assert len(points) < 4 * len(counts)
    assert len(counts) <= grid.walkable.shape[1] * 2


def test_save_load_round_trip(tmp_path):
    grid = bake_walkable(FLOOR, [], agent_radius=0.15)
    grid.save(tmp_path / "walk.npy")
    loaded = WalkableGrid.load(tmp_path / "walk.npy", grid.origin, grid.cell, grid.agent_radius)
    np.testing.assert_array_equal(loaded.walkable, grid.walkable)


def test_path_through_a_doorway_keeps_off_the_jambs():
    # Two rooms split by a wall at x = 2 with a 0.8 m doorway at y 1.1-1.9; a walk from one room's
    # corner to the other's crosses it at an angle. A line of sight over any walkable cell cuts
    # the jamb (its shoulder then walks through the wall end); the path keeps the cell path's
    # clearance instead.
    wall = as_meshes(box([1.95, -0.5, 0.0], [2.05, 1.1, 2.0])) + as_meshes(box([1.95, 1.9, 0.0], [2.05, 3.5, 2.0]))
    grid = bake_walkable(FLOOR, wall, agent_radius=0.15)
    path = find_path(grid, [0.5, 0.4], [3.5, 2.6])
    steps = np.linspace(0, 1, 40)[:, None]
    dense = np.concatenate([p + steps * (q - p) for p, q in zip(path[:-1], path[1:])])
    at_wall = np.abs(dense[:, 0] - 2.0) < 0.3
    jambs = np.array([[2.0, 1.1], [2.0, 1.9]])
    gap = np.linalg.norm(dense[at_wall][:, None] - jambs[None], axis=2).min()
    assert gap >= 0.15 + 0.15 - 0.03  # agent radius + SHORTCUT_CLEARANCE_M, less a cell's rounding
    assert grid.is_walkable(dense).all()
