"""Hand poses by text (paper §C.3): a library of hand poses and motions on our skeleton's
15 finger joints per hand, retrieved by sentence-embedding similarity.

The paper retrieves Inter-X hand tracks with CLIP; no such data or weights ship with us,
so the library is authored here as finger curls and spreads (radians per joint) with
descriptions, and the interaction text is matched to the descriptions with the
all-MiniLM sentence embeddings (``pipeline.text.embed``). Grip entries close on the
partner's hand as it comes within reach (handshake, holding hands). Outside interactions
the hands keep a relaxed default that drifts a little over time; the retrieved pose is
slerped in and out over ``BLEND_FRAMES`` frames at the interaction's ends.
"""
from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

from pipeline.body.kinematics import forward_kinematics, hand_positions
from pipeline.body.quaternion import axis_angle_to_quat, quat_multiply, slerp, smoothstep
from pipeline.motion.pose import SIDES

FINGERS = ("Thumb", "Index", "Middle", "Ring", "Pinky")
BLEND_FRAMES = 4
#: Full curl of a finger's three joints (thumb first), radians.
_CURL = np.array([[0.6, 0.55, 0.85], [1.45, 1.65, 1.15], [1.45, 1.7, 1.15], [1.45, 1.7, 1.15], [1.45, 1.65, 1.1]])
#: Spread direction per finger (towards the thumb positive), scaled by a pose's spread.
_SPREAD = np.array([1.5, 0.9, 0.0, -0.6, -1.2])
#: A grip closes fully when the hands are this close, and is only pre-shaped beyond ``_OPEN_M``, metres.
_CLOSED_M, _OPEN_M = 0.10, 0.30
#: Relaxed default drift: curl amplitude (of full curl) and period range, seconds.
_DRIFT, _DRIFT_PERIOD_S = 0.05, (4.0, 7.0)


def _hand(thumb, index, middle, ring, pinky, spread=0.0) -> np.ndarray:
    """One hand's shape (5, 4): per finger the three joint curls and the knuckle spread, radians."""
    curls = np.array([thumb, index, middle, ring, pinky], dtype=np.float64)[:, None] * _CURL
    return np.concatenate([curls, (spread * _SPREAD)[:, None]], axis=1)


RELAXED = _hand(0.2, 0.22, 0.28, 0.34, 0.4, 0.05)
FIST = _hand(0.8, 1.0, 1.0, 1.0, 1.0)
OPEN = _hand(0.0, 0.02, 0.02, 0.03, 0.03, 0.2)
FLAT = _hand(0.05, 0.0, 0.0, 0.0, 0.0, 0.0)
GRIP = _hand(0.55, 0.62, 0.68, 0.72, 0.76, 0.05)
PRESHAPE = _hand(0.3, 0.25, 0.28, 0.3, 0.32, 0.1)


@dataclass(frozen=True)
class HandPose:
    """A library entry.

    Attributes
    ----------
    name : str
    descriptions : tuple of str
        Sentences the interaction text is matched against.
    keys : (K, 2, 5, 4) float
        Shapes of the (left, right) hands over the motion; one key for a static pose.
    period_s : float or None
        Loop period of a hand motion; None stretches the keys over the interaction.
    grip : tuple of bool
        (left, right): the hand closes on the partner's nearest hand as it comes in reach.
    """

    name: str
    descriptions: tuple
    keys: np.ndarray
    period_s: float | None = None
    grip: tuple = (False, False)


def _keys(*pairs) -> np.ndarray:
    return np.array([np.stack(pair) for pair in pairs])


LIBRARY = (
    HandPose("relaxed", ("hands hang relaxed at the sides", "standing idle with loose fingers"), _keys((RELAXED, RELAXED))),
    HandPose("fist", ("punch the other person", "the two people fight and hit each other", "clench the fists in anger",
                      "boxing", "threaten with a fist"), _keys((FIST, FIST))),
    HandPose("open_palm", ("give a high five", "push the other person away", "raise a palm to say stop",
                           "show the open hands", "pat the other person on the shoulder"), _keys((OPEN, OPEN))),
    HandPose("embrace", ("the two people hug each other", "embrace warmly", "hold each other in their arms",
                         "comfort the other person with a hug"), _keys((_hand(0.25, 0.3, 0.35, 0.4, 0.45, 0.12),) * 2)),
    HandPose("point", ("point at the other person", "point at something across the room", "show the way with a finger"),
             _keys((RELAXED, _hand(0.75, 0.0, 1.0, 1.0, 1.0)))),
    HandPose("handshake", ("the two people shake hands", "greet each other with a handshake", "shake hands to agree"),
             _keys((RELAXED, GRIP)), grip=(False, True)),
    HandPose("wave", ("wave hello to the other person", "wave goodbye", "greet from afar by waving"),
             _keys((RELAXED, OPEN), (RELAXED, _hand(0.05, 0.2, 0.22, 0.24, 0.26, 0.1))), period_s=0.8),
    HandPose("thumbs_up", ("give a thumbs up", "show approval with the thumb", "say well done"),
             _keys((RELAXED, _hand(0.0, 1.0, 1.0, 1.0, 1.0)))),
    HandPose("peace_sign", ("make a peace sign", "show the victory sign with two fingers", "pose for a photo"),
             _keys((RELAXED, _hand(0.8, 0.0, 0.0, 1.0, 1.0, 0.3)))),
    HandPose("clap", ("clap the hands", "applaud the other person", "cheer and clap together"),
             _keys((FLAT, FLAT), (_hand(0.1, 0.12, 0.12, 0.12, 0.12), _hand(0.1, 0.12, 0.12, 0.12, 0.12))), period_s=0.5),
    HandPose("holding", ("the two people hold hands", "walk hand in hand", "take the other person's hand",
                         "hold an object", "carry a box together", "pass something to the other person"),
             _keys((GRIP, GRIP)), grip=(True, True)),
    HandPose("talk", ("the two people talk to each other", "chat and gesture while speaking", "argue with the other person",
                      "explain something with the hands"),
             _keys((RELAXED, RELAXED), (OPEN, _hand(0.1, 0.1, 0.15, 0.2, 0.25, 0.15)), (RELAXED, OPEN)), period_s=2.4),
)
DEFAULT = LIBRARY[0]


def retrieve(text: str) -> tuple[HandPose, float]:
    """Return the library entry (other than the relaxed default) closest to ``text`` and its cosine similarity."""
    from pipeline.text.embed import embed

    candidates = [pose for pose in LIBRARY if pose is not DEFAULT]
    descriptions = [d for pose in candidates for d in pose.descriptions]
    similarity = embed(descriptions) @ embed([text])[0]
    per_pose, start = [], 0
    for pose in candidates:
        per_pose.append(float(similarity[start:start + len(pose.descriptions)].max()))
        start += len(pose.descriptions)
    best = int(np.argmax(per_pose))
    return candidates[best], per_pose[best]


@dataclass(frozen=True)
class HandRig:
    """Where a body's finger joints are and how they bend.

    Attributes
    ----------
    joints : (2, 5, 3) int
        Joint indices of (left, right) x fingers (thumb first) x (1, 2, 3).
    flex_axes, spread_axes : (2, 5, 3, 3) float
        Each joint's curl axis (towards the palm) and spread axis, in its own frame.
    """

    joints: np.ndarray
    flex_axes: np.ndarray
    spread_axes: np.ndarray


@functools.lru_cache(maxsize=16)
def hand_rig(body) -> HandRig:
    """Return a body's hand rig, from its bind pose: palm normal from the knuckles and the thumb side."""
    bind = body.bind_transforms
    joints = np.zeros((2, 5, 3), dtype=int)
    flex, spread = np.zeros((2, 5, 3, 3)), np.zeros((2, 5, 3, 3))
    for h, side in enumerate(SIDES):
        def position(name):
            return bind[body.joint_index(f"{side}{name}"), :3, 3]

        forward = position("HandMiddle1") - position("Hand")
        thumb_side = position("HandThumb1") - position("HandMiddle1")
        palm = np.cross(forward, thumb_side) * (1.0 if side == "Left" else -1.0)
        palm /= np.linalg.norm(palm)
        across = np.cross(palm, forward / np.linalg.norm(forward))
        for f, finger in enumerate(FINGERS):
            for k in range(3):
                joint = body.joint_index(f"{side}Hand{finger}{k + 1}")
                joints[h, f, k] = joint
                child = position(f"Hand{finger}{k + 2}") if k < 2 else 2 * position(f"Hand{finger}3") - position(f"Hand{finger}2")
                bone = child - bind[joint, :3, 3]
                bone /= np.linalg.norm(bone)
                # the thumb folds across the palm, towards the little finger
                towards = palm if finger != "Thumb" else (palm - across) / np.sqrt(2)
                axis = np.cross(bone, towards)
                frame = bind[joint, :3, :3]
                flex[h, f, k] = frame.T @ (axis / np.linalg.norm(axis))
                spread[h, f, k] = frame.T @ palm
    return HandRig(joints, flex, spread)


def hand_rotations(body, shapes) -> np.ndarray:
    """Return the finger joints' local rotations for hand shapes.

    Parameters
    ----------
    body : BodyModel
    shapes : (T, 2, 5, 4) float
        Per frame, (left, right) hand, finger, (curl1, curl2, curl3, spread) radians.

    Returns
    -------
    (T, 2, 5, 3, 4) float64
        Local quaternions (w, x, y, z) of the joints in ``hand_rig(body).joints``.
    """
    rig = hand_rig(body)
    shapes = np.asarray(shapes, dtype=np.float64)
    rest = np.asarray(body.rest_local_rotations, dtype=np.float64)[rig.joints]
    side_sign = np.array([1.0, -1.0])[None, :, None, None, None]
    spread = np.zeros(shapes.shape[:3] + (3,))
    spread[..., 0] = shapes[..., 3]
    spread_q = axis_angle_to_quat(rig.spread_axes[None] * (side_sign * spread[..., None]))
    flex_q = axis_angle_to_quat(rig.flex_axes[None] * shapes[..., :3, None])
    return quat_multiply(quat_multiply(rest[None], spread_q), flex_q)


def relaxed_shapes(frames: int, fps: float, rng) -> np.ndarray:
    """Return the relaxed default drifting slowly per finger, (frames, 2, 5, 4)."""
    t = np.arange(frames) / fps
    period = rng.uniform(*_DRIFT_PERIOD_S, size=(2, 5))
    phase = rng.uniform(0, 2 * np.pi, size=(2, 5))
    drift = _DRIFT * np.sin(2 * np.pi * t[:, None, None] / period + phase)
    shapes = np.repeat(np.repeat(RELAXED[None, None], 2, axis=1), frames, axis=0)
    shapes[..., :3] += drift[..., None] * _CURL[None, None]
    return shapes


def pose_shapes(pose: HandPose, frames: int, fps: float) -> np.ndarray:
    """Return a library entry resampled to ``frames``, (frames, 2, 5, 4): motions loop, poses stretch."""
    keys = np.asarray(pose.keys, dtype=np.float64)
    if len(keys) == 1:
        return np.repeat(keys, frames, axis=0)
    if pose.period_s is None:
        position = np.linspace(0, len(keys) - 1, frames)
        low = np.minimum(np.floor(position).astype(int), len(keys) - 2)
    else:
        cyclic = np.concatenate([keys, keys[:1]])
        position = (np.arange(frames) / fps / pose.period_s % 1.0) * len(keys)
        low, keys = np.floor(position).astype(int), cyclic
    weight = (position - low)[:, None, None, None]
    return (1 - weight) * keys[low] + weight * keys[low + 1]


def grip_closure(body, rotations, root, partner_body, partner_rotations, partner_root) -> np.ndarray:
    """Return how far each hand's grip closes, (T, 2) in [0, 1], from the distance to the partner's nearest hand."""
    mine = hand_positions(body, forward_kinematics(body, rotations, root))
    theirs = hand_positions(partner_body, forward_kinematics(partner_body, partner_rotations, partner_root))
    distance = np.linalg.norm(mine[:, :, None] - theirs[:, None], axis=-1).min(axis=2)
    return 1.0 - smoothstep((distance - _CLOSED_M) / (_OPEN_M - _CLOSED_M))


def interaction_shapes(pose: HandPose, frames: int, fps: float, closure=None) -> np.ndarray:
    """Return the retrieved hands over an interaction, grips closing by ``closure`` (frames, 2) where given."""
    shapes = pose_shapes(pose, frames, fps)
    if closure is not None:
        for h, grips in enumerate(pose.grip):
            if grips:
                c = closure[:, h, None, None]
                shapes[:, h] = (1 - c) * PRESHAPE[None] + c * shapes[:, h]
    return shapes


def apply_hands(body, rotations, default_shapes, spans) -> np.ndarray:
    """Return rotations with every finger joint set: the default, and each span's shapes slerped in and out.

    Parameters
    ----------
    body : BodyModel
    rotations : (T, J, 4) float
    default_shapes : (T, 2, 5, 4) float
    spans : list of (start, end, shapes (end - start, 2, 5, 4))
    """
    rig = hand_rig(body)
    out = np.array(rotations, dtype=np.float64)
    fingers = hand_rotations(body, default_shapes)
    for start, end, shapes in spans:
        retrieved = hand_rotations(body, shapes)
        length = end - start
        ramp = np.minimum(np.arange(1, length + 1), np.arange(length, 0, -1)) / (BLEND_FRAMES + 1)
        weight = np.minimum(ramp, 1.0)[:, None, None, None]
        fingers[start:end] = slerp(fingers[start:end], retrieved, np.broadcast_to(weight, retrieved.shape[:-1]))
    out[:, rig.joints.reshape(-1)] = fingers.reshape(len(out), -1, 4)
    return out
