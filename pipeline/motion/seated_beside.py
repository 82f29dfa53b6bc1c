"""Two people sitting side by side who touch: a kiss, a hug, an arm round the shoulders, hands held
(issue 13: "Amy sits next to Jack on the sofa and kisses him on the cheek", "they hug on the sofa").

Both keep their seat: the pelvis and legs of each held seated pose stay, and the choreography moves
the spine, head and arms (:class:`pipeline.motion.interaction.Following`). Each turns its chest and
head to the other; what touches is the library entry's contacts mirrored to the side the partner
sits on (:func:`beside_touches`): the kisser's mouth on the near cheek (or the lips) and a hand on
the near shoulder; in a hug each puts the near arm round the other, one across the shoulders and
the other lower round the back, heads turned to each other; an arm round the far shoulder; the
near hands clasped on the seat between them. Whoever touches leans sideways and forward (``roll``,
``lean``, ``twist`` of the trunk, solved by :func:`pipeline.motion.interaction.bend_over`) until
its mouth or hands reach; one kissed on the cheek leans in to meet it and tilts its head to it.
"""

from __future__ import annotations

import numpy as np

from pipeline.motion.interaction_library import (CHEEK_KISS_GAP_M, HUG_GAP_M, KISS_GAP_M, PALM_GAP_M, SKIN_GAP_M,
                                                 ContactSpec)

#: Two sitters sit side by side when their pelvises are this far apart, metres (two seat places of a sofa
#: are 0.45-0.6 m apart; farther, a hand on the other's far shoulder is out of reach; nearer, they are
#: not two places), ...
BESIDE_M = (0.3, 0.85)
#: ... they face within this of each other, degrees, and the other is more beside than in front
#: (its offset along the facing at most this share of the offset across it).
BESIDE_FACING_DEG = 60.0
BESIDE_AHEAD_SHARE = 0.7
#: Turned to the partner: the chest twists this far and the head this far more, radians.
CHEST_TURN = 0.35
HEAD_TURN = {"kiss": 0.9, "hug": 0.5, "side_hug": 0.4, "hold_hands": 0.3}
#: Held hands rest on the seat between the two: this far in front of the pelvises and above them, metres,
#: swinging gently this far to and fro (at the match's intensity).
HANDS_FORWARD_M = 0.2
HANDS_UP_M = 0.06
HANDS_SWING_M = 0.04
#: What the trunk solves to reach, per toucher: sideways lean, forward lean and chest twist.
REACH_UNKNOWNS = ("roll", "lean", "twist")


def sits_beside(states) -> bool:
    """Return whether two partners sit side by side (:data:`BESIDE_M`, :data:`BESIDE_FACING_DEG`).

    Parameters
    ----------
    states : (State, State)
        Both last frames; each must be sitting (``seated.kind == "sit"``).
    """
    if any(state.seated is None or state.seated.kind != "sit" for state in states):
        return False
    facings = [np.asarray(state.facing, dtype=np.float64) / max(float(np.linalg.norm(state.facing)), 1e-9)
               for state in states]
    offset = np.asarray(states[1].xy, dtype=np.float64) - np.asarray(states[0].xy, dtype=np.float64)
    ahead = abs(float(offset @ facings[0]))
    across = abs(float(offset @ np.array([-facings[0][1], facings[0][0]])))
    alike = facings[0] @ facings[1] >= np.cos(np.radians(BESIDE_FACING_DEG))
    return bool(BESIDE_M[0] <= np.linalg.norm(offset) <= BESIDE_M[1] and alike and ahead <= BESIDE_AHEAD_SHARE * across)


def partner_side(states) -> str:
    """Return the side of A ("Left" or "Right") that B sits on.

    Parameters
    ----------
    states : (State, State)
    """
    facing = np.asarray(states[0].facing, dtype=np.float64)
    left = np.array([-facing[1], facing[0]])
    return "Left" if float((np.asarray(states[1].xy) - np.asarray(states[0].xy)) @ left) > 0 else "Right"


def beside_touches(spec, near: str) -> tuple:
    """Return the contacts of a side-by-side seated ``spec`` with B on A's ``near`` side, tuple of ContactSpec.

    Marker sides are the partner's own: the side of B that faces A carries the name of A's far
    side (B on A's right turns its left cheek to A).

    Parameters
    ----------
    spec : InteractionSpec
        ``kiss`` (variant ``cheek`` or the lips), ``hug``, ``side_hug`` or ``hold_hands``.
    near : {"Left", "Right"}
        :func:`partner_side`.
    """
    far = "Left" if near == "Right" else "Right"
    n, f = near[0], far[0]
    if spec.name == "kiss":
        mouth = (ContactSpec(0, near, f"{f}CHEECK", CHEEK_KISS_GAP_M, limb="mouth") if spec.variant == "cheek"
                 else ContactSpec(0, near, "mouth", KISS_GAP_M, limb="mouth"))
        return mouth, ContactSpec(0, near, f"{f}SHO", SKIN_GAP_M, normal="up")
    if spec.name == "hug":
        return (ContactSpec(0, near, f"{n}BSH", HUG_GAP_M, normal="out"),
                ContactSpec(1, far, f"{f}BAK", HUG_GAP_M, normal="out"))
    if spec.name == "side_hug":
        return (ContactSpec(0, near, f"{n}SHO", SKIN_GAP_M, normal="up"),)
    if spec.name == "hold_hands":
        return (ContactSpec(0, near, f"palm:{far}", PALM_GAP_M),)
    raise ValueError(f"no side-by-side seated contacts for {spec.name!r}")


#: Who turns its head to the other besides the toucher: in a cheek kiss and an arm round the shoulders the
#: one touched keeps looking ahead (its cheek or shoulders offered).
BOTH_TURN = ("hug", "hold_hands")
#: The kisser solves its sideways and forward lean, the lift of its face and its chest's turn to reach
#: the mark; the one kissed leans this far sideways to meet it (``roll``, radians: a taller one bends
#: down to it, a shorter one less far than the kisser) and tilts its head to it (at
#: ``interaction.PARTNER_SCALE`` of the cost).
KISS_UNKNOWNS = ("roll", "lean", "head_pitch", "twist")
MEET_ROLL = 0.45
MEET_UNKNOWNS = ("head_roll",)


def _turn_to(person, sign: float, head: float, weight) -> None:
    """Turn ``person``'s chest and head towards its partner (``sign`` +1: to its left), shaped by ``weight`` (T,)."""
    person.curves["twist"] += sign * CHEST_TURN * weight
    person.curves["head_yaw"] += sign * head * weight


def _kiss_reach(people, touch, weight, key: int, sign: float) -> None:
    """Lean the kisser (A) until its mouth is ``touch.gap`` from its mark on B at ``key`` (:data:`KISS_UNKNOWNS`),
    B leaning in to meet it (``MEET_ROLL``; ``sign`` +1: B sits on A's left) and tilting its head
    (:data:`MEET_UNKNOWNS`)."""
    from pipeline.motion.interaction import bend_over, contact_goal, gap_residual, mouth_points

    a, b = people
    b.curves["roll"] += sign * MEET_ROLL * weight  # + rolls to the right: to A when B sits on A's left
    residual = gap_residual(a, b, lambda ctx: mouth_points(a.body, ctx.markers(a)), contact_goal(touch, people),
                            touch.gap, key)
    bend_over(a, b, residual, weight, KISS_UNKNOWNS, partner=MEET_UNKNOWNS)


def play_beside(people, spec, touches, near: str, intensity: float) -> int:
    """Script a side-by-side seated interaction on both partners and solve their trunks to reach; return its key frame.

    Parameters
    ----------
    people : (Following, Following)
        A and B, each held in its seated pose.
    spec : InteractionSpec
    touches : tuple of ContactSpec
        :func:`beside_touches` for ``near``.
    near : {"Left", "Right"}
        The side of A that B sits on.
    intensity : float
        The match's gesture amplitude (a swing of held hands).
    """
    from pipeline.motion.interaction import _palms_meet, contact_goal, window
    from pipeline.motion.seated_pair import _bend_into_reach, touching_sides

    a, b = people
    t, duration = a.t, a.frames / a.fps
    hold = window(t, 0.5, duration - 0.5, 0.8)
    sign = 1.0 if near == "Left" else -1.0  # A turns this way to B, B the other way to A
    key = int(round(0.5 * duration * a.fps))
    _turn_to(a, sign, HEAD_TURN[spec.name], hold)
    if spec.name in BOTH_TURN or spec.name == "kiss" and spec.variant != "cheek":
        _turn_to(b, -sign, HEAD_TURN[spec.name], hold)
    mouth = next((touch for touch in touches if touch.limb == "mouth"), None)
    for touch in touches:
        if touch.limb == "mouth":
            continue
        if touch.target.startswith("palm:"):
            middle = np.array([*(0.5 * (a.xy + b.xy)), 0.5 * (a.base[1][0, 2] + b.base[1][0, 2]) + HANDS_UP_M])
            swing = HANDS_SWING_M * intensity * np.sin(2 * np.pi * 0.4 * t) * hold
            _palms_meet(a, b, touch, lambda ctx: middle + (HANDS_FORWARD_M + swing)[:, None] * a.forward, hold)
        else:
            people[touch.person].reach(touch.side, contact_goal(touch, people), hold,
                                       pole="back" if touch.target[1:] in ("BSH", "BAK") else "down")
    for person in (0, 1):
        if touching_sides(touches, person):
            _bend_into_reach(people, touches, person, REACH_UNKNOWNS)
    if mouth is not None:
        kiss = window(t, 0.9, duration - 0.9, 0.5)
        key = int(np.argmax(kiss))
        _kiss_reach(people, mouth, kiss, key, sign)
        a.holds["mouth"] = kiss
    return key
