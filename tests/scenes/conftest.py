"""Fixtures: corpus scenes written once per session through the real exporters, read back."""
import numpy as np
import pytest

from pipeline.scene.corpus import write_corpus_scene
from pipeline.scene.furniture import library_available
from pipeline.scene.grid import bake_scene_grid
from pipeline.scene.importers import load_scene_file
from pipeline.scene.module import GRID_MARGIN_M, MIN_GRID_TOP_M

_WRITTEN = {}
_GRIDS = {}


@pytest.fixture(scope="session")
def corpus(tmp_path_factory):
    """Return ``corpus(seed) -> (path, CorpusScene, Room read back)``, cached per seed."""
    if not library_available():
        pytest.skip("sweethome3d-furniture is not installed")
    folder = tmp_path_factory.mktemp("corpus")

    def get(seed):
        if seed not in _WRITTEN:
            path, scene = write_corpus_scene(seed, folder)
            _WRITTEN[seed] = (path, scene, load_scene_file(path))
        return _WRITTEN[seed]
    return get


def room_grid(room):
    """Return the SceneGrid of an imported Room as the scene module bakes and ``load_scene_grid`` reads it."""
    if id(room) not in _GRIDS:
        bounds = np.asarray(room.bounds, float) + GRID_MARGIN_M
        bounds[1, 2] = max(bounds[1, 2], MIN_GRID_TOP_M)
        grid = bake_scene_grid([(o.name, o.label, f"/Shot/Scene/{o.name}", o.world_meshes()) for o in room.objects],
                               bounds=bounds)
        for obj in room.objects:
            if obj.affordance is not None:
                grid.object(obj.name).affordance = {
                    "kinds": list(obj.affordance.kinds), "seat_height_m": float(obj.affordance.seat_height_m),
                    "surface": np.asarray(obj.affordance.surface, float),
                    "facing": np.asarray(obj.affordance.facing, float)}
        _GRIDS[id(room)] = (room, grid)
    return _GRIDS[id(room)][1]
