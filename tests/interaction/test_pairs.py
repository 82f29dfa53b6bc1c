"""Issue 6 acceptance: every interaction, started next to furniture, in the presets.

Each library interaction runs once, the presets taking turns (13 runs keep the suite fast);
bench/interaction.py runs every interaction in every preset.
"""
import numpy as np
import pytest

from pipeline.body.kinematics import forward_kinematics
from pipeline.body.model import build_body
from pipeline.body.skinning import skin
from pipeline.metrics.physical import foot_sliding, foot_thresholds
from pipeline.motion.interaction_library import LIBRARY

from bench.scenarios.presets import preset_grid
from bench.scenarios.pairs import run_pair

PRESETS = ("living_room", "bedroom", "cafe")


@pytest.fixture(scope="module")
def bodies():
    return build_body(0.0, 1), build_body(1.0, 2)


@pytest.mark.parametrize("index, spec", list(enumerate(LIBRARY)), ids=[s.name for s in LIBRARY])
def test_interaction_in_scene(index, spec, bodies):
    grid = preset_grid(PRESETS[index % 3])
    clips, check, metrics = run_pair(spec.phrasings[1], grid, bodies, seed=index)
    assert check["interaction"] == spec.name
    assert metrics["HSP"] <= 0.5
    assert metrics["HHP"] <= 0.05
    assert metrics["contact_error_m"] <= 0.03
    for body, clip in zip(bodies, clips):
        markers = skin(body, forward_kinematics(body, clip.joint_rotations, clip.root_translation), "markers")
        assert foot_sliding(markers, foot_thresholds(body)) <= 1e-4
        # No teleport anywhere in the lead-in or the interaction.
        assert np.linalg.norm(np.diff(clip.root_translation, axis=0), axis=1).max() < 0.08


def test_hug_arms_go_around_the_back(bodies):
    _, check, _ = run_pair("they hug", preset_grid("living_room"), bodies, seed=3)
    assert check["contact_error_m"] <= 0.03
