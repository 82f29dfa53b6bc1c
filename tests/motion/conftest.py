"""Fixtures: one body, the preset scenes baked straight from their room (no USD round trip), and
generated apartments composed by the scene module."""
import pytest
from pxr import Usd

from bench.scenarios.presets import preset_grid
from pipeline.body.model import build_body
from pipeline.graph import build
from pipeline.modules import registry
from pipeline.scene.corpus import write_corpus_scene
from pipeline.scene.furniture import library_available
from pipeline.scene.load import load_scene_grid
from pipeline.shot import Shot, ShotParams, create_shot

_COMPOSED = {}


@pytest.fixture(scope="session")
def body():
    return build_body(0.0, 1)


@pytest.fixture(scope="session")
def grids():
    return preset_grid


@pytest.fixture(scope="session")
def composed(tmp_path_factory):
    """Return ``composed(seed) -> (stage, SceneGrid)`` of a corpus file built through the scene module."""
    if not library_available():
        pytest.skip("sweethome3d-furniture is not installed")
    folder = tmp_path_factory.mktemp("composed_corpus")

    def get(seed):
        if seed not in _COMPOSED:
            path, _ = write_corpus_scene(seed, folder / "files")
            shot = create_shot(folder / f"shot_{seed}.usda", ShotParams(scene_asset=path.resolve()))
            build(Shot(shot), registry(), only=["scene"])
            stage = Usd.Stage.Open(str(shot))
            _COMPOSED[seed] = (stage, load_scene_grid(stage))
        return _COMPOSED[seed]
    return get
