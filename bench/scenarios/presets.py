"""The preset scenes baked straight from their room (no USD round trip), and a fixed seed factory."""
import numpy as np

from pipeline.scene.grid import bake_room
from pipeline.scene.presets import build_preset

_GRIDS = {}


def preset_grid(name):
    """Return a preset's SceneGrid as the scene module bakes it and ``load_scene_grid`` reads it, cached."""
    if name not in _GRIDS:
        _GRIDS[name] = bake_room(build_preset(name))
    return _GRIDS[name]


def rng_factory(character, index):
    """Return the generator for (character, order index) with a fixed seed."""
    return np.random.default_rng([11, sum(map(ord, character)), index + 1])
