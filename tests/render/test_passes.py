"""The separate AOV pass, one-frame renders of an open stage, and the flicker metric (issue 16)."""
from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

from pipeline.errors import RenderError
from pipeline.render.job import render_still
from pipeline.render.stability import static_flicker, static_pixels
from pipeline.render.translate import AOV_CHANNELS, StageScene
from pipeline.usdio.open import open_stage

RES = (64, 36)


@pytest.fixture(scope="module")
def scene(tiny_shot_path):
    return StageScene(open_stage(tiny_shot_path), 0, RES, aovs=True)


def test_aov_pass_matches_mitsubas_aov_integrator(scene):
    # The old way: one aov integrator wrapped around path, every sample.
    wrapped = scene.mi.load_dict({"type": "aov", "aovs": AOV_CHANNELS,
                                  "image": {"type": "path", "max_depth": 6}})
    old = np.array(scene.mi.render(scene.scene, integrator=wrapped, spp=16, seed=3))
    new = scene.render(16, seed=3)
    assert new.shape == old.shape == (RES[1], RES[0], 9)
    # The same samples: the same albedo and normals, and the same colour.
    np.testing.assert_allclose(new[..., 3:9], old[..., 3:9], atol=1e-5)
    np.testing.assert_allclose(new[..., :3], old[..., :3], rtol=1e-4, atol=1e-5)


def test_aov_pass_needs_a_scene_with_aovs(tiny_shot_path):
    plain = StageScene(open_stage(tiny_shot_path), 0, (8, 8))
    assert plain.render(2).shape == (8, 8, 3)
    with pytest.raises(RenderError, match="aovs=True"):
        plain.render_aovs(1)


def test_render_still_of_a_muted_stage(tiny_shot_path):
    stage = open_stage(tiny_shot_path)
    pixels, info = render_still(stage, 0, res=(32, 18), spp=4)
    assert pixels.shape == (18, 32, 3) and pixels.dtype == np.uint8 and pixels.max() > 0
    assert info["color"].shape == (18, 32, 3) and info["timings"]["render_s"] > 0
    with pytest.raises(RenderError, match="must be >= 1"):
        render_still(stage, 0, res=(32, 18), spp=0)


def test_static_pixels_exclude_what_moved_and_its_margin():
    still = np.zeros((20, 20, 6))
    moved = still.copy()
    moved[5:8, 5:8, 0] = 1.0
    mask = static_pixels(still, moved, margin=2)
    assert not mask[3:10, 3:10].any() and mask[:3].all() and mask[11:].all()
    assert static_pixels(still, still).all()


def test_flicker_is_zero_for_a_still_and_grows_with_noise():
    rng = np.random.default_rng(0)
    frame = rng.integers(0, 256, (16, 16, 3), dtype=np.uint8)
    masks = [np.ones((16, 16), bool)] * 2
    assert static_flicker([frame, frame, frame], masks) == 0.0
    noisy = [np.clip(frame + rng.normal(0, s, frame.shape), 0, 255).astype(np.uint8)
             for s in (8, 8, 8)]
    noisier = [np.clip(frame + rng.normal(0, s, frame.shape), 0, 255).astype(np.uint8)
               for s in (24, 24, 24)]
    assert 0.0 < static_flicker(noisy, masks) < static_flicker(noisier, masks)
    # Change confined to masked-out pixels is not flicker.
    moved = frame.copy()
    moved[:4] = 255 - moved[:4]
    mask = np.ones((16, 16), bool)
    mask[:4] = False
    assert static_flicker([frame, moved], [mask]) == 0.0
    with pytest.raises(RenderError, match="static camera"):
        static_flicker([frame, moved], [np.zeros((16, 16), bool)])


def test_flicker_of_real_frames_with_a_still_camera(scene):
    # Same seed: the same noise on every frame, so static pixels do not change at all;
    # a new seed per frame: noise changes, and the metric sees it.
    from pipeline.render.image import display_image

    aovs = [scene.render_aovs(1, seed=0) for _ in range(2)]
    masks = [static_pixels(aovs[0], aovs[1])]
    assert masks[0].mean() > 0.9
    same = [display_image(scene.render(4, seed=1)[..., :3]) for _ in range(2)]
    fresh = [display_image(scene.render(4, seed=s)[..., :3]) for s in (1, 2)]
    assert static_flicker(same, masks) == 0.0
    assert static_flicker(fresh, masks) > 0.005


def test_denoiser_loads_without_torch():
    code = ("import sys, numpy as np; from pipeline.render.denoise import denoise; "
            "c = np.full((8, 8, 3), 0.5, np.float32); out = denoise(c, c, c); "
            "assert out.shape == (8, 8, 3) and abs(float(out.mean()) - 0.5) < 0.05; "
            "assert 'torch' not in sys.modules; import torch")
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
