"""The scene module on corpus files: a Y-up centimetre USD referenced in place composes in
the shot's Z-up metres, and a pushed-in chair is pulled out by a translate in the scene layer."""
import numpy as np
from pxr import Usd

from pipeline.graph import build
from pipeline.modules import registry
from pipeline.scene.arrange import pull_out_tucked_seats
from pipeline.scene.importers import load_scene_file
from pipeline.scene.load import load_scene_grid
from pipeline.shot import Shot, ShotParams, create_shot

SEED = 3  # usdc, Y-up, centimetres; a desk chair pushed in


def test_y_up_centimetre_usd_composes_in_metres_with_pulled_chair(corpus, tmp_path):
    path, scene, _ = corpus(SEED)
    assert (scene.suffix, scene.up, scene.meters_per_unit) == (".usdc", "y", 0.01)
    shot = create_shot(tmp_path / "shot.usda", ShotParams(scene_asset=path.resolve()))
    build(Shot(shot), registry(), only=["scene"])
    stage = Usd.Stage.Open(str(shot))
    grid = load_scene_grid(stage)
    room = load_scene_file(path)
    pulls, _ = pull_out_tucked_seats(room)
    assert pulls
    composed = {o.name: o.bounds for o in grid.objects}
    for obj in room.objects:
        assert np.allclose(composed[obj.name], obj.world_bounds(), atol=2e-3), obj.name
    notes = stage.GetPrimAtPath("/Shot/Scene").GetAttribute("crafter:notes").Get()
    assert any("pulled out" in note for note in notes)
