"""The sitcom rig: where its lights go, what the lighting layer authors, and how it exposes."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from pxr import Gf, Usd, UsdGeom, UsdLux

from pipeline.cast.build import cast_characters
from pipeline.lighting.rig import audience_direction, sitcom_rig
from pipeline.render.denoise import denoise, split_channels
from pipeline.render.exposure import BACKGROUND_RANGE, SKIN_RANGE, exposure_report
from pipeline.render.image import display_image
from pipeline.render.translate import StageScene

ROOM = np.array([[-3.0, -2.5, 0.0], [3.0, 2.5, 2.6]])


def test_audience_is_the_wall_the_seats_face():
    assert audience_direction([np.array([0.0, -1.0, 0.0]), np.array([1.0, 0.0, 0.0])]).tolist() == [0.0, -1.0]
    assert audience_direction([np.array([0.9, 0.3, 0.0])]).tolist() == [1.0, 0.0]
    assert audience_direction([]).tolist() == [0.0, -1.0]


def test_key_and_fill_light_the_set_from_the_audience_side_and_the_back_from_upstage():
    lights = {light.name: light for light in sitcom_rig(ROOM, np.array([0.0, -1.0]), [np.array([[1.3, 2.0, 0.0], [1.6, 2.3, 1.7]])])}
    assert sorted(lights) == ["Back", "Fill", "Key", "Practical_01"]
    for light in lights.values():
        position = light.transform[:3, 3]
        assert np.all(position >= ROOM[0]) and np.all(position <= ROOM[1]), light.name
    key, fill, back = lights["Key"], lights["Fill"], lights["Back"]
    assert key.transform[1, 3] < -1.5 and fill.transform[1, 3] < -1.5 and back.transform[1, 3] > 1.5
    assert key.transform[0, 3] * fill.transform[0, 3] < 0  # either side of the audience
    assert fill.intensity < 0.5 * key.intensity
    target = np.array([0.0, 0.0, 1.2])
    for light in (key, fill):
        towards = target - light.transform[:3, 3]
        assert -light.transform[:3, 2] @ towards / np.linalg.norm(towards) > 0.999  # emits along -Z at people
    assert lights["Practical_01"].kelvin < 3000 and lights["Practical_01"].transform[2, 3] < 1.7


def test_lighting_layer_authors_the_rig_and_replaces_the_lamps_bulb(lit_shot):
    stage = Usd.Stage.Open(str(lit_shot))
    for name in ("Key", "Fill", "Back"):
        light = UsdLux.RectLight(stage.GetPrimAtPath(f"/Shot/Lights/{name}"))
        assert light and light.GetIntensityAttr().Get() > 0
    assert UsdLux.SphereLight(stage.GetPrimAtPath("/Shot/Lights/Practical_01"))
    assert not stage.GetPrimAtPath("/Shot/Lights/Lamp_Bulb").IsActive()
    muted = Usd.Stage.Open(str(lit_shot))
    muted.MuteLayer(str((lit_shot.parent / "shot.layers" / "lights.usda").resolve()))
    assert muted.GetPrimAtPath("/Shot/Lights/Lamp_Bulb").IsActive() and not muted.GetPrimAtPath("/Shot/Lights/Key")


def _render(shot: Path, mute: bool, res=(128, 72), spp=8):
    stage = Usd.Stage.Open(str(shot))
    if mute:
        stage.MuteLayer(str((shot.parent / "shot.layers" / "lights.usda").resolve()))
    stage.SetEditTarget(stage.GetSessionLayer())
    for name, (x, y, turn) in (("Jack", (-0.6, -0.4, -20.0)), ("Amy", (0.55, -0.6, 25.0))):
        xform = UsdGeom.Xformable(stage.GetPrimAtPath(f"/Shot/Cast/{name}"))
        xform.AddTranslateOp().Set(Gf.Vec3d(x, y, 0.0))
        xform.AddRotateZOp().Set(turn)
    camera = UsdGeom.Camera.Define(stage, "/Shot/TestCamera")
    camera.CreateFocalLengthAttr(18.0)
    camera.CreateHorizontalApertureAttr(36.0)
    camera.CreateVerticalApertureAttr(36.0 * res[1] / res[0])
    camera.CreateClippingRangeAttr(Gf.Vec2f(0.05, 100.0))
    look = Gf.Matrix4d().SetLookAt(Gf.Vec3d(0.3, -2.3, 1.45), Gf.Vec3d(0.0, 0.3, 1.0), Gf.Vec3d(0, 0, 1))
    UsdGeom.Xformable(camera).AddTransformOp().Set(look.GetInverse())
    scene = StageScene(stage, 0, res, camera="/Shot/TestCamera", aovs=True)
    color, albedo, normal = split_channels(scene.render(spp, seed=3))
    characters = cast_characters({"Jack": 0.0, "Amy": 1.0}, 0)
    skin = [c.palette["skin"] for c in characters]
    looks = skin + [s.colour for c in characters for g in c.garments for s, _ in g.parts] + \
        [c.palette[k] for c in characters for k in ("hair", "shirt", "trousers", "shoes")]
    return exposure_report(display_image(denoise(color, albedo, normal)), albedo, skin, looks)


def test_skin_and_set_sit_high_key_on_the_display_and_skin_never_clips(lit_shot):
    lit = _render(lit_shot, mute=False)
    assert lit["skin_pixels"] > 100 and lit["character_pixels"] > 500
    assert SKIN_RANGE[0] <= lit["skin_median"] <= SKIN_RANGE[1], lit
    assert BACKGROUND_RANGE[0] <= lit["background_median"] <= BACKGROUND_RANGE[1], lit
    assert lit["skin_clipped"] < 0.01, lit
    unlit = _render(lit_shot, mute=True)
    # The scene's own lights alone (the look before the rig) leave skin a stop darker.
    assert lit["skin_median"] > unlit["skin_median"] + 0.15, (lit, unlit)
    print(f"\nskin median {unlit['skin_median']:.3f} -> {lit['skin_median']:.3f}, background "
          f"{unlit['background_median']:.3f} -> {lit['background_median']:.3f}")
