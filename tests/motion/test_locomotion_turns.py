"""Turning on the spot takes about as long as people take (issue 13 s10, motion item 2): people turn
90-180 deg standing in about 0.8-1.5 s (the capture's walking turns, pybullet DeepMimic walker/turn_*,
turn 94 deg in 1.13 s, a step every 0.38 s); ours stepped every 0.5 s, 180 deg in 2.0 s. Quicker, the
turn still steps round (hip rotation over a planted foot, turning on planted feet: TURN_TARGETS) and
the feet layer leaves no skate."""
import numpy as np
import pytest

from pipeline.augment.feet import plant_feet
from pipeline.body.markers import FOOT_MARKER_INDICES
from pipeline.body.model import build_body
from pipeline.metrics.gait import TURN_TARGETS, turn_figures
from pipeline.metrics.physical import foot_thresholds, skate_contact
from pipeline.motion.generators import standing_state
from pipeline.motion.locomotion import walk
from pipeline.motion.types import Motion


def _settled_s(motion, body, final_deg: float) -> float:
    """Return the seconds until the pelvis faces within 2 deg of where it ends (that within 3 deg of
    ``final_deg``, turned from 0) and no foot marker moves faster than 6 cm/s for the rest of the clip."""
    world = motion.world(body)
    side = world[:, body.joint_index("mixamorig:LeftUpLeg"), :2, 3] - world[:, body.joint_index("mixamorig:RightUpLeg"), :2, 3]
    yaw = np.degrees(np.unwrap(np.arctan2(side[:, 1], side[:, 0])))
    assert abs((yaw[-1] - yaw[0] - final_deg + 180.0) % 360.0 - 180.0) <= 3.0, yaw[-1] - yaw[0]
    off = np.abs(yaw - yaw[-1]) > 2.0
    feet = motion.markers(body)[:, list(FOOT_MARKER_INDICES), :2]
    moving = np.r_[False, np.linalg.norm(np.diff(feet, axis=0), axis=2).max(axis=1) * motion.fps > 0.06]
    busy = np.flatnonzero(off | moving)
    return (busy[-1] + 1) / motion.fps if len(busy) else 0.0


@pytest.mark.parametrize("degrees, within_s", [(90, 1.45), (180, 1.6)])
def test_a_turn_on_the_spot_takes_about_as_long_as_people_take(degrees, within_s):
    """A standing turn of 90 / 180 deg is done (facing the new way, feet still) within 1.45 / 1.6 s
    (was 1.67 / 2.07 s), hip rotation and planted turn within TURN_TARGETS, skate p99 after the
    feet layer <= 2 cm/s."""
    body = build_body(0.0, 0)
    motion = walk(body, standing_state(body, np.zeros(2), 0.0), np.zeros((2, 2)), 30.0, np.random.default_rng(degrees),
                  final_yaw=np.radians(degrees))
    assert _settled_s(motion, body, degrees) <= within_s, _settled_s(motion, body, degrees)
    world = motion.world(body)
    hips = np.stack([world[:, body.joint_index(f"mixamorig:{side}UpLeg"), :3, 3] for side in ("Left", "Right")], axis=1)
    thresholds = foot_thresholds(body)
    figures = turn_figures(motion.markers(body), thresholds, hips, motion.fps)
    assert all(figures[key] <= limit for key, limit in TURN_TARGETS.items()), figures
    planted = Motion(fps=motion.fps, root_translation=motion.root_translation,
                     joint_rotations=plant_feet(body, motion.joint_rotations, motion.root_translation)[0])
    speed, contact = skate_contact(planted.markers(body), thresholds, motion.fps)
    assert np.percentile(speed[contact], 99) <= 2.0
