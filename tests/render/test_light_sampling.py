"""Light sampling weights: each emitter by its power, a dome by how much of it the camera can see."""
from __future__ import annotations

import math

import numpy as np
from pxr import Gf, UsdLux

from pipeline.render.lights import luminance
from pipeline.render.translate import StageScene
from pipeline.usdio.open import open_stage
from tests.render.stages import bind, box, camera, new_stage, preview_material, write_latlong


def test_weights_are_powers_and_an_open_dome_counts(tiny_shot_path):
    scene = StageScene(open_stage(tiny_shot_path), 0, (16, 9))
    weights = sorted(e.sampling_weight() for e in scene.scene.emitters())
    key = math.pi * 1.0 * luminance(6.0 * np.array([1.0, 0.95, 0.85]))  # 1 m2 rect, intensity 6
    panel = math.pi * 0.6 * 0.3 * luminance((6.0, 5.5, 4.5))  # the emissive card, 0.18 m2
    assert any(abs(w - key) < 1e-3 * key for w in weights), weights
    assert any(abs(w - panel) < 1e-3 * panel for w in weights), weights
    # The camera stands off the floor's edge: floor and wall block a little of the sky, and the
    # dome is sampled too.
    assert 0.8 < scene.openness(scene.view) < 0.98
    assert len(weights) == 3 and min(weights) > 0


def _closed_room(path, with_dome: bool):
    stage = new_stage(path)
    # A box room seen from inside: both faces render (UsdPreviewSurface meshes are two-sided here).
    room = box(stage, "/Shot/Scene/Room", [-2, -2, 0], [2, 2, 2.5])
    room.CreateDoubleSidedAttr(True)
    bind(room, preview_material(stage, "/Shot/Scene/Looks/Room", (0.6, 0.6, 0.6), roughness=1.0))
    if with_dome:
        write_latlong(path.parent / "sky.exr", bright=8.0, base=0.3)
        UsdLux.DomeLight.Define(stage, "/Shot/Lights/Dome").CreateTextureFileAttr("./sky.exr")
    rect = UsdLux.RectLight.Define(stage, "/Shot/Lights/Key")
    rect.CreateIntensityAttr(6.0)
    rect.AddTranslateOp().Set(Gf.Vec3d(0, 0, 2.4))
    camera(stage, "/Shot/Cameras/Wide", eye=[1.5, -1.5, 1.5], target=[0, 0.5, 0.7])
    stage.GetRootLayer().Save()
    return StageScene(stage, 0, (32, 18))


def test_a_dome_outside_a_closed_room_is_never_sampled_and_nothing_changes(tmp_path):
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    lit = _closed_room(tmp_path / "a" / "room.usda", with_dome=True)
    alone = _closed_room(tmp_path / "b" / "room.usda", with_dome=False)
    assert lit.openness(lit.view) == 0.0
    assert sorted(e.sampling_weight() for e in lit.scene.emitters())[0] == 0.0
    with_dome, without = lit.render(256, seed=1).mean(), alone.render(256, seed=2).mean()
    assert with_dome > 0 and abs(with_dome - without) < 0.02 * without, (with_dome, without)
