"""Gait figures (pipeline.metrics.gait) on the DeepMimic walk clips, and on our locomotion."""
import numpy as np
import pytest

from pipeline.metrics.gait import aligned_rms, gait_figures, heel_strikes, knee_flexion, misses, walking_runs
from pipeline.motion.mocap import WALK_CLIPS, load_clip


@pytest.fixture(scope="module")
def mocap():
    return {name: load_clip(name, loops=4) for name in WALK_CLIPS}


def test_knee_flexion_of_straight_and_right_angled_legs():
    hips = np.array([[0.0, 0.0, 1.0], [0.0, 0.0, 1.0]])
    knees = np.array([[0.0, 0.0, 0.5], [0.0, 0.0, 0.5]])
    ankles = np.array([[0.0, 0.0, 0.0], [0.0, 0.5, 0.5]])
    assert np.allclose(knee_flexion(hips, knees, ankles), [0.0, 90.0], atol=1e-9)


def test_mocap_walk_figures_match_the_issue_table(mocap):
    """Issue 14's mocap column: heel strike 3.3-3.4 deg, swing peak 75-78 deg, pelvis 2.8-3.2 cm, 1.24 m stride."""
    clip = mocap["humanoid3d_walk.txt"]
    figures = gait_figures(clip.pelvis, clip.hips, clip.knees, clip.ankles, clip.fps)
    assert figures["knee_p2_deg"] == pytest.approx(3.4, abs=0.1)
    assert figures["knee_p98_deg"] == pytest.approx(77.8, abs=0.5)
    assert figures["pelvis_range_cm"] == pytest.approx(2.8, abs=0.1)
    assert figures["stride_m"] == pytest.approx(1.24, abs=0.01)
    assert figures["period_s"] == pytest.approx(1.27, abs=0.04)
    # Heel strikes are where the knee is straightest, once a stride per foot.
    assert figures["knee_at_strike_deg"] == pytest.approx(figures["knee_p2_deg"], abs=1.0)
    assert figures["strides"] == 6
    assert misses(figures) == []


def test_the_two_mocap_walks_agree_within_the_rms_target(mocap):
    reference = gait_figures(*_figures_args(mocap["humanoid3d_walk.txt"]))["knee_cycle"]
    other = gait_figures(*_figures_args(mocap["walker/0walk_forward.txt"]), reference_cycle=reference)
    assert other["knee_rms_deg"] < 5.0
    assert aligned_rms(np.roll(reference, 17), reference) == pytest.approx(0.0, abs=1e-9)


def test_walking_runs_and_strikes_on_the_tiled_clip(mocap):
    clip = mocap["humanoid3d_walk.txt"]
    # One run: all of it but the ends, where the smoothed speed sees the clip stop.
    (start, end), = walking_runs(clip.pelvis, clip.fps)
    assert start <= 10 and end >= len(clip.pelvis) - 10
    strikes = heel_strikes(clip.ankles[:, 0], clip.pelvis, clip.fps)
    assert np.allclose(np.diff(strikes), 38)


def _figures_args(clip):
    return clip.pelvis, clip.hips, clip.knees, clip.ankles, clip.fps
