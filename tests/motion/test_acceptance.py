"""Issue 5 acceptance on hand-written walk/sit/lie plots in the three presets, measured on what the
stage plays: the motion with the feet layer's planted supports (issue 19 §6 gates skate there)."""
import dataclasses

import numpy as np
import pytest

from pipeline.augment.feet import plant_feet
from pipeline.metrics.report import shot_metrics, threshold_breaches
from pipeline.motion.module import animate_cast

from bench.scenarios.presets import rng_factory
from bench.scenarios.plots import orders_for


@pytest.mark.parametrize("preset", ["living_room", "bedroom", "cafe"])
def test_walk_sit_lie_meet_thresholds(preset, body, grids):
    grid = grids(preset)
    results = animate_cast({"Jack": orders_for(grid, preset)}, {"Jack": body}, grid, 30.0, rng_factory)
    motion, frames = results["Jack"]
    planted, _ = plant_feet(body, motion.joint_rotations, motion.root_translation)
    played = dataclasses.replace(motion, joint_rotations=planted)
    report = shot_metrics({"Jack": played}, {"Jack": body}, grid)
    values = report["per_character"]["Jack"]
    assert values["FS"] <= 1e-4
    assert values["FP"] <= 0.005
    assert values["HSP"] <= 0.5
    assert values["sit_success"] == 1.0
    assert values["goal_reached"] == 1.0
    assert threshold_breaches(report) == []  # the skate gate included
    # Orders tile the timeline and every segment names its order.
    assert frames[0][0] == 0 and frames[-1][1] == motion.frames
    assert all(a[1] == b[0] for a, b in zip(frames[:-1], frames[1:]))
    assert {s.order_index for s in motion.segments} == set(range(len(frames)))
    # No teleport: the root never jumps more than a walking step per frame.
    assert np.linalg.norm(np.diff(motion.root_translation, axis=0), axis=1).max() < 0.08
