"""Parametric two-person interactions (paper §3.2: InterGen's role) with explicit contacts.

A *choreography* is written in a canonical pair frame: the first person (A) stands at the
origin facing +X; the partner (B) stands ``distance_m`` away, facing A (layout ``face``) or on
A's left facing +X too (``side``). Each person's motion is built in two passes:

1. the trunk: hips lean, dip, sway and twist, spine, neck and head curves over time, plus
   idle breathing and weight shifts so nobody freezes; legs are solved by two-bone IK onto
   feet planted for the whole clip (FS = 0 by construction);
2. the arms: per hand a target path (a gesture in the body's own frame, or a point on the
   partner: the partner's palm, back, shoulder, cheek, chest markers) blended in and out
   with a weight, solved by two-bone IK with elbow poles; where a *contact* holds, the palm
   point (midway wrist - middle knuckle) is corrected onto its target within millimetres.

Tempo shortens or lengthens the clip; intensity scales the gestures.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from pipeline.body.kinematics import forward_kinematics, two_bone_ik
from pipeline.body.quaternion import smoothstep
from pipeline.body.skinning import skin
from pipeline.errors import MotionError
from pipeline.motion.interaction_library import HUG_GAP_M, SKIN_GAP_M
from pipeline.motion.locomotion import foot_target
from pipeline.motion.pose import SIDES, X_AXIS, Y_AXIS, Z_AXIS, facing_of, rig_for

#: The other hand (or foot).
OTHER_SIDE = {"Left": "Right", "Right": "Left"}
#: Frames over which the first frame blends in from the standing pose.
BLEND_FRAMES = 8


@dataclass
class Contact:
    """A declared contact (``interaction_library.ContactSpec``) on the frames it holds in one choreography.

    Attributes
    ----------
    person : int
        0 (A) or 1 (B): whose palm.
    side : {"Left", "Right"}
    target : str
        ``palm:Left`` / ``palm:Right`` (the partner's palm), ``mouth`` (between the partner's
        cheek markers) or a partner marker name (``T8``).
    gap : float
        Distance the palm point keeps from the target, metres.
    frames : (n,) int
        Frames the contact holds.
    limb : {"palm", "mouth", "toe"}
        What touches: the palm on ``side`` (placed by arm IK), the mouth (a kiss) or the toe
        marker on ``side`` (a kick); mouth and toe are placed by the choreography itself.
    normal : {"back", "front", "up", "side"} or None
        The declared direction of the gap off a marker target (``ContactSpec.normal``).
    facing : {"both", "target", "none"}
        Which palms turn to face what they touch (``ContactSpec.facing``).
    """

    person: int
    side: str
    target: str
    gap: float
    frames: np.ndarray
    limb: str = "palm"
    normal: str | None = None
    facing: str = "both"


@dataclass
class Choreography:
    """Both people's clean interaction motion in the canonical pair frame.

    Attributes
    ----------
    name : str
    fps : float
    rotations : list of (T, J, 4) float64
        Local joint rotations of A and B.
    roots : list of (T, 3) float64
        Hips positions, metres.
    feet : list of (2, 3) float64
        Planted (left, right) foot anchors ``(x, y, yaw)`` of A and B (where they start).
    foot_paths : list of (anchors (T, 2, 3), lift (T, 2)[, pitch (T, 2)]) or None
        Per person, feet that step during the interaction (a twirl) or rise on their toes (a
        hug): per-frame anchors, swing heights in metres and optionally foot pitch in radians
        (``Rig.flat_feet``); ``None`` keeps that person's feet planted on ``feet``.
    xy : (2, 2) float64
        Standing pelvis xy of A and B.
    yaw : (2,) float64
        Body yaws of A and B, radians.
    contacts : list of Contact
    key_frame : int
        The frame the interaction is about (hands meet, the hug closes).
    """

    name: str
    fps: float
    rotations: list
    roots: list
    feet: list
    xy: np.ndarray
    yaw: np.ndarray
    contacts: list = field(default_factory=list)
    key_frame: int = 0
    foot_paths: list = field(default_factory=lambda: [None, None])

    @property
    def frames(self) -> int:
        """Return T."""
        return len(self.roots[0])


def window(t, start, end, ramp):
    """Return a smooth 0 -> 1 -> 0 weight (T,): up over ``[start, start+ramp]``, down over ``[end-ramp, end]`` (s)."""
    return smoothstep((t - start) / ramp) * smoothstep((end - t) / ramp)


class Person:
    """One side of the pair: body, rig, where it stands, and its curves over T frames."""

    def __init__(self, body, xy, yaw, frames, fps, rng):
        self.body, self.rig = body, rig_for(body)
        self.xy, self.yaw = np.asarray(xy, dtype=np.float64), float(yaw)
        self.frames, self.fps = frames, fps
        self.t = np.arange(frames) / fps
        self.forward = np.array([*facing_of(self.yaw), 0.0])
        self.left = np.array([np.cos(self.yaw), np.sin(self.yaw), 0.0])
        zeros = lambda: np.zeros(frames)
        self.curves = {k: zeros() for k in ("lean", "dip", "sway", "advance", "twist", "spin", "roll",
                                            "head_pitch", "head_yaw", "head_roll")}
        self.arms = {side: [] for side in SIDES}
        #: Weights (T,) saying when a contact holds, by limb ("mouth", "toe", or a side whose arm
        #: also moves without touching); where absent, the side's summed reach weight.
        self.holds = {}
        self.feet = np.stack([foot_target(side, self.xy, self.yaw, 0.0) for side in SIDES])
        self.foot_path = None
        phase = rng.uniform(0, 2 * np.pi, 3)
        # Idle: breathing, slow weight shift and glances.
        self.idle = {"breath": 0.014 * np.sin(2 * np.pi * 0.25 * self.t + phase[0]),
                     "sway": 0.012 * np.sin(2 * np.pi * 0.17 * self.t + phase[1]),
                     "glance": 0.05 * np.sin(2 * np.pi * 0.09 * self.t + phase[2])}

    def reach(self, side, target, weight, pole="down", contact=None):
        """Add a hand target: ``target(ctx) -> (T, 3)`` world wrist/palm path, blended by ``weight`` (T,)."""
        self.arms[side].append((target, np.asarray(weight, dtype=np.float64), pole, contact))

    def gesture(self, side, forward, outward, up, weight):
        """Add a gesture: palm at the shoulder + (forward, outward, up) metres in the body frame (each (T,) or float)."""
        sign = 1.0 if side == "Left" else -1.0

        def target(ctx, person=self):
            shoulder = ctx.joint(person, f"{side}Arm")
            offset = (np.asarray(forward, dtype=np.float64)[..., None] * person.forward
                      + sign * np.asarray(outward, dtype=np.float64)[..., None] * person.left
                      + np.asarray(up, dtype=np.float64)[..., None] * Z_AXIS)
            return shoulder + np.broadcast_to(offset, shoulder.shape)
        self.reach(side, target, weight)

    def bend(self, rotations):
        """Turn the spine, neck and head of ``rotations`` (T, J, 4) by the curves and idle motion, in place."""
        rig, c = self.rig, self.curves
        for name, share in (("Spine", 0.3), ("Spine1", 0.35), ("Spine2", 0.35)):
            rig.rotate(rotations, name, X_AXIS, 0.65 * c["lean"] * share)
            rig.rotate(rotations, name, Z_AXIS, 0.7 * c["twist"] * share)
            rig.rotate(rotations, name, Y_AXIS, -0.7 * c["roll"] * share)
        rig.rotate(rotations, "Spine1", X_AXIS, self.idle["breath"])
        rig.rotate(rotations, "Neck", X_AXIS, 0.4 * c["head_pitch"])
        rig.rotate(rotations, "Head", X_AXIS, 0.6 * c["head_pitch"])
        rig.rotate(rotations, "Neck", Z_AXIS, 0.4 * (c["head_yaw"] + self.idle["glance"]))
        rig.rotate(rotations, "Head", Z_AXIS, 0.6 * (c["head_yaw"] + self.idle["glance"]))
        rig.rotate(rotations, "Head", Y_AXIS, -c["head_roll"])

    def foot_placement(self) -> dict:
        """Return ``Rig.solve_legs``'s feet: planted on ``feet``, or stepping on ``foot_path``."""
        if self.foot_path is None:
            return self.rig.planted_feet(self.feet, self.frames)
        return self.rig.flat_feet(*self.foot_path)

    def trunk(self):
        """Return (rotations (T, J, 4), root (T, 3)) of the trunk pass, legs on the planted feet."""
        rig, c, frames = self.rig, self.curves, self.frames
        sway = c["sway"] + self.idle["sway"]
        yaw = self.yaw + 0.3 * c["twist"] + c["spin"]
        rotations = rig.base(frames)
        rotations[:, 0] = rig.root_rotation(yaw, pitch=0.35 * c["lean"], roll=c["roll"] * 0.3 - 0.5 * sway)
        self.bend(rotations)
        xy = self.xy + c["advance"][:, None] * self.forward[:2] + sway[:, None] * self.left[:2]
        feet = self.foot_placement()
        nominal = rig.standing_hips_z - c["dip"]
        cap = np.minimum(*(rig.max_hip_height(side, xy, rotations[:, 0], feet[side][0]) for side in SIDES))
        root = np.column_stack([xy, np.minimum(nominal, cap - 0.004)])
        return rig.solve_legs(rotations, root, feet), root


class PoseContext:
    """World joints and markers of both people (trunk pass, then refined), for targets."""

    def __init__(self, people, poses):
        self.people = people
        self.update(poses)

    def update(self, poses):
        self.poses = poses
        self.world = [forward_kinematics(p.body, r, t) for p, (r, t) in zip(self.people, poses)]
        # Skinned when a target first asks for one (most interactions aim at palms and shoulders only).
        self._markers = [None] * len(self.people)

    def index(self, person):
        return self.people.index(person) if isinstance(person, Person) else int(person)

    def joint(self, person, name):
        k = self.index(person)
        return self.world[k][:, self.people[k].body.joint_index(name), :3, 3]

    def markers(self, person):
        """Return a person's 67 markers per frame, (T, 67, 3) metres (skinned on first use)."""
        k = self.index(person)
        if self._markers[k] is None:
            self._markers[k] = skin(self.people[k].body, self.world[k], "markers").astype(np.float64)
        return self._markers[k]

    def marker(self, person, name):
        k = self.index(person)
        return self.markers(k)[:, self.people[k].body.marker_names.index(name)]

    def palm(self, person, side):
        return palm_points(self.people[self.index(person)].body, self.world[self.index(person)], side)


def palm_points(body, world, side):
    """Return the palm centre per frame, (T, 3) metres: midway between the wrist and the middle knuckle."""
    return 0.5 * (world[:, body.joint_index(f"{side}Hand"), :3, 3]
                  + world[:, body.joint_index(f"{side}HandMiddle1"), :3, 3])


def mouth_points(body, markers):
    """Return the mouth per frame, (T, 3) metres: midway between the cheek markers (a kiss's contact point)."""
    names = body.marker_names
    return 0.5 * (np.asarray(markers[:, names.index("LCHEECK")], dtype=np.float64)
                  + np.asarray(markers[:, names.index("RCHEECK")], dtype=np.float64))


def contact_target(body_other, world_other, markers_other, target):
    """Return the partner point a contact aims at, (T, 3): its palm (``palm:Side``), its mouth or a marker."""
    if target.startswith("palm:"):
        return palm_points(body_other, world_other, target.split(":")[1])
    if target == "mouth":
        return mouth_points(body_other, markers_other)
    return np.asarray(markers_other[:, body_other.marker_names.index(target)], dtype=np.float64)


def contact_source(body, world, markers, contact):
    """Return the point of ``contact.person`` that touches, (T, 3): its palm, mouth or toe marker."""
    if contact.limb == "palm":
        return palm_points(body, world, contact.side)
    if contact.limb == "mouth":
        return mouth_points(body, markers)
    return np.asarray(markers[:, body.marker_names.index(f"{contact.side[0]}TOE")], dtype=np.float64)


def _pole(person, ctx, side, kind):
    sign = 1.0 if side == "Left" else -1.0
    shoulder = ctx.joint(person, f"{side}Arm")
    out = sign * person.left
    offsets = {"down": -0.35 * Z_AXIS + 0.25 * out - 0.2 * person.forward,
               "out": -0.15 * Z_AXIS + 0.45 * out - 0.1 * person.forward,
               "back": -0.3 * Z_AXIS + 0.1 * out - 0.4 * person.forward,
               "front": -0.3 * Z_AXIS + 0.1 * out + 0.35 * person.forward}
    return shoulder + offsets[kind]


def solve_arms(people, ctx, trunks, faces=None):
    """Return the trunk poses with every arm on its blended targets, palm points corrected onto them.

    Targets are evaluated on ``ctx`` (the latest poses of both people); arms start from ``trunks``.
    ``faces`` maps ``(person index, side)`` to ``(point(ctx) -> (T, 3), flat)``: that palm turns to
    face the point as far as the arm reaches out (its blended weight), its thumb laid beside it
    when ``flat`` (a palm on the partner's body), and is placed turned.
    """
    from pipeline.motion.palms import flatten_thumb, turn_palm

    faces = faces or {}
    poses = []
    for k, person in enumerate(people):
        rotations, root = trunks[k]
        rotations = rotations.copy()
        world = forward_kinematics(person.body, rotations, root)
        for side in SIDES:
            specs = person.arms[side]
            if not specs:
                continue
            hand = world[:, person.body.joint_index(f"{side}Hand"), :3, 3]
            rest_palm = palm_points(person.body, world, side)
            goal, total = np.zeros_like(hand), np.zeros(len(hand))
            pole = np.zeros_like(hand)
            for target, weight, pole_kind, _ in specs:
                goal += weight[:, None] * target(ctx)
                pole += weight[:, None] * _pole(person, ctx, side, pole_kind)
                total += weight
            blend = np.clip(total, 0.0, 1.0)
            goal = np.where(total[:, None] > 1e-9, goal / np.maximum(total, 1e-9)[:, None], rest_palm)
            pole = np.where(total[:, None] > 1e-9, pole / np.maximum(total, 1e-9)[:, None],
                            _pole(person, ctx, side, "down"))
            # Hands travel on an arc bulging outwards, not through whoever stands in between.
            sign = 1.0 if side == "Left" else -1.0
            behind = any(kind == "back" for _, _, kind, _ in specs)
            away = -0.16 * person.forward if behind else 0.14 * sign * person.left
            bulge = np.sin(np.pi * blend)[:, None] * (away + 0.05 * Z_AXIS)
            palm_goal = rest_palm + blend[:, None] * (goal - rest_palm) + bulge
            wrist = hand + (palm_goal - rest_palm)
            limb = f"{side.lower()}_arm"
            facing = faces.get((k, side))
            for step in range(3):
                rotations = two_bone_ik(person.body, rotations, root, limb, wrist, pole,
                                        keep_end_orientation=facing is not None and step > 0)
                if step == 2:
                    break
                world_now = forward_kinematics(person.body, rotations, root)
                if step == 0 and facing is not None:
                    point, flat = facing
                    rotations = turn_palm(person.body, rotations, root, side,
                                          point(ctx) - palm_points(person.body, world_now, side), blend)
                    if flat:
                        rotations = flatten_thumb(person.body, rotations, root, side, blend)
                    world_now = forward_kinematics(person.body, rotations, root)
                wrist = wrist + (palm_goal - palm_points(person.body, world_now, side))
        poses.append((rotations, root))
    return poses


def palm_faces(touches, people) -> dict:
    """Return ``{(person index, side): (point(ctx) -> (T, 3), flat)}``: what each touching palm faces.

    A palm faces its target (``ContactSpec.facing``): a marker (``flat``: it lies on the
    partner's body) or a partner's palm, which faces the touching palm back.

    Parameters
    ----------
    touches : tuple of ContactSpec
    people : (Person, Person)
    """
    faces = {}
    for touch in touches:
        if touch.limb != "palm" or touch.facing == "none":
            continue
        k, other = touch.person, 1 - touch.person
        on_palm = touch.target.startswith("palm:")
        if touch.facing == "both":
            faces[(k, touch.side)] = (_partner_point(people[other], touch.target, 0.0), not on_palm)
        if on_palm:
            faces[(other, touch.target.split(":")[1])] = (lambda ctx, person=people[k], side=touch.side:
                                                           ctx.palm(person, side), False)
    return faces


def _posed(bodies, rotations, roots) -> tuple[list, list]:
    """Return both people's world joints (T, J, 4, 4) and markers (T, 67, 3), as lists."""
    world = [forward_kinematics(b, r, t) for b, r, t in zip(bodies, rotations, roots)]
    return world, [skin(b, w, "markers") for b, w in zip(bodies, world)]


def contact_errors(bodies, rotations, roots, contacts) -> list[float]:
    """Return each contact's worst error over its frames, metres: | |palm (mouth, toe) - target| - gap |.

    Parameters
    ----------
    bodies : (BodyModel, BodyModel)
    rotations : list of (T, J, 4) float
    roots : list of (T, 3) float
    contacts : list of Contact
    """
    world, markers = _posed(bodies, rotations, roots)
    errors = []
    for contact in contacts:
        k, other = contact.person, 1 - contact.person
        palm = contact_source(bodies[k], world[k], markers[k], contact)[contact.frames]
        target = contact_target(bodies[other], world[other], markers[other], contact.target)[contact.frames]
        errors.append(float(np.max(np.abs(np.linalg.norm(palm - target, axis=1) - contact.gap))))
    return errors


# -- the library's choreographies ---------------------------------------------------------------

def _partner_point(other, target, gap, normal=None):
    """Return a palm goal ``gap`` off a partner marker or palm: outward along ``normal(ctx) -> (3,)`` if given."""
    def goal(ctx):
        if target.startswith("palm:"):
            return ctx.palm(other, target.split(":")[1])
        point = ctx.marker(other, target)
        return point if normal is None else point + gap * normal(ctx)
    return goal


def contact_goal(contact, people):
    """Return ``goal(ctx) -> (T, 3)``: where a declared contact's limb aims, on the partner.

    The partner's palm or mouth, or its marker moved ``contact.gap`` off along the declared
    normal (behind, in front of, above or to the right of the partner).

    Parameters
    ----------
    contact : ContactSpec
    people : (Person, Person)
        A and B.
    """
    other = people[1 - contact.person]
    if contact.target == "mouth":
        return lambda ctx: mouth_points(other.body, ctx.markers(other))
    if contact.normal is None:
        return _partner_point(other, contact.target, contact.gap)
    return _partner_point(other, contact.target, contact.gap,
                          lambda ctx: contact_normal(contact, other.forward, other.left, ctx.marker(other, contact.target),
                                                     ctx.joint(other, "Spine2")))


def contact_normal(contact, forward, left, target, chest) -> np.ndarray:
    """Return the unit direction a declared contact keeps its gap along (:class:`ContactSpec` ``normal``).

    Parameters
    ----------
    contact : Contact or ContactSpec
    forward, left : (..., 3) float
        The partner's horizontal facing and left.
    target, chest : (T, 3) float
        The target marker and the partner's chest (Spine2 joint) per frame, metres (for ``out``).

    Returns
    -------
    (T, 3) or (3,) float
    """
    if contact.normal == "out":
        away = np.asarray(target) - np.asarray(chest)
        return away / np.maximum(np.linalg.norm(away, axis=-1, keepdims=True), 1e-9)
    side = 1.0 if _marker_side(contact.target) == "Left" else -1.0
    normals = {"back": -forward, "front": forward, "up": np.broadcast_to(Z_AXIS, np.shape(forward)),
               "side": side * left}
    return normals[contact.normal]


def body_axes(body, world) -> tuple[np.ndarray, np.ndarray]:
    """Return the horizontal facing and left of the hips per frame, each (T, 3) unit vectors (z 0).

    Parameters
    ----------
    body : BodyModel
    world : (T, J, 4, 4) float
        World joint transforms.
    """
    relative = world[:, 0, :3, :3] @ body.bind_transforms[0, :3, :3].T
    forward = relative @ np.array([0.0, -1.0, 0.0])
    forward[:, 2] = 0.0
    forward /= np.maximum(np.linalg.norm(forward, axis=1, keepdims=True), 1e-9)
    left = np.column_stack([-forward[:, 1], forward[:, 0], np.zeros(len(forward))])
    return forward, left


def palm_sides(contact) -> tuple[str, str]:
    """Return (A's side, B's side) of a palm-to-palm contact (``target`` ``palm:Side``)."""
    mine, theirs = contact.side, contact.target.split(":")[1]
    return (mine, theirs) if contact.person == 0 else (theirs, mine)


def _marker_side(marker: str) -> str:
    """Return the side of the body a marker name (``LTIB``, ``RBSH``) lies on."""
    return "Left" if marker.startswith("L") else "Right"


#: Into a hug the shorter partner rises on the balls of its feet, its heels up by this share of the height
#: difference (at most ``HUG_HEEL_RISE_M``), and the taller bends its knees by ``HUG_KNEE_SHARE`` of it.
HUG_RISE_SHARE = 0.3
HUG_HEEL_RISE_M = 0.06
HUG_KNEE_SHARE = 0.12


def rise_on_toes(person, heel_lift) -> None:
    """Raise ``person``'s heels ``heel_lift`` (T,) metres, both feet pivoting on their balls, the hips going up with
    the ankles (a foot path: anchors planted, pitch per frame)."""
    geometry = person.rig.foot["Left"]
    ball, heel = np.linalg.norm(geometry["ball"][:2]), np.linalg.norm(geometry["heel"][:2])
    pitch = -np.arcsin(np.clip(np.asarray(heel_lift, dtype=np.float64) / (ball + heel), 0.0, 0.5))
    anchors = np.repeat(person.feet[None], person.frames, axis=0)
    person.foot_path = (anchors, np.zeros((person.frames, 2)), np.repeat(pitch[:, None], 2, axis=1))
    person.curves["dip"] -= ball * np.sin(-pitch)


def _hug(a, b, t, duration, intensity, spec, rng):
    """They hug: each leans in from the ankles, chest forward, the weight over the balls of the feet; the shorter
    rises on its toes and the taller bends its knees to meet, heads past each other, arms round the back."""
    close = window(t, 0.5, duration - 0.5, 0.9)
    for person, other in ((a, b), (b, a)):
        taller = person.body.height_m - other.body.height_m
        person.curves["lean"] += 0.15 * close
        # The weight goes into the hug: hips forward over the front of the feet, knees softening.
        person.curves["advance"] += 0.05 * close
        person.curves["dip"] += (0.015 + HUG_KNEE_SHARE * max(taller, 0.0)) * close
        if taller < -0.02:
            rise_on_toes(person, min(HUG_RISE_SHARE * -taller, HUG_HEEL_RISE_M) * close)
        person.curves["head_yaw"] += 0.55 * close
        person.curves["head_roll"] += 0.12 * close
    for contact in spec.touches:
        (a, b)[contact.person].reach(contact.side, contact_goal(contact, (a, b)), close, pole=("out", "down")[contact.person])
    return 0.5 * duration


def _palms_meet(a, b, contact, point, weight, across: bool = False):
    """Both palms of a palm-to-palm ``contact`` on a shared moving point ``point(ctx) -> (T, 3)``, its gap apart.

    The palms lie either side of the point along the line between the partners (a high five),
    or with ``across`` side by side across it, each on its own hand's side (a grip: two right
    hands clasp thumbs up, palms facing across).
    """
    half = contact.gap / 2
    a_side, b_side = palm_sides(contact)

    def goal(person, side, ctx):
        other = b if person is a else a
        p = point(ctx)
        if across:
            return p + (half if side == "Left" else -half) * person.left
        toward = other.xy - person.xy
        toward = np.array([*toward / max(np.linalg.norm(toward), 1e-9), 0.0])
        return p - half * toward
    a.reach(a_side, lambda ctx: goal(a, a_side, ctx), weight)
    b.reach(b_side, lambda ctx: goal(b, b_side, ctx), weight)


#: Hands clasped in front (a handshake, dancing hands, a hand-over) at this share of the partners' mean
#: height: lower, the taller one's arm would have to stretch straight down and out to meet.
GRIP_HEIGHT = 0.6


def _handshake(a, b, t, duration, intensity, spec, rng):
    hold = window(t, 0.6, duration - 0.6, 0.7)
    height = GRIP_HEIGHT * 0.5 * (a.body.height_m + b.body.height_m)
    pump = 0.035 * intensity * np.sin(2 * np.pi * 2.2 * (t - 0.9)) * window(t, 1.0, duration - 1.0, 0.3)
    middle = np.array([*(0.5 * (a.xy + b.xy)), 0.0])

    def point(ctx):
        return np.column_stack([np.repeat(middle[None, :2], len(t), 0), height + pump])
    _palms_meet(a, b, spec.touches[0], point, hold, across=True)
    for person in (a, b):
        # Leaning into the handshake from the ankles: the hips shift towards the partner as the hands meet, the
        # chest comes forward over them, the weight onto the front of the feet.
        person.curves["lean"] += 0.09 * hold
        person.curves["advance"] += 0.09 * hold
        person.curves["head_pitch"] += 0.06 * hold
    return 0.5 * duration


def _high_five(a, b, t, duration, intensity, spec, rng):
    hit = 0.5 * duration
    up = window(t, 0.4, duration - 0.5, 0.6)
    height = 0.98 * min(a.body.height_m, b.body.height_m) + 0.08
    middle = 0.5 * (a.xy + b.xy)
    # Wind up beside the head, then meet in the middle at ``hit``.
    meet = np.exp(-((t - hit) / (0.18 / max(intensity, 0.5))) ** 2)

    def goal(person, ctx):
        other = b if person is a else a
        toward = np.array([*(other.xy - person.xy) / np.linalg.norm(other.xy - person.xy), 0.0])
        wind = np.array([*person.xy, height + 0.05]) + 0.05 * toward - 0.15 * person.left
        contact = np.array([*middle, height]) - 0.5 * spec.touches[0].gap * toward
        return wind + meet[:, None] * (contact - wind)
    a_side, b_side = palm_sides(spec.touches[0])
    a.reach(a_side, lambda ctx: goal(a, ctx), up, pole="out")
    b.reach(b_side, lambda ctx: goal(b, ctx), up, pole="out")
    for person in (a, b):
        person.curves["lean"] += 0.1 * meet * intensity
        person.curves["head_pitch"] -= 0.15 * up
    return int(round(hit * a.fps))


def wave_hand(person, t, up, intensity):
    """Raise the right hand beside the head and wag it, weighted by ``up`` (T,): a wave (alone or at someone)."""
    wag = 0.09 * intensity * np.sin(2 * np.pi * 2.0 * t)
    person.gesture("Right", 0.12, 0.22 + wag, 0.32, up)
    person.curves["head_roll"] += 0.06 * up
    person.curves["roll"] -= 0.04 * up


def acknowledge(person, t, at: float, intensity: float) -> None:
    """Make ``person`` acknowledge a gesture made to it from ``at`` (s): a small nod, the chin then back up."""
    nod = np.exp(-((t - at - 0.35) / 0.22) ** 2)
    person.curves["head_pitch"] += 0.14 * intensity * nod
    person.curves["head_roll"] += 0.04 * nod


def _wave(a, b, t, duration, intensity, spec, rng):
    """They wave at each other (B half a second later), or, one way, A waves at B, who sees it and nods."""
    for person, delay in ((a, 0.0),) + (((b, 0.5),) if spec.mutual else ()):
        wave_hand(person, t, window(t, 0.3 + delay, duration - 0.6 + delay * 0.5, 0.5), intensity)
    if not spec.mutual:
        acknowledge(b, t, 1.2, intensity)
    return int(round(1.2 * a.fps))


def _talk(a, b, t, duration, intensity, spec, rng):
    turn = duration / 2
    for person, speaking in ((a, window(t, 0.2, turn + 0.2, 0.4)), (b, window(t, turn - 0.2, duration, 0.4))):
        listen = 1 - speaking
        beat = np.sin(2 * np.pi * rng.uniform(0.9, 1.3) * t + rng.uniform(0, 6))
        person.gesture("Right", 0.32 + 0.05 * beat, 0.05 + 0.06 * beat, -0.28 + 0.05 * beat,
                       speaking * 0.9 * intensity)
        person.gesture("Left", 0.28, 0.08 - 0.04 * beat, -0.33 - 0.03 * beat, speaking * 0.6 * intensity)
        person.curves["head_pitch"] += 0.07 * listen * np.sin(2 * np.pi * 0.7 * t) ** 2
        person.curves["twist"] += 0.06 * speaking * beat
        person.curves["lean"] += 0.05 * speaking
    return int(round(turn * a.fps))


#: How far a hit's receiver is moved, metres: the foot on the side the hit drives it to steps this far along the
#: hit (push, punch), and a pushed one's other foot follows ``REACTION_FOLLOW`` of it; a slapped one steps with the
#: foot away from the cheek, back ``REACTION_STEP_M["slap"]`` and out to that side ``SLAP_STEP_OUT_M``.
REACTION_STEP_M = {"push": 0.26, "punch": 0.18, "slap": 0.1}
SLAP_STEP_OUT_M = 0.14
REACTION_FOLLOW = {"push": 0.5, "punch": 0.0}
#: Each step takes this long, and the receiver stands on them this long before stepping back in, seconds
#: (shortened to fit what is left of the clip after the hit).
REACTION_STEP_S = 0.3
REACTION_HOLD_S = 0.7
#: A hit driving the receiver less than this far to one side (sine of its angle off straight back) is taken on the
#: right foot.
STRAIGHT_BACK = 0.25


def hit_direction(source, target) -> np.ndarray:
    """Return the unit horizontal way (2,) a hit drives its receiver: from ``source`` (3,) to ``target`` (3,)."""
    way = np.asarray(target, dtype=np.float64)[:2] - np.asarray(source, dtype=np.float64)[:2]
    return way / max(float(np.linalg.norm(way)), 1e-9)


def reaction_step(person, at: float, end: float, push_xy, distance_m: float, follow: float = 0.0,
                  lift_m: float = 0.05) -> None:
    """Make ``person`` take a hit that drives it along ``push_xy``: a step (or two) that way from ``at`` and back by ``end``.

    The foot on the side the hit drives it to (the right one for a hit straight back,
    ``STRAIGHT_BACK``) steps ``distance_m`` along ``push_xy``; with ``follow`` > 0 the other foot
    then steps ``follow`` of that the same way (a stagger); after ``REACTION_HOLD_S`` the leading
    foot steps back in, then the other, and the stance is as before. A foot moves only while
    lifted, so nothing slides; the pelvis goes with the feet' mean (``advance`` and ``sway``).

    Parameters
    ----------
    person : Person
    at, end : float
        When the hit lands and by when the receiver stands as before, seconds.
    push_xy : (2,) float
        Unit horizontal direction of the hit, world (pair) frame.
    distance_m : float
        How far the leading foot steps, metres.
    follow : float
        Share of that the other foot steps after it (0: it stays planted).
    lift_m : float
        Swing height of a stepping foot at mid-step, metres.
    """
    push = np.asarray(push_xy, dtype=np.float64)[:2]
    lead = "Left" if float(push @ person.left[:2]) > STRAIGHT_BACK else "Right"
    steps = 2 if follow > 0 else 1
    scale = min(1.0, max(end - at, 1e-3) / (2 * steps * REACTION_STEP_S + REACTION_HOLD_S))
    step_s = REACTION_STEP_S * scale
    step_out_and_back(person, lead, push, distance_m, at, at + steps * step_s + REACTION_HOLD_S * scale, step_s,
                      follow, lift_m)


def step_out_and_back(person, lead: str, way_xy, distance_m: float, leave: float, back_in: float, step_s: float,
                      follow: float = 0.0, lift_m: float = 0.05) -> None:
    """Step ``person``'s ``lead`` foot ``distance_m`` along ``way_xy`` (unit (2,)) from ``leave`` s, back from ``back_in`` s.

    With ``follow`` > 0 the other foot steps ``follow`` of that the same way a step later and
    comes back a step later. Each step takes ``step_s``; a foot moves only while lifted
    (``lift_m`` at mid-step), so nothing slides; the pelvis goes with the feet's mean
    (``advance`` and ``sway`` curves). Sets ``person.foot_path``.
    """
    t = person.t
    k = SIDES.index(lead)
    moves = [(k, 1.0, leave, back_in)] + ([(1 - k, follow, leave + step_s, back_in + step_s)] if follow > 0 else [])
    anchors = np.repeat(person.feet[None], person.frames, axis=0)
    lift = np.zeros((person.frames, 2))
    hips = np.zeros((person.frames, 2))
    for foot, share, out_at, in_at in moves:
        shift = smoothstep((t - out_at) / step_s) * (1 - smoothstep((t - in_at) / step_s))
        offset = shift[:, None] * (share * distance_m * np.asarray(way_xy, dtype=np.float64)[:2])
        anchors[:, foot, :2] += offset
        hips += 0.5 * offset
        for begin in (out_at, in_at):
            lift[:, foot] += lift_m * np.sin(np.pi * np.clip((t - begin) / step_s, 0.0, 1.0))
    person.foot_path = (anchors, lift)
    person.curves["advance"] += hips @ person.forward[:2]
    person.curves["sway"] += hips @ person.left[:2]


#: A fist or a slapping hand lands with the arm this straight: shoulder to palm centre over the arm's length.
HIT_REACH = 0.93
#: A hit out of reach steps in with the other foot, at most this far, over this long, landing as the hand does.
LUNGE_MAX_M = 0.35
LUNGE_S = 0.25
#: A punch drives its receiver the way the fist travels over this long before it lands, seconds.
BLOW_S = 0.2


def arm_length(body, side: str) -> float:
    """Return shoulder to elbow to wrist to palm centre in the rest pose, metres."""
    bind = body.bind_transforms[:, :3, 3]
    names = (f"{side}Arm", f"{side}ForeArm", f"{side}Hand")
    points = [bind[body.joint_index(name)] for name in names]
    points.append(0.5 * (bind[body.joint_index(f"{side}Hand")] + bind[body.joint_index(f"{side}HandMiddle1")]))
    return float(sum(np.linalg.norm(q - p) for p, q in zip(points, points[1:])))


def step_into_reach(a, b, side: str, aim, hit: float) -> PoseContext:
    """Return the trunk-pass poses of A and B after A, if its ``side`` hand cannot reach ``aim(ctx) -> (T, 3)`` at
    ``hit`` (s), steps in with the other foot as it strikes (a short arm, a tall partner).

    The hips take half the step (:func:`step_out_and_back`); the step is twice what the arm
    lacks at ``HIT_REACH`` of its length, at most ``LUNGE_MAX_M``, landing on the hit.
    """
    key = int(round(hit * a.fps))
    ctx = PoseContext([a, b], [a.trunk(), b.trunk()])
    short = (float(np.linalg.norm(aim(ctx)[key] - ctx.joint(a, f"{side}Arm")[key]))
             - HIT_REACH * arm_length(a.body, side))
    if short <= 0.01:
        return ctx
    step_out_and_back(a, OTHER_SIDE[side], a.forward[:2], min(2 * short, LUNGE_MAX_M), hit - LUNGE_S, hit + 0.3,
                      LUNGE_S)
    return PoseContext([a, b], [a.trunk(), b.trunk()])


def _punch(a, b, t, duration, intensity, spec, rng):
    """A throws a straight right onto B's face: from a guard by the chin, the fist chambered by the shoulder lands
    on the cheek (A's trunk turning and leaning into it); B's head snaps back and away, B steps along the blow
    (:func:`reaction_step`) and back, a hand going to the hit cheek."""
    contact = spec.touches[0]
    hit = 0.45 * duration
    key = int(round(hit * a.fps))
    guard = window(t, 0.2, duration - 0.4, 0.5)
    strike = np.exp(-((t - hit) / (0.16 / intensity)) ** 2)
    cheek = contact_goal(contact, (a, b))
    outward = 1.0 if contact.side == "Left" else -1.0

    def chamber(ctx):
        return ctx.joint(a, f"{contact.side}Arm") + 0.2 * a.forward - 0.12 * Z_AXIS + 0.05 * outward * a.left

    def fist(ctx):
        start = chamber(ctx)
        return start + strike[:, None] * (cheek(ctx) - start)
    a.reach(contact.side, fist, guard)
    a.gesture(OTHER_SIDE[contact.side], 0.22, 0.0, -0.05, guard)
    a.curves["lean"] += 0.12 * strike * intensity + 0.05 * guard
    a.curves["twist"] += 0.25 * outward * strike * intensity
    ctx = step_into_reach(a, b, contact.side, cheek, hit)
    # The blow drives B the way the fist travels over its last ``BLOW_S`` before landing.
    blow = hit_direction(fist(ctx)[max(key - int(round(BLOW_S * a.fps)), 0)], fist(ctx)[key])
    hit_side = _marker_side(contact.target)
    away = -1.0 if hit_side == "Left" else 1.0
    after = smoothstep((t - hit) / 0.12) * smoothstep((hit + 1.0 - t) / 0.5)
    b.curves["head_pitch"] -= 0.15 * after * intensity
    b.curves["head_yaw"] += 0.4 * away * after * intensity
    b.curves["twist"] += 0.15 * away * after * intensity
    b.curves["lean"] -= 0.1 * after * intensity
    b.gesture(hit_side, 0.15, 0.02, 0.1, after * 0.8)
    b.gesture(OTHER_SIDE[hit_side], 0.1, 0.3, -0.25, after * 0.6)
    reaction_step(b, hit, duration - 0.15, blow, REACTION_STEP_M["punch"] * intensity,
                  follow=REACTION_FOLLOW["punch"])
    return key


def _slap(a, b, t, duration, intensity, spec, rng):
    contact = spec.touches[0]
    hit = 0.45 * duration
    swing = window(t, 0.3, duration - 0.5, 0.4)
    reach = np.exp(-((t - hit) / (0.2 / intensity)) ** 2)
    cheek = contact_goal(contact, (a, b))
    outward = 1.0 if contact.side == "Left" else -1.0

    def hand(ctx):
        cocked = ctx.joint(a, f"{contact.side}Arm") + 0.15 * a.forward + outward * 0.3 * a.left + 0.05 * Z_AXIS
        return cocked + reach[:, None] * (cheek(ctx) - cocked)
    a.reach(contact.side, hand, swing, pole="out")
    a.curves["twist"] += 0.25 * swing - 0.45 * reach * intensity
    step_into_reach(a, b, contact.side, cheek, hit)
    after = smoothstep((t - hit) / 0.1) * smoothstep((hit + 1.0 - t) / 0.5)
    # The hit turns the head away from the slapped cheek: the foot on that far side steps out and back.
    aside = 1.0 if _marker_side(contact.target) == "Right" else -1.0
    blow = -REACTION_STEP_M["slap"] * b.forward[:2] + aside * SLAP_STEP_OUT_M * b.left[:2]
    reach_m = float(np.linalg.norm(blow))
    reaction_step(b, hit, duration - 0.15, blow / reach_m, reach_m * intensity)
    b.curves["head_yaw"] += -0.5 * after * intensity
    b.curves["lean"] += -0.06 * after
    b.gesture(_marker_side(contact.target), 0.15, 0.02, 0.1, after * 0.8)
    return int(round(hit * a.fps))


def _push(a, b, t, duration, intensity, spec, rng):
    hit = 0.45 * duration
    reach = window(t, hit - 0.6, hit + 0.35, 0.45)
    for contact in spec.touches:
        (a, b)[contact.person].reach(contact.side, contact_goal(contact, (a, b)), reach)
    shove = smoothstep((t - (hit - 0.15)) / 0.25) * smoothstep((hit + 1.1 - t) / 0.6)
    a.curves["lean"] += 0.18 * reach * intensity
    b.curves["lean"] += -0.2 * shove * intensity
    # The hands drive B from A's shoulders towards where they land on its chest.
    key = int(round(hit * a.fps))
    ctx = PoseContext([a, b], [a.trunk(), b.trunk()])
    shoulders = np.mean([ctx.joint(a, f"{contact.side}Arm")[key] for contact in spec.touches], axis=0)
    hands = np.mean([contact_goal(contact, (a, b))(ctx)[key] for contact in spec.touches], axis=0)
    reaction_step(b, hit - 0.1, duration - 0.1, hit_direction(shoulders, hands), REACTION_STEP_M["push"] * intensity,
                  follow=REACTION_FOLLOW["push"])
    b.curves["head_pitch"] += -0.12 * shove
    b.gesture("Left", 0.15, 0.2, -0.25, shove * 0.6)
    b.gesture("Right", 0.15, 0.2, -0.25, shove * 0.6)
    return key


def _dance(a, b, t, duration, intensity, spec, rng):
    hold = window(t, 0.4, duration - 0.4, 0.6)
    height = GRIP_HEIGHT * 0.5 * (a.body.height_m + b.body.height_m)
    sway = np.sin(2 * np.pi * 0.5 * (t - 0.4)) * hold
    bounce = 0.5 * (1 - np.cos(2 * np.pi * 1.0 * (t - 0.4))) * hold
    middle = 0.5 * (a.xy + b.xy)
    lateral = np.array([*a.left[:2], 0.0])
    for contact in spec.touches:
        sign = -1.0 if palm_sides(contact)[0] == "Right" else 1.0

        def point(ctx, sign=sign):
            base = np.array([*middle, 0.0]) + sign * 0.2 * lateral
            shift = 0.06 * intensity * sway[:, None] * lateral
            return base + shift + np.column_stack([np.zeros((len(t), 2)), height + 0.05 * bounce])
        _palms_meet(a, b, contact, point, hold)
    for person, sign in ((a, 1.0), (b, -1.0)):
        person.curves["sway"] += sign * 0.05 * intensity * sway
        person.curves["dip"] += 0.03 * intensity * bounce
        person.curves["roll"] += sign * 0.06 * sway
        person.curves["head_roll"] += sign * 0.08 * sway
    return int(round(0.5 * duration * a.fps))


def stepping_feet(person, spin, step_s: float = 0.28, lift_m: float = 0.05):
    """Return feet that step round with a turn on the spot: (anchors (T, 2, 3), lift (T, 2)).

    While ``spin`` (T,) radians changes, the feet step one at a time (left first), each onto
    where it stands for the turn reached a step later, so the feet lead the turn and both end
    at its final angle; a swinging foot rises ``lift_m`` at mid-step.
    """
    anchors = np.repeat(person.feet[None], person.frames, axis=0)
    lift = np.zeros((person.frames, 2))
    moving = np.flatnonzero(np.abs(np.diff(spin)) > 1e-9)
    if not len(moving):
        return anchors, lift
    first, last = max(int(moving[0]), 1), int(moving[-1]) + 1
    steps = 2 * max(1, int(np.ceil((last - first) / person.fps / step_s / 2)))
    edges = np.linspace(first, last, steps + 1).round().astype(int)
    for step in range(steps):
        k, start, end = step % 2, edges[step], max(edges[step + 1], edges[step] + 1)
        goal = foot_target(SIDES[k], person.xy, person.yaw + spin[edges[min(step + 2, steps)]], 0.0)
        previous = anchors[start - 1, k].copy()
        u = smoothstep((np.arange(start, end) - start + 1) / (end - start))
        anchors[start:end, k] = previous + u[:, None] * (goal - previous)
        anchors[end:, k] = goal
        lift[start:end, k] = lift_m * np.sin(np.pi * u)
    return anchors, lift


#: The turning one's head passes at least this far under the raised hands, metres.
TWIRL_HEAD_CLEARANCE_M = 0.03
#: ... and A holds them up with the arm this straight (shoulder to palm centre over the arm's length).
TWIRL_REACH = 0.8


def _twirl(a, b, t, duration, intensity, spec, rng):
    """A raises the joined hands (A's right, B's left) over B's head and B turns once under them."""
    hold = window(t, 0.5, duration - 0.5, 0.6)
    raised = window(t, 1.0, duration - 0.9, 0.5)
    turn_start, turn_end = 1.3, duration - 1.2
    b.curves["spin"] += 2 * np.pi * smoothstep((t - turn_start) / (turn_end - turn_start))
    b.foot_path = stepping_feet(b, b.curves["spin"])
    toward_a = (a.xy - b.xy) / max(np.linalg.norm(a.xy - b.xy), 1e-9)
    low = np.array([*(0.5 * (a.xy + b.xy)), GRIP_HEIGHT * 0.5 * (a.body.height_m + b.body.height_m)])
    high = np.array([*(b.xy + 0.2 * toward_a), b.body.height_m + 0.06])
    # A shorter A cannot hold the hands over a taller B's head: they come as high as A's arm reaches
    # (``TWIRL_REACH`` of it from the shoulder), and B ducks under them.
    side = palm_sides(spec.touches[0])[0]
    shoulder = PoseContext([a, b], [a.trunk(), b.trunk()]).joint(a, f"{side}Arm").mean(axis=0)
    reach = TWIRL_REACH * arm_length(a.body, side)
    if np.linalg.norm(high - shoulder) > reach:
        high = shoulder + reach * (high - shoulder) / np.linalg.norm(high - shoulder)
    duck = max(0.0, b.body.height_m + TWIRL_HEAD_CLEARANCE_M - high[2])

    def point(ctx):
        return low + raised[:, None] * (high - low)
    _palms_meet(a, b, spec.touches[0], point, hold)
    a.curves["head_pitch"] -= 0.1 * raised
    a.curves["lean"] -= 0.03 * raised
    b.curves["head_pitch"] += 0.08 * raised
    b.curves["dip"] += (0.015 * intensity + duck) * raised
    return int(round(0.5 * (turn_start + turn_end) * a.fps))


def bow_body(person, bend, intensity):
    """Bend the trunk forward with the hands in front of the thighs, weighted by ``bend`` (T,): a bow."""
    person.curves["lean"] += 0.75 * intensity * bend
    person.curves["head_pitch"] += 0.25 * bend
    person.curves["dip"] += 0.015 * bend
    person.gesture("Right", 0.18, -0.02, -0.5, 0.6 * bend)
    person.gesture("Left", 0.18, -0.02, -0.5, 0.6 * bend)


def _bow(a, b, t, duration, intensity, spec, rng):
    """They bow to each other (B a quarter second later), or, one way, A bows to B, who nods back as A rises."""
    for person, delay in ((a, 0.0),) + (((b, 0.25),) if spec.mutual else ()):
        bow_body(person, window(t, 0.4 + delay, duration - 0.6 + delay, 0.8), intensity)
    if not spec.mutual:
        acknowledge(b, t, 0.5 * duration, intensity)
    return int(round(0.5 * duration * a.fps))


def _hold_hands(a, b, t, duration, intensity, spec, rng):
    hold = window(t, 0.5, duration - 0.5, 0.7)
    # Arms hanging nearly straight: the palms a little above half the partners' mean height.
    height = 0.52 * 0.5 * (a.body.height_m + b.body.height_m)
    swing = 0.12 * intensity * np.sin(2 * np.pi * 0.6 * t) * hold
    middle = 0.5 * (a.xy + b.xy)

    def point(ctx):
        base = np.array([*middle, height]) + 0.06 * a.forward
        return base + swing[:, None] * a.forward
    _palms_meet(a, b, spec.touches[0], point, hold)
    look = window(t, 1.2, duration - 1.0, 0.6)
    a.curves["head_yaw"] += 0.35 * look
    b.curves["head_yaw"] -= 0.35 * look
    return int(round(0.5 * duration * a.fps))


def _pat_shoulder(a, b, t, duration, intensity, spec, rng):
    contact = spec.touches[0]
    rest = window(t, 0.5, duration - 0.5, 0.7)
    pats = 0.5 * (1 + np.cos(2 * np.pi * 1.6 * (t - 1.2))) * window(t, 1.2, duration - 1.0, 0.2)
    shoulder = contact_goal(contact, (a, b))

    def hand(ctx):
        return shoulder(ctx) + (0.045 * intensity * (1 - pats) * window(t, 1.2, duration - 1.0, 0.2))[:, None] * Z_AXIS
    a.reach(contact.side, hand, rest, pole="down")
    a.curves["lean"] += 0.08 * rest
    a.curves["head_roll"] += 0.08 * rest
    b.curves["head_pitch"] += 0.3 * rest
    b.curves["lean"] += 0.1 * rest
    on = np.flatnonzero((rest > 0.999) & (pats > 0.999 - 1e-3))
    return int(on[0]) if len(on) else int(round(0.5 * duration * a.fps))


def _photo(a, b, t, duration, intensity, spec, rng):
    pose = window(t, 0.5, duration - 0.5, 0.8)
    free = {}
    for contact in spec.touches:
        (a, b)[contact.person].reach(contact.side, contact_goal(contact, (a, b)), pose, pole="back")
        free[contact.person] = OTHER_SIDE[contact.side]
    # The free hands: A holds the camera up, B waves.
    a.gesture(free[0], 0.5, 0.08, 0.22, pose)
    b.gesture(free[1], 0.25, 0.1, 0.05, pose * intensity)
    a.curves["head_roll"] -= 0.15 * pose
    b.curves["head_roll"] += 0.15 * pose
    a.curves["head_yaw"] += 0.15 * pose
    b.curves["head_yaw"] -= 0.2 * pose
    return int(round(0.5 * duration * a.fps))


def gap_residual(a, b, source, target, gap, frame, toward=None):
    """Return ``residual(ctx) -> (3,)`` metres: how far A's point ``source(ctx)`` is from ``gap`` short of B's
    ``target(ctx)`` (both (T, 3)) on ``frame``, along the line from A to B (to ``toward``, (2,), when given: the
    point reached on one seated or lying), vertically and across it (:func:`bend_over`'s residual)."""
    aim = b.xy if toward is None else np.asarray(toward, dtype=np.float64)
    axis = (aim - a.xy) / max(np.linalg.norm(aim - a.xy), 1e-9)
    across = np.array([-axis[1], axis[0]])

    def residual(ctx):
        error = target(ctx)[frame] - source(ctx)[frame]
        return np.array([float(error[:2] @ axis) - gap, float(error[2]), float(error[:2] @ across)])
    return residual


def _close_gap(a, b, source, target, gap, weight, frame, iterations: int = 4):
    """Move A's point ``source(ctx)`` to ``gap`` m short of B's ``target(ctx)`` (both (T, 3)) at ``frame``.

    For contacts no arm reaches (a kiss's mouth): the trunk curves absorb the error, scaled by
    ``weight`` (T,) so they ramp with the hold. Along the pair axis both step in (``advance``,
    half each); vertically whoever's point is higher bends the knees (``dip``); across, A sways.
    """
    axis = (b.xy - a.xy) / max(np.linalg.norm(b.xy - a.xy), 1e-9)
    across = np.array([-axis[1], axis[0]])
    if isinstance(b, Following):  # B keeps its seat (or lies): A bends over to the point it reaches
        toward = target(PoseContext([a, b], [a.trunk(), b.trunk()]))[frame, :2]
        bend_over(a, b, gap_residual(a, b, source, target, gap, frame, toward), weight,
                  ("bend", "dip", "advance", "sway"), limits=LYING_BEND_LIMITS if b.lying else BEND_LIMITS)
        return
    for _ in range(iterations):
        ctx = PoseContext([a, b], [a.trunk(), b.trunk()])
        error = target(ctx)[frame] - source(ctx)[frame]
        along = float(error[:2] @ axis) - gap
        a.curves["advance"] += 0.5 * along * weight
        b.curves["advance"] += 0.5 * along * weight
        (a if error[2] < 0 else b).curves["dip"] += abs(float(error[2])) * weight
        a.curves["sway"] += float(error[:2] @ across) * float(a.left[:2] @ across) * weight


#: Bending over a seated partner: per unit of ``bend`` the trunk leans forward by 1 rad (``lean``), the neck
#: lifts the face by ``BEND_HEAD_LIFT`` of it so it looks at what it bends to, and the knees soften by
#: ``BEND_KNEE_M``; the knees may bend more (``dip``), and the hips shift along the pair axis (``advance``)
#: and across it (``sway``); seated beside the partner (``pipeline.motion.seated_beside``) the spine leans
#: sideways (``roll``) and forward (``lean``), the chest turns (``twist``) and the face lifts (``head_pitch``
#: negative) or tilts (``head_roll``). Bounds of each unknown (rad, m, m, m, rad, rad, rad, rad, rad), ...
BEND_HEAD_LIFT = 0.45
BEND_KNEE_M = 0.05
BEND_LIMITS = {"bend": (0.0, 1.25), "dip": (0.0, 0.12), "advance": (-0.12, 0.12), "sway": (-0.12, 0.12),
               "roll": (-0.9, 0.9), "lean": (0.0, 0.5), "twist": (-0.6, 0.6), "head_pitch": (-0.6, 0.3),
               "head_roll": (-0.5, 0.5)}
#: ... and over one lying in the middle of a bed, from its edge: the hips go farther over the mattress, the
#: knees bend more (the thighs lean on its edge).
LYING_BEND_LIMITS = {**BEND_LIMITS, "advance": (-0.12, 0.3), "dip": (0.0, 0.2)}
#: ... the finite-difference step of each, and its scale in the least-squares step (a larger scale is cheaper:
#: the bend does most, the knees the least).
_BEND_STEPS = {"bend": 0.05, "dip": 0.02, "advance": 0.02, "sway": 0.02, "roll": 0.05, "lean": 0.05, "twist": 0.05,
               "head_pitch": 0.05, "head_roll": 0.05}
#: A partner's own unknowns (:func:`bend_over`'s ``partner``) cost this much more (their scale's share).
PARTNER_SCALE = 0.25
_BEND_SCALES = {"bend": 1.0, "dip": 0.15, "advance": 0.4, "sway": 0.4, "roll": 1.0, "lean": 0.6, "twist": 0.5,
                "head_pitch": 0.5, "head_roll": 0.5}


def _add_bend(person, name: str, amount: float, weight) -> None:
    """Add ``amount`` of one bend unknown (:data:`BEND_LIMITS`), shaped by ``weight`` (T,), to the curves."""
    if name == "bend":
        person.curves["lean"] += amount * weight
        person.curves["head_pitch"] -= BEND_HEAD_LIFT * amount * weight
        person.curves["dip"] += BEND_KNEE_M * amount * weight
    else:
        person.curves[name] += amount * weight


#: Bent forward, a free hand steadies on its own thigh this far above the knee joint, metres.
THIGH_ABOVE_KNEE_M = 0.14


def steady_on_thigh(person, bent) -> None:
    """Rest each free hand of ``person`` (one its choreography does not move) on its own thigh while it bends.

    ``bent`` (T,) is the lean its script and a bend over a partner down added (radians): the
    hand goes there in proportion to it (a bent trunk's hanging arm would swing back with it).
    """
    if bent.max() < 0.05:
        return
    weight = np.clip(bent / bent.max(), 0.0, 1.0)
    for side in SIDES:
        if not person.arms[side]:
            person.reach(side, lambda ctx, side=side: ctx.joint(person, f"{side}Leg") + THIGH_ABOVE_KNEE_M * Z_AXIS
                         + 0.04 * person.forward, weight, pole="out")


def bend_over(a, b, residual, weight, unknowns=("bend",), iterations: int = 6, partner=(),
              limits: dict = BEND_LIMITS) -> None:
    """Bend A at the waist (and its knees, and shift its hips) over a partner that keeps its pose until
    ``residual`` is ~0.

    For a seated partner (:class:`Following`) nothing of B moves but its ``partner`` unknowns:
    A's ``bend`` (trunk lean, face lifted, knees softened: :func:`_add_bend`) and the other
    ``unknowns`` (``dip``, ``advance``, ``sway``; seated, ``roll``, ``lean``, ``twist``,
    ``head_pitch``), all shaped by ``weight`` (T,), are solved by bounded Gauss-Newton
    (finite-difference derivatives, scaled by ``_BEND_SCALES``; an unknown at its
    :data:`BEND_LIMITS` bound drops out of the next step).

    Parameters
    ----------
    a, b : Person
    residual : callable
        ``residual(ctx) -> (n,)`` metres: what is still missing (0 when A reaches).
    weight : (T,) float
        When A bends (its hold).
    unknowns : tuple of str
        A's.
    iterations : int
    partner : tuple of str
        B's own, at ``PARTNER_SCALE`` of their scale (B meets A less than A goes to it: a kissed
        cheek leans in).
    limits : dict
        Each unknown's (low, high) bound.
    """
    weight = np.asarray(weight, dtype=np.float64)
    moves = [(a, name) for name in unknowns] + [(b, name) for name in partner]
    solved = np.zeros(len(moves))
    scales = np.array([_BEND_SCALES[name] * (1.0 if who is a else PARTNER_SCALE) for who, name in moves])
    for _ in range(iterations):
        now = residual(PoseContext([a, b], [a.trunk(), b.trunk()]))
        if np.abs(now).max() < 0.003:
            break
        jacobian = np.zeros((len(now), len(moves)))
        for j, (who, name) in enumerate(moves):
            _add_bend(who, name, _BEND_STEPS[name], weight)
            jacobian[:, j] = (residual(PoseContext([a, b], [a.trunk(), b.trunk()])) - now) / _BEND_STEPS[name]
            _add_bend(who, name, -_BEND_STEPS[name], weight)
        low = np.array([limits[name][0] for _, name in moves]) - solved
        high = np.array([limits[name][1] for _, name in moves]) - solved
        free, step = np.ones(len(moves), dtype=bool), np.zeros(len(moves))
        for _ in moves:
            # Unknowns held at a bound keep it; the free ones make up for them.
            rest = now + jacobian[:, ~free] @ step[~free]
            step[free] = -scales[free] * np.linalg.lstsq(jacobian[:, free] * scales[free], rest, rcond=None)[0]
            stuck = free & ((step < low) | (step > high))
            if not stuck.any():
                break
            step[stuck] = np.clip(step[stuck], low[stuck], high[stuck])
            free &= ~stuck
        step = np.clip(step, low, high)
        for (who, name), change in zip(moves, step):
            _add_bend(who, name, float(change), weight)
        solved += step


#: A seated partner kissed leans forward this much more to meet the kiss (``lean``) and, on the lips, tips its
#: head back this much (``head_pitch``), radians.
SEATED_CHIN_UP = 0.4
SEATED_LEAN_IN = 0.2


def _kiss(a, b, t, duration, intensity, spec, rng):
    """A kisses B: on the lips (both lean in, heads tilted to their right, A's hands on B's waist, B's on A's
    shoulders) or, with variant ``cheek``, on B's left cheek (B turns it to A, A's hand on B's arm)."""
    close = window(t, 0.5, duration - 0.5, 0.7)
    kiss = window(t, 0.9, duration - 0.9, 0.5)
    key = int(np.argmax(kiss))
    mouth = lambda person: (lambda ctx: mouth_points(person.body, ctx.markers(person)))
    lips, *hands = spec.touches
    if isinstance(b, Following):
        b.curves["lean"] += SEATED_LEAN_IN * kiss  # a seated B leans forward to meet it
    if spec.variant == "cheek":
        b.curves["head_yaw"] -= 0.45 * kiss
        a.curves["head_yaw"] += 0.2 * kiss
        a.curves["lean"] += 0.15 * kiss
        for contact in hands:
            a.reach(contact.side, contact_goal(contact, (a, b)), close, pole="down")
    else:
        for person in (a, b):
            person.curves["lean"] += 0.12 * kiss
            person.curves["head_roll"] += 0.3 * kiss
        a.curves["head_pitch"] += 0.1 * kiss
        if isinstance(b, Following):
            # B kept in its seat lifts its face to A, who bends down with its hands on B's shoulders (B's back
            # is against the seat); B's hands stay in its lap.
            b.curves["head_pitch"] -= SEATED_CHIN_UP * kiss
            for side, marker in (("Right", "LSHO"), ("Left", "RSHO")):
                a.reach(side, _partner_point(b, marker, SKIN_GAP_M, lambda ctx: Z_AXIS), close, pole="down")
        else:
            b.curves["head_pitch"] -= 0.15 * kiss
            for side, marker in (("Right", "LBWT"), ("Left", "RBWT")):
                a.reach(side, _partner_point(b, marker, HUG_GAP_M, lambda ctx: -b.forward), close, pole="out")
            for side, marker in (("Right", "LSHO"), ("Left", "RSHO")):
                b.reach(side, _partner_point(a, marker, SKIN_GAP_M, lambda ctx: Z_AXIS), close, pole="down")
    _close_gap(a, b, mouth(a), contact_goal(lips, (a, b)), lips.gap, kiss, key)
    a.holds["mouth"] = kiss
    return key


def _kick(a, b, t, duration, intensity, spec, rng):
    """A kicks B's left shin with the right foot (one way): chamber, strike, back down; B flinches and grabs it."""
    contact = spec.touches[0]
    foot = SIDES.index(contact.side)
    hit = 0.42 * duration
    lift = np.exp(-((t - hit) / (0.28 / max(intensity, 0.5))) ** 2)
    chamber = np.exp(-((t - (hit - 0.35)) / 0.2) ** 2) * (1 - lift)
    anchors = np.repeat(a.feet[None], a.frames, axis=0)
    rise = np.zeros((a.frames, 2))
    a.foot_path = (anchors, rise)
    # Where the toe must be at the hit: B's shin marker, seen from A's standing foot.
    key = int(round(hit * a.fps))
    for _ in range(3):
        ctx = PoseContext([a, b], [a.trunk(), b.trunk()])
        error = (ctx.marker(b, contact.target)[key] - contact.gap * a.forward) - ctx.marker(a, f"{contact.side[0]}TOE")[key]
        anchors[:, foot, :2] += lift[:, None] * error[:2]
        rise[:, foot] += lift * error[2]
    anchors[:, foot, :2] -= 0.18 * chamber[:, None] * a.forward[:2]
    rise[:, foot] += 0.12 * chamber
    guard = window(t, 0.3, duration - 0.4, 0.5)
    a.curves["lean"] -= 0.12 * (lift + chamber) * intensity
    a.curves["sway"] += 0.04 * guard
    for side in SIDES:
        a.gesture(side, 0.2, 0.12, -0.2, guard)
    ouch = smoothstep((t - hit) / 0.12) * (1 - smoothstep((t - hit - 0.9) / 0.6))
    b.curves["lean"] += 0.35 * ouch * intensity
    b.curves["head_pitch"] += 0.25 * ouch
    shin = _marker_side(contact.target)
    b.reach(shin, lambda ctx: ctx.joint(b, f"{shin}Leg") + 0.08 * Z_AXIS + 0.06 * b.forward, ouch, pole="out")
    b.gesture(OTHER_SIDE[shin], 0.2, 0.25, -0.2, 0.7 * ouch)
    a.holds["toe"] = lift
    return key


def _tickle(a, b, t, duration, intensity, spec, rng):
    """A tickles B's waist, fingers wiggling; B laughs: squirms, twists, elbows up and out."""
    hold = window(t, 0.6, duration - 0.6, 0.6)
    wiggle = 0.012 * intensity * np.sin(2 * np.pi * 5.0 * t)
    for contact, phase in zip(spec.touches, (0.0, np.pi)):
        # The fingers point at B's waist from the front, their tips on it.
        flank = contact_goal(contact, (a, b))
        a.reach(contact.side, lambda ctx, p=flank, ph=phase: p(ctx) + (wiggle * np.cos(ph))[:, None] * Z_AXIS, hold,
                pole="down")
    laugh = window(t, 0.9, duration - 0.4, 0.4)
    shake = np.sin(2 * np.pi * 2.5 * t)
    b.curves["lean"] += (0.08 + 0.06 * shake) * laugh * intensity
    b.curves["advance"] -= 0.05 * laugh
    b.curves["twist"] += 0.18 * np.sin(2 * np.pi * 1.2 * t) * laugh
    b.curves["head_roll"] += 0.12 * shake * laugh
    b.curves["head_pitch"] -= 0.1 * laugh
    for side in SIDES:
        # Elbows up and out of the way, as a ticklish person squirms.
        b.gesture(side, 0.05, 0.28, -0.22, 0.8 * laugh)
    a.curves["lean"] += 0.12 * hold
    a.curves["head_pitch"] += 0.1 * hold
    return int(round(0.5 * duration * a.fps))


def _side_hug(a, b, t, duration, intensity, spec, rng):
    """A comforts B from the side: A's left arm round B's shoulders, rubbing; B leans its head towards A, hands clasped."""
    contact = spec.touches[0]
    hold = window(t, 0.5, duration - 0.5, 0.8)
    rub = 0.025 * intensity * np.sin(2 * np.pi * 0.7 * t) * window(t, 1.3, duration - 1.0, 0.4)
    shoulder = contact_goal(contact, (a, b))
    a.reach(contact.side, lambda ctx: shoulder(ctx) + rub[:, None] * b.forward, hold, pole="back")
    for side in SIDES:
        # B, the one comforted, holds its own hands in front, head on A's shoulder.
        b.gesture(side, 0.25, -0.12, -0.45, hold)
    a.curves["head_yaw"] += 0.35 * hold
    b.curves["head_roll"] += 0.3 * hold
    b.curves["roll"] -= 0.04 * hold
    b.curves["head_pitch"] += 0.25 * hold
    return int(round(0.5 * duration * a.fps))


#: A seated partner takes what is handed to it this far below its shoulder, metres; one handing it up
#: to someone standing holds it out this far below its shoulder (the other need not bow to its lap).
SEATED_TAKE_DROP_M = 0.18
SEATED_GIVE_DROP_M = 0.05


def _hand_over(a, b, t, duration, intensity, spec, rng):
    """A hands B something: A's right palm (holding it) over B's open right palm in the middle, then each pulls back."""
    contact = spec.touches[0]
    a_side, b_side = palm_sides(contact)
    holding = window(t, 0.3, 2.4, 0.5)
    out = window(t, 0.9, 2.4, 0.6)
    taking = window(t, 1.0, duration - 0.3, 0.6)
    give = window(t, 1.4, 2.2, 0.3)
    height = GRIP_HEIGHT * 0.5 * (a.body.height_m + b.body.height_m)
    if isinstance(b, Following):  # handed down to a seated B: over its lap, below its shoulder
        height = float(PoseContext([a, b], [a.trunk(), b.trunk()]).joint(b, f"{b_side}Arm")[0, 2]) - SEATED_TAKE_DROP_M
    elif isinstance(a, Following):  # held up from a seated A, out at its shoulder's height
        height = float(PoseContext([a, b], [a.trunk(), b.trunk()]).joint(a, f"{a_side}Arm")[0, 2]) - SEATED_GIVE_DROP_M
    middle = np.array([*(0.5 * (a.xy + b.xy)), height])
    over = 0.5 * contact.gap
    a.reach(a_side, lambda ctx: ctx.joint(a, f"{a_side}Arm") + 0.3 * a.forward - 0.35 * Z_AXIS, holding * (1 - out),
            pole="down")
    a.reach(a_side, lambda ctx: middle + over * Z_AXIS, out, pole="down")
    b.reach(b_side, lambda ctx: middle - over * Z_AXIS, out * (taking > 0), pole="down")
    b.reach(b_side, lambda ctx: ctx.joint(b, f"{b_side}Arm") + 0.28 * b.forward - 0.38 * Z_AXIS, taking * (1 - out),
            pole="down")
    for person in (a, b):
        person.curves["head_pitch"] += 0.2 * out
        person.curves["lean"] += 0.06 * out
    a.holds[a_side] = give
    return int(round(1.8 * a.fps))


def _help_up(a, b, t, duration, intensity, spec, rng):
    """A helps B up: B is down in a crouch, A reaches down, takes B's right hand and pulls B up to standing."""
    down = 1 - smoothstep((t - 1.9) / 1.3)
    low = smoothstep(t / 0.6) * down
    grip = window(t, 0.9, duration - 0.6, 0.5)
    pull = smoothstep((t - 1.9) / 1.3) * window(t, 0.0, duration - 0.6, 0.5)
    b.curves["dip"] += (b.rig.hips_height - 0.58) * low
    b.curves["lean"] += 0.45 * low
    b.curves["advance"] -= 0.08 * low
    knee = OTHER_SIDE[palm_sides(spec.touches[0])[1]]
    b.reach(knee, lambda ctx: ctx.joint(b, f"{knee}Leg") + 0.07 * Z_AXIS + 0.04 * b.forward, low * (1 - pull),
            pole="out")
    rising = smoothstep((t - 1.9) / 1.3)
    # The joined hands rise with B and come in towards A, who pulls them.
    toward_a = (a.xy - b.xy) / max(np.linalg.norm(a.xy - b.xy), 1e-9)
    middle = 0.5 * (a.xy + b.xy) + 0.04 * rising[:, None] * toward_a
    height = 0.75 + (GRIP_HEIGHT * 0.5 * (a.body.height_m + b.body.height_m) - 0.75) * rising

    def point(ctx):
        return np.column_stack([middle, height])
    _palms_meet(a, b, spec.touches[0], point, grip)
    a.curves["lean"] += 0.6 * grip * (1 - pull) - 0.04 * pull * intensity
    a.curves["dip"] += 0.2 * grip * (1 - pull)
    a.curves["head_pitch"] += 0.3 * grip * (1 - pull)
    b.curves["head_pitch"] -= 0.15 * grip
    return int(round(2.5 * a.fps))


_SCRIPTS = {"hug": _hug, "handshake": _handshake, "talk": _talk, "high_five": _high_five, "wave": _wave,
            "punch": _punch, "slap": _slap, "push": _push, "dance": _dance, "twirl": _twirl, "bow": _bow,
            "hold_hands": _hold_hands, "pat_shoulder": _pat_shoulder, "photo": _photo, "kiss": _kiss, "kick": _kick,
            "tickle": _tickle, "side_hug": _side_hug, "hand_over": _hand_over, "help_up": _help_up}


def held_frames(contact, weight, key: int) -> np.ndarray:
    """Return the frames (n,) a declared contact holds, by its ``when``: full ``weight`` (T,), the key frame, or
    the first full frame from ``key`` on."""
    full = np.flatnonzero(np.asarray(weight) >= 0.999)
    if contact.when == "key":
        return np.array([key])
    if contact.when == "first":
        return full[full >= key][:1]
    return full


class Following(Person):
    """A partner whose body plays a given motion (getting up from a seat), arms and head free for the choreography.

    Parameters
    ----------
    body : BodyModel
    rotations : (T, J, 4) float
    root : (T, 3) float
        The motion, world space.
    yaw : float
        The body yaw it faces, radians.
    fps : float
    rng : numpy.random.Generator
    lying : bool
        It lies (on a bed, the floor): who reaches it bends lower (:data:`LYING_BEND_LIMITS`).
    """

    def __init__(self, body, rotations, root, yaw, fps, rng, lying: bool = False):
        super().__init__(body, np.asarray(root, dtype=np.float64)[-1, :2], yaw, len(root), fps, rng)
        self.base = (np.asarray(rotations, dtype=np.float64), np.asarray(root, dtype=np.float64))
        self.lying = lying

    def trunk(self):
        """Return the given motion with the head and spine curves on top, (T, J, 4) and (T, 3)."""
        rotations = self.base[0].copy()
        self.bend(rotations)
        return rotations, self.base[1].copy()


#: Helping someone up from a seat, the floor or a bed: the helper reaches and takes the hand over this
#: long before the other rises, and lets go this long after, seconds.
HELP_REACH_S = 1.1
HELP_RELEASE_S = 0.8
#: ... the one down leans forward this much to give its hand (radians), and both hands reach the grip with the
#: arm at most this share of its length from the shoulder.
HELP_LEAN_IN = 0.2
HELP_ARM_REACH = 0.9


def help_up_from_seat(spec, bodies, a_xy, a_yaw, rise, b_yaw, fps, rng):
    """Return A helping a seated (lying, kneeling, crouching) B up, in the world: rotations, roots, contacts, key.

    B holds its pose while A bends and their hands (``spec``'s palm contact) meet between them,
    then plays ``rise`` (its own getting-up motion) with the joined hands rising with it while A
    leans back and pulls, then they let go.

    Parameters
    ----------
    spec : InteractionSpec
        ``help_up`` (its one palm-to-palm contact is the grip).
    bodies : (BodyModel, BodyModel)
    a_xy : (2,) float
        Where A stands, metres; ``a_yaw`` its body yaw (facing B), radians.
    rise : Motion
        B's getting up, from its held pose to standing.
    b_yaw : float
        B's body yaw, radians.
    fps : float
    rng : numpy.random.Generator

    Returns
    -------
    rotations : list of (T, J, 4) float64
    roots : list of (T, 3) float64
    contacts : list of Contact
    key : int
        The frame B starts rising.
    """
    reach, release = int(round(HELP_REACH_S * fps)), int(round(HELP_RELEASE_S * fps))
    base_r = np.concatenate([np.repeat(rise.joint_rotations[:1], reach, axis=0), rise.joint_rotations,
                             np.repeat(rise.joint_rotations[-1:], release, axis=0)]).astype(np.float64)
    base_t = np.concatenate([np.repeat(rise.root_translation[:1], reach, axis=0), rise.root_translation,
                             np.repeat(rise.root_translation[-1:], release, axis=0)]).astype(np.float64)
    frames = len(base_t)
    a = Person(bodies[0], a_xy, a_yaw, frames, fps, rng)
    b = Following(bodies[1], base_r, base_t, b_yaw, fps, rng)
    t, duration = a.t, frames / fps
    up_from, up_to = reach / fps, (reach + rise.frames) / fps
    grip = window(t, 0.25, duration - 0.3, 0.6)
    rising = smoothstep((t - up_from) / (up_to - up_from))
    contact = spec.touches[0]

    def point(ctx):
        # Between the two shoulders, an arm's drop below them: low while B is down, rising with it.
        shoulders = 0.5 * (ctx.joint(a, f"{palm_sides(contact)[0]}Arm") + ctx.joint(b, f"{palm_sides(contact)[1]}Arm"))
        return shoulders - (0.26 - 0.06 * rising)[:, None] * Z_AXIS
    _palms_meet(a, b, contact, point, grip)
    bent = grip * (1 - rising)
    a.curves["lean"] += 0.45 * bent - 0.06 * rising * grip
    a.curves["dip"] += 0.08 * bent
    a.curves["head_pitch"] += 0.3 * bent
    b.curves["head_pitch"] -= 0.2 * grip * (1 - rising)
    b.curves["lean"] += HELP_LEAN_IN * bent  # the one down leans forward to give its hand
    # A bends farther (knees, hips in) until both hands reach the grip while B is still down.
    frame, sides = int(np.argmax(bent)), palm_sides(contact)
    lengths = [HELP_ARM_REACH * arm_length(person.body, side) for person, side in zip((a, b), sides)]

    def missing(ctx):
        grip_point = point(ctx)[frame]
        return np.array([max(float(np.linalg.norm(grip_point - ctx.joint(person, f"{side}Arm")[frame])) - length, 0.0)
                         for person, side, length in zip((a, b), sides, lengths)])
    upright = a.curves["lean"].copy()
    bend_over(a, b, missing, bent, ("bend", "dip", "advance"))
    steady_on_thigh(a, a.curves["lean"] - upright + 0.45 * bent)
    people = [a, b]
    trunks = [person.trunk() for person in people]
    ctx = PoseContext(people, trunks)
    faces = palm_faces((contact,), people)
    for _ in range(2):
        ctx.update(solve_arms(people, ctx, trunks, faces))
    held = np.flatnonzero(grip >= 0.999)
    contacts = [Contact(contact.person, contact.side, contact.target, contact.gap, held, contact.limb, contact.normal,
                        contact.facing)]
    return [pose[0] for pose in ctx.poses], [pose[1] for pose in ctx.poses], contacts, reach


def choreograph(spec, bodies, tempo: float, intensity: float, fps: float, rng: np.random.Generator,
                one_way: bool | None = None) -> Choreography:
    """Return both people's clean motion for a library interaction, in the canonical pair frame.

    Parameters
    ----------
    spec : InteractionSpec
    bodies : (BodyModel, BodyModel)
        A (who stays) and B (who came to A).
    tempo, intensity : float
        From the order text (1 = neutral).
    fps : float
    rng : numpy.random.Generator
        Idle phases and gesture rhythms.
    one_way : bool, optional
        The orders' roles: A does it to B (a wave at someone: B only sees it and reacts), or
        both do it (False); None keeps the library's ``mutual``.
    """
    if one_way is not None:
        spec = replace(spec, mutual=not one_way)
    duration = spec.duration_s / tempo
    frames = int(round(duration * fps))
    if spec.layout == "face":
        xy, yaw = np.array([[0.0, 0.0], [spec.distance_m, 0.0]]), np.array([np.pi / 2, -np.pi / 2])
    else:
        xy, yaw = np.array([[0.0, 0.0], [0.0, spec.distance_m]]), np.array([np.pi / 2, np.pi / 2])
    a, b = (Person(bodies[k], xy[k], yaw[k], frames, fps, rng) for k in range(2))
    t = a.t
    if spec.name not in _SCRIPTS:
        raise MotionError(f"the interaction library's {spec.name!r} has no choreography; known: "
                          f"{', '.join(sorted(_SCRIPTS))}")
    key = _SCRIPTS[spec.name](a, b, t, duration, intensity, spec, rng)
    key = int(np.clip(key if isinstance(key, (int, np.integer)) else round(key * fps), 0, frames - 1))
    people = [a, b]
    trunks = [p.trunk() for p in people]
    ctx = PoseContext(people, trunks)
    faces = palm_faces(spec.touches, people)
    # Targets on the partner follow its arms' effect on its markers: a second pass.
    for _ in range(2):
        ctx.update(solve_arms(people, ctx, trunks, faces))
    rotations = [pose[0] for pose in ctx.poses]
    roots = [pose[1] for pose in ctx.poses]
    return Choreography(spec.name, fps, rotations, roots, [a.feet, b.feet], xy, yaw,
                        declared_contacts(spec.touches, people, key), key, [a.foot_path, b.foot_path])


def declared_contacts(touches, people, key: int) -> list:
    """Return the :class:`Contact` of each declared touch on the frames it holds in a scripted pair.

    When a limb holds: a mouth or toe by its own hold weight, a hand by its side's hold or
    the sum of its reach weights (:func:`held_frames` picks the frames by ``when``). Touches
    that hold on no frame are left out.

    Parameters
    ----------
    touches : tuple of ContactSpec
    people : (Person, Person)
        A and B after their script.
    key : int
        The interaction's key frame.
    """
    contacts = []
    for touch in touches:
        holds = people[touch.person].holds
        weight = holds.get(touch.limb, holds.get(touch.side, sum(w for _, w, _, _ in people[touch.person].arms[touch.side])))
        frames_on = held_frames(touch, weight, key)
        if len(frames_on):
            contacts.append(Contact(touch.person, touch.side, touch.target, touch.gap, frames_on, touch.limb,
                                    touch.normal, touch.facing))
    return contacts


#: A palm turns to face what it touches over this many frames before and after its contact's frames.
PALM_TURN_FRAMES = 10
#: Two palms that face each other turn in this many rounds: the touched palm faces the touching one, the
#: touching one faces it back, and (later rounds) the touched one meets what the other's wrist could do.
PALM_ROUNDS = 2


def enforce_contacts(bodies, rotations, roots, contacts, ramp: int = 6) -> list:
    """Return rotations with each palm contact's palm facing its target and moved onto it on its frames.

    The palm turns to face what it touches (``Contact.facing``; :func:`pipeline.motion.palms.turn_palm`:
    a partner's palm target turns to face it back first) over ``PALM_TURN_FRAMES`` either side
    of the contact frames; then arm IK, keeping the hand's turn, moves it onto the target. The
    correction ramps in and out over ``ramp`` frames around the contact frames, so a
    refinement that drifted a palm by a few centimetres does not leave a jump.

    Parameters
    ----------
    bodies : (BodyModel, BodyModel)
    rotations : list of (T, J, 4) float
    roots : list of (T, 3) float
    contacts : list of Contact
        A marker target's gap is kept along the contact's declared normal, in the partner's frame
        (its hips' facing on each frame); a palm's along the line between the palms.
    """
    from pipeline.motion.palms import flatten_thumb, palm_normals, turn_palm

    rotations = [np.array(r, dtype=np.float64) for r in rotations]
    for contact in contacts:
        if contact.limb != "palm":
            continue
        k, other = contact.person, 1 - contact.person
        body = bodies[k]
        frames = len(roots[k])
        distance = np.full(frames, np.inf)
        for f in contact.frames:
            distance = np.minimum(distance, np.abs(np.arange(frames) - f))
        weight = smoothstep(1 - distance / (ramp + 1))
        turning = smoothstep(1 - distance / (PALM_TURN_FRAMES + 1)) * (contact.facing != "none")
        active = np.flatnonzero(np.maximum(weight, turning) > 0)
        if not len(active):
            continue
        # Frames outside the ramps keep their pose: only the window around the contact is solved.
        window = slice(active[0], active[-1] + 1)
        weight, turning = weight[window], turning[window]
        limb = f"{contact.side.lower()}_arm"

        def partner_target():
            # The partner does not move while this palm is placed.
            world_other = forward_kinematics(bodies[other], rotations[other][window], roots[other][window])
            markers_other = None if contact.target.startswith("palm:") else skin(bodies[other], world_other, "markers")
            return world_other, contact_target(bodies[other], world_other, markers_other, contact.target)

        world_other, target = partner_target()
        palm_target = contact.target.startswith("palm:")
        target_side = contact.target.split(":")[1] if palm_target else None

        def place(turned: bool):
            # Before the palm turns its hand rides on the forearm; after, the arm keeps the turn.
            for _ in range(3):
                world = forward_kinematics(body, rotations[k][window], roots[k][window])
                palm = palm_points(body, world, contact.side)
                away = palm - target if normal is None else normal
                desired = target + contact.gap * away / np.maximum(np.linalg.norm(away, axis=1, keepdims=True), 1e-9)
                wrist = world[:, body.joint_index(f"{contact.side}Hand"), :3, 3] + weight[:, None] * (desired - palm)
                rotations[k][window] = two_bone_ik(body, rotations[k][window], roots[k][window], limb, wrist,
                                                   keep_end_orientation=turned)

        # Palm to palm, both facing: the partner's palm turns to face this one (first along the line between
        # them, then against this palm's own turned normal, so a wrist at its limit is met by the other's).
        rounds = PALM_ROUNDS if palm_target and contact.facing == "both" else 1
        for round_ in range(rounds):
            if palm_target and contact.facing in ("both", "target"):
                world = forward_kinematics(body, rotations[k][window], roots[k][window])
                toward = (palm_points(body, world, contact.side) - target if round_ == 0
                          else -palm_normals(body, world, contact.side))
                rotations[other][window] = turn_palm(bodies[other], rotations[other][window], roots[other][window],
                                                     target_side, toward, turning)
                world_other, target = partner_target()
            if palm_target:
                # Palm to palm: the touching palm lies off the target palm's face, across the gap.
                normal = (palm_normals(bodies[other], world_other, target_side)
                          if contact.facing in ("both", "target") else None)
            else:
                chest = world_other[:, bodies[other].joint_index("Spine2"), :3, 3]
                normal = (None if contact.normal is None
                          else contact_normal(contact, *body_axes(bodies[other], world_other), target, chest))
            place(round_ > 0)
            if contact.facing == "both":
                palm = palm_points(body, forward_kinematics(body, rotations[k][window], roots[k][window]), contact.side)
                toward = -normal if palm_target else target - palm
                rotations[k][window] = turn_palm(body, rotations[k][window], roots[k][window], contact.side, toward,
                                                 turning)
                if not palm_target:  # flat on the partner's body: the thumb beside the palm
                    rotations[k][window] = flatten_thumb(body, rotations[k][window], roots[k][window], contact.side,
                                                         turning)
                place(True)
    return rotations


def palm_angles(bodies, rotations, roots, contacts) -> list[float]:
    """Return, for each palm that should face what it touches, its worst angle over its contact's frames, degrees.

    The angle between the palm's normal (:func:`pipeline.motion.palms.palm_normals`) and the
    way from its centre to the contact point: the target marker or palm, and for a partner's
    palm target (``facing`` ``both``/``target``) also that palm to the touching one. In
    contacts' order, source palm before target palm; 0 degrees is a palm flat on it.

    Parameters
    ----------
    bodies : (BodyModel, BodyModel)
    rotations : list of (T, J, 4) float
    roots : list of (T, 3) float
    contacts : list of Contact
    """
    from pipeline.motion.palms import facing_angles, palm_normals

    world, markers = _posed(bodies, rotations, roots)
    angles = []
    for contact in contacts:
        if contact.limb != "palm" or contact.facing == "none":
            continue
        k, other, rows = contact.person, 1 - contact.person, contact.frames
        palm = palm_points(bodies[k], world[k], contact.side)[rows]
        target = contact_target(bodies[other], world[other], markers[other], contact.target)[rows]
        if contact.facing == "both":
            angles.append(float(facing_angles(palm_normals(bodies[k], world[k], contact.side)[rows], palm, target).max()))
        if contact.target.startswith("palm:"):
            normals = palm_normals(bodies[other], world[other], contact.target.split(":")[1])[rows]
            angles.append(float(facing_angles(normals, target, palm).max()))
    return angles
