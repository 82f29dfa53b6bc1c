"""The interactions added for issue 13 (kiss, kick, tickle, side hug, hand over, help up), on their
clean choreographies: each reaches its contact and does what its name says, A (the actor) to B.
In scene, with placement, they run in test_pairs.py with the rest of the library."""
from dataclasses import replace

import numpy as np
import pytest

from pipeline.body.kinematics import forward_kinematics
from pipeline.body.markers import FOOT_MARKER_INDICES
from pipeline.body.model import build_body
from pipeline.body.skinning import skin
from pipeline.motion.interaction import choreograph, contact_errors, mouth_points, palm_points
from pipeline.motion.interaction_library import BY_NAME

NEW = ("kiss", "kick", "tickle", "side_hug", "hand_over", "help_up")


@pytest.fixture(scope="module")
def bodies():
    return build_body(0.0, 1), build_body(1.0, 2)


def clean(name, bodies, variant=""):
    choreo = choreograph(replace(BY_NAME[name], variant=variant), bodies, 1.0, 1.0, 30.0, np.random.default_rng(3))
    worlds = [forward_kinematics(b, r, t) for b, r, t in zip(bodies, choreo.rotations, choreo.roots)]
    markers = [skin(b, w, "markers").astype(np.float64) for b, w in zip(bodies, worlds)]
    return choreo, worlds, markers


@pytest.mark.parametrize("name", NEW)
def test_new_interaction_has_contacts(name, bodies):
    choreo, _, _ = clean(name, bodies)
    assert choreo.contacts and all(len(c.frames) for c in choreo.contacts)
    # Mouth and toe contacts are placed by the choreography itself (no arm IK moves them later).
    errors = contact_errors(bodies, choreo.rotations, choreo.roots, choreo.contacts)
    for contact, error in zip(choreo.contacts, errors):
        assert error <= (0.01 if contact.limb != "palm" else 0.03), (contact, error)


def test_kiss_on_the_lips_and_on_the_cheek(bodies):
    lips, _, markers = clean("kiss", bodies)
    frame = lips.contacts[0].frames[len(lips.contacts[0].frames) // 2]
    mouths = [mouth_points(b, m)[frame] for b, m in zip(bodies, markers)]
    assert np.linalg.norm(mouths[0] - mouths[1]) < 0.09
    cheek, _, markers = clean("kiss", bodies, "cheek")
    assert cheek.contacts[0].target == "LCHEECK"
    frame = cheek.contacts[0].frames[0]
    mouth_a = mouth_points(bodies[0], markers[0])[frame]
    cheek_b = markers[1][frame, bodies[1].marker_names.index("LCHEECK")]
    assert np.linalg.norm(mouth_a - cheek_b) < 0.05
    assert np.linalg.norm(mouth_a - mouth_points(bodies[1], markers[1])[frame]) > 0.06  # not the lips


def test_kick_is_one_way(bodies):
    choreo, _, markers = clean("kick", bodies)
    key = choreo.key_frame
    toe = markers[0][:, bodies[0].marker_names.index("RTOE")]
    shin = markers[1][key, bodies[1].marker_names.index("LTIB")]
    assert toe[key, 2] - toe[0, 2] > 0.2 and np.linalg.norm(toe[key] - shin) < 0.06
    feet_b = markers[1][:, list(FOOT_MARKER_INDICES)]
    assert np.abs(feet_b - feet_b[:1]).max() < 1e-4  # B is kicked, it does not kick
    head = markers[1][:, bodies[1].marker_names.index("LFHD")]
    toward_a = (choreo.xy[0] - choreo.xy[1]) / np.linalg.norm(choreo.xy[0] - choreo.xy[1])
    assert ((head[key:, :2] - head[key, :2]) @ toward_a).max() > 0.08  # and doubles over, after the hit


def test_hand_over_palms_meet_and_help_up_raises_b(bodies):
    choreo, worlds, _ = clean("hand_over", bodies)
    frames = choreo.contacts[0].frames
    gap = np.linalg.norm(palm_points(bodies[0], worlds[0], "Right")[frames]
                         - palm_points(bodies[1], worlds[1], "Right")[frames], axis=1)
    assert gap.max() < 0.08
    choreo, worlds, _ = clean("help_up", bodies)
    hips_b = choreo.roots[1][:, 2]
    assert hips_b[choreo.contacts[0].frames[0]] < hips_b[-1] - 0.3  # B low when A takes the hand, up at the end


def test_side_hug_arm_round_the_far_shoulder(bodies):
    choreo, worlds, markers = clean("side_hug", bodies)
    assert choreo.contacts[0].target == "LSHO" and choreo.contacts[0].person == 0
    frame = choreo.contacts[0].frames[0]
    palm = palm_points(bodies[0], worlds[0], "Left")[frame]
    # The far shoulder: B's left, away from A (B stands on A's left).
    assert palm[1] > choreo.roots[1][frame, 1]
