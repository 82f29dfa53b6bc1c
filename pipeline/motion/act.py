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

from dataclasses import dataclass, replace
from typing import Callable

import numpy as np

from pipeline.body.kinematics import forward_kinematics
from pipeline.body.quaternion import slerp, smoothstep
from pipeline.body.skinning import skin
from pipeline.errors import MotionError, SceneError
from pipeline.motion.generators import (HELD_POSES, free_standing, get_generator, grid_path, leave_route, walked_out,
                                        register)
from pipeline.motion.interaction import (BLEND_FRAMES, Person, PoseContext, bow_body, palm_points, solve_arms,
                                         wave_hand, window)
from pipeline.motion.interaction_library import PALM_GAP_M
from pipeline.motion.locomotion import walk, wrap
from pipeline.motion.pose import SIDES, X_AXIS, Y_AXIS, Z_AXIS, facing_of, rig_for, yaw_of
from pipeline.motion.seat import SIT_DOWN_S, seat_motion
from pipeline.motion.types import Motion, Seated, Segment, State, concatenate
from pipeline.scene.navmesh import find_path
from pipeline.scene.targets import NEAR_BAND_M, reachable_cells
from pipeline.scene.vocabulary import canonical_class
from pipeline.text.actions import closest_actions

#: Beyond this angle to the target (radians) the body turns on its feet before looking or pointing; ...
TURN_FIRST_RAD = 1.0
#: ... to a person it is done at ("nods at Amy", "shrugs at him"), beyond this one: it is done facing them.
TURN_TO_PARTNER_RAD = 0.3
#: Sitting, the seat holds the hips: a look or gesture at something turns the chest by this share of the
#: way to it, at most this far (radians, about 34 deg: what the spine turns comfortably), and the head
#: the rest; ``interaction.Person.bend`` turns the spine by ``SPINE_TWIST`` of the ``twist`` curve.
SEATED_CHEST_SHARE = 0.5
SEATED_CHEST_MAX_RAD = 0.6
SPINE_TWIST = 0.7
#: Eye height below the top of the body, metres (where a look is aimed from).
EYES_BELOW_TOP_M = 0.11
#: A kneel needs free floor behind the standing spot (the back foot, the calf, the back) to this depth, metres;
#: with less the character first steps forward by what is missing (at most ``KNEEL_ROOM_M``).
KNEEL_ROOM_M = 0.75
#: Kneeling before someone (a proposal): from farther than the second distance the character first walks
#: up to the first (pelvis to the partner's pelvis while standing, metres; kneeling takes the hips ~0.25 m back), facing it.
KNEEL_BEFORE_M = (0.7, 0.9)
#: A kneel: how far the right foot steps back (metres), and how high the knee's skin rests above the floor.
KNEEL_STEP_M = 0.55
KNEE_CLEARANCE_M = 0.008
#: Desk tops (metres) one writes or types at sitting and standing.
DESK_TOP_SEATED_M = (0.35, 1.0)
DESK_TOP_STANDING_M = (0.6, 1.2)
#: Standing at a desk or a table, one first steps square to one of its sides (not off a corner: at least
#: this far in from the side's ends, metres), on free floor this far from its edge (pelvis, metres; the
#: nearest such ring), facing it.
SIDE_MARGIN_M = 0.15
AT_SURFACE_M = (0.3, 0.6)
#: Palm centre height when a hand reaches the floor, metres (the fingertips, pointing down, just touch it).
FLOOR_PALM_M = 0.13
#: Picking up from or putting down on a place: its top counts as a surface within this range of heights
#: (a coffee table to a counter), metres; the palm centre comes this far over it (holding a cup or book),
#: this far in over its near edge, metres.
SURFACE_TOP_M = (0.3, 1.3)
#: A taller place (a bookshelf, a wardrobe) is reached into at a shelf this far below its top, at most
#: this high (the palm at chest height), metres.
SHELF_BELOW_TOP_M = 0.35
SHELF_MAX_M = 1.1
SURFACE_PALM_M = 0.09
SURFACE_IN_M = 0.1
#: The floor reach's squat and forward bend are scaled down linearly to nothing for a surface this high, metres; ...
SURFACE_NO_BEND_M = 1.1
#: ... a surface whose near edge is farther ahead than this adds this much forward lean per metre beyond it
#: (radians per metre, at most ``SURFACE_LEAN_MAX_RAD``): the arm reaches in over the edge.
SURFACE_LEAN_FROM_M = 0.25
SURFACE_LEAN_PER_M = 1.2
SURFACE_LEAN_MAX_RAD = 0.45
#: A shrug turns each clavicle up by this much at its height, radians (shoulders up ~8 cm).
SHRUG_RAD = 0.8
#: A jump's time in the air, seconds (0.35 s: about 15 cm up).
JUMP_FLIGHT_S = 0.35
#: Storming off walks this fast; pacing this fast over at most ``PACE_M`` each way (m/s, metres).
STORM_SPEED_MPS = 1.6
PACE_SPEED_MPS = 0.9
PACE_M = 1.8
#: A walking act that goes on out through the door (``walk_or_out``) is planned this far past the leave's usual
#: end outside, so that it has not begun to brake when it goes out of sight (from 1.6 m/s it brakes over about
#: 0.9 m), metres.
WALK_OUT_ONWARD_M = 1.2
#: Of such a walk, the leave's frames are the last this far up to the door's free spot and on through the door
#: (the act's the rest: the storm's setting off), metres.
WALK_OUT_LEAVE_M = 1.5
#: Tiptoeing without a target goes at most this far ahead (metres), at this pace (of the ordinary walk).
TIPTOE_MAX_M = 1.6
TIPTOE_PACE = 0.5
#: A collapse drops onto the seat in this long (a normal sit takes ``seat.SIT_DOWN_S``), seconds.
COLLAPSE_S = 0.8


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
        #: Whether a clip turned chest and head to its aim (:meth:`look_at`).
        self.aimed = False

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
        self.rig.rotate(rotations, "LeftShoulder", Y_AXIS, -SHRUG_RAD * self.curves["shoulders"])
        self.rig.rotate(rotations, "RightShoulder", Y_AXIS, SHRUG_RAD * self.curves["shoulders"])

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
        """Turn chest and head towards world point ``aim`` (3,), weighted by ``weight`` (T,); return the turn (rad).

        Standing, the chest (hips included) takes ``chest_share`` of the turn. Sitting, the hips stay on
        the seat and the chest turns ``SEATED_CHEST_SHARE`` of it, at most ``SEATED_CHEST_MAX_RAD``;
        the head turns the rest either way.
        """
        turn = float(np.clip(wrap(yaw_of(np.asarray(aim[:2]) - self.xy) - self.yaw), -TURN_FIRST_RAD - 0.2,
                             TURN_FIRST_RAD + 0.2))
        eyes = self.body.height_m - EYES_BELOW_TOP_M - (0.4 if self.seated else 0.0)
        distance = max(float(np.linalg.norm(np.asarray(aim[:2]) - self.xy)), 0.3)
        up = float(np.clip(np.arctan2(aim[2] - eyes, distance), -0.6, 0.5))
        chest = (float(np.clip(SEATED_CHEST_SHARE * turn, -SEATED_CHEST_MAX_RAD, SEATED_CHEST_MAX_RAD))
                 if self.seated else chest_share * turn)
        self.curves["twist"] += (chest / SPINE_TWIST if self.seated else chest) * weight
        self.curves["head_yaw"] += (turn - chest) * weight
        self.curves["head_pitch"] -= up * weight
        self.aimed = True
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
    p.curves["head_pitch"] += 0.42 * nods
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
        p.reach(side, p.shoulder_offset(side, 0.24, 0.1, -0.36), up, pole="back")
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
    p.reach("Right", p.shoulder_offset("Right", 0.2, -0.3, -0.22), hold, pole="down")
    p.reach("Left", p.shoulder_offset("Left", 0.15, -0.28, -0.27), hold, pole="down")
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


def _phone(p, aim, target):
    d = _duration(p)
    hold = window(p.t, 0.3, d - 0.4, 0.6)
    talk = np.sin(2 * np.pi * 0.6 * p.t)
    # The palm on the right ear, the phone between them.
    # The elbow in front and down, the forearm up to the ear.
    p.reach("Right", p.on_head("Right", 0.03, 0.06, 0.1), hold, pole="front")
    p.reach("Left", p.shoulder_offset("Left", 0.26 + 0.04 * talk, 0.06, -0.36), 0.7 * window(p.t, 1.2, d - 1.0, 0.5))
    p.curves["head_roll"] += 0.12 * hold
    p.curves["head_yaw"] += 0.15 * talk * hold
    p.curves["head_pitch"] += 0.06 * hold
    return 0.5 * d


def _drink(p, aim, target):
    d = _duration(p)
    hold = window(p.t, 0.3, d - 0.3, 0.6)
    sip = window(p.t, 1.1, 2.8, 0.6)
    # A cup held at the chest, raised to the lips, the head tipping back to drink.
    p.reach("Right", p.shoulder_offset("Right", 0.3, -0.04, -0.3), hold * (1 - sip), pole="down")
    p.reach("Right", p.mouth(0.07, 0.03), sip, pole="front")
    p.curves["head_pitch"] -= 0.3 * window(p.t, 1.5, 2.5, 0.4)
    return 1.95


def _read(p, aim, target):
    d = _duration(p)
    hold = window(p.t, 0.3, d - 0.4, 0.6)
    page = window(p.t, 2.4, 3.2, 0.3)
    # A book held open in both hands; halfway the right hand turns a page.
    p.reach("Left", p.shoulder_offset("Left", 0.34, -0.1, -0.27), hold, pole="down")
    p.reach("Right", p.shoulder_offset("Right", 0.34, -0.1, -0.27), hold * (1 - page), pole="down")
    p.reach("Right", p.shoulder_offset("Right", 0.36, -0.3, -0.22), page, pole="down")
    p.curves["head_pitch"] += 0.5 * hold
    p.curves["lean"] += 0.04 * hold
    return 0.5 * d


def _desk(p, target):
    """Return (top height, forward distance) of the desk in front of the performer, metres; None if out of reach.

    A desk is the target object when its top is at desk height (sitting: any height from the
    seat up to the chest) and its box is within reach of the hips.
    """
    if not _desk_height(target, p.seated):
        return None
    low, high = np.asarray(target.bounds[0], dtype=np.float64), np.asarray(target.bounds[1], dtype=np.float64)
    top = float(high[2])
    along = np.linspace(0.0, 1.0, 51)
    inside = np.flatnonzero(np.all((p.xy + along[:, None] * p.forward[:2] >= low[:2] - 0.05)
                                   & (p.xy + along[:, None] * p.forward[:2] <= high[:2] + 0.05), axis=1))
    if not len(inside):
        return None
    return top, float(along[inside[0]])


def _desk_height(target, seated: bool) -> bool:
    """Return whether ``target``'s top is at desk height for someone sitting or standing."""
    if target is None:
        return False
    lowest, highest = DESK_TOP_SEATED_M if seated else DESK_TOP_STANDING_M
    return lowest <= float(target.bounds[1][2]) <= highest


def _step_to_surface(task, start, scene, body, rng):
    """Return the few steps (a Motion) to stand square to the target desk's (table's, counter's) side
    facing it (:func:`surface_spot`), or None.

    None when there is no need (already within 0.08 m of that spot and facing it) or no such spot.
    """
    found = surface_spot(scene, task.target.bounds, start.xy)
    if found is None:
        return None
    spot, toward = found
    facing = float(np.asarray(start.facing) @ toward)
    if np.linalg.norm(spot - start.xy) < 0.08 and facing > np.cos(0.3):
        return None
    steps = walk(body, start, grid_path(scene, start.xy, spot, task.where), task.fps, rng,
                 final_yaw=float(yaw_of(toward)), speed_mps=0.8)
    steps.checks = []
    return steps


def surface_spot(scene, bounds, start_xy) -> tuple[np.ndarray, np.ndarray] | None:
    """Return where to stand at a box to use its top, (2,) metres, and the unit way (2,) to face it; or None.

    Of the free floor reachable from ``start_xy`` (2,) lying ``AT_SURFACE_M`` from the box (2, 3),
    square to one of its sides (``SIDE_MARGIN_M`` in from its ends), the ring nearest the box,
    then the spot nearest to ``start_xy``; facing straight at the side.
    """
    grid = scene.walkable
    cells = grid.cell_to_world(np.argwhere(grid.walkable & reachable_cells(grid, start_xy)))
    low, high = (np.asarray(b[:2], dtype=np.float64) for b in bounds)
    nearest = np.clip(cells, low, high)
    gaps = np.linalg.norm(cells - nearest, axis=1)
    square = np.any((cells > low + SIDE_MARGIN_M) & (cells < high - SIDE_MARGIN_M), axis=1)
    keep = square & (gaps >= AT_SURFACE_M[0]) & (gaps <= AT_SURFACE_M[1])
    keep[keep] = free_standing(scene, cells[keep])
    if not keep.any():
        return None
    cells, nearest, gaps = cells[keep], nearest[keep], gaps[keep]
    ring = gaps <= gaps.min() + NEAR_BAND_M
    pick = np.flatnonzero(ring)[np.argmin(np.linalg.norm(cells[ring] - start_xy, axis=1))]
    return cells[pick], (nearest[pick] - cells[pick]) / gaps[pick]


def _desk_hands(p, desk, tap):
    """Put both palms on the desk in front (``desk`` from :func:`_desk`), lifted by ``tap`` (T, 2) metres."""
    top, edge = desk
    forward = float(np.clip(edge + 0.15, 0.3, 0.55))
    hold = window(p.t, 0.3, _duration(p) - 0.4, 0.6)
    for k, side in enumerate(SIDES):
        sign = 1.0 if side == "Left" else -1.0
        point = np.array([*(p.xy + forward * p.forward[:2] + sign * 0.15 * p.left[:2]), top + 0.04])
        p.reach(side, lambda ctx, point=point, k=k: point + tap[:, k:k + 1] * Z_AXIS, hold, pole="out")
    shoulder_z = p.body.height_m * (0.6 if p.seated else 0.82)
    p.curves["lean"] += float(np.clip((shoulder_z - top - 0.45) / 0.6, 0.0, 0.8)) * hold
    p.curves["head_pitch"] += 0.35 * hold


def _write(p, aim, target):
    d = _duration(p)
    desk = _desk(p, target)
    scribble = window(p.t, 0.9, d - 0.7, 0.3)
    strokes = np.column_stack([0.012 * np.sin(2 * np.pi * 3.0 * p.t) * scribble, np.zeros(p.frames)])
    if desk is not None:
        _desk_hands(p, desk, strokes)
        return 0.5 * d
    hold = window(p.t, 0.3, d - 0.4, 0.6)
    # Standing: a notepad in the left hand, the right hand writing on it.
    drift = 0.04 * np.sin(2 * np.pi * 0.4 * p.t) * scribble
    p.reach("Left", p.shoulder_offset("Left", 0.28, -0.08, -0.38), hold, pole="down")
    p.reach("Right", p.shoulder_offset("Right", 0.3 + 0.5 * strokes[:, 0], -0.14 + drift, -0.33 + strokes[:, 0]),
            hold, pole="down")
    p.curves["head_pitch"] += 0.45 * hold
    return 0.5 * d


def _type(p, aim, target):
    d = _duration(p)
    desk = _desk(p, target)
    taps = window(p.t, 0.9, d - 0.7, 0.3)
    tap = 0.012 * np.column_stack([np.maximum(0, np.sin(2 * np.pi * 4.0 * p.t)),
                                   np.maximum(0, -np.sin(2 * np.pi * 4.0 * p.t + 0.7))]) * taps[:, None]
    if desk is not None:
        _desk_hands(p, desk, tap)
        return 0.5 * d
    hold = window(p.t, 0.3, d - 0.4, 0.6)
    # Standing: typing on a tablet held in front.
    for k, side in enumerate(SIDES):
        p.reach(side, p.shoulder_offset(side, 0.3, -0.1, -0.36 + tap[:, k]), hold, pole="down")
    p.curves["head_pitch"] += 0.4 * hold
    return 0.5 * d


def _stretch(p, aim, target):
    d = _duration(p)
    up = window(p.t, 0.4, 2.5, 0.6)
    out = window(p.t, 2.3, d - 0.3, 0.6)
    for side in SIDES:
        p.reach(side, p.shoulder_offset(side, 0.02, 0.08, 0.6), up, pole="out")
        p.reach(side, p.shoulder_offset(side, -0.04, 0.6, 0.06), out, pole="out")
    p.curves["lean"] -= 0.18 * up
    p.curves["head_pitch"] -= 0.22 * up
    p.curves["twist"] += 0.25 * np.sin(2 * np.pi * (p.t - 2.3) / 1.8) * out
    if not p.seated:
        # Up onto the balls of the feet while reaching up.
        rise = window(p.t, 0.7, 2.3, 0.5)
        p.pitch = np.repeat((-0.35 * rise)[:, None], 2, axis=1)
        p.curves["dip"] -= 0.05 * rise
    return 1.5


def _down_up(t, down, up, ramp):
    """Return 0 -> 1 over ``[down, down + ramp]`` and back to 0 over ``[up, up + ramp]``, (T,)."""
    return smoothstep((t - down) / ramp) * (1 - smoothstep((t - up) / ramp))


def _crouch(p, aim, target):
    d = _duration(p)
    low = _down_up(p.t, 0.4, d - 1.3, 0.9)
    p.curves["dip"] += (p.rig.hips_height - 0.55) * low
    p.curves["advance"] -= 0.1 * low
    p.curves["lean"] += 0.55 * low
    p.curves["head_pitch"] -= 0.2 * low
    for side in SIDES:
        p.reach(side, lambda ctx, side=side: ctx.joint(p, f"{side}Leg") + 0.06 * Z_AXIS + 0.04 * p.forward, low,
                pole="out")
    return 0.5 * d


def _hand_down(p, grab, carry_before, carry_after, surface=None):
    """Put the right palm down in front, weighted by ``grab`` (T,); carry at the waist before/after.

    On the floor (squatting, bent forward), or with ``surface`` = (top height, forward distance to
    its near edge) metres (:func:`_surface`) on that top, ``SURFACE_IN_M`` past the edge, bending
    only as much as its height needs.
    """
    height, edge = (0.0, 0.0) if surface is None else surface
    bend = float(np.clip(1.0 - height / SURFACE_NO_BEND_M, 0.0, 1.0))
    down = np.clip(grab * 1.6, 0.0, 1.0)
    low = down * bend
    reach_in = float(np.clip(SURFACE_LEAN_PER_M * (edge - SURFACE_LEAN_FROM_M), 0.0, SURFACE_LEAN_MAX_RAD))
    p.curves["dip"] += (p.rig.hips_height - 0.42) * low
    p.curves["advance"] -= 0.12 * low
    p.curves["lean"] += 1.5 * low + reach_in * down
    p.curves["head_pitch"] += 0.1 * down
    if surface is None:
        point = np.array([*(p.xy + 0.45 * p.forward[:2] - 0.2 * p.left[:2]), FLOOR_PALM_M])
    else:
        point = np.array([*(p.xy + (edge + SURFACE_IN_M) * p.forward[:2] - 0.15 * p.left[:2]),
                          height + SURFACE_PALM_M])
    p.reach("Right", lambda ctx: np.broadcast_to(point, (p.frames, 3)), grab, pole="out")
    carry = p.shoulder_offset("Right", 0.3, -0.05, -0.42)
    p.reach("Right", carry, carry_before + carry_after, pole="down")
    if surface is None or bend > 0.4:
        p.reach("Left", lambda ctx: ctx.joint(p, "LeftLeg") + 0.07 * Z_AXIS + 0.04 * p.forward, low, pole="out")


def _surface_top(target) -> float | None:
    """Return the height (metres) things are put on or taken from at ``target``, else None (the floor).

    Its top within ``SURFACE_TOP_M`` (a table, a counter); of a taller place, a shelf
    ``SHELF_BELOW_TOP_M`` under its top, at most ``SHELF_MAX_M`` ("picks a book from the bookshelf").
    """
    if target is None:
        return None
    top = float(target.bounds[1][2])
    if top > SURFACE_TOP_M[1]:
        return min(top - SHELF_BELOW_TOP_M, SHELF_MAX_M)
    return top if SURFACE_TOP_M[0] < top else None


def _surface(p, target):
    """Return (top height, forward distance to its near edge) of the surface in front, metres, or None (the floor).

    None when ``target`` is no surface (:func:`_surface_top`) or its box is not straight ahead within 1 m.
    """
    top = _surface_top(target)
    if top is None:
        return None
    low, high = np.asarray(target.bounds[0], dtype=np.float64), np.asarray(target.bounds[1], dtype=np.float64)
    along = np.linspace(0.0, 1.0, 51)
    ahead = p.xy + along[:, None] * p.forward[:2]
    inside = np.flatnonzero(np.all((ahead >= low[:2] - 0.02) & (ahead <= high[:2] + 0.02), axis=1))
    return (top, float(along[inside[0]])) if len(inside) else None


def _pick_up(p, aim, target):
    d = _duration(p)
    grab = _down_up(p.t, 0.3, 1.9, 0.9)
    after = smoothstep((p.t - 1.9) / 0.9) * (1 - smoothstep((p.t - (d - 0.6)) / 0.5))
    _hand_down(p, grab, np.zeros(p.frames), after, _surface(p, target))
    return 1.55


def _put_down(p, aim, target):
    d = _duration(p)
    before = window(p.t, -1.0, 1.2, 0.5)
    grab = _down_up(p.t, 0.4, 2.0, 0.9)
    _hand_down(p, grab, before * (1 - grab), np.zeros(p.frames), _surface(p, target))
    return 1.65


def _kneel(p, aim, target):
    d = _duration(p)
    step_back, step_in = (0.3, 0.85), (d - 1.0, d - 0.35)
    down = _down_up(p.t, 0.8, d - 2.2, 1.0)
    back = smoothstep((p.t - step_back[0]) / (step_back[1] - step_back[0])) * \
        (1 - smoothstep((p.t - step_in[0]) / (step_in[1] - step_in[0])))
    anchors = np.repeat(p.feet[None], p.frames, axis=0)
    anchors[:, 1, :2] -= KNEEL_STEP_M * back[:, None] * p.forward[:2]
    swing = np.sin(np.pi * np.clip((p.t - step_back[0]) / (step_back[1] - step_back[0]), 0, 1)) + \
        np.sin(np.pi * np.clip((p.t - step_in[0]) / (step_in[1] - step_in[0]), 0, 1))
    p.foot_path = (anchors, np.column_stack([np.zeros(p.frames), 0.06 * swing]))
    p.lift = p.foot_path[1]
    p.pitch = np.column_stack([np.zeros(p.frames), -1.05 * down])
    p.curves["advance"] -= 0.5 * KNEEL_STEP_M * back
    p.curves["lean"] += 0.1 * down
    for side in SIDES:
        p.reach(side, lambda ctx, side=side: ctx.joint(p, "LeftLeg") + (0.1 if side == "Left" else 0.06) * Z_AXIS
                + (0.04 if side == "Left" else -0.06) * p.left, (0.9 if side == "Left" else 0.6) * down, pole="out")
    # How low the hips go: until the right knee touches the floor at the held frame.
    held = int(round(0.5 * (0.8 + 1.0 + d - 2.2) * p.fps))
    p.curves["dip"] += _kneel_depth(p, held) * down
    return held / p.fps


def _kneel_depth(p, frame):
    """Return how far the hips drop (metres) for the right knee to rest on the floor at ``frame``."""
    dip = p.curves["dip"].copy()
    depth = p.rig.hips_height - 0.55
    knee = p.body.joint_index("RightLeg")
    for _ in range(4):
        p.curves["dip"] = dip + depth * (p.pitch[:, 1] / p.pitch[frame, 1])
        rotations, root = p.trunk()
        world = forward_kinematics(p.body, rotations[frame:frame + 1], root[frame:frame + 1])
        proxy = skin(p.body, world, "proxy")[0].astype(np.float64)
        near = np.linalg.norm(proxy - world[0, knee, :3, 3], axis=1) < 0.12
        depth += float(proxy[near, 2].min()) - KNEE_CLEARANCE_M
    p.curves["dip"] = dip
    return depth


def _jump(p, aim, target):
    t = p.t
    crouch_at, push_at, land_at = 0.35, 0.75, 0.75 + JUMP_FLIGHT_S + 0.18
    flight = np.clip((t - (push_at + 0.18)) / JUMP_FLIGHT_S, 0.0, 1.0)
    height = 9.81 * JUMP_FLIGHT_S ** 2 / 2 * flight * (1 - flight)
    crouch = smoothstep((t - crouch_at) / 0.35) * (1 - smoothstep((t - push_at) / 0.18))
    landing = smoothstep((t - land_at + 0.03) / 0.22) * (1 - smoothstep((t - land_at - 0.25) / 0.5))
    toes = smoothstep((t - (push_at - 0.02)) / 0.18) * (1 - smoothstep((t - (land_at - 0.03)) / 0.16))
    p.lift = np.repeat(height[:, None], 2, axis=1)
    p.pitch = np.repeat((-0.55 * toes)[:, None], 2, axis=1)
    # Down, then up off the balls of the feet (the leg-reach cap keeps the knees soft), and absorb the landing.
    p.curves["dip"] += 0.17 * crouch + 0.13 * landing - height - 0.12 * toes
    p.curves["lean"] += 0.35 * crouch + 0.25 * landing
    swing_up = smoothstep((t - push_at + 0.1) / 0.2) * (1 - smoothstep((t - land_at) / 0.4))
    for side in SIDES:
        p.reach(side, p.shoulder_offset(side, -0.2, 0.12, -0.5), crouch, pole="back")
        p.reach(side, p.shoulder_offset(side, 0.3, 0.15, 0.35), swing_up, pole="out")
    p.curves["head_pitch"] -= 0.1 * swing_up
    return push_at + 0.18 + 0.5 * JUMP_FLIGHT_S


def _free_run(scene, xy, direction, longest):
    """Return how far (metres, up to ``longest``) one can walk straight from ``xy`` along ``direction`` (2,)."""
    steps = np.arange(0.1, longest + 1e-9, 0.1)
    ok = scene.walkable.is_walkable(xy + steps[:, None] * direction)
    blocked = np.flatnonzero(~ok)
    return float(longest if not len(blocked) else (steps[blocked[0]] - 0.1))


def _route(task, start, scene, body, rng) -> np.ndarray:
    """Return the goal (2,) a walk order to the task's target would reach: the locomotion generator's route."""
    return np.asarray(get_generator("locomotion")(task, start, scene, body, rng).checks[-1]["xy"], dtype=np.float64)


def _heading_to(task, start, scene, body, rng, reach):
    """Return the walk goal (2,) of a walking action: the target's route point, else ``reach`` m ahead."""
    if task.target is not None:
        return _route(task, start, scene, body, rng)
    forward = np.asarray(start.facing, dtype=np.float64)
    free = _free_run(scene, start.xy, forward, reach)
    return scene.walkable.nearest_walkable((start.xy + max(free - 0.3, 0.3) * forward)[None])[0]


def walk_or_out(task, start, scene, body, rng, reach, **gait) -> Motion:
    """Return a walking act's walk (``locomotion.walk`` with ``gait``): to the target's route point (else
    ``reach`` m ahead), or, when the character leaves through that door next (``Task.leaves_next``: "storms
    out"), on through the doorway and out of sight without stopping (``generators.leave_route``), with a
    ``walks_out`` check at the frame ``WALK_OUT_LEAVE_M`` before the door's free spot: the leave's frames begin
    there (the motion module hands them over), so the leave goes at the act's pace and never starts from a
    standstill."""
    if task.leaves_next and task.target is not None:
        path, goal, exit_path = leave_route(task, start, scene)
        if exit_path is not None:
            # On past the usual end outside, so that it is still going at its pace when out of sight.
            outward = (exit_path[1] - exit_path[0]) / np.linalg.norm(exit_path[1] - exit_path[0])
            onward = np.vstack([path, exit_path, exit_path[1] + WALK_OUT_ONWARD_M * outward])
            motion = walked_out(walk(body, start, onward, task.fps, rng, **gait), exit_path)
            # The leave's part: the last ``WALK_OUT_LEAVE_M`` up to the door's free spot, and on through the door.
            at_door = int(np.argmin(np.linalg.norm(motion.root_translation[:, :2] - goal, axis=1)))
            along = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(motion.root_translation[:, :2], axis=0),
                                                                    axis=1))])
            handed = max(int(np.searchsorted(along, along[at_door] - WALK_OUT_LEAVE_M)), at_door // 2)
            if 0 < handed < motion.frames - 1:
                motion.checks.append({"kind": "walks_out", "frame": handed})
                return motion
    goal = _heading_to(task, start, scene, body, rng, reach)
    return walk(body, start, grid_path(scene, start.xy, goal, task.where), task.fps, rng, **gait)


def _walk_key(motion: Motion) -> int:
    """Return a walking act's key frame: halfway along its own part of the walk (:func:`walk_or_out`)."""
    handed = next((check["frame"] for check in motion.checks if check["kind"] == "walks_out"), motion.frames)
    return handed // 2


def _storm_off(task, start, scene, body, rng):
    """A fast walk to the target, trunk leant forward and head down."""
    motion = walk_or_out(task, start, scene, body, rng, 3.0, speed_mps=STORM_SPEED_MPS)
    rig = rig_for(body)
    rotations = motion.joint_rotations.astype(np.float64)
    # Only the spine and head change: the legs (and so the feet) are the walk's.
    angry = smoothstep(np.arange(motion.frames) / (0.4 * task.fps))
    rig.rotate(rotations, "Spine1", X_AXIS, 0.08 * angry)
    rig.rotate(rotations, "Spine2", X_AXIS, 0.06 * angry)
    rig.rotate(rotations, "Head", X_AXIS, 0.15 * angry)
    end = replace(motion.end_state, rotations=rotations[-1].astype(np.float32))
    stormed = Motion(task.fps, motion.root_translation, rotations, end_state=end, checks=motion.checks)
    return [stormed], _walk_key(motion)


def _pace(task, start, scene, body, rng):
    """Walking back and forth twice across the facing (or along it, where there is more room)."""
    facing = np.asarray(start.facing, dtype=np.float64)
    left = np.array([-facing[1], facing[0]])
    options = [left, -left, facing, -facing]
    room = [_free_run(scene, start.xy, d, PACE_M + 0.4) - 0.4 for d in options]
    best = int(np.argmax(room))
    if room[best] < 0.6:
        raise MotionError(f"no room to pace: at most {max(room[best], 0.0):.2f} m of straight floor around "
                          f"({start.xy[0]:.2f}, {start.xy[1]:.2f})", where=task.where)
    there = start.xy + room[best] * options[best] if room[best] < PACE_M else start.xy + PACE_M * options[best]
    here = start.xy.copy()
    legs, state = [], start
    for goal, back in ((there, here), (here, there), (there, here), (here, there)):
        leg = walk(body, state, goal[None], task.fps, rng, final_yaw=float(yaw_of(back - goal)), speed_mps=PACE_SPEED_MPS)
        legs.append(leg)
        state = leg.end_state
    return legs, legs[0].frames


def _tiptoe(task, start, scene, body, rng):
    """A creep on the balls of the feet to the target (else ``TIPTOE_MAX_M`` ahead): the tiptoe walk
    (``locomotion.walk(style="tiptoe")``: heels up, short soft steps) at the order's pace, else ``TIPTOE_PACE``."""
    motion = walk_or_out(task, start, scene, body, rng, TIPTOE_MAX_M, pace=task.order.pace or TIPTOE_PACE,
                         style="tiptoe")
    return [motion], _walk_key(motion)


def _collapse(task, start, scene, body, rng):
    """Walk to the seat and drop onto it: a fast, heavy sit (seat.py's sit, retimed), then a slump back."""
    if task.target is None:
        raise MotionError("collapse needs a seat to collapse onto (a target object)", where=task.where)
    clips = seat_motion(body, scene, task.target, "sit", start, task.fps, rng, task.where,
                        walk_path=lambda a, b: grid_path(scene, a, b, task.where))
    approach, seated = clips[0][1], clips[-1][1]
    rig = rig_for(body)
    down = int(round(SIT_DOWN_S * task.fps))
    frames = int(round(COLLAPSE_S * task.fps))
    # The way down played faster and faster: the legs give way at the end.
    where = (np.arange(1, frames + 1) / frames) ** 1.6 * (down - 1)
    low = np.floor(where).astype(int)
    high = np.minimum(low + 1, down - 1)
    weight = where - low
    rotations = slerp(seated.joint_rotations[low], seated.joint_rotations[high],
                      np.broadcast_to(weight[:, None], (frames, seated.joint_rotations.shape[1])))
    root = (1 - weight)[:, None] * seated.root_translation[low] + weight[:, None] * seated.root_translation[high]
    rotations = rig.solve_legs(rotations, root, rig.planted_feet(approach.end_state.feet, frames))
    hold = seated.joint_rotations[down:].astype(np.float64)
    slump = smoothstep(np.arange(len(hold)) / (0.5 * task.fps))
    rig.rotate(hold, "Spine", X_AXIS, -0.12 * slump)
    rig.rotate(hold, "Spine2", X_AXIS, -0.1 * slump)
    rig.rotate(hold, "Head", X_AXIS, -0.2 * slump)
    rotations = np.concatenate([rotations, hold])
    root = np.concatenate([root, seated.root_translation[down:]])
    end = replace(seated.end_state, rotations=rotations[-1].astype(np.float32))
    shift = frames - down
    checks = [{**c, "frame": c["frame"] + shift} for c in seated.checks]
    return [approach, Motion(task.fps, root, rotations, end_state=end, checks=checks)], approach.frames + frames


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
    "phone": Action("a phone held to the ear, talking", 4.5, _phone, seated=True),
    "drink": Action("a cup raised to the lips and lowered", 4.0, _drink, seated=True),
    "read": Action("a book held in both hands, head down, a page turned", 4.5, _read, seated=True),
    "write": Action("writing: at a desk (stepping up to it) hands on it, else on a notepad", 4.5, _write, seated=True),
    "type": Action("typing: at a desk (stepping up to it) hands on it, else on a tablet", 4.5, _type, seated=True),
    "stretch": Action("arms up overhead on the toes, then out to the sides", 4.5, _stretch, seated=True),
    "crouch": Action("hips down into a squat, hands on the knees, held (up when an order needs standing)", 4.0,
                     _crouch),
    "pick_up": Action("the right hand down to the place's top or shelf (stepping up to it) or the floor, up carrying it",
                      4.0, _pick_up),
    "put_down": Action("carrying at the waist, the hand down to the place's top or shelf (stepping up to it) or the floor, "
                       "up empty-handed", 4.0, _put_down),
    "kneel": Action("one foot back, the knee down to the floor, held (up when an order needs standing)", 5.0, _kneel),
    "jump": Action("a jump on the spot: both feet leave the floor and land", 2.6, _jump),
}
#: Actions that move the character across the floor: ``walker(task, start, scene, body, rng) -> (clips, key frame)``.
WALKS = {
    "tiptoe": ("a slow creep on the balls of the feet to the target", _tiptoe),
    "pace": ("walking back and forth, twice", _pace),
    "storm_off": ("a fast, angry walk to the target", _storm_off),
    "collapse": ("a fast, heavy sit onto the target seat, slumping back", _collapse),
}
#: Canonical action name -> what its clip shows (the vocabulary the plot parser maps verbs to).
ACT_ACTIONS = {**{name: action.description for name, action in ACTIONS.items()},
               **{name: description for name, (description, _) in WALKS.items()}}


def _aim(task, scene, body) -> np.ndarray | None:
    """Return the world point (3,) the order looks or points at, or None.

    Its target's box centre; without a target, the partner it is done at (its xy at the
    order's start, at this character's own eye height); else None.
    """
    target = task.target
    if target is None and task.order.action == "look_window":
        target = next((o for o in scene.objects if canonical_class(o.label) == "window"), None)
    if target is None and task.partner_xy is not None:
        return np.array([*task.partner_xy, body.height_m - EYES_BELOW_TOP_M])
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
    if name not in ACT_ACTIONS:
        closest = ", ".join(f"{known} ({score:.2f})" for known, score in closest_actions(name))
        raise MotionError(f"unknown action {name!r}; closest known: {closest}",
                          where=task.where)
    seated_ok = name in ACTIONS and ACTIONS[name].seated
    if start.seated is not None and (start.seated.kind == "lie" or not seated_ok):
        raise MotionError(f"{name!r} cannot be played while {start.seated.kind}-ing on {start.seated.prim_path}; "
                          "add a stand order first", where=task.where)
    if name in WALKS:
        parts, key = WALKS[name][1](task, start, scene, body, rng)
    else:
        parts, key = _in_place(task, start, scene, body, rng)
    motion = concatenate(parts)
    motion.segments = [Segment(task.index, "act", 0, motion.frames)]
    motion.checks.append({"kind": "act", "action": name, "order_index": task.index,
                          "frame": int(np.clip(key, 0, motion.frames - 1))})
    return motion


def _on_own_seat(task, start: State) -> bool:
    """Return whether the order's target is the seat the character sits on ("reads on the sofa")."""
    return task.target is not None and start.seated is not None and task.target.prim_path == start.seated.prim_path


def _room_behind_m(scene, xy, facing) -> float:
    """Return how far behind ``xy`` (2,) the floor is free of furniture at heel, calf and back height, metres."""
    depths = np.linspace(0.05, KNEEL_ROOM_M, 15)
    points = np.array([[*(xy - d * facing), z] for d in depths for z in (0.1, 0.25, 0.5, 0.75)])
    free = (scene.sdf.query(points).reshape(len(depths), -1) > 0.02).all(axis=1)
    return float(depths[np.argmin(free)] - depths[0]) if not free.all() else KNEEL_ROOM_M


def _room_to_kneel(task, start, scene, body, rng) -> Motion | None:
    """Return the steps forward a kneel needs for its back foot (``KNEEL_ROOM_M`` free behind), or None."""
    facing = np.asarray(start.facing, dtype=np.float64)
    missing = KNEEL_ROOM_M - _room_behind_m(scene, start.xy, facing)
    if missing <= 0.05:
        return None
    goal = start.xy + missing * facing
    if not scene.walkable.is_walkable(goal[None])[0]:
        return None
    steps = walk(body, start, goal[None], task.fps, rng, final_yaw=float(yaw_of(facing)), speed_mps=0.8)
    steps.checks = []
    return steps


def _kneel_before(task, start, scene, body, rng) -> Motion | None:
    """Return the walk up to kneel before the order's partner, or None when already near it.

    Farther than ``KNEEL_BEFORE_M[1]`` from the partner, the character walks to the free floor
    ``KNEEL_BEFORE_M[0]`` in front of it on the way between them (the nearest walkable point to
    that), ending face to face; nearer, the turn towards it (:func:`_in_place`) does.
    """
    partner = np.asarray(task.partner_xy, dtype=np.float64)
    away = start.xy - partner
    distance = float(np.linalg.norm(away))
    if distance <= KNEEL_BEFORE_M[1]:
        return None
    goal = scene.walkable.nearest_walkable((partner + KNEEL_BEFORE_M[0] * away / distance)[None])[0]
    try:
        path = find_path(scene.walkable, start.xy, goal)
    except SceneError:
        return None
    steps = walk(body, start, np.vstack([path, goal]), task.fps, rng, final_yaw=float(yaw_of(partner - goal)))
    steps.checks = []
    return steps


def _in_place(task, start, scene, body, rng):
    """Return ([clips], key frame) of an in-place action: a turn on the feet towards a far-off target (towards
    a person it is done at beyond ``TURN_TO_PARTNER_RAD``), then the clip."""
    action = ACTIONS[task.order.action]
    aim = _aim(task, scene, body)
    parts = []
    if task.order.action == "kneel" and start.seated is None and task.partner_xy is not None:
        steps = _kneel_before(task, start, scene, body, rng)
        if steps is not None:
            parts.append(steps)
            start = steps.end_state
    on_surface = task.order.action in ("pick_up", "put_down") and _surface_top(task.target) is not None
    at_desk = task.order.action in ("write", "type") and start.seated is None and _desk_height(task.target, False)
    if on_surface or at_desk:
        steps = _step_to_surface(task, start, scene, body, rng)
        if steps is not None:
            parts.append(steps)
            start = steps.end_state
    if task.order.action == "kneel" and start.seated is None:
        steps = _room_to_kneel(task, start, scene, body, rng)
        if steps is not None:
            parts.append(steps)
            start = steps.end_state
    if aim is not None and start.seated is None and not on_surface:  # at a surface it faces its near edge
        turn = float(wrap(yaw_of(aim[:2] - start.xy) - yaw_of(start.facing)))
        at_partner = task.target is None and task.partner_xy is not None
        if abs(turn) > (TURN_TO_PARTNER_RAD if at_partner else TURN_FIRST_RAD):
            turning = walk(body, start, start.xy[None], task.fps, rng, final_yaw=float(yaw_of(aim[:2] - start.xy)))
            turning.checks = []
            parts.append(turning)
            start = turning.end_state
    performer = Performer(body, start, action.seconds, task.fps, rng)
    key = action.build(performer, aim, task.target)
    if aim is not None and performer.seated and not performer.aimed and not _on_own_seat(task, start):
        # Seated, nobody turns on their feet first: "nods at him from the sofa" turns chest and head to him.
        performer.look_at(aim, window(performer.t, 0.3, _duration(performer) - 0.3, 0.7))
    rotations, root = performer.perform()
    end = State(rotations[-1].astype(np.float32), root[-1].astype(np.float32), np.asarray(start.facing),
                np.asarray(start.feet), start.seated)
    held = int(round(key * task.fps))
    if task.order.action in HELD_POSES and start.seated is None:
        # Down into the pose and held there: the clip ends at its key frame; getting up is the way down
        # backwards, played when an order needs standing (generators.held_rise).
        rotations, root = rotations[:held + 1], root[:held + 1]
        end = State(rotations[-1].astype(np.float32), root[-1].astype(np.float32), np.asarray(start.facing),
                    np.asarray(start.feet), Seated(task.order.action, "", start.xy.copy(), np.asarray(start.facing),
                                                   np.asarray(start.feet), rotations.astype(np.float32),
                                                   root.astype(np.float32)))
    parts.append(Motion(task.fps, root, rotations, end_state=end))
    return parts, sum(m.frames for m in parts[:-1]) + min(held, len(root) - 1)
