"""Single-person action clips: the ``act`` generator (look, point, nod, clap, kneel, jump, ...).

Every canonical action in :data:`ACT_ACTIONS` is its own clip, played from the character's
current state. Standing, a clip is written as an interaction person is
(:class:`pipeline.motion.interaction.Person`): trunk, head and hips follow curves over
time, each hand follows a target (a gesture in the body's frame, a point on the body such
as the ear or the mouth, or a point in the scene) solved by arm IK, and the legs are solved
onto the feet, which stay planted unless the action moves them (a kneel's back foot, a
jump's flight) or walks (tiptoe, pace, storm off, collapse). Sitting, the hips and legs
keep the seated pose and only the upper body moves (read, phone, drink, nod, ...).
The first frames blend in from the start state; a clip that goes down (kneel, crouch,
pick up) comes back up, so every standing clip ends standing on its own feet.

An action outside the vocabulary is an error naming the closest known ones
(:func:`closest_actions`); nothing is silently replaced.
"""

from __future__ import annotations

import difflib
from dataclasses import dataclass
from typing import Callable

import numpy as np

from pipeline.body.quaternion import slerp, smoothstep
from pipeline.errors import MotionError
from pipeline.motion.generators import register
from pipeline.motion.interaction import (BLEND_FRAMES, PALM_GAP_M, Person, PoseContext, bow_body, palm_points,
                                         solve_arms, wave_hand, window)
from pipeline.motion.locomotion import walk, wrap
from pipeline.motion.pose import SIDES, Y_AXIS, Z_AXIS, yaw_of
from pipeline.motion.types import Motion, Segment, State

#: Beyond this angle to the target (radians) the body turns on its feet before looking or pointing.
TURN_FIRST_RAD = 1.0
#: Eye height below the top of the body, metres (where a look is aimed from).
EYES_BELOW_TOP_M = 0.11


@dataclass(frozen=True)
class Action:
    """One clip of the vocabulary.

    Attributes
    ----------
    description : str
        What the clip shows, for the parser and ``orders``.
    seconds : float
        Clip length (walking actions: the part in place).
    build : callable
        ``build(performer, aim, target) -> key time (s)``: adds the action's curves and hand targets.
    seated : bool
        May play while sitting (upper body only).
    """

    description: str
    seconds: float
    build: Callable
    seated: bool = False


class Performer(Person):
    """A person standing (or sitting) where ``start`` left it, for ``seconds``.

    Adds to :class:`Person` a shoulder-raise curve (a shrug), foot pitch and lift per frame
    (rolling onto the toes, a jump), and the seated trunk (the start pose held, upper body bent).
    """

    def __init__(self, body, start: State, seconds: float, fps: float, rng):
        frames = max(2, int(round(seconds * fps)))
        super().__init__(body, start.xy, float(yaw_of(start.facing)), frames, fps, rng)
        self.start = start
        self.feet = np.asarray(start.feet, dtype=np.float64)
        self.curves["shoulders"] = np.zeros(frames)
        #: (T, 2) radians per foot (> 0 toes up, < 0 heel up) and (T, 2) metres of lift; None: flat on the floor.
        self.pitch = None
        self.lift = None

    @property
    def seated(self) -> bool:
        """Return whether the performer sits (its legs and hips keep the seated pose)."""
        return self.start.seated is not None

    def foot_placement(self) -> dict:
        """Return the feet for ``Rig.solve_legs``: the base placement, rolled by ``pitch`` and raised by ``lift``."""
        if self.pitch is None and self.lift is None:
            return super().foot_placement()
        anchors = (np.repeat(self.feet[None], self.frames, axis=0) if self.foot_path is None
                   else np.asarray(self.foot_path[0], dtype=np.float64))
        pitch = np.zeros((self.frames, 2)) if self.pitch is None else self.pitch
        lift = np.zeros((self.frames, 2)) if self.lift is None else self.lift
        return {side: self.rig.foot_world(side, anchors[:, k], pitch[:, k], lift[:, k]) for k, side in enumerate(SIDES)}

    def bend(self, rotations):
        """Bend spine, neck and head as :class:`Person` does, and raise the shoulders by the ``shoulders`` curve."""
        super().bend(rotations)
        # The clavicles point outwards: turning about the body's back axis lifts the left one by
        # a negative angle and the right one by a positive one.
        self.rig.rotate(rotations, "LeftShoulder", Y_AXIS, -0.3 * self.curves["shoulders"])
        self.rig.rotate(rotations, "RightShoulder", Y_AXIS, 0.3 * self.curves["shoulders"])

    def trunk(self):
        """Return (rotations (T, J, 4), root (T, 3)) before the arms: standing on the feet, or seated."""
        if not self.seated:
            return super().trunk()
        rotations = np.repeat(np.asarray(self.start.rotations, dtype=np.float64)[None], self.frames, axis=0)
        self.bend(rotations)
        return rotations, np.repeat(np.asarray(self.start.root, dtype=np.float64)[None], self.frames, axis=0)

    def perform(self) -> tuple[np.ndarray, np.ndarray]:
        """Return (rotations (T, J, 4), root (T, 3)): trunk, arms on their targets, blended in from the start."""
        trunks = [self.trunk()]
        ctx = PoseContext([self], trunks)
        # Targets on the performer's own body (ear, mouth, elbow) follow the solved arms: a second pass.
        for _ in range(2):
            ctx.update(solve_arms([self], ctx, trunks))
        rotations, root = (np.array(a, dtype=np.float64) for a in ctx.poses[0])
        count = min(BLEND_FRAMES, self.frames)
        blend = smoothstep(np.arange(1, count + 1) / count)
        start_rotations = np.broadcast_to(np.asarray(self.start.rotations, dtype=np.float64), rotations[:count].shape)
        rotations[:count] = slerp(start_rotations, rotations[:count], np.broadcast_to(blend[:, None], (count, rotations.shape[1])))
        root[:count] = self.start.root + blend[:, None] * (root[:count] - self.start.root)
        if not self.seated:
            rotations = self.rig.solve_legs(rotations, root, self.foot_placement())
        return rotations, root

    # -- targets ------------------------------------------------------------------------------

    def shoulder_offset(self, side, forward, outward, up):
        """Return ``target(ctx) -> (T, 3)``: the shoulder plus (forward, outward, up) metres in the body frame."""
        sign = 1.0 if side == "Left" else -1.0

        def target(ctx):
            shoulder = ctx.joint(self, f"{side}Arm")
            offset = (np.asarray(forward, dtype=np.float64)[..., None] * self.forward
                      + sign * np.asarray(outward, dtype=np.float64)[..., None] * self.left
                      + np.asarray(up, dtype=np.float64)[..., None] * Z_AXIS)
            return shoulder + np.broadcast_to(offset, shoulder.shape)
        return target

    def on_head(self, side, forward, outward, down):
        """Return ``target(ctx) -> (T, 3)``: beside the head on ``side`` (temple markers), offset in the body frame."""
        sign = 1.0 if side == "Left" else -1.0
        prefix = side[0]

        def target(ctx):
            temple = 0.5 * (ctx.marker(self, f"{prefix}FHD") + ctx.marker(self, f"{prefix}BHD"))
            return temple + forward * self.forward + sign * outward * self.left - down * Z_AXIS
        return target

    def mouth(self, forward, down):
        """Return ``target(ctx) -> (T, 3)``: in front of the mouth (between the cheek markers), metres."""
        def target(ctx):
            cheeks = 0.5 * (ctx.marker(self, "LCHEECK") + ctx.marker(self, "RCHEECK"))
            return cheeks + forward * self.forward - down * Z_AXIS
        return target

    def look_at(self, aim, weight, chest_share=0.35):
        """Turn chest and head towards world point ``aim`` (3,), weighted by ``weight`` (T,); return the turn (rad)."""
        turn = float(np.clip(wrap(yaw_of(np.asarray(aim[:2]) - self.xy) - self.yaw), -TURN_FIRST_RAD - 0.2,
                             TURN_FIRST_RAD + 0.2))
        eyes = self.body.height_m - EYES_BELOW_TOP_M - (0.4 if self.seated else 0.0)
        distance = max(float(np.linalg.norm(np.asarray(aim[:2]) - self.xy)), 0.3)
        up = float(np.clip(np.arctan2(aim[2] - eyes, distance), -0.6, 0.5))
        self.curves["twist"] += chest_share * turn * weight
        self.curves["head_yaw"] += (1 - chest_share) * turn * weight
        self.curves["head_pitch"] -= up * weight
        return turn


# -- the clips: each adds curves and targets to a Performer and returns its key time (s) -------------

def _duration(p):
    return p.frames / p.fps


def _look(p, aim, target):
    d = _duration(p)
    hold = window(p.t, 0.3, d - 0.3, 0.7)
    p.look_at(aim if aim is not None else _ahead(p, 2.0, 1.5, 0.6), hold)
    p.curves["lean"] += 0.03 * hold
    return 0.5 * d


def _look_window(p, aim, target):
    d = _duration(p)
    hold = window(p.t, 0.3, d - 0.3, 0.9)
    p.look_at(aim if aim is not None else _ahead(p, 3.0, 1.6), hold, chest_share=0.45)
    p.curves["lean"] += 0.05 * hold
    # Hands clasped behind the back, the stance of someone gazing out.
    for side in SIDES:
        p.reach(side, p.shoulder_offset(side, -0.2, -0.1, -0.5), 0.8 * hold, pole="back")
    return 0.5 * d


def _look_around(p, aim, target):
    d = _duration(p)
    sweep = 1.0 * np.sin(2 * np.pi * (p.t - 0.4) / (d - 0.8)) * window(p.t, 0.4, d - 0.4, 0.5)
    p.curves["twist"] += 0.4 * sweep
    p.curves["head_yaw"] += 0.6 * sweep
    p.curves["head_pitch"] -= 0.12 * window(p.t, 0.4, d - 0.4, 0.6)
    return 0.25 * (d - 0.8) + 0.4


def _point(p, aim, target):
    d = _duration(p)
    aim = aim if aim is not None else _ahead(p, 3.0, 1.2)
    turn = float(wrap(yaw_of(np.asarray(aim[:2]) - p.xy) - p.yaw))
    side = "Left" if turn > 0.15 else "Right"
    hold = window(p.t, 0.4, d - 0.4, 0.5)
    p.look_at(aim, hold, chest_share=0.3)
    reach = _arm_length(p, side) * 1.05

    def hand(ctx):
        shoulder = ctx.joint(p, f"{side}Arm")
        direction = aim - shoulder
        return shoulder + reach * direction / np.linalg.norm(direction, axis=1, keepdims=True)
    p.reach(side, hand, hold, pole="down")
    return 0.5 * d


def _nod(p, aim, target):
    d = _duration(p)
    count, rate, begin = 3, 1.6, 0.4
    nods = 0.5 * (1 - np.cos(2 * np.pi * rate * (p.t - begin))) * ((p.t > begin) & (p.t < begin + count / rate))
    p.curves["head_pitch"] += 0.32 * nods
    p.curves["lean"] += 0.03 * nods
    return begin + 0.5 / rate


def _shake_head(p, aim, target):
    d = _duration(p)
    shake = np.sin(2 * np.pi * 1.6 * (p.t - 0.4)) * window(p.t, 0.4, d - 0.6, 0.3)
    p.curves["head_yaw"] += 0.5 * shake
    p.curves["head_pitch"] += 0.06 * window(p.t, 0.3, d - 0.4, 0.4)
    return 0.4 + 0.25 / 1.6


def _shrug(p, aim, target):
    d = _duration(p)
    up = window(p.t, 0.5, d - 0.7, 0.35)
    p.curves["shoulders"] += up
    p.curves["head_roll"] += 0.12 * up
    p.curves["head_pitch"] -= 0.04 * up
    for side in SIDES:
        # Elbows at the sides, forearms out and open: "I don't know".
        p.reach(side, p.shoulder_offset(side, 0.22, 0.28, -0.36), up, pole="down")
    return 0.5 * d


def _clap(p, aim, target):
    d = _duration(p)
    hold = window(p.t, 0.3, d - 0.4, 0.45)
    rate, begin = 2.2, 0.9
    beat = 0.5 * (1 + np.cos(2 * np.pi * rate * (p.t - begin)))
    gap = np.where(p.t < begin, 1.0, beat)
    half = 0.5 * PALM_GAP_M + 0.09 * gap

    def hand(side):
        sign = 1.0 if side == "Left" else -1.0

        def target(ctx):
            chest = ctx.joint(p, "Spine2")
            centre = chest + 0.34 * p.forward + 0.02 * Z_AXIS
            return centre + (sign * half)[:, None] * p.left
        return target
    for side in SIDES:
        p.reach(side, hand(side), hold, pole="down")
    p.curves["head_pitch"] += 0.05 * hold
    return begin + 0.5 / rate


def _cheer(p, aim, target):
    d = _duration(p)
    up = window(p.t, 0.3, d - 0.4, 0.4)
    pump = 0.05 * np.sin(2 * np.pi * 2.0 * (p.t - 0.7))
    for side in SIDES:
        p.reach(side, p.shoulder_offset(side, 0.1, 0.2, 0.55 + pump), up, pole="out")
    p.curves["head_pitch"] -= 0.25 * up
    p.curves["lean"] -= 0.06 * up
    p.curves["dip"] += 0.03 * up * 0.5 * (1 - np.cos(2 * np.pi * 2.0 * (p.t - 0.7)))
    return 0.5 * d


def _cross_arms(p, aim, target):
    d = _duration(p)
    hold = window(p.t, 0.4, d - 0.5, 0.6)
    # Each hand under the other arm's elbow: the right forearm over, the left one under.
    p.reach("Right", p.shoulder_offset("Right", 0.25, -0.27, -0.27), hold, pole="out")
    p.reach("Left", p.shoulder_offset("Left", 0.19, -0.25, -0.33), hold, pole="out")
    p.curves["lean"] -= 0.04 * hold
    p.curves["head_pitch"] -= 0.04 * hold
    return 0.5 * d


def _wave(p, aim, target):
    d = _duration(p)
    wave_hand(p, p.t, window(p.t, 0.3, d - 0.5, 0.5), 1.0)
    if aim is not None:
        p.look_at(aim, window(p.t, 0.2, d - 0.3, 0.5))
    return 1.2


def _bow(p, aim, target):
    d = _duration(p)
    bow_body(p, window(p.t, 0.4, d - 0.6, 0.8), 1.0)
    return 0.5 * d


def _ahead(p, distance, height, turn=0.0):
    """Return the point ``distance`` m away at ``height`` m, ``turn`` radians left of the facing, (3,)."""
    c, s = np.cos(turn), np.sin(turn)
    forward = p.forward[:2]
    direction = np.array([c * forward[0] - s * forward[1], s * forward[0] + c * forward[1]])
    return np.array([*(p.xy + distance * direction), height])


def _arm_length(p, side):
    """Return the shoulder-to-palm length of an arm, metres."""
    bind = p.body.bind_transforms
    joints = [p.body.joint_index(f"{side}{n}") for n in ("Arm", "ForeArm", "Hand")]
    palm = palm_points(p.body, bind[None], side)[0]
    return float(np.linalg.norm(bind[joints[1], :3, 3] - bind[joints[0], :3, 3])
                 + np.linalg.norm(bind[joints[2], :3, 3] - bind[joints[1], :3, 3])
                 + np.linalg.norm(palm - bind[joints[2], :3, 3]))


ACTIONS = {
    "look": Action("head and chest turn towards the target and hold", 3.0, _look, seated=True),
    "look_around": Action("head and chest sweep left and right", 4.0, _look_around, seated=True),
    "look_window": Action("gaze out of the window, hands behind the back", 4.5, _look_window, seated=True),
    "point": Action("an arm extended at the target, looking at it", 3.0, _point, seated=True),
    "nod": Action("three nods of the head", 3.0, _nod, seated=True),
    "shake_head": Action("the head shakes no", 3.0, _shake_head, seated=True),
    "shrug": Action("shoulders up, forearms open", 2.5, _shrug, seated=True),
    "clap": Action("hands clap in front of the chest", 3.5, _clap, seated=True),
    "cheer": Action("both arms up, pumping", 3.0, _cheer, seated=True),
    "cross_arms": Action("arms folded across the chest", 4.0, _cross_arms, seated=True),
    "wave": Action("a hand raised and waving", 3.0, _wave, seated=True),
    "bow": Action("a bow from the waist", 3.0, _bow),
}
#: Canonical action name -> what its clip shows (the vocabulary the plot parser maps verbs to).
ACT_ACTIONS = {name: action.description for name, action in ACTIONS.items()}


def closest_actions(name: str, count: int = 3) -> list[str]:
    """Return the ``count`` canonical action names nearest to ``name`` in spelling, nearest first."""
    names = list(ACTIONS)
    key = (name or "").strip().lower().replace(" ", "_").replace("-", "_")
    ratios = [difflib.SequenceMatcher(None, key, known).ratio() for known in names]
    return [names[i] for i in np.argsort(-np.asarray(ratios), kind="stable")[:count]]


def _aim(task, scene) -> np.ndarray | None:
    """Return the world point (3,) the order's target offers to look or point at: its box centre, or None."""
    target = task.target
    if target is None and task.order.action == "look_window":
        target = next((o for o in scene.objects if o.label == "window"), None)
    if target is None:
        return None
    return 0.5 * (np.asarray(target.bounds[0], dtype=np.float64) + np.asarray(target.bounds[1], dtype=np.float64))


@register("act")
def act(task, start: State, scene, body, rng) -> Motion:
    """Return the clip of an ``act`` order: the action ``task.order.action`` played from ``start``.

    Raises
    ------
    MotionError
        An unknown action (naming the closest known ones), or one that cannot play in the
        character's state (a jump while sitting, anything while lying).
    """
    name = task.order.action
    if name not in ACTIONS:
        raise MotionError(f"unknown action {name!r}; closest known: {', '.join(closest_actions(name))}",
                          where=task.where)
    action = ACTIONS[name]
    if start.seated is not None and (start.seated.kind != "sit" or not action.seated):
        raise MotionError(f"{name!r} cannot be played while {start.seated.kind}-ing on {start.seated.prim_path}; "
                          "add a stand order first", where=task.where)
    aim = _aim(task, scene)
    parts = []
    if aim is not None and start.seated is None:
        turn = float(wrap(yaw_of(aim[:2] - start.xy) - yaw_of(start.facing)))
        if abs(turn) > TURN_FIRST_RAD:
            turning = walk(body, start, start.xy[None], task.fps, rng, final_yaw=float(yaw_of(aim[:2] - start.xy)))
            parts.append(turning)
            start = turning.end_state
    performer = Performer(body, start, action.seconds, task.fps, rng)
    key = action.build(performer, aim, task.target)
    rotations, root = performer.perform()
    end = State(rotations[-1].astype(np.float32), root[-1].astype(np.float32), np.asarray(start.facing),
                np.asarray(start.feet), start.seated)
    offset = sum(part.frames for part in parts)
    check = {"kind": "act", "action": name, "order_index": task.index,
             "frame": offset + int(np.clip(round(key * task.fps), 0, performer.frames - 1))}
    parts.append(Motion(task.fps, root, rotations, end_state=end))
    motion = Motion(task.fps, np.concatenate([m.root_translation for m in parts]),
                    np.concatenate([m.joint_rotations for m in parts]),
                    [Segment(task.index, "act", 0, offset + performer.frames)], end_state=end, checks=[check])
    return motion
