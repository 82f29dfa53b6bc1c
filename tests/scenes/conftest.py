"""Fixtures: corpus scenes written once per session through the real exporters, read back."""
import pytest

from pipeline.body.model import build_body
from pipeline.scene.corpus import write_corpus_scene
from pipeline.scene.furniture import library_available
from pipeline.scene.grid import bake_room
from pipeline.scene.importers import load_scene_file

_WRITTEN = {}
_GRIDS = {}


@pytest.fixture(scope="session")
def body():
    """The default male body, once per session."""
    return build_body(0.0, 1)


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
    """Return the SceneGrid of an imported Room as the scene module bakes it and ``load_scene_grid`` reads it."""
    if id(room) not in _GRIDS:
        _GRIDS[id(room)] = (room, bake_room(room))
    return _GRIDS[id(room)][1]
