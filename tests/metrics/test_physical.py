"""FS, FP, HSP, HHP on synthetic inputs with known answers."""
import numpy as np

from pipeline.body.markers import FOOT_MARKER_INDICES
from pipeline.metrics.physical import (foot_penetration, foot_sliding, human_penetration, scene_penetration,
                                       winding_numbers)
from pipeline.scene.sdf import SdfGrid

CUBE_V = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], float)
CUBE_F = np.array([[0, 2, 3], [0, 3, 1], [4, 5, 7], [4, 7, 6], [0, 1, 5], [0, 5, 4],
                   [2, 6, 7], [2, 7, 3], [0, 4, 6], [0, 6, 2], [1, 3, 7], [1, 7, 5]])


def _feet(frames, z=0.0):
    markers = np.zeros((frames, 67, 3))
    markers[:, :, 2] = 1.0
    markers[:, list(FOOT_MARKER_INDICES), 2] = z
    return markers


def test_winding_number_inside_outside():
    w = winding_numbers(np.array([[0.5, 0.5, 0.5], [2.0, 0.5, 0.5]]), CUBE_V, CUBE_F)
    assert np.allclose(np.abs(w), [1.0, 0.0], atol=1e-9)


def test_foot_sliding_counts_only_low_slow_markers():
    thresholds = np.zeros(6)
    still = _feet(20)
    assert foot_sliding(still, thresholds) == 0.0
    sliding = _feet(20)
    sliding[:, list(FOOT_MARKER_INDICES), 0] = np.arange(20)[:, None] * 0.01  # 1 cm/frame, on the floor
    assert np.isclose(foot_sliding(sliding, thresholds), 1e-4 / 3)
    lifted = sliding.copy()
    lifted[:, list(FOOT_MARKER_INDICES), 2] = 0.05  # in the air: no contact
    assert foot_sliding(lifted, thresholds) == 0.0


def test_foot_penetration_depth():
    assert foot_penetration(_feet(10, 0.0), np.zeros(6)) == 0.0
    assert np.isclose(foot_penetration(_feet(10, -0.01), np.zeros(6)), 0.01)


def test_scene_penetration_counts_markers_inside():
    values = np.ones((4, 4, 4), np.float32)
    values[:2] = -1.0
    sdf = SdfGrid(values=values, origin=np.zeros(3), cell=1.0)
    markers = np.full((3, 67, 3), 3.0)
    markers[0, :5, 0] = 0.0
    assert np.isclose(scene_penetration(markers, sdf), 5 / 3)


def test_human_penetration_zero_apart_positive_overlapping():
    a = np.repeat(CUBE_V[None], 20, axis=0)
    apart = human_penetration(a, CUBE_F, a + [3.0, 0, 0], CUBE_F)
    assert apart == 0.0
    inner_v = np.vstack([CUBE_V * 0.5 + 0.25, [[0.5, 0.5, 0.5]]])
    overlap = human_penetration(a, CUBE_F, np.repeat(inner_v[None], 20, axis=0), CUBE_F)
    assert overlap > 0.0
