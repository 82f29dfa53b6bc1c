"""Where a character looks, as a pass over its finished timeline: ahead along its own path,
at the object it walks up to, at the partner of an interaction.

A walker looks where it will be ``AHEAD_S`` later, so the head turns towards the next
direction of the path before the body does (anticipation); turning on the spot (a walk's
standing start or final turn), where it will face ``TURN_LEAD_S`` later; over the last ``TARGET_LEAD_S``
of a walk to an object (a seat, a door, a window) the gaze moves onto that object; before and
during an interaction (the walk up, the wait, the interaction itself) it rests on the
partner's eyes (in an act done at someone, "nods at Nina", the head turns to them and keeps the
act's own nodding; after a look at someone, "watches her", also while it idles on: ``WATCHING``), except where the two heads are closer than ``CLOSE_M`` (a kiss) or the
interaction turns the head away from the partner (``AWAY_RAD``: a hug's cheek beside the other's
head): the interaction's own head pose rules there. Acts, idles and seated clips keep the head their
generator gave them. The neck and head turn together (``NECK_SHARE``) within the neck's range
(``MAX_YAW_RAD`` either side of the chest, ``PITCH_RANGE_RAD``; a point further round is let
go of, ``LET_GO_RAD``), and the turn is smoothed
(``SMOOTHING_S``) so it never snaps. The cast rig has no eye joints (the eyes are rigid on
``Head``, ``pipeline.cast.garments.eyes``): the head carries the whole gaze.
"""

from __future__ import annotations

import numpy as np
from scipy.ndimage import gaussian_filter1d

from pipeline.body.kinematics import forward_kinematics
from pipeline.body.quaternion import smoothstep
from pipeline.motion.interaction_library import keeps_own_head
from pipeline.motion.locomotion import wrap
from pipeline.motion.pose import X_AXIS, Z_AXIS, rig_for

#: A walker looks at where its pelvis will be this far ahead, seconds ...
AHEAD_S = 1.0
#: Turning on the spot, a walker's head faces where its pelvis will face this far ahead, seconds (people's
#: head leads the body into a turn by ~0.2-0.5 s).
TURN_LEAD_S = 0.35
#: ... at this pitch (looking at the floor a few steps ahead), radians (negative: down).
AHEAD_PITCH_RAD = -0.12
#: ... fully once that point is this far away, metres (standing still: no look-ahead).
AHEAD_FULL_M = 0.6
#: The gaze moves onto a walk's target object over this last part of the walk, seconds, ...
TARGET_LEAD_S = 1.5
#: ... and onto an interaction partner this long before the walk up ends, seconds.
PARTNER_LEAD_S = 2.0
#: A gaze target is taken up or let go over this long, seconds.
RAMP_S = 0.5
#: Heads closer than this (a kiss, a whisper) leave the head to the interaction; fully at ``CLOSE_M[1]``, metres.
CLOSE_M = (0.15, 0.25)
#: ... and so does an interaction that turns the head this far (heading) from the partner's eyes
#: (a hug: the cheek beside the other's head); fully beyond ``AWAY_RAD[1]``, radians.
AWAY_RAD = (np.radians(45.0), np.radians(75.0))
#: Acts done at someone whose gaze stays on them after the clip, while the character idles on at the
#: shot's end (its ``hold``): "Jack watches her" while she paces goes on watching her.
WATCHING = ("look",)
#: The head turns at most this far either side of the chest (neck rotation), radians, ...
MAX_YAW_RAD = np.radians(70.0)
#: A gaze point this far beyond that range is let go of (fully), radians.
LET_GO_RAD = np.radians(30.0)
#: The head pitches within this range (down, up), radians.
PITCH_RANGE_RAD = (np.radians(-40.0), np.radians(25.0))
#: Share of the turn the neck takes (the head the rest).
NECK_SHARE = 0.4
#: The turn is smoothed by a Gaussian this wide, seconds.
SMOOTHING_S = 0.2
#: The head turns against the chest at most this fast, radians per second: a quick standing turn's chest
#: swings in bursts, one per step, which a smoothed head alone would lag and then catch with a snap.
MAX_TWIST_RATE = np.radians(140.0)
#: The eyes' midpoint in the rest pose: this far in front of and above the head joint, metres.
EYES_OFFSET_M = np.array([0.0, -0.09, 0.07])
#: Generators whose clips walk (the gaze leads along the path).
WALKING = ("locomotion", "leave")


def rate_limited(signal: np.ndarray, step: float) -> np.ndarray:
    """Return ``signal`` (T,) followed frame by frame, moving at most ``step`` a frame towards it."""
    out = np.empty_like(signal)
    out[0] = signal[0]
    for frame in range(1, len(signal)):
        out[frame] = out[frame - 1] + np.clip(signal[frame] - out[frame - 1], -step, step)
    return out


def joint_forward(body, world, joint: str) -> np.ndarray:
    """Return the direction (T, 3) a joint faces: its rest pose's facing (-Y) carried by its motion.

    Parameters
    ----------
    body : BodyModel
    world : (T, J, 4, 4) float
        World joint transforms.
    joint : str
        Joint name (``Head``, ``Spine2``, ``Hips``).
    """
    index = body.joint_index(joint)
    return (world[:, index, :3, :3] @ np.linalg.inv(body.bind_transforms[index, :3, :3])) @ [0.0, -1.0, 0.0]


def head_frames(body, world) -> tuple[np.ndarray, np.ndarray]:
    """Return the eyes' midpoint (T, 3) metres and the head's forward axis (T, 3) unit.

    Parameters
    ----------
    body : BodyModel
    world : (T, J, 4, 4) float
        World joint transforms (``forward_kinematics``).
    """
    head = body.joint_index("Head")
    skinning = world[:, head] @ np.linalg.inv(body.bind_transforms[head])
    rest_eyes = body.bind_transforms[head, :3, 3] + EYES_OFFSET_M
    eyes = skinning[:, :3, :3] @ rest_eyes + skinning[:, :3, 3]
    forward = joint_forward(body, world, "Head")
    return eyes, forward / np.linalg.norm(forward, axis=1, keepdims=True)


def _yaw_pitch(direction):
    """Return yaw (angle of the horizontal part from +X, radians) and pitch (radians) of vectors (T, 3)."""
    direction = np.asarray(direction, dtype=np.float64)
    yaw = np.arctan2(direction[:, 1], direction[:, 0])
    pitch = np.arctan2(direction[:, 2], np.linalg.norm(direction[:, :2], axis=1))
    return yaw, pitch


def _ramp(t, start, end, fps):
    """Return 0 before frame ``start``, rising to 1 over ``RAMP_S``, held to ``end``, (T,) over frames ``t``."""
    rise = smoothstep((t - start) / max(RAMP_S * fps, 1.0))
    return np.where(t < end, rise, 0.0)


def _held(points, start, end):
    """Return ``points`` (T', 3) over frames ``start..end``, held at their last frame beyond T'."""
    return points[np.minimum(np.arange(start, end), len(points) - 1)]


def gaze_plan(body, world, segments, orders, targets, partner_eyes, fps):
    """Return per frame the look-ahead weight (T,), the gaze point (T, 3) and its weight (T,).

    Parameters
    ----------
    body : BodyModel
    world : (T, J, 4, 4) float
        The character's world joint transforms.
    segments : list of Segment
    orders : list of Order
        The character's orders (``segments`` index them).
    targets : list of ObjectInfo or None
        Each order's scene object.
    partner_eyes : dict of str to (T', 3) float
        Other characters' eye points per frame, metres (held at their last frame beyond it).
    fps : float

    Returns
    -------
    ahead : (T,) float
        How much the walker looks along its path, 0..1.
    leading : (T,) float
        1 in a walk: the head leads the body's turns (``TURN_LEAD_S``), 0 elsewhere.
    point : (T, 3) float
        World point looked at where ``weight`` > 0, metres.
    weight : (T,) float
        0..1; over ``ahead``.
    pitch_weight : (T,) float
        0..1: how much of ``weight`` holds for the head's pitch (0 in an act done at someone: a nod
        keeps its own nodding, only its heading turns to the partner).
    """
    frames = len(world)
    t = np.arange(frames, dtype=np.float64)
    pelvis = world[:, 0, :3, 3]
    eyes, forward = head_frames(body, world)
    ahead = np.zeros(frames)
    leading = np.zeros(frames)
    point = np.repeat(eyes[-1:], frames, axis=0)
    weight = np.zeros(frames)
    pitch_weight = np.ones(frames)
    later = np.minimum(np.arange(frames) + int(round(AHEAD_S * fps)), frames - 1)
    travel = np.linalg.norm(pelvis[later, :2] - pelvis[:, :2], axis=1)
    for segment in segments:
        order = orders[segment.order_index]
        span = slice(segment.start, segment.end)
        if segment.generator in WALKING:
            ahead[span] = smoothstep(travel[span] / AHEAD_FULL_M)
            leading[span] = 1.0
        if order.kind == "interact" and order.partner in partner_eyes and segment.generator in (
                "locomotion", "wait", "interaction"):
            at = _held(partner_eyes[order.partner], segment.start, segment.end)
            begin = segment.start if segment.generator != "locomotion" else segment.end - PARTNER_LEAD_S * fps
            share = _ramp(t[span], begin, segment.end, fps)
            if segment.generator == "interaction":
                toward = at - eyes[span]
                apart = np.linalg.norm(toward, axis=1)
                away = np.abs(wrap(_yaw_pitch(toward)[0] - _yaw_pitch(forward[span])[0]))
                share = share * smoothstep((apart - CLOSE_M[0]) / (CLOSE_M[1] - CLOSE_M[0])) * (
                    1.0 - smoothstep((away - AWAY_RAD[0]) / (AWAY_RAD[1] - AWAY_RAD[0]))) * (not keeps_own_head(order))
            point[span], weight[span] = at, share
        elif order.kind == "act" and order.partner in partner_eyes and (
                segment.generator == "act" or segment.generator == "hold" and order.action in WATCHING):
            point[span] = _held(partner_eyes[order.partner], segment.start, segment.end)
            weight[span] = _ramp(t[span], segment.start, segment.end, fps)
            pitch_weight[span] = 0.0
        elif segment.generator in WALKING and targets[segment.order_index] is not None:
            bounds = np.asarray(targets[segment.order_index].bounds, dtype=np.float64)
            point[span] = bounds.mean(axis=0)
            weight[span] = _ramp(t[span], segment.end - TARGET_LEAD_S * fps, segment.end, fps)
    return ahead, leading, point, weight, pitch_weight


def aim_head(body, rotations, root, ahead, leading, point, weight, pitch_weight, fps) -> np.ndarray:
    """Return local rotations (T, J, 4) with neck and head turned towards the gaze.

    The wanted direction is the head's own turned as far as the pelvis will turn over the next
    ``TURN_LEAD_S`` (by ``leading``), then by ``ahead`` towards the path ahead (``AHEAD_S``,
    ``AHEAD_PITCH_RAD``) and then by ``weight`` towards ``point``; it is held
    within the neck's range of the chest, smoothed, and shared between neck and head
    (``NECK_SHARE``), in three passes (the eyes move with the head).

    Parameters
    ----------
    body : BodyModel
    rotations : (T, J, 4) float
        Local joint rotations.
    root : (T, 3) float
        Hips translation, metres.
    ahead, leading, weight, pitch_weight : (T,) float
        0..1 (``gaze_plan``).
    point : (T, 3) float
        Metres.
    fps : float
    """
    rig = rig_for(body)
    rotations = np.array(rotations, dtype=np.float64)
    root = np.asarray(root, dtype=np.float64)
    world = forward_kinematics(body, rotations, root)
    eyes, forward = head_frames(body, world)
    own_yaw, own_pitch = _yaw_pitch(forward)
    yaw, pitch = own_yaw, own_pitch
    pelvis = world[:, 0, :3, 3]
    later = np.minimum(np.arange(len(root)) + int(round(AHEAD_S * fps)), len(root) - 1)
    path_yaw, _ = _yaw_pitch(pelvis[later] - pelvis)
    chest_yaw, _ = _yaw_pitch(joint_forward(body, world, "Spine2"))
    hips_yaw = np.unwrap(_yaw_pitch(joint_forward(body, world, "Hips"))[0])
    soon = np.minimum(np.arange(len(root)) + int(round(TURN_LEAD_S * fps)), len(root) - 1)
    turning_yaw = own_yaw + leading * (hips_yaw[soon] - hips_yaw)
    ahead_yaw = turning_yaw + ahead * wrap(path_yaw - turning_yaw)
    ahead_pitch = own_pitch + ahead * (AHEAD_PITCH_RAD - own_pitch)
    # A point the body turns away from (sitting down after walking up to the seat) is let go of
    # as it leaves the neck's range, not followed round to the other shoulder.
    beyond = np.abs(wrap(_yaw_pitch(point - eyes)[0] - chest_yaw)) - MAX_YAW_RAD
    weight = weight * (1.0 - smoothstep(beyond / LET_GO_RAD))
    # Three passes: the eyes move as the head turns (a partner 0.3 m away is then seen at another
    # angle), and the joints' tilt leaves a little of each turn.
    for _ in range(3):
        point_yaw, point_pitch = _yaw_pitch(point - eyes)
        wanted_yaw = ahead_yaw + weight * wrap(point_yaw - ahead_yaw)
        wanted_pitch = ahead_pitch + weight * pitch_weight * (point_pitch - ahead_pitch)
        # Within the neck's range of the chest's facing.
        wanted_yaw = chest_yaw + np.clip(wrap(wanted_yaw - chest_yaw), -MAX_YAW_RAD, MAX_YAW_RAD)
        wanted_pitch = np.clip(wanted_pitch, *PITCH_RANGE_RAD)
        # Smoothed as a turn from the generator's own head direction (never snapping to a target).
        smooth_yaw = own_yaw + gaussian_filter1d(np.unwrap(wrap(wanted_yaw - own_yaw)), SMOOTHING_S * fps,
                                                 mode="nearest")
        smooth_yaw = chest_yaw + rate_limited(np.unwrap(wrap(smooth_yaw - chest_yaw)), MAX_TWIST_RATE / fps)
        smooth_pitch = own_pitch + gaussian_filter1d(wanted_pitch - own_pitch, SMOOTHING_S * fps, mode="nearest")
        turn_yaw, turn_pitch = wrap(smooth_yaw - yaw), smooth_pitch - pitch
        active = np.flatnonzero((np.abs(turn_yaw) > 1e-6) | (np.abs(turn_pitch) > 1e-6))
        if not len(active):
            break
        part = rotations[active]
        for name, share in (("Neck", NECK_SHARE), ("Head", 1.0 - NECK_SHARE)):
            rig.rotate(part, name, Z_AXIS, share * turn_yaw[active])
            rig.rotate(part, name, X_AXIS, -share * turn_pitch[active])
        rotations[active] = part
        eyes, forward = head_frames(body, forward_kinematics(body, rotations, root))
        yaw, pitch = _yaw_pitch(forward)
    return rotations


def look(body, motion, orders, targets, partner_eyes) -> np.ndarray:
    """Return ``motion``'s local rotations (T, J, 4) with the gaze of :func:`gaze_plan` applied.

    Parameters
    ----------
    body : BodyModel
    motion : Motion
        The character's whole timeline (segments set).
    orders, targets, partner_eyes
        As :func:`gaze_plan`.
    """
    world = motion.world(body)
    ahead, leading, point, weight, pitch_weight = gaze_plan(body, world, motion.segments, orders, targets,
                                                            partner_eyes, motion.fps)
    return aim_head(body, motion.joint_rotations, motion.root_translation, ahead, leading, point, weight,
                    pitch_weight, motion.fps)
