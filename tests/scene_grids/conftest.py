import pytest

from pipeline.scene.grid import bake_scene_grid

from bench.scenarios.rooms import SDF_BOUNDS, furnished_room


@pytest.fixture(scope="session")
def room_grid():
    """The furnished test room, baked once per session."""
    return bake_scene_grid(furnished_room(), SDF_BOUNDS)
