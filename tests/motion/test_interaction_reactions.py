"""Issue 14 §4: a pushed, punched or slapped receiver reacts with a step and recovers, feet not sliding.

In the clean choreography the receiver's right foot steps back at the hit and in again, the hips go
back over the stepping foot and return; the feet markers in contact keep still (FS, skate speed).
"""
import numpy as np
import pytest

from pipeline.body.kinematics import forward_kinematics
from pipeline.body.markers import FOOT_MARKER_INDICES
from pipeline.body.model import build_body
from pipeline.body.skinning import skin
from pipeline.metrics.physical import foot_sliding, foot_thresholds, skate_speeds
from pipeline.motion.interaction import REACTION_STEP_M, choreograph
from pipeline.motion.interaction_library import BY_NAME

#: Feet markers in contact move slower than this on 99% of their frames, cm/s (the brief's skate gate).
SKATE_P99_CM_S = 2.0


@pytest.fixture(scope="module")
def bodies():
    return build_body(0.0, 1), build_body(1.0, 2)


@pytest.mark.parametrize("name", sorted(REACTION_STEP_M))
def test_the_receiver_steps_back_and_recovers(name, bodies):
    choreo = choreograph(BY_NAME[name], bodies, 1.0, 1.0, 30.0, np.random.default_rng(3))
    body, rotations, root = bodies[1], choreo.rotations[1], choreo.roots[1]
    markers = skin(body, forward_kinematics(body, rotations, root), "markers")
    toward_a = (choreo.xy[0] - choreo.xy[1]) / np.linalg.norm(choreo.xy[0] - choreo.xy[1])
    # The right foot (RHEE) goes back by the step and comes back in; the left stays.
    heel = markers[:, body.marker_names.index("RHEE"), :2] @ toward_a
    other = markers[:, body.marker_names.index("LHEE"), :2] @ toward_a
    assert heel[0] - heel.min() >= 0.8 * REACTION_STEP_M[name]
    assert abs(heel[-1] - heel[0]) < 0.01 and np.ptp(other) < 0.01
    # The hips follow the weight back (after the hit) and return.
    hips = root[:, :2] @ toward_a
    assert hips[0] - hips.min() >= 0.4 * REACTION_STEP_M[name] and abs(hips[-1] - hips[0]) < 0.01
    assert np.argmin(hips) > choreo.key_frame - 6
    # No sliding: the feet in contact keep still.
    assert foot_sliding(markers, foot_thresholds(body)) <= 1e-5
    speeds = skate_speeds(markers, foot_thresholds(body), 30.0)
    assert len(speeds) and np.percentile(speeds, 99) <= SKATE_P99_CM_S, np.percentile(speeds, 99)


def test_a_hug_leans_the_weight_in(bodies):
    choreo = choreograph(BY_NAME["hug"], bodies, 1.0, 1.0, 30.0, np.random.default_rng(3))
    for k in range(2):
        toward = (choreo.xy[1 - k] - choreo.xy[k]) / np.linalg.norm(choreo.xy[1 - k] - choreo.xy[k])
        hips = choreo.roots[k][:, :2] @ toward
        assert hips[choreo.key_frame] - hips[0] >= 0.03
        feet = skin(bodies[k], forward_kinematics(bodies[k], choreo.rotations[k], choreo.roots[k]), "markers")
        assert np.ptp(feet[:, list(FOOT_MARKER_INDICES), :2], axis=0).max() < 1e-3  # the feet stay planted


def test_a_slap_steps_out_away_from_the_cheek(bodies):
    # The left cheek is hit: the head goes to the receiver's right, and so does its right foot, out and back
    # (not only straight back), the hips following; the left foot stays.
    from pipeline.motion.interaction import SLAP_STEP_OUT_M

    choreo = choreograph(BY_NAME["slap"], bodies, 1.0, 1.0, 30.0, np.random.default_rng(3))
    body, rotations, root = bodies[1], choreo.rotations[1], choreo.roots[1]
    markers = skin(body, forward_kinematics(body, rotations, root), "markers")
    forward = (choreo.xy[0] - choreo.xy[1]) / np.linalg.norm(choreo.xy[0] - choreo.xy[1])
    right = np.array([forward[1], -forward[0]])
    heel = markers[:, body.marker_names.index("RHEE"), :2] @ right
    assert heel.max() - heel[0] >= 0.8 * SLAP_STEP_OUT_M and abs(heel[-1] - heel[0]) < 0.01
    assert np.ptp(markers[:, body.marker_names.index("LHEE"), :2] @ right) < 0.01
    hips = root[:, :2] @ right  # (the idle weight shift sways them +-1.2 cm besides)
    assert hips.max() - hips[0] >= 0.3 * SLAP_STEP_OUT_M and abs(hips[-1] - hips[0]) < 0.025
