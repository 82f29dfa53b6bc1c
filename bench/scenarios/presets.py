"""The preset scenes baked straight from their room (no USD round trip), and a fixed seed factory."""
import numpy as np

from pipeline.scene.grid import bake_scene_grid
from pipeline.scene.presets import build_preset

_GRIDS = {}


def preset_grid(name):
    """Return a preset's SceneGrid with affordances as ``load_scene_grid`` reads them, cached."""
    if name not in _GRIDS:
        room = build_preset(name)
        grid = bake_scene_grid([(o.name, o.label, f"/Shot/Scene/{o.name}", o.world_meshes()) for o in room.objects],
                               bounds=room.bounds)
        for obj in room.objects:
            if obj.affordance is not None:
                grid.object(obj.name).affordance = {
                    "kinds": list(obj.affordance.kinds), "seat_height_m": float(obj.affordance.seat_height_m),
                    "surface": np.asarray(obj.affordance.surface, float), "facing": np.asarray(obj.affordance.facing, float)}
        _GRIDS[name] = grid
    return _GRIDS[name]


def rng_factory(character, index):
    """Return the generator for (character, order index) with a fixed seed."""
    return np.random.default_rng([11, sum(map(ord, character)), index + 1])
