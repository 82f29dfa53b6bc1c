"""bench.image_error on a real render (the demo's committed 320x180 frames): identical images
score perfect, blur is not rewarded, a shifted frame scores badly, bad inputs are refused."""
from pathlib import Path

import numpy as np
import pytest
from PIL import Image
from scipy.ndimage import gaussian_filter

from bench.image_error import compare, ssim_map

FRAMES = Path(__file__).resolve().parents[2] / "stages" / "demo" / "hug_frames.png"


@pytest.fixture(scope="module")
def frame() -> np.ndarray:
    """The first 320x180 frame of the demo's hug strip, (180, 320, 3) uint8."""
    with Image.open(FRAMES) as strip:
        return np.asarray(strip.convert("RGB"))[:, :320]


def _to_uint8(pixels: np.ndarray) -> np.ndarray:
    return np.clip(np.round(pixels), 0, 255).astype(np.uint8)


def _blurred(frame: np.ndarray, sigma_px: float) -> np.ndarray:
    return _to_uint8(gaussian_filter(frame.astype(np.float64), (sigma_px, sigma_px, 0)))


def _noisy(frame: np.ndarray, sigma_levels: float) -> np.ndarray:
    noise = np.random.default_rng(16).normal(0.0, sigma_levels, frame.shape)
    return _to_uint8(frame + noise)


def test_identical_images_score_perfect(frame):
    errors = compare(frame, frame.copy())
    assert errors["ssim"] == pytest.approx(1.0, abs=1e-12)
    assert errors["ssim_error"] == pytest.approx(0.0, abs=1e-12)
    assert errors["mae"] == 0.0


@pytest.mark.parametrize("blur_px, noise_levels", [(1.0, 2.0), (1.5, 3.0)])
def test_blur_scores_worse_than_noise_of_larger_mean_error(frame, blur_px, noise_levels):
    blurred, noisy = compare(_blurred(frame, blur_px), frame), compare(_noisy(frame, noise_levels), frame)
    # Mean absolute error prefers the blur (the reason it is not enough on its own) ...
    assert blurred["mae"] < noisy["mae"]
    # ... SSIM does not.
    assert blurred["ssim"] < noisy["ssim"]


def test_shifted_frame_scores_badly(frame):
    shifted = compare(frame[:, 6:-2], frame[:, 8:])  # the same frame moved by 2 px
    slightly_noisy = compare(_noisy(frame, 2.0), frame)
    assert shifted["ssim"] < 0.9
    assert shifted["ssim"] < slightly_noisy["ssim"]
    assert shifted["mae"] > slightly_noisy["mae"]


def test_linear_radiance_goes_through_the_display_transform(frame):
    radiance = np.full((32, 32, 3), 0.18, dtype=np.float32)
    brighter = radiance * 1.5
    errors = compare(brighter, radiance)
    assert 0.0 < errors["ssim"] < 1.0 and errors["mae"] > 0.05


def test_ssim_is_symmetric_and_bounded(frame):
    noisy = _noisy(frame, 8.0).astype(np.float64)[..., 1] / 255.0
    clean = frame.astype(np.float64)[..., 1] / 255.0
    forward, backward = ssim_map(noisy, clean), ssim_map(clean, noisy)
    assert forward.shape == (170, 310)
    assert np.allclose(forward, backward) and forward.min() >= -1.0 and forward.max() <= 1.0


def test_mismatched_or_malformed_images_are_refused(frame):
    with pytest.raises(ValueError, match="differ in shape"):
        compare(frame[:, :300], frame)
    with pytest.raises(ValueError, match=r"\(h, w, 3\)"):
        compare(frame[..., 0], frame[..., 0])
    with pytest.raises(ValueError, match="neither uint8"):
        compare(frame.astype(np.int32), frame.astype(np.int32))


def test_flip_ranks_like_ssim(frame):
    pytest.importorskip("flip_evaluator", reason="FLIP is in the [bench] extra (make bench installs it)")
    assert compare(frame, frame, flip=True)["flip"] == 0.0
    blurred = compare(_blurred(frame, 1.5), frame, flip=True)
    noisy = compare(_noisy(frame, 3.0), frame, flip=True)
    shifted = compare(frame[:, 6:-2], frame[:, 8:], flip=True)
    assert blurred["flip"] > noisy["flip"]
    assert shifted["flip"] > blurred["flip"]
