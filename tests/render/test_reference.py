"""Statistical image test of whole frames against committed high-spp references.

The reference for each frame is the mean of ``PASSES`` independent renders of ``TEST_SPP``
samples (so ``PASSES * TEST_SPP`` spp in all) plus the per-pixel variance of one such render.
A test render at ``TEST_SPP`` then gives per-pixel z-scores; the translation passes when
nearly all of them are small. A failure writes a diff image beside the test's output.
Regenerate deliberately: ``pytest tests/render --update-render-references``.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from pipeline.render.image import (UNTONEMAPPED_VIEW, display_image, read_exr, write_exr,
                                   write_png)
from pipeline.render.job import render_shot
from pipeline.render.translate import StageScene
from pipeline.usdio.open import open_stage

REFERENCE_DIR = Path(__file__).parent / "reference"
RESOLUTION = (64, 36)
TEST_SPP = 64
PASSES = 16
FRAMES = (0, 1)
Z_LIMIT = 4.0
MAX_OUTLIER_FRACTION = 0.005


def _reference_paths(frame: int) -> tuple[Path, Path]:
    return REFERENCE_DIR / f"tiny.{frame:04d}.mean.exr", REFERENCE_DIR / f"tiny.{frame:04d}.var.exr"


def _write_references(shot: Path) -> None:
    scene = StageScene(open_stage(shot), FRAMES[0], RESOLUTION)
    for frame in FRAMES:
        scene.set_time(frame)
        passes = np.stack([scene.render(TEST_SPP, seed=1000 + 97 * frame + i)[..., :3]
                           for i in range(PASSES)])
        mean_path, var_path = _reference_paths(frame)
        write_exr(mean_path, passes.mean(axis=0), {"spp": TEST_SPP * PASSES, "frame": frame})
        write_exr(var_path, passes.var(axis=0, ddof=1), {"spp": TEST_SPP, "frame": frame})


def z_scores(image: np.ndarray, mean: np.ndarray, variance: np.ndarray) -> np.ndarray:
    """Return per-pixel z-scores of ``image`` against a reference mean and one-render variance.

    The variance gets the reference's own variance (``variance / PASSES``) and a floor for
    half-float rounding (about 1e-3 relative) so flat, noise-free pixels do not divide by 0.
    """
    floor = (1e-3 * np.abs(mean) + 1e-4) ** 2
    return (image - mean) / np.sqrt(variance * (1 + 1 / PASSES) + floor)


def test_frames_match_reference(tiny_shot_path, tmp_path, update_references):
    if update_references:
        _write_references(tiny_shot_path)
    summary = render_shot(tiny_shot_path, frames=range(0, 2), res=RESOLUTION, spp=TEST_SPP,
                          denoise=False, out_dir=tmp_path)
    assert summary["rendered"] == [0, 1]
    for frame, exr in zip(FRAMES, summary["exr"]):
        mean_path, var_path = _reference_paths(frame)
        assert mean_path.is_file(), "no reference; run pytest --update-render-references"
        image, metadata = read_exr(Path(exr))
        mean, variance = read_exr(mean_path)[0], read_exr(var_path)[0]
        z = z_scores(image, mean, variance)
        outliers = float(np.mean(np.abs(z) > Z_LIMIT))
        relative = float(np.mean(np.abs(image - mean)) / np.mean(mean))
        if outliers > MAX_OUTLIER_FRACTION or relative > 0.1:
            diff = np.clip(np.abs(z).max(axis=2) / Z_LIMIT, 0, 1)
            heat = np.stack([diff, np.zeros_like(diff), 1 - diff], axis=2)
            write_png(tmp_path / f"diff.{frame:04d}.png", (heat * 255).astype(np.uint8))
            write_png(tmp_path / f"reference.{frame:04d}.png", display_image(mean))
        assert outliers <= MAX_OUTLIER_FRACTION, (
            f"frame {frame}: {outliers:.1%} pixels beyond {Z_LIMIT} sigma; see {tmp_path}/diff.*")
        assert relative <= 0.1, f"frame {frame}: mean relative error {relative:.3f}"


@pytest.fixture(scope="module")
def rendered_frame(tiny_shot_path, tmp_path_factory):
    out = tmp_path_factory.mktemp("linear")
    summary = render_shot(tiny_shot_path, frames=range(0, 1), res=RESOLUTION, spp=8,
                          denoise=True, out_dir=out, camera="/Shot/Cameras/Wide")
    return summary, Path(summary["exr"][0]), Path(summary["png"][0])


def test_exr_is_linear_half_float_with_metadata(rendered_frame):
    import OpenImageIO as oiio

    summary, exr, _ = rendered_frame
    image, metadata = read_exr(exr)
    assert image.shape == (36, 64, 3)
    assert image.max() > 1.0, "the glowing panel (radiance 6) must stay above 1 in linear EXR"
    spec = oiio.ImageInput.open(str(exr)).spec()
    assert spec.format == oiio.HALF
    assert metadata["shot"] == "shot" and metadata["frame"] == 0 and metadata["spp"] == 8
    assert metadata["camera"] == "/Shot/Cameras/Wide"
    assert metadata["stageHash"] == summary["stage_hash"] and len(metadata["stageHash"]) == 64


def test_png_is_display_referred(rendered_frame):
    from PIL import Image

    _, exr, png = rendered_frame
    pixels = np.asarray(Image.open(png).convert("RGB")).astype(int)
    expected = display_image(read_exr(exr)[0]).astype(int)
    assert np.abs(pixels - expected).max() <= 1
    assert 200 < pixels.max() < 255  # the radiance-6 panel: bright, rolled off, not clipped
    grey = display_image(np.full((1, 1, 3), 0.18, np.float32), UNTONEMAPPED_VIEW)
    assert abs(grey[0, 0, 0] / 255 - 0.461) < 0.005  # sRGB transfer: 0.18 -> 0.46
    aces = display_image(np.array([[[0.18] * 3, [4.0] * 3]], np.float32))
    assert 0.3 < aces[0, 0, 0] / 255 < 0.4 and aces[0, 1, 0] < 255  # ACES 2.0 SDR rolls off


def test_display_matches_colour_science():
    import colour
    import PyOpenColorIO as OCIO

    from pipeline.render.image import DEFAULT_VIEW, DISPLAY, OCIO_CONFIG, SCENE_LINEAR

    linear = np.random.default_rng(0).uniform(0, 3, (8, 8, 3)).astype(np.float32)
    expected = colour.io.process_image_OpenColorIO(
        linear, SCENE_LINEAR, DISPLAY, DEFAULT_VIEW, OCIO.TRANSFORM_DIR_FORWARD, config=OCIO_CONFIG)
    expected = (np.clip(expected, 0, 1) * 255 + 0.5).astype(np.uint8)
    assert np.abs(display_image(linear).astype(int) - expected.astype(int)).max() <= 1
